//! 3D convex targets (issue 12, DESIGN §11): worked values derived by hand (cube, regular
//! tetrahedron, the paper's Fig. 5 cylinder), invariance under rigid motions and scaling,
//! bit-identical seeded runs, an independent voxel flood-fill check of the winding-number
//! certificate (and of its robustness claim), the GA against exhaustive search and against its
//! own long runs, and bad mesh input.

use caging_planner::rng::Rng;
use caging_planner::spatial::etplanning::{plan_spatial, SpatialParams, SpatialPlan};
use caging_planner::spatial::ga::{SpatialGa, SpatialGaParams};
use caging_planner::spatial::margin::{SpatialProblem, Verdict};
use caging_planner::spatial::mesh::{load_solid, MeshError, MeshProblem, MeshSource, Solid};
use caging_planner::spatial::pivots::{pivot_at, sample_pivots, Pivot3, PivotParams};
use caging_planner::spatial::polytope::Polytope;
use caging_planner::spatial::search::{self, SpatialSearch, SpatialSolver};
use caging_planner::spatial::Vec3;
use caging_planner::tau::TauRule;
use caging_planner::units::Units;
use nalgebra::{Rotation3, Unit};
use std::collections::BinaryHeap;
use std::path::{Path, PathBuf};

const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/meshes");

fn asset(name: &str) -> Solid {
    load_solid(&Path::new(ASSETS).join(name)).unwrap()
}

fn hull(solid: &Solid) -> Polytope {
    Polytope::of_solid(solid).unwrap().polytope
}

/// A problem whose pivots are the given contacts (normals from the hull).
fn problem_at(a: Polytope, r: f64, contacts: &[Vec3]) -> SpatialProblem {
    let pivots: Vec<Pivot3> = contacts.iter().map(|&c| pivot_at(&a, c, r)).collect();
    SpatialProblem::new(a, r, pivots)
}

fn axes() -> [Vec3; 6] {
    [
        Vec3::x(),
        -Vec3::x(),
        Vec3::y(),
        -Vec3::y(),
        Vec3::z(),
        -Vec3::z(),
    ]
}

/// Cube of side `L` (centred), six point fingers at the face centres `±(L/2) e_k`.
///
/// Finger hull: the octahedron (8 faces, 12 edges, no opposite pair adjacent). Obstacles
/// `O_l = p_l − A` are cubes of side `L` centred at `p_l`. `D = A ⊕ (−A)` is the cube of side
/// `2L`; for the edge `(+x, +y)`, `d = (L/2)(−1, 1, 0)` has depth `L − L/2`, so
/// `b_pair = L/2`. For the face `(+x, +y, +z)` the three cubes meet in `[0, L/2]³` (each
/// coordinate in `[0, L] ∩ [−L/2, L/2]`), whose inscribed ball has radius `L/4`: `b = L/4`.
///
/// With finger spheres of radius `r ≤ L/2` the centres are `(L/2 + r) e_k`: the cores meet in
/// `[r, L/2]³`, depth `(L/2 − r)/2`, plus `r`: `b = L/4 + r/2`; the edge's `d` has depth
/// `L − (L/2 + r)` in `D`, plus `2r`: `b_pair = L/2 + r`.
#[test]
fn cube_face_centres_worked_values() {
    for (l, r) in [(1.0, 0.0), (0.1, 0.0), (0.1, 0.01), (2.0, 0.5)] {
        let a = hull(&Solid::cuboid(l, l, l).unwrap());
        let contacts: Vec<Vec3> = axes().iter().map(|d| d * l / 2.0).collect();
        let p = problem_at(a, r, &contacts);
        let e = p.evaluate(&[0, 1, 2, 3, 4, 5]);
        assert_eq!(e.verdict, Verdict::Certified);
        assert_eq!((e.faces.len(), e.edges.len()), (8, 12));
        let b = e.margin.unwrap();
        assert!(
            (b - (l / 4.0 + r / 2.0)).abs() < 1e-12 * l,
            "L {l} r {r}: b {b}"
        );
        let bp = e.margin_pair.unwrap();
        assert!(
            (bp - (l / 2.0 + r)).abs() < 1e-12 * l,
            "L {l} r {r}: b_pair {bp}"
        );
        assert_eq!(e.winding.map(i32::abs), Some(1));
        assert!(e.faces.iter().all(|f| (f.depth - b).abs() < 1e-12 * l));
    }
}

/// Regular tetrahedron `A = conv{s(1,1,1), s(1,−1,−1), s(−1,1,−1), s(−1,−1,1)}` (edge
/// `a = 2√2 s`, inradius `ρ = s/√3`), four point fingers at the face centres `p_f = −v_f/3`,
/// normals `n_f = −v_f/|v_f|`, which sum to zero: closure.
///
/// Face triple `{1, 2, 3}`: `∩ (A − p_l)` has the normals of `A` and offsets
/// `β_f = ρ − ρ max_l n_f·n_l`: `0` for `f ∈ {1, 2, 3}` (`l = f`) and `ρ + ρ/3` for `f = 4`
/// (`n_4·n_l = −1/3`). A tetrahedron with these normals (`Σ n_f = 0`) has inradius
/// `Σ β_f / 4 = ρ/3`: `b = ρ/3 = s/(3√3) = a√6/36`.
///
/// Pair `(1, 2)`: `d = (v_1 − v_2)/3 = s(0, 2, 2)/3`. `D` is the cuboctahedron with vertices the
/// permutations of `s(±2, ±2, 0)`: squares at distance `2s` (normals `e_k`) and triangles at
/// `4s/√3` (normals `(±1, ±1, ±1)/√3`). Depth: `min(2s − 2s/3, 4s/√3 − (4s/3)/√3) = 4s/3`:
/// `b_pair = 4s/3 = (4/√3) ρ`, by symmetry the same for all six pairs.
#[test]
fn regular_tetrahedron_face_centres_worked_values() {
    for s in [1.0, 0.03] {
        let v: Vec<Vec3> = [(1., 1., 1.), (1., -1., -1.), (-1., 1., -1.), (-1., -1., 1.)]
            .iter()
            .map(|&(x, y, z)| Vec3::new(x, y, z) * s)
            .collect();
        let path = PathBuf::from("tetrahedron.obj");
        let solid = Solid::new(
            "tetra",
            Units::metres(),
            MeshSource::Obj { path },
            v.clone(),
            vec![],
        );
        let a = hull(&solid.unwrap());
        let rho = s / 3f64.sqrt();
        assert!((a.inradius() - rho).abs() < 1e-12 * s);
        let contacts: Vec<Vec3> = v.iter().map(|p| -p / 3.0).collect();
        let p = problem_at(a, 0.0, &contacts);
        let e = p.evaluate(&[0, 1, 2, 3]);
        assert_eq!(e.verdict, Verdict::Certified);
        assert!((e.margin.unwrap() - rho / 3.0).abs() < 1e-12 * s);
        assert!((e.margin_pair.unwrap() - 4.0 * s / 3.0).abs() < 1e-12 * s);
        assert!((e.closure_depth - 1.0 / 3.0).abs() < 1e-12);
    }
}

/// The paper's cylinder (Fig. 5, Table 2: `R = H = 0.05` m), as the built-in 96-sided prism
/// (apothem `R' = R cos(π/96)`), fingers at the top and bottom centres and on side-face
/// centres at mid-height.
///
/// Each face triple is (top or bottom, two side fingers at angle `θ` apart); the obstacles'
/// intersection is the product of the interval `[0, H/2]` and the plane region `Q` common to
/// three discs of radius `R` centred at `0, s_1, s_2` (`|s_i| = R`). A product's depth is the
/// smaller depth, so `t = min(H/4, ρ_Q)`, `ρ_Q = R − (radius of the smallest disc meeting the
/// three centres)`. For `θ ≥ 90°` the triangle `0 s_1 s_2` is right or obtuse at `0`: that disc
/// is on `s_1 s_2`, radius `R sin(θ/2)`.
/// - Six fingers (sides 90° apart): `ρ_Q = R(1 − 1/√2) ≈ 0.0146 > H/4`, so `b = H/4 = 0.0125`
///   exactly (the prism only lowers `ρ_Q` by ~5·10⁻⁴ relative). Pairs: `D = 2A`; top–side
///   `d = (R' u, −H/2)`: depth `min(R', H/2) = H/2`; side–side `|d| = R'√2` along a face normal
///   of `D` (the bisector is a normal): `2R' − R'√2 ≈ 0.0293`: `b_pair = H/2 = 0.025`.
/// - Five fingers (sides 120° apart): `b ≈ ρ_Q = R(1 − √3/2) ≈ 0.00670` (the prism within
///   `2·10⁻³` relative), `b_pair = R'(2 − √3)` exactly (side–side, along a face normal).
#[test]
fn paper_cylinder_fig5_worked_values() {
    let (r, h) = (0.05, 0.05);
    let a = hull(&Solid::builtin("cylinder").unwrap());
    let apothem = r * (std::f64::consts::PI / 96.0).cos();
    let side = |k: usize| {
        let t = (k as f64 + 0.5) * std::f64::consts::TAU / 96.0;
        Vec3::new(apothem * t.cos(), apothem * t.sin(), 0.0)
    };
    let caps = [Vec3::z() * h / 2.0, -Vec3::z() * h / 2.0];
    let six: Vec<Vec3> = [side(0), side(24), side(48), side(72)]
        .into_iter()
        .chain(caps)
        .collect();
    let p6 = problem_at(a.clone(), 0.0, &six);
    let e6 = p6.evaluate(&[0, 1, 2, 3, 4, 5]);
    assert_eq!(e6.verdict, Verdict::Certified);
    assert!(
        (e6.margin.unwrap() - h / 4.0).abs() < 1e-12,
        "{:?}",
        e6.margin
    );
    assert!((e6.margin_pair.unwrap() - h / 2.0).abs() < 1e-12);
    let five: Vec<Vec3> = [side(0), side(32), side(64)]
        .into_iter()
        .chain(caps)
        .collect();
    let p5 = problem_at(a, 0.0, &five);
    let e5 = p5.evaluate(&[0, 1, 2, 3, 4]);
    assert_eq!(e5.verdict, Verdict::Certified);
    let want = r * (1.0 - 3f64.sqrt() / 2.0);
    assert!(
        (e5.margin.unwrap() / want - 1.0).abs() < 2e-3,
        "{:?} vs {want}",
        e5.margin
    );
    let pair = apothem * (2.0 - 3f64.sqrt());
    assert!((e5.margin_pair.unwrap() - pair).abs() < 1e-12);
    // The certified margin never exceeds half the pairwise one (module doc of `margin`).
    assert!(e5.margin.unwrap() <= e5.margin_pair.unwrap() / 2.0 + 1e-15);
}

/// A map of mesh points (a rigid motion or a scaling).
type PointMap = Box<dyn Fn(Vec3) -> Vec3>;

/// What a bad mesh's error must match.
type Expect<'a> = &'a dyn Fn(&MeshError) -> bool;

fn rotation() -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(Vec3::new(0.3, -0.5, 0.8)), 0.7)
}

/// Margins of the same finger set on a moved mesh: rigid motions keep every number, a scaling
/// by `k` multiplies lengths by `k`.
#[test]
fn set_margins_are_invariant_under_rotation_translation_and_scale() {
    let solid = asset("prism.obj");
    let a = hull(&solid);
    let pivots = sample_pivots(
        &a,
        0.0,
        &PivotParams {
            count: 40,
            ..Default::default()
        },
        3,
    );
    let base = SpatialProblem::new(a, 0.0, pivots.clone());
    let rot = rotation();
    let shift = Vec3::new(0.31, -1.7, 2.2);
    let maps: [(f64, PointMap); 3] = [
        (1.0, Box::new(move |p| rot * p)),
        (1.0, Box::new(move |p| p + shift)),
        (3.0, Box::new(|p| p * 3.0)),
    ];
    let mut rng = Rng::new(11);
    let sets = random_sets(&mut rng, &pivots, 60);
    let mut certified = 0;
    for (k, f) in &maps {
        let moved = hull(&solid.mapped(f).unwrap());
        let contacts: Vec<Vec3> = pivots.iter().map(|p| f(p.contact)).collect();
        let p = problem_at(moved, 0.0, &contacts);
        for s in &sets {
            let (e0, e1) = (base.evaluate(s), p.evaluate(s));
            assert_eq!(e0.verdict, e1.verdict, "set {s:?}");
            // The searches' fast score (midpoint edge points, cached depths) agrees with the
            // full evaluation (deepest edge points).
            assert_eq!(
                base.score(s, f64::NEG_INFINITY).margin(),
                e0.margin,
                "{s:?}"
            );
            assert_eq!(e0.winding, e1.winding);
            certified += usize::from(e0.margin.is_some());
            let close = |x: Option<f64>, y: Option<f64>| match (x, y) {
                (Some(x), Some(y)) => (x * k - y).abs() < 1e-9 * k * 0.1,
                (None, None) => true,
                _ => false,
            };
            assert!(
                close(e0.margin, e1.margin),
                "{s:?}: {:?} {:?}",
                e0.margin,
                e1.margin
            );
            assert!(close(e0.margin_pair, e1.margin_pair));
            assert!(
                e0.scatter.is_infinite() && e1.scatter.is_infinite()
                    || (e0.scatter * k - e1.scatter).abs() < 1e-9
            );
        }
    }
    assert!(certified > 10, "only {certified} certified sets");
}

fn quick_params(count: usize) -> SpatialParams {
    SpatialParams {
        pivots: PivotParams {
            count,
            ..Default::default()
        },
        ..SpatialParams::default()
    }
}

fn summary(plan: &SpatialPlan) -> (Vec<usize>, u64, u64) {
    let r = plan.result.as_ref().unwrap();
    let fingers = r.fingers.iter().map(|f| f.pivot).collect();
    (fingers, r.margin.to_bits(), r.scatter.to_bits())
}

/// Same input, parameters and seed: bit-identical plans (GA at N = 100); another seed may
/// differ but is still a cage above τ.
#[test]
fn seeded_runs_are_bit_identical() {
    let solid = Solid::builtin("box").unwrap();
    let params = quick_params(100);
    let a = plan_spatial(&solid, &params, &mut ()).unwrap();
    let b = plan_spatial(&solid, &params, &mut ()).unwrap();
    assert_eq!(summary(&a), summary(&b));
    let strip = |p: &SpatialPlan| {
        let mut v = serde_json::to_value(p).unwrap();
        v["timing_ms"] = serde_json::Value::Null;
        for at in v["attempts"].as_array_mut().unwrap() {
            at["millis"] = serde_json::Value::Null;
        }
        v.to_string()
    };
    assert_eq!(strip(&a), strip(&b));
    assert!(a.attempts.iter().all(|t| t.solver == SpatialSolver::Ga));
    let c = plan_spatial(&solid, &SpatialParams { seed: 9, ..params }, &mut ()).unwrap();
    let rc = c.result.unwrap();
    assert!(rc.margin > rc.tau);
}

/// Plans on a translated and a scaled copy (exhaustive search, N = 18): the same margins
/// (scaled), up to rounding.
#[test]
fn plans_are_invariant_under_translation_and_scale() {
    let solid = asset("prism.obj");
    let params = SpatialParams {
        solver: SpatialSolver::Exhaustive,
        tau: TauRule::Relative {
            alpha: 0.5,
            min_fraction: 0.0,
        },
        ..quick_params(18)
    };
    let base = plan_spatial(&solid, &params, &mut ()).unwrap();
    let rb = base.result.as_ref().unwrap();
    for (k, f) in [
        (
            1.0,
            Box::new(|p: Vec3| p + Vec3::new(0.5, 0.25, -1.0)) as PointMap,
        ),
        (4.0, Box::new(|p: Vec3| p * 4.0)),
    ] {
        let moved = plan_spatial(&solid.mapped(f).unwrap(), &params, &mut ()).unwrap();
        let rm = moved.result.as_ref().unwrap();
        assert_eq!(rb.fingers.len(), rm.fingers.len());
        assert!(
            (rb.margin * k / rm.margin - 1.0).abs() < 1e-6,
            "{} {}",
            rb.margin,
            rm.margin
        );
        assert!((rb.scatter * k / rm.scatter - 1.0).abs() < 1e-6);
    }
}

/// The rotated mesh gets other pivots (the sampling follows the hull's triangle order), so the
/// plan is compared within the pivot spacing: the best margin agrees to 10 %.
#[test]
fn plans_under_rotation_agree_within_the_pivot_spacing() {
    let solid = Solid::builtin("box").unwrap();
    let rot = rotation();
    let params = quick_params(60);
    let a = plan_spatial(&solid, &params, &mut ()).unwrap();
    let b = plan_spatial(&solid.mapped(|p| rot * p).unwrap(), &params, &mut ()).unwrap();
    let (ra, rb) = (a.result.unwrap(), b.result.unwrap());
    assert_eq!(ra.fingers.len(), rb.fingers.len());
    let ga = a.attempts.last().unwrap().global_max.unwrap();
    let gb = b.attempts.last().unwrap().global_max.unwrap();
    assert!((ga / gb - 1.0).abs() < 0.1, "gmax {ga} vs {gb}");
}

/// Voxel flood fill of free translations (the independent check of the certificate).
///
/// A voxel of side `s` and half-diagonal `h = s√3/2` centred at `v` is blocked when `v` lies in
/// some obstacle shrunk by `h` (`O_l ⊖ B(h)`, exactly the plane offsets shifted by `h` for a
/// polytope with point fingers): the whole voxel is then inside `O_l`. Every other voxel is
/// free, so free voxels cover the free space (over-approximation) and a fill that stays inside
/// proves a cage. The fill starts from the origin's voxel (forced free: the object at contact)
/// and escapes when it reaches the grid's outer layer (the grid holds every obstacle with room
/// to spare); it expands the voxel farthest from the centre first, so escapes are found fast.
///
/// When may it escape although the certificate holds? The certificate surface `S` is at depth
/// `≥ b` in the obstacles, so free voxel centres are farther than `b − h` from `S`; consecutive
/// centres are `s` apart, so the polyline through them cannot cross `S` when `b − h > s/2`, and
/// the start (within `h < b` of the origin) is inside `S`. Hence the test asserts no escape for
/// certified sets with `b > h + s/2` (a little more than the brief's `b > h`, which is not
/// enough for the polyline argument).
struct Voxels {
    lo: Vec3,
    s: f64,
    g: usize,
}

impl Voxels {
    fn around(centres: &[Vec3], a: &Polytope, g: usize) -> Self {
        let reach = centres.iter().map(|p| p.norm()).fold(0.0, f64::max)
            + a.vertices().iter().map(|v| v.norm()).fold(0.0, f64::max);
        let half = reach * 1.15;
        let s = 2.0 * half / g as f64;
        Self {
            lo: Vec3::repeat(-half),
            s,
            g,
        }
    }

    fn half_diagonal(&self) -> f64 {
        self.s * 3f64.sqrt() / 2.0
    }

    fn centre(&self, i: [usize; 3]) -> Vec3 {
        self.lo + Vec3::new(i[0] as f64 + 0.5, i[1] as f64 + 0.5, i[2] as f64 + 0.5) * self.s
    }

    /// Whether the object escapes from the origin among fingers at `centres` (point fingers).
    fn escapes(&self, a: &Polytope, centres: &[Vec3]) -> bool {
        let h = self.half_diagonal();
        let blocked = |v: Vec3| centres.iter().any(|p| a.depth_inside(p - v) > h);
        let g = self.g;
        let idx = |i: [usize; 3]| (i[0] * g + i[1]) * g + i[2];
        let start = ((Vec3::zeros() - self.lo) / self.s).map(|x| x.floor() as usize);
        let start = [start.x, start.y, start.z];
        let mut seen = vec![false; g * g * g];
        let mut heap = BinaryHeap::new();
        seen[idx(start)] = true;
        heap.push((0u64, start));
        while let Some((_, c)) = heap.pop() {
            if c.iter().any(|&x| x == 0 || x == g - 1) {
                return true;
            }
            for d in 0..6 {
                let mut n = c;
                if d % 2 == 0 {
                    n[d / 2] += 1;
                } else {
                    n[d / 2] -= 1;
                }
                if seen[idx(n)] || blocked(self.centre(n)) {
                    continue;
                }
                seen[idx(n)] = true;
                heap.push(((self.centre(n).norm() * 1e9) as u64, n));
            }
        }
        false
    }
}

/// Random finger sets for the flood fill, sizes 4 to 6: two in three aimed at a randomly
/// turned tetrahedron, triangular bipyramid or octahedron of directions (for each direction,
/// the pivot whose normal and position point most along it), one in three of those with a
/// finger replaced at random; the rest uniformly random.
fn random_sets(rng: &mut Rng, pivots: &[Pivot3], count: usize) -> Vec<Vec<usize>> {
    let s3 = 3f64.sqrt() / 2.0;
    let templates: [Vec<Vec3>; 3] = [
        [(1., 1., 1.), (1., -1., -1.), (-1., 1., -1.), (-1., -1., 1.)]
            .iter()
            .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
            .collect(),
        vec![
            Vec3::z(),
            -Vec3::z(),
            Vec3::x(),
            Vec3::new(-0.5, s3, 0.0),
            Vec3::new(-0.5, -s3, 0.0),
        ],
        axes().to_vec(),
    ];
    let len = pivots.len();
    let centre: Vec3 = pivots.iter().map(|p| p.contact).sum::<Vec3>() / len as f64;
    (0..count)
        .map(|k| {
            let mut s: Vec<usize> = if k % 3 == 2 {
                (0..4 + rng.below(3)).map(|_| rng.below(len)).collect()
            } else {
                let axis = Vec3::new(rng.normal(), rng.normal(), rng.normal());
                let turn = if rng.chance(0.5) { 0.3 } else { 6.3 };
                let rot =
                    Rotation3::from_axis_angle(&Unit::new_normalize(axis), rng.uniform(0.0, turn));
                let t = &templates[rng.below(3)];
                let mut s: Vec<usize> = t
                    .iter()
                    .map(|&u| {
                        let u = rot * u;
                        let fit = |i: usize| {
                            pivots[i].normal.dot(&u)
                                + 0.5 * (pivots[i].contact - centre).normalize().dot(&u)
                        };
                        (0..len)
                            .max_by(|&i, &j| fit(i).total_cmp(&fit(j)))
                            .unwrap_or(0)
                    })
                    .collect();
                if k % 3 == 1 {
                    let i = rng.below(s.len());
                    s[i] = rng.below(len);
                }
                s
            };
            s.sort_unstable();
            s.dedup();
            while s.len() < 4 {
                s.push(rng.below(len));
                s.sort_unstable();
                s.dedup();
            }
            s
        })
        .collect()
}

/// Hundreds of seeded finger sets on four objects: the certificate never says "caged" (with
/// `b > h + s/2`) while the flood fill escapes; the same holds after moving every finger by a
/// random vector shorter than `b − h − s/2` (the robustness claim). Also counted: sets the fill
/// proves caged that the certificate misses.
#[test]
fn certificate_agrees_with_a_voxel_flood_fill() {
    let objects = [
        Solid::builtin("box").unwrap(),
        Solid::cylinder(0.05, 0.08, 12).unwrap(),
        asset("prism.obj"),
        asset("jenga.obj"),
    ];
    let mut rng = Rng::new(2024);
    let (mut tested, mut certified, mut checked, mut moved, mut missed) = (0, 0, 0, 0, 0);
    for solid in &objects {
        let a = hull(solid);
        let pivots = sample_pivots(
            &a,
            0.0,
            &PivotParams {
                count: 60,
                ..Default::default()
            },
            1,
        );
        let problem = SpatialProblem::new(a.clone(), 0.0, pivots.clone());
        for set in random_sets(&mut rng, &pivots, 120) {
            tested += 1;
            let centres: Vec<Vec3> = set.iter().map(|&i| pivots[i].position).collect();
            let grid = Voxels::around(&centres, &a, 128);
            let needed = grid.half_diagonal() + grid.s / 2.0;
            let margin = problem.score(&set, f64::NEG_INFINITY).margin();
            let escapes = grid.escapes(&a, &centres);
            match margin {
                Some(b) => {
                    certified += 1;
                    if b > needed {
                        checked += 1;
                        assert!(
                            !escapes,
                            "{}: {set:?} certified with b = {b} but escapes",
                            solid.name()
                        );
                        let room = b - needed;
                        let shaken: Vec<Vec3> = centres
                            .iter()
                            .map(|p| {
                                let u = Vec3::new(rng.normal(), rng.normal(), rng.normal());
                                p + u.normalize() * room * rng.next_f64() * 0.999
                            })
                            .collect();
                        moved += 1;
                        assert!(
                            !grid.escapes(&a, &shaken),
                            "{}: {set:?} moved fingers escape",
                            solid.name()
                        );
                    }
                }
                None => missed += usize::from(!escapes),
            }
        }
    }
    eprintln!(
        "flood fill: {tested} sets, {certified} certified, {checked} checked (b > h + s/2), \
         {moved} with moved fingers; the fill proves {missed} cages the certificate misses"
    );
    assert!(
        tested >= 400 && checked >= 40,
        "{tested} tested, {checked} checked"
    );
}

/// GA against exhaustive search at N = 40 pivots, n = 4, on every 3D asset and both
/// built-ins: the GA's `gmax` is at least 85 % of the exhaustive one (the ratios are printed;
/// measured: 1 on every asset but `sphere_smooth`, whose sparse pivots leave local optima one
/// finger move cannot leave) and its least-scatter set above `0.5 gmax` is a valid candidate no
/// worse than 10 % in scatter. About 16 s in `cargo test` (the planner builds at opt-level 2).
#[test]
fn ga_matches_exhaustive_at_40_pivots_4_fingers() {
    let mut solids: Vec<Solid> = std::fs::read_dir(ASSETS)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "obj"))
        .map(|p| load_solid(&p).unwrap())
        .collect();
    solids.sort_by(|a, b| a.name().cmp(b.name()));
    solids.extend([
        Solid::builtin("box").unwrap(),
        Solid::builtin("cylinder").unwrap(),
    ]);
    assert_eq!(solids.len(), 12);
    for solid in &solids {
        let a = hull(solid);
        let pivots = sample_pivots(
            &a,
            0.0,
            &PivotParams {
                count: 40,
                ..Default::default()
            },
            0,
        );
        let p = SpatialProblem::new(a, 0.0, pivots);
        let exact = search::max_margin(&p, 4);
        let mut ga = SpatialGa::new(SpatialGaParams::default(), 0);
        let found = ga.max_margin(&p, 4, &mut ());
        match (&exact, &found) {
            (None, None) => eprintln!("{}: no certified 4-set (both)", solid.name()),
            (Some(e), Some(g)) => {
                let ratio = g.margin / e.margin;
                let tau = e.margin * 0.5;
                let es = search::min_scatter(&p, 4, tau).unwrap();
                let gs = ga.min_scatter(&p, 4, tau, &mut ()).unwrap();
                eprintln!(
                    "{}: gmax exhaustive {:.6} GA {:.6} (ratio {ratio:.4}), same set {}; \
                     least scatter above 0.5 gmax: {:.5} vs GA {:.5}",
                    solid.name(),
                    e.margin,
                    g.margin,
                    e.fingers == g.fingers,
                    es.scatter,
                    gs.scatter
                );
                assert!(
                    ratio > 0.85 && ratio <= 1.0 + 1e-12,
                    "{}: ratio {ratio}",
                    solid.name()
                );
                assert!(
                    gs.margin > tau && gs.scatter <= es.scatter * 1.1,
                    "{}",
                    solid.name()
                );
            }
            _ => panic!("{}: exhaustive {exact:?} vs GA {found:?}", solid.name()),
        }
    }
}

/// GA against its own best of ten long runs (other seeds, up to 400 generations and 75 without
/// improvement) at N = 200, n = 6, on the box and the cylinder: the default run reaches 95 %.
/// About 7 s in `cargo test`.
#[test]
fn ga_matches_its_best_long_run_at_200_pivots_6_fingers() {
    for name in ["box", "cylinder"] {
        let a = hull(&Solid::builtin(name).unwrap());
        let pivots = sample_pivots(&a, 0.0, &PivotParams::default(), 0);
        let p = SpatialProblem::new(a, 0.0, pivots);
        let default = SpatialGa::new(SpatialGaParams::default(), 0)
            .max_margin(&p, 6, &mut ())
            .unwrap();
        let best_long = (1..=10)
            .filter_map(|seed| {
                let long = SpatialGaParams {
                    generations: 400,
                    stagnation: 75,
                    ..SpatialGaParams::default()
                };
                SpatialGa::new(long, seed).max_margin(&p, 6, &mut ())
            })
            .map(|m| m.margin)
            .fold(f64::NEG_INFINITY, f64::max);
        let ratio = default.margin / best_long;
        eprintln!(
            "{name}: GA {:.6}, best of ten long runs {best_long:.6}, ratio {ratio:.4}",
            default.margin
        );
        assert!(ratio > 0.95, "{name}: {ratio}");
    }
}

/// Non-convex meshes are planned on their hull and say so; convex ones do not.
#[test]
fn non_convex_meshes_are_planned_on_their_hull() {
    for (name, convex) in [
        ("torus.obj", false),
        ("mug.obj", false),
        ("bunny.obj", false),
        ("cube.obj", true),
    ] {
        let hulled = Polytope::of_solid(&asset(name)).unwrap();
        assert_eq!(hulled.convex, convex, "{name}");
    }
    let params = SpatialParams {
        solver: SpatialSolver::Ga,
        ..quick_params(30)
    };
    for name in ["prism.obj", "cube.obj"] {
        let plan = plan_spatial(&asset(name), &params, &mut ()).unwrap();
        assert!(plan.object.convex && !plan.object.planned_on_hull, "{name}");
        let json = serde_json::to_value(&plan).unwrap();
        assert!(json["hull"]["planes"]
            .as_array()
            .is_some_and(|p| !p.is_empty()));
        let r = plan.result.as_ref().unwrap();
        assert!(r.margin > r.tau && r.faces.iter().all(|f| f.depth >= r.margin));
        assert_eq!(
            json["result"]["faces"][0]["point"].as_array().map(Vec::len),
            Some(3)
        );
    }
}

fn temp(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caging-spatial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn binary_stl() -> Vec<u8> {
    let tri = |a: [f32; 3], b: [f32; 3], c: [f32; 3]| stl_io::Triangle {
        normal: stl_io::Normal::new([0.0, 0.0, 0.0]),
        vertices: [a, b, c].map(stl_io::Vertex::new),
    };
    let (o, x, y, z) = ([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let mesh = [tri(o, y, x), tri(o, x, z), tri(o, z, y), tri(x, y, z)];
    let mut out = Vec::new();
    stl_io::write_stl(&mut out, mesh.iter()).unwrap();
    out
}

/// Bad meshes get a typed error naming the file: no volume (flat, or fewer than four
/// points), NaN vertices, truncated files, unknown types, missing files.
#[test]
fn bad_meshes_are_typed_errors_naming_the_file() {
    let good = temp("tetra.stl", &binary_stl());
    let tetra = load_solid(&good).unwrap();
    assert_eq!(tetra.points().len(), 4);
    assert!(plan_spatial(&tetra, &quick_params(20), &mut ()).is_ok());
    let cases: Vec<(PathBuf, Expect)> = vec![
        (
            temp(
                "flat.obj",
                b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 0\nf 1 2 3 4\n",
            ),
            &|e| matches!(e, MeshError::Invalid { problems, .. } if matches!(problems[..], [MeshProblem::NoVolume { .. }])),
        ),
        (
            temp("three.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
            &|e| matches!(e, MeshError::Invalid { problems, .. } if problems[..] == [MeshProblem::TooFewPoints { found: 3 }]),
        ),
        (
            temp(
                "nan.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv nan 0 0\nf 1 2 3\nf 1 4 5\n",
            ),
            &|e| matches!(e, MeshError::Invalid { problems, .. } if matches!(&problems[..], [MeshProblem::NonFinite { count: 1, first }] if first == &[4])),
        ),
        (temp("cut.stl", &binary_stl()[..84 + 50 * 2 + 20]), &|e| {
            matches!(e, MeshError::Malformed { format: "STL", .. })
        }),
        (
            temp(
                "cut.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2",
            ),
            &|e| matches!(e, MeshError::Malformed { format: "OBJ", .. }),
        ),
        (temp("mesh.ply", b"ply\n"), &|e| {
            matches!(e, MeshError::Unsupported { .. })
        }),
        (PathBuf::from("/nonexistent/caging/none.obj"), &|e| {
            matches!(e, MeshError::Io { .. })
        }),
    ];
    for (path, expected) in cases {
        let err = load_solid(&path).unwrap_err();
        assert!(expected(&err), "{}: {err:?}", path.display());
        let line = err.to_string();
        assert!(line.contains(&path.display().to_string()), "{line}");
        assert!(!line.contains('\n'), "one line: {line}");
    }
}

/// Finger spheres (`r > 0`): the plan's reported face depths are recomputed from the report
/// alone (hull planes, finger centres, radius, deepest points) with the exact depth function.
#[test]
fn rounded_fingers_report_recomputable_depths() {
    use caging_planner::spatial::depth::depth_at;
    let solid = Solid::builtin("box").unwrap();
    let params = SpatialParams {
        finger_radius: 0.01,
        ..quick_params(60)
    };
    let plan = plan_spatial(&solid, &params, &mut ()).unwrap();
    let r = plan.result.as_ref().expect("a box is caged by spheres too");
    let a = hull(&solid);
    for f in &r.faces {
        let centres: Vec<Vec3> = f.fingers.iter().map(|&l| r.fingers[l].position).collect();
        let d = depth_at(&a, plan.hull.finger_radius, &centres, f.point);
        assert!((d - f.depth).abs() < 1e-12, "{d} vs {}", f.depth);
        assert!(f.depth >= r.margin);
    }
    for finger in &r.fingers {
        assert!(
            (a.depth(finger.position) + 0.01).abs() < 1e-12,
            "centre on ∂(A ⊕ B(r))"
        );
    }
    assert!(r.margin <= r.margin_pair.unwrap() / 2.0 + 1e-12);
}
