//! Plan recordings follow the layout of DESIGN §5 and match the plan's JSON.

use super::*;

/// Shapes of the layout test: the built-in Table 2 targets and outlines from `assets/`.
fn layout_shapes() -> Vec<String> {
    let mut shapes: Vec<String> = ["polygon", "rectangle", "cylinder"]
        .map(String::from)
        .to_vec();
    shapes.extend(
        asset_outlines()
            .into_iter()
            .map(|p| p.to_string_lossy().into_owned()),
    );
    shapes
}

fn check_static(rec: &Recording, json: &Value, shape: &str) {
    for e in STATIC_ENTITIES {
        let row = rec.only(e);
        assert!(
            row.is_static && row.times.is_empty(),
            "{shape}: {e} must be static"
        );
    }
    let s = scale(json);
    let boundary_points = json["shape"]["boundary_points"].as_u64().unwrap() as usize;
    assert_eq!(
        rec.only("shape/boundary").positions().len(),
        boundary_points,
        "{shape}: boundary cloud"
    );
    assert_eq!(
        rec.only("shape/normals").vectors().len(),
        boundary_points,
        "{shape}: one normal per boundary point"
    );
    let hull = json["hull"].as_array().unwrap();
    let strips = rec.only("shape/hull").strips();
    assert_eq!(strips.len(), 1, "{shape}: one hull strip");
    assert_eq!(
        strips[0].len(),
        hull.len() + 1,
        "{shape}: hull strip is the JSON hull, closed"
    );
    assert!(
        strips[0]
            .iter()
            .zip(hull)
            .all(|(p, q)| close(*p, json_xy(q), s)),
        "{shape}: hull vertices"
    );
    let pivots = json["pivots"].as_array().unwrap();
    let row = rec.only("pivots");
    let positions = row.positions();
    assert_eq!(positions.len(), pivots.len(), "{shape}: pivot count");
    assert!(
        positions
            .iter()
            .zip(pivots)
            .all(|(p, q)| close(*p, json_xy(&q["position"]), s)),
        "{shape}: pivot positions"
    );
    let labels: Vec<String> = (0..pivots.len()).map(|i| i.to_string()).collect();
    assert_eq!(
        row.texts("Points2D:labels"),
        labels,
        "{shape}: pivot labels"
    );
    assert_eq!(
        rec.only("cspace/difference_body").strips().len(),
        1,
        "{shape}: difference body"
    );
    assert!(
        !rec.only("shape/outline").strips().is_empty(),
        "{shape}: outline"
    );
}

pub(crate) fn check_plan(rec: &Recording, json: &Value, shape: &str, finger_radius: f64) {
    let plan_stage = Stage::Plan.index();
    let result = &json["result"];
    let fingers = result["fingers"].as_array().unwrap();
    let n = fingers.len();
    let s = scale(json);
    for k in 0..n {
        let row = rec.only(&format!("cspace/cc/{k}"));
        assert_eq!(
            row.times,
            BTreeMap::from([("stage".to_string(), plan_stage)]),
            "{shape}: cspace/cc/{k} on stage"
        );
        assert_eq!(
            row.colors("LineStrips2D:colors"),
            vec![finger_color(k)],
            "{shape}: cspace/cc/{k} colour"
        );
        assert!(
            row.strips().len() <= 1,
            "{shape}: cspace/cc/{k} is one region"
        );
    }
    assert!(
        rec.rows_of(&format!("cspace/cc/{n}")).is_empty(),
        "{shape}: one CC region per finger, no more"
    );
    let palette: Vec<[u8; 4]> = (0..n).map(finger_color).collect();

    let any_researched = fingers
        .iter()
        .any(|f| f["researched"].as_bool() == Some(true));
    let segments = rec.only("margin/segments");
    assert_eq!(segments.time("stage"), Some(plan_stage));
    let strips = segments.strips();
    assert_eq!(strips.len(), n, "{shape}: one breaking segment per finger");
    for (k, (strip, f)) in strips.iter().zip(fingers).enumerate() {
        assert_eq!(strip.len(), 2, "{shape}: segment {k} has two ends");
        let margin = f["margin"].as_f64().unwrap();
        // `fingers[].margin` is a_k of the finger as placed, also for a re-searched concave
        // plan (its segments are drawn at the moved fingers; the hull plan's a_k is
        // `hull_margin`, the certified tolerance `concave.d_t` / `concave.d_star`).
        assert!(
            (dist(strip[0], strip[1]) - margin).abs() <= 1e-5 * s,
            "{shape}: segment {k} length vs a_k {margin}"
        );
        if any_researched {
            assert!(
                f["hull_margin"].as_f64().is_some(),
                "{shape}: a concave finger {k} names its hull plan's a_k"
            );
        }
        assert!(
            close(strip[0], json_xy(&f["position"]), s),
            "{shape}: segment {k} starts at finger {k}"
        );
    }
    assert_eq!(
        segments.colors("LineStrips2D:colors"),
        palette,
        "{shape}: segment colours"
    );

    let row = rec.only("plan/fingers");
    assert_eq!(row.time("stage"), Some(plan_stage));
    let positions = row.positions();
    assert_eq!(positions.len(), n, "{shape}: finger count");
    assert!(
        positions
            .iter()
            .zip(fingers)
            .all(|(p, f)| close(*p, json_xy(&f["position"]), s)),
        "{shape}: finger positions"
    );
    assert_eq!(
        row.colors("Points2D:colors"),
        palette,
        "{shape}: finger colours"
    );
    let radii = row.radii("Points2D:radii");
    assert_eq!(radii.len(), 1);
    if finger_radius > 0.0 {
        assert!(
            (f64::from(radii[0]) - finger_radius).abs() < 1e-7,
            "{shape}: radius = finger radius"
        );
    } else {
        assert!(
            radii[0] < 0.0,
            "{shape}: point fingers drawn with a UI-point marker"
        );
    }

    let summary = rec.only("plan/summary").texts("TextDocument:text").concat();
    let margin = format!("{:.6}", result["margin"].as_f64().unwrap());
    assert!(
        summary.contains(&format!("margin b = {margin}")),
        "{shape}: summary names margin {margin}:\n{summary}"
    );
    assert_eq!(
        rec.only("plan/summary").texts("TextDocument:media_type"),
        vec!["text/markdown".to_string()]
    );
    // The log's plan line names the same margin (for a concave target the hull plan's `b`,
    // not the margin of the re-searched fingers drawn).
    let log: Vec<String> = rec
        .rows_of("pipeline/log")
        .iter()
        .flat_map(|r| r.texts("TextLog:text"))
        .filter(|t| t.starts_with("plan: "))
        .collect();
    assert!(
        log.len() == 1 && log[0].contains(&format!("margin b = {margin}")),
        "{shape}: the log's plan line names margin {margin}: {log:?}"
    );
}

fn check_log_and_blueprint(rec: &Recording, shape: &str) {
    let stages: BTreeSet<i64> = rec
        .rows_of("pipeline/log")
        .iter()
        .filter_map(|r| r.time("stage"))
        .collect();
    for st in [
        Stage::Boundary,
        Stage::Pivots,
        Stage::Convexify,
        Stage::Cspace,
        Stage::Search,
        Stage::Plan,
    ] {
        assert!(
            stages.contains(&st.index()),
            "{shape}: pipeline/log has no line for stage {}",
            st.name()
        );
    }
    assert_eq!(
        rec.timelines.get("stage"),
        Some(&TimeType::Sequence),
        "{shape}: stage is a sequence"
    );
    let views: BTreeSet<&str> = rec.blueprint_views.iter().map(String::as_str).collect();
    for v in ["2D", "TextLog", "TextDocument"] {
        assert!(
            views.contains(v),
            "{shape}: default blueprint lacks a {v} view (has {views:?})"
        );
    }
    // No GA ran: no search view that would open empty (issue 13).
    for v in ["TimeSeries", "BarChart"] {
        assert!(
            !views.contains(v),
            "{shape}: default blueprint has an empty {v} view (has {views:?})"
        );
    }
}

#[test]
fn plan_recordings_follow_the_layout_and_match_the_json() {
    let dir = TempDir::new("layout");
    for shape in layout_shapes() {
        let (json, rec, _) = plan_saved(&dir, &shape, &[]);
        assert_eq!(rec.app_id, "caging_plan");
        check_static(&rec, &json, &shape);
        check_plan(&rec, &json, &shape, 0.0);
        check_log_and_blueprint(&rec, &shape);
        let n = json["result"]["fingers"].as_array().unwrap().len();
        let mut expected: BTreeSet<String> =
            STATIC_ENTITIES.iter().map(|e| e.to_string()).collect();
        expected.extend((0..n).map(|k| format!("cspace/cc/{k}")));
        expected.extend(
            [
                "margin/segments",
                "plan/fingers",
                "plan/summary",
                "pipeline/log",
            ]
            .map(String::from),
        );
        if !json["concave"].is_null() {
            // A concave target also records its pockets and the re-searched fingers.
            expected.extend(
                [
                    "concave/pockets",
                    "concave/researched",
                    "concave/candidates",
                ]
                .map(String::from),
            );
        }
        let found: BTreeSet<String> = rec.entities().into_iter().map(String::from).collect();
        assert_eq!(found, expected, "{shape}: entities of an exact-solver plan");
    }
}

#[test]
fn finger_radius_is_the_drawn_radius() {
    let dir = TempDir::new("radius");
    let (json, rec, _) = plan_saved(&dir, "rectangle", &["--finger-radius", "0.004"]);
    check_plan(&rec, &json, "rectangle", 0.004);
}
