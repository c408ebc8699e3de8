//! Arbitrary bytes through the mask PNG reader (decode, size limit, components, contour
//! tracing, validation) and, when a shape comes out, a plan. Any panic is a bug.
#![no_main]

use caging_planner::input::mask::{shape_from_mask_png, MaskParams};
use caging_planner::plan::{plan, PlanParams};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.png");
    match shape_from_mask_png(path, data, &MaskParams::default()) {
        Ok(shape) => {
            let params = PlanParams {
                pivots: 24,
                ..PlanParams::default()
            };
            let _ = plan(&shape, &params);
        }
        Err(e) => assert!(e.to_string().starts_with("fuzz.png: "), "{e}"),
    }
});
