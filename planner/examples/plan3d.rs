//! Plans 3D meshes with the default parameters and prints each plan's time: the entry point
//! for profiling the 3D planner without the app
//! (`cargo run -p caging-planner --example plan3d -- assets/meshes/duck.obj box`, then
//! `perf record` on `target/debug/examples/plan3d`).

use caging_planner::spatial::etplanning::{plan_spatial, SpatialParams};
use caging_planner::spatial::mesh::{load_solid, Solid};
use std::path::Path;

fn main() {
    let params = SpatialParams::default();
    for arg in std::env::args().skip(1) {
        let solid = match Solid::builtin(&arg) {
            Some(s) => s,
            None => match load_solid(Path::new(&arg)) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(2);
                }
            },
        };
        let plan = match plan_spatial(&solid, &params, &mut ()) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("{arg}: {e}");
                std::process::exit(2);
            }
        };
        let summary = plan.result.as_ref().map_or("no cage".to_string(), |r| {
            format!(
                "{} fingers, b = {:.6}, b_pair = {:?}, scatter {:.5}",
                r.fingers.len(),
                r.margin,
                r.margin_pair,
                r.scatter
            )
        });
        println!(
            "{arg}: {} facets; {summary}; prepare {:.1} ms, search {:.1} ms, total {:.1} ms",
            plan.hull.planes.len(),
            plan.timing_ms.prepare,
            plan.timing_ms.search,
            plan.timing_ms.total
        );
    }
}
