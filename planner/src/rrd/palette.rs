//! The finger palette shared by the recordings and the viewer: finger `k` has the same colour in
//! every entity (`plan/fingers`, `cspace/cc/<k>`, `margin/segments`, `search/population`,
//! `sim/fingers`) and in the app.

/// Colours of fingers 0, 1, …, 5 (RGBA, opaque), distinct for the planner's largest finger
/// count ([`crate::plan::MAX_FINGERS`]); larger indices cycle.
pub const FINGER_PALETTE: [[u8; 4]; 6] = [
    [230, 25, 75, 255],  // red
    [60, 180, 75, 255],  // green
    [0, 130, 200, 255],  // blue
    [245, 130, 48, 255], // orange
    [145, 30, 180, 255], // purple
    [70, 200, 200, 255], // cyan
];

/// The colour of finger `k` (RGBA): the same in every recording entity and in the viewer.
///
/// ```
/// use caging_planner::rrd::finger_color;
/// assert_eq!(finger_color(0), finger_color(6));
/// assert_ne!(finger_color(0), finger_color(1));
/// ```
pub fn finger_color(k: usize) -> [u8; 4] {
    FINGER_PALETTE[k % FINGER_PALETTE.len()]
}

/// Colour of the object outline.
pub const OUTLINE_COLOR: [u8; 4] = [220, 220, 220, 255];
/// Colour of the planning hull.
pub const HULL_COLOR: [u8; 4] = [255, 215, 0, 255];
/// Colour of the boundary cloud and its normals.
pub const BOUNDARY_COLOR: [u8; 4] = [150, 150, 150, 255];
/// Colour of the pivots.
pub const PIVOT_COLOR: [u8; 4] = [255, 255, 255, 255];
/// Colour of the difference body.
pub const DIFFERENCE_BODY_COLOR: [u8; 4] = [120, 120, 255, 255];

/// The pockets of a concave target (`concave/pockets`): translucent cyan.
pub const POCKET_COLOR: [u8; 4] = [0, 200, 220, 200];
/// Fingers re-searched into a pocket (`concave/researched`): magenta.
pub const RESEARCHED_COLOR: [u8; 4] = [255, 0, 200, 255];
/// Pocket candidates (`concave/candidates`) in no verified combination: grey.
pub const CANDIDATE_UNTRIED_COLOR: [u8; 4] = [150, 150, 150, 255];
/// Pocket candidates in a verified combination, none certified: orange.
pub const CANDIDATE_REFUTED_COLOR: [u8; 4] = [255, 150, 60, 255];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_is_distinct_up_to_max_fingers() {
        for a in 0..crate::plan::MAX_FINGERS {
            for b in 0..a {
                assert_ne!(
                    finger_color(a),
                    finger_color(b),
                    "fingers {a} and {b} share a colour"
                );
            }
        }
    }
}
