//! The viewer on a depth frame (issue 11): a dropped `.pcd` plans its default target's
//! footprint and shows the "Depth frame" window; clicking another object in the image makes it
//! the target and replans.

use caging_app::viewer::state::Settings;
use caging_app::viewer::{ViewStage, ViewerApp};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use std::path::{Path, PathBuf};

#[derive(Debug)]
struct DroppedPath(PathBuf);

impl egui::DroppedFile for DroppedPath {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn a_dropped_depth_frame_plans_and_a_click_retargets() {
    let frame = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/kinect/milk_cartoon_all_small_clorox.pcd");
    let settings = Settings {
        stage: ViewStage::Plan,
        ..Settings::default()
    };
    let app = ViewerApp::new(settings, None);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1360.0, 860.0))
        .build_eframe(|_cc| app);
    h.run_steps(2);
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(DroppedPath(frame.clone())));
    h.run_steps(4);
    let (target, other, pixel, size) = {
        let app = h.state();
        let view = app.depth.as_ref().expect("a depth view");
        assert_eq!(app.session.shape.units().as_str(), "m");
        assert!(app
            .session
            .analysis
            .as_ref()
            .unwrap()
            .report
            .plan()
            .is_some());
        let t = view.target.target;
        assert_eq!(Some(t), view.target.scene.default_target());
        assert_eq!(
            app.session.shape.name(),
            format!("milk_cartoon_all_small_clorox#{t}")
        );
        let seg = &view.target.scene.segmentation;
        // A pixel of another complete object, well inside it (its 8 neighbours are it too).
        let other = seg
            .objects
            .iter()
            .find(|o| !o.border && o.id != t)
            .unwrap()
            .id;
        let (w, hgt) = (seg.width, seg.height);
        let pixel = (1..hgt - 1)
            .flat_map(|r| (1..w - 1).map(move |c| (c, r)))
            .find(|&(c, r)| {
                (-1i64..=1).all(|dy| {
                    (-1i64..=1).all(|dx| {
                        seg.object_at((c as i64 + dx) as usize, (r as i64 + dy) as usize)
                            == Some(other)
                    })
                })
            })
            .unwrap();
        (t, other, pixel, (w, hgt))
    };
    h.get_by_label_contains(&format!("target {target} (click an object"));
    let rect = h.get_by_label("depth frame").rect();
    let pos = rect.min
        + egui::vec2(
            (pixel.0 as f32 + 0.5) / size.0 as f32 * rect.width(),
            (pixel.1 as f32 + 0.5) / size.1 as f32 * rect.height(),
        );
    h.hover_at(pos);
    h.run_steps(1);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.run_steps(1);
    }
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.depth.as_ref().unwrap().target.target, other);
    assert_eq!(
        app.session.shape.name(),
        format!("milk_cartoon_all_small_clorox#{other}")
    );
    assert!(app.session.analysis.is_some());
    h.get_by_label_contains(&format!("target {other} (click an object"));
}
