//! The `caging` command.
