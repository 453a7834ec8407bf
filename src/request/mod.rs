//! The request layer both front ends call: [`api`], one request type per computation (as the
//! page sends it and the CLI builds it, `deny_unknown_fields`), their checks and CSV writers;
//! [`specs`], the text syntaxes of the specs (roughness, defects, wheel modes, fit ranges).
//!
//! Uses every physics layer; nothing below calls it. The request limits it applies live at the
//! bottom, in [`crate::grid`], where the physics modules check them too.
pub mod api;
pub mod specs;

use crate::error::Error;

/// What an error is about, as the user typed it: a request input as its command-line option
/// (`duration` → `--duration`; the page maps these names to its fields), a model parameter
/// as itself (`kr`).
pub fn named(e: &Error) -> String {
    if e.input {
        format!("--{}", e.param)
    } else {
        e.param.clone()
    }
}

/// The whole error as the front ends show it: `--duration T = 0 s must be in (0, 10] s`.
pub fn describe(e: &Error) -> String {
    format!("{} {}", named(e), e.message)
}
