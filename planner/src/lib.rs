//! # caging-planner
//!
//! An error-tolerant caging planner after *Error-tolerant manipulation by caging* (the paper in
//! `shared/paper/`), with the definitions of the project's `DESIGN.md`: fingers are placed
//! around a planar object so that it stays caged even when perception is wrong, by maximising
//! the translational breaking margin (the max–min of neighbouring fingers' CC-region slack) and
//! then minimising finger scatter (Algorithm 1), adding fingers (3 → 4 …) when the margin is too
//! small.
//!
//! Pipeline (DESIGN §1), one module per step:
//! [`input`] → [`boundary`] → [`convexify`] → [`pivots`] → [`cspace`] (with [`hull`]) →
//! [`search`] → [`etplanning`] → [`plan`], reported to a [`recorder::Recorder`]. Parameters are
//! in [`params`], results in [`outcome`]; [`report`] turns them into JSON and text, and the
//! feature-gated `rrd` module writes Rerun recordings. Depth frames become a target outline in
//! [`depth`]; [`verify`] certifies cages in SE(2).
//!
//! ```
//! use caging_planner::{input::builtin, plan::{plan, PlanParams}};
//! let report = plan(&builtin::rectangle(), &PlanParams::default()).unwrap();
//! let p = report.plan().expect("a square is caged");
//! assert_eq!(p.fingers.len(), 4);
//! assert!((p.global_max - 0.05).abs() < 1e-12); // side L = 0.1 → best 4-finger margin L/2
//! ```
#![warn(missing_docs)]

pub mod boundary;
pub mod concave;
pub mod convexify;
pub mod cspace;
pub mod depth;
pub mod etplanning;
pub mod hull;
pub mod input;
pub mod kernel;
pub mod margin;
pub mod outcome;
pub mod params;
pub mod pivots;
pub mod plan;
pub mod recorder;
pub mod replay;
pub mod report;
pub mod rng;
#[cfg(feature = "rerun")]
pub mod rrd;
pub mod search;
pub mod spatial;
pub mod tau;
pub mod tunables;
pub mod units;
pub mod verify;

pub use kernel::Vec2;
