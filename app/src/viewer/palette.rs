//! Colours: one per finger, the same palette as the recordings
//! ([`caging_planner::rrd::finger_color`]), and the layer colours.

use egui::Color32;

/// Colour of finger `k` (the recordings' `plan/fingers` colour).
pub fn finger_color(k: usize) -> Color32 {
    let [r, g, b, a] = caging_planner::rrd::finger_color(k);
    Color32::from_rgba_unmultiplied(r, g, b, a)
}

/// Object outline.
pub const OUTLINE: Color32 = Color32::from_rgb(220, 220, 220);
/// Boundary cloud points.
pub const CLOUD: Color32 = Color32::from_rgb(150, 150, 150);
/// Normals.
pub const NORMALS: Color32 = Color32::from_rgb(110, 150, 110);
/// Planning hull.
pub const HULL: Color32 = Color32::from_rgb(120, 160, 255);
/// Pivots.
pub const PIVOTS: Color32 = Color32::from_rgb(255, 200, 120);
/// Difference body.
pub const DIFFERENCE_BODY: Color32 = Color32::from_rgb(180, 120, 255);
/// CC regions of neighbours.
pub const CC: Color32 = Color32::from_rgb(120, 200, 200);
/// Breaking segments (the paper's white segments).
pub const SEGMENTS: Color32 = Color32::WHITE;
/// The limiting pair / a broken pair.
pub const LIMITING: Color32 = Color32::from_rgb(255, 70, 70);
/// GA population.
pub const POPULATION: Color32 = Color32::from_rgba_premultiplied(60, 60, 90, 60);
