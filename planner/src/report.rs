//! The `caging.plan/1` JSON report (DESIGN §9) and the plan summary in markdown.

use crate::kernel::Vec2;
use crate::plan::{PlanOutcome, PlanReport};
use serde_json::{json, Value};

/// JSON schema name of [`plan_json`].
pub const PLAN_SCHEMA: &str = "caging.plan/1";

fn xy(v: Vec2) -> Value {
    json!([v.x, v.y])
}

/// The `caging.plan/1` object of a report.
pub fn plan_json(r: &PlanReport) -> Value {
    let hull = &r.convexified.hull;
    let hull_polygon: Vec<Value> = hull
        .sampled(1e-4 * hull.perimeter())
        .into_iter()
        .map(xy)
        .collect();
    let pivots: Vec<Value> = r
        .pivots
        .list
        .iter()
        .map(|p| json!({"position": xy(p.position), "normal": xy(p.normal), "contact": xy(p.contact)}))
        .collect();
    let attempts: Vec<Value> = r
        .attempts
        .iter()
        .map(|a| {
            json!({
                "fingers": a.fingers,
                "global_max": a.global_max,
                "best_set": a.best_set,
                "tau": a.threshold.map(|t| t.tau),
                "tau_abs": a.threshold.map(|t| t.tau_abs),
                "tau_px2": a.threshold.and_then(|t| t.tau_px2),
                "accepted": a.accepted,
                "ms": a.millis,
            })
        })
        .collect();
    let (result, no_cage) = match &r.outcome {
        PlanOutcome::Caged(p) => (
            json!({
                "fingers": p.fingers.iter().map(|f| json!({
                    "pivot": f.pivot,
                    "position": xy(f.position),
                    "contact": xy(f.contact),
                    "normal": xy(f.normal),
                    "margin": f.margin,
                })).collect::<Vec<_>>(),
                "margin": p.margin,
                "scatter": p.scatter,
                "tau": p.tau,
                "global_max": p.global_max,
                "pair_slacks": p.evaluation.pair_slacks,
                "limiting_pair": p.evaluation.limiting_pair,
            }),
            Value::Null,
        ),
        PlanOutcome::NoCage { best, reason } => (
            Value::Null,
            json!({
                "reason": reason.to_string(),
                "best_set": best.as_ref().map(|b| b.0.clone()),
                "best_margin": best.as_ref().map(|b| b.1),
            }),
        ),
    };
    let t = &r.timing;
    let mut out = json!({
        "schema": PLAN_SCHEMA,
        "shape": {
            "name": r.shape.name(),
            "units": r.shape.units(),
            "convex": r.convexified.convex,
            "solidity": r.convexified.solidity,
            "boundary_points": r.cloud.len(),
            "boundary_length": r.cloud.length(),
        },
        "params": {
            "pivots": r.params.pivots,
            "min_fingers": r.params.min_fingers,
            "max_fingers": r.params.max_fingers,
            "solver": r.solver.name(),
            "seed": r.params.seed,
            "finger_radius": r.params.finger_radius,
            "tau_rule": r.params.tau,
            "scatter": r.params.scatter,
        },
        "hull": hull_polygon,
        "hull_exact": {"core": hull.core.iter().map(|v| xy(*v)).collect::<Vec<_>>(), "radius": hull.radius},
        "pivots": pivots,
        "attempts": attempts,
        "result": result,
        "timing_ms": {
            "total": t.total, "boundary": t.boundary, "convexify": t.convexify,
            "pivots": t.pivots, "cspace": t.cspace, "search": t.search,
        },
    });
    if !no_cage.is_null() {
        out["no_cage"] = no_cage;
    }
    out
}

/// A markdown summary of the plan (the recordings' `plan/summary`, the viewer's text).
pub fn summary_markdown(r: &PlanReport) -> String {
    let u = &r.shape.units();
    let mut s = format!(
        "# Plan of `{}`\n\n{} pivots, solver `{}`, {} target (solidity {:.3})\n\n",
        r.shape.name(),
        r.pivots.len(),
        r.solver.name(),
        if r.convexified.convex {
            "convex"
        } else {
            "concave"
        },
        r.convexified.solidity
    );
    s.push_str("| fingers | gmax | τ | accepted |\n|---|---|---|---|\n");
    for a in &r.attempts {
        s.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            a.fingers,
            a.global_max
                .map_or("no closure".into(), |g| format!("{g:.6}")),
            a.threshold.map_or("–".into(), |t| format!("{:.6}", t.tau)),
            if a.accepted { "yes" } else { "no" }
        ));
    }
    match &r.outcome {
        PlanOutcome::Caged(p) => {
            s.push_str(&format!(
                "\n**margin b = {:.6} {u}**, scatter = {:.6} {u}, τ = {:.6} {u}\n\n",
                p.margin, p.scatter, p.tau
            ));
            s.push_str("| finger | pivot | x | y | margin a_k |\n|---|---|---|---|---|\n");
            for (k, f) in p.fingers.iter().enumerate() {
                s.push_str(&format!(
                    "| {k} | {} | {:.6} | {:.6} | {:.6} |\n",
                    f.pivot, f.position.x, f.position.y, f.margin
                ));
            }
        }
        PlanOutcome::NoCage { reason, .. } => s.push_str(&format!("\n**No cage**: {reason}\n")),
    }
    s
}

/// The human-readable table `caging plan` prints.
pub fn plan_table(r: &PlanReport) -> String {
    let u = &r.shape.units();
    let mut s = format!(
        "shape      {} ({} boundary points, {}, solidity {:.3}, units {u})\n",
        r.shape.name(),
        r.cloud.len(),
        if r.convexified.convex {
            "convex"
        } else {
            "concave: planned on its hull"
        },
        r.convexified.solidity
    );
    s.push_str(&format!(
        "pivots     {} at step {:.6} {u}, solver {}, finger radius {}\n\n",
        r.pivots.len(),
        r.pivots.step,
        r.solver.name(),
        r.params.finger_radius
    ));
    s.push_str(&format!(
        "{:>8} {:>14} {:>14} {:>9} {:>10}\n",
        "fingers", "gmax", "tau", "accepted", "ms"
    ));
    for a in &r.attempts {
        s.push_str(&format!(
            "{:>8} {:>14} {:>14} {:>9} {:>10.3}\n",
            a.fingers,
            a.global_max
                .map_or("no closure".into(), |g| format!("{g:.6}")),
            a.threshold.map_or("-".into(), |t| format!("{:.6}", t.tau)),
            if a.accepted { "yes" } else { "no" },
            a.millis
        ));
    }
    match &r.outcome {
        PlanOutcome::Caged(p) => {
            s.push_str(&format!(
                "\n{:>6} {:>6} {:>12} {:>12} {:>12} {:>12}\n",
                "finger", "pivot", "x", "y", "normal°", "margin"
            ));
            for (k, f) in p.fingers.iter().enumerate() {
                s.push_str(&format!(
                    "{:>6} {:>6} {:>12.6} {:>12.6} {:>12.2} {:>12.6}\n",
                    k,
                    f.pivot,
                    f.position.x,
                    f.position.y,
                    f.normal.y.atan2(f.normal.x).to_degrees(),
                    f.margin
                ));
            }
            s.push_str(&format!(
                "\nmargin b   {:.6} {u} (τ {:.6}, gmax {:.6})\nscatter    {:.6} {u}\n",
                p.margin, p.tau, p.global_max, p.scatter
            ));
        }
        PlanOutcome::NoCage { reason, .. } => s.push_str(&format!("\nno cage: {reason}\n")),
    }
    s.push_str(&format!("time       {:.3} ms\n", r.timing.total));
    s
}
