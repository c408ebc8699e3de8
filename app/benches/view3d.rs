//! The 3D view's frame budget (issue 12): painting a 2,000-triangle mesh with its plan
//! (back-face culling, painter's algorithm, shading, pivots, fingers, finger hull, a selected face) and
//! tessellating it must fit 60 fps (≤ 16 ms per frame; measured on the CPU, as egui does).

use caging_app::viewer::view3d::{paint_scene, Camera, Scene3d};
use caging_planner::spatial::etplanning::{plan_spatial, SpatialParams};
use caging_planner::spatial::mesh::{MeshSource, Solid};
use caging_planner::spatial::pivots::PivotParams;
use caging_planner::spatial::Vec3;
use caging_planner::units::Units;
use criterion::{criterion_group, criterion_main, Criterion};

/// A UV sphere of `2 · rings · (segments − 1)`-ish triangles: 2,000 with 26 × 40.
fn sphere(rings: usize, segments: usize) -> Solid {
    let mut points = vec![Vec3::z(), -Vec3::z()];
    for i in 1..rings {
        let t = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segments {
            let f = std::f64::consts::TAU * j as f64 / segments as f64;
            points.push(Vec3::new(t.sin() * f.cos(), t.sin() * f.sin(), t.cos()));
        }
    }
    let at = |i: usize, j: usize| 2 + (i - 1) * segments + j % segments;
    let mut tris = Vec::new();
    for j in 0..segments {
        tris.push([0, at(1, j), at(1, j + 1)]);
        tris.push([1, at(rings - 1, j + 1), at(rings - 1, j)]);
        for i in 1..rings - 1 {
            tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    Solid::new("sphere", Units::metres(), MeshSource::Builtin, points, tris).unwrap()
}

fn frame(c: &mut Criterion) {
    let solid = sphere(26, 40);
    assert_eq!(solid.triangles().len(), 2000);
    let params = SpatialParams {
        pivots: PivotParams {
            count: 60,
            ..PivotParams::default()
        },
        ..SpatialParams::default()
    };
    let plan = plan_spatial(&solid, &params, &mut ()).unwrap();
    let scene = Scene3d::from_plan(&solid, &plan);
    let ctx = egui::Context::default();
    let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1000.0, 800.0));
    let cam = Camera::default();
    let selected = (!scene.faces.is_empty()).then_some(0);
    c.bench_function("view3d/paint_2000_triangles", |b| {
        b.iter(|| {
            let output = ctx.run_ui(egui::RawInput::default(), |ui| {
                let painter = ui.painter_at(rect);
                let drawn = paint_scene(&painter, rect, &cam, &scene, selected);
                assert!(
                    (900..=1100).contains(&drawn),
                    "about half face the viewer: {drawn}"
                );
            });
            let mut textures = output.textures_delta;
            textures.clear();
            ctx.tessellate(output.shapes, output.pixels_per_point)
        })
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
