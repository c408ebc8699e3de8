//! The pocket re-search (DESIGN §4, 4; the paper's Fig. 6).
//!
//! 1. A hull finger whose contact lies farther than the on-object tolerance from the true
//!    outline touches air; it belongs to the pocket whose bridge is nearest to its contact.
//! 2. Each pocket offers candidates along its stretch of boundary at the candidate step, with
//!    the true normals (exact polygons: the edge's normal, a vertex's bisector; traced outlines:
//!    cloud points with their K-curvature normals).
//! 3. Every combination (one candidate per air finger, fingers sharing a pocket keep their CCW
//!    order along it) is scored by its scatter; those whose normals positively span the plane
//!    (closure, §2) are verified in order of increasing scatter (ties by candidate indices) —
//!    first translationally (one slice, cheap), then in SE(2) — and the first one certified
//!    caged on the true object is the result. Fingers on the object keep their pivots.

use super::pockets::{distance_to_ring, distance_to_segment, Pocket};
use super::ConcaveParams;
use crate::boundary::{BoundaryCloud, NormalEstimate};
use crate::kernel::{edge_normal, Vec2};
use crate::margin::{closure, scatter, ScatterKind};
use crate::verify::{Decision, Pose, Verifier, VerifyError};

/// A finger of the hull plan, as Algorithm 1 chose it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullFinger {
    /// Pivot index.
    pub pivot: usize,
    /// Contact on the hull.
    pub contact: Vec2,
    /// Hull normal.
    pub normal: Vec2,
    /// Finger centre.
    pub position: Vec2,
}

/// A candidate contact on a pocket's boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Contact on the true outline.
    pub contact: Vec2,
    /// True outward normal there.
    pub normal: Vec2,
    /// Finger centre (`contact + r · normal`).
    pub position: Vec2,
}

/// One finger after the re-search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResearchedFinger {
    /// The hull finger's pivot index.
    pub pivot: usize,
    /// Contact (on the true outline when `on_object`).
    pub contact: Vec2,
    /// Outward normal (the true one for a re-searched finger).
    pub normal: Vec2,
    /// Finger centre.
    pub position: Vec2,
    /// Where the hull plan put it.
    pub started_at: Vec2,
    /// Whether it moved into a pocket.
    pub researched: bool,
    /// Whether its contact lies on the true outline (within the on-object tolerance).
    pub on_object: bool,
    /// The pocket its hull contact bridged, if any.
    pub pocket: Option<usize>,
}

/// What became of one combination of candidates (the re-search's trace, the viewer's
/// candidate stage).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    /// Its normals do not positively span the plane (no equilibrium `Σ ω_i n_i = 0`, `ω_i > 0`).
    NotInEquilibrium,
    /// In equilibrium but never verified: the verifier cap was reached first, or a set of less
    /// scatter was certified.
    NotTried,
    /// A finger overlaps the true object at the planned pose.
    Collides,
    /// The translational verdict (rotation fixed, one slice) is not caged: it escapes by
    /// translating alone (`undecided` false) or is undecided. SE(2)-caged implies
    /// translation-caged, so no SE(2) verdict was spent.
    Translates {
        /// Whether the translational verdict was undecided rather than a certified escape.
        undecided: bool,
    },
    /// Certified escaping in SE(2) at `slices` orientation slices.
    Escapes {
        /// `M` of the verdict.
        slices: usize,
    },
    /// Neither side certified up to `slices` orientation slices.
    Undecided {
        /// The largest `M` tried.
        slices: usize,
    },
    /// Certified caged on the true object at `slices` slices: the plan's set (the first
    /// certified in least-scatter order, so no other set is ever certified and not chosen).
    Chosen {
        /// `M` of the certifying verdict.
        slices: usize,
    },
}

impl Fate {
    /// A word for it: `not in equilibrium`, `not tried`, `collides`, `translates`,
    /// `escapes`, `undecided` or `chosen`.
    pub fn name(&self) -> &'static str {
        match self {
            Fate::NotInEquilibrium => "not in equilibrium",
            Fate::NotTried => "not tried",
            Fate::Collides => "collides",
            Fate::Translates { undecided: false } => "escapes by translation",
            Fate::Translates { undecided: true } => "undecided by translation",
            Fate::Escapes { .. } => "escapes",
            Fate::Undecided { .. } => "undecided",
            Fate::Chosen { .. } => "certified caged, chosen",
        }
    }
}

/// One combination of candidates, as the re-search met it.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// For each movable finger ([`Research::movable`]), the index of its candidate in its
    /// pocket's list.
    pub choice: Vec<usize>,
    /// Scatter of the whole set with these candidates.
    pub scatter: f64,
    /// What became of it.
    pub fate: Fate,
    /// Whether it was verified again with refinement (`M` doubled, level by level, up to
    /// `verify.max_slices`).
    pub refined: bool,
    /// Its refinement calls (one per level it was verified at).
    pub refinement_calls: usize,
    /// Orientation slices its verdicts built (both graphs, every attempt): the work it cost.
    pub slices_built: usize,
}

/// What the re-search of one hull plan found.
#[derive(Clone, Debug, PartialEq)]
pub struct Research {
    /// The fingers, CCW: the certified set, or the hull fingers when none was certified.
    pub fingers: Vec<ResearchedFinger>,
    /// Scatter of `fingers`.
    pub scatter: f64,
    /// Whether `fingers` are certified caged on the true object (SE(2) verifier).
    pub certified: bool,
    /// Indices (into `fingers`) of the hull fingers that touch air.
    pub air: Vec<usize>,
    /// Indices (into `fingers`) of the air fingers that were re-searched (their pocket has
    /// candidates), in the order of [`Trial::choice`].
    pub movable: Vec<usize>,
    /// Combinations enumerated.
    pub combinations: usize,
    /// Of those, in equilibrium (normals positively span the plane).
    pub in_equilibrium: usize,
    /// Verifier calls made (translational and SE(2)).
    pub verifications: usize,
    /// Of those, SE(2) verdicts (refined ones included).
    pub se2_verifications: usize,
    /// Orientation slices built over every verdict (both graphs, every refinement).
    pub slices_built: usize,
    /// Whether the verifier cap stopped the search before every set in equilibrium was tried.
    pub capped: bool,
    /// Orientation slices `M` of the certifying verdict (0 when not certified).
    pub slices: usize,
    /// Every combination in the order the search met it: the sets in equilibrium by increasing
    /// scatter (ties by candidate indices), then the others in enumeration order.
    pub trials: Vec<Trial>,
    /// Why nothing was certified (absent when certified).
    pub note: Option<String>,
}

/// What the re-search needs of one plan.
pub struct Context<'a, 'v> {
    /// The true boundary with its normals.
    pub cloud: &'a BoundaryCloud,
    /// The pockets.
    pub pockets: &'a [Pocket],
    /// Candidates of each pocket.
    pub candidates: &'a [Vec<Candidate>],
    /// The verifier on the true object (its `max_slices` is the second pass's refinement
    /// limit; the first pass stays at its `slices`).
    pub verifier: &'a mut Verifier<'v>,
    /// Distance within which a contact counts as on the outline.
    pub tolerance: f64,
    /// Scatter to minimise.
    pub scatter: ScatterKind,
    /// Verifier calls this re-search may still make (what is left of the plan's
    /// `max_plan_verifications`).
    pub budget: usize,
    /// Verifier slices this re-search may still build (the smaller of `max_research_slices`
    /// and what is left of the plan's `max_plan_slices`).
    pub slice_budget: usize,
}

/// The candidates along `pocket` at arc-length `step` from its start (its end included), for
/// fingers of radius `r`.
pub fn pocket_candidates(
    pocket: &Pocket,
    estimate: NormalEstimate,
    step: f64,
    r: f64,
) -> Vec<Candidate> {
    let pts = &pocket.boundary;
    let make = |contact: Vec2, normal: Vec2| Candidate {
        contact,
        normal,
        position: contact + normal * r,
    };
    let mut out = Vec::new();
    if pts.len() < 2 || step.is_nan() || step <= 0.0 {
        return out;
    }
    let exact = matches!(estimate, NormalEstimate::Exact);
    let mut next = 0.0; // arc length of the next sample
    let mut walked = 0.0;
    for i in 0..pts.len() - 1 {
        let (a, b) = (pts[i], pts[i + 1]);
        let len = (b - a).norm();
        if len <= 0.0 {
            continue;
        }
        if exact {
            while next <= walked + len {
                let t = (next - walked) / len;
                if t <= 0.0 {
                    out.push(make(a, pocket.normals[i]));
                } else if t >= 1.0 {
                    break;
                } else {
                    out.push(make(a + (b - a) * t, edge_normal(a, b)));
                }
                next += step;
            }
        } else if walked >= next {
            out.push(make(a, pocket.normals[i]));
            next = walked + step;
        }
        walked += len;
    }
    let last = pts.len() - 1;
    let end = make(pts[last], pocket.normals[last]);
    if out.last().is_none_or(|c| c.contact != end.contact) {
        out.push(end);
    }
    out
}

/// Re-searches the hull plan `hull` (fingers CCW) on the pockets and certifies on the true
/// object at the planned pose.
pub fn research(
    ctx: &mut Context<'_, '_>,
    hull: &[HullFinger],
    params: &ConcaveParams,
) -> Research {
    let ring = &ctx.cloud.points;
    let mut fingers: Vec<ResearchedFinger> = hull
        .iter()
        .map(|f| {
            let on = distance_to_ring(ring, f.contact) <= ctx.tolerance;
            let pocket = if on {
                None
            } else {
                (0..ctx.pockets.len()).min_by(|&a, &b| {
                    let d = |k: usize| {
                        let [p, q] = ctx.pockets[k].bridge;
                        distance_to_segment(f.contact, p, q)
                    };
                    d(a).total_cmp(&d(b))
                })
            };
            ResearchedFinger {
                pivot: f.pivot,
                contact: f.contact,
                normal: f.normal,
                position: f.position,
                started_at: f.position,
                researched: false,
                on_object: on,
                pocket,
            }
        })
        .collect();
    let air: Vec<usize> = (0..fingers.len())
        .filter(|&k| !fingers[k].on_object)
        .collect();
    // Air fingers that can move (their pocket has candidates), sorted so that fingers sharing a
    // pocket follow its stretch (by where their contact projects on the bridge).
    let mut movable: Vec<usize> = air
        .iter()
        .copied()
        .filter(|&k| {
            fingers[k]
                .pocket
                .is_some_and(|p| !ctx.candidates[p].is_empty())
        })
        .collect();
    let along = |k: usize| {
        let p = fingers[k].pocket.expect("movable fingers have a pocket");
        let [a, b] = ctx.pockets[p].bridge;
        (fingers[k].contact - a).dot(&(b - a))
    };
    movable.sort_by(|&x, &y| {
        fingers[x]
            .pocket
            .cmp(&fingers[y].pocket)
            .then(along(x).total_cmp(&along(y)))
    });
    // Thin the candidate lists evenly when the product is too large.
    let sizes: Vec<usize> = movable
        .iter()
        .map(|&k| ctx.candidates[fingers[k].pocket.expect("pocket")].len())
        .collect();
    let product: f64 = sizes.iter().map(|&s| s as f64).product();
    let stride = if movable.is_empty() || product <= params.max_combinations as f64 {
        1
    } else {
        let s = (product / params.max_combinations.max(1) as f64).powf(1.0 / movable.len() as f64);
        s.ceil().max(1.0) as usize
    };
    let lists: Vec<Vec<usize>> = sizes
        .iter()
        .map(|&s| (0..s).step_by(stride).collect())
        .collect();
    // Enumerate (odometer over the lists), keep the combinations in equilibrium.
    let mut scored: Vec<(f64, Vec<usize>)> = Vec::new();
    let mut rejected: Vec<Trial> = Vec::new();
    let mut combinations = 0usize;
    let mut digits = vec![0usize; movable.len()];
    let mut positions: Vec<Vec2> = fingers.iter().map(|f| f.position).collect();
    let mut normals: Vec<Vec2> = fingers.iter().map(|f| f.normal).collect();
    'enumerate: loop {
        let choice: Vec<usize> = digits.iter().zip(&lists).map(|(&d, l)| l[d]).collect();
        let ordered = (1..movable.len()).all(|j| {
            fingers[movable[j]].pocket != fingers[movable[j - 1]].pocket
                || choice[j] > choice[j - 1]
        });
        if ordered {
            combinations += 1;
            for (j, &k) in movable.iter().enumerate() {
                let c = &ctx.candidates[fingers[k].pocket.expect("pocket")][choice[j]];
                positions[k] = c.position;
                normals[k] = c.normal;
            }
            let s = scatter(&positions, ctx.scatter);
            if closure(&normals) {
                scored.push((s, choice));
            } else {
                rejected.push(Trial {
                    choice,
                    scatter: s,
                    fate: Fate::NotInEquilibrium,
                    refined: false,
                    refinement_calls: 0,
                    slices_built: 0,
                });
            }
        }
        // Next combination.
        let mut j = 0;
        loop {
            if j == digits.len() {
                break 'enumerate;
            }
            digits[j] += 1;
            if digits[j] < lists[j].len() {
                break;
            }
            digits[j] = 0;
            j += 1;
        }
    }
    let in_equilibrium = scored.len();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    let mut trials: Vec<Trial> = scored
        .into_iter()
        .map(|(scatter, choice)| Trial {
            choice,
            scatter,
            fate: Fate::NotTried,
            refined: false,
            refinement_calls: 0,
            slices_built: 0,
        })
        .collect();
    let cap = params.max_verifications.min(ctx.budget);
    let mut verifications = 0usize;
    let mut se2 = 0usize;
    let mut slices_built = 0usize;
    let mut capped = false;
    let start = Pose::default();
    let mut certified: Option<usize> = None;
    let mut slices = 0;
    let mut undecided: Vec<usize> = Vec::new();
    let place = |positions: &mut Vec<Vec2>, choice: &[usize]| {
        for (j, &k) in movable.iter().enumerate() {
            positions[k] = ctx.candidates[fingers[k].pocket.expect("pocket")][choice[j]].position;
        }
    };
    // First pass at `verify.slices`, least scatter first: the translational verdict (one slice,
    // a necessary condition: an SE(2) cage is a translational one), then the SE(2) one. The call
    // cap is checked before each set (a set's two calls are never split); the slice cap binds
    // inside a call too (the verifier stops building slices when it runs out, the set counts
    // as undecided and the search stops).
    for (i, trial) in trials.iter_mut().enumerate() {
        if verifications >= cap || slices_built >= ctx.slice_budget {
            capped = true;
            break;
        }
        place(&mut positions, &trial.choice);
        verifications += 1;
        let left = ctx.slice_budget - slices_built;
        let max = ctx.verifier.params().max_slices;
        let t = ctx
            .verifier
            .decide_budgeted(&positions, start, true, max, left);
        if let Ok(d) = &t {
            slices_built += d.stats.slices_built;
            trial.slices_built += d.stats.slices_built;
        }
        if matches!(t, Err(VerifyError::SliceBudget)) {
            (slices_built, capped) = (ctx.slice_budget, true);
            trial.fate = Fate::Translates { undecided: true };
            break;
        }
        match t.map(|d| d.decision) {
            Ok(Decision::Caged) => {}
            Ok(Decision::Collides) => {
                trial.fate = Fate::Collides;
                continue;
            }
            Ok(Decision::Undecided) => {
                trial.fate = Fate::Translates { undecided: true };
                continue;
            }
            Ok(Decision::Escapes) => {
                trial.fate = Fate::Translates { undecided: false };
                continue;
            }
            Err(_) => {
                trial.fate = Fate::Translates { undecided: true };
                continue;
            }
        }
        verifications += 1;
        se2 += 1;
        let first = ctx.verifier.params().slices;
        let left = ctx.slice_budget.saturating_sub(slices_built);
        match ctx
            .verifier
            .decide_budgeted(&positions, start, false, first, left)
        {
            Ok(d) => {
                slices_built += d.stats.slices_built;
                trial.slices_built += d.stats.slices_built;
                match d.decision {
                    Decision::Caged => {
                        trial.fate = Fate::Chosen { slices: d.slices };
                        certified = Some(i);
                        slices = d.slices;
                        break;
                    }
                    Decision::Undecided => {
                        trial.fate = Fate::Undecided { slices: d.slices };
                        undecided.push(i);
                    }
                    Decision::Escapes => trial.fate = Fate::Escapes { slices: d.slices },
                    Decision::Collides => trial.fate = Fate::Collides,
                }
            }
            Err(VerifyError::SliceBudget) => {
                (slices_built, capped) = (ctx.slice_budget, true);
                trial.fate = Fate::Undecided { slices: 0 };
                break;
            }
            Err(_) => trial.fate = Fate::Undecided { slices: 0 },
        }
    }
    // Second pass: the least-scatter undecided sets, refined level by level (all of them at
    // 2M, then those still undecided at 4M, … up to `verify.max_slices`), least scatter first
    // at each level: the first set certified at the coarsest level that certifies any is the
    // plan. Each attempt is the one a refinement from M would make (the same grid and
    // verdicts); level by level, a set undecided at every level does not hold up one that
    // would certify at the next.
    if certified.is_none() {
        let mut live: Vec<usize> = undecided
            .into_iter()
            .take(params.refine_undecided)
            .collect();
        let (first, max) = (
            ctx.verifier.params().slices,
            ctx.verifier.params().max_slices,
        );
        let mut m = 2 * first;
        'levels: while m <= max && !live.is_empty() {
            let mut still = Vec::new();
            for &i in &live {
                if verifications >= ctx.budget || slices_built >= ctx.slice_budget {
                    capped = true;
                    break 'levels;
                }
                let trial = &mut trials[i];
                place(&mut positions, &trial.choice);
                verifications += 1;
                se2 += 1;
                trial.refined = true;
                trial.refinement_calls += 1;
                let left = ctx.slice_budget - slices_built;
                let d = match ctx.verifier.decide_at(&positions, start, m, left) {
                    // The verifier stopped with exactly the slices it had left built.
                    Err(VerifyError::SliceBudget) => {
                        (slices_built, capped) = (ctx.slice_budget, true);
                        break 'levels;
                    }
                    Err(_) => continue,
                    Ok(d) => d,
                };
                slices_built += d.stats.slices_built;
                trial.slices_built += d.stats.slices_built;
                trial.fate = match d.decision {
                    Decision::Caged => Fate::Chosen { slices: d.slices },
                    Decision::Escapes => Fate::Escapes { slices: d.slices },
                    Decision::Collides => Fate::Collides,
                    Decision::Undecided => Fate::Undecided { slices: d.slices },
                };
                match d.decision {
                    Decision::Caged => {
                        certified = Some(i);
                        slices = d.slices;
                        break 'levels;
                    }
                    Decision::Undecided => still.push(i),
                    Decision::Escapes | Decision::Collides => {}
                }
            }
            live = still;
            m *= 2;
        }
    }
    let chosen = certified.map(|i| (trials[i].scatter, trials[i].choice.clone()));
    trials.extend(rejected);
    let stats = Stats {
        combinations,
        in_equilibrium,
        verifications,
        se2,
        slices_built,
        capped,
    };
    match chosen {
        Some((s, choice)) => {
            for (j, &k) in movable.iter().enumerate() {
                let c = ctx.candidates[fingers[k].pocket.expect("pocket")][choice[j]];
                let f = &mut fingers[k];
                f.contact = c.contact;
                f.normal = c.normal;
                f.position = c.position;
                f.researched = true;
                f.on_object = true;
            }
            stats.into_research(fingers, s, true, air, movable, slices, trials, None)
        }
        None => {
            let pos: Vec<Vec2> = fingers.iter().map(|f| f.position).collect();
            let touching = if air.is_empty() {
                "every finger touches the object".to_string()
            } else {
                format!(
                    "finger{} {} touch{} air",
                    if air.len() == 1 { "" } else { "s" },
                    air.iter()
                        .map(|k| k.to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                    if air.len() == 1 { "es" } else { "" }
                )
            };
            let tried = trials
                .iter()
                .filter(|t| !matches!(t.fate, Fate::NotTried | Fate::NotInEquilibrium))
                .count();
            let why = if in_equilibrium == 0 {
                format!("none of {combinations} re-searched sets is in equilibrium")
            } else if capped {
                format!(
                    "verifier cap reached after {tried} of the {in_equilibrium} re-searched \
                     sets in equilibrium ({verifications} verifier calls, {slices_built} \
                     slices), none certified caged on the true object"
                )
            } else {
                format!(
                    "none of the {in_equilibrium} re-searched sets in equilibrium \
                     ({verifications} verifier calls) is certified caged on the true object"
                )
            };
            let note = Some(format!("{touching}; {why}"));
            let s = scatter(&pos, ctx.scatter);
            stats.into_research(fingers, s, false, air, movable, 0, trials, note)
        }
    }
}

/// The counters of one re-search.
struct Stats {
    combinations: usize,
    in_equilibrium: usize,
    verifications: usize,
    se2: usize,
    slices_built: usize,
    capped: bool,
}

impl Stats {
    #[allow(clippy::too_many_arguments)]
    fn into_research(
        self,
        fingers: Vec<ResearchedFinger>,
        scatter: f64,
        certified: bool,
        air: Vec<usize>,
        movable: Vec<usize>,
        slices: usize,
        trials: Vec<Trial>,
        note: Option<String>,
    ) -> Research {
        Research {
            fingers,
            scatter,
            certified,
            air,
            movable,
            combinations: self.combinations,
            in_equilibrium: self.in_equilibrium,
            verifications: self.verifications,
            se2_verifications: self.se2,
            slices_built: self.slices_built,
            capped: self.capped,
            slices,
            trials,
            note,
        }
    }
}
