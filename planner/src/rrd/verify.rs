//! The `verify/*` entities of DESIGN §5 for one certified verification: the obstacles
//! `O_i(θ_k)` and the start's free cell on the `theta` timeline (slice index `k`), so that
//! scrubbing `theta` sweeps the slices; the escape path's translations and the verdict at stage
//! `verify`. Everything is drawn at the reference point: a translation `t` appears at `c + t`.

use super::layout as L;
use super::log::{Logger, When};
use super::palette::finger_color;
use crate::kernel::Vec2;
use crate::recorder::{Stage, VerifyEvent};
use crate::report::VerifyJson;
use crate::verify::{Verdict, Verifier, VerifyParams};
use rerun::components::TextLogLevel;
use rerun::{LineStrips2D, TextLog};

/// Most slices drawn on the `theta` timeline (a verification at a larger `M` is drawn at this
/// many evenly spaced slices).
pub(crate) const MAX_DRAWN_SLICES: usize = 360;

/// Colour of the start's free cell.
const FREE_CELL_COLOR: [u8; 4] = [40, 170, 90, 255];
/// Colour of the escape path.
const PATH_COLOR: [u8; 4] = [220, 50, 50, 255];

fn strip(c: Vec2, ring: &[Vec2]) -> Vec<[f32; 2]> {
    let mut s: Vec<[f32; 2]> = ring
        .iter()
        .map(|p| [(p.x + c.x) as f32, (p.y + c.y) as f32])
        .collect();
    if let Some(&f) = s.first() {
        s.push(f);
    }
    s
}

impl Logger {
    pub(crate) fn verification(&mut self, e: &VerifyEvent<'_>) {
        let v = e.verification;
        let c = v.reference_point;
        let m = v.slices.clamp(1, MAX_DRAWN_SLICES);
        if !matches!(v.verdict, Verdict::Collides { .. }) {
            if let Ok(mut verifier) =
                Verifier::new(e.object, e.finger_radius, &VerifyParams::default())
            {
                for k in 0..m {
                    let Ok(view) = verifier.slice_view(e.fingers, e.start, k, m) else {
                        break;
                    };
                    let mut strips = Vec::new();
                    let mut colors = Vec::new();
                    for (i, rings) in view.obstacles.iter().enumerate() {
                        for ring in rings {
                            strips.push(strip(c, ring));
                            colors.push(finger_color(i));
                        }
                    }
                    let when = When::Theta(k as i64);
                    self.emit(
                        L::VERIFY_OBSTACLES,
                        when,
                        &LineStrips2D::new(strips).with_colors(colors),
                    );
                    let cell: Vec<Vec<[f32; 2]>> = view
                        .start_cell
                        .iter()
                        .flatten()
                        .map(|r| strip(c, r))
                        .collect();
                    self.emit(
                        L::VERIFY_FREE_CELL,
                        when,
                        &LineStrips2D::new(cell).with_colors([FREE_CELL_COLOR]),
                    );
                }
            }
        }
        let when = When::Stage(Stage::Verify);
        if let Verdict::Escapes { path } = &v.verdict {
            let track: Vec<[f32; 2]> = path
                .iter()
                .map(|p| [(p.x + c.x) as f32, (p.y + c.y) as f32])
                .collect();
            self.emit(
                L::VERIFY_PATH,
                when,
                &LineStrips2D::new([track]).with_colors([PATH_COLOR]),
            );
        }
        let line =
            VerifyJson::of(v, e.fingers, e.finger_radius, e.start, e.margins, 0.0).summary_line();
        let level = if v.verdict.is_caged() { "INFO" } else { "WARN" };
        self.emit(
            L::VERIFY_VERDICT,
            when,
            &TextLog::new(line.clone()).with_level(TextLogLevel::from(level)),
        );
        self.text(Stage::Verify, level, line);
    }
}
