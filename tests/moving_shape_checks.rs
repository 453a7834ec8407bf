//! The track around a moving load (`trackvib::moving_shape`, the Shape view's moving load)
//! against references that share none of its reading: the loading-point history of the
//! Green's-matrix route (`moving::history`: the path sums of eq. 2.8, not the support's
//! receivers), the frequency domain's static deflection (V → 0), and a direct history of a
//! far receiver (no periodic shift, no steady-state assumption).

use trackvib::moving::history;
use trackvib::moving_shape::{moving_shape, MovingShapeSpec};
use trackvib::time::force::Force;
use trackvib::time::plan::Resolution;
use trackvib::Params;

fn spec(speed: f64, static_: f64, amplitude: f64, freq: f64) -> MovingShapeSpec {
    MovingShapeSpec {
        speed,
        static_,
        amplitude,
        freq,
        bays: 5,
        points: 12,
        travel: 1,
        frames: 12,
    }
}

/// Index of the position nearest `x`.
fn nearest(xs: &[f64], x: f64) -> usize {
    (0..xs.len())
        .min_by(|&a, &b| (xs[a] - x).abs().total_cmp(&(xs[b] - x).abs()))
        .unwrap()
}

/// The rail under the load in every frame equals the loading-point history of the Green's-
/// matrix route (its own path sums and lag-0 correction) at the same load position, once
/// settled: a static load at 80 m/s, and a harmonic one at the pinned-pinned frequency.
#[test]
fn the_rail_under_the_load_is_the_loading_point_history() {
    let p = Params::default();
    for (v, p0, amp, f) in [
        (80.0, 1.0, 0.0, 0.0),
        (80.0, 0.0, 1.0, 1074.0),
        (20.0, 1.0, 0.0, 0.0),
    ] {
        // The harmonic load's histories at the pinned-pinned band cost most: three points.
        let points = if f > 0.0 { 3 } else { 12 };
        let s = moving_shape(
            &p,
            &MovingShapeSpec {
                points,
                ..spec(v, p0, amp, f)
            },
            Resolution::Full,
        )
        .unwrap();
        // The same load from the same start: the history's x0 and duration.
        let x0 = s.load[0] - v * s.t[0];
        let force = Force::Harmonic {
            freq: f,
            amplitude: if f > 0.0 { amp } else { 0.0 },
            static_: p0 + if f > 0.0 { 0.0 } else { amp },
            phase: 0.0,
        };
        let h = history(&p, v, x0, &force, s.t[s.t.len() - 1] + 0.001, None).unwrap();
        let peak = s.w.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        let (mut worst, mut compared) = (0.0f64, 0);
        for (k, (&t, &x)) in s.t.iter().zip(&s.load).enumerate() {
            // The history's own steps: linear between them (its step divides its bay time).
            let i = h.t.partition_point(|&ti| ti <= t).clamp(1, h.t.len() - 1);
            let a = (t - h.t[i - 1]) / (h.t[i] - h.t[i - 1]);
            let hw = h.w[i - 1] + a * (h.w[i] - h.w[i - 1]);
            // The frames where the load is at a drawn point (the first: above the sleeper).
            let j = nearest(&s.x, x);
            if (s.x[j] - x).abs() > 1e-9 {
                continue;
            }
            compared += 1;
            worst = worst.max((s.w[k][j] - hw).abs() / peak);
        }
        assert!(compared >= 1);
        println!("V = {v} m/s, P0 = {p0}, F = {f} Hz: rail under the load vs the loading-point history: {worst:.1e} of the peak (band figures {:.1e}, {:.1e})", s.band_error, h.band_error);
        assert!(worst <= s.band_error.max(h.band_error), "{worst:e}");
    }
}

/// The periodic shift and the settling: sleeper n read from the first bay's history n·d/V
/// earlier equals sleeper n's own history (the load started n·d further back, no shift), at
/// the sleeper read latest after the start (the shortest settling) and at the load's bay.
#[test]
fn the_shifted_sleepers_are_their_own_histories() {
    use trackvib::support_forces::moving_history;
    let p = Params::default();
    let sp = spec(80.0, 1.0, 0.0, 0.0);
    let s = moving_shape(&p, &sp, Resolution::Full).unwrap();
    let x0 = s.load[0] - sp.speed * s.t[0];
    let force = Force::Harmonic {
        freq: 0.0,
        amplitude: 0.0,
        static_: 1.0,
        phase: 0.0,
    };
    let peak = s.z.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    for n in [sp.bays as i64 + sp.travel as i64, 0, -(sp.bays as i64)] {
        let h = moving_history(
            &p,
            sp.speed,
            x0 - n as f64 * p.d,
            &force,
            s.t[s.t.len() - 1] + 0.001,
        )
        .unwrap();
        let i_n = nearest(&s.sleeper_x, n as f64 * p.d);
        let mut worst: f64 = 0.0;
        for (k, &t) in s.t.iter().enumerate() {
            let i = nearest(&h.t, t);
            assert!((h.t[i] - t).abs() < 1e-9);
            worst = worst.max((s.z[k][i_n] - h.rows[2][i]).abs() / peak);
        }
        println!("sleeper {n}: shifted vs its own history {worst:.1e} of the largest sleeper displacement");
        assert!(worst <= 1e-3, "{worst:e}");
    }
}

/// V → 0: the moving load's deflection tends to the static bowl of the frequency domain (the
/// static receptance H(x, X, 0) of a load at X) as w0 + aV + bV²: the support's dampers make
/// it lag by a part ∝ V (measured: 3.4e-2 of the peak at 10 m/s, 1.7e-2 at 5, 8.4e-3 at 2.5,
/// 4.2e-3 at 1.25), the track's inertia adds one ∝ V². The extrapolation to V = 0 from 20, 10
/// and 5 m/s is the static bowl. At 80 m/s the largest deflection lies behind the load.
#[test]
fn slow_loads_bend_the_track_as_a_static_one_and_fast_ones_lag() {
    let p = Params::default();
    let q = trackvib::periodic::Frequency::new(&p, 0.0).unwrap();
    // The first frame of each: the load above the sleeper at x = 0.
    let [w20, w10, w5] = [20.0, 10.0, 5.0].map(|v| {
        let s = moving_shape(&p, &spec(v, 1.0, 0.0, 0.0), Resolution::Full).unwrap();
        assert_eq!(s.load[0], 0.0);
        (s.x.clone(), s.w[0].clone(), s.band_error)
    });
    let stat: Vec<f64> =
        w5.0.iter()
            .map(|&x| q.receptance(x, 0.0).unwrap().re)
            .collect();
    let peak = stat.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let off = |w: &[f64]| {
        w.iter()
            .zip(&stat)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
            / peak
    };
    let combine = |c: [f64; 3]| -> Vec<f64> {
        (0..stat.len())
            .map(|i| c[0] * w5.1[i] + c[1] * w10.1[i] + c[2] * w20.1[i])
            .collect()
    };
    let (lin, quad) = (
        combine([2.0, -1.0, 0.0]),
        combine([8.0 / 3.0, -2.0, 1.0 / 3.0]),
    );
    println!(
        "vs the static bowl: V = 20 m/s {:.2e}, 10 {:.2e}, 5 {:.2e}; extrapolated to V = 0 linearly from 5, 10 {:.1e}, quadratically from 5, 10, 20 {:.1e} (band figures {:.0e} … {:.0e})",
        off(&w20.1), off(&w10.1), off(&w5.1), off(&lin), off(&quad), w5.2, w20.2
    );
    assert!((off(&w5.1) / off(&w10.1) - 0.5).abs() < 0.03, "a lag ∝ V");
    assert!(
        off(&quad) < 0.5 * off(&lin) && off(&quad) <= 2e-3,
        "the limit is the static bowl: {:e}",
        off(&quad)
    );
    let fast = moving_shape(&p, &spec(80.0, 1.0, 0.0, 0.0), Resolution::Full).unwrap();
    // Where the bowl is deepest relative to the load: the parabola through the deepest drawn
    // point and its neighbours, in every frame of the bay crossed.
    let lags: Vec<f64> = fast
        .load
        .iter()
        .enumerate()
        .map(|(k, &x_load)| {
            let w = &fast.w[k];
            let i = (1..w.len() - 1)
                .max_by(|&a, &b| w[a].total_cmp(&w[b]))
                .unwrap();
            let h = fast.x[i + 1] - fast.x[i];
            fast.x[i] + 0.5 * h * (w[i - 1] - w[i + 1]) / (w[i - 1] - 2.0 * w[i] + w[i + 1])
                - x_load
        })
        .collect();
    let mean = lags.iter().sum::<f64>() / lags.len() as f64;
    let (lo, hi) = lags
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &l| (a.min(l), b.max(l)));
    println!("80 m/s: the deepest point of the bowl {:.0} mm behind the load on average ({:.0} … {:.0} mm over the bay)", -1e3 * mean, -1e3 * hi, -1e3 * lo);
    assert!(hi < 0.0, "behind the load in every frame");
}
