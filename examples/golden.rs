//! Writes the native results of the standard cases (tests/golden/cases.json) to
//! tests/golden/receptance.json, which the wasm tests compare against.
//! Regenerate with: cargo run --release --example golden
use serde_json::{json, Value};
use trackvib::api::ReceptanceRequest;

fn main() {
    let cases: Vec<Value> =
        serde_json::from_str(include_str!("../tests/golden/cases.json")).expect("cases.json");
    let out: Vec<Value> = cases
        .iter()
        .map(|c| {
            let req: ReceptanceRequest =
                serde_json::from_value(c["request"].clone()).expect("request");
            let r = req.run().expect("standard case runs");
            json!({"name": c["name"], "request": c["request"], "f": r.f, "re": r.re, "im": r.im})
        })
        .collect();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/receptance.json");
    std::fs::write(path, serde_json::to_string(&out).expect("json") + "\n").expect("write");
    eprintln!("wrote {path}");
}
