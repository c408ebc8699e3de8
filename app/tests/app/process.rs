//! The `caging` binary as a process (the one cargo built for this package): real exit codes,
//! stderr, environment variables, and files left behind by a killed run.

use crate::rrd::Recording;
use crate::TempDir;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What one run of the process produced.
struct Output {
    code: i32,
    stderr: String,
}

fn cli_process(args: &[&str], env: &[(&str, &str)]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_caging"));
    cmd.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd
}

fn run_process(args: &[&str], env: &[(&str, &str)]) -> Output {
    let out = cli_process(args, env).output().expect("spawn caging");
    Output {
        code: out.status.code().expect("exited normally"),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn process_exit_codes_and_recordings_despite_rerun_off() {
    let dir = TempDir::new("process");
    let file = dir.join("p.rrd");
    let save = file.to_str().unwrap();
    let missing = dir.join("missing.json");
    let out = run_process(&["plan", missing.to_str().unwrap(), "--save", save], &[]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("missing.json"),
        "the error names the file: {}",
        out.stderr
    );
    assert!(dir.files().is_empty(), "bad input: no file");
    // `RERUN=off` disables Rerun's default sinks; an explicit --save must still be written.
    let out = run_process(&["plan", "rectangle", "--save", save], &[("RERUN", "off")]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(dir.files(), ["p.rrd"]);
    let rec = Recording::read(&file).unwrap();
    assert!(rec.entities().contains("plan/fingers"));
    assert!(
        rec.blueprint_views.is_empty(),
        "Rerun 0.36.3 cannot build a blueprint under RERUN=off"
    );
    // A valid input without a cage: exit 3, and the recording explains it.
    let no_cage = dir.join("no_cage.rrd");
    let out = run_process(
        &[
            "plan",
            "rectangle",
            "--max-fingers",
            "3",
            "--save",
            no_cage.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(out.code, 3, "{}", out.stderr);
    let rec = Recording::read(&no_cage).unwrap();
    let summary = rec.only("plan/summary").texts("TextDocument:text").concat();
    assert!(summary.contains("No cage"), "{summary}");
    assert!(
        !rec.entities().contains("plan/fingers") && !rec.entities().contains("margin/segments")
    );
    assert!(
        rec.blueprint_views.contains(&"2D".to_string()),
        "default blueprint"
    );
}

#[test]
fn a_killed_run_never_leaves_a_file_under_the_final_name() {
    let dir = TempDir::new("killed");
    let file = dir.join("slow.rrd");
    // A GA whose phases never stop by themselves (a billion generations, no stagnation stop):
    // the run cannot finish before it is killed.
    let params = dir.join("endless.json");
    std::fs::write(
        &params,
        r#"{"solver": "ga", "ga": {"generations": 1000000000, "stagnation": 1000000000}}"#,
    )
    .unwrap();
    let args = [
        "plan",
        "polygon",
        "--params",
        params.to_str().unwrap(),
        "--save",
        file.to_str().unwrap(),
    ];
    let mut child = cli_process(&args, &[]).spawn().expect("spawn caging");
    let start = Instant::now();
    let temp_seen = loop {
        let temp = dir.files().into_iter().any(|f| f.ends_with(".rrd.tmp"));
        if temp || start.elapsed() > Duration::from_secs(120) || child.try_wait().unwrap().is_some()
        {
            break temp;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    assert!(temp_seen, "the run writes to a temporary file first");
    // Let it write generations for a while, then kill it mid-run.
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the endless run is still running when it is killed"
    );
    child.kill().expect("kill the run");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), None, "ended by the signal, not by itself");
    assert!(
        !file.exists(),
        "killed mid-run: nothing under the final name ({:?})",
        dir.files()
    );
}

/// `caging view` takes the plan flags: `--solver ga` opens the viewer on the GA (its recording,
/// written with `--save` beside the screenshot, has the GA's generations; the default solver's
/// has none), and the screenshot is a readable PNG of the requested size.
#[test]
fn view_takes_the_plan_flags_and_saves_the_plan_it_shows() {
    let dir = TempDir::new("view");
    let gl = [("WGPU_BACKEND", "gl")];
    let shot = |name: &str, extra: &[&str]| {
        let png = dir.join(&format!("{name}.png"));
        let rrd = dir.join(&format!("{name}.rrd"));
        let mut args = vec!["view", "polygon", "--stage", "search", "--size", "640x400"];
        args.extend_from_slice(extra);
        args.extend([
            "--screenshot",
            png.to_str().unwrap(),
            "--save",
            rrd.to_str().unwrap(),
        ]);
        let out = run_process(&args, &gl);
        assert_eq!(out.code, 0, "{args:?}: {}", out.stderr);
        let img = image::open(&png).expect("a PNG");
        assert!(
            img.width() >= 640 && img.height() >= 400,
            "{}x{}",
            img.width(),
            img.height()
        );
        Recording::read(&rrd).expect("a recording")
    };
    let ga = shot("ga", &["--solver", "ga", "--seed", "3"]);
    assert!(
        ga.entities().contains("search/best_margin"),
        "GA generations"
    );
    let exact = shot("exact", &[]);
    assert!(exact.entities().contains("plan/fingers"));
    assert!(
        !exact.entities().contains("search/best_margin"),
        "no GA by default"
    );
    let files = dir.files();
    assert_eq!(
        files,
        ["exact.png", "exact.rrd", "ga.png", "ga.rrd"],
        "no temporary files"
    );
    // Bad parameters: exit 2, nothing written.
    let png = dir.join("bad.png");
    let out = run_process(
        &[
            "view",
            "polygon",
            "--pivots",
            "1",
            "--screenshot",
            png.to_str().unwrap(),
        ],
        &gl,
    );
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(!png.exists());
}

/// `caging view MESH --screenshot` renders the main viewer on the 3D target offscreen: exit 0,
/// a PNG whose central area shows the shaded object (many grey levels, not the background) and
/// the fingers (their colours); a bad mesh exits 2 and writes nothing.
#[test]
fn view_mesh_screenshot_renders_the_3d_view() {
    let dir = TempDir::new("view3d");
    let gl = [("WGPU_BACKEND", "gl")];
    let png = dir.join("duck.png");
    let duck = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/meshes/duck.obj");
    let out = run_process(&["view", duck, "--screenshot", png.to_str().unwrap()], &gl);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let img = image::open(&png).expect("a PNG").to_rgba8();
    let (w, h) = (img.width(), img.height());
    assert!(w >= 1360 && h >= 860, "{w}x{h}");
    // The central area, between the side panels (270 and 380 points) and the top/bottom bars.
    let (x0, x1, y0, y1) = (w * 21 / 100, w * 70 / 100, h * 5 / 100, h * 95 / 100);
    let mut greys = std::collections::BTreeSet::new();
    let mut coloured = 0usize;
    let mut background = 0usize;
    let fingers: Vec<[u8; 4]> = (0..6).map(caging_planner::rrd::finger_color).collect();
    let mut finger_pixels = 0usize;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            if p[..3] == [24, 24, 24] {
                background += 1;
            }
            let spread = p[..3].iter().max().unwrap() - p[..3].iter().min().unwrap();
            if spread <= 6 && p[0] > 40 {
                greys.insert(p[0]);
            } else if spread > 40 {
                coloured += 1;
            }
            if fingers
                .iter()
                .any(|f| p[..3].iter().zip(&f[..3]).all(|(a, b)| a.abs_diff(*b) <= 8))
            {
                finger_pixels += 1;
            }
        }
    }
    let area = ((x1 - x0) * (y1 - y0)) as usize;
    assert!(
        background > area / 10,
        "the 3D view's background: {background} of {area}"
    );
    assert!(
        background < area * 95 / 100,
        "not blank: {background} of {area}"
    );
    assert!(
        greys.len() >= 20,
        "a shaded object: {} grey levels",
        greys.len()
    );
    assert!(coloured > 50, "fingers and hull in colour: {coloured}");
    assert!(finger_pixels > 100, "the fingers' colours: {finger_pixels}");
    // A mesh with no volume: exit 2, one line naming the file, no PNG.
    let flat = dir.join("flat.obj");
    std::fs::write(&flat, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    assert_screenshot_refused(&dir, &flat, "flat.obj");
}

/// `caging view FRAME.pcd --screenshot` renders the viewer on a depth frame (the README's
/// picture): exit 0, the "Depth frame" window shows the camera's RGB (a photograph: thousands of
/// distinct colours where the UI has a few dozen); a truncated frame exits 2 naming the file and
/// writes nothing.
#[test]
fn view_depth_frame_screenshot_shows_the_frame() {
    let dir = TempDir::new("view-depth");
    let gl = [("WGPU_BACKEND", "gl")];
    let frame = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/kinect/frame_20121214T142255.814212.pcd"
    );
    let png = dir.join("depth.png");
    let out = run_process(&["view", frame, "--screenshot", png.to_str().unwrap()], &gl);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let img = image::open(&png).expect("a PNG").to_rgba8();
    let (w, h) = (img.width(), img.height());
    // The depth window's image, below its title (top left of the window).
    let mut colours = std::collections::BTreeSet::new();
    for y in h * 12 / 100..h * 44 / 100 {
        for x in w * 3 / 100..w * 30 / 100 {
            colours.insert(img.get_pixel(x, y).0);
        }
    }
    assert!(
        colours.len() > 2000,
        "the RGB photograph: {} colours",
        colours.len()
    );
    // A truncated frame: exit 2, the file named, no PNG.
    let bytes = std::fs::read(frame).unwrap();
    let cut = dir.join("cut.pcd");
    std::fs::write(&cut, &bytes[..bytes.len() / 3]).unwrap();
    assert_screenshot_refused(&dir, &cut, "cut.pcd");
}

/// `caging view INPUT --screenshot` on a bad input: exit 2, the stderr names `name`, and no
/// PNG is written.
fn assert_screenshot_refused(dir: &TempDir, input: &std::path::Path, name: &str) {
    let bad = dir.join("bad.png");
    let args = [
        "view",
        input.to_str().unwrap(),
        "--screenshot",
        bad.to_str().unwrap(),
    ];
    let out = run_process(&args, &[("WGPU_BACKEND", "gl")]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(out.stderr.contains(name), "{}", out.stderr);
    assert!(!bad.exists());
}
