//! Teaching mode: fingers that can be dragged along (or off) the boundary, with their CC
//! regions, margins and closure recomputed by the planner ([`PlanGeometry::new`], which calls
//! [`caging_planner::margin::evaluate_positions`]) on every drag event, and a verdict in words.

use super::analysis::Analysis;
use caging_planner::hull::RoundedConvex;
use caging_planner::kernel::Vec2;
use caging_planner::pivots::BoundaryWalk;
use caging_planner::plan::PlanGeometry;
use caging_planner::search::MinScatter;

/// One finger of the shown configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Finger {
    /// Finger centre.
    pub position: Vec2,
    /// Outward normal at its contact (of the nearest boundary point when off the boundary).
    pub normal: Vec2,
    /// Arc length of its contact along the hull walk (orders the fingers CCW).
    pub arc: f64,
    /// The pivot it sits on, if it has not been dragged.
    pub pivot: Option<usize>,
    /// Whether it touches the boundary (dragged fingers may leave it).
    pub on_boundary: bool,
}

/// Where the shown fingers came from.
#[derive(Clone, Debug, PartialEq)]
pub enum FingerSource {
    /// The plan of Algorithm 1.
    Plan,
    /// A row of the candidate table.
    Candidate(usize),
    /// Moved by hand.
    Dragged,
}

/// The shown finger configuration and its geometry.
#[derive(Clone, Debug)]
pub struct Fingers {
    /// Fingers in CCW order.
    pub list: Vec<Finger>,
    /// CC regions, breaking segments and the evaluation, from the planner.
    pub geometry: PlanGeometry,
    /// Origin.
    pub source: FingerSource,
}

/// Whether the shown configuration is a cage, in words.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Closure and every neighbour pair's C-obstacles overlap.
    Caged {
        /// Breaking margin `b`.
        margin: f64,
        /// The limiting neighbour pair (finger indices).
        pair: (usize, usize),
    },
    /// The normals do not positively span the plane.
    NoClosure,
    /// A neighbour pair's C-obstacles separated (negative or zero slack).
    Separated {
        /// The pair (finger indices).
        pair: (usize, usize),
        /// Its slack.
        slack: f64,
    },
}

impl Verdict {
    /// The sentence the info panel shows.
    pub fn sentence(&self, units: &str) -> String {
        match self {
            Verdict::Caged { margin, pair } => format!(
                "Caged (translational model, on the convex hull): the hull can be displaced by up to b = {margin:.6} {units} in any direction without escaping; \
                 fingers {} and {} are the limiting pair. The verify stage certifies the true object with rotations.",
                pair.0, pair.1
            ),
            Verdict::NoClosure => "Cage broken: no closure. The finger normals no longer positively span the plane \
                 (two consecutive normal directions are 180° or more apart), so the object can slide out through that gap."
                .into(),
            Verdict::Separated { pair, slack } => format!(
                "Cage broken: neighbours {} and {} separated. Their CC regions no longer overlap (slack {slack:.6} {units}), \
                 so the object can pass between them.",
                pair.0, pair.1
            ),
        }
    }
}

impl Fingers {
    /// The plan's fingers, if caged.
    pub fn of_plan(a: &Analysis) -> Option<Self> {
        let plan = a.report.plan()?;
        let pivots: Vec<usize> = plan.fingers.iter().map(|f| f.pivot).collect();
        Some(Self::of_pivots(a, &pivots, FingerSource::Plan))
    }

    /// Fingers on pivot indices (increasing: CCW).
    pub fn of_pivots(a: &Analysis, pivots: &[usize], source: FingerSource) -> Self {
        let list = pivots
            .iter()
            .map(|&i| {
                let p = &a.report.pivots.list[i];
                Finger {
                    position: p.position,
                    normal: p.normal,
                    arc: a.walk.project(p.contact),
                    pivot: Some(i),
                    on_boundary: true,
                }
            })
            .collect();
        let mut f = Self {
            list,
            geometry: empty_geometry(),
            source,
        };
        f.sort_ccw(0);
        f.update(a);
        f
    }

    /// A candidate row's fingers.
    pub fn of_candidate(a: &Analysis, c: &MinScatter, row: usize) -> Self {
        Self::of_pivots(a, &c.fingers, FingerSource::Candidate(row))
    }

    /// Number of fingers.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether there is no finger.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Moves finger `k` to `world` (projected onto the boundary when `snap`), re-sorts the
    /// fingers CCW and recomputes the geometry; returns the finger's new index.
    pub fn drag_to(&mut self, a: &Analysis, k: usize, world: Vec2, snap: bool) -> usize {
        let r = a.report.pivots.finger_radius;
        let finger = drag_position(&a.walk, &a.report.convexified.hull, r, world, snap);
        self.list[k] = finger;
        self.source = FingerSource::Dragged;
        let k = self.sort_ccw(k);
        self.update(a);
        k
    }

    /// Sorts by arc length; returns the new index of finger `k`.
    fn sort_ccw(&mut self, k: usize) -> usize {
        let mut idx: Vec<usize> = (0..self.list.len()).collect();
        idx.sort_by(|&x, &y| self.list[x].arc.total_cmp(&self.list[y].arc));
        let list = idx.iter().map(|&i| self.list[i].clone()).collect();
        self.list = list;
        idx.iter().position(|&i| i == k).unwrap_or(0)
    }

    /// Recomputes CC regions, segments and margins with the planner.
    pub fn update(&mut self, a: &Analysis) {
        let pos: Vec<Vec2> = self.list.iter().map(|f| f.position).collect();
        let nor: Vec<Vec2> = self.list.iter().map(|f| f.normal).collect();
        let r = a.report.pivots.finger_radius;
        self.geometry = PlanGeometry::new(
            &a.report.difference_body,
            &pos,
            &nor,
            r,
            a.report.params.scatter,
        );
    }

    /// The verdict of the current configuration.
    pub fn verdict(&self) -> Verdict {
        let e = &self.geometry.evaluation;
        let n = self.list.len();
        let k = e.limiting_pair;
        let pair = (k, (k + 1) % n.max(1));
        if !e.closure {
            return Verdict::NoClosure;
        }
        let slack = e.pair_slacks.get(k).copied().unwrap_or(f64::NEG_INFINITY);
        if slack <= 0.0 {
            Verdict::Separated { pair, slack }
        } else {
            Verdict::Caged {
                margin: e.margin.unwrap_or(slack),
                pair,
            }
        }
    }
}

/// Where a finger dragged to `world` goes: its contact is the nearest point of the hull; on the
/// boundary (`snap`) its centre is the contact offset by the radius; off it (`!snap`) it stays
/// at `world` with the nearest point's normal, unless `world` is inside the object (grown by
/// the radius), where it cannot be.
pub fn drag_position(
    walk: &BoundaryWalk,
    hull: &RoundedConvex,
    finger_radius: f64,
    world: Vec2,
    snap: bool,
) -> Finger {
    let s = walk.project(world);
    let (contact, normal, _) = walk.at(s);
    let on = contact + normal * finger_radius;
    let inside = hull.depth(world) + finger_radius >= 0.0;
    let on_boundary = snap || inside;
    let position = if on_boundary { on } else { world };
    Finger {
        position,
        normal,
        arc: s,
        pivot: None,
        on_boundary,
    }
}

fn empty_geometry() -> PlanGeometry {
    PlanGeometry {
        fingers: Vec::new(),
        normals: Vec::new(),
        finger_radius: 0.0,
        cc: Vec::new(),
        segments: Vec::new(),
        evaluation: caging_planner::margin::SetEvaluation {
            finger_margins: Vec::new(),
            pair_slacks: Vec::new(),
            closure: false,
            margin: None,
            limiting_pair: 0,
            scatter: 0.0,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viewer::analysis::analyse;
    use caging_planner::input::builtin;
    use caging_planner::plan::PlanParams;

    #[test]
    fn dragging_on_the_square_follows_the_planner() {
        // The square's best 4-finger cage is the side midpoints with margin L/2 = 0.05.
        let a = analyse(&builtin::rectangle(), &PlanParams::default(), None).unwrap();
        let mut f = Fingers::of_plan(&a).unwrap();
        assert!(matches!(f.verdict(), Verdict::Caged { .. }));
        let before = f.geometry.evaluation.margin.unwrap();
        assert!((before - 0.05).abs() < 1e-12);
        // Slide finger 0 along its side: the margin falls.
        let p = f.list[0].position;
        let k = f.drag_to(&a, 0, p + Vec2::new(0.03, 0.0) + Vec2::new(0.0, 0.03), true);
        assert!(f.list[k].on_boundary);
        assert!(f.geometry.evaluation.margin.unwrap() < before);
        // Off the boundary (no snap) the finger stays where it is put.
        let far = Vec2::new(0.5, 0.5);
        let k = f.drag_to(&a, k, far, false);
        assert_eq!(f.list[k].position, far);
        assert!(!f.list[k].on_boundary);
    }

    #[test]
    fn fingers_bunched_on_one_side_have_no_closure() {
        let a = analyse(&builtin::rectangle(), &PlanParams::default(), None).unwrap();
        let f = Fingers::of_pivots(&a, &[1, 3, 5, 7], FingerSource::Plan);
        assert_eq!(f.verdict(), Verdict::NoClosure);
        assert!(f.verdict().sentence("m").contains("no closure"));
    }
}
