//! The golden values (native results the wasm tests compare against) are current: the
//! committed file must match what this native build computes for the standard cases, to
//! 1e-12 relative, so it cannot drift. Regenerate: cargo run --release --example golden
use serde_json::Value;
use trackvib::api::ReceptanceRequest;

#[test]
fn golden_values_match_the_native_build() {
    let cases: Vec<Value> = serde_json::from_str(include_str!("golden/cases.json")).unwrap();
    let golden: Vec<Value> = serde_json::from_str(include_str!("golden/receptance.json")).unwrap();
    assert_eq!(cases.len(), golden.len(), "regenerate the golden file");
    for (c, g) in cases.iter().zip(&golden) {
        assert_eq!(c["request"], g["request"], "regenerate the golden file");
        let req: ReceptanceRequest = serde_json::from_value(c["request"].clone()).unwrap();
        let r = req.run().unwrap();
        let num = |v: &Value| v.as_f64().unwrap();
        for (i, f) in r.f.iter().enumerate() {
            assert_eq!(*f, num(&g["f"][i]));
        }
        for j in 0..r.at.len() {
            for i in 0..r.f.len() {
                let (re, im) = (num(&g["re"][j][i]), num(&g["im"][j][i]));
                let scale = re.hypot(im);
                let err = (r.re[j][i] - re).hypot(r.im[j][i] - im) / scale;
                assert!(
                    err <= 1e-12,
                    "{}: f={} x={}: {err:e}",
                    c["name"],
                    r.f[i],
                    r.at[j]
                );
            }
        }
    }
}
