//! Entity paths and timelines of the recordings (DESIGN §5): the public contract, declared once.
//! `recordings/README.md` documents the same table for users.

/// Sequence timeline: one step per pipeline stage ([`crate::recorder::Stage::index`]).
pub const STAGE: &str = "stage";
/// Sequence timeline: the GA generation over the whole search (all attempts and phases).
pub const GENERATION: &str = "generation";
/// Sequence timeline: the verifier's slice index `k` (`θ_k = θ_0 + 2πk/M`).
pub const THETA: &str = "theta";
/// Duration timeline: simulated time of the physics replay, in seconds.
pub const SIM_TIME: &str = "sim_time";

/// LineStrips2D, static: the object's outer outline (and its holes), closed.
pub const SHAPE_OUTLINE: &str = "shape/outline";
/// LineStrips2D, static: the planning hull (convex), closed.
pub const SHAPE_HULL: &str = "shape/hull";
/// Points2D, static: the boundary cloud.
pub const SHAPE_BOUNDARY: &str = "shape/boundary";
/// Arrows2D, static: the outward normals of the boundary cloud.
pub const SHAPE_NORMALS: &str = "shape/normals";
/// Points2D with labels (`0`…`N−1`), static: the pivots (finger centres at contact).
pub const PIVOTS: &str = "pivots";
/// LineStrips2D, static: the difference body `D` (grown by `2r`), centred at the origin.
pub const DIFFERENCE_BODY: &str = "cspace/difference_body";
/// Prefix of `cspace/cc/<k>`: LineStrips2D of `CC(p_{k−1}) ∩ CC(p_{k+1})`, `stage` = plan.
pub const CC_PREFIX: &str = "cspace/cc";
/// LineStrips2D, `stage` = plan: the breaking segment of every finger (strip `k` is finger `k`).
pub const MARGIN_SEGMENTS: &str = "margin/segments";
/// Points2D, `stage` = plan: the fingers, radius = finger radius, one colour per finger.
pub const PLAN_FINGERS: &str = "plan/fingers";
/// TextDocument (markdown), `stage` = plan: the plan summary (or why there is no cage).
pub const PLAN_SUMMARY: &str = "plan/summary";
/// Scalars on `generation`: the largest margin in the population (NaN while no genome has closure).
pub const SEARCH_BEST_MARGIN: &str = "search/best_margin";
/// Scalars on `generation`: the mean margin over genomes with closure (NaN if none).
pub const SEARCH_MEAN_MARGIN: &str = "search/mean_margin";
/// Scalars on `generation`: the least scatter among candidates (NaN if none yet).
pub const SEARCH_BEST_SCATTER: &str = "search/best_scatter";
/// Scalars on `generation`: the finger count of the attempt the generation belongs to.
pub const SEARCH_FINGERS: &str = "search/fingers";
/// Points2D on `generation`: every finger of every genome (colour = finger index in the genome).
pub const SEARCH_POPULATION: &str = "search/population";
/// BarChart at stage `search`: the best margin of every generation of the search, in order (all
/// attempts one after the other; a gap of NaN where no genome had closure), so the search shows on
/// the `stage` timeline too.
pub const SEARCH_HISTORY: &str = "search/history";
/// LineStrips2D on `sim_time`: the object's outline during the replay.
pub const SIM_OBJECT: &str = "sim/object";
/// Points2D on `sim_time`: the fingers during the replay (radius = finger radius).
pub const SIM_FINGERS: &str = "sim/fingers";
/// TextLog at the end of the replay (`stage` = replay, `sim_time` = last frame).
pub const SIM_VERDICT: &str = "sim/verdict";
/// LineStrips2D, `stage` = plan: each pocket of a concave target, its stretch of boundary closed
/// by its bridge (label: its depth).
pub const CONCAVE_POCKETS: &str = "concave/pockets";
/// Points2D, `stage` = plan: the fingers the concave re-search moved into a pocket (label: the
/// finger index), in their own colour.
pub const CONCAVE_RESEARCHED: &str = "concave/researched";
/// Points2D, `stage` = plan: the pocket candidates of the plan's re-search, one point per
/// candidate of each re-searched finger (label: `finger k #i` and the best fate a combination
/// holding it reached), coloured by that fate.
pub const CONCAVE_CANDIDATES: &str = "concave/candidates";
/// LineStrips2D on `theta`: the obstacles `O_i(θ_k)` of the fingers (drawn at the reference
/// point: strip positions are `c + t` for the blocked translations `t`), one colour per finger.
pub const VERIFY_OBSTACLES: &str = "verify/obstacles";
/// LineStrips2D on `theta`: the start's free cell in slice `k` (empty when the start
/// translation is in the unbounded outside cell or in an obstacle).
pub const VERIFY_FREE_CELL: &str = "verify/free_cell";
/// LineStrips2D, `stage` = verify: the reference point's track along the escape path.
pub const VERIFY_PATH: &str = "verify/path";
/// TextLog, `stage` = verify: the certified verdict with `M`, `δ`, `d_t`, `d*`, `ω*`.
pub const VERIFY_VERDICT: &str = "verify/verdict";
/// TextLog on `stage`: one line per stage (what it produced), and one per attempt of Algorithm 1.
pub const PIPELINE_LOG: &str = "pipeline/log";

/// The entity of finger `k`'s CC intersection: `cspace/cc/<k>`.
pub fn cc_entity(k: usize) -> String {
    format!("{CC_PREFIX}/{k}")
}
