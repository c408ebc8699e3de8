//! A GA plan's recording: one row per generation, the best margin never falls.

use super::*;
use crate::layout::check_plan;

/// Collects the GA generations the planner reports.
#[derive(Default)]
struct Generations(Vec<GenerationReport>);

impl caging_planner::search::SearchObserver for Generations {
    fn generation(&mut self, report: &GenerationReport) {
        self.0.push(report.clone());
    }
}
impl caging_planner::etplanning::AttemptObserver for Generations {}
impl Recorder for Generations {}

fn ga_generations(shape: &caging_planner::input::Shape, seed: u64) -> Vec<GenerationReport> {
    let mut g = Generations::default();
    let params = PlanParams {
        solver: SolverKind::Ga,
        seed,
        ..PlanParams::default()
    };
    plan_with_recorder(shape, &params, &mut g).expect("plan");
    g.0
}

fn by_generation<'a>(rec: &'a Recording, entity: &str) -> BTreeMap<i64, &'a Row> {
    let rows = rec.rows_of(entity);
    let map: BTreeMap<i64, &Row> = rows
        .iter()
        .map(|r| {
            assert_eq!(
                r.times.keys().collect::<Vec<_>>(),
                ["generation"],
                "{entity}: only on the generation timeline"
            );
            (r.time("generation").unwrap(), *r)
        })
        .collect();
    assert_eq!(map.len(), rows.len(), "{entity}: one row per generation");
    map
}

#[test]
fn ga_recording_has_one_row_per_generation_and_monotone_best_margin() {
    let dir = TempDir::new("ga");
    let seed = 3;
    let (json, rec, _) = plan_saved(
        &dir,
        "polygon",
        &["--solver", "ga", "--seed", &seed.to_string()],
    );
    let reports = ga_generations(&caging_planner::input::builtin::polygon(), seed);
    assert!(reports.len() > 10, "the GA ran");
    let views: BTreeSet<&str> = rec.blueprint_views.iter().map(String::as_str).collect();
    for v in ["2D", "BarChart", "TimeSeries", "TextLog", "TextDocument"] {
        assert!(
            views.contains(v),
            "GA blueprint lacks a {v} view (has {views:?})"
        );
    }
    let history = rec.rows_of("search/history");
    assert_eq!(history.len(), 1, "search/history: one bar chart");
    assert_eq!(
        history[0].time("stage"),
        Some(Stage::Search.index()),
        "search/history at the search stage"
    );
    assert_eq!(rec.timelines.get("generation"), Some(&TimeType::Sequence));
    let indices: Vec<i64> = reports.iter().map(|r| r.index as i64).collect();
    assert_eq!(
        indices,
        (0..reports.len() as i64).collect::<Vec<_>>(),
        "generation indices count the whole search"
    );
    let fingers = by_generation(&rec, "search/fingers");
    let best = by_generation(&rec, "search/best_margin");
    for e in SEARCH_ENTITIES {
        let rows = by_generation(&rec, e);
        assert_eq!(
            rows.keys().copied().collect::<Vec<_>>(),
            indices,
            "{e}: one row per GA generation"
        );
    }
    let population = by_generation(&rec, "search/population");
    for r in &reports {
        let i = r.index as i64;
        assert_eq!(fingers[&i].scalar(), r.fingers as f64);
        let logged = best[&i].scalar();
        if r.best_margin.is_finite() {
            assert_eq!(logged, r.best_margin, "generation {i}: best margin");
        } else {
            assert!(
                logged.is_nan(),
                "generation {i}: no closure is logged as NaN"
            );
        }
        let points = population[&i];
        assert_eq!(
            points.positions().len(),
            r.population.len() * r.fingers,
            "generation {i}: population fingers"
        );
        let colors = points.colors("Points2D:colors");
        assert_eq!(
            colors[..r.fingers],
            (0..r.fingers).map(finger_color).collect::<Vec<_>>()[..],
            "population colours"
        );
    }
    // Elitism keeps the largest-margin genome: within an attempt the best margin never falls.
    let mut per_attempt: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    for (i, row) in &best {
        let n = fingers[i].scalar() as u64;
        let m = row.scalar();
        per_attempt
            .entry(n)
            .or_default()
            .push(if m.is_nan() { f64::NEG_INFINITY } else { m });
    }
    assert!(!per_attempt.is_empty());
    for (n, series) in &per_attempt {
        assert!(
            series.windows(2).all(|w| w[1] >= w[0]),
            "{n} fingers: best margin decreased: {series:?}"
        );
    }
    check_plan(&rec, &json, "polygon", 0.0);
    let found = rec.entities();
    for e in SEARCH_ENTITIES {
        assert!(found.contains(e), "GA recording lacks {e}");
    }
}

pub(crate) fn best_margin_is_monotone(rec: &Recording, name: &str) {
    let fingers = by_generation(rec, "search/fingers");
    let mut last: BTreeMap<u64, f64> = BTreeMap::new();
    for (i, row) in by_generation(rec, "search/best_margin") {
        let m = row.scalar();
        let m = if m.is_nan() { f64::NEG_INFINITY } else { m };
        let prev = last
            .insert(fingers[&i].scalar() as u64, m)
            .unwrap_or(f64::NEG_INFINITY);
        assert!(m >= prev, "{name}: best margin fell at generation {i}");
    }
}
