//! Margins of a spatial finger set (DESIGN §11; paper §4, Lemma 2).
//!
//! For fingers `F` (pivot indices) with centres `p_l` and normals `n_l`:
//! 1. adjacency: the finger hull ([`super::adjacency`]); a degenerate set has no margin;
//! 2. closure: the normals positively span space, else no margin;
//! 3. triangulation: each hull facet with more than three fingers is triangulated to maximise
//!    its least triple depth (interval dynamic programme; ties to the first split), so the
//!    margin does not depend on an arbitrary diagonal;
//! 4. triple depths `t(i, j, k)` of the faces ([`super::depth`]); certified margin
//!    `b(F) = min_faces t`, *given* the certificate: `b` above the tolerance and a non-zero
//!    winding number of the surface of [`super::certificate`];
//! 5. the paper's pairwise margin `b_pair(F) = min` over triangulated hull edges of the pair
//!    slack `e(i, j)` ([`super::difference`]); `b ≤ b_pair / 2` always (two obstacles' deepest
//!    ball has radius at most half the slack);
//! 6. scatter: the total length of the finger hull's (geometric) edges.
//!
//! [`SpatialProblem::score`] is the searches' fast path (cached depths, pairwise margin
//! skipped, optional early exit below a floor); [`SpatialProblem::evaluate`] computes every
//! number for the report.

use super::adjacency::{closure_depth, finger_hull, FingerHull};
use super::certificate::{surface, winding_number};
use super::depth::{deepest, Deepest, DepthMethod};
use super::difference::DifferenceBody;
pub use super::evaluation::{EdgeDepth, FaceDepth, Score, SetEvaluation3, Verdict};
use super::pivots::Pivot3;
use super::polytope::Polytope;
use super::Vec3;
use crate::kernel::{ANGLE_TOL, SCATTER_REL_TOL, SPATIAL_PLANE_REL_TOL};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Mutex, MutexGuard, OnceLock};

/// A multiplicative hasher for the integer cache keys (FxHash's constant).
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(u64::from(*b));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type Cache<V> = HashMap<u64, V, BuildHasherDefault<KeyHasher>>;

/// Shards of a cache shared by the scoring threads.
const CACHE_SHARDS: usize = 16;

/// A cache split into [`CACHE_SHARDS`] mutex-guarded shards by key, so two scoring threads
/// rarely wait on the same lock (every score looks up dozens of cached depths). Entries are
/// finished computations, pure functions of their key: the order threads fill it in does not
/// change what any lookup returns.
#[derive(Debug)]
struct SharedCache<V>([Mutex<Cache<V>>; CACHE_SHARDS]);

impl<V> Default for SharedCache<V> {
    fn default() -> Self {
        Self(std::array::from_fn(|_| Mutex::default()))
    }
}

impl<V: Copy> SharedCache<V> {
    fn shard(&self, key: u64) -> MutexGuard<'_, Cache<V>> {
        let i = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 60) as usize % CACHE_SHARDS;
        // A poisoned shard still holds valid entries (each inserted whole).
        self.0[i]
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
    fn get(&self, key: u64) -> Option<V> {
        self.shard(key).get(&key).copied()
    }
    fn insert(&self, key: u64, v: V) {
        self.shard(key).insert(key, v);
    }
    fn clear(&self) {
        for m in &self.0 {
            m.lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .clear();
        }
    }
}

/// Largest `pivots × facets` for which a problem keeps the facet heights of every pivot it
/// meets (8 bytes each: 32 MB; N = 200 on a 1,543-facet sphere needs 2.5 MB). The triple LPs'
/// offsets are then a maximum of three table entries instead of three dot products per facet.
pub const HEIGHT_TABLE_ENTRIES: usize = 1 << 22;

/// A triple's core LP bound, and its exact depth once needed.
#[derive(Clone, Copy, Debug)]
struct Triple {
    upper: f64,
    exact: Option<Deepest>,
}

/// The object, its pivots and everything the margins of its finger sets need, with caches of
/// pair and triple depths (keyed by pivot indices, so each is computed once per problem).
#[derive(Debug)]
pub struct SpatialProblem {
    polytope: Polytope,
    radius: f64,
    pivots: Vec<Pivot3>,
    difference: OnceLock<DifferenceBody>,
    /// Per pivot, the facet heights `n_f · p` of its centre (filled on first use; empty when
    /// `pivots × facets` exceeds [`HEIGHT_TABLE_ENTRIES`]).
    heights: Vec<OnceLock<Box<[f64]>>>,
    /// The facet offsets `h_f`, contiguous.
    offsets: Vec<f64>,
    pairs: SharedCache<Deepest>,
    triples: SharedCache<Triple>,
}

impl SpatialProblem {
    /// A problem over `pivots` of `polytope` for fingers of radius `radius`.
    pub fn new(polytope: Polytope, radius: f64, pivots: Vec<Pivot3>) -> Self {
        let table = pivots.len() * polytope.facets().len() <= HEIGHT_TABLE_ENTRIES;
        let heights = if table {
            (0..pivots.len()).map(|_| OnceLock::new()).collect()
        } else {
            Vec::new()
        };
        let offsets = polytope.facets().iter().map(|f| f.offset).collect();
        Self {
            polytope,
            radius,
            pivots,
            difference: OnceLock::new(),
            heights,
            offsets,
            pairs: SharedCache::default(),
            triples: SharedCache::default(),
        }
    }

    /// Forgets every cached depth (benchmarks measure cold evaluations with it).
    pub fn clear_cache(&self) {
        self.pairs.clear();
        self.triples.clear();
    }

    /// The object's hull.
    pub fn polytope(&self) -> &Polytope {
        &self.polytope
    }
    /// Finger radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// The pivots.
    pub fn pivots(&self) -> &[Pivot3] {
        &self.pivots
    }
    /// The difference body (built on first use: only pair slacks need it).
    pub fn difference(&self) -> &DifferenceBody {
        self.difference
            .get_or_init(|| DifferenceBody::new(&self.polytope, self.radius))
    }
    /// Length tolerance of the problem (coplanarity, certification threshold).
    pub fn tol(&self) -> f64 {
        SPATIAL_PLANE_REL_TOL * self.polytope.diameter()
    }
    /// Scatter on the tie grid (`SCATTER_REL_TOL` × surface scale), as in 2D.
    pub fn scatter_key(&self, scatter: f64) -> f64 {
        (scatter / (SCATTER_REL_TOL * self.polytope.surface_scale())).round()
    }

    fn n(&self) -> u64 {
        self.pivots.len() as u64
    }

    /// Facet heights of pivot `i`'s centre, if the table is kept.
    fn heights_of(&self, i: usize) -> Option<&[f64]> {
        let cell = self.heights.get(i)?;
        let p = self.pivots[i].position;
        Some(cell.get_or_init(|| {
            self.polytope
                .facets()
                .iter()
                .map(|f| f.normal.dot(&p))
                .collect()
        }))
    }

    /// The core LP of the sorted triple `s`.
    fn triple_core(&self, s: [usize; 3]) -> (f64, Vec3) {
        match s.map(|i| self.heights_of(i)) {
            [Some(a), Some(b), Some(c)] => {
                super::depth::core_from_heights(&self.polytope, &self.offsets, [a, b, c])
            }
            _ => super::depth::core(&self.polytope, &s.map(|i| self.pivots[i].position)),
        }
    }

    /// Deepest point of the obstacles of pivots `i`, `j` (cached).
    pub fn pair(&self, i: usize, j: usize) -> Deepest {
        let (a, b) = (i.min(j), i.max(j));
        let key = a as u64 * self.n() + b as u64;
        if let Some(d) = self.pairs.get(key) {
            return d;
        }
        let c = [self.pivots[a].position, self.pivots[b].position];
        let d = deepest(&self.polytope, self.radius, &c);
        self.pairs.insert(key, d);
        d
    }

    fn triple_entry(&self, t: [usize; 3], exact: bool) -> Triple {
        let mut s = t;
        s.sort_unstable();
        let key = (s[0] as u64 * self.n() + s[1] as u64) * self.n() + s[2] as u64;
        let cached = self.triples.get(key);
        if let Some(e) = cached.filter(|e| e.exact.is_some() || !exact) {
            return e;
        }
        let c = s.map(|i| self.pivots[i].position);
        let mut entry = cached.unwrap_or_else(|| {
            let (core, x) = self.triple_core(s);
            Triple {
                upper: core + self.radius,
                exact: (core >= 0.0).then_some(Deepest {
                    point: x,
                    depth: core + self.radius,
                    method: DepthMethod::Lp,
                }),
            }
        });
        if exact && entry.exact.is_none() {
            entry.exact = Some(deepest(&self.polytope, self.radius, &c));
        }
        self.triples.insert(key, entry);
        entry
    }

    /// The exact triple depth of pivots `t` (cached).
    pub fn triple(&self, t: [usize; 3]) -> Deepest {
        self.triple_entry(t, true).exact.unwrap_or_else(|| {
            deepest(
                &self.polytope,
                self.radius,
                &t.map(|i| self.pivots[i].position),
            )
        })
    }

    /// The value used to choose triangulations and bound margins: exact when the core LP is
    /// non-negative, the LP's upper bound otherwise (with `exact`, the exact value).
    fn triple_value(&self, t: [usize; 3], exact: bool) -> f64 {
        let e = self.triple_entry(t, exact);
        e.exact.map_or(e.upper, |d| d.depth)
    }

    /// Scatter of `set` (total length of its hull's edges), `None` when the hull is degenerate.
    pub fn scatter(&self, set: &[usize]) -> Option<f64> {
        let pos: Vec<Vec3> = set.iter().map(|&i| self.pivots[i].position).collect();
        let hull = finger_hull(&pos, self.tol()).ok()?;
        Some(
            hull.edges
                .iter()
                .map(|e| (pos[e[1]] - pos[e[0]]).norm())
                .sum(),
        )
    }

    /// Hull, closure and scatter of a set, or the score that ends its evaluation.
    fn shape(&self, set: &[usize]) -> Result<(FingerHull, f64, f64), Score> {
        let pos: Vec<Vec3> = set.iter().map(|&i| self.pivots[i].position).collect();
        let hull = finger_hull(&pos, self.tol()).map_err(|_| Score {
            tier: 0,
            value: f64::NEG_INFINITY,
            scatter: f64::INFINITY,
            spread: f64::NEG_INFINITY,
        })?;
        let scatter = hull
            .edges
            .iter()
            .map(|e| (pos[e[1]] - pos[e[0]]).norm())
            .sum();
        let normals: Vec<Vec3> = set.iter().map(|&i| self.pivots[i].normal).collect();
        let closure = closure_depth(&normals);
        if closure <= ANGLE_TOL {
            return Err(Score {
                tier: 1,
                value: closure,
                scatter,
                spread: f64::NEG_INFINITY,
            });
        }
        Ok((hull, closure, scatter))
    }

    /// Best triangulation of a polygonal facet (finger indices in the set): its triangles and
    /// least value.
    fn triangulate(&self, set: &[usize], facet: &[usize], exact: bool) -> (Vec<[usize; 3]>, f64) {
        let value = |a: usize, b: usize, c: usize| {
            self.triple_value([set[facet[a]], set[facet[b]], set[facet[c]]], exact)
        };
        let k = facet.len();
        if k == 3 {
            return (vec![[facet[0], facet[1], facet[2]]], value(0, 1, 2));
        }
        // best[i][j]: best least value over triangulations of the sub-polygon i..=j.
        let mut best = vec![vec![f64::INFINITY; k]; k];
        let mut split = vec![vec![0usize; k]; k];
        for len in 2..k {
            for i in 0..k - len {
                let j = i + len;
                best[i][j] = f64::NEG_INFINITY;
                for m in i + 1..j {
                    let v = value(i, m, j).min(best[i][m]).min(best[m][j]);
                    if v > best[i][j] {
                        best[i][j] = v;
                        split[i][j] = m;
                    }
                }
            }
        }
        let mut tris = Vec::with_capacity(k - 2);
        let mut stack = vec![(0, k - 1)];
        while let Some((i, j)) = stack.pop() {
            if j > i + 1 {
                let m = split[i][j];
                tris.push([facet[i], facet[m], facet[j]]);
                stack.extend([(i, m), (m, j)]);
            }
        }
        tris.sort_unstable();
        (tris, best[0][k - 1])
    }

    /// The triangulated faces of a hull and the least face value (exact values when `exact`).
    fn faces(
        &self,
        set: &[usize],
        hull: &FingerHull,
        exact: bool,
        floor: f64,
    ) -> (Vec<[usize; 3]>, f64) {
        let mut faces = Vec::new();
        let mut least = f64::INFINITY;
        for facet in &hull.facets {
            let (tris, v) = self.triangulate(set, facet, exact);
            least = least.min(v);
            faces.extend(tris);
            if least <= floor {
                break;
            }
        }
        (faces, least)
    }

    /// The winding number of the certificate surface of triangulated `faces`. With
    /// `deepest_pairs`, the edge points are the pairs' deepest points (DESIGN's construction);
    /// without, the midpoint of the two adjacent faces' points, which lies in both obstacles
    /// at depth `≥ b` just the same (so the proof of [`super::certificate`] holds as it is, and
    /// the winding number is the same by the homotopy remark there) and costs no LP.
    fn winding(&self, set: &[usize], faces: &[[usize; 3]], deepest_pairs: bool) -> Option<i32> {
        let points: Vec<Vec3> = faces
            .iter()
            .map(|f| self.triple(f.map(|l| set[l])).point)
            .collect();
        let centre = self.polytope.centre();
        let single = |l: usize| self.pivots[set[l]].position - centre;
        let midpoint = |l: usize, m: usize| {
            let mut sum = Vec3::zeros();
            let mut count = 0.0;
            for (f, p) in faces.iter().zip(&points) {
                if f.contains(&l) && f.contains(&m) {
                    sum += p;
                    count += 1.0;
                }
            }
            sum / count
        };
        let pair = |l: usize, m: usize| {
            if deepest_pairs {
                self.pair(set[l], set[m]).point
            } else {
                midpoint(l, m)
            }
        };
        let s = surface(faces, &points, &pair, &single);
        winding_number(s.iter().map(|t| &t.corners))
    }

    /// The searches' score of `set` (pivot indices, increasing). With `floor`, evaluation
    /// stops as soon as the set is known not to exceed it (the returned value is then an upper
    /// bound of tier 2 at most).
    pub fn score(&self, set: &[usize], floor: f64) -> Score {
        let (hull, _, scatter) = match self.shape(set) {
            Ok(s) => s,
            Err(score) => return score,
        };
        let (faces, least) = self.faces(set, &hull, false, floor);
        let uncertified = Score {
            tier: 2,
            value: least,
            scatter,
            spread: f64::NEG_INFINITY,
        };
        if least <= floor.max(self.tol()) {
            return uncertified;
        }
        // Faces whose core LP was negative need their exact depth now.
        let depths: Vec<f64> = faces
            .iter()
            .map(|f| self.triple(f.map(|l| set[l])).depth)
            .collect();
        let b = depths.iter().copied().fold(f64::INFINITY, f64::min);
        let spread = depths.iter().sum();
        if b <= self.tol() || self.winding(set, &faces, false).is_none_or(|w| w == 0) {
            return Score {
                value: b,
                spread,
                ..uncertified
            };
        }
        Score {
            tier: 3,
            value: b,
            scatter,
            spread,
        }
    }

    /// Every number of `set` (pivot indices, increasing), for reports.
    pub fn evaluate(&self, set: &[usize]) -> SetEvaluation3 {
        let mut out = SetEvaluation3 {
            fingers: set.to_vec(),
            verdict: Verdict::NoClosure,
            closure_depth: f64::NEG_INFINITY,
            faces: Vec::new(),
            edges: Vec::new(),
            margin: None,
            margin_pair: None,
            winding: None,
            scatter: f64::INFINITY,
        };
        let pos: Vec<Vec3> = set.iter().map(|&i| self.pivots[i].position).collect();
        let normals: Vec<Vec3> = set.iter().map(|&i| self.pivots[i].normal).collect();
        out.closure_depth = closure_depth(&normals);
        let hull = match finger_hull(&pos, self.tol()) {
            Ok(h) => h,
            Err(defect) => {
                out.verdict = Verdict::Degenerate { defect };
                return out;
            }
        };
        out.scatter = hull
            .edges
            .iter()
            .map(|e| (pos[e[1]] - pos[e[0]]).norm())
            .sum();
        let (faces, _) = self.faces(set, &hull, true, f64::NEG_INFINITY);
        out.faces = faces
            .iter()
            .map(|&f| {
                let d = self.triple(f.map(|l| set[l]));
                FaceDepth {
                    fingers: f,
                    depth: d.depth,
                    point: d.point,
                }
            })
            .collect();
        out.edges = triangulated_edges(&faces)
            .into_iter()
            .map(|[l, m]| {
                let d = self.pair(set[l], set[m]);
                EdgeDepth {
                    fingers: [l, m],
                    slack: self.difference().slack(pos[l], pos[m]),
                    depth: d.depth,
                    point: d.point,
                }
            })
            .collect();
        let b = out
            .faces
            .iter()
            .map(|f| f.depth)
            .fold(f64::INFINITY, f64::min);
        // Only a surface inside the obstacles is a certificate; otherwise no winding is given.
        if b > self.tol() {
            out.winding = self.winding(set, &faces, true);
        }
        if out.closure_depth <= ANGLE_TOL {
            return out;
        }
        out.margin_pair = Some(
            out.edges
                .iter()
                .map(|e| e.slack)
                .fold(f64::INFINITY, f64::min),
        );
        out.verdict = if b <= self.tol() {
            Verdict::ShallowFace
        } else if out.winding.is_none_or(|w| w == 0) {
            Verdict::NoWinding
        } else {
            out.margin = Some(b);
            Verdict::Certified
        };
        out
    }
}

/// The edges `[l, m]` (`l < m`, sorted) of triangulated faces.
fn triangulated_edges(faces: &[[usize; 3]]) -> Vec<[usize; 2]> {
    let mut e: Vec<[usize; 2]> = faces
        .iter()
        .flat_map(|f| (0..3).map(move |k| [f[k].min(f[(k + 1) % 3]), f[k].max(f[(k + 1) % 3])]))
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::mesh::Solid;
    use crate::spatial::pivots::pivot_at;

    /// A cube of side `l` with fingers at its six face centres: `b_pair = l/2`, `b = l/4`
    /// (derived in `tests/spatial.rs`).
    #[test]
    fn cube_face_centres() {
        let l = 2.0;
        let a = Polytope::of_solid(&Solid::cuboid(l, l, l).unwrap())
            .unwrap()
            .polytope;
        let dirs = [
            Vec3::x(),
            -Vec3::x(),
            Vec3::y(),
            -Vec3::y(),
            Vec3::z(),
            -Vec3::z(),
        ];
        let pivots: Vec<Pivot3> = dirs
            .iter()
            .map(|d| pivot_at(&a, d * l / 2.0, 0.0))
            .collect();
        let p = SpatialProblem::new(a, 0.0, pivots);
        let e = p.evaluate(&[0, 1, 2, 3, 4, 5]);
        assert_eq!(e.verdict, Verdict::Certified, "{e:?}");
        assert_eq!(e.faces.len(), 8);
        assert_eq!(e.edges.len(), 12);
        assert!((e.margin.unwrap() - l / 4.0).abs() < 1e-12);
        assert!((e.margin_pair.unwrap() - l / 2.0).abs() < 1e-12);
        assert_eq!(e.winding.map(i32::abs), Some(1));
        let s = p.score(&[0, 1, 2, 3, 4, 5], f64::NEG_INFINITY);
        assert_eq!(s.margin(), e.margin);
        assert!((e.scatter - 12.0 * l / 2f64.sqrt()).abs() < 1e-12);
        // Five fingers: no −z normal, no closure.
        assert_eq!(p.evaluate(&[0, 1, 2, 3, 4]).verdict, Verdict::NoClosure);
    }
}
