//! # 3D convex targets (paper §4, Lemma 2 and Proposition 2; DESIGN §11)
//!
//! Fingers are spheres of radius `r` placed on the surface of a convex object `A` (a mesh's
//! convex hull, or a built-in box or cylinder) so that the object stays *translationally caged*
//! when perception is wrong. The pipeline, one module per step:
//!
//! 1. [`mesh`]: read OBJ/STL or build a built-in, validate (typed [`mesh::MeshError`]s naming
//!    the file);
//! 2. [`polytope`]: the hull with facets `n · y ≤ h`, edges, support, signed depth, deepest
//!    point, surface scale;
//! 3. [`pivots`]: `N` contacts spread evenly over `∂A` (farthest-point selection among
//!    area-weighted seeded candidates), with normals; finger centres `p = contact + r n`;
//! 4. C-obstacles `O_l = p_l − A ⊕ B(r)`; [`difference`]: `D = A ⊕ (−A)` and the pair slack
//!    `e(i, j)`, the signed depth of `p_j − p_i` in `D ⊕ B(2r)`;
//! 5. [`adjacency`]: the finger hull (edges = neighbour pairs, faces = neighbour triples) and
//!    closure (the normals positively span space);
//! 6. [`depth`] with [`lp`]: triple depths `t(i, j, k) = max_x min_l depth(x, O_l)` (a 4-variable
//!    LP, exact for non-negative core values, an exact SOCP otherwise);
//! 7. [`certificate`]: the winding number of the barycentric surface through the deepest points
//!    (the proof that it certifies a cage robust to errors below `b` is in its module doc);
//! 8. [`margin`]: `b_pair` (the paper's pairwise margin, not a proof in 3D), the certified
//!    margin `b = min_faces t` (none without closure or certificate), scatter;
//! 9. [`search`] (exhaustive) and [`ga`] (genetic algorithm), [`etplanning`] (Algorithm 1 for
//!    `n = 4 … 6` with the 2D τ rule on the surface scale) and [`etplanning::plan_spatial`].
//!
//! ```
//! use caging_planner::spatial::{etplanning::{plan_spatial, SpatialParams}, mesh::Solid};
//! let cube = Solid::cuboid(0.1, 0.1, 0.1).unwrap();
//! let params = SpatialParams { pivots: caging_planner::spatial::pivots::PivotParams {
//!     count: 60, ..Default::default() }, ..SpatialParams::default() };
//! let plan = plan_spatial(&cube, &params, &mut ()).unwrap();
//! let r = plan.result.expect("a cube is caged by six fingers");
//! assert_eq!(r.fingers.len(), 6);
//! assert!(r.margin <= 0.1 / 4.0 + 1e-12); // at most the face centres' L/4
//! ```

pub mod adjacency;
pub mod certificate;
pub mod depth;
pub mod difference;
pub mod etplanning;
pub mod evaluation;
pub mod ga;
pub mod ga_run;
pub mod lp;
pub mod margin;
pub mod mesh;
pub mod mesh_io;
pub mod pivots;
pub mod polytope;
pub mod report;
pub mod search;

/// A point or vector in space, in the object's units.
pub type Vec3 = nalgebra::Vector3<f64>;
