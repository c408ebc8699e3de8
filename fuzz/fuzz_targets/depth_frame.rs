//! Arbitrary bytes through the depth readers (organised PCL `.pcd` in every encoding, 16-bit
//! depth PNG), then segmentation, the footprint and a plan when a target comes out. The first
//! byte picks the reader. Any panic is a bug.
#![no_main]

use caging_planner::depth::{target_shape, DepthParams};
use caging_planner::input::depth_png::parse_depth_png;
use caging_planner::input::pcd::parse_pcd;
use caging_planner::input::Intrinsics;
use caging_planner::plan::{plan, PlanParams};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Some((&which, bytes)) = data.split_first() else {
        return;
    };
    let (path, frame) = if which % 2 == 0 {
        let path = Path::new("fuzz.pcd");
        (path, parse_pcd(path, bytes))
    } else {
        let path = Path::new("fuzz.png");
        (path, parse_depth_png(path, bytes, Intrinsics::KINECT_V1))
    };
    let frame = match frame {
        Ok(f) => f,
        Err(e) => {
            assert!(e.to_string().starts_with(&format!("{}: ", path.display())), "{e}");
            return;
        }
    };
    if let Ok(target) = target_shape(&frame, &DepthParams::default()) {
        // Bounded work per input (as in `dataset_json`): 200 verifier slices, offset margins
        // for one input in eight.
        let mut params = PlanParams {
            pivots: 24,
            ..PlanParams::default()
        };
        params.concave.max_research_slices = 200;
        params.concave.max_plan_slices = 200;
        params.concave.margins = data.len() % 8 == 0;
        let _ = plan(&target.shape, &params);
    }
});
