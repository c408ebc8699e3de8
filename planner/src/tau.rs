//! The τ rule of Algorithm 1 (DESIGN §3): the threshold a finger set's margin must exceed.
//!
//! For every finger count `n`, `τ_n = max(α · gmax_n, τ_abs)`; a set is a candidate when
//! `b > τ_n`. Two rules:
//! - [`TauRule::Paper`], exact: the paper compares *squared* margins in pixels,
//!   `τ_n² = max(0.25 · gmax_n², 20 · step_px)` with `step_px = L_px / 48`, `L_px` the boundary
//!   cloud's length in pixels (its point count for a one-pixel-spaced cloud). Metric shapes need
//!   a sensor resolution (pixels per unit).
//! - [`TauRule::Relative`], the default, scale-free: `τ_n = max(α · gmax_n, f · P)` with `P` the
//!   perimeter of the planning hull, so the same object gives the same plan in any unit.

use crate::units::Units;
use serde::{Deserialize, Serialize};

/// The paper's absolute threshold factor: `τ_abs = 20 · step_px` in px² (its §3.2).
pub const PAPER_TAU_ABS_STEPS: f64 = 20.0;
/// The paper's pivot count, which fixes its step: `step_px = L_px / 48`.
pub const PAPER_PIVOTS: f64 = 48.0;
/// The paper's relative factor on *squared* margins: `τ² ≥ 0.25 · gmax²`.
pub const PAPER_ALPHA_SQUARED: f64 = 0.25;

/// The paper's absolute threshold in squared pixels: `20 · L_px / 48`.
pub fn paper_tau_abs_px2(boundary_length_px: f64) -> f64 {
    PAPER_TAU_ABS_STEPS * boundary_length_px / PAPER_PIVOTS
}

/// How τ is computed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "rule", rename_all = "snake_case")]
pub enum TauRule {
    /// Scale-free default: `τ = max(alpha · gmax, min_fraction · hull perimeter)`.
    Relative {
        /// Fraction of the attempt's best margin a candidate must exceed (default 0.5, the
        /// paper's 0.25 on squared margins).
        alpha: f64,
        /// Smallest acceptable margin as a fraction of the hull perimeter (default 0.025, about
        /// the paper's `√(20 · L/48)` pixels for its Table 1 objects of 300–1100 px).
        min_fraction: f64,
    },
    /// The paper's preset, exactly (squared pixel margins).
    Paper {
        /// Sensor resolution; `None` takes [`Units::default_px_per_unit`](crate::units::Units::default_px_per_unit).
        px_per_unit: Option<f64>,
    },
}

impl Default for TauRule {
    fn default() -> Self {
        TauRule::Relative {
            alpha: 0.5,
            min_fraction: 0.025,
        }
    }
}

/// What the rule needs to know about the object.
#[derive(Clone, Debug, PartialEq)]
pub struct TauContext {
    /// Length of the boundary cloud, in shape units.
    pub boundary_length: f64,
    /// Perimeter of the planning hull, in shape units.
    pub hull_perimeter: f64,
    /// The shape's units.
    pub units: Units,
}

/// The threshold of one attempt.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Threshold {
    /// `τ_n` as a distance in shape units.
    pub tau: f64,
    /// The absolute part `τ_abs` as a distance in shape units.
    pub tau_abs: f64,
    /// For the paper rule: `τ_n²` in px².
    pub tau_px2: Option<f64>,
}

/// Why a τ rule cannot be applied.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TauError {
    /// The paper rule needs pixels per unit and the units say nothing about it.
    #[error("the paper τ rule needs a sensor resolution (pixels per unit) for shapes in `{0}`")]
    NeedsResolution(Units),
    /// The relative rule's `alpha` is outside `[0, 1)`.
    #[error("τ alpha {0} must be in [0, 1)")]
    Alpha(f64),
    /// The relative rule's `min_fraction` is negative or not finite.
    #[error("τ min_fraction {0} must be a finite number ≥ 0")]
    MinFraction(f64),
    /// The paper rule's resolution is not a positive number.
    #[error("sensor resolution {0} px per unit must be a positive number")]
    PxPerUnit(f64),
}

impl TauRule {
    /// Resolution in px per unit the paper rule uses for `units` (`None` for the default rule).
    pub fn px_per_unit(&self, units: &Units) -> Result<Option<f64>, TauError> {
        match self {
            TauRule::Relative { .. } => Ok(None),
            TauRule::Paper {
                px_per_unit: Some(p),
            } if p.is_finite() && *p > 0.0 => Ok(Some(*p)),
            TauRule::Paper {
                px_per_unit: Some(p),
            } => Err(TauError::PxPerUnit(*p)),
            TauRule::Paper { px_per_unit: None } => units
                .default_px_per_unit()
                .map(Some)
                .ok_or_else(|| TauError::NeedsResolution(units.clone())),
        }
    }

    /// Checks the rule's numbers (whatever the shape).
    pub fn validate_numbers(&self) -> Result<(), TauError> {
        match self {
            TauRule::Relative { alpha, .. }
                if !(alpha.is_finite() && (0.0..1.0).contains(alpha)) =>
            {
                Err(TauError::Alpha(*alpha))
            }
            TauRule::Relative { min_fraction, .. }
                if !(min_fraction.is_finite() && *min_fraction >= 0.0) =>
            {
                Err(TauError::MinFraction(*min_fraction))
            }
            TauRule::Paper {
                px_per_unit: Some(p),
            } if !(p.is_finite() && *p > 0.0) => Err(TauError::PxPerUnit(*p)),
            _ => Ok(()),
        }
    }

    /// Whether the rule can be applied to a shape in `units` (the paper rule needs a
    /// resolution); the numbers themselves are checked by [`TauRule::validate_numbers`].
    pub fn validate(&self, units: &Units) -> Result<(), TauError> {
        match self {
            TauRule::Paper { px_per_unit: None } => self.px_per_unit(units).map(|_| ()),
            _ => Ok(()),
        }
    }

    /// The threshold for an attempt whose best margin is `gmax`.
    pub fn threshold(&self, gmax: f64, ctx: &TauContext) -> Result<Threshold, TauError> {
        match self {
            TauRule::Relative {
                alpha,
                min_fraction,
            } => {
                let tau_abs = min_fraction * ctx.hull_perimeter;
                Ok(Threshold {
                    tau: (alpha * gmax).max(tau_abs),
                    tau_abs,
                    tau_px2: None,
                })
            }
            TauRule::Paper { .. } => {
                let ppu = self
                    .px_per_unit(&ctx.units)?
                    .expect("paper rule has a resolution");
                let abs_px2 = paper_tau_abs_px2(ctx.boundary_length * ppu);
                let g_px = gmax.max(0.0) * ppu;
                let tau_px2 = (PAPER_ALPHA_SQUARED * g_px * g_px).max(abs_px2);
                Ok(Threshold {
                    tau: tau_px2.sqrt() / ppu,
                    tau_abs: abs_px2.sqrt() / ppu,
                    tau_px2: Some(tau_px2),
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_table1_arithmetic() {
        // Table 1, item 5: a 347-point boundary → τ_abs = 144.58 px²; tolerance 145 passes.
        assert!((paper_tau_abs_px2(347.0) - 144.5833).abs() < 1e-3);
        // Item 1: 1107 points → 461.25 px² > 441, so the 3-finger result is rejected.
        assert!((paper_tau_abs_px2(1107.0) - 461.25).abs() < 1e-9);
        let ctx = TauContext {
            boundary_length: 1107.0,
            hull_perimeter: 1107.0,
            units: Units::pixels(),
        };
        let t = TauRule::Paper { px_per_unit: None }
            .threshold(21.0, &ctx)
            .unwrap();
        assert_eq!(t.tau_px2, Some(461.25));
        assert!(21.0 < t.tau, "441 px² does not exceed τ");
        // A 4-finger result of 2025 px² (45 px): τ = max(0.25 · 2025, 461.25) = 506.25 px².
        let t4 = TauRule::Paper { px_per_unit: None }
            .threshold(45.0, &ctx)
            .unwrap();
        assert_eq!(t4.tau_px2, Some(506.25));
    }

    #[test]
    fn bad_numbers_are_typed() {
        let r = TauRule::Relative {
            alpha: 1.5,
            min_fraction: 0.0,
        };
        assert_eq!(r.validate_numbers(), Err(TauError::Alpha(1.5)));
        let p = TauRule::Paper {
            px_per_unit: Some(-1.0),
        };
        assert_eq!(p.validate_numbers(), Err(TauError::PxPerUnit(-1.0)));
    }

    #[test]
    fn metric_paper_rule_needs_a_resolution() {
        assert!(TauRule::Paper { px_per_unit: None }
            .validate(&Units::new("em"))
            .is_err());
        assert!(TauRule::Paper { px_per_unit: None }
            .validate(&Units::metres())
            .is_ok());
    }
}
