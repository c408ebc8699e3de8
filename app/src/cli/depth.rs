//! Depth frames on the command line (DESIGN §8, issue 11):
//! - `caging plan FRAME.pcd` and `caging plan DEPTH.png --depth [--intrinsics fx,fy,cx,cy]
//!   [--rgb RGB.png]`, with `--object K`, `--pixel-mode`, `--mask-out MASK.png`,
//!   `--overlay OUT.png`, `--json` (adds the `depth` object) and `--save F.rrd` (adds `depth/*`
//!   and `world/*`);
//! - `caging table1 DIR`: the paper's Table 1 for every frame of a folder.
//!
//! Everything that can fail on the input (reading, segmentation, the target, the outline, the
//! parameters) is checked before any output file is written; files are written atomically.

use super::common::{plan_error, PlanFlags};
use super::{CliError, CliResult, EXIT_NO_CAGE, EXIT_OK};
use caging_planner::depth::{encode_mask_png, target_shape, DepthParams, DepthTarget};
use caging_planner::input::{read_depth_frame, DepthFrame, Intrinsics};
use caging_planner::kernel::Vec2;
use caging_planner::plan::{plan_with_recorder, PlanParams, PlanReport};
use caging_planner::recorder::Recorder;
use caging_planner::report::depth::map_back;
use caging_planner::report::{depth_plan_json, plan_table};
use caging_planner::rrd::{finger_color, RrdRecorder};
use caging_planner::tau::TauRule;
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The depth-frame flags of `caging plan`.
#[derive(Args, Debug, Clone, Default)]
pub struct DepthFlags {
    /// Read SHAPE as a 16-bit depth PNG in millimetres (a `.pcd` is always a depth frame).
    #[arg(long)]
    pub depth: bool,
    /// Pinhole intrinsics of a depth PNG, pixels (default Kinect v1: 525,525,319.5,239.5).
    #[arg(long, value_name = "FX,FY,CX,CY")]
    pub intrinsics: Option<String>,
    /// Colour image of the depth frame (same size), for `--overlay` and recordings.
    #[arg(long, value_name = "RGB.png")]
    pub rgb: Option<PathBuf>,
    /// Plan object K of the segmentation (default: the complete object nearest the camera).
    #[arg(long, value_name = "K")]
    pub object: Option<usize>,
    /// Plan the target's mask traced in pixels with the paper's τ preset in px² (its Table 1).
    #[arg(long)]
    pub pixel_mode: bool,
    /// Write the target's mask (8-bit PNG at the depth image's size, 255 = target).
    #[arg(long, value_name = "MASK.png")]
    pub mask_out: Option<PathBuf>,
    /// Write the frame's RGB (or depth) with the segmentation, outline and fingers drawn.
    #[arg(long, value_name = "OUT.png")]
    pub overlay: Option<PathBuf>,
}

impl DepthFlags {
    /// Whether `shape` is to be read as a depth frame.
    pub fn is_depth(&self, shape: &str) -> bool {
        self.depth || has_ext(Path::new(shape), "pcd")
    }

    /// An error when a depth-only flag is given for an outline.
    pub fn check_unused(&self, shape: &str) -> Result<(), CliError> {
        let used = [
            (self.intrinsics.is_some(), "--intrinsics"),
            (self.rgb.is_some(), "--rgb"),
            (self.object.is_some(), "--object"),
            (self.pixel_mode, "--pixel-mode"),
            (self.mask_out.is_some(), "--mask-out"),
            (self.overlay.is_some(), "--overlay"),
        ];
        match used.iter().find(|(u, _)| *u) {
            Some((_, flag)) => Err(CliError::input(format!(
                "{shape}: {flag} needs a depth frame (a .pcd, or a depth PNG with --depth)"
            ))),
            None => Ok(()),
        }
    }
}

fn has_ext(p: &Path, ext: &str) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

/// Parses `fx,fy,cx,cy`.
pub fn parse_intrinsics(text: &str) -> Result<Intrinsics, CliError> {
    let bad = || {
        CliError::input(format!(
            "--intrinsics {text}: expected four numbers fx,fy,cx,cy with fx, fy > 0"
        ))
    };
    let v: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let [fx, fy, cx, cy] = v[..] else {
        return Err(bad());
    };
    let k = Intrinsics { fx, fy, cx, cy };
    k.is_valid().then_some(k).ok_or_else(bad)
}

/// Reads a depth frame: a `.pcd`, or a depth PNG with `flags`' intrinsics and RGB.
pub fn read_frame(path: &Path, flags: &DepthFlags) -> Result<DepthFrame, CliError> {
    let k = match &flags.intrinsics {
        Some(t) => Some(parse_intrinsics(t)?),
        None => None,
    };
    let frame = read_depth_frame(path, k.unwrap_or_default(), flags.rgb.as_deref())
        .map_err(CliError::input)?;
    // A PCD carries no intrinsics: given ones replace those fitted from its points.
    Ok(match k {
        Some(k) if has_ext(path, "pcd") => frame.with_intrinsics(Some(k)),
        _ => frame,
    })
}

/// The plan parameters for a depth target: pixel mode plans with the paper's τ preset in px².
pub fn depth_params(flags: &PlanFlags, pixel_mode: bool) -> Result<PlanParams, CliError> {
    let mut p = flags.to_params()?;
    if pixel_mode {
        p.tau = TauRule::Paper { px_per_unit: None };
    }
    Ok(p)
}

/// Segments `frame`, picks and outlines the target.
pub fn target(frame: &DepthFrame, flags: &DepthFlags) -> Result<DepthTarget, CliError> {
    let dp = DepthParams {
        object: flags.object,
        pixel_mode: flags.pixel_mode,
        ..DepthParams::default()
    };
    target_shape(frame, &dp).map_err(CliError::input)
}

/// `caging plan FRAME` for a depth frame.
pub fn run_plan(
    shape: &str,
    flags: &PlanFlags,
    depth: &DepthFlags,
    json: bool,
    save: Option<&PathBuf>,
    out: &mut dyn Write,
) -> CliResult {
    let path = Path::new(shape);
    let params = depth_params(flags, depth.pixel_mode)?;
    let frame = read_frame(path, depth)?;
    let t = target(&frame, depth)?;
    let report = match save {
        None => {
            plan_with_recorder(&t.shape, &params, &mut ()).map_err(|e| plan_error(shape, &e))?
        }
        Some(f) => {
            let mut rec = RrdRecorder::create(f, "caging_plan").map_err(CliError::failure)?;
            caging_planner::rrd::depth::log_scene(&mut rec, &frame, &t);
            let report = plan_with_recorder(&t.shape, &params, &mut rec as &mut dyn Recorder)
                .map_err(|e| plan_error(shape, &e))?;
            caging_planner::rrd::depth::log_plan(&mut rec, &t, &report);
            rec.finish().map_err(CliError::failure)?;
            report
        }
    };
    if let Some(m) = &depth.mask_out {
        let bytes = encode_mask_png(&t.mask)
            .map_err(|e| CliError::failure(format!("{}: {e}", m.display())))?;
        write_atomic(m, &bytes)?;
    }
    if let Some(o) = &depth.overlay {
        let bytes = overlay_png(&frame, &t, &report)
            .map_err(|e| CliError::failure(format!("{}: {e}", o.display())))?;
        write_atomic(o, &bytes)?;
    }
    if json {
        let text = serde_json::to_string_pretty(&depth_plan_json(&t, &report))
            .map_err(CliError::failure)?;
        writeln!(out, "{text}")?;
    } else {
        write!(out, "{}", depth_table(&t))?;
        write!(out, "{}", plan_table(&report))?;
    }
    Ok(if report.plan().is_some() {
        EXIT_OK
    } else {
        EXIT_NO_CAGE
    })
}

/// Writes `bytes` to `path` atomically (a temporary file beside it, then a rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    crate::viewer::export::write_atomic(path, bytes).map_err(CliError::failure)
}

/// The depth stage as text: the plane, the objects, the target.
pub fn depth_table(t: &DepthTarget) -> String {
    let fit = &t.scene.plane;
    let n = fit.plane.normal;
    let mut s = format!(
        "plane: n = ({:.4}, {:.4}, {:.4}), offset {:.4} m, {} of {} valid pixels within the band, rms {:.1} mm\n",
        n[0],
        n[1],
        n[2],
        fit.plane.offset,
        fit.inliers,
        fit.valid,
        fit.rms_m * 1e3
    );
    s.push_str("object  pixels  bbox [c0 r0 c1 r1]     border  distance m  height m\n");
    for o in t.scene.objects() {
        let mark = if o.id == t.target { " <- target" } else { "" };
        s.push_str(&format!(
            "{:>6}  {:>6}  {:<21}  {:<6}  {:>10.3}  {:>8.3}{mark}\n",
            o.id,
            o.pixels,
            format!("{:?}", o.bbox),
            if o.border { "yes" } else { "no" },
            o.distance_m,
            o.height_m
        ));
    }
    s.push_str(&format!(
        "outline: {} ({} vertices, {})\n",
        t.shape.name(),
        t.shape.outer_polygon(0).len(),
        if t.footprint.is_some() {
            "footprint on the plane, m"
        } else {
            "pixel mode, px"
        }
    ));
    s
}

// ---------------------------------------------------------------------------------------------
// The overlay picture.

/// Colour of object `id` in the overlay (the target is drawn in its own colour).
fn object_color(id: usize) -> [u8; 3] {
    const C: [[u8; 3]; 6] = [
        [66, 135, 245],
        [245, 166, 35],
        [126, 211, 33],
        [189, 16, 224],
        [80, 227, 194],
        [248, 231, 28],
    ];
    C[id % C.len()]
}

/// The frame's RGB (or its depth as grey) with objects tinted (border-cut ones grey), the
/// target's outline and the fingers drawn, as PNG bytes.
pub fn overlay_png(
    frame: &DepthFrame,
    t: &DepthTarget,
    report: &PlanReport,
) -> Result<Vec<u8>, image::ImageError> {
    let fingers: Vec<Vec2> = report
        .plan()
        .map(|p| p.fingers.iter().map(|f| f.position).collect())
        .unwrap_or_default();
    let img = overlay_image(frame, t, &fingers);
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)?;
    Ok(out.into_inner())
}

/// The overlay picture at the frame's size: RGB (or depth as grey) with every object tinted
/// (the target red, border-cut ones grey), the planned outline in white and `fingers` (in the
/// planned shape's units) as discs in their plan colours.
pub fn overlay_image(frame: &DepthFrame, t: &DepthTarget, fingers: &[Vec2]) -> image::RgbImage {
    let (w, h) = (frame.width(), frame.height());
    let mut img = image::RgbImage::new(w as u32, h as u32);
    let base: Vec<[u8; 3]> = match frame.rgb() {
        Some(rgb) => rgb.to_vec(),
        None => {
            let (lo, hi) = frame
                .points()
                .iter()
                .flatten()
                .fold((f64::INFINITY, 0.0f64), |(a, b), p| {
                    (a.min(p.z), b.max(p.z))
                });
            frame
                .points()
                .iter()
                .map(|p| match p {
                    Some(p) => {
                        let g = 230.0 - 200.0 * (p.z - lo) / (hi - lo).max(1e-9);
                        [g as u8; 3]
                    }
                    None => [0, 0, 0],
                })
                .collect()
        }
    };
    let seg = &t.scene.segmentation;
    for (i, px) in img.pixels_mut().enumerate() {
        let b = base[i];
        let l = seg.labels[i] as usize;
        let tint = if l == t.target {
            Some(([255, 40, 40], 0.55))
        } else if l < seg.objects.len() {
            let o = &seg.objects[l];
            Some(if o.border {
                ([128, 128, 128], 0.45)
            } else {
                (object_color(o.id), 0.45)
            })
        } else {
            None
        };
        px.0 = match tint {
            Some((c, a)) => {
                std::array::from_fn(|k| (b[k] as f64 * (1.0 - a) + c[k] as f64 * a).round() as u8)
            }
            None => b,
        };
    }
    // The planned outline, mapped back to the image.
    let outline: Vec<[f64; 2]> = t
        .shape
        .outer_polygon(64)
        .into_iter()
        .filter_map(|q| map_back(t, q).and_then(|m| m.pixel))
        .collect();
    for k in 0..outline.len() {
        let (a, b) = (outline[k], outline[(k + 1) % outline.len()]);
        draw_line(&mut img, a, b, [255, 255, 255]);
    }
    for (k, f) in fingers.iter().enumerate() {
        if let Some(px) = map_back(t, *f).and_then(|m| m.pixel) {
            let c = finger_color(k);
            draw_disc(&mut img, px, 6.0, [0, 0, 0]);
            draw_disc(&mut img, px, 4.5, [c[0], c[1], c[2]]);
        }
    }
    img
}

fn put(img: &mut image::RgbImage, x: i64, y: i64, c: [u8; 3]) {
    if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, image::Rgb(c));
    }
}

fn draw_line(img: &mut image::RgbImage, a: [f64; 2], b: [f64; 2], c: [u8; 3]) {
    let n = ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as usize).clamp(1, 4096);
    for i in 0..=n {
        let s = i as f64 / n as f64;
        let (x, y) = (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]));
        put(img, x.round() as i64, y.round() as i64, c);
    }
}

fn draw_disc(img: &mut image::RgbImage, centre: [f64; 2], r: f64, c: [u8; 3]) {
    let ri = r.ceil() as i64;
    let (cx, cy) = (centre[0].round() as i64, centre[1].round() as i64);
    for dy in -ri..=ri {
        for dx in -ri..=ri {
            if ((dx * dx + dy * dy) as f64) <= r * r {
                put(img, cx + dx, cy + dy, c);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// `caging table1 DIR`.

/// Arguments of `caging table1`.
#[derive(Args, Debug)]
pub struct Table1Args {
    /// Folder of depth frames (`*.pcd`; `*_depth_mm.png` with the default intrinsics where no
    /// `.pcd` of the same frame is there).
    pub dir: PathBuf,
    /// Plan every complete object of each frame, not only its default target.
    #[arg(long)]
    pub all_objects: bool,
    #[command(flatten)]
    pub flags: PlanFlags,
}

/// The paper's Table 1 (its §6.3): item, boundary points, type, fingers, cost, tolerance px².
const PAPER_TABLE1: [(&str, &str, &str, usize, &str, &str); 12] = [
    ("1", "1107", "convex", 4, "10.81+6.00 s", "441→2025"),
    ("2", "689", "convex", 4, "6.84+5.04 s", "196→1170"),
    ("3", "373", "convex", 3, "3.5 s", "433"),
    ("4", "645", "convex", 4, "5.63+6.86 s", "232→3364"),
    ("5", "347", "convex", 3, "4.93 s", "145"),
    ("6", "599", "convex", 3, "5.34 s", "484"),
    ("7", "403", "convex", 3, "5.04 s", "225"),
    ("8", "465", "convex", 3, "3.83 s", "353"),
    ("9", "285", "convex", 4, "4.54+3.63 s", "80→533"),
    ("10", "541", "convex", 3, "5.14 s", "1105"),
    ("11", "593(459)", "concave", 3, "2.18(0.05) s", "970"),
    ("12", "595(482)", "concave", 4, "7.42+2.76(0.04) s", "1424"),
];

/// The frames of `dir`, sorted: every `.pcd`, and every `*_depth_mm.png` without one.
fn frames_in(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::input(format!("{}: cannot read the folder: {e}", dir.display())))?;
    let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    files.sort();
    let pcds: Vec<PathBuf> = files
        .iter()
        .filter(|p| has_ext(p, "pcd"))
        .cloned()
        .collect();
    let mut frames = pcds.clone();
    for p in &files {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(stem) = name.strip_suffix("_depth_mm.png") {
            if !pcds
                .iter()
                .any(|q| q.file_stem().and_then(|s| s.to_str()) == Some(stem))
            {
                frames.push(p.clone());
            }
        }
    }
    frames.sort();
    if frames.is_empty() {
        return Err(CliError::input(format!(
            "{}: no depth frame (*.pcd or *_depth_mm.png) in the folder",
            dir.display()
        )));
    }
    Ok(frames)
}

/// One row of our Table 1.
struct Row {
    boundary: usize,
    convex: bool,
    fingers: Option<usize>,
    plan_ms: f64,
    tolerance: String,
}

fn tolerance(report: &PlanReport, pixel: bool) -> String {
    let taus: Vec<String> = report
        .attempts
        .iter()
        .filter_map(|a| a.threshold.as_ref())
        .map(|t| {
            if pixel {
                format!("{:.0}", t.tau_px2.unwrap_or(t.tau * t.tau))
            } else {
                format!("{:.4}", t.tau)
            }
        })
        .collect();
    if taus.is_empty() {
        "–".into()
    } else {
        taus.join("→")
    }
}

fn row(t: &DepthTarget, params: &PlanParams, source: &str) -> Result<Row, CliError> {
    let report =
        caging_planner::plan::plan(&t.shape, params).map_err(|e| plan_error(source, &e))?;
    Ok(Row {
        boundary: report.cloud.len(),
        convex: report.convexified.convex,
        fingers: report.plan().map(|p| p.fingers.len()),
        plan_ms: report.timing.total,
        tolerance: tolerance(&report, t.footprint.is_none()),
    })
}

/// Runs `caging table1 DIR`.
pub fn run_table1(args: Table1Args, out: &mut dyn Write) -> CliResult {
    let frames = frames_in(&args.dir)?;
    let px_params = depth_params(&args.flags, true)?;
    let m_params = depth_params(&args.flags, false)?;
    writeln!(
        out,
        "Table 1 on {} ({} frames): pixel mode (paper τ preset, px²) | footprint on the plane (m)",
        args.dir.display(),
        frames.len()
    )?;
    writeln!(
        out,
        "| frame | obj | seg ms | bdry px | type | fgrs | plan ms | tolerance px² | bdry (m) | type | fgrs | plan ms | tolerance m |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    let mut total_ms = Vec::new();
    for f in &frames {
        let source = f.display().to_string();
        let frame = read_frame(f, &DepthFlags::default())?;
        let start = Instant::now();
        let scene =
            caging_planner::depth::analyse(&frame, &Default::default()).map_err(CliError::input)?;
        let seg_ms = start.elapsed().as_secs_f64() * 1e3;
        let ids: Vec<usize> = if args.all_objects {
            scene
                .objects()
                .iter()
                .filter(|o| !o.border)
                .map(|o| o.id)
                .collect()
        } else {
            vec![scene.target(None).map_err(CliError::input)?]
        };
        for id in ids {
            let mut cells = Vec::new();
            for pixel_mode in [true, false] {
                let flags = DepthFlags {
                    object: Some(id),
                    pixel_mode,
                    ..DepthFlags::default()
                };
                let t = target(&frame, &flags)?;
                let r = row(&t, if pixel_mode { &px_params } else { &m_params }, &source)?;
                total_ms.push(seg_ms + r.plan_ms);
                cells.push(format!(
                    "{} | {} | {} | {:.1} | {}",
                    r.boundary,
                    if r.convex { "convex" } else { "concave" },
                    r.fingers.map_or("none".into(), |n| n.to_string()),
                    r.plan_ms,
                    r.tolerance
                ));
            }
            let name = f.file_name().and_then(|n| n.to_str()).unwrap_or("?");
            writeln!(
                out,
                "| {name} | {id} | {seg_ms:.1} | {} | {} |",
                cells[0], cells[1]
            )?;
        }
    }
    let max = total_ms.iter().cloned().fold(0.0, f64::max);
    let min = total_ms.iter().cloned().fold(f64::INFINITY, f64::min);
    writeln!(
        out,
        "\nsegmentation + plan per object: {min:.0}–{max:.0} ms here; the paper: 2.2–17 s per object (Kinect frame, its Table 1):"
    )?;
    writeln!(out, "| item | bdry | type | fgrs | cost | tolerance px² |")?;
    writeln!(out, "|---|---|---|---|---|---|")?;
    for (i, b, ty, n, c, tol) in PAPER_TABLE1 {
        writeln!(out, "| {i} | {b} | {ty} | {n} | {c} | {tol} |")?;
    }
    Ok(EXIT_OK)
}
