//! Colours: one per finger (the same palette as the recordings), and the layer colours.
//!
//! The finger palette is Okabe–Ito (colour-blind safe). `caging_planner::recording` should
//! expose the same table as `finger_color(k)`; until it does, this is the one place it lives.

use egui::Color32;

/// Finger colours, RGBA, cycled by finger index.
pub const FINGER_RGBA: [[u8; 4]; 7] = [
    [230, 159, 0, 255],   // orange
    [86, 180, 233, 255],  // sky blue
    [0, 158, 115, 255],   // bluish green
    [240, 228, 66, 255],  // yellow
    [0, 114, 178, 255],   // blue
    [213, 94, 0, 255],    // vermillion
    [204, 121, 167, 255], // reddish purple
];

/// Colour of finger `k`.
pub fn finger_color(k: usize) -> Color32 {
    let [r, g, b, a] = FINGER_RGBA[k % FINGER_RGBA.len()];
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
