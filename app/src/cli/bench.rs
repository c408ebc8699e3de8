//! `caging bench [DIR…] [--pivots N] [--fingers 3,4] [--json]` (issue 3): every outline of the
//! given folders planned by the exhaustive, exact and GA solvers side by side.
//!
//! Per shape: each solver's Algorithm 1 time, margin `b` and scatter; whether exact and
//! exhaustive agree bit for bit (margin and scatter, and `gmax` per finger count); and for the
//! GA, per finger count, the ratio of its `gmax` to the exact `gmax` and the generation at which
//! it first reached its best. The summary gives medians and the share of shapes where the GA
//! reached ≥ 99 % of the exact `gmax` at the largest finger count.

use super::common::{emit_report, PlanFlags};
use super::{CliError, CliResult, EXIT_FAILURE, EXIT_OK};
use caging_planner::cspace::PairTable;
use caging_planner::etplanning::{et_planning, EtParams, Selection};
use caging_planner::input::{load_shape, Shape};
use caging_planner::plan::{prepare, PlanParams, Prepared, Timing};
use caging_planner::search::exact::Exact;
use caging_planner::search::exhaustive::Exhaustive;
use caging_planner::search::ga::Ga;
use caging_planner::search::SetSearch;
use caging_planner::tau::TauContext;
use clap::Args;
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `caging bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Folders of outlines (.json, .png); default `assets/shapes`.
    pub dirs: Vec<PathBuf>,
    /// Finger counts at which the GA's gmax is compared with the exact one.
    #[arg(long, value_delimiter = ',', default_values_t = vec![3usize, 4])]
    pub fingers: Vec<usize>,
    /// Skip the exhaustive solver (it grows as N^n).
    #[arg(long)]
    pub no_exhaustive: bool,
    #[command(flatten)]
    pub flags: PlanFlags,
    /// Print `caging.bench/1` JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write the `caging.bench/1` JSON to this file (atomically).
    #[arg(long, value_name = "FILE.json")]
    pub save: Option<PathBuf>,
}

/// One solver's run of Algorithm 1 on one shape.
#[derive(Clone, Debug)]
struct SolverRun {
    ms: f64,
    fingers: Option<usize>,
    margin: Option<f64>,
    scatter: Option<f64>,
    gmax: Vec<(usize, Option<f64>)>,
}

/// The GA against the exact optimum at one finger count.
#[derive(Clone, Debug)]
struct GaQuality {
    fingers: usize,
    ratio: Option<f64>,
    found_at: usize,
    generations: usize,
}

#[derive(Clone, Debug)]
struct Row {
    name: String,
    pivots: usize,
    exhaustive: Option<SolverRun>,
    exact: SolverRun,
    ga: SolverRun,
    agree: Option<bool>,
    quality: Vec<GaQuality>,
}

fn shape_files(dirs: &[PathBuf]) -> Result<Vec<PathBuf>, CliError> {
    let mut files = Vec::new();
    for d in dirs {
        let entries = std::fs::read_dir(d).map_err(|e| {
            CliError::input(format!("{}: cannot read the folder: {e}", d.display()))
        })?;
        for e in entries.flatten() {
            let p = e.path();
            let ext = p
                .extension()
                .and_then(|x| x.to_str())
                .map(str::to_ascii_lowercase);
            if matches!(ext.as_deref(), Some("json" | "png")) {
                files.push(p);
            }
        }
    }
    files.sort();
    Ok(files)
}

fn run_solver(
    table: &PairTable,
    et: &EtParams,
    ctx: &TauContext,
    solver: &mut dyn SetSearch,
) -> Result<SolverRun, CliError> {
    let t = Instant::now();
    let (attempts, sel) = et_planning(table, et, ctx, solver, &mut ()).map_err(CliError::input)?;
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let gmax = attempts.iter().map(|a| (a.fingers, a.global_max)).collect();
    Ok(match sel {
        Selection::Caged { chosen, .. } => SolverRun {
            ms,
            fingers: Some(chosen.fingers.len()),
            margin: Some(chosen.margin),
            scatter: Some(chosen.scatter),
            gmax,
        },
        Selection::NoCage { .. } => SolverRun {
            ms,
            fingers: None,
            margin: None,
            scatter: None,
            gmax,
        },
    })
}

fn bench_shape(
    shape: &Shape,
    params: &PlanParams,
    fingers: &[usize],
    exhaustive: bool,
) -> Result<Row, CliError> {
    params.validate(shape).map_err(CliError::input)?;
    let prep = prepare(shape, params, &mut (), &mut Timing::default());
    let table = &prep.table;
    let et = Prepared::et_params(params);
    let ctx = prep.tau_context(shape);
    let ga_params = params.ga.clone();
    let seed = params.seed;
    let exh = if exhaustive {
        Some(run_solver(table, &et, &ctx, &mut Exhaustive)?)
    } else {
        None
    };
    let exact = run_solver(table, &et, &ctx, &mut Exact)?;
    let ga = run_solver(table, &et, &ctx, &mut Ga::new(ga_params.clone(), seed))?;
    let agree = exh.as_ref().map(|x| {
        x.margin.map(f64::to_bits) == exact.margin.map(f64::to_bits)
            && x.scatter.map(f64::to_bits) == exact.scatter.map(f64::to_bits)
            && fingers.iter().all(|&n| {
                let a = caging_planner::search::exhaustive::max_margin(table, n, &())
                    .ok()
                    .flatten()
                    .map(|m| m.margin.to_bits());
                let b = caging_planner::search::exact::max_margin(table, n, &())
                    .ok()
                    .flatten()
                    .map(|m| m.margin.to_bits());
                a == b
            })
    });
    let quality = fingers
        .iter()
        .filter(|&&n| n >= 3 && n <= table.len())
        .map(|&n| {
            let best = caging_planner::search::exact::max_margin(table, n, &())
                .ok()
                .flatten()
                .map(|m| m.margin);
            let mut g = Ga::new(ga_params.clone(), seed);
            let got = g
                .max_margin(table, n, &mut ())
                .ok()
                .flatten()
                .map(|m| m.margin);
            let (_, found_at, generations) = g.stats.max_phase.last().copied().unwrap_or((n, 0, 0));
            let ratio = match (best, got) {
                (Some(b), Some(x)) if b > 0.0 => Some(x / b),
                (Some(_), None) => Some(0.0),
                _ => None,
            };
            GaQuality {
                fingers: n,
                ratio,
                found_at,
                generations,
            }
        })
        .collect();
    Ok(Row {
        name: shape.name().to_string(),
        pivots: table.len(),
        exhaustive: exh,
        exact,
        ga,
        agree,
        quality,
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn fmt_opt(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.6}"))
}

/// The folders to read: the given ones, or `assets/shapes`.
fn bench_dirs(args: &BenchArgs) -> Vec<PathBuf> {
    if args.dirs.is_empty() {
        vec![PathBuf::from("assets/shapes")]
    } else {
        args.dirs.clone()
    }
}

/// Every file benched, with its row or its error message.
type Benched = (Vec<(PathBuf, Row)>, Vec<(PathBuf, String)>);

/// Benches every file, printing progress to `err` on long runs.
fn bench_files(
    files: &[PathBuf],
    params: &PlanParams,
    args: &BenchArgs,
    err: &mut dyn Write,
) -> Benched {
    let mut rows = Vec::new();
    let mut errors = Vec::new();
    let start = Instant::now();
    for (k, f) in files.iter().enumerate() {
        if files.len() > 20 && (k % 25 == 0 || k + 1 == files.len()) {
            let _ = writeln!(
                err,
                "[{}/{}] {} ({:.1} s)",
                k + 1,
                files.len(),
                f.display(),
                start.elapsed().as_secs_f64()
            );
        }
        match load_shape(f)
            .map_err(CliError::input)
            .and_then(|s| bench_shape(&s, params, &args.fingers, !args.no_exhaustive))
        {
            Ok(r) => rows.push((f.clone(), r)),
            Err(e) => errors.push((f.clone(), e.message)),
        }
    }
    (rows, errors)
}

/// The bench's summary: medians, agreement and the GA's quality at the largest finger count.
struct Summary {
    json: Value,
    agree: usize,
    compared: usize,
    top: usize,
}

fn summarise(benched: &Benched, params: &PlanParams, fingers: &[usize]) -> Summary {
    let (rows, errors) = benched;
    let top = fingers.iter().copied().max().unwrap_or(4);
    let ratios: Vec<f64> = rows
        .iter()
        .filter_map(|(_, r)| {
            r.quality
                .iter()
                .find(|q| q.fingers == top)
                .and_then(|q| q.ratio)
        })
        .collect();
    let reached = ratios.iter().filter(|&&r| r >= 0.99).count();
    let agree = rows.iter().filter(|(_, r)| r.agree == Some(true)).count();
    let compared = rows.iter().filter(|(_, r)| r.agree.is_some()).count();
    let med =
        |f: &dyn Fn(&Row) -> Option<f64>| median(rows.iter().filter_map(|(_, r)| f(r)).collect());
    let json = json!({
        "shapes": rows.len(),
        "errors": errors.len(),
        "pivots": params.pivots,
        "median_ms": {
            "exhaustive": med(&|r| r.exhaustive.as_ref().map(|x| x.ms)),
            "exact": med(&|r| Some(r.exact.ms)),
            "ga": med(&|r| Some(r.ga.ms)),
        },
        "exact_equals_exhaustive": {"agree": agree, "compared": compared},
        "ga_ratio_fingers": top,
        "ga_median_ratio": median(ratios.clone()),
        "ga_share_at_least_99": if ratios.is_empty() { f64::NAN } else { reached as f64 / ratios.len() as f64 },
        "ga_median_found_at": med(&|r| r.quality.iter().find(|q| q.fingers == top).map(|q| q.found_at as f64)),
    });
    Summary {
        json,
        agree,
        compared,
        top,
    }
}

/// The `caging.bench/1` JSON.
fn bench_json(benched: &Benched, summary: &Summary) -> Value {
    let (rows, errors) = benched;
    let rows_json: Vec<_> = rows
        .iter()
        .map(|(f, r)| {
            let run = |s: &SolverRun| json!({"ms": s.ms, "fingers": s.fingers, "margin": s.margin, "scatter": s.scatter,
                "gmax": s.gmax.iter().map(|(n, g)| json!({"fingers": n, "global_max": g})).collect::<Vec<_>>()});
            json!({
                "file": f.display().to_string(), "name": r.name, "pivots": r.pivots,
                "exhaustive": r.exhaustive.as_ref().map(run), "exact": run(&r.exact), "ga": run(&r.ga),
                "exact_equals_exhaustive": r.agree,
                "ga_quality": r.quality.iter().map(|q| json!({"fingers": q.fingers, "ratio": q.ratio, "found_at": q.found_at, "generations": q.generations})).collect::<Vec<_>>(),
            })
        })
        .collect();
    let errs: Vec<_> = errors
        .iter()
        .map(|(f, m)| json!({"file": f.display().to_string(), "error": m}))
        .collect();
    json!({"schema": "caging.bench/1", "rows": rows_json, "errors": errs, "summary": summary.json})
}

/// One table line of a shape.
fn row_line(r: &Row) -> String {
    let q: Vec<String> = r
        .quality
        .iter()
        .map(|q| {
            format!(
                "{}: {} @{}",
                q.fingers,
                q.ratio.map_or("-".into(), |x| format!("{x:.4}")),
                q.found_at
            )
        })
        .collect();
    format!(
        "{:<22} {:>5} | {:>9} {:>10} | {:>9.3} {:>10} | {:>9.3} {:>10} | {:>5} | {}",
        truncate(&r.name, 22),
        r.pivots,
        r.exhaustive
            .as_ref()
            .map_or("-".into(), |x| format!("{:.3}", x.ms)),
        r.exhaustive
            .as_ref()
            .map_or("-".into(), |x| fmt_opt(x.margin)),
        r.exact.ms,
        fmt_opt(r.exact.margin),
        r.ga.ms,
        fmt_opt(r.ga.margin),
        r.agree.map_or("-", |a| if a { "yes" } else { "NO" }),
        q.join(", ")
    )
}

/// The bench as a table: a header, one line per shape, the errors, the summary.
#[allow(clippy::write_literal)] // the header's literals line up with the rows' format string
fn write_table(
    out: &mut dyn Write,
    benched: &Benched,
    summary: &Summary,
    pivots: usize,
) -> std::io::Result<()> {
    let (rows, errors) = benched;
    writeln!(
        out,
        "{:<22} {:>5} | {:>9} {:>10} | {:>9} {:>10} | {:>9} {:>10} | {:>5} | {}",
        "shape",
        "N",
        "exh ms",
        "exh b",
        "exact ms",
        "exact b",
        "ga ms",
        "ga b",
        "same",
        "ga gmax/exact (n: ratio @gen)"
    )?;
    for (_, r) in rows {
        writeln!(out, "{}", row_line(r))?;
    }
    for (f, m) in errors {
        writeln!(out, "error: {}: {m}", f.display())?;
    }
    let s = &summary.json;
    writeln!(
        out,
        "\nsummary: {} shapes ({} errors) at {} pivots; median ms: exhaustive {:.3}, exact {:.3}, ga {:.3}; exact = exhaustive on {}/{}; GA gmax ≥ 99 % of exact at n = {} on {:.1} % of shapes (median ratio {:.4}, median generation {})",
        rows.len(),
        errors.len(),
        pivots,
        s["median_ms"]["exhaustive"].as_f64().unwrap_or(f64::NAN),
        s["median_ms"]["exact"].as_f64().unwrap_or(f64::NAN),
        s["median_ms"]["ga"].as_f64().unwrap_or(f64::NAN),
        summary.agree,
        summary.compared,
        summary.top,
        100.0 * s["ga_share_at_least_99"].as_f64().unwrap_or(f64::NAN),
        s["ga_median_ratio"].as_f64().unwrap_or(f64::NAN),
        s["ga_median_found_at"].as_f64().unwrap_or(f64::NAN),
    )
}

/// Runs `caging bench`.
pub fn run(args: BenchArgs, out: &mut dyn Write, err: &mut dyn Write) -> CliResult {
    let dirs = bench_dirs(&args);
    let files = shape_files(&dirs)?;
    if files.is_empty() {
        let names: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
        return Err(CliError::input(format!(
            "no .json or .png shape in {}",
            names.join(", ")
        )));
    }
    let params = args.flags.to_params()?;
    let benched = bench_files(&files, &params, &args, err);
    let summary = summarise(&benched, &params, &args.fingers);
    let doc = bench_json(&benched, &summary);
    emit_report(&doc, args.save.as_deref(), args.json, out, |o| {
        write_table(o, &benched, &summary, params.pivots)
    })?;
    Ok(if summary.compared > summary.agree {
        EXIT_FAILURE
    } else {
        EXIT_OK
    })
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        s.chars().take(n - 1).collect::<String>() + "…"
    }
}
