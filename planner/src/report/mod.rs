//! What a plan reports to people and programs: the `caging.plan/1` JSON (DESIGN §9), written
//! and read through one set of serde types ([`json`]), and the markdown summary and text table
//! ([`text`]).

pub mod json;
mod text;
pub mod verify;

pub use json::{plan_json, PlanJson, PLAN_SCHEMA};
pub use text::{plan_table, summary_markdown};
pub use verify::{radial_normals, verify_plan, verify_report, VerifyInput, VerifyJson, VerifyReport};
