//! Depth frames through the command line (issue 11, DESIGN §8–§9): the four PCL Kinect frames of
//! `assets/kinect/` give a plane, objects, the default target and a plan; the fingers map back
//! onto the plane and into the image; `.pcd` and depth PNG give the same target mask; seeded runs
//! are bit-identical; the recording holds `depth/*` and `world/*`; bad frames exit 2.

use caging_e2e::rrd::Recording;
use caging_e2e::{caging, workspace_root, TempDir};
use caging_planner::recorder::Stage;
use rerun::components;
use rerun::Loggable;
use serde_json::Value;
use std::path::Path;

const FRAMES: [&str; 4] = [
    "frame_20121214T142255.814212",
    "frame_20121214T142256.068683",
    "frame_20121214T142256.332395",
    "milk_cartoon_all_small_clorox",
];

fn kinect(file: &str) -> String {
    workspace_root()
        .join("assets/kinect")
        .join(file)
        .to_string_lossy()
        .into_owned()
}

fn pcd(name: &str) -> String {
    kinect(&format!("{name}.pcd"))
}

fn png(name: &str) -> String {
    kinect(&format!("{name}_depth_mm.png"))
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn mask(path: &Path) -> (u32, u32, Vec<bool>) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_luma8();
    let (w, h) = img.dimensions();
    (w, h, img.pixels().map(|p| p.0[0] > 127).collect())
}

fn iou(a: &[bool], b: &[bool]) -> f64 {
    let inter = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    let union = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    inter as f64 / union as f64
}

/// Every frame: the plane faces the camera, complete and border-cut objects are listed, the
/// target is the nearest complete object, the plan has 3–4 fingers, each finger's 3D point lies
/// on the plane and projects (through the intrinsics, computed here) to its pixel, and the mask
/// written has the target's pixel count at the depth image's size, inside its bounding box.
#[test]
fn kinect_frames_plan_through_the_cli() {
    let dir = TempDir::new("depth-plan");
    for name in FRAMES {
        let m = dir.join(&format!("{name}.png"));
        let out = caging(&[
            "plan",
            &pcd(name),
            "--json",
            "--mask-out",
            m.to_str().unwrap(),
        ]);
        assert_eq!(out.code, 0, "{name}: {}", out.stderr);
        let j = out.json();
        let d = &j["depth"];
        assert_eq!(d["mode"], "footprint");
        assert_eq!(j["shape"]["units"], "m");
        let n = f64s(&d["plane"]["plane"]["normal"]);
        let off = d["plane"]["plane"]["offset"].as_f64().unwrap();
        assert!((n.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-9);
        assert!(off > 0.3 && off < 1.0, "{name}: offset {off}");
        assert!(n[1] < -0.5 && n[2] < -0.5, "{name}: normal {n:?}");
        let objects = d["objects"].as_array().unwrap();
        let complete: Vec<&Value> = objects.iter().filter(|o| o["border"] == false).collect();
        assert!(
            complete.len() >= 2,
            "{name}: {} complete objects",
            complete.len()
        );
        assert!(objects.iter().any(|o| o["border"] == true), "{name}");
        for (i, o) in objects.iter().enumerate() {
            assert_eq!(o["id"].as_u64(), Some(i as u64));
            assert!(o["pixels"].as_u64().unwrap() > 0);
            assert_eq!(o["bbox"].as_array().unwrap().len(), 4);
        }
        let target = d["target"].as_u64().unwrap() as usize;
        assert_eq!(d["default_target"].as_u64(), Some(target as u64));
        let t = &objects[target];
        assert_eq!(t["border"], false);
        let dist = |o: &Value| o["distance_m"].as_f64().unwrap();
        assert!(complete.iter().all(|o| dist(o) >= dist(t)), "{name}");

        let fingers = j["result"]["fingers"].as_array().unwrap();
        assert!((3..=4).contains(&fingers.len()), "{name}");
        let mapped = d["fingers"].as_array().unwrap();
        assert_eq!(mapped.len(), fingers.len());
        let k = &d["intrinsics"];
        let (fx, fy, cx, cy) = (
            k["fx"].as_f64().unwrap(),
            k["fy"].as_f64().unwrap(),
            k["cx"].as_f64().unwrap(),
            k["cy"].as_f64().unwrap(),
        );
        for (f, m) in fingers.iter().zip(mapped) {
            assert_eq!(f["position"], m["position"]);
            let p = f64s(&m["camera"]);
            let h = n[0] * p[0] + n[1] * p[1] + n[2] * p[2] + off;
            assert!(
                h.abs() < 1e-9,
                "{name}: finger {p:?} is {h} m off the plane"
            );
            let px = f64s(&m["pixel"]);
            assert!((px[0] - (fx * p[0] / p[2] + cx)).abs() < 1e-6);
            assert!((px[1] - (fy * p[1] / p[2] + cy)).abs() < 1e-6);
            assert!(px[0] >= 0.0 && px[0] < 640.0 && px[1] >= 0.0 && px[1] < 480.0);
        }

        let (w, h, pixels) = mask(&m);
        assert_eq!((w, h), (640, 480));
        let count = pixels.iter().filter(|&&p| p).count();
        assert_eq!(count as u64, d["target_mask_pixels"].as_u64().unwrap());
        assert!(
            count as u64 >= t["pixels"].as_u64().unwrap(),
            "{name}: holes are filled"
        );
        let b: Vec<usize> = t["bbox"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap() as usize)
            .collect();
        for (i, _) in pixels.iter().enumerate().filter(|(_, &p)| p) {
            let (c, r) = (i % w as usize, i / w as usize);
            assert!(
                c >= b[0] && c <= b[2] && r >= b[1] && r <= b[3],
                "{name}: mask pixel ({c}, {r}) outside {b:?}"
            );
        }
    }
}

/// Pixel mode plans the mask's outline in px with the paper's τ preset; a finger at outline
/// point `(x, y)` (y up, pixel corners at integers) is image pixel `(x − ½, H − y − ½)`.
#[test]
fn pixel_mode_plans_in_pixels_with_the_paper_preset() {
    let name = FRAMES[3];
    let out = caging(&["plan", &pcd(name), "--pixel-mode", "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let j = out.json();
    assert_eq!(j["shape"]["units"], "px");
    assert_eq!(j["depth"]["mode"], "pixel");
    assert!(
        j["params"]["tau_rule"].to_string().contains("paper"),
        "{}",
        j["params"]
    );
    let tau = j["result"]["tau"].as_f64().unwrap();
    // τ² ≥ the paper's absolute threshold 20 · L / 48 px².
    let l = j["shape"]["boundary_length"].as_f64().unwrap();
    assert!(
        tau * tau >= 20.0 * l / 48.0 - 1e-6,
        "τ² {} < {}",
        tau * tau,
        20.0 * l / 48.0
    );
    for m in j["depth"]["fingers"].as_array().unwrap() {
        let q = f64s(&m["position"]);
        let px = f64s(&m["pixel"]);
        assert!((px[0] - (q[0] - 0.5)).abs() < 1e-9 && (px[1] - (480.0 - q[1] - 0.5)).abs() < 1e-9);
    }
}

/// The `.pcd` and the depth PNG (+ RGB) of each frame give the same target mask (IoU ≥ 0.95).
#[test]
fn pcd_and_png_give_the_same_target_mask() {
    let dir = TempDir::new("depth-iou");
    for name in FRAMES {
        let (a, b) = (dir.join("a.png"), dir.join("b.png"));
        let o = caging(&["plan", &pcd(name), "--mask-out", a.to_str().unwrap()]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let rgb = kinect(&format!("{name}_rgb.png"));
        let o = caging(&[
            "plan",
            &png(name),
            "--depth",
            "--rgb",
            &rgb,
            "--mask-out",
            b.to_str().unwrap(),
        ]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let (ma, mb) = (mask(&a), mask(&b));
        assert_eq!((ma.0, ma.1), (mb.0, mb.1));
        let v = iou(&ma.2, &mb.2);
        println!("{name}: IoU {v:.4}");
        assert!(v >= 0.95, "{name}: IoU {v}");
    }
}

/// Two GA runs with the same seed: the same JSON (timings aside), mask bytes and recording.
#[test]
fn seeded_depth_runs_are_bit_identical() {
    let dir = TempDir::new("depth-seed");
    let name = FRAMES[0];
    let run = |k: usize| {
        let m = dir.join(&format!("m{k}.png"));
        let r = dir.join(&format!("r{k}.rrd"));
        let o = caging(&[
            "plan",
            &pcd(name),
            "--solver",
            "ga",
            "--seed",
            "7",
            "--json",
            "--mask-out",
            m.to_str().unwrap(),
            "--save",
            r.to_str().unwrap(),
        ]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let mut j = o.json();
        // Wall-clock timings are the only fields allowed to differ.
        j.as_object_mut().unwrap().remove("timing_ms");
        for a in j["attempts"].as_array_mut().unwrap() {
            a.as_object_mut().unwrap().remove("ms");
        }
        (j, std::fs::read(&m).unwrap(), Recording::read(&r).unwrap())
    };
    let (j1, m1, r1) = run(1);
    let (j2, m2, r2) = run(2);
    assert!(j1 == j2, "the JSON of two seeded runs differs");
    assert_eq!(m1, m2);
    let (c1, c2) = (r1.content(), r2.content());
    assert_eq!(c1.len(), c2.len());
    for (a, b) in c1.iter().zip(&c2) {
        assert_eq!((&a.0, &a.1, &a.2), (&b.0, &b.1, &b.2));
        assert_eq!(a.3.to_data(), b.3.to_data(), "{} {}", a.0, a.2);
    }
}

fn positions3(row: &caging_e2e::rrd::Row) -> Vec<[f32; 3]> {
    let a = row
        .components
        .get("Points3D:positions")
        .expect("Points3D:positions");
    components::Position3D::from_arrow(a)
        .unwrap()
        .into_iter()
        .map(|p| p.0 .0)
        .collect()
}

/// `--save` on a depth frame: the DESIGN §5 `depth/*` entities (static) and `world/*` (stage =
/// plan); the fingers' 3D points are the JSON's; the scene is subsampled to ≤ 1/16 of the
/// pixels and the target to ≤ 1/4 of its mask.
#[test]
fn a_depth_recording_reads_back() {
    let dir = TempDir::new("depth-rrd");
    let name = FRAMES[3];
    let r = dir.join("d.rrd");
    let o = caging(&["plan", &pcd(name), "--json", "--save", r.to_str().unwrap()]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let j = o.json();
    let rec = Recording::read(&r).unwrap();
    let entities = rec.entities();
    for e in [
        "depth/image",
        "depth/rgb",
        "depth/segmentation",
        "depth/points",
        "depth/plane",
        "depth/target",
        "world/object",
        "world/fingers",
        "world/finger_hull",
        "plan/fingers",
    ] {
        assert!(entities.contains(e), "{e} missing: {entities:?}");
    }
    for e in [
        "depth/rgb",
        "depth/segmentation",
        "depth/points",
        "depth/plane",
        "depth/target",
    ] {
        assert!(rec.rows_of(e).iter().all(|r| r.is_static), "{e}");
    }
    let img = rec.rows_of("depth/image");
    assert!(
        img.iter().any(|r| r.has("Pinhole:image_from_camera")),
        "{:?}",
        img.iter()
            .map(|r| r.components.keys().collect::<Vec<_>>())
            .collect::<Vec<_>>()
    );
    assert!(img.iter().any(|r| r.has("DepthImage:buffer")));
    let pts = positions3(rec.only("depth/points"));
    assert!(
        pts.len() > 1000 && pts.len() <= 640 * 480 / 16,
        "{}",
        pts.len()
    );
    let target = positions3(rec.only("depth/target"));
    let mask_px = j["depth"]["target_mask_pixels"].as_u64().unwrap() as usize;
    assert!(
        !target.is_empty() && target.len() <= mask_px / 4 + 640,
        "{} of {mask_px}",
        target.len()
    );
    let row = rec.only("world/fingers");
    assert_eq!(row.time("stage"), Some(Stage::Plan.index()));
    let got = positions3(row);
    let want: Vec<Vec<f64>> = j["depth"]["fingers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| f64s(&m["camera"]))
        .collect();
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        for i in 0..3 {
            assert!((f64::from(g[i]) - w[i]).abs() < 1e-6, "{g:?} vs {w:?}");
        }
    }
    let size = std::fs::metadata(&r).unwrap().len();
    println!("recording {} bytes", size);
    assert!(size < 8_000_000, "{size} bytes");
}

fn assert_bad(args: &[&str], file: &str, problem: &str) {
    let dir = TempDir::new("depth-bad");
    let m = dir.join("mask.png");
    let r = dir.join("rec.rrd");
    let mut argv: Vec<&str> = args.to_vec();
    argv.extend([
        "--mask-out",
        m.to_str().unwrap(),
        "--save",
        r.to_str().unwrap(),
    ]);
    let o = caging(&argv);
    assert_eq!(o.code, 2, "{args:?}: {}", o.stderr);
    assert!(o.stdout.is_empty(), "{}", o.stdout);
    assert_eq!(o.stderr.trim_end().lines().count(), 1, "{}", o.stderr);
    assert!(
        o.stderr.contains(file) && o.stderr.contains(problem),
        "{args:?}: {}",
        o.stderr
    );
    assert!(dir.files().is_empty(), "{:?}", dir.files());
}

/// Bad frames and choices: exit 2, one line naming the file and the problem, no output file.
#[test]
fn bad_depth_input_exits_2_without_output() {
    let dir = TempDir::new("depth-inputs");
    // A truncated header.
    let full = std::fs::read(pcd(FRAMES[0])).unwrap();
    let cut = dir.join("cut.pcd");
    std::fs::write(&cut, &full[..120]).unwrap();
    assert_bad(
        &["plan", cut.to_str().unwrap()],
        "cut.pcd",
        "bad PCD header",
    );
    // Compressed data cut in half.
    let half = dir.join("half.pcd");
    std::fs::write(&half, &full[..full.len() / 2]).unwrap();
    assert_bad(&["plan", half.to_str().unwrap()], "half.pcd", "truncated");
    // A header whose POINTS disagree with WIDTH × HEIGHT.
    let text = String::from_utf8_lossy(&full[..400]).into_owned();
    let at = text.find("POINTS 307200").unwrap();
    let mut bad = full.clone();
    bad[at..at + 13].copy_from_slice(b"POINTS 307201");
    let inc = dir.join("inconsistent.pcd");
    std::fs::write(&inc, &bad).unwrap();
    assert_bad(
        &["plan", inc.to_str().unwrap()],
        "inconsistent.pcd",
        "WIDTH × HEIGHT",
    );
    // An 8-bit PNG read as depth.
    let eight = dir.join("eight.png");
    image::GrayImage::from_pixel(64, 48, image::Luma([100]))
        .save(&eight)
        .unwrap();
    assert_bad(
        &["plan", eight.to_str().unwrap(), "--depth"],
        "eight.png",
        "16-bit",
    );
    // No valid pixel.
    let zero = dir.join("zero.png");
    image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_pixel(64, 48, image::Luma([0]))
        .save(&zero)
        .unwrap();
    assert_bad(
        &["plan", zero.to_str().unwrap(), "--depth"],
        "zero.png",
        "no valid depth pixel",
    );
    // A flat floor: a plane, but nothing on it.
    let flat = dir.join("flat.png");
    image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_pixel(160, 120, image::Luma([800]))
        .save(&flat)
        .unwrap();
    assert_bad(
        &[
            "plan",
            flat.to_str().unwrap(),
            "--depth",
            "--intrinsics",
            "131,131,79.5,59.5",
        ],
        "flat.png",
        "no object",
    );
    // --object out of range, bad intrinsics.
    assert_bad(
        &["plan", &pcd(FRAMES[3]), "--object", "99"],
        FRAMES[3],
        "no object 99",
    );
    assert_bad(
        &[
            "plan",
            &png(FRAMES[3]),
            "--depth",
            "--intrinsics",
            "525,0,1,1",
        ],
        "--intrinsics",
        "fx,fy,cx,cy",
    );
}

/// `caging table1 assets/kinect`: one row per frame with a plan in both modes, then the paper's
/// twelve rows.
#[test]
fn table1_lists_every_frame() {
    let o = caging(&["table1", &kinect("")]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    print!("{}", o.stdout);
    for name in FRAMES {
        let row = o
            .stdout
            .lines()
            .find(|l| l.starts_with(&format!("| {name}.pcd |")))
            .unwrap_or_else(|| panic!("{name} missing:\n{}", o.stdout));
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        // | frame | obj | seg | bdry | type | fgrs | ms | tol | bdry | type | fgrs | ms | tol |
        for fgrs in [cells[6], cells[11]] {
            let n: usize = fgrs.parse().unwrap_or_else(|_| panic!("{row}"));
            assert!((3..=4).contains(&n), "{row}");
        }
        assert!(cells[4].parse::<usize>().unwrap() > 100, "{row}");
    }
    assert!(o.stdout.contains("| 12 | 595(482) | concave | 4 |"));
}
