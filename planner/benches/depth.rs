//! Depth budgets (issue 11), measured with criterion on the PCL Kinect frames in
//! `assets/kinect/`; each bench first checks its answer.
//!
//! - `depth/segment_640x480`: plane fit + segmentation of a 640×480 frame (budget ≤ 30 ms);
//! - `depth/pcd_to_plan` and `depth/png_to_plan`: the whole pipeline from the file on disk —
//!   read, segment, footprint, plan with the default parameters (budget ≤ 100 ms).
//!
//! The paper took 2.2–17 s per object from a Kinect frame.

use caging_planner::depth::{analyse, target_shape, DepthParams, SegmentParams};
use caging_planner::input::{read_depth_frame, Intrinsics};
use caging_planner::plan::{plan, PlanParams};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

const FRAME: &str = "milk_cartoon_all_small_clorox";

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/kinect")
        .join(name)
}

/// File → frame → target footprint → plan; returns the target's bounding box and whether it
/// was caged.
fn pipeline(path: &Path) -> ([usize; 4], bool) {
    let frame = read_depth_frame(path, Intrinsics::default(), None).unwrap();
    let t = target_shape(&frame, &DepthParams::default()).unwrap();
    let report = plan(&t.shape, &PlanParams::default()).unwrap();
    (t.scene.objects()[t.target].bbox, report.plan().is_some())
}

fn depth_budgets(c: &mut Criterion) {
    let pcd = asset(&format!("{FRAME}.pcd"));
    let png = asset(&format!("{FRAME}_depth_mm.png"));
    let frame = read_depth_frame(&pcd, Intrinsics::default(), None).unwrap();
    assert_eq!((frame.width(), frame.height()), (640, 480));
    let params = SegmentParams::default();
    let scene = analyse(&frame, &params).unwrap();
    let target = scene.default_target().unwrap();
    // The detergent bottle, left of centre (tests/depth.rs checks the same).
    let bbox = scene.objects()[target].bbox;
    assert!(bbox[0] >= 80 && bbox[2] <= 200, "{bbox:?}");
    for path in [&pcd, &png] {
        let (b, caged) = pipeline(path);
        assert!(
            b[0] >= 80 && b[2] <= 200 && caged,
            "{}: {b:?}",
            path.display()
        );
    }

    let mut g = c.benchmark_group("depth");
    g.sample_size(20).measurement_time(Duration::from_secs(3));
    g.bench_function("segment_640x480", |b| {
        b.iter(|| analyse(black_box(&frame), &params).unwrap())
    });
    g.bench_function("pcd_to_plan", |b| b.iter(|| pipeline(black_box(&pcd))));
    g.bench_function("png_to_plan", |b| b.iter(|| pipeline(black_box(&png))));
    g.finish();
}

criterion_group!(benches, depth_budgets);
criterion_main!(benches);
