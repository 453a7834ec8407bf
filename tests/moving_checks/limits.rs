//! The limits: V → 0, a harmonic force switched on at rest, a slow constant force.

use super::*;

/// H_V → H as V → 0: the moving receptance (the Green's functions along the load's path)
/// approaches the stationary one (the periodic track's frequency-domain solve) continuously,
/// the difference at least halving with each quartering of the speed, to below 1 % at
/// 0.625 m/s. (V = 0 itself is checked against the independent wavenumber integral in
/// `moving_receptance_matches_the_exact_wavenumber_integral`.)
#[test]
fn moving_receptance_tends_to_the_stationary_one() {
    let p = Params::default();
    let freqs = [100.0, 480.0, 1000.0, 1074.0];
    let at = [0.0, 0.3];
    let q: Vec<trackvib::periodic::Frequency> = freqs
        .iter()
        .map(|&f| trackvib::periodic::Frequency::new(&p, f).unwrap())
        .collect();
    let mut last = f64::INFINITY;
    println!("max |H_V - H| / |H| over 100, 480, 1000, 1074 Hz:");
    for v in [10.0, 2.5, 0.625] {
        let r = moving::moving_receptance(&p, v, &freqs, &at).unwrap();
        let mut worst: f64 = 0.0;
        for (j, &x) in at.iter().enumerate() {
            for (i, qi) in q.iter().enumerate() {
                worst = worst.max(ind::rel(r.h[j][i], qi.driving_point(x).unwrap()));
            }
        }
        println!("  V = {v:4} m/s: {worst:.2e}");
        assert!(worst < last / 2.0, "no convergence as V falls");
        last = worst;
    }
    assert!(last < 1e-2);
}

/// A harmonic force switched on at rest: after the transient the loading-point displacement is
/// Re[H_V(x(t), f) e^{iωt}], i.e. |H_V| modulated with the sleeper-passing period d/V. The time
/// history (convolution with the Green's matrix) and H_V (Fourier transform of the Green's
/// function along the load path) are computed by different code from the same Green's
/// functions: a consistency check, within the history's error figure.
#[test]
fn harmonic_history_settles_to_the_moving_receptance() {
    let p = Params::default();
    for (v, f) in [(20.0, 480.0), (80.0, 1074.0)] {
        let force = Force::Harmonic {
            static_: 0.0,
            amplitude: 1.0,
            freq: f,
            phase: 0.0,
        };
        let h = moving::history(&p, v, 0.0, &force, 0.3, None).unwrap();
        let om = 2.0 * std::f64::consts::PI * f;
        let picks: Vec<usize> = (0..h.t.len())
            .filter(|&n| h.t[n] > 0.2)
            .step_by(7)
            .collect();
        let xs: Vec<f64> = picks.iter().map(|&n| h.x[n]).collect();
        let hv = moving::moving_receptance(&p, v, &[f], &xs).unwrap();
        let peak = picks.iter().map(|&n| h.w[n].abs()).fold(0.0, f64::max);
        let mut worst: f64 = 0.0;
        for (k, &n) in picks.iter().enumerate() {
            let expect = (hv.h[k][0] * C::from_polar(1.0, om * h.t[n])).re;
            worst = worst.max((h.w[n] - expect).abs() / peak);
        }
        let env: Vec<f64> = hv.h.iter().map(|r| r[0].norm()).collect();
        let (lo, hi) = (
            env.iter().cloned().fold(f64::MAX, f64::min),
            env.iter().cloned().fold(0.0, f64::max),
        );
        println!("V = {v} m/s, f = {f} Hz: history vs Re[H_V e^(iwt)] after 0.2 s: {worst:.1e} of max |w|; |H_V| envelope {lo:.3e} .. {hi:.3e} m/N (history band estimate {:.1e})", h.band_error);
        // Two routes through the same Green's functions: they must agree within the history's
        // own error figure (measured 8.8e-5 and 6.0e-4 against 4.7e-4 and 3.3e-3; the exact
        // steady state checks both, `harmonic_history_matches_the_exact_steady_state`).
        assert!(
            worst <= h.band_error,
            "{worst} beyond the figure {}",
            h.band_error
        );
    }
}

/// A constant force moving slowly gives the quasi-static deflection: the static receptance
/// H(x, x, 0) at the load's current position (exact, f = 0 of the periodic solver).
#[test]
fn constant_force_gives_the_quasi_static_deflection() {
    let p = Params::default();
    let force = Force::Harmonic {
        static_: 1.0,
        amplitude: 0.0,
        freq: 0.0,
        phase: 0.0,
    };
    let h = moving::history(&p, 2.0, 0.0, &force, 1.0, None).unwrap();
    let q = trackvib::periodic::Frequency::new(&p, 0.0).unwrap();
    let mut worst: f64 = 0.0;
    for n in (0..h.t.len()).filter(|&n| h.t[n] > 0.6) {
        let stat = q.driving_point(h.x[n]).unwrap().re;
        worst = worst.max((h.w[n] - stat).abs() / stat);
    }
    println!("constant force at 2 m/s: |w - w_static| / w_static <= {worst:.1e} after 0.6 s");
    assert!(worst < 2e-3, "{worst}");
}
