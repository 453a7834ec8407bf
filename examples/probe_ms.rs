use trackvib::moving_shape::{moving_shape, MovingShapeSpec};
use trackvib::time::plan::Resolution;
fn main() {
    let p = trackvib::Params::default();
    for (v, p0, amp, f, pts) in [
        (80.0, 1.0, 0.0, 0.0, 12),
        (80.0, 0.0, 1.0, 1074.0, 12),
        (80.0, 1.0, 0.0, 0.0, 6),
        (80.0, 0.0, 1.0, 1074.0, 6),
    ] {
        for res in [Resolution::Full, Resolution::Preview] {
            let t = std::time::Instant::now();
            let s = moving_shape(
                &p,
                &MovingShapeSpec {
                    speed: v,
                    static_: p0,
                    amplitude: amp,
                    freq: f,
                    bays: 5,
                    points: pts,
                    travel: 1,
                    frames: 12,
                },
                res,
            )
            .unwrap();
            println!(
                "V {v} F {f} points {pts} {res:?}: {:.0} ms, {} frames, {} x, band {:.1e}",
                t.elapsed().as_secs_f64() * 1e3,
                s.t.len(),
                s.x.len(),
                s.band_error
            );
        }
    }
}
