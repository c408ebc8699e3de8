//! 3D plans in recordings (DESIGN §5 `world/*`, §11): one `log_*` step per concept.
//!
//! - `world/object` (Mesh3D, static): the mesh as read; `world/hull` (LineStrips3D, static):
//!   the edges of its convex hull `A`, the body planned on; `world/pivots` (Points3D, static);
//! - on `stage` = plan: `world/fingers` (Points3D, radius = finger radius, one colour per
//!   finger), `world/finger_hull` (LineStrips3D: the triangulated finger hull's edges);
//! - translation space (the object's C-space, origin = the pose perceived), on `stage` = plan:
//!   `cspace/certificate` (Mesh3D: the barycentric surface through the deepest points, one
//!   colour per finger `l` whose obstacle `O_l` holds the triangle) and `cspace/deepest`
//!   (Points3D: each face's deepest common point `c_ijk`, labelled with its depth);
//! - `plan/summary` (TextDocument) and the GA's scalars on `generation`, as in 2D.

use super::blueprint::Contents;
use super::layout as L;
use super::log::{Logger, When};
use super::palette::{finger_color, HULL_COLOR, OUTLINE_COLOR, PIVOT_COLOR};
use crate::recorder::Stage;
use crate::spatial::certificate::surface;
use crate::spatial::etplanning::{SpatialPlan, SpatialResult};
use crate::spatial::mesh::Solid;
use crate::spatial::Vec3;
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    BarChartView, Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial3DView, TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::components::Radius;
use rerun::{LineStrips3D, Mesh3D, Points3D, TextDocument};

/// Mesh3D, static: the object's mesh as read.
pub const WORLD_OBJECT: &str = "world/object";
/// LineStrips3D, static: the edges of the convex hull planned on.
pub const WORLD_HULL: &str = "world/hull";
/// Points3D, static: the pivots (finger centres at contact).
pub const WORLD_PIVOTS: &str = "world/pivots";
/// Points3D, `stage` = plan: the fingers (radius = finger radius).
pub const WORLD_FINGERS: &str = "world/fingers";
/// LineStrips3D, `stage` = plan: the triangulated finger hull's edges.
pub const WORLD_FINGER_HULL: &str = "world/finger_hull";
/// Mesh3D, `stage` = plan: the certificate surface in translation space.
pub const CSPACE_CERTIFICATE: &str = "cspace/certificate";
/// Points3D, `stage` = plan: the faces' deepest common points in translation space.
pub const CSPACE_DEEPEST: &str = "cspace/deepest";

/// Marker size of point fingers and pivots, in UI points.
const POINT_UI_RADIUS: f32 = 5.0;
const PIVOT_UI_RADIUS: f32 = 2.0;

fn f32x3(v: Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// The default blueprint of a 3D recording: the world on the left; translation space and the
/// summary on the right, with the search's best margin per generation when a GA ran (as in 2D:
/// a bar chart on the `stage` timeline and a hidden time series on `generation`). The blueprint
/// and selection panels start collapsed.
pub fn spatial_blueprint(contents: Contents) -> Blueprint {
    let world = Spatial3DView::new("world").with_origin("/world");
    let cspace = Spatial3DView::new("translations (certificate)").with_origin("/cspace");
    let summary =
        TextDocumentView::new("plan summary").with_origin(format!("/{}", L::PLAN_SUMMARY));
    let right = if contents.generations {
        let history = BarChartView::new("search: best margin per generation")
            .with_origin(format!("/{}", L::SEARCH_HISTORY));
        let series = TimeSeriesView::new("search (generation timeline)")
            .with_origin("/search")
            .with_contents([
                format!("+ /{}", L::SEARCH_BEST_MARGIN),
                format!("+ /{}", L::SEARCH_MEAN_MARGIN),
                format!("+ /{}", L::SEARCH_BEST_SCATTER),
            ])
            .with_visible(false);
        Vertical::new([
            ContainerLike::from(cspace),
            history.into(),
            series.into(),
            summary.into(),
        ])
        .with_row_shares([0.45, 0.25, 0.0, 0.3])
    } else {
        Vertical::new([ContainerLike::from(cspace), summary.into()]).with_row_shares([0.6, 0.4])
    };
    Blueprint::new(
        Horizontal::new([ContainerLike::from(world), right.into()]).with_column_shares([0.6, 0.4]),
    )
    .with_time_panel(TimePanel::new().with_timeline(L::STAGE))
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

impl Logger {
    pub(crate) fn spatial_plan(&mut self, solid: &Solid, plan: &SpatialPlan) {
        self.spatial = true;
        let mesh: Vec<[f32; 3]> = solid.points().iter().copied().map(f32x3).collect();
        let tris: Vec<[u32; 3]> = solid
            .triangles()
            .iter()
            .map(|t| t.map(|i| i as u32))
            .collect();
        self.emit(
            WORLD_OBJECT,
            When::Static,
            &Mesh3D::new(mesh)
                .with_triangle_indices(tris)
                .with_albedo_factor(OUTLINE_COLOR),
        );
        let v = &plan.hull.vertices;
        let mut edges: Vec<[usize; 2]> = plan
            .hull
            .faces
            .iter()
            .flat_map(|t| (0..3).map(move |k| [t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3])]))
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let strips: Vec<Vec<[f32; 3]>> = edges
            .iter()
            .map(|e| vec![f32x3(v[e[0]]), f32x3(v[e[1]])])
            .collect();
        self.emit(
            WORLD_HULL,
            When::Static,
            &LineStrips3D::new(strips).with_colors([HULL_COLOR]),
        );
        let pivots: Vec<[f32; 3]> = plan.pivots.iter().map(|p| f32x3(p.position)).collect();
        self.emit(
            WORLD_PIVOTS,
            When::Static,
            &Points3D::new(pivots)
                .with_colors([PIVOT_COLOR])
                .with_radii([Radius::new_ui_points(PIVOT_UI_RADIUS)]),
        );
        if let Some(r) = &plan.result {
            self.spatial_result(r, plan.hull.finger_radius, plan.hull.centre);
        }
        let table = crate::report::plan3d_table(plan);
        self.emit(
            L::PLAN_SUMMARY,
            When::Stage(Stage::Plan),
            &TextDocument::from_markdown(format!("```text\n{table}```\n")),
        );
    }

    fn spatial_result(&mut self, r: &SpatialResult, radius: f64, centre: Vec3) {
        let when = When::Stage(Stage::Plan);
        let n = r.fingers.len();
        let colors: Vec<[u8; 4]> = (0..n).map(finger_color).collect();
        let radius = if radius > 0.0 {
            Radius::new_scene_units(radius as f32)
        } else {
            Radius::new_ui_points(POINT_UI_RADIUS)
        };
        self.emit(
            WORLD_FINGERS,
            when,
            &Points3D::new(r.fingers.iter().map(|f| f32x3(f.position)))
                .with_radii([radius])
                .with_colors(colors)
                .with_labels((0..n).map(|k| k.to_string())),
        );
        let p = |l: usize| f32x3(r.fingers[l].position);
        self.emit(
            WORLD_FINGER_HULL,
            when,
            &LineStrips3D::new(
                r.edges
                    .iter()
                    .map(|e| vec![p(e.fingers[0]), p(e.fingers[1])]),
            )
            .with_colors([HULL_COLOR]),
        );
        let faces: Vec<[usize; 3]> = r.faces.iter().map(|f| f.fingers).collect();
        let points: Vec<Vec3> = r.faces.iter().map(|f| f.point).collect();
        let pair = |l: usize, m: usize| {
            let key = [l.min(m), l.max(m)];
            r.edges
                .iter()
                .find(|e| e.fingers == key)
                .map_or(Vec3::zeros(), |e| e.point)
        };
        let single = |l: usize| r.fingers[l].position - centre;
        let tris = surface(&faces, &points, &pair, &single);
        let positions: Vec<[f32; 3]> = tris.iter().flat_map(|t| t.corners.map(f32x3)).collect();
        let vertex_colors: Vec<[u8; 4]> = tris
            .iter()
            .flat_map(|t| [finger_color(t.finger); 3])
            .collect();
        let indices: Vec<[u32; 3]> = (0..tris.len() as u32)
            .map(|k| [3 * k, 3 * k + 1, 3 * k + 2])
            .collect();
        self.emit(
            CSPACE_CERTIFICATE,
            when,
            &Mesh3D::new(positions)
                .with_triangle_indices(indices)
                .with_vertex_colors(vertex_colors),
        );
        self.emit(
            CSPACE_DEEPEST,
            when,
            &Points3D::new(points.iter().copied().map(f32x3))
                .with_radii([Radius::new_ui_points(POINT_UI_RADIUS)])
                .with_labels(r.faces.iter().map(|f| format!("t = {:.4}", f.depth))),
        );
    }
}
