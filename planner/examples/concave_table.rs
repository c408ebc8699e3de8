//! The README's concave table: plans every concave outline given (files or folders; default
//! the repository's concave assets) with the default parameters and prints, per shape and in
//! sum, whether every finger touches the object, whether the plan is certified caged on the
//! true object, `b_hull`, `d_t`, `d*` and the time.
//!
//! `cargo run --release -p caging-planner --example concave_table [PATH …]`
//!
//! Environment: `VERBOSE=1` prints one line per shape and its re-searches (combinations, sets in
//! equilibrium, verifier calls, SE(2) and refined ones, slices built); `NO_MARGINS=1` skips the
//! offset margins (the 100 ms budget); `MIN_SOLIDITY=x`; `TABLE2=trials`.

use caging_planner::input::load_shape;
use caging_planner::plan::{plan, PlanParams};
use caging_planner::replay::experiment::{table2_on, Table2Params, TABLE2_OMEGAS};
use std::path::{Path, PathBuf};

fn files(args: &[String]) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let roots: Vec<PathBuf> = if args.is_empty() {
        let shapes = root.join("assets/shapes");
        [
            "dejavu_C",
            "dejavu_L",
            "fa_mug",
            "fa_cutlery",
            "fa_cog",
            "skimage_horse",
        ]
        .iter()
        .map(|n| shapes.join(format!("{n}.json")))
        .chain([root.join("assets/concave")])
        .collect()
    } else {
        args.iter().map(PathBuf::from).collect()
    };
    let mut out = Vec::new();
    for r in roots {
        if r.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(&r)
                .expect("folder")
                .map(|e| e.expect("entry").path())
                .filter(|p| p.extension().is_some_and(|e| e == "json"))
                .collect();
            v.sort();
            out.extend(v);
        } else {
            out.push(r);
        }
    }
    out
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let verbose = std::env::var_os("VERBOSE").is_some();
    let mut params = PlanParams::default();
    if let Some(m) = std::env::var("MIN_SOLIDITY")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        params.convexify.min_solidity = m;
    }
    if std::env::var_os("NO_MARGINS").is_some() {
        params.concave.margins = false;
    }
    let (mut total, mut on, mut cert) = (0usize, 0usize, 0usize);
    let (mut dts, mut dss, mut bs, mut ms, mut rel_t, mut rel_s) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut worst: f64 = 0.0;
    let table2_trials: Option<usize> = std::env::var("TABLE2").ok().and_then(|s| s.parse().ok());
    let mut table2_rows = Vec::new();
    for f in files(&args) {
        let Ok(shape) = load_shape(&f) else { continue };
        let Ok(r) = plan(&shape, &params) else {
            continue;
        };
        let Some(c) = &r.concave else { continue };
        total += 1;
        let p = r.plan();
        let all_on = p.is_some_and(|p| p.fingers.iter().all(|f| f.on_object));
        on += all_on as usize;
        cert += c.certified as usize;
        ms.push(r.timing.total);
        worst = worst.max(r.timing.total);
        let dt = c
            .margins
            .as_ref()
            .and_then(|m| m.d_t.as_ref())
            .map(|b| b.caged);
        let ds = c
            .margins
            .as_ref()
            .and_then(|m| m.d_star.as_ref())
            .map(|b| b.caged);
        if let (Some(b), Some(dt), Some(ds)) = (c.b_hull, dt, ds) {
            bs.push(b);
            dts.push(dt);
            dss.push(ds);
            if b > 0.0 {
                rel_t.push(dt / b);
                rel_s.push(ds / b);
            }
        }
        if let (Some(trials), true) = (table2_trials, c.certified) {
            // Table 2 on the true outline, the replay scaled to the object (its defaults are
            // for 0.1 m targets).
            let outer = shape.outer_polygon(96);
            let (mut lo, mut hi) = (outer[0], outer[0]);
            for q in &outer {
                lo = lo.inf(q);
                hi = hi.sup(q);
            }
            let k = (hi - lo).max() / 0.1;
            let d = Table2Params::default();
            let t2 = Table2Params {
                trials,
                replay: d.replay.scaled(k),
                plan: params.clone(),
                threads: 1,
                ..d
            };
            if let Ok(rows) = table2_on(std::slice::from_ref(&shape), &t2) {
                table2_rows.extend(rows);
            }
        }
        if verbose {
            let searches: Vec<String> = c
                .researches
                .iter()
                .map(|(n, r)| {
                    format!(
                        "{n}f: {} comb, {} eq, {} calls ({} SE(2), {} refined), {} slices{}{}",
                        r.combinations,
                        r.in_equilibrium,
                        r.verifications,
                        r.se2_verifications,
                        r.trials.iter().filter(|t| t.refined).count(),
                        r.slices_built,
                        if r.certified { ", certified" } else { "" },
                        if r.capped { ", capped" } else { "" }
                    )
                })
                .collect();
            println!(
                "{:<28} sol {:.3} pockets {:>2} fingers {} researched {} on {} cert {} b_hull {:.4} d_t {} d* {} {:.1} ms (re-search {:.1}, margins {:.1}) | {}",
                f.file_name().unwrap().to_string_lossy(),
                c.solidity,
                c.pockets.len(),
                p.map_or(0, |p| p.fingers.len()),
                p.map_or(0, |p| p.fingers.iter().filter(|f| f.researched).count()),
                all_on,
                c.certified,
                c.b_hull.unwrap_or(f64::NAN),
                dt.map_or("-".into(), |d| format!("{d:.4}")),
                ds.map_or("-".into(), |d| format!("{d:.4}")),
                r.timing.total,
                c.millis,
                c.margins_millis,
                c.note
            );
            println!("    [{}]", searches.join("; "));
            if std::env::var_os("TRIALS").is_some() {
                for (n, r) in &c.researches {
                    for t in r.trials.iter().filter(|t| t.slices_built > 0) {
                        println!(
                            "      {n}f {:?} scatter {:.4}: {:?}{} — {} slices",
                            t.choice,
                            t.scatter,
                            t.fate,
                            if t.refined { " (refined)" } else { "" },
                            t.slices_built
                        );
                    }
                }
            }
        }
    }
    let pct = |k: usize| 100.0 * k as f64 / total.max(1) as f64;
    println!("| concave outlines | every finger on the object | certified caged | median b_hull | median d_t | median d* | median d_t/b_hull | median d*/b_hull | median time | worst time |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    println!(
        "| {total} | {:.0} % | {:.0} % | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} | {:.1} ms | {:.1} ms |",
        pct(on),
        pct(cert),
        median(bs),
        median(dts),
        median(dss),
        median(rel_t),
        median(rel_s),
        median(ms),
        worst
    );
    if !table2_rows.is_empty() {
        println!();
        let head: Vec<String> = TABLE2_OMEGAS
            .iter()
            .map(|w| format!("ω = 1/{:.0}", 1.0 / w))
            .collect();
        println!("| target | fingers | margin (d_t) | {} |", head.join(" | "));
        println!("|---|---|---|{}", "---|".repeat(head.len()));
        for r in &table2_rows {
            let cells: Vec<String> = r
                .cells
                .iter()
                .map(|c| format!("{}/{}", c.tally.successes(), c.tally.trials))
                .collect();
            println!(
                "| {} | {} | {:.4} | {} |",
                r.target,
                r.fingers,
                r.margin,
                cells.join(" | ")
            );
        }
    }
}
