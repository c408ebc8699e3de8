//! The parameters as a list a user interface can render without knowing them: every tunable of
//! [`PlanParams`] with its group, name, documentation and the range validation allows.
//!
//! The viewer's parameter panel is generated from [`PlanParams::tunables`]: it draws a widget per
//! [`Tunable`] and never types a default or a limit again, so a new parameter appears in the panel
//! by adding one line here, and the panel's ranges are the validation limits of [`crate::params`].

use crate::concave::ConcaveParams;
use crate::margin::ScatterKind;
use crate::params::{PlanParams, MAX_FINGERS, MIN_FINGERS, MIN_PIVOTS};
use crate::search::ga::params::MIN_POPULATION;
use crate::search::SolverKind;
use crate::spatial::etplanning::{SpatialParams, SPATIAL_FINGERS, SPATIAL_PIVOTS};
use crate::spatial::ga::SPATIAL_MIN_POPULATION;
use crate::spatial::search::SpatialSolver;
use crate::tau::TauRule;
use crate::verify::MIN_SLICES;

/// A value to edit, borrowed mutably, with the range validation accepts.
pub enum TunableValue<'a> {
    /// A count in `min..=max`.
    Count {
        /// The value.
        value: &'a mut usize,
        /// Smallest valid value.
        min: usize,
        /// Largest valid value.
        max: usize,
    },
    /// A real number in `min..=max` (`max` may be infinite: no upper limit).
    Real {
        /// The value.
        value: &'a mut f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
    /// A seed (any `u64`).
    Seed(&'a mut u64),
    /// A switch.
    Flag(&'a mut bool),
    /// One of named options.
    Choice(&'a mut dyn Choice),
}

/// An enumeration a user picks from.
pub trait Choice {
    /// The options, in display order.
    fn options(&self) -> &'static [&'static str];
    /// Index of the current option.
    fn selected(&self) -> usize;
    /// Switches to option `index` (keeping its own parameters at their defaults).
    fn select(&mut self, index: usize);
}

/// One tunable parameter.
pub struct Tunable<'a> {
    /// Group it belongs to (`plan`, `τ`, `GA`, `boundary`, `convexify`, `concave`, `verifier`).
    pub group: &'static str,
    /// Short name (the field's name).
    pub name: &'static str,
    /// One-line explanation with units.
    pub doc: &'static str,
    /// The value and its range.
    pub value: TunableValue<'a>,
}

fn count<'a>(
    group: &'static str,
    name: &'static str,
    doc: &'static str,
    value: &'a mut usize,
    (min, max): (usize, usize),
) -> Tunable<'a> {
    Tunable {
        group,
        name,
        doc,
        value: TunableValue::Count { value, min, max },
    }
}

/// The tunables the 2D and the 3D GA share (same names, documents and limits; the smallest
/// population differs): population, generations, stagnation and the three rates.
fn ga_common<'a>(
    population: &'a mut usize,
    min_population: usize,
    generations: &'a mut usize,
    stagnation: &'a mut usize,
    [crossover, mutation, jump]: [&'a mut f64; 3],
) -> [Tunable<'a>; 6] {
    let unit = (0.0, 1.0);
    [
        count(
            "GA",
            "population",
            "genomes per generation",
            population,
            (min_population, usize::MAX),
        ),
        count(
            "GA",
            "generations",
            "most generations per phase",
            generations,
            (1, usize::MAX),
        ),
        count(
            "GA",
            "stagnation",
            "generations without improvement before a phase stops",
            stagnation,
            (0, usize::MAX),
        ),
        real(
            "GA",
            "crossover_rate",
            "probability a child is a crossover",
            crossover,
            unit,
        ),
        real(
            "GA",
            "mutation_rate",
            "probability each gene mutates",
            mutation,
            unit,
        ),
        real(
            "GA",
            "jump_rate",
            "probability a mutation jumps anywhere",
            jump,
            unit,
        ),
    ]
}

fn real<'a>(
    group: &'static str,
    name: &'static str,
    doc: &'static str,
    value: &'a mut f64,
    (min, max): (f64, f64),
) -> Tunable<'a> {
    Tunable {
        group,
        name,
        doc,
        value: TunableValue::Real { value, min, max },
    }
}

impl Choice for SolverKind {
    fn options(&self) -> &'static [&'static str] {
        &["auto", "exact", "exhaustive", "ga"]
    }
    fn selected(&self) -> usize {
        self.options()
            .iter()
            .position(|o| *o == self.name())
            .unwrap_or(0)
    }
    fn select(&mut self, index: usize) {
        if let Some(k) = self.options().get(index).and_then(|n| SolverKind::parse(n)) {
            *self = k;
        }
    }
}

impl Choice for SpatialSolver {
    fn options(&self) -> &'static [&'static str] {
        const NAMES: [&str; 3] = [
            SpatialSolver::ALL[0].name(),
            SpatialSolver::ALL[1].name(),
            SpatialSolver::ALL[2].name(),
        ];
        &NAMES
    }
    fn selected(&self) -> usize {
        SpatialSolver::ALL
            .iter()
            .position(|s| s == self)
            .unwrap_or(0)
    }
    fn select(&mut self, index: usize) {
        if let Some(&s) = SpatialSolver::ALL.get(index) {
            *self = s;
        }
    }
}

impl Choice for ScatterKind {
    fn options(&self) -> &'static [&'static str] {
        &["perimeter", "pairwise sum"]
    }
    fn selected(&self) -> usize {
        usize::from(*self == ScatterKind::PairwiseSum)
    }
    fn select(&mut self, index: usize) {
        *self = if index == 1 {
            ScatterKind::PairwiseSum
        } else {
            ScatterKind::Perimeter
        };
    }
}

impl Choice for TauRule {
    fn options(&self) -> &'static [&'static str] {
        &["relative (scale-free)", "paper (px²)"]
    }
    fn selected(&self) -> usize {
        usize::from(matches!(self, TauRule::Paper { .. }))
    }
    fn select(&mut self, index: usize) {
        if index != self.selected() {
            *self = if index == 1 {
                TauRule::Paper { px_per_unit: None }
            } else {
                TauRule::default()
            };
        }
    }
}

impl PlanParams {
    /// Every tunable, in display order, with its range. The pivot count's upper limit is the
    /// memory cap ([`PlanParams::max_pivots`]). The τ rule's numbers are listed for the rule in
    /// force; the rule itself is a [`Choice`] (`params.tau`), edited before this list is taken.
    pub fn tunables(&mut self) -> Vec<Tunable<'_>> {
        let max_pivots = self.max_pivots();
        let fingers = (MIN_FINGERS, MAX_FINGERS);
        let unit = (0.0, 1.0);
        let positive = (0.0, f64::INFINITY);
        let mut t = vec![
            count(
                "plan",
                "pivots",
                "pivot count N along the hull",
                &mut self.pivots,
                (MIN_PIVOTS, max_pivots),
            ),
            count(
                "plan",
                "min_fingers",
                "first finger count tried",
                &mut self.min_fingers,
                fingers,
            ),
            count(
                "plan",
                "max_fingers",
                "last finger count tried",
                &mut self.max_fingers,
                fingers,
            ),
            Tunable {
                group: "plan",
                name: "solver",
                doc: "search over finger sets (auto: exact up to 1200 pivots, GA beyond)",
                value: TunableValue::Choice(&mut self.solver),
            },
            Tunable {
                group: "plan",
                name: "scatter",
                doc: "scatter minimised among the candidates",
                value: TunableValue::Choice(&mut self.scatter),
            },
            real(
                "plan",
                "finger_radius",
                "finger radius r, shape units (plan on A ⊕ B(r))",
                &mut self.finger_radius,
                positive,
            ),
            Tunable {
                group: "plan",
                name: "seed",
                doc: "seed of every random choice (the GA)",
                value: TunableValue::Seed(&mut self.seed),
            },
        ];
        tau_tunables(&mut self.tau, &mut t);
        let g = &mut self.ga;
        t.extend(ga_common(
            &mut g.population,
            MIN_POPULATION,
            &mut g.generations,
            &mut g.stagnation,
            [
                &mut g.crossover_rate,
                &mut g.mutation_rate,
                &mut g.jump_rate,
            ],
        ));
        t.extend([
            real(
                "GA",
                "set_shift_share",
                "whole-set turn, as a share of the mutation rate",
                &mut g.set_shift_share,
                unit,
            ),
            real(
                "GA",
                "mutation_reach",
                "local mutation reach, fraction of the spacing N/n",
                &mut g.mutation_reach,
                positive,
            ),
            count(
                "GA",
                "tournament",
                "tournament size",
                &mut g.tournament,
                (1, usize::MAX),
            ),
            count(
                "GA",
                "elitism",
                "elites kept and improved by local search",
                &mut g.elitism,
                (0, usize::MAX),
            ),
            real(
                "GA",
                "seeded_share",
                "share of the first population seeded evenly",
                &mut g.seeded_share,
                unit,
            ),
            real(
                "GA",
                "seed_jitter",
                "jitter of seeded sets, fraction of the spacing N/n",
                &mut g.seed_jitter,
                positive,
            ),
            count(
                "GA",
                "local_search",
                "local-search passes per generation (0: plain GA)",
                &mut g.local_search,
                (0, usize::MAX),
            ),
            count(
                "GA",
                "local_shift",
                "largest coordinated shift of the local search, pivots",
                &mut g.local_shift,
                (0, usize::MAX),
            ),
        ]);
        let b = &mut self.boundary;
        t.extend([
            count(
                "boundary",
                "k1",
                "smaller K-curvature offset, cloud points",
                &mut b.k1,
                (1, usize::MAX),
            ),
            count(
                "boundary",
                "k2",
                "larger K-curvature offset, cloud points (> k1)",
                &mut b.k2,
                (2, usize::MAX),
            ),
            count(
                "boundary",
                "circle_vertices",
                "vertices drawing an exact circle",
                &mut b.circle_vertices,
                (3, usize::MAX),
            ),
        ]);
        let c = &mut self.convexify;
        t.extend([
            real(
                "convexify",
                "traced_epsilon_px",
                "Douglas–Peucker tolerance of traced outlines, px",
                &mut c.traced_epsilon_px,
                positive,
            ),
            real(
                "convexify",
                "polygon_epsilon_rel",
                "Douglas–Peucker tolerance of polygons, × diagonal",
                &mut c.polygon_epsilon_rel,
                positive,
            ),
            real(
                "convexify",
                "min_solidity",
                "smallest area / hull area of a convex target",
                &mut c.min_solidity,
                unit,
            ),
        ]);
        concave_tunables(&mut self.concave, &mut t);
        t
    }
}

fn flag<'a>(
    group: &'static str,
    name: &'static str,
    doc: &'static str,
    value: &'a mut bool,
) -> Tunable<'a> {
    Tunable {
        group,
        name,
        doc,
        value: TunableValue::Flag(value),
    }
}

/// The concave re-search (`concave`) and its verifier (`verifier`), with the limits of
/// `PlanParams::problems` and `VerifyParams::validate`.
fn concave_tunables<'a>(c: &'a mut ConcaveParams, t: &mut Vec<Tunable<'a>>) {
    let strictly_positive = (f64::MIN_POSITIVE, f64::INFINITY);
    t.extend([
        flag(
            "concave",
            "research",
            "re-search fingers that touch air in the pockets and certify on the true object",
            &mut c.research,
        ),
        real(
            "concave",
            "candidate_step_rel",
            "spacing of pocket candidates, × pivot step",
            &mut c.candidate_step_rel,
            strictly_positive,
        ),
        count(
            "concave",
            "max_combinations",
            "most candidate combinations per hull plan (thinned evenly beyond)",
            &mut c.max_combinations,
            (1, usize::MAX),
        ),
        count(
            "concave",
            "max_verifications",
            "most verifier calls per hull plan",
            &mut c.max_verifications,
            (1, usize::MAX),
        ),
        count(
            "concave",
            "max_plan_verifications",
            "most verifier calls per plan (all hull plans and refinements)",
            &mut c.max_plan_verifications,
            (1, usize::MAX),
        ),
        count(
            "concave",
            "max_research_slices",
            "most verifier slices per hull plan's re-search",
            &mut c.max_research_slices,
            (1, usize::MAX),
        ),
        count(
            "concave",
            "max_plan_slices",
            "most verifier slices per plan (all hull plans and refinements)",
            &mut c.max_plan_slices,
            (1, usize::MAX),
        ),
        real(
            "concave",
            "on_object_rel",
            "a contact is on the object within this, × bounding-box diagonal",
            &mut c.on_object_rel,
            (0.0, f64::INFINITY),
        ),
        count(
            "concave",
            "refine_undecided",
            "undecided sets verified again with refinement when none is certified",
            &mut c.refine_undecided,
            (0, usize::MAX),
        ),
        flag(
            "concave",
            "margins",
            "compute the certified plan's offset margins d_t and d*",
            &mut c.margins,
        ),
    ]);
    let v = &mut c.verify;
    let slices = v.slices;
    t.extend([
        count(
            "verifier",
            "slices",
            "orientation slices M of the first attempt",
            &mut v.slices,
            (MIN_SLICES, usize::MAX),
        ),
        count(
            "verifier",
            "max_slices",
            "refinement limit of M (≥ slices)",
            &mut v.max_slices,
            (slices, usize::MAX),
        ),
        real(
            "verifier",
            "box_margin",
            "room beyond the obstacles of the escape box, × ρ",
            &mut v.box_margin,
            strictly_positive,
        ),
        real(
            "verifier",
            "arc_tolerance",
            "largest sagitta of a polygonised arc, × ρ",
            &mut v.arc_tolerance,
            strictly_positive,
        ),
        real(
            "verifier",
            "simplify_tolerance",
            "Douglas–Peucker tolerance of the obstacles, × ρ (0: keep every vertex)",
            &mut v.simplify_tolerance,
            (0.0, f64::INFINITY),
        ),
        real(
            "verifier",
            "bisection_tolerance",
            "margin bisection stops within this, × ρ",
            &mut v.bisection_tolerance,
            strictly_positive,
        ),
        count(
            "verifier",
            "bisection_max_steps",
            "most verdicts per margin bisection",
            &mut v.bisection_max_steps,
            (1, usize::MAX),
        ),
        real(
            "verifier",
            "path_check_step",
            "escape paths checked at this fraction of δ",
            &mut v.path_check_step,
            strictly_positive,
        ),
    ]);
}

impl SpatialParams {
    /// Every tunable of a 3D plan, in display order, with the range
    /// [`SpatialParams::problems`] accepts (the 3D panel of the viewer is generated from it).
    /// Only the relative τ rule applies in 3D, so its numbers are listed without a choice.
    pub fn tunables(&mut self) -> Vec<Tunable<'_>> {
        let fingers = (*SPATIAL_FINGERS.start(), *SPATIAL_FINGERS.end());
        let population = self.ga.population;
        let mut t = vec![
            count(
                "plan",
                "pivots",
                "pivot count N on the hull's surface",
                &mut self.pivots.count,
                (*SPATIAL_PIVOTS.start(), *SPATIAL_PIVOTS.end()),
            ),
            count(
                "plan",
                "candidates_per_pivot",
                "area-weighted candidates per pivot before the farthest-point choice",
                &mut self.pivots.candidates_per_pivot,
                (1, usize::MAX),
            ),
            count(
                "plan",
                "min_fingers",
                "first finger count tried",
                &mut self.min_fingers,
                fingers,
            ),
            count(
                "plan",
                "max_fingers",
                "last finger count tried",
                &mut self.max_fingers,
                fingers,
            ),
            Tunable {
                group: "plan",
                name: "solver",
                doc: "search over finger sets (auto: exhaustive up to 200,000 sets per finger count, GA beyond)",
                value: TunableValue::Choice(&mut self.solver),
            },
            real(
                "plan",
                "finger_radius",
                "finger sphere radius r, mesh units",
                &mut self.finger_radius,
                (0.0, f64::INFINITY),
            ),
            Tunable {
                group: "plan",
                name: "seed",
                doc: "seed of the pivot sampling and of the GA",
                value: TunableValue::Seed(&mut self.seed),
            },
        ];
        if let TauRule::Relative { .. } = self.tau {
            tau_tunables(&mut self.tau, &mut t);
        }
        let g = &mut self.ga;
        t.extend(ga_common(
            &mut g.population,
            SPATIAL_MIN_POPULATION,
            &mut g.generations,
            &mut g.stagnation,
            [
                &mut g.crossover_rate,
                &mut g.mutation_rate,
                &mut g.jump_rate,
            ],
        ));
        t.extend([
            count(
                "GA",
                "tournament",
                "tournament size",
                &mut g.tournament,
                (1, usize::MAX),
            ),
            count(
                "GA",
                "elitism",
                "elites kept and improved by local search (below the population)",
                &mut g.elitism,
                (0, population.saturating_sub(1)),
            ),
            count(
                "GA",
                "neighbours",
                "near pivots a local move or mutation may go to",
                &mut g.neighbours,
                (1, usize::MAX),
            ),
            count(
                "GA",
                "local_search",
                "local-search passes per generation (0: plain GA)",
                &mut g.local_search,
                (0, usize::MAX),
            ),
        ]);
        t
    }
}

fn tau_tunables<'a>(tau: &'a mut TauRule, t: &mut Vec<Tunable<'a>>) {
    // The rule's own numbers are listed after the choice; switching the rule changes them, so
    // the choice is a separate pass in the UI (`Tunable` borrows are exclusive).
    match tau {
        TauRule::Relative {
            alpha,
            min_fraction,
        } => {
            t.push(real(
                "τ",
                "alpha",
                "a candidate's margin must exceed alpha · gmax",
                alpha,
                (0.0, 1.0),
            ));
            t.push(real(
                "τ",
                "min_fraction",
                "smallest margin, × hull perimeter",
                min_fraction,
                (0.0, f64::INFINITY),
            ));
        }
        TauRule::Paper { px_per_unit } => {
            if let Some(p) = px_per_unit {
                t.push(real(
                    "τ",
                    "px_per_unit",
                    "sensor resolution, px per shape unit",
                    p,
                    (f64::MIN_POSITIVE, f64::INFINITY),
                ));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every tunable's current (default) value lies in its range, and the ranges are the
    /// validation limits: the value one past a count's limit fails validation.
    #[test]
    fn defaults_lie_in_their_ranges_and_ranges_are_the_validation_limits() {
        let mut p = PlanParams::default();
        let names: Vec<&str> = p.tunables().iter().map(|t| t.name).collect();
        assert!(names.contains(&"pivots") && names.contains(&"local_shift"));
        for t in p.tunables() {
            match t.value {
                TunableValue::Count { value, min, max } => {
                    assert!((min..=max).contains(value), "{}", t.name)
                }
                TunableValue::Real { value, min, max } => {
                    assert!(*value >= min && *value <= max, "{}", t.name)
                }
                _ => {}
            }
        }
        let mut over = PlanParams::default();
        over.pivots = over.max_pivots() + 1;
        assert!(!over.problems().is_empty());
        let mut under = PlanParams::default();
        under.ga.population = MIN_POPULATION - 1;
        assert!(!under.problems().is_empty());
        // The concave re-search and its verifier are listed, at their validation limits.
        assert!(names.contains(&"max_plan_verifications") && names.contains(&"max_slices"));
        let mut p = PlanParams::default();
        for t in p.tunables() {
            match (t.name, t.value) {
                ("slices", TunableValue::Count { value, min, .. }) => *value = min - 1,
                ("max_plan_verifications", TunableValue::Count { value, min, .. }) => {
                    *value = min - 1
                }
                ("candidate_step_rel", TunableValue::Real { value, .. }) => *value = 0.0,
                _ => {}
            }
        }
        assert_eq!(p.problems().len(), 3, "{:?}", p.problems());
        let mut q = PlanParams::default();
        let min_max_slices = q
            .tunables()
            .into_iter()
            .find_map(|t| match (t.name, t.value) {
                ("max_slices", TunableValue::Count { min, .. }) => Some(min),
                _ => None,
            });
        assert_eq!(min_max_slices, Some(q.concave.verify.slices));
    }

    /// The 3D tunables: defaults inside their ranges, and the ranges are the limits of
    /// [`SpatialParams::problems`]: a count one below its minimum (or above a finite maximum)
    /// fails validation, the limit itself passes.
    #[test]
    fn spatial_tunables_are_the_validation_limits() {
        fn set(q: &mut SpatialParams, name: &str, v: usize) {
            for t in q.tunables() {
                if let (true, TunableValue::Count { value, .. }) = (t.name == name, t.value) {
                    *value = v;
                }
            }
        }
        let mut p = SpatialParams::default();
        let names: Vec<&str> = p.tunables().iter().map(|t| t.name).collect();
        assert!(names.contains(&"pivots") && names.contains(&"alpha"));
        assert!(names.contains(&"neighbours") && names.contains(&"solver"));
        let mut limits = Vec::new();
        for t in p.tunables() {
            match t.value {
                TunableValue::Count { value, min, max } => {
                    assert!((min..=max).contains(value), "{}", t.name);
                    limits.push((t.name, min, max));
                }
                TunableValue::Real { value, min, max } => {
                    assert!(*value >= min && *value <= max, "{}", t.name)
                }
                _ => {}
            }
        }
        // Four fingers at most, so that four pivots suffice.
        let base = SpatialParams {
            max_fingers: 4,
            ..SpatialParams::default()
        };
        for (name, min, max) in limits {
            let mut cases = vec![(min, true)];
            if min > 0 {
                cases.push((min - 1, false));
            }
            if max < usize::MAX {
                cases.extend([(max, true), (max + 1, false)]);
            }
            for (v, ok) in cases {
                let mut q = base.clone();
                set(&mut q, name, v);
                if name == "min_fingers" {
                    q.max_fingers = q.max_fingers.max(v);
                }
                assert_eq!(
                    q.problems().is_empty(),
                    ok,
                    "{name} = {v}: {:?}",
                    q.problems()
                );
            }
        }
    }

    #[test]
    fn choices_round_trip() {
        let mut s = SolverKind::Auto;
        for i in 0..s.options().len() {
            s.select(i);
            assert_eq!(s.selected(), i);
        }
        let mut t = TauRule::default();
        t.select(1);
        assert!(matches!(t, TauRule::Paper { px_per_unit: None }));
        t.select(0);
        assert_eq!(t, TauRule::default());
    }
}
