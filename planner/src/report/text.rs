//! The plan as text: the markdown summary (the recordings' `plan/summary`, the viewer's text)
//! and the table `caging plan` prints.

use crate::plan::{PlanOutcome, PlanReport};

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
                    "| {k}{} | {} | {:.6} | {:.6} | {:.6} |\n",
                    finger_mark(f),
                    f.pivot,
                    f.position.x,
                    f.position.y,
                    f.margin
                ));
            }
        }
        PlanOutcome::NoCage { reason, .. } => s.push_str(&format!("\n**No cage**: {reason}\n")),
    }
    if let Some(c) = &r.concave {
        s.push_str(&format!(
            "\n**Concave target** ({} pockets): {}\n",
            c.pockets.len(),
            c.note
        ));
        s.push_str(&concave_margins(r, c));
        s.push_str("\n(`*` re-searched into a pocket, `!` touches air)\n");
    }
    s
}

/// `*` for a re-searched finger, `!` for one touching air, nothing otherwise.
fn finger_mark(f: &crate::outcome::PlannedFinger) -> &'static str {
    match (f.researched, f.on_object) {
        (true, _) => "*",
        (false, false) => "!",
        (false, true) => "",
    }
}

/// The honest margins of a concave plan: `b_hull` against the true object's `d_t`, `d*`.
fn concave_margins(r: &PlanReport, c: &crate::concave::ConcaveReport) -> String {
    let u = r.shape.units();
    let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.6} {u}"));
    let m = c.margins.as_ref();
    format!(
        "b_hull {} (the hull's, not the object's); true object: d_t {}, d* {}\n",
        f(c.b_hull),
        f(m.and_then(|m| m.d_t.as_ref()).map(|b| b.caged)),
        f(m.and_then(|m| m.d_star.as_ref()).map(|b| b.caged)),
    )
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
            "concave: planned on its hull, re-searched on its pockets"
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
                    format!("{k}{}", finger_mark(f)),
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
    if let Some(c) = &r.concave {
        s.push_str(&format!(
            "concave    {} pockets; {}\n           {}           (* re-searched into a pocket, ! touches air)\n",
            c.pockets.len(),
            c.note,
            concave_margins(r, c)
        ));
    }
    s.push_str(&format!("time       {:.3} ms\n", r.timing.total));
    s
}
