//! The request layer both front ends call: [`api`], one request type per computation (as the
//! page sends it and the CLI builds it, `deny_unknown_fields`), their checks and CSV writers;
//! [`specs`], the text syntaxes of the specs (roughness, defects, wheel modes, fit ranges);
//! [`interaction_specs`], the interaction's inputs as typed, which both front ends assemble
//! into one request.
//!
//! Uses every physics layer; nothing below calls it. The request limits it applies live at the
//! bottom, in [`crate::grid`], where the physics modules check them too.
pub mod api;
pub mod interaction_specs;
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
    format!("{} {}", named(e), detail(e))
}

/// The message as the user reads it: the other inputs it names in backticks (`` `band` ``,
/// as the physics layers write them) as their options (`--band`; the page's fields carry the
/// options' names).
pub fn detail(e: &Error) -> String {
    let mut out = String::with_capacity(e.message.len());
    let mut rest = e.message.as_str();
    while let Some(i) = rest.find('`') {
        let after = &rest[i + 1..];
        let name_len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-' || c == '_'))
            .unwrap_or(after.len());
        if name_len > 0 && after[name_len..].starts_with('`') {
            out.push_str(&rest[..i]);
            out.push_str("--");
            out.push_str(&after[..name_len]);
            rest = &after[name_len + 1..];
        } else {
            out.push_str(&rest[..=i]);
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The physics layers name other inputs in backticks; the front ends show them as options.
    #[test]
    fn inputs_named_in_a_message_read_as_options() {
        let e = Error::input("speed", "raise the speed, lower `band` or `memory`");
        assert_eq!(
            describe(&e),
            "--speed raise the speed, lower --band or --memory"
        );
        let e = Error::param(
            "x",
            "see `trackvib params`; a lone ` stays, `wheel-mode` too",
        );
        assert_eq!(
            detail(&e),
            "see `trackvib params`; a lone ` stays, --wheel-mode too"
        );
    }
}
