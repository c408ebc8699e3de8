//! What a plan reports to people and programs: the `caging.plan/1` JSON (DESIGN §9), written
//! and read through one set of serde types ([`json`]), its `depth` object for depth frames
//! ([`depth`]), 3D plans as `caging.plan3d/1` ([`plan3d`]), and the markdown summary and text
//! table ([`text`]).

pub mod depth;
pub mod json;
pub mod plan3d;
mod text;
pub mod verify;

pub use depth::{depth_plan_json, DepthJson, DepthPlanJson};
pub use json::{plan_json, PlanJson, PLAN_SCHEMA};
pub use plan3d::{plan3d_json, plan3d_table, Plan3dJson, PLAN3D_SCHEMA};
pub use text::{plan_table, summary_markdown};
pub use verify::{
    radial_normals, verify_plan, verify_report, VerifyInput, VerifyJson, VerifyReport,
};
