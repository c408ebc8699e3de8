//! Every tunable of one plan ([`PlanParams`], DESIGN §2–3), its validation, and the typed
//! errors a plan can end with.
//!
//! Parameters are defined once, here: the command line's defaults, the viewer's parameter panel
//! and its slider ranges all come from [`PlanParams::default`] and the limits below.
//! Validation reports every problem at once, in words that name parameters, not flags.

use crate::boundary::BoundaryParams;
use crate::concave::ConcaveParams;
use crate::convexify::ConvexifyParams;
use crate::input::Shape;
use crate::margin::ScatterKind;
use crate::search::ga::{GaParams, GaProblem};
use crate::search::{Cancelled, SolverKind};
use crate::tau::{TauError, TauRule};
use serde::{Deserialize, Serialize};

/// Every tunable of one plan, with the defaults of DESIGN §2–3.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlanParams {
    /// Pivot count `N` (default 48, the paper's; at least [`MIN_PIVOTS`], and at most what
    /// [`PlanParams::memory_limit`] allows for the pair tables).
    pub pivots: usize,
    /// First finger count tried (default 3).
    pub min_fingers: usize,
    /// Last finger count tried (default 4, at most [`MAX_FINGERS`]).
    pub max_fingers: usize,
    /// Search over finger sets (default `auto`: exact up to 1200 pivots, GA beyond).
    pub solver: SolverKind,
    /// Seed of every random choice of the plan (the GA's).
    pub seed: u64,
    /// Finger radius `r ≥ 0` in shape units (default 0: point fingers).
    pub finger_radius: f64,
    /// The τ rule (default: scale-free relative rule).
    pub tau: TauRule,
    /// Scatter minimised among candidates (default: perimeter).
    pub scatter: ScatterKind,
    /// Largest memory, in bytes, the pivot-pair tables of one plan may take (default 1 GiB:
    /// up to [`PlanParams::max_pivots`] = 5,792 pivots; the tables take [`TABLE_BYTES_PER_PAIR`]
    /// bytes per ordered pivot pair).
    pub memory_limit: u64,
    /// Boundary cloud and normals.
    pub boundary: BoundaryParams,
    /// Simplification and the convexity test.
    pub convexify: ConvexifyParams,
    /// Genetic algorithm (used by the `ga` solver, and by `auto` beyond 1200 pivots).
    pub ga: GaParams,
    /// Re-search and certification of concave targets (DESIGN §4).
    pub concave: ConcaveParams,
}

impl Default for PlanParams {
    fn default() -> Self {
        Self {
            pivots: 48,
            min_fingers: 3,
            max_fingers: 4,
            solver: SolverKind::Auto,
            seed: 0,
            finger_radius: 0.0,
            tau: TauRule::default(),
            scatter: ScatterKind::Perimeter,
            memory_limit: 1 << 30,
            boundary: BoundaryParams::default(),
            convexify: ConvexifyParams::default(),
            ga: GaParams::default(),
            concave: ConcaveParams::default(),
        }
    }
}

/// Largest finger count the planner accepts.
pub const MAX_FINGERS: usize = 6;
/// Smallest finger count (a planar cage needs three fingers).
pub const MIN_FINGERS: usize = 3;
/// Smallest pivot count.
pub const MIN_PIVOTS: usize = 3;
/// Bytes the planner's tables take per ordered pivot pair: the pair table's slack, step
/// weight and distance, and the exact solver's transposed copy of one of them (four `f64`s).
pub const TABLE_BYTES_PER_PAIR: u64 = 32;

/// One out-of-range parameter (validation reports all of them at once).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamProblem {
    /// Too few pivots.
    #[error("pivot count {pivots} is below {MIN_PIVOTS}")]
    TooFewPivots {
        /// The pivot count asked for.
        pivots: usize,
    },
    /// The pivot-pair tables would not fit in the memory limit.
    #[error(
        "pivot count {pivots} needs {} MiB of pair tables, over the limit of {} MiB \
         (at most {max} pivots)",
        bytes >> 20,
        limit >> 20
    )]
    TooManyPivots {
        /// The pivot count asked for.
        pivots: usize,
        /// Memory its tables need.
        bytes: u64,
        /// The memory limit.
        limit: u64,
        /// Most pivots within the limit.
        max: usize,
    },
    /// The finger counts are not `3 ≤ min ≤ max ≤ 6`.
    #[error("finger counts {min}..{max} must satisfy {MIN_FINGERS} ≤ min ≤ max ≤ {MAX_FINGERS}")]
    FingerCounts {
        /// First finger count.
        min: usize,
        /// Last finger count.
        max: usize,
    },
    /// More fingers than pivots.
    #[error("{fingers} fingers need at least as many pivots (have {pivots})")]
    FingersExceedPivots {
        /// Largest finger count.
        fingers: usize,
        /// Pivot count.
        pivots: usize,
    },
    /// The finger radius is negative or not finite.
    #[error("finger radius {0} must be a finite number ≥ 0")]
    FingerRadius(f64),
    /// The K-curvature offsets are not `0 < k1 < k2`.
    #[error("K-curvature offsets need 0 < k1 < k2 (got {k1} and {k2})")]
    KCurvature {
        /// Smaller offset.
        k1: usize,
        /// Larger offset.
        k2: usize,
    },
    /// Too few vertices to draw a circle.
    #[error("circle vertices {0} must be at least 3")]
    CircleVertices(usize),
    /// A convexification tolerance is negative or not finite.
    #[error("convexify {name} {value} must be a finite number ≥ 0")]
    Convexify {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The solidity criterion is outside `[0, 1]`.
    #[error("minimum solidity {0} must be in [0, 1]")]
    MinSolidity(f64),
    /// A GA parameter.
    #[error(transparent)]
    Ga(#[from] GaProblem),
    /// A parameter of the concave re-search (or of its verifier).
    #[error("concave re-search: {0}")]
    Concave(String),
    /// The τ rule's parameters, or the rule cannot be applied to the shape's units.
    #[error(transparent)]
    Tau(#[from] TauError),
}

/// Why a plan could not be computed (the input was valid; the parameters were not, or the
/// search was stopped).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Parameters out of range; every problem found is listed.
    #[error("bad parameters: {}", join(.0))]
    InvalidParams(Vec<ParamProblem>),
    /// The search was cancelled by its observer.
    #[error(transparent)]
    Cancelled(#[from] Cancelled),
}

fn join(problems: &[ParamProblem]) -> String {
    problems
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

impl PlanParams {
    /// Memory, in bytes, the pivot-pair tables of `pivots` pivots take.
    pub fn table_bytes(pivots: usize) -> u64 {
        let n = pivots as u64;
        n.saturating_mul(n).saturating_mul(TABLE_BYTES_PER_PAIR)
    }

    /// Most pivots whose tables fit in [`PlanParams::memory_limit`].
    pub fn max_pivots(&self) -> usize {
        ((self.memory_limit / TABLE_BYTES_PER_PAIR) as f64)
            .sqrt()
            .floor() as usize
    }

    /// Checks every range before any work, against `shape` (the τ rule may need its units),
    /// and reports all problems at once.
    pub fn validate(&self, shape: &Shape) -> Result<(), PlanError> {
        let mut problems = self.problems();
        if let Err(e) = self.tau.validate(shape.units()) {
            problems.push(ParamProblem::Tau(e));
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(PlanError::InvalidParams(problems))
        }
    }

    /// Every problem that does not depend on the shape.
    pub fn problems(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        self.pivot_problems(&mut p);
        if !(self.finger_radius.is_finite() && self.finger_radius >= 0.0) {
            p.push(ParamProblem::FingerRadius(self.finger_radius));
        }
        let b = &self.boundary;
        if b.k1 == 0 || b.k1 >= b.k2 {
            p.push(ParamProblem::KCurvature { k1: b.k1, k2: b.k2 });
        }
        if b.circle_vertices < 3 {
            p.push(ParamProblem::CircleVertices(b.circle_vertices));
        }
        self.convexify_problems(&mut p);
        if let Err(ga) = self.ga.validate() {
            p.extend(ga.into_iter().map(ParamProblem::Ga));
        }
        if let Err(e) = self.tau.validate_numbers() {
            p.push(ParamProblem::Tau(e));
        }
        self.concave_problems(&mut p);
        p
    }

    fn concave_problems(&self, p: &mut Vec<ParamProblem>) {
        let c = &self.concave;
        if !(c.candidate_step_rel.is_finite() && c.candidate_step_rel > 0.0) {
            p.push(ParamProblem::Concave(format!(
                "candidate step {} must be positive",
                c.candidate_step_rel
            )));
        }
        if !(c.on_object_rel.is_finite() && c.on_object_rel >= 0.0) {
            p.push(ParamProblem::Concave(format!(
                "on-object tolerance {} must be a finite number ≥ 0",
                c.on_object_rel
            )));
        }
        if c.max_combinations == 0
            || c.max_verifications == 0
            || c.max_plan_verifications == 0
            || c.max_research_slices == 0
            || c.max_plan_slices == 0
        {
            p.push(ParamProblem::Concave(
                "max combinations, max verifications, max plan verifications, max research \
                 slices and max plan slices must be at least 1"
                    .into(),
            ));
        }
        if let Err(e) = c.verify.validate() {
            p.push(ParamProblem::Concave(e.to_string()));
        }
    }

    fn pivot_problems(&self, p: &mut Vec<ParamProblem>) {
        if self.pivots < MIN_PIVOTS {
            p.push(ParamProblem::TooFewPivots {
                pivots: self.pivots,
            });
        }
        let bytes = Self::table_bytes(self.pivots);
        if bytes > self.memory_limit {
            p.push(ParamProblem::TooManyPivots {
                pivots: self.pivots,
                bytes,
                limit: self.memory_limit,
                max: self.max_pivots(),
            });
        }
        let (min, max) = (self.min_fingers, self.max_fingers);
        if min < MIN_FINGERS || max > MAX_FINGERS || min > max {
            p.push(ParamProblem::FingerCounts { min, max });
        }
        if max > self.pivots {
            p.push(ParamProblem::FingersExceedPivots {
                fingers: max,
                pivots: self.pivots,
            });
        }
    }

    fn convexify_problems(&self, p: &mut Vec<ParamProblem>) {
        let c = &self.convexify;
        for (name, value) in [
            ("traced_epsilon_px", c.traced_epsilon_px),
            ("polygon_epsilon_rel", c.polygon_epsilon_rel),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                p.push(ParamProblem::Convexify { name, value });
            }
        }
        if !(c.min_solidity.is_finite() && (0.0..=1.0).contains(&c.min_solidity)) {
            p.push(ParamProblem::MinSolidity(c.min_solidity));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::builtin;

    #[test]
    fn every_problem_is_reported_without_flag_names() {
        let p = PlanParams {
            pivots: 20_000,
            min_fingers: 2,
            finger_radius: -1.0,
            ..PlanParams::default()
        };
        let err = p.validate(&builtin::polygon()).unwrap_err();
        let PlanError::InvalidParams(problems) = &err else {
            panic!("{err}");
        };
        assert_eq!(problems.len(), 3, "{problems:?}");
        let text = err.to_string();
        assert!(text.contains("pivot count 20000 needs 12207 MiB"), "{text}");
        assert!(text.contains("at most 5792 pivots"), "{text}");
        assert!(!text.contains("--"), "{text}");
    }

    #[test]
    fn the_memory_cap_is_the_largest_pivot_count_that_fits() {
        let p = PlanParams::default();
        let max = p.max_pivots();
        assert_eq!(max, 5792);
        assert!(PlanParams::table_bytes(max) <= p.memory_limit);
        assert!(PlanParams::table_bytes(max + 1) > p.memory_limit);
        let ok = PlanParams {
            pivots: max,
            ..PlanParams::default()
        };
        assert!(ok.problems().is_empty());
    }

    #[test]
    fn params_round_trip_through_json_and_fill_missing_fields() {
        let mut p = PlanParams {
            pivots: 96,
            seed: 7,
            ..PlanParams::default()
        };
        p.ga.population = 50;
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<PlanParams>(&text).unwrap(), p);
        let partial: PlanParams = serde_json::from_str(r#"{"pivots": 12}"#).unwrap();
        assert_eq!(partial.pivots, 12);
        assert_eq!(partial.ga, GaParams::default());
    }
}
