//! Deterministic references (the beam-element time steppings, minutes of work) computed once
//! and kept as data: tests/reference/NAME.json holds the inputs that determine a reference (as
//! Debug text: every field of the track, the setup and the mesh) and its value, each f64 as its
//! shortest round-trip text. The tests compare the solver with these; `TRACKVIB_REFERENCES`
//! says what else to do:
//! - unset: read the file (a missing file, or one made for other inputs, fails and says how to
//!   rewrite it);
//! - `write`: compute and write it (scripts/references.sh write);
//! - `check`: compute it and require the file's text bit for bit (scripts/references.sh
//!   check: the stored data is what the reference code computes today).
#![allow(dead_code)]
use serde::{de::DeserializeOwned, Serialize};
use serde_json::{json, Value};

fn path(name: &str) -> String {
    format!("{}/tests/reference/{name}.json", env!("CARGO_MANIFEST_DIR"))
}

/// The reference `name` for `inputs`: read, or computed by `compute` (see the module doc).
pub fn stored<T: Serialize + DeserializeOwned>(
    name: &str,
    inputs: &str,
    compute: impl FnOnce() -> T,
) -> T {
    let file = path(name);
    let mode = std::env::var("TRACKVIB_REFERENCES").unwrap_or_default();
    if mode.is_empty() {
        let text = std::fs::read_to_string(&file)
            .unwrap_or_else(|e| panic!("{file}: {e}; compute it with scripts/references.sh write"));
        let kept: Value = serde_json::from_str(&text).expect("a reference file is JSON");
        assert_eq!(
            kept["inputs"].as_str(),
            Some(inputs),
            "{file} was made for other inputs: rewrite it with scripts/references.sh write"
        );
        return serde_json::from_value(kept["value"].clone()).expect("the reference's value");
    }
    let value = compute();
    let text = serde_json::to_string_pretty(&json!({"inputs": inputs, "value": value}))
        .expect("json")
        + "\n";
    match mode.as_str() {
        "write" => std::fs::write(&file, &text).unwrap_or_else(|e| panic!("{file}: {e}")),
        "check" => assert!(
            std::fs::read_to_string(&file).ok().as_deref() == Some(text.as_str()),
            "{file} is not what the reference code computes today"
        ),
        other => panic!("TRACKVIB_REFERENCES={other}: use write or check"),
    }
    value
}
