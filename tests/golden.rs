//! The pins hold: every output of every case in tests/golden/pin_cases.json (whole result
//! structs: histories of every wheel, car bodies, harmonics, spectra, extremes, loss times,
//! P1/P2, the error figure and its tail, sleeper loads, Green's functions and matrix, previews,
//! support histories, …) is bit for bit what tests/golden/pins.json holds. Any change of any
//! number fails here, with the first place it differs. Regenerate after a deliberate change:
//! cargo run --release --example golden (then `git diff tests/golden` shows what moved).
#[path = "common/pins.rs"]
mod pins;

#[test]
fn every_pinned_output_is_bit_for_bit_the_stored_one() {
    let stored = include_str!("golden/pins.json");
    let outputs: Vec<(String, serde_json::Value)> = pins::cases()
        .into_iter()
        .map(|(id, kind, request)| {
            let out = pins::output(&kind, &request);
            (id, out)
        })
        .collect();
    let text = pins::text(&outputs);
    if text != stored {
        let a: serde_json::Value = serde_json::from_str(&text).unwrap();
        let b: serde_json::Value = serde_json::from_str(stored).unwrap();
        let at = pins::first_difference(&a, &b, "")
            .unwrap_or_else(|| "the text only (digits that parse to the same value)".into());
        panic!("a pinned output changed (computed vs stored) at {at}; regenerate with cargo run --release --example golden if the change is meant");
    }
    println!(
        "{} pinned cases, {} bytes: bit for bit",
        outputs.len(),
        text.len()
    );
}
