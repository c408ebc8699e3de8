//! Command-line interface (DESIGN §9). One binary, `caging`:
//! - no arguments: the viewer on the built-in default shape;
//! - `plan`, `verify`, `bench`, `replay`, `table2`, `resolution`, `export-samples`, `view`, `table1`:
//!   headless.
//!
//! Exit codes: 0 success (a plan), 3 no cage, 2 bad input or parameters, 1 anything else.
//! Errors go to stderr as one line naming the file and the problem; no partial output file is
//! left behind (recordings are written to a temporary name and renamed when complete).

mod bench;
mod common;
pub mod depth;
mod export;
mod plan;
mod plan3d;
mod replay;
mod resolution;
mod table2;
mod verify;
mod view;

pub use common::{load_shape_arg, PlanFlags};

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::io::Write;

/// Exit code: success.
pub const EXIT_OK: i32 = 0;
/// Exit code: an unexpected failure (I/O on output, …).
pub const EXIT_FAILURE: i32 = 1;
/// Exit code: bad input file or bad parameters.
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code: valid input, but no cage was found.
pub const EXIT_NO_CAGE: i32 = 3;

/// An error with the exit code it maps to.
#[derive(Debug)]
pub struct CliError {
    /// Exit code.
    pub code: i32,
    /// Message (one line, names the file and the problem).
    pub message: String,
}

impl CliError {
    /// Bad input or parameters (exit 2).
    pub fn input(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_BAD_INPUT,
            message: message.to_string(),
        }
    }

    /// Any other failure (exit 1).
    pub fn failure(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_FAILURE,
            message: message.to_string(),
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::failure(e)
    }
}

/// What a subcommand returns: its exit code on success.
pub type CliResult = Result<i32, CliError>;

#[derive(Parser, Debug)]
#[command(name = "caging", version, about = "Error-tolerant caging planner and visual debugger", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan fingers around a shape (Algorithm 1) and print the plan.
    Plan(plan::PlanArgs),
    /// Run the solvers side by side on a folder of outlines.
    Bench(bench::BenchArgs),
    /// Replay a plan in rapier: contract the fingers from ω·b outside.
    Replay(replay::ReplayArgs),
    /// The paper's Table 2: pass/fail per target and ω.
    Table2(table2::Table2Args),
    /// Plan from masks rendered at several resolutions, replay on the true outline.
    Resolution(resolution::ResolutionArgs),
    /// Regenerate the sample recordings of `recordings/` from `assets/`.
    ExportSamples(export::ExportArgs),
    /// The paper's Table 1 on every depth frame of a folder.
    Table1(depth::Table1Args),
    /// Certify a cage in SE(2) (translations and rotations): verdict, escape path, d_t, d*, ω*.
    Verify(verify::VerifyArgs),
    /// Open the viewer, or render one frame to a PNG with `--screenshot`.
    View(view::ViewArgs),
}

/// Runs the command line `args` (including the program name), writing to `out` and `err`;
/// returns the process exit code. Never panics on user input.
pub fn run(args: Vec<OsString>, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let cli = match Cli::try_parse_from(&args) {
        Ok(c) => c,
        Err(e) => {
            let code = match e.kind() {
                clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion => {
                    EXIT_OK
                }
                _ => EXIT_BAD_INPUT,
            };
            let text = e.render().to_string();
            let _ = if code == EXIT_OK {
                write!(out, "{text}")
            } else {
                write!(err, "{text}")
            };
            return code;
        }
    };
    let result = match cli.command {
        None => view::open_default(out, err),
        Some(Command::Plan(a)) if plan3d::is_spatial(&a) => plan3d::run(&args, out),
        Some(Command::Plan(a)) => plan::run(a, out),
        Some(Command::Bench(a)) => bench::run(a, out, err),
        Some(Command::Replay(a)) => replay::run_replay(a, out),
        Some(Command::Table2(a)) => table2::run_table2(a, out, err),
        Some(Command::Resolution(a)) => resolution::run_resolution(a, out, err),
        Some(Command::ExportSamples(a)) => export::run(a, out, err),
        Some(Command::Verify(a)) => verify::run(a, out),
        Some(Command::View(a)) => view::run(a, out),
        Some(Command::Table1(a)) => depth::run_table1(a, out),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(err, "caging: error: {}", e.message);
            e.code
        }
    }
}
