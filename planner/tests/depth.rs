//! The depth pipeline (DESIGN §8, issue 11): on the four PCL Kinect frames in `assets/kinect/`
//! (plane, objects, default target, a footprint that plans, `.pcd` ≡ depth PNG, determinism),
//! on synthetic frames rendered here (a box and a cylinder on a table, seen overhead and
//! obliquely by two different cameras, with noise, millimetre quantisation and dropouts: the
//! known object is the target and its footprint matches the truth), and on bad input (typed
//! errors naming the file).

use caging_planner::depth::{analyse, encode_mask_png, target_shape, DepthParams, SegmentParams};
use caging_planner::hull::convex_hull;
use caging_planner::input::mask::Mask;
use caging_planner::input::{load_shape, read_depth_frame, DepthFrame, InputError, Intrinsics};
use caging_planner::plan::{plan, PlanParams};
use caging_planner::rng::Rng;
use caging_planner::tau::TauRule;
use caging_planner::Vec2;
use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};

type V3 = Vector3<f64>;

const FRAMES: [&str; 4] = [
    "milk_cartoon_all_small_clorox",
    "frame_20121214T142255.814212",
    "frame_20121214T142256.068683",
    "frame_20121214T142256.332395",
];

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/kinect")
        .join(name)
}

fn kinect(name: &str, pcd: bool) -> DepthFrame {
    let path = if pcd {
        asset(&format!("{name}.pcd"))
    } else {
        asset(&format!("{name}_depth_mm.png"))
    };
    let rgb = asset(&format!("{name}_rgb.png"));
    read_depth_frame(&path, Intrinsics::default(), Some(&rgb)).unwrap()
}

fn iou(a: &Mask, b: &Mask) -> f64 {
    let inter = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(x, y)| **x && **y)
        .count();
    let union = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(x, y)| **x || **y)
        .count();
    inter as f64 / union.max(1) as f64
}

// ---------------------------------------------------------------------------------------------
// The four PCL frames.

/// Plane, objects and target of every frame, printed for the README; the plane faces the
/// camera from 0.4–0.8 m and holds most pixels; the target is complete, nearest, and is the
/// detergent bottle (milk frame, left of centre) or the laptop (grabber frames); its footprint
/// plans with the default parameters, and its pixel outline with the paper's τ preset.
#[test]
fn kinect_frames_give_a_plane_a_target_and_a_plan() {
    for name in FRAMES {
        let frame = kinect(name, true);
        let t = target_shape(&frame, &DepthParams::default()).unwrap();
        let fit = &t.scene.plane;
        let n = fit.plane.normal;
        println!(
            "{name}: plane n = ({:.4}, {:.4}, {:.4}), offset {:.4} m, {} / {} inliers, rms {:.1} mm, noise ×{:.2}",
            n[0], n[1], n[2], fit.plane.offset, fit.inliers, fit.valid, fit.rms_m * 1e3, fit.noise_scale
        );
        for o in t.scene.objects() {
            println!(
                "  object {}: {} px, bbox {:?}, border {}, {:.3} m away, {:.3} m high",
                o.id, o.pixels, o.bbox, o.border, o.distance_m, o.height_m
            );
        }
        assert!(
            fit.plane.offset > 0.3 && fit.plane.offset < 1.0,
            "{name}: {:?}",
            fit.plane
        );
        assert!(fit.inliers as f64 > 0.5 * fit.valid as f64);
        // The camera looks down on the floor: the normal points up in the image (−y) and back.
        assert!(n[1] < -0.5 && n[2] < -0.5, "{name}: {n:?}");
        let objects = t.scene.objects();
        assert!(objects.iter().filter(|o| !o.border).count() >= 2, "{name}");
        assert!(
            objects.iter().any(|o| o.border),
            "{name}: the background is cut by the border"
        );
        let target = &objects[t.target];
        assert!(!target.border);
        assert!(objects
            .iter()
            .filter(|o| !o.border)
            .all(|o| o.distance_m >= target.distance_m));
        let [c0, _, c1, _] = target.bbox;
        let expected = if name.starts_with("milk") {
            (80, 200)
        } else {
            (110, 385)
        };
        assert!(
            c0 >= expected.0 && c1 <= expected.1,
            "{name}: target bbox {:?}",
            target.bbox
        );
        println!(
            "  target {} footprint {:.1} cm²",
            t.target,
            t.shape.area() * 1e4
        );
        assert_eq!(t.shape.units().as_str(), "m");
        let report = plan(&t.shape, &PlanParams::default()).unwrap();
        assert!(report.plan().is_some(), "{name}: no cage on the footprint");

        let px = t.scene.pixel_shape(t.target).unwrap();
        assert_eq!(px.units().as_str(), "px");
        let paper = PlanParams {
            tau: TauRule::Paper { px_per_unit: None },
            ..PlanParams::default()
        };
        let report = plan(&px, &paper).unwrap();
        assert!(report.plan().is_some(), "{name}: no cage in pixel mode");
    }
}

/// The `.pcd` and the depth PNG of one frame (the PNG rounds to millimetres and is read with
/// the default intrinsics, the PCD's own are fitted: cx = 320 vs 319.5) give the same target
/// mask, IoU ≥ 0.95.
#[test]
fn pcd_and_png_of_a_frame_give_the_same_target_mask() {
    for name in FRAMES {
        let a = target_shape(&kinect(name, true), &DepthParams::default()).unwrap();
        let b = target_shape(&kinect(name, false), &DepthParams::default()).unwrap();
        let i = iou(&a.mask, &b.mask);
        println!("{name}: target mask IoU (.pcd vs PNG) {i:.4}");
        assert!(i >= 0.95, "{name}: IoU {i}");
    }
}

/// Same frame, params and seed ⇒ bit-identical plane, labels, objects and footprint; another
/// seed moves the plane by noise only and keeps the target.
#[test]
fn seeded_runs_are_bit_identical() {
    let frame = kinect(FRAMES[0], true);
    let p = DepthParams::default();
    let (a, b) = (
        target_shape(&frame, &p).unwrap(),
        target_shape(&frame, &p).unwrap(),
    );
    let bits = |n: [f64; 3], o: f64| [n[0].to_bits(), n[1].to_bits(), n[2].to_bits(), o.to_bits()];
    let (pa, pb) = (a.scene.plane.plane, b.scene.plane.plane);
    assert_eq!(bits(pa.normal, pa.offset), bits(pb.normal, pb.offset));
    assert_eq!(a.scene.segmentation, b.scene.segmentation);
    let (sa, sb) = (a.shape.outer_polygon(0), b.shape.outer_polygon(0));
    assert!(sa
        .iter()
        .zip(&sb)
        .all(|(x, y)| x.x.to_bits() == y.x.to_bits() && x.y.to_bits() == y.y.to_bits()));
    assert_eq!(sa.len(), sb.len());

    let mut q = p.clone();
    q.segment.seed = 99;
    let c = target_shape(&frame, &q).unwrap();
    let dn = (V3::from(pa.normal) - V3::from(c.scene.plane.plane.normal)).norm();
    assert!(dn < 1e-3, "another seed, another plane? Δn = {dn}");
    assert!(iou(&a.mask, &c.mask) > 0.99);
}

/// The JSON summary names the plane, every object and the target; the mask PNG written for
/// `--mask-out` reads back as a mask of the target's area.
#[test]
fn the_summary_serialises_and_the_mask_png_reads_back() {
    let frame = kinect(FRAMES[1], true);
    let t = target_shape(&frame, &DepthParams::default()).unwrap();
    let json = serde_json::to_value(t.scene.summary(Some(t.target))).unwrap();
    assert_eq!(json["target"], t.target);
    assert_eq!(json["default_target"], t.target);
    assert_eq!(
        json["plane"]["plane"]["normal"].as_array().unwrap().len(),
        3
    );
    let objects = json["objects"].as_array().unwrap();
    assert_eq!(objects.len(), t.scene.objects().len());
    for key in ["id", "pixels", "bbox", "border", "distance_m", "height_m"] {
        assert!(objects[0].get(key).is_some(), "{key}");
    }
    let png = encode_mask_png(&t.mask).unwrap();
    let path = temp("mask.png", &png);
    let shape = load_shape(&path).unwrap();
    let pixels = t.mask.pixels.iter().filter(|&&m| m).count() as f64;
    assert!(
        (shape.area() - pixels).abs() < 0.02 * pixels,
        "{} vs {pixels}",
        shape.area()
    );
}

/// `object: Some(K)` plans another object; an id past the list is a typed error.
#[test]
fn another_object_can_be_chosen_by_id() {
    let frame = kinect(FRAMES[0], true);
    let default = target_shape(&frame, &DepthParams::default()).unwrap();
    let other = default
        .scene
        .objects()
        .iter()
        .find(|o| !o.border && o.id != default.target)
        .unwrap();
    let p = DepthParams {
        object: Some(other.id),
        ..DepthParams::default()
    };
    let t = target_shape(&frame, &p).unwrap();
    assert_eq!(t.target, other.id);
    assert!(t.mask.pixels.iter().filter(|&&m| m).count() >= other.pixels);
    assert_eq!(
        t.scene
            .segmentation
            .mask(other.id)
            .pixels
            .iter()
            .filter(|&&m| m)
            .count(),
        other.pixels
    );
    let p = DepthParams {
        object: Some(99),
        ..DepthParams::default()
    };
    let e = target_shape(&frame, &p).unwrap_err().to_string();
    assert!(
        e.contains("milk_cartoon_all_small_clorox.pcd: no object 99"),
        "{e}"
    );
}

// ---------------------------------------------------------------------------------------------
// Synthetic frames: a table (z = 0, world frame, z up) with a box and a cylinder.

#[derive(Clone, Copy)]
enum Solid {
    /// Centre (x, y), half sizes (a, b), height, yaw.
    Box {
        c: Vec2,
        half: Vec2,
        h: f64,
        yaw: f64,
    },
    /// Centre, radius, height.
    Cylinder { c: Vec2, r: f64, h: f64 },
    /// An open cup: centre, outer and inner radius, height, inner floor height.
    Cup {
        c: Vec2,
        r: f64,
        inner: f64,
        h: f64,
        floor: f64,
    },
}

/// Ray parameters where `o + t·d` crosses the vertical cylinder of radius `r` about `c`.
fn cylinder_roots(o: &V3, d: &V3, c: Vec2, r: f64) -> Option<(f64, f64)> {
    let (ox, oy) = (o.x - c.x, o.y - c.y);
    let a = d.x * d.x + d.y * d.y;
    let b = 2.0 * (ox * d.x + oy * d.y);
    let disc = b * b - 4.0 * a * (ox * ox + oy * oy - r * r);
    (disc >= 0.0 && a > 0.0).then(|| {
        (
            (-b - disc.sqrt()) / (2.0 * a),
            (-b + disc.sqrt()) / (2.0 * a),
        )
    })
}

impl Solid {
    /// Ray parameter of the first hit of `o + t·d`, if any.
    fn hit(&self, o: &V3, d: &V3) -> Option<f64> {
        match *self {
            Solid::Box { c, half, h, yaw } => {
                let (s, co) = yaw.sin_cos();
                let local = |v: V3, p: bool| {
                    let (x, y) = if p {
                        (v.x - c.x, v.y - c.y)
                    } else {
                        (v.x, v.y)
                    };
                    V3::new(co * x + s * y, -s * x + co * y, v.z)
                };
                let (lo, ld) = (local(*o, true), local(*d, false));
                let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
                for (oo, dd, a, b) in [
                    (lo.x, ld.x, -half.x, half.x),
                    (lo.y, ld.y, -half.y, half.y),
                    (lo.z, ld.z, 0.0, h),
                ] {
                    let (ta, tb) = ((a - oo) / dd, (b - oo) / dd);
                    t0 = t0.max(ta.min(tb));
                    t1 = t1.min(ta.max(tb));
                }
                (t0 <= t1 && t0 > 0.0).then_some(t0)
            }
            Solid::Cylinder { c, r, h } => {
                let mut best: Option<f64> = None;
                if d.z < 0.0 {
                    let t = (h - o.z) / d.z;
                    let p = o + d * t;
                    if (Vec2::new(p.x, p.y) - c).norm() <= r {
                        best = Some(t);
                    }
                }
                let (ox, oy) = (o.x - c.x, o.y - c.y);
                let a = d.x * d.x + d.y * d.y;
                let b = 2.0 * (ox * d.x + oy * d.y);
                let q = ox * ox + oy * oy - r * r;
                let disc = b * b - 4.0 * a * q;
                if disc >= 0.0 {
                    let t = (-b - disc.sqrt()) / (2.0 * a);
                    let z = o.z + t * d.z;
                    if t > 0.0 && (0.0..=h).contains(&z) {
                        best = Some(best.map_or(t, |x: f64| x.min(t)));
                    }
                }
                best
            }
            Solid::Cup {
                c,
                r,
                inner,
                h,
                floor,
            } => {
                let rho = |t: f64| {
                    let p = o + d * t;
                    (Vec2::new(p.x, p.y) - c).norm()
                };
                let z = |t: f64| o.z + t * d.z;
                let mut hits = Vec::new();
                if d.z < 0.0 {
                    let t = (h - o.z) / d.z;
                    hits.extend(Some(t).filter(|&t| (inner..=r).contains(&rho(t))));
                    let t = (floor - o.z) / d.z;
                    hits.extend(Some(t).filter(|&t| rho(t) <= inner));
                }
                if let Some((t, _)) = cylinder_roots(o, d, c, r) {
                    hits.extend(Some(t).filter(|&t| (0.0..=h).contains(&z(t))));
                }
                if let Some((_, t)) = cylinder_roots(o, d, c, inner) {
                    hits.extend(Some(t).filter(|&t| (floor..=h).contains(&z(t))));
                }
                hits.into_iter().filter(|&t| t > 0.0).min_by(f64::total_cmp)
            }
        }
    }

    /// Footprint area.
    fn area(&self) -> f64 {
        match *self {
            Solid::Box { half, .. } => 4.0 * half.x * half.y,
            Solid::Cylinder { r, .. } | Solid::Cup { r, .. } => std::f64::consts::PI * r * r,
        }
    }

    fn centre(&self) -> Vec2 {
        match *self {
            Solid::Box { c, .. } | Solid::Cylinder { c, .. } | Solid::Cup { c, .. } => c,
        }
    }
}

struct Camera {
    k: Intrinsics,
    w: usize,
    h: usize,
    /// Position (world).
    pos: V3,
    /// Columns: the camera's x, y, z axes in the world.
    rot: Matrix3<f64>,
}

impl Camera {
    /// A camera at `pos` looking at `at`, image x along world x as far as possible.
    fn looking(k: Intrinsics, w: usize, h: usize, pos: V3, at: V3) -> Self {
        let z = (at - pos).normalize();
        let x = z.cross(&V3::z()).try_normalize(1e-9).unwrap_or(V3::x());
        let y = z.cross(&x);
        Self {
            k,
            w,
            h,
            pos,
            rot: Matrix3::from_columns(&[x, y, z]),
        }
    }

    /// World point → camera frame.
    fn to_cam(&self, p: V3) -> V3 {
        self.rot.transpose() * (p - self.pos)
    }
}

/// Renders a depth frame: per pixel the depth in mm (Gaussian noise of `noise_factor` times the
/// default model's σ(z), quantised, 3 % dropouts) and the
/// index of the solid seen (`None`: table or nothing).
fn render(
    cam: &Camera,
    solids: &[Solid],
    noise_factor: f64,
    seed: u64,
) -> (DepthFrame, Vec<Option<usize>>) {
    let mut rng = Rng::new(seed);
    let noise = SegmentParams::default();
    let mut depth = Vec::with_capacity(cam.w * cam.h);
    let mut who = Vec::with_capacity(cam.w * cam.h);
    for i in 0..cam.w * cam.h {
        let ray = cam
            .k
            .back_project((i % cam.w) as f64, (i / cam.w) as f64, 1.0);
        let d = cam.rot * ray;
        let mut best = (d.z < 0.0).then(|| (-cam.pos.z / d.z, None));
        for (k, s) in solids.iter().enumerate() {
            if let Some(t) = s.hit(&cam.pos, &d) {
                if best.is_none_or(|(b, _)| t < b) {
                    best = Some((t, Some(k)));
                }
            }
        }
        let dropout = rng.chance(0.03);
        let (z, obj) = match best {
            Some((t, o)) if !dropout => {
                let z = t + noise_factor * noise.sigma(t) * rng.normal();
                (Some((z * 1000.0).round() / 1000.0), o)
            }
            Some((_, o)) => (None, o),
            None => (None, None),
        };
        depth.push(z);
        who.push(obj);
    }
    let f =
        DepthFrame::from_depth(Path::new("synthetic.png"), cam.w, cam.h, &depth, cam.k).unwrap();
    (f, who)
}

/// The sides of the minimum-area rectangle around `pts` (rotating calipers over hull edges).
fn min_rect(pts: &[Vec2]) -> (f64, f64) {
    let hull = convex_hull(pts);
    let n = hull.len();
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..n {
        let e = (hull[(i + 1) % n] - hull[i]).normalize();
        let f = Vec2::new(-e.y, e.x);
        let span = |a: Vec2| {
            let v: Vec<f64> = hull.iter().map(|p| p.dot(&a)).collect();
            v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
        };
        let (a, b) = (span(e), span(f));
        if a * b < best.0 {
            best = (a * b, a.max(b), a.min(b));
        }
    }
    (best.1, best.2)
}

/// The centroid of a simple polygon's area (shoelace).
fn area_centroid(p: &[Vec2]) -> Vec2 {
    let (mut a, mut c) = (0.0, Vec2::zeros());
    for i in 0..p.len() {
        let (u, v) = (p[i], p[(i + 1) % p.len()]);
        let x = u.x * v.y - v.x * u.y;
        a += x;
        c += (u + v) * x;
    }
    c / (3.0 * a)
}

fn scene() -> [Solid; 2] {
    [
        Solid::Box {
            c: Vec2::new(-0.02, -0.12),
            half: Vec2::new(0.06, 0.04),
            h: 0.07,
            yaw: 0.35,
        },
        Solid::Cylinder {
            c: Vec2::new(0.08, 0.12),
            r: 0.04,
            h: 0.11,
        },
    ]
}

/// For each object: the pipeline's object whose mask best matches the truth, IoU > 0.8; its
/// footprint area within 10 % of the truth, the box's sides within 1 cm, the cylinder's
/// extent within 1 cm of its diameter, and its centroid mapped back through the table frame
/// within 1 cm of the truth in the camera frame. Returns the truth index of the target.
fn check_synthetic(cam: &Camera, noise_factor: f64, label: &str) -> usize {
    let solids = scene();
    let (frame, who) = render(cam, &solids, noise_factor, 7);
    let t = target_shape(&frame, &DepthParams::default()).unwrap();
    let scene = &t.scene;
    let truth_mask = |k: usize| Mask {
        width: cam.w,
        height: cam.h,
        pixels: who.iter().map(|&o| o == Some(k)).collect(),
    };
    let mut target_truth = usize::MAX;
    for (k, solid) in solids.iter().enumerate() {
        let truth = truth_mask(k);
        let (id, best) = scene
            .objects()
            .iter()
            .map(|o| (o.id, iou(&scene.mask(o.id), &truth)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(best > 0.8, "{label}: solid {k} best IoU {best}");
        if id == t.target {
            target_truth = k;
        }
        let fp = scene.footprint(&frame, id, &Default::default()).unwrap();
        let area = fp.shape.area();
        let rel = (area - solid.area()).abs() / solid.area();
        println!(
            "{label}: solid {k} → object {id}, area {area:.5} (truth {:.5}, {:.1} %)",
            solid.area(),
            rel * 100.0
        );
        assert!(
            rel < 0.10,
            "{label}: solid {k}: area {area} vs {}",
            solid.area()
        );
        let (long, short) = min_rect(&fp.shape.outer_polygon(0));
        let (want_l, want_s) = match *solid {
            Solid::Box { half, .. } => (2.0 * half.x, 2.0 * half.y),
            Solid::Cylinder { r, .. } | Solid::Cup { r, .. } => (2.0 * r, 2.0 * r),
        };
        assert!(
            (long - want_l).abs() < 0.01 && (short - want_s).abs() < 0.01,
            "{label}: {long} × {short}"
        );
        let poly = fp.shape.outer_polygon(0);
        let centroid = area_centroid(&poly);
        let c3 = fp.frame.to_camera(centroid);
        let truth = cam.to_cam(V3::new(solid.centre().x, solid.centre().y, 0.0));
        assert!(
            (c3 - truth).norm() < 0.01,
            "{label}: centroid {c3} vs {truth}"
        );
        let px = fp.frame.to_pixel(centroid, &cam.k).unwrap();
        let want = cam.k.project(&truth).unwrap();
        assert!((px[0] - want[0]).hypot(px[1] - want[1]) < 10.0);
        assert!(plan(&fp.shape, &PlanParams::default())
            .unwrap()
            .plan()
            .is_some());
        let back = fp.frame.map_back(centroid, Some(&cam.k));
        assert_eq!(back.pixel, Some(px));

        // Pixel mode: the outline's points map to their pixel and along its ray onto the plane.
        let outline = scene.pixel_shape(id).unwrap().outer_polygon(0);
        let m = scene.map_pixel_point(outline[0]).unwrap();
        let [col, row] = m.pixel.unwrap();
        assert_eq!(
            [col, row],
            [outline[0].x - 0.5, cam.h as f64 - outline[0].y - 0.5]
        );
        let on_plane = V3::from(m.camera);
        assert!(scene.plane.plane.height(&on_plane).abs() < 1e-9);
        let seen = cam.k.project(&on_plane).unwrap();
        assert!((seen[0] - col).abs() < 1e-9 && (seen[1] - row).abs() < 1e-9);
    }
    target_truth
}

/// Overhead, a 424×240 camera (f = 300 px) 0.9 m above the table: the cylinder (11 cm tall)
/// is nearer than the box (7 cm) and is the target.
#[test]
fn synthetic_overhead_frame() {
    let k = Intrinsics {
        fx: 300.0,
        fy: 300.0,
        cx: 211.5,
        cy: 119.5,
    };
    let cam = Camera::looking(
        k,
        424,
        240,
        V3::new(0.0, 0.0, 0.9),
        V3::new(0.0, 0.001, 0.0),
    );
    assert_eq!(check_synthetic(&cam, 0.5, "overhead"), 1);
}

/// Oblique, a Kinect-like 640×480 camera 0.55 m up and 0.55 m back, looking down at 45°: the
/// box, in front, is the target.
#[test]
fn synthetic_oblique_frame() {
    let cam = Camera::looking(
        Intrinsics::default(),
        640,
        480,
        V3::new(0.0, -0.55, 0.55),
        V3::zeros(),
    );
    assert_eq!(check_synthetic(&cam, 0.5, "oblique"), 0);
}

/// The overhead scene seen by a sensor three times noisier than the default noise model
/// (σ ≈ 6.6 mm at 0.9 m): the plane measures the noise (scale ≈ 3) and widens its thresholds,
/// so the table's noise does not grow into objects and the same checks pass.
#[test]
fn synthetic_overhead_frame_from_a_noisier_sensor() {
    let k = Intrinsics {
        fx: 300.0,
        fy: 300.0,
        cx: 211.5,
        cy: 119.5,
    };
    let cam = Camera::looking(
        k,
        424,
        240,
        V3::new(0.0, 0.0, 0.9),
        V3::new(0.0, 0.001, 0.0),
    );
    let (frame, _) = render(&cam, &scene(), 3.0, 7);
    let fit = analyse(&frame, &SegmentParams::default()).unwrap().plane;
    assert!(
        (fit.noise_scale - 3.0).abs() < 0.3,
        "noise scale {}",
        fit.noise_scale
    );
    assert_eq!(check_synthetic(&cam, 3.0, "overhead, noisy"), 1);
}

/// Two boxes touching face to face, 7 cm and 12 cm tall, seen obliquely: depth is continuous
/// across the crease where the low box's top meets the tall box's face, and the smoothed
/// normals blend the two faces there. With `crease_barrier` the concave 90° fold found between
/// pixels a normal window apart separates them (each matches its truth, IoU > 0.8); without it
/// (the default, which keeps containers whole) they are one object.
#[test]
fn touching_boxes_split_at_their_concave_crease_with_the_barrier() {
    let solids = [
        Solid::Box {
            c: Vec2::new(0.0, -0.05),
            half: Vec2::new(0.06, 0.05),
            h: 0.07,
            yaw: 0.0,
        },
        Solid::Box {
            c: Vec2::new(0.0, 0.05),
            half: Vec2::new(0.06, 0.05),
            h: 0.12,
            yaw: 0.0,
        },
    ];
    let cam = Camera::looking(
        Intrinsics::default(),
        640,
        480,
        V3::new(0.05, -0.55, 0.55),
        V3::zeros(),
    );
    let (frame, who) = render(&cam, &solids, 0.5, 11);
    let barrier = SegmentParams {
        crease_barrier: true,
        ..SegmentParams::default()
    };
    let scene = analyse(&frame, &barrier).unwrap();
    for k in 0..2 {
        let truth = Mask {
            width: cam.w,
            height: cam.h,
            pixels: who.iter().map(|&o| o == Some(k)).collect(),
        };
        let best = scene
            .objects()
            .iter()
            .map(|o| iou(&scene.mask(o.id), &truth))
            .fold(0.0, f64::max);
        assert!(best > 0.8, "box {k}: best IoU {best}");
    }
    let one = analyse(&frame, &SegmentParams::default()).unwrap();
    assert_eq!(one.objects().len(), 1);
}

/// An open cup (r = 4.5 cm, walls 4 mm, 10 cm tall, floor 1 cm up) seen from above: the floor
/// seen through the opening lies 9 cm below the rim (a depth jump, another region or none),
/// yet the target mask is the cup's silhouette (holes filled), IoU > 0.9, with or without the
/// crease barrier, and its footprint is the disc within 10 %.
#[test]
fn an_open_cup_seen_from_above_gives_its_silhouette() {
    let cup = Solid::Cup {
        c: Vec2::new(0.03, 0.02),
        r: 0.045,
        inner: 0.041,
        h: 0.10,
        floor: 0.01,
    };
    let k = Intrinsics {
        fx: 300.0,
        fy: 300.0,
        cx: 211.5,
        cy: 119.5,
    };
    let cam = Camera::looking(
        k,
        424,
        240,
        V3::new(0.0, 0.0, 0.8),
        V3::new(0.0, 0.001, 0.0),
    );
    let (frame, who) = render(&cam, &[cup], 0.5, 5);
    let truth = Mask {
        width: cam.w,
        height: cam.h,
        pixels: who.iter().map(|&o| o == Some(0)).collect(),
    };
    let t = target_shape(&frame, &DepthParams::default()).unwrap();
    let i = iou(&t.mask, &truth);
    assert!(i > 0.9, "cup mask IoU {i}");
    let area = t.shape.area();
    assert!(
        (area - cup.area()).abs() < 0.1 * cup.area(),
        "footprint {area} vs {}",
        cup.area()
    );
    let barrier = SegmentParams {
        crease_barrier: true,
        ..SegmentParams::default()
    };
    let cut = analyse(&frame, &barrier).unwrap();
    let best = cut
        .objects()
        .iter()
        .map(|o| iou(&cut.mask(o.id), &truth))
        .fold(0.0, f64::max);
    assert!(best > 0.9, "with the barrier: best IoU {best}");
}

// ---------------------------------------------------------------------------------------------
// Bad input.

fn temp(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caging-depth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn read_err(path: &Path) -> InputError {
    read_depth_frame(path, Intrinsics::default(), None).unwrap_err()
}

#[test]
fn truncated_and_inconsistent_pcds_are_typed_errors() {
    let bytes = std::fs::read(asset(&format!("{}.pcd", FRAMES[1]))).unwrap();
    let cut = temp("cut.pcd", &bytes[..bytes.len() / 2]);
    let e = read_err(&cut);
    assert!(matches!(e, InputError::Truncated { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("{}: truncated compressed data", cut.display())),
        "{e}"
    );

    let text = String::from_utf8_lossy(&bytes[..400]).to_string();
    let head_len =
        text.find("DATA binary_compressed\n").unwrap() + "DATA binary_compressed\n".len();
    let header = std::str::from_utf8(&bytes[..head_len]).unwrap();
    let bad = header
        .replace("POINTS 307200", "POINTS 307201")
        .replace("COUNT 1 1 1 1", "COUNT 1 1 1");
    let path = temp("bad.pcd", &[bad.as_bytes(), &bytes[head_len..]].concat());
    let e = read_err(&path).to_string();
    assert!(
        e.contains("bad PCD header")
            && e.contains("COUNT has 3 entries")
            && e.contains("POINTS 307201"),
        "{e}"
    );
    let path = temp("header-only.pcd", &bytes[..head_len - 5]);
    assert!(read_err(&path).to_string().contains("no DATA line"));
}

#[test]
fn wrong_bit_depth_and_empty_frames_are_typed_errors() {
    let rgb = asset(&format!("{}_rgb.png", FRAMES[0]));
    let e = read_err(&rgb);
    assert!(matches!(e, InputError::BitDepth { .. }), "{e}");
    assert!(e.to_string().contains("Rgb8"), "{e}");

    let mut png = std::io::Cursor::new(Vec::new());
    image::DynamicImage::ImageLuma16(image::ImageBuffer::new(64, 48))
        .write_to(&mut png, image::ImageFormat::Png)
        .unwrap();
    let zero = temp("zero.png", png.get_ref());
    let e = read_err(&zero);
    assert!(
        matches!(
            e,
            InputError::NoValidPixel {
                width: 64,
                height: 48,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().starts_with(&zero.display().to_string()));
    let missing = read_err(Path::new("/nonexistent/depth.png"));
    assert!(matches!(missing, InputError::Io { .. }));
}

/// Random depths everywhere (no surface holds 10 % of the pixels) have no plane; a bare table
/// has no object; neither panics and both name the frame.
#[test]
fn no_plane_and_no_object_are_typed_errors() {
    let mut rng = Rng::new(3);
    let k = Intrinsics::default();
    let depth: Vec<Option<f64>> = (0..640 * 480)
        .map(|_| Some(rng.uniform(0.5, 4.0)))
        .collect();
    let f = DepthFrame::from_depth(Path::new("noise.png"), 640, 480, &depth, k).unwrap();
    let e = analyse(&f, &SegmentParams::default())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("noise.png: no support plane"), "{e}");

    let cam = Camera::looking(k, 640, 480, V3::new(0.0, -0.5, 0.6), V3::zeros());
    let (bare, _) = render(&cam, &[], 0.5, 1);
    let e = target_shape(&bare, &DepthParams::default())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("synthetic.png: no object"), "{e}");
}
