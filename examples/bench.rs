//! Native benchmark of the standard cases (README: scripts/bench.sh runs this and the
//! in-browser wasm benchmark). Prints the median wall time over repeated runs, one core.
use std::time::Instant;
use trackvib::api::ReceptanceRequest;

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

pub fn cases() -> Vec<(&'static str, serde_json::Value, usize)> {
    serde_json::from_str::<Vec<serde_json::Value>>(include_str!("../www/bench-cases.json"))
        .expect("bench cases")
        .into_iter()
        .map(|c| {
            let name: &'static str =
                Box::leak(c["name"].as_str().unwrap().to_string().into_boxed_str());
            (
                name,
                c["request"].clone(),
                c["runs"].as_u64().unwrap() as usize,
            )
        })
        .collect()
}

fn main() {
    println!("native (release, 1 thread):");
    for (name, req, runs) in cases() {
        let req: ReceptanceRequest = serde_json::from_value(req).unwrap();
        let ms = median_ms(
            || {
                req.run().unwrap();
            },
            runs,
        );
        println!("  {name:<58} {ms:9.3} ms");
    }
}
