//! Arbitrary coordinates (NaN, infinities, huge, repeated, collinear — whatever the bytes say)
//! written as a Shape Structure Dataset file, read back, validated and planned with each solver.
//! Any panic is a bug.
#![no_main]

use caging_planner::input::parse_shape_json;
use caging_planner::plan::{plan, PlanParams};
use caging_planner::search::SolverKind;
use libfuzzer_sys::fuzz_target;
use std::fmt::Write;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if data.len() < 2 {
        return;
    }
    let (head, body) = data.split_at(1);
    let mut text = String::from("{\"points\": [");
    for (k, pair) in body.chunks_exact(16).take(64).enumerate() {
        let x = f64::from_le_bytes(pair[..8].try_into().expect("8 bytes"));
        let y = f64::from_le_bytes(pair[8..].try_into().expect("8 bytes"));
        // JSON has no NaN or infinity: write them the way Python's json module does.
        let num = |v: f64| {
            if v.is_finite() {
                format!("{v:e}")
            } else if v.is_nan() {
                "NaN".into()
            } else if v > 0.0 {
                "Infinity".into()
            } else {
                "-Infinity".into()
            }
        };
        let sep = if k > 0 { "," } else { "" };
        let _ = write!(text, "{sep}{{\"x\": {}, \"y\": {}}}", num(x), num(y));
    }
    text.push_str("]}");
    let path = Path::new("fuzz-dataset.json");
    let Ok(shape) = parse_shape_json(path, &text) else {
        return;
    };
    let solver = match head[0] % 3 {
        0 => SolverKind::Exact,
        1 => SolverKind::Exhaustive,
        _ => SolverKind::Ga,
    };
    // Bounded work per input, so the fuzzer runs many: the concave re-search builds at most 200
    // verifier slices, and the offset margins (a bisection of whole verifications) run for
    // one input in eight (input length ≡ 0 mod 8).
    let mut params = PlanParams {
        pivots: 12 + usize::from(head[0] % 20),
        solver,
        finger_radius: f64::from(head[0] >> 5) * 0.01,
        ..PlanParams::default()
    };
    params.concave.max_research_slices = 200;
    params.concave.max_plan_slices = 200;
    params.concave.margins = data.len() % 8 == 0;
    let _ = plan(&shape, &params);
});
