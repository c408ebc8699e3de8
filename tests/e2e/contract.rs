//! The `caging.plan/1` JSON contract (DESIGN §9): every documented key is present with its
//! type, `hull`/`hull_exact` describe the planning body (the object's hull grown by the finger
//! radius), and the margin recomputed from the JSON alone — with geometry written here, not the
//! planner's — equals the reported one.

use super::*;

type P = [f64; 2];

fn xy(v: &Value, what: &str) -> P {
    let a = v
        .as_array()
        .unwrap_or_else(|| panic!("{what}: not an array: {v}"));
    assert_eq!(a.len(), 2, "{what}: [x, y]");
    [
        a[0].as_f64().unwrap_or_else(|| panic!("{what}: x")),
        a[1].as_f64().unwrap_or_else(|| panic!("{what}: y")),
    ]
}

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(o: P, a: P, b: P) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Convex hull, CCW (Andrew's monotone chain).
fn hull(mut pts: Vec<P>) -> Vec<P> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut h: Vec<P> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &P>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], p) <= 0.0 {
                h.pop();
            }
            h.push(p);
        }
        h.pop();
    }
    h
}

fn seg_dist(p: P, a: P, b: P) -> f64 {
    let (ab, ap) = (sub(b, a), sub(p, a));
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let d = [ap[0] - t * ab[0], ap[1] - t * ab[1]];
    d[0].hypot(d[1])
}

/// Signed distance from `p` to the convex polygon `poly` (CCW): negative inside.
fn signed_dist(p: P, poly: &[P]) -> f64 {
    if poly.len() == 1 {
        return sub(p, poly[0])[0].hypot(sub(p, poly[0])[1]);
    }
    let n = poly.len();
    let edges = (0..n).map(|i| (poly[i], poly[(i + 1) % n]));
    let inside = n >= 3 && edges.clone().all(|(a, b)| cross(a, b, p) >= 0.0);
    let d = edges
        .map(|(a, b)| seg_dist(p, a, b))
        .fold(f64::INFINITY, f64::min);
    if inside {
        -d
    } else {
        d
    }
}

/// `e(i, j)`: the depth of `q − p` in the difference body `K ⊕ −K` of `K = core ⊕ B(radius)`.
fn slack(p: P, q: P, diff_core: &[P], radius: f64) -> f64 {
    2.0 * radius - signed_dist(sub(q, p), diff_core)
}

fn check_contract(v: &Value, name: &str) {
    // Keys and types.
    assert_eq!(v["schema"], "caging.plan/1", "{name}");
    assert!(v["shape"]["name"].is_string(), "{name}: shape.name");
    assert!(v["shape"]["units"].is_string(), "{name}: shape.units");
    assert!(v["shape"]["convex"].is_boolean(), "{name}: shape.convex");
    for k in ["pivots", "min_fingers", "max_fingers", "seed"] {
        assert!(v["params"][k].is_u64(), "{name}: params.{k}");
    }
    assert!(v["params"]["solver"].is_string(), "{name}: params.solver");
    let hull_pts: Vec<P> = v["hull"]
        .as_array()
        .expect("hull")
        .iter()
        .map(|p| xy(p, "hull"))
        .collect();
    assert!(hull_pts.len() >= 3, "{name}: hull");
    let pivots = v["pivots"].as_array().expect("pivots");
    assert_eq!(
        pivots.len() as u64,
        v["params"]["pivots"].as_u64().unwrap(),
        "{name}"
    );
    for p in pivots {
        xy(&p["position"], "pivot position");
        xy(&p["normal"], "pivot normal");
    }
    for a in v["attempts"].as_array().expect("attempts") {
        assert!(a["fingers"].is_u64(), "{name}: attempts[].fingers");
        assert!(
            a["global_max"].is_f64() || a["global_max"].is_null(),
            "{name}: global_max"
        );
        assert!(a["tau"].is_f64(), "{name}: attempts[].tau");
        assert!(a["accepted"].is_boolean(), "{name}: attempts[].accepted");
    }
    assert!(v["timing_ms"]["total"].is_f64(), "{name}: timing_ms.total");
    let r = &v["result"];
    for k in ["margin", "scatter", "tau"] {
        assert!(r[k].is_f64(), "{name}: result.{k}");
    }
    let fingers = r["fingers"].as_array().expect("result.fingers");
    for f in fingers {
        assert!(
            f["pivot"].is_u64() && f["margin"].is_f64(),
            "{name}: finger"
        );
        xy(&f["normal"], "finger normal");
        assert_eq!(
            f["position"],
            pivots[f["pivot"].as_u64().unwrap() as usize]["position"],
            "{name}: fingers[].pivot indexes pivots"
        );
    }

    // The planning body: the object's hull grown by the finger radius.
    let finger_radius = v["params"]["finger_radius"]
        .as_f64()
        .expect("finger_radius");
    let body = &v["hull_exact"];
    let object = &v["object_hull"];
    let radius = body["radius"].as_f64().unwrap();
    let object_radius = object["radius"].as_f64().unwrap();
    assert!(
        (radius - (object_radius + finger_radius)).abs() <= 1e-12 * (1.0 + radius),
        "{name}: hull_exact.radius {radius} = object's {object_radius} + r {finger_radius}"
    );
    let core: Vec<P> = body["core"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| xy(p, "core"))
        .collect();
    assert_eq!(
        body["core"], object["core"],
        "{name}: grown from the object's core"
    );
    let scale = v["shape"]["boundary_length"].as_f64().unwrap();
    let tol = 1e-9 * scale;
    // `hull` samples the planning body's boundary: every point at distance `radius` from the
    // core (within the drawing's sampling error) — the grown body, not the object.
    let sampling = 1e-2 * scale;
    for p in &hull_pts {
        let d = signed_dist(*p, &hull(core.clone()));
        assert!(
            (d - radius).abs() <= sampling.max(tol),
            "{name}: hull point {p:?} at {d} from the core, radius {radius}"
        );
    }
    if radius > 0.0 {
        let mean = hull_pts
            .iter()
            .map(|p| signed_dist(*p, &hull(core.clone())))
            .sum::<f64>()
            / hull_pts.len() as f64;
        assert!(
            (mean - radius).abs() < 0.5 * radius,
            "{name}: hull is the grown body"
        );
    }
    // Finger centres lie on the planning body's boundary.
    let positions: Vec<P> = fingers
        .iter()
        .map(|f| xy(&f["position"], "position"))
        .collect();
    for p in &positions {
        let d = signed_dist(*p, &hull(core.clone()));
        assert!(
            (d - radius).abs() <= 1e-6 * scale,
            "{name}: finger {p:?} off the body ({d})"
        );
    }

    // Every margin from the JSON alone: D = K ⊕ −K with K = core ⊕ B(radius).
    let mut diffs = Vec::new();
    for a in &core {
        for b in &core {
            diffs.push(sub(*a, *b));
        }
    }
    let diff_core = hull(diffs);
    let n = positions.len();
    let e: Vec<f64> = (0..n)
        .map(|k| slack(positions[k], positions[(k + 1) % n], &diff_core, radius))
        .collect();
    for k in 0..n {
        let a_k = e[(k + n - 1) % n].min(e[k]);
        let reported = fingers[k]["margin"].as_f64().unwrap();
        assert!(
            (a_k - reported).abs() <= tol,
            "{name}: finger {k} margin {reported}, recomputed {a_k}"
        );
    }
    let b = e.iter().copied().fold(f64::INFINITY, f64::min);
    let reported = r["margin"].as_f64().unwrap();
    assert!(
        (b - reported).abs() <= tol,
        "{name}: margin {reported}, recomputed {b}"
    );
}

#[test]
fn plan_json_keys_types_body_and_margins_follow_the_contract() {
    let cases: [(&str, &[&str]); 5] = [
        ("polygon", &[]),
        ("polygon", &["--finger-radius", "0.005"]),
        ("rectangle", &["--finger-radius", "0.004"]),
        ("cylinder", &["--finger-radius", "0.01"]),
        ("assets/shapes/mug.json", &["--finger-radius", "0.003"]),
    ];
    for (shape, extra) in cases {
        let path = workspace_root().join(shape);
        let arg = if path.exists() {
            path.to_string_lossy().into_owned()
        } else {
            shape.to_string()
        };
        let mut args = vec!["plan", arg.as_str(), "--json"];
        args.extend_from_slice(extra);
        let out = caging(&args);
        assert_eq!(out.code, 0, "{shape} {extra:?}: {}", out.stderr);
        check_contract(&out.json(), &format!("{shape} {extra:?}"));
    }
}
