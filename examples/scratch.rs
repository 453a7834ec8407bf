use trackvib::{
    moving::{self, Force},
    periodic::Frequency,
    Params,
};
fn main() {
    let p = Params::default();
    let q = Frequency::new(&p, 0.0).unwrap();
    for v in [0.0, 0.5, 2.0] {
        let force = Force::Harmonic {
            p0: 1.0,
            p1: 0.0,
            f: 0.0,
            phase: 0.0,
        };
        let h = moving::history(&p, v, 0.0, &force, 1.0, None).unwrap();
        for n in (0..h.t.len()).step_by(h.t.len() / 10) {
            let stat = q.driving_point(h.x[n]).unwrap().re;
            println!(
                "V={v} t={:.3} x={:.4} w={:.5e} static={:.5e} ratio {:.4}",
                h.t[n],
                h.x[n],
                h.w[n],
                stat,
                h.w[n] / stat
            );
        }
    }
}
