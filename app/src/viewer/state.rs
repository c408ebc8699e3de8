//! The persisted part of the viewer (eframe storage): planner parameters, layer toggles, the
//! stage, the last shape. Runtime data (plans, jobs, textures) lives in [`super::session`].

use super::session::ShapeSource;
use super::stepper::ViewStage;
use caging_planner::plan::PlanParams;
use caging_planner::spatial::etplanning::SpatialParams;
use serde::{Deserialize, Serialize};

/// Which canvas layers are drawn (a layer also waits for the stage that introduces it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Layers {
    /// Object outline (and holes).
    pub outline: bool,
    /// Boundary cloud points.
    pub cloud: bool,
    /// Boundary normals.
    pub normals: bool,
    /// Convex hull planned on.
    pub hull: bool,
    /// Pivots.
    pub pivots: bool,
    /// Pivot indices.
    pub pivot_labels: bool,
    /// Difference body `D` (at the origin of the object frame).
    pub difference_body: bool,
    /// CC regions of the selected finger's neighbours and their intersection.
    pub cc: bool,
    /// Breaking segments.
    pub segments: bool,
    /// Fingers.
    pub fingers: bool,
    /// GA population of the selected generation.
    pub population: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Self {
            outline: true,
            cloud: true,
            normals: true,
            hull: true,
            pivots: true,
            pivot_labels: true,
            difference_body: true,
            cc: true,
            segments: true,
            fingers: true,
            population: true,
        }
    }
}

impl Layers {
    /// Every layer with its label and the stage that introduces it.
    pub fn table(&mut self) -> [(&'static str, ViewStage, &mut bool); 11] {
        [
            ("outline", ViewStage::Boundary, &mut self.outline),
            ("boundary cloud", ViewStage::Boundary, &mut self.cloud),
            ("normals", ViewStage::Boundary, &mut self.normals),
            ("pivots", ViewStage::Pivots, &mut self.pivots),
            ("pivot indices", ViewStage::Pivots, &mut self.pivot_labels),
            ("hull", ViewStage::Hull, &mut self.hull),
            (
                "difference body",
                ViewStage::Cspace,
                &mut self.difference_body,
            ),
            ("CC regions", ViewStage::Cspace, &mut self.cc),
            ("GA population", ViewStage::Search, &mut self.population),
            ("breaking segments", ViewStage::Plan, &mut self.segments),
            ("fingers", ViewStage::Plan, &mut self.fingers),
        ]
    }
}

/// Everything the viewer remembers between runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Planner parameters: [`PlanParams`] itself, every field persisted (missing ones at their
    /// defaults).
    pub params: PlanParams,
    /// The 3D planner's parameters ([`SpatialParams`], persisted the same way).
    pub params3d: SpatialParams,
    /// Layer toggles.
    pub layers: Layers,
    /// The stage shown.
    pub stage: ViewStage,
    /// The last shape opened.
    pub shape: ShapeSource,
    /// Teaching mode: dragged fingers stay on the boundary (hold Shift to leave it).
    pub snap_to_boundary: bool,
    /// GA playback speed, generations per second.
    pub play_speed: f32,
    /// Folder the file dialog starts in.
    pub last_folder: Option<std::path::PathBuf>,
    /// Replay controls.
    pub replay: super::replay::ReplayControls,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            params: PlanParams::default(),
            params3d: SpatialParams::default(),
            layers: Layers::default(),
            stage: ViewStage::Plan,
            shape: ShapeSource::Builtin("polygon".into()),
            snap_to_boundary: true,
            play_speed: 10.0,
            last_folder: None,
            replay: Default::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use caging_planner::tau::TauRule;

    #[test]
    fn settings_round_trip_through_storage_json() {
        let mut s = Settings {
            stage: ViewStage::Cspace,
            ..Settings::default()
        };
        s.params.pivots = 96;
        s.params.tau = TauRule::Paper {
            px_per_unit: Some(300.0),
        };
        s.params.ga.seed_jitter = 0.3;
        s.params.boundary.k1 += 1;
        s.layers.normals = false;
        s.params3d.pivots.count = 120;
        s.params3d.ga.population = 32;
        s.shape = ShapeSource::Solid("box".into());
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<Settings>(&text).unwrap(), s);
        // Older or partial settings fall back to defaults field by field.
        let partial: Settings = serde_json::from_str(r#"{"stage": "Hull"}"#).unwrap();
        assert_eq!(partial.stage, ViewStage::Hull);
        assert_eq!(partial.params, PlanParams::default());
    }
}
