//! Convexification (paper §5, DESIGN §4): Douglas–Peucker simplification of the boundary cloud,
//! its convex hull, and the convexity test (solidity = object area / hull area).
//!
//! Planning always runs on the hull: for a convex target the hull is the object (up to pixel
//! noise), and for a concave one Algorithm 1 plans on it first, as the paper does.

use crate::boundary::BoundaryCloud;
use crate::hull::{convex_hull, RoundedConvex};
use crate::input::{Outline, Shape};
use crate::kernel::{bbox_diagonal, closest_on_segment, Vec2};
use serde::{Deserialize, Serialize};

/// Parameters of convexification.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ConvexifyParams {
    /// Douglas–Peucker tolerance for traced (pixel) outlines, in pixels (default 1.0: removes
    /// the staircase of the pixel grid, keeps real corners).
    pub traced_epsilon_px: f64,
    /// Douglas–Peucker tolerance for exact polygons, relative to the bounding-box diagonal
    /// (default 0: exact geometry is planned as given).
    pub polygon_epsilon_rel: f64,
    /// Smallest solidity (area / hull area) for which a target counts as convex (default 0.9).
    pub min_solidity: f64,
}

impl Default for ConvexifyParams {
    fn default() -> Self {
        Self {
            traced_epsilon_px: 1.0,
            polygon_epsilon_rel: 0.0,
            min_solidity: 0.9,
        }
    }
}

/// The convexification stage's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Convexified {
    /// The simplified boundary (Douglas–Peucker), CCW.
    pub simplified: Vec<Vec2>,
    /// The planning body: the hull of the simplified boundary (a disc for circles).
    pub hull: RoundedConvex,
    /// Object area / hull area.
    pub solidity: f64,
    /// Whether the target counts as convex (`solidity ≥ min_solidity`).
    pub convex: bool,
}

/// Convexifies the boundary: simplification, hull and solidity.
pub fn convexify(shape: &Shape, cloud: &BoundaryCloud, params: &ConvexifyParams) -> Convexified {
    match shape.outline() {
        Outline::Circle { center, radius } => Convexified {
            simplified: cloud.points.clone(),
            hull: RoundedConvex::disc(*center, *radius),
            solidity: 1.0,
            convex: true,
        },
        Outline::Polygon { traced, .. } => {
            let eps = if *traced {
                params.traced_epsilon_px
            } else {
                params.polygon_epsilon_rel * bbox_diagonal(&cloud.points)
            };
            let simplified = douglas_peucker_ring(&cloud.points, eps);
            let core = convex_hull(&simplified);
            let hull_area = crate::kernel::signed_area(&core);
            let solidity = (shape.area() / hull_area).min(1.0);
            Convexified {
                simplified,
                hull: RoundedConvex::polygon(core),
                solidity,
                convex: solidity >= params.min_solidity,
            }
        }
    }
}

/// Douglas–Peucker simplification of a closed ring: keeps vertex 0 and the vertex farthest
/// from it, then recursively every vertex farther than `epsilon` from its chord.
pub fn douglas_peucker_ring(ring: &[Vec2], epsilon: f64) -> Vec<Vec2> {
    let n = ring.len();
    if epsilon <= 0.0 || n <= 3 {
        return ring.to_vec();
    }
    let far = (1..n)
        .max_by(|&a, &b| {
            (ring[a] - ring[0])
                .norm_squared()
                .total_cmp(&(ring[b] - ring[0]).norm_squared())
        })
        .expect("ring has points");
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[far] = true;
    mark(ring, 0, far, epsilon, &mut keep);
    mark_wrap(ring, far, epsilon, &mut keep);
    let out: Vec<Vec2> = (0..n).filter(|&i| keep[i]).map(|i| ring[i]).collect();
    if out.len() < 3 {
        ring.to_vec()
    } else {
        out
    }
}

fn mark(ring: &[Vec2], a: usize, b: usize, eps: f64, keep: &mut [bool]) {
    let mut stack = vec![(a, b)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (pa, pb) = (ring[a], ring[b]);
        let (k, d) = (a + 1..b)
            .map(|k| (k, (ring[k] - closest_on_segment(ring[k], pa, pb)).norm()))
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .expect("non-empty range");
        if d > eps {
            keep[k] = true;
            stack.push((a, k));
            stack.push((k, b));
        }
    }
}

/// The closing chain `far → … → n−1 → 0`, by walking a rotated copy.
fn mark_wrap(ring: &[Vec2], far: usize, eps: f64, keep: &mut [bool]) {
    let n = ring.len();
    let chain: Vec<Vec2> = (far..=n).map(|i| ring[i % n]).collect();
    let mut sub = vec![false; chain.len()];
    mark(&chain, 0, chain.len() - 1, eps, &mut sub);
    for (k, &kept) in sub.iter().enumerate() {
        if kept {
            keep[(far + k) % n] = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staircase_collapses_to_its_corners() {
        let mut ring = Vec::new();
        for x in 0..10 {
            ring.push(Vec2::new(x as f64, 0.0));
        }
        for y in 0..10 {
            ring.push(Vec2::new(10.0, y as f64));
        }
        for x in (1..=10).rev() {
            ring.push(Vec2::new(x as f64, 10.0));
        }
        for y in (1..=10).rev() {
            ring.push(Vec2::new(0.0, y as f64));
        }
        let s = douglas_peucker_ring(&ring, 0.5);
        assert_eq!(s.len(), 4, "{s:?}");
    }
}
