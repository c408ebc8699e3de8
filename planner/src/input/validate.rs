//! Outline validation: finite coordinates, at least three distinct points, non-zero area,
//! no self-intersection; the result is normalised to counter-clockwise order.

use super::{InputError, Problem};
use crate::kernel::{bbox_diagonal, segments_intersect, signed_area, Vec2};
use std::path::Path;

/// Validates a closed ring of points and returns it counter-clockwise, without consecutive
/// repeats or a closing repeat of the first point, keeping the first input vertex first.
///
/// All problems are collected before returning, so a user fixes a file in one go.
pub fn validate_ring(path: &Path, points: &[Vec2]) -> Result<Vec<Vec2>, InputError> {
    let mut problems = Vec::new();
    for (index, p) in points.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite()) {
            problems.push(Problem::NonFinite { index });
        }
    }
    if !problems.is_empty() {
        return Err(invalid(path, problems));
    }
    let ring = dedup_ring(points);
    if ring.len() < 3 {
        return Err(invalid(
            path,
            vec![Problem::TooFewPoints { found: ring.len() }],
        ));
    }
    let area = signed_area(&ring);
    let scale = bbox_diagonal(&ring);
    if area.abs() <= crate::kernel::ZERO_AREA_REL_TOL * scale * scale {
        problems.push(Problem::ZeroArea);
    }
    if let Some((first, second)) = first_self_intersection(&ring) {
        problems.push(Problem::SelfIntersection { first, second });
    }
    if !problems.is_empty() {
        return Err(invalid(path, problems));
    }
    Ok(if area < 0.0 {
        reversed_keep_first(ring)
    } else {
        ring
    })
}

fn invalid(path: &Path, problems: Vec<Problem>) -> InputError {
    InputError::Invalid {
        path: path.to_path_buf(),
        problems,
    }
}

/// Removes consecutive repeats and a closing repeat of the first point.
fn dedup_ring(points: &[Vec2]) -> Vec<Vec2> {
    let mut ring: Vec<Vec2> = Vec::with_capacity(points.len());
    for &p in points {
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
}

/// `[v0, v1, …, vk]` in the other orientation, still starting at `v0`: `[v0, vk, …, v1]`.
pub(crate) fn reversed_keep_first(mut ring: Vec<Vec2>) -> Vec<Vec2> {
    ring[1..].reverse();
    ring
}

/// The first pair of non-adjacent edges that intersect, by a sweep over x-sorted edges
/// (`O(n log n + k)` for `k` overlapping x-ranges).
fn first_self_intersection(ring: &[Vec2]) -> Option<(usize, usize)> {
    let n = ring.len();
    let edge = |i: usize| (ring[i], ring[(i + 1) % n]);
    let mut order: Vec<usize> = (0..n).collect();
    let lo = |i: usize| ring[i].x.min(ring[(i + 1) % n].x);
    let hi = |i: usize| ring[i].x.max(ring[(i + 1) % n].x);
    order.sort_by(|&a, &b| lo(a).total_cmp(&lo(b)).then(a.cmp(&b)));
    let mut found: Option<(usize, usize)> = None;
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        active.retain(|&j| hi(j) >= lo(i));
        let (a0, a1) = edge(i);
        for &j in &active {
            let adjacent = (i + 1) % n == j || (j + 1) % n == i;
            if adjacent {
                // Adjacent edges share a vertex; they meet elsewhere only when one folds back.
                let (shared, p, q) = if (i + 1) % n == j {
                    (a1, a0, ring[(j + 1) % n])
                } else {
                    (a0, a1, ring[j])
                };
                if crate::kernel::orient2d(p, shared, q) == 0.0
                    && (p - shared).dot(&(q - shared)) > 0.0
                {
                    found = min_pair(found, i, j);
                }
                continue;
            }
            let (b0, b1) = edge(j);
            if segments_intersect(a0, a1, b0, b1) {
                found = min_pair(found, i, j);
            }
        }
        active.push(i);
    }
    found
}

fn min_pair(found: Option<(usize, usize)>, i: usize, j: usize) -> Option<(usize, usize)> {
    let p = (i.min(j), i.max(j));
    Some(match found {
        Some(f) if f <= p => f,
        _ => p,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn cw_input_becomes_ccw_with_first_vertex_kept() {
        let cw = [v(0., 0.), v(0., 1.), v(1., 1.), v(1., 0.)];
        let ring = validate_ring(Path::new("t"), &cw).unwrap();
        assert_eq!(ring[0], v(0., 0.));
        assert!(signed_area(&ring) > 0.0);
        assert_eq!(ring, vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)]);
    }

    #[test]
    fn bowtie_is_self_intersecting() {
        let bow = [v(0., 0.), v(1., 1.), v(1., 0.), v(0., 1.)];
        let err = validate_ring(Path::new("bow.json"), &bow).unwrap_err();
        assert!(err.to_string().contains("self-intersecting"), "{err}");
    }

    #[test]
    fn every_problem_is_reported() {
        let err =
            validate_ring(Path::new("t"), &[v(0., f64::NAN), v(f64::INFINITY, 0.)]).unwrap_err();
        match err {
            InputError::Invalid { problems, .. } => assert_eq!(problems.len(), 2),
            other => panic!("{other}"),
        }
    }

    #[test]
    fn repeats_and_closing_point_are_dropped() {
        let pts = [v(0., 0.), v(0., 0.), v(1., 0.), v(1., 1.), v(0., 0.)];
        assert_eq!(validate_ring(Path::new("t"), &pts).unwrap().len(), 3);
        let err = validate_ring(Path::new("t"), &[v(0., 0.), v(1., 1.), v(2., 2.)]).unwrap_err();
        assert!(err.to_string().contains("zero area"));
    }
}
