//! Arbitrary text through the shape JSON reader (outline, circle and dataset formats), its
//! validation and, when it validates, a plan. Any panic is a bug; errors are the expected answer.
#![no_main]

use caging_planner::input::parse_shape_json;
use caging_planner::plan::{plan, PlanParams};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.json");
    match parse_shape_json(path, text) {
        Ok(shape) => {
            let params = PlanParams {
                pivots: 24,
                ..PlanParams::default()
            };
            let _ = plan(&shape, &params);
        }
        Err(e) => assert!(e.to_string().starts_with("fuzz.json: "), "{e}"),
    }
});
