//! Property test of the API every front end calls (the wasm functions only convert to and
//! from JS around it): on any input it returns finite numbers or an error naming something,
//! never a panic (a panic in wasm kills the page) and never NaN.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use serde_json::{json, Map, Value};
use std::sync::atomic::{AtomicUsize, Ordering};
use trackvib::api::ReceptanceRequest;
use trackvib::params::PARAMS;

static OK: AtomicUsize = AtomicUsize::new(0);

fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        3 => (0.0f64..1e9).prop_map(|v| json!(v)),
        1 => (-1e10f64..1e10).prop_map(|v| json!(v)),
        2 => (0.0f64..1.0).prop_map(|v| json!(v)),
        1 => prop::sample::select(vec![0.0, -0.0, 1e-300, 1e300, -1e300, 5e-324, 1.0, 2.0])
            .prop_map(|v| json!(v)),
        1 => Just(json!("rigid")),
        1 => Just(json!("abc")),
        1 => Just(json!(null)),
        1 => Just(json!([1, 2])),
    ]
}

fn model() -> impl Strategy<Value = Value> {
    let names: Vec<&'static str> = PARAMS
        .iter()
        .map(|p| p.name)
        .chain(["preset", "bogus"])
        .collect();
    prop::collection::vec((prop::sample::select(names), value()), 0..6).prop_map(|kv| {
        let mut m = Map::new();
        for (k, v) in kv {
            let v = if k == "preset" && v.is_string() {
                json!("classic")
            } else {
                v
            };
            m.insert(k.to_string(), v);
        }
        Value::Object(m)
    })
}

fn num() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -100.0f64..25_000.0,
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, -f64::INFINITY, 0.0, 1e308, -1e-9]),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn receptance_never_panics(
        model in prop::option::of(model()),
        fmin in prop_oneof![3 => 0.0f64..2000.0, 1 => num()],
        steps in 0usize..20,
        df in prop_oneof![4 => 0.1f64..500.0, 1 => num()],
        at in prop::collection::vec(prop_oneof![4 => -5.0f64..5.0, 1 => num()], 0..4),
        method in prop::option::of(prop::sample::select(vec!["periodic", "finite", "fem"])),
        bays in prop::option::of(0usize..60),
        source in prop::option::of(prop_oneof![-3.0f64..3.0, num()]),
    ) {
        let fmax = fmin + steps as f64 * df;
        let req = ReceptanceRequest {
            model, fmin, fmax, df, at,
            method: method.map(String::from), bays, source,
        };
        match req.run() {
            Ok(r) => {
                OK.fetch_add(1, Ordering::Relaxed);
                for row in r.re.iter().chain(&r.im) {
                    prop_assert!(row.iter().all(|v| v.is_finite()), "non-finite result for {req:?}");
                }
            }
            Err(e) => prop_assert!(!e.param.is_empty() && !e.message.is_empty()),
        }
    }
}

#[test]
fn property_test_reaches_the_solver() {
    // Run after (or alongside) the property test: make sure it is not all validation errors.
    receptance_never_panics();
    let ok = OK.load(Ordering::Relaxed);
    println!("requests that computed a result: {ok}");
    assert!(ok > 20, "only {ok} random requests reached the solver");
}
