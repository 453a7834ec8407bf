//! Native benchmark of the standard cases (README: scripts/bench.sh runs this and the
//! in-browser wasm benchmark). Prints the median wall time over repeated runs, one core.
use std::time::Instant;
use trackvib::api::{HistoryRequest, MovingRequest, ReceptanceRequest};

fn median_ms(mut f: impl FnMut(), runs: usize) -> f64 {
    f(); // warm up
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(|a, b| a.total_cmp(b));
    t[runs / 2]
}

fn main() {
    let cases: Vec<serde_json::Value> =
        serde_json::from_str(include_str!("../www/bench-cases.json")).expect("bench cases");
    println!("native (release, 1 thread):");
    for c in &cases {
        let (name, runs, req) = (
            c["name"].as_str().unwrap_or(""),
            c["runs"].as_u64().unwrap_or(5) as usize,
            c["request"].clone(),
        );
        let ms = match c["kind"].as_str() {
            Some("moving") => {
                let r: MovingRequest = serde_json::from_value(req).unwrap();
                median_ms(
                    || {
                        r.run().unwrap();
                    },
                    runs,
                )
            }
            Some("history") => {
                let r: HistoryRequest = serde_json::from_value(req).unwrap();
                median_ms(
                    || {
                        r.run().unwrap();
                    },
                    runs,
                )
            }
            _ => {
                let r: ReceptanceRequest = serde_json::from_value(req).unwrap();
                median_ms(
                    || {
                        r.run().unwrap();
                    },
                    runs,
                )
            }
        };
        println!("  {name:<58} {ms:9.3} ms");
    }
}
