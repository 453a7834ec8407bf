//! The request layer both front ends call: [`api`], one request type per computation (as the
//! page sends it and the CLI builds it, `deny_unknown_fields`), their checks and CSV writers.
//!
//! Uses every physics layer; nothing below calls it. The request limits it applies live at the
//! bottom, in [`crate::grid`], where the physics modules check them too.
pub mod api;
