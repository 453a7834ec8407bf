//! Writes the native results of the standard cases (tests/golden/cases.json,
//! tests/golden/moving_cases.json) to tests/golden/receptance.json and moving.json, which the
//! wasm tests compare against.
//! Regenerate with: cargo run --release --example golden
use serde_json::{json, Value};
use trackvib::api::{HistoryRequest, MovingRequest, ReceptanceRequest};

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
    let cases: Vec<Value> = serde_json::from_str(include_str!("../tests/golden/moving_cases.json"))
        .expect("moving_cases.json");
    let out: Vec<Value> = cases.iter().map(moving_case).collect();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/moving.json");
    std::fs::write(path, serde_json::to_string(&out).expect("json") + "\n").expect("write");
    eprintln!("wrote {path}");
}

/// The native result of one moving-load case, as stored in the golden file.
fn moving_case(c: &Value) -> Value {
    if let Some(m) = c.get("moving") {
        let req: MovingRequest = serde_json::from_value(m.clone()).expect("request");
        let r = req.run().expect("standard case runs").table;
        json!({"name": c["name"], "moving": m, "f": r.f, "re": r.re, "im": r.im})
    } else {
        let h = &c["history"];
        let req: HistoryRequest = serde_json::from_value(h.clone()).expect("request");
        let r = req.run().expect("standard case runs");
        json!({"name": c["name"], "history": h, "t": r.t, "w": r.w})
    }
}
