//! The `caging` command: the headless subcommands ([`cli`]) and the eframe visual debugger
//! ([`viewer`]). Both wrap `caging-planner`; neither re-implements planner logic.

pub mod cli;
pub mod viewer;
