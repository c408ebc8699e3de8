//! `caging view SHAPE [plan flags] [--screenshot FILE.png] [--stage S] [--save FILE.rrd]` and
//! the default viewer. A mesh (`.obj`, `.stl`) or `box` opens the same viewer on the 3D target
//! (with the 3D defaults of `caging plan --dim 3`).

use super::common::{load_shape_arg, plan_error, with_recorder, PlanFlags};
use super::{CliError, CliResult, EXIT_OK};
use crate::viewer::screenshot::BadFace;
use crate::viewer::{screenshot, ScreenshotRequest, ShapeSource, ViewStage};
use caging_planner::plan::plan_with_recorder;
use caging_planner::spatial::etplanning::{plan_spatial, SpatialParams};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `caging view`.
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// Shape file or built-in name.
    #[arg(default_value = "polygon")]
    pub shape: String,
    /// The planner's flags, as for `caging plan` (`--solver ga`, …). Without any, the viewer
    /// opens with its persisted parameters (a screenshot with the defaults).
    #[command(flatten)]
    pub flags: PlanFlags,
    /// Render one frame to this PNG and exit (offscreen; no display needed).
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// Pipeline stage to show (boundary, pivots, hull, cspace, search, plan, replay).
    #[arg(long)]
    pub stage: Option<String>,
    /// Show wall times in the screenshot (off by default so pictures are reproducible).
    #[arg(long)]
    pub timings: bool,
    /// Screenshot size in points, WIDTHxHEIGHT.
    #[arg(long, default_value = "1360x860")]
    pub size: String,
    /// With `--screenshot` of a 3D target: select face K of the finger hull (its three
    /// C-obstacles and their deepest common point are drawn).
    #[arg(long, value_name = "K", requires = "screenshot")]
    pub face: Option<usize>,
    /// With `--screenshot`: also write a Rerun recording of the plan shown.
    #[arg(long, value_name = "FILE.rrd", requires = "screenshot")]
    pub save: Option<PathBuf>,
}

/// Runs `caging view`.
pub fn run(args: ViewArgs, out: &mut dyn Write) -> CliResult {
    if super::plan3d::is_mesh_arg(&args.shape) {
        return run3d(args, out);
    }
    if args.face.is_some() {
        return Err(CliError::input(format!(
            "{}: --face selects a face of a 3D plan's finger hull (meshes and box only)",
            args.shape
        )));
    }
    let stage = parse_stage(args.stage.as_deref())?;
    let source = ShapeSource::from_arg(std::path::Path::new(&args.shape));
    let params = args.flags.to_params()?;
    let Some(path) = args.screenshot else {
        let given = (args.flags != PlanFlags::default()).then_some(params);
        crate::viewer::open_at(Some(PathBuf::from(args.shape)), stage, given, None)
            .map_err(CliError::failure)?;
        return Ok(EXIT_OK);
    };
    // Validate the shape and the parameters first so bad input exits 2 like the other
    // subcommands, before any file is written. A depth frame (`.pcd`, 16-bit PNG) is read and
    // segmented as `caging plan FRAME` does; the viewer then plans its default target.
    let as_path = std::path::Path::new(&args.shape);
    let shape = if crate::viewer::depth::is_depth_file(as_path) {
        let flags = super::depth::DepthFlags::default();
        let frame = super::depth::read_frame(as_path, &flags)?;
        super::depth::target(&frame, &flags)?.shape
    } else {
        load_shape_arg(&args.shape)?
    };
    params
        .validate(&shape)
        .map_err(|e| plan_error(&args.shape, &e))?;
    let size = parse_size(&args.size)?;
    if let Some(save) = &args.save {
        with_recorder(Some(save), "caging_view", |rec| {
            plan_with_recorder(&shape, &params, rec).map_err(|e| plan_error(&args.shape, &e))
        })?;
    }
    let req = ScreenshotRequest {
        source,
        stage: stage.unwrap_or(ViewStage::Plan),
        params,
        params3d: SpatialParams::default(),
        face: None,
        path: path.clone(),
        size,
        show_timings: args.timings,
    };
    screenshot(&req).map_err(CliError::failure)?;
    writeln!(out, "wrote {}", path.display())?;
    Ok(EXIT_OK)
}

fn parse_stage(stage: Option<&str>) -> Result<Option<ViewStage>, CliError> {
    stage
        .map(|s| {
            ViewStage::parse(s).ok_or_else(|| {
                let names: Vec<&str> = ViewStage::ALL.iter().map(|s| s.name()).collect();
                CliError::input(format!("--stage {s}: expected one of {}", names.join(", ")))
            })
        })
        .transpose()
}

/// `caging view MESH|box [flags] [--screenshot F.png] [--stage S] [--save F.rrd]`: the viewer
/// on a 3D target (the 3D defaults of `caging plan --dim 3`, the flags given applied to them).
fn run3d(args: ViewArgs, out: &mut dyn Write) -> CliResult {
    let stage = parse_stage(args.stage.as_deref())?;
    let solid = super::plan3d::load_solid_arg(&args.shape)?;
    let params = super::plan3d::params_from_flags(&args.flags)?;
    params
        .validate(&solid)
        .map_err(|e| super::plan3d::plan3d_error(&args.shape, &e))?;
    let Some(path) = args.screenshot else {
        let given = (args.flags != PlanFlags::default()).then_some(params);
        crate::viewer::open_at(Some(PathBuf::from(args.shape)), stage, None, given)
            .map_err(CliError::failure)?;
        return Ok(EXIT_OK);
    };
    let size = parse_size(&args.size)?;
    if let Some(save) = &args.save {
        super::plan3d::with_spatial_recorder(Some(save), |rec| {
            plan_spatial(&solid, &params, rec)
                .map_err(|e| super::plan3d::plan3d_error(&args.shape, &e))
        })?;
    }
    let req = ScreenshotRequest {
        source: ShapeSource::from_arg(std::path::Path::new(&args.shape)),
        stage: stage.unwrap_or(ViewStage::Plan),
        params: caging_planner::plan::PlanParams::default(),
        params3d: params,
        face: args.face,
        path: path.clone(),
        size,
        show_timings: args.timings,
    };
    screenshot(&req).map_err(|e| match e.downcast_ref::<BadFace>() {
        Some(b) => CliError::input(format!("{}: {b}", args.shape)),
        None => CliError::failure(e),
    })?;
    writeln!(out, "wrote {}", path.display())?;
    Ok(EXIT_OK)
}

fn parse_size(s: &str) -> Result<[f32; 2], CliError> {
    let bad = || CliError::input(format!("--size {s}: expected WIDTHxHEIGHT, e.g. 1360x860"));
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    let (w, h): (f32, f32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if !(64.0..=8192.0).contains(&w) || !(64.0..=8192.0).contains(&h) {
        return Err(bad());
    }
    Ok([w, h])
}

/// `caging` without arguments: the viewer on the paper's polygon; on a machine without a
/// display (no `DISPLAY` or `WAYLAND_DISPLAY`), the same plan printed as a table instead, so the
/// README's run command does the main job everywhere.
pub fn open_default(out: &mut dyn Write, err: &mut dyn Write) -> CliResult {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|x| !x.is_empty()));
    if !has_display {
        writeln!(err, "caging: no display (DISPLAY/WAYLAND_DISPLAY unset): planning the default shape headless; `caging view --screenshot F.png` renders the viewer")?;
        let args = super::plan::PlanArgs {
            shape: "polygon".into(),
            dim: None,
            flags: super::common::PlanFlags::default(),
            json: false,
            save: None,
            depth: Default::default(),
            verify: false,
        };
        return super::plan::run(args, out);
    }
    crate::viewer::open(None).map_err(CliError::failure)?;
    Ok(EXIT_OK)
}
