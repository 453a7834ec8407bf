//! Writes the pins: every output of the cases in tests/golden/pin_cases.json as this native
//! build computes it, to tests/golden/pins.json (tests/golden.rs checks it bit for bit, the
//! wasm tests at round-off). Regenerate with: cargo run --release --example golden
//! (scripts/golden.sh also writes the wasm build's own fingerprints); `git diff --exit-code
//! tests/golden` then shows whether anything changed.
#[path = "../tests/common/pins.rs"]
mod pins;

fn main() {
    let outputs: Vec<(String, serde_json::Value)> = pins::cases()
        .into_iter()
        .map(|(id, kind, request)| {
            let start = std::time::Instant::now();
            let out = pins::output(&kind, &request);
            eprintln!("{id}: {:.0} ms", start.elapsed().as_secs_f64() * 1e3);
            (id, out)
        })
        .collect();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/pins.json");
    std::fs::write(path, pins::text(&outputs)).expect("write");
    eprintln!("wrote {path}");
}
