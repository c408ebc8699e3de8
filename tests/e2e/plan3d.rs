//! `caging plan … --dim 3` (issue 12, DESIGN §11): the dimension detected from the argument,
//! the table, the `caging.plan3d/1` contract — b and b_pair recomputed from the JSON alone —
//! non-convex meshes planned on their hull, determinism, bad meshes (exit 2, one line naming
//! the file, no recording left behind; as a process in `app/tests/app/plan3d.rs`) and the 3D
//! recording read back.

use caging_e2e::{caging, workspace_root, Output, TempDir};
use serde_json::Value;
use std::path::PathBuf;

type V3 = [f64; 3];

fn mesh(name: &str) -> String {
    let p: PathBuf = workspace_root().join("assets/meshes").join(name);
    p.to_str().unwrap().to_string()
}

fn v3(v: &Value) -> V3 {
    let a = v.as_array().expect("[x, y, z]");
    assert_eq!(a.len(), 3, "{v}");
    [0, 1, 2].map(|k| a[k].as_f64().unwrap())
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The hull `A` of a plan as read from its JSON: vertices and facet planes.
struct Hull {
    vertices: Vec<V3>,
    planes: Vec<(V3, f64)>,
    triangles: Vec<[usize; 3]>,
    radius: f64,
}

impl Hull {
    fn of(json: &Value) -> Self {
        let h = &json["hull"];
        let idx = |v: &Value| v.as_u64().unwrap() as usize;
        Self {
            vertices: h["vertices"].as_array().unwrap().iter().map(v3).collect(),
            planes: h["planes"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| (v3(&p["normal"]), p["offset"].as_f64().unwrap()))
                .collect(),
            triangles: h["faces"]
                .as_array()
                .unwrap()
                .iter()
                .map(|t| [idx(&t[0]), idx(&t[1]), idx(&t[2])])
                .collect(),
            radius: h["finger_radius"].as_f64().unwrap(),
        }
    }

    /// `min_f (h_f − n_f · y)`: the depth of `y` in `A` where it is non-negative.
    fn core_slack(&self, y: V3) -> f64 {
        self.planes
            .iter()
            .map(|&(n, h)| h - dot(n, y))
            .fold(f64::INFINITY, f64::min)
    }

    /// Depth of `x` in the obstacle `O = p − A ⊕ B(r)`, for `p − x` inside `A`.
    fn obstacle_depth(&self, p: V3, x: V3) -> f64 {
        let s = self.core_slack(sub(p, x));
        assert!(
            s >= -1e-12,
            "the deepest point reaches the obstacle's core ({s})"
        );
        s + self.radius
    }

    /// Support of `D = A ⊕ (−A)` in direction `u`: `h_A(u) + h_A(−u)`.
    fn support_d(&self, u: V3) -> f64 {
        let d: Vec<f64> = self.vertices.iter().map(|&v| dot(u, v)).collect();
        d.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - d.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// A superset of `D`'s facet normals with `D`'s support there: ±the planes' normals and
    /// ±every cross product of two edge directions of the triangulation.
    fn difference_normals(&self) -> Vec<(V3, f64)> {
        let mut dirs: Vec<V3> = Vec::new();
        for t in &self.triangles {
            for k in 0..3 {
                let e = sub(self.vertices[t[(k + 1) % 3]], self.vertices[t[k]]);
                let len = dot(e, e).sqrt();
                let e = e.map(|x| x / len);
                if !dirs.iter().any(|d| dot(*d, e).abs() > 1.0 - 1e-12) {
                    dirs.push(e);
                }
            }
        }
        let mut normals: Vec<V3> = self.planes.iter().map(|p| p.0).collect();
        for (i, a) in dirs.iter().enumerate() {
            for b in &dirs[i + 1..] {
                let c = cross(*a, *b);
                let len = dot(c, c).sqrt();
                normals.push(c.map(|x| x / len));
            }
        }
        normals
            .into_iter()
            .flat_map(|n| [n, n.map(|x| -x)])
            .map(|u| (u, self.support_d(u)))
            .collect()
    }
}

/// The pair slack `e = depth(v, D ⊕ B(2r))` of `v = p_j − p_i` (a point of `D`): the least
/// `h_D(u) − u · v` over a superset of `D`'s facet normals. Any unit `u` bounds the depth from
/// above and the facet normals attain it, so the minimum is the depth.
fn pair_slack(normals: &[(V3, f64)], radius: f64, v: V3) -> f64 {
    normals
        .iter()
        .map(|&(u, h)| h - dot(u, v))
        .fold(f64::INFINITY, f64::min)
        + 2.0 * radius
}

/// Recomputes `margin` (certified b) and `margin_pair` (b_pair) of a `caging.plan3d/1`
/// object from its hull, fingers and faces; returns them.
fn recompute(json: &Value) -> (f64, f64) {
    let hull = Hull::of(json);
    let r = &json["result"];
    let centres: Vec<V3> = r["fingers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| v3(&f["position"]))
        .collect();
    for (k, f) in r["fingers"].as_array().unwrap().iter().enumerate() {
        let pivot = f["pivot"].as_u64().unwrap() as usize;
        assert_eq!(v3(&json["pivots"][pivot]["position"]), centres[k]);
        let contact = v3(&f["contact"]);
        assert!(hull.core_slack(contact).abs() < 1e-9, "contact on ∂A");
    }
    let mut b = f64::INFINITY;
    let mut edges = std::collections::BTreeSet::new();
    for face in r["faces"].as_array().unwrap() {
        let ids: Vec<usize> = face["fingers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i.as_u64().unwrap() as usize)
            .collect();
        let x = v3(&face["point"]);
        let t = ids
            .iter()
            .map(|&l| hull.obstacle_depth(centres[l], x))
            .fold(f64::INFINITY, f64::min);
        let reported = face["depth"].as_f64().unwrap();
        assert!(
            (t - reported).abs() < 1e-9,
            "face {ids:?}: {t} vs {reported}"
        );
        b = b.min(t);
        for k in 0..3 {
            let (i, j) = (ids[k], ids[(k + 1) % 3]);
            edges.insert((i.min(j), i.max(j)));
        }
    }
    let listed: std::collections::BTreeSet<(usize, usize)> = r["edges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            let f = |k: usize| e["fingers"][k].as_u64().unwrap() as usize;
            (f(0), f(1))
        })
        .collect();
    assert_eq!(edges, listed, "the edges are the faces' edges");
    let normals = hull.difference_normals();
    let b_pair = edges
        .iter()
        .map(|&(i, j)| pair_slack(&normals, hull.radius, sub(centres[j], centres[i])))
        .fold(f64::INFINITY, f64::min);
    (b, b_pair)
}

/// `caging plan ARGS --json`, which must find a cage (exit 0).
fn plan_json(args: &[&str]) -> Value {
    let (code, json) = plan_json_any(args);
    assert_eq!(code, 0, "a cage for {args:?}");
    json
}

/// `caging plan ARGS --json`, with or without a cage (exit 0 or 3).
fn plan_json_any(args: &[&str]) -> (i32, Value) {
    let mut all = vec!["plan"];
    all.extend_from_slice(args);
    all.push("--json");
    let out = caging(&all);
    assert!(out.code == 0 || out.code == 3, "{args:?}: {}", out.stderr);
    let json = out.json();
    assert_eq!(json["schema"], "caging.plan3d/1");
    assert_eq!(
        json["result"].is_null(),
        out.code == 3,
        "exit 3 means no cage"
    );
    (out.code, json)
}

#[test]
fn json_margins_are_recomputed_from_the_json_alone() {
    let cube = mesh("cube.obj");
    for args in [
        vec!["box", "--pivots", "100"],
        vec![cube.as_str(), "--pivots", "100"],
        vec!["box", "--pivots", "100", "--finger-radius", "0.005"],
        vec!["cylinder", "--dim", "3"],
    ] {
        let json = plan_json(&args);
        let (b, b_pair) = recompute(&json);
        let r = &json["result"];
        let margin = r["margin"].as_f64().unwrap();
        let pair = r["margin_pair"].as_f64().unwrap();
        assert!((b - margin).abs() < 1e-9, "{args:?}: b {b} vs {margin}");
        assert!(
            (b_pair - pair).abs() < 1e-9,
            "{args:?}: b_pair {b_pair} vs {pair}"
        );
        assert!(margin > r["tau"].as_f64().unwrap() && margin > 0.0);
        assert!(margin <= pair / 2.0 + 1e-12, "b ≤ b_pair / 2");
        assert_ne!(r["winding"].as_i64().unwrap(), 0, "certified");
        let n = r["fingers"].as_array().unwrap().len();
        assert!((4..=6).contains(&n));
        let accepted: Vec<&Value> = json["attempts"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|a| a["accepted"] == true)
            .collect();
        assert_eq!(accepted.len(), 1);
        assert_eq!(accepted[0]["fingers"].as_u64(), Some(n as u64));
        let pivots = json["params"]["pivots"].as_u64().unwrap();
        assert_eq!(json["pivots"].as_array().unwrap().len() as u64, pivots);
    }
}

#[test]
fn the_dimension_follows_the_argument_unless_given() {
    let (_, json) = plan_json_any(&["box", "--pivots", "30", "--max-fingers", "4"]);
    assert_eq!(json["params"]["min_fingers"], 4);
    assert_eq!(json["shape"]["file"], Value::Null);
    // `cylinder` is the 2D disc unless --dim 3.
    let out = caging(&["plan", "cylinder", "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(out.json()["schema"], "caging.plan/1");
    let (_, json) = plan_json_any(&[
        "cylinder",
        "--dim",
        "3",
        "--pivots",
        "30",
        "--max-fingers",
        "4",
    ]);
    assert_eq!(json["hull"]["planes"].as_array().unwrap().len(), 98);
    // 3D defaults: 200 pivots, 4 to 6 fingers.
    let (_, json) = plan_json_any(&["box", "--solver", "ga", "--ga-generations", "2"]);
    assert_eq!(json["params"]["pivots"], 200);
    assert_eq!(json["params"]["max_fingers"], 6);
    let help = caging(&["plan", "--help"]);
    assert!(help.stdout.contains("--dim"), "{}", help.stdout);
}

#[test]
fn the_table_names_the_margins_and_the_hull() {
    let out = caging(&["plan", "box", "--pivots", "100"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    for word in [
        "object     box (built-in, convex",
        "margin b",
        "b_pair",
        "scatter",
        "winding",
    ] {
        assert!(out.stdout.contains(word), "`{word}` in:\n{}", out.stdout);
    }
    let torus = mesh("torus.obj");
    let out = caging(&["plan", &torus, "--pivots", "40", "--max-fingers", "4"]);
    assert!(out.code == 0 || out.code == 3, "{}", out.stderr);
    assert!(
        out.stdout.contains("planned on its convex hull"),
        "{}",
        out.stdout
    );
    let (_, json) = plan_json_any(&[&torus, "--pivots", "40", "--max-fingers", "4"]);
    assert_eq!(json["shape"]["convex"], false);
    assert_eq!(json["shape"]["planned_on_hull"], true);
}

#[test]
fn same_seed_same_plan() {
    let strip = |mut v: Value| {
        v.as_object_mut().unwrap().remove("timing_ms");
        for a in v["attempts"].as_array_mut().unwrap() {
            a.as_object_mut().unwrap().remove("ms");
        }
        v
    };
    let args = ["box", "--pivots", "100", "--solver", "ga", "--seed", "7"];
    let a = strip(plan_json(&args));
    let b = strip(plan_json(&args));
    assert_eq!(a, b);
}

fn assert_bad(out: &Output, file: &str, problem: &str) {
    assert_eq!(out.code, 2, "{file}: {}", out.stderr);
    assert!(out.stdout.is_empty(), "no output: {}", out.stdout);
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {}", out.stderr);
    assert!(lines[0].contains(file), "names {file}: {}", lines[0]);
    assert!(lines[0].contains(problem), "says `{problem}`: {}", lines[0]);
}

/// A binary STL of a tetrahedron (four triangles).
fn tetra_stl() -> Vec<u8> {
    let p = [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 1.]];
    let tris = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        out.extend_from_slice(&[0u8; 12]);
        for &k in &t {
            for c in p[k] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0u8; 2]);
    }
    out
}

#[test]
fn bad_meshes_exit_2_with_one_line_and_no_file() {
    let dir = TempDir::new("plan3d-bad");
    let stl = tetra_stl();
    let cases: [(&str, &[u8], &str); 6] = [
        (
            "flat.obj",
            b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
            "no volume",
        ),
        (
            "three.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "fewer than 4",
        ),
        (
            "nan.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv nan 0 0\nf 1 2 3\nf 1 4 5\n",
            "NaN",
        ),
        ("cut.stl", &stl[..84 + 50 + 20], "truncated"),
        (
            "cut.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2",
            "truncated",
        ),
        ("empty.stl", b"", "STL"),
    ];
    let save = dir.join("out.rrd");
    for (name, bytes, problem) in cases {
        let file = dir.join(name);
        std::fs::write(&file, bytes).unwrap();
        let f = file.to_str().unwrap();
        let out = caging(&["plan", f, "--save", save.to_str().unwrap()]);
        assert_bad(&out, f, problem);
        let out = caging(&["plan", f, "--dim", "3", "--json"]);
        assert_bad(&out, f, problem);
        std::fs::remove_file(&file).unwrap();
        assert!(
            dir.files().is_empty(),
            "{name}: nothing left: {:?}",
            dir.files()
        );
    }
    let good = dir.join("tetra.stl");
    std::fs::write(&good, &stl).unwrap();
    let out = caging(&["plan", good.to_str().unwrap(), "--pivots", "20"]);
    assert!(out.code == 0 || out.code == 3, "{}", out.stderr);
    // Parameters out of range are bad input too.
    let out = caging(&["plan", "box", "--min-fingers", "3"]);
    assert_bad(&out, "box", "4 ≤ min ≤ max ≤ 6");
    let out = caging(&["plan", "box", "--solver", "exact"]);
    assert_bad(&out, "--solver exact", "exhaustive, ga or auto");
    let out = caging(&["plan", "box", "--scatter", "pairwise"]);
    assert_eq!(out.code, 2, "{}", out.stderr);
}

/// `--save` writes a 3D recording (DESIGN §5 `world/*`): the object's mesh, the fingers and
/// their hull as the JSON has them, the certificate surface (six triangles per face, each
/// corner a deepest point), the GA's scalars on `generation`, and a 3D view in the blueprint.
#[test]
fn a_3d_recording_reads_back_as_the_json_says() {
    use caging_e2e::rrd::Recording;
    let dir = TempDir::new("plan3d-rrd");
    let file = dir.join("cube.rrd");
    let cube = mesh("cube.obj");
    let args = [cube.as_str(), "--pivots", "100", "--solver", "ga"];
    let json = plan_json(&args);
    let mut all = vec!["plan"];
    all.extend_from_slice(&args);
    all.extend(["--save", file.to_str().unwrap()]);
    let out = caging(&all);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(dir.files(), ["cube.rrd"]);
    let rec = Recording::read(&file).unwrap();
    let entities = rec.entities();
    for e in [
        "world/object",
        "world/hull",
        "world/pivots",
        "world/fingers",
        "world/finger_hull",
        "cspace/certificate",
        "cspace/deepest",
        "plan/summary",
        "search/best_margin",
    ] {
        assert!(entities.contains(e), "{e} in {entities:?}");
    }
    assert!(
        rec.blueprint_views.iter().any(|v| v == "3D"),
        "{:?}",
        rec.blueprint_views
    );
    let object = rec.only("world/object");
    assert!(object.is_static);
    let text = std::fs::read_to_string(&cube).unwrap();
    let vertices = text.lines().filter(|l| l.starts_with("v ")).count();
    assert_eq!(
        object.mesh_positions().len(),
        vertices,
        "the mesh as read, not its hull"
    );
    let r = &json["result"];
    let fingers = rec.only("world/fingers");
    assert_eq!(
        fingers.time("stage"),
        Some(caging_planner::recorder::Stage::Plan.index())
    );
    let logged = fingers.positions3d();
    let want: Vec<V3> = r["fingers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| v3(&f["position"]))
        .collect();
    assert_eq!(logged.len(), want.len());
    for (a, b) in logged.iter().zip(&want) {
        assert!(
            (0..3).all(|k| (f64::from(a[k]) - b[k]).abs() < 1e-6),
            "{a:?} vs {b:?}"
        );
    }
    let hull = rec.only("world/finger_hull").strips3d();
    assert_eq!(hull.len(), r["edges"].as_array().unwrap().len());
    let faces = r["faces"].as_array().unwrap();
    let surface = rec.only("cspace/certificate").mesh_positions();
    assert_eq!(surface.len(), 18 * faces.len(), "six triangles per face");
    let deepest = rec.only("cspace/deepest").positions3d();
    for (p, f) in deepest.iter().zip(faces) {
        let q = v3(&f["point"]);
        assert!((0..3).all(|k| (f64::from(p[k]) - q[k]).abs() < 1e-6));
        assert!(
            surface.contains(p),
            "each face's deepest point is a surface corner"
        );
    }
}
