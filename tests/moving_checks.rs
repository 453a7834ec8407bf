//! Moving loads: the Green's-function route (src/time/moving/) against an independent direct
//! time-stepping simulation, limits, and the paper's observations (§3, Fig. 3.3–3.4).

mod independent;
#[path = "common/stored.rs"]
mod stored;

use independent as ind;
use num_complex::Complex64 as C;
use stored::stored;
use trackvib::moving::{self, Force};
use trackvib::Params;

/// H_V from the FE time-stepping run: w(Vt, t) e^{−iωt} when the load passes `local` (mod d),
/// averaged over the bays passed after `t_settle`; also the spread between those bays.
fn fe_hv(
    p: &Params,
    v: f64,
    f: f64,
    ne: usize,
    per_bay: usize,
    local_steps: &[usize],
) -> Vec<(C, f64)> {
    // Long enough for the lightly damped pinned-pinned transient to die out (settled after
    // t_settle, then 4 bays measured); the load runs in the middle of a 140-bay track.
    let nb = 140;
    let t_settle = 0.16 + 3.0 * p.d / v;
    let t_end = t_settle + 4.0 * p.d / v;
    let x_start = ((nb as f64 * p.d - v * t_end) / 2.0 / p.d).round() * p.d;
    let run = ind::fe_moving_harmonic(p, v, f, nb, ne, per_bay, x_start, t_end, 0.04);
    let om = 2.0 * std::f64::consts::PI * f;
    local_steps
        .iter()
        .map(|&ls| {
            let vals: Vec<C> = run
                .iter()
                .enumerate()
                .filter(|(i, (t, _, _))| (i + 1) % per_bay == ls % per_bay && *t > t_settle)
                .map(|(_, (t, _, w))| w * C::from_polar(1.0, -om * t))
                .collect();
            let mean = vals.iter().sum::<C>() / vals.len() as f64;
            let spread = vals.iter().map(|z| (z - mean).norm()).fold(0.0, f64::max) / mean.norm();
            (mean, spread)
        })
        .collect()
}

/// Largest H_V difference to the beam-element reference, relative to |H_V|: what the
/// reference itself resolves (140 bays, a 40 ms ramp, four bays averaged after settling: its
/// finest meshes agree to 2e-4 but carry up to 3e-3 of start-up, measured worst 4.5e-3 above
/// the sleeper at 1145 Hz where |H_V| is 14× smaller than at mid-span). H_V's own 1e-3 bar is
/// the exact steady state's (`moving_receptance_matches_the_exact_wavenumber_integral`).
const HV_FE_CAP: f64 = 6e-3;
/// Largest history difference to the beam-element reference, relative to max |w| (measured
/// 9.6e-4, 1.1e-3 and 3.8e-3, the last near pinned-pinned where the reference is least sure).
const HISTORY_FE_CAP: f64 = 5e-3;

/// The wavenumber integral's H_V and its own error at each (track, V, f, x) of `points`, the
/// track an index into `tracks` (minutes of work for a table: kept as `NAME`).
fn exact_hvs(name: &str, tracks: &[&Params], points: &[(usize, f64, f64, f64)]) -> Vec<(C, f64)> {
    let inputs = format!("{tracks:?}; {points:?}");
    stored(name, &inputs, || {
        points
            .iter()
            .map(|&(t, v, f, x)| ind::moving_receptance_exact(tracks[t], v, f, x))
            .collect()
    })
}

/// The independent check: a long finite track of beam elements with a moving harmonic force,
/// integrated directly in time (Newmark, supports condensed), run on three meshes/time steps
/// (h = d/24, d/48, d/96, stored) and Richardson-extrapolated, against H_V of the
/// Green's-function route, at mid-span and above a sleeper, for several speeds and frequencies
/// including the pinned-pinned range. The two must agree within their own error estimates
/// (GF: its reported band bound; FE: the change of its extrapolation from the coarser pair plus
/// the bay-to-bay spread of the not fully settled run), and within [`HV_FE_CAP`].
#[test]
fn moving_receptance_matches_direct_time_stepping() {
    let p = Params::default();
    println!("H_V: Green's functions vs direct time stepping (Richardson of h = d/48, d/96):");
    let mut worst: f64 = 0.0;
    for (v, f) in [
        (80.0, 1011.0),
        (80.0, 1145.0),
        (80.0, 480.0),
        (20.0, 1074.0),
    ] {
        let gf = moving::moving_receptance(&p, v, &[f], &[0.0, p.d / 2.0]).unwrap();
        let per_bay = (p.d / (v * 2.0e-5)).round() as usize / 2 * 2;
        // The two meshes' H_V (kept as `fe-hv-V-F`).
        let inputs = format!("{p:?}; {v} m/s, {f} Hz, {per_bay} steps per bay");
        let [coarse, fine, finest] = stored(&format!("fe-hv-{v}-{f}"), &inputs, || {
            [
                fe_hv(&p, v, f, 24, per_bay, &[0, per_bay / 2]),
                fe_hv(&p, v, f, 48, 2 * per_bay, &[0, per_bay]),
                fe_hv(&p, v, f, 96, 4 * per_bay, &[0, 2 * per_bay]),
            ]
        });
        for (j, name) in ["above sleeper", "mid-span"].iter().enumerate() {
            // Richardson on d/48, d/96; its error at most the change from the one on d/24,
            // d/48 (that one's own error, the larger), plus the bay-to-bay spread.
            let rich = (finest[j].0 * 4.0 - fine[j].0) / 3.0;
            let rich0 = (fine[j].0 * 4.0 - coarse[j].0) / 3.0;
            let h = gf.h[j][0];
            let (e_c, e_f, e_r) = (
                ind::rel(coarse[j].0, h),
                ind::rel(finest[j].0, h),
                ind::rel(rich, h),
            );
            println!(
                "  V = {v} m/s, f = {f} Hz, {name:13}: |H_V| = {:.4e}, FE {e_c:.1e} -> {e_f:.1e}, Richardson {e_r:.1e} (bay-to-bay spread {:.1e}; GF band estimate {:.1e})",
                h.norm(), finest[j].1, gf.band_error
            );
            worst = worst.max(e_r);
            let fe_err = ind::rel(rich0, rich) + finest[j].1;
            let bar = gf.band_error + fe_err;
            assert!(
                e_r <= bar,
                "V={v} f={f} {name}: {e_r:e} outside the error bars {bar:e}"
            );
            assert!(
                e_r < HV_FE_CAP,
                "V={v} f={f} {name}: methods differ by {e_r:e}"
            );
        }
    }
    println!("  worst difference: {worst:.1e}");
}

/// The history's reported error figure bounds its measured error. A harmonic force moving at
/// V: the Green's-function history (P = cos 2πFt switched on at t = 0, the track at rest)
/// against the independent beam-element time stepping (the same force ramped on over 40 ms,
/// h = d/24, d/48, d/96, stored; Richardson on the finer two), compared at the common time
/// steps after both have settled to the steady moving response (the start-up transients
/// differ). The largest difference, relative to max |w|, must be within the history's
/// reported band error plus the FE's own error (the change of its extrapolation from the
/// coarser pair), and within [`HISTORY_FE_CAP`].
#[test]
fn history_error_figure_bounds_the_difference_to_time_stepping() {
    let p = Params::default();
    println!("history: Green's functions vs direct time stepping (after settling):");
    for (v, f) in [(80.0, 480.0), (20.0, 480.0), (80.0, 1074.0)] {
        let nb = 140;
        let t_settle = 0.16 + 3.0 * p.d / v;
        let t_end = t_settle + 4.0 * p.d / v;
        let force = Force::Harmonic {
            static_: 0.0,
            amplitude: 1.0,
            freq: f,
            phase: 0.0,
        };
        let gf = moving::history(&p, v, 0.0, &force, t_end, None).unwrap();
        let dt = gf.t[1];
        let per_bay = (p.d / (v * dt)).round() as usize;
        let x_start = ((nb as f64 * p.d - v * t_end) / 2.0 / p.d).round() * p.d;
        // FE steps 10 and 20 per GF step: every GF sample is an FE sample.
        let fe = |ne: usize, k: usize| -> Vec<f64> {
            let run = ind::fe_moving_harmonic(&p, v, f, nb, ne, k * per_bay, x_start, t_end, 0.04);
            let mut w = vec![f64::NAN; gf.t.len()];
            for (i, (_, _, z)) in run.iter().enumerate() {
                if (i + 1) % k == 0 && (i + 1) / k < w.len() {
                    w[(i + 1) / k] = z.re;
                }
            }
            w
        };
        // The two meshes' w at the GF samples (kept as `fe-history-V-F`).
        let inputs = format!("{p:?}; {v} m/s, {f} Hz, {per_bay} steps per bay, {t_end} s");
        // (Samples no FE step falls on are NaN: kept as null.)
        let kept = |w: Vec<f64>| -> Vec<Option<f64>> {
            w.into_iter().map(|x| (!x.is_nan()).then_some(x)).collect()
        };
        let back = |w: Vec<Option<f64>>| -> Vec<f64> {
            w.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()
        };
        let meshes = stored(&format!("fe-history-{v}-{f}"), &inputs, || {
            [kept(fe(24, 10)), kept(fe(48, 20)), kept(fe(96, 40))]
        });
        let [coarse, fine, finest] = meshes.map(back);
        let settled: Vec<usize> = (0..gf.t.len()).filter(|&n| gf.t[n] > t_settle).collect();
        let peak = settled.iter().fold(0.0f64, |a, &n| a.max(gf.w[n].abs()));
        let (mut diff, mut fe_err) = (0.0f64, 0.0f64);
        for &n in &settled {
            // Richardson on d/48, d/96; its error at most the change from the one on d/24,
            // d/48 (that one's own error, the larger).
            let rich = (4.0 * finest[n] - fine[n]) / 3.0;
            let rich0 = (4.0 * fine[n] - coarse[n]) / 3.0;
            diff = diff.max((gf.w[n] - rich).abs() / peak);
            fe_err = fe_err.max((rich0 - rich).abs() / peak);
        }
        println!(
            "  V = {v} m/s, F = {f} Hz: max |w| {peak:.3e} m; GF - FE {diff:.1e} of it (FE error {fe_err:.1e}); reported band error {:.1e}",
            gf.band_error
        );
        assert!(
            diff <= gf.band_error + fe_err,
            "V = {v}, F = {f}: difference {diff:e} above the reported error {:e} + FE {fe_err:e}",
            gf.band_error
        );
        assert!(diff < HISTORY_FE_CAP, "V = {v}, F = {f}: {diff:e}");
    }
}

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

fn peaks(f: &[f64], a: &[f64], lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (1..a.len() - 1)
        .filter(|&i| a[i] > a[i - 1] && a[i] > a[i + 1] && f[i] >= lo && f[i] <= hi)
        .map(|i| (f[i], a[i]))
        .collect()
}

/// The paper's Fig. 3.3: at 80 m/s the mid-span pinned-pinned peak is replaced by two peaks
/// spaced V/2d from it (paper: 1007 and 1141 Hz); their level falls as the speed rises; the
/// receptance above the sleeper is practically unchanged.
#[test]
fn doppler_splitting_of_the_pinned_pinned_peak() {
    let p = Params::default();
    let f: Vec<f64> = (3600..=4800).map(|i| f64::from(i) * 0.25).collect();
    let stat = trackvib::receptance::table(
        &p,
        &f,
        &[0.3, 0.0],
        trackvib::receptance::Method::Periodic,
        None,
        &[],
    )
    .unwrap();
    let mid0: Vec<f64> = stat.iter().map(|r| r[0].norm()).collect();
    let pp = peaks(&f, &mid0, 1000.0, 1150.0)
        .iter()
        .cloned()
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    println!(
        "stationary pinned-pinned peak: {} Hz, {:.3e} m/N",
        pp.0, pp.1
    );
    let mut last_level = pp.1;
    for v in [40.0, 80.0] {
        let r = moving::moving_receptance(&p, v, &f, &[0.3, 0.0]).unwrap();
        let mid: Vec<f64> = r.h[0].iter().map(|h| h.norm()).collect();
        let split = v / (2.0 * p.d);
        let lower = peaks(&f, &mid, pp.0 - split - 20.0, pp.0 - split + 20.0);
        let upper = peaks(&f, &mid, pp.0 + split - 20.0, pp.0 + split + 20.0);
        assert!(
            lower.len() == 1 && upper.len() == 1,
            "V={v}: {lower:?} {upper:?}"
        );
        let (l, u) = (lower[0], upper[0]);
        println!(
            "V = {v} m/s: peaks {} Hz and {} Hz (expected pp -/+ V/2d = {:.1} / {:.1} Hz; paper at 80 m/s: 1007 / 1141 Hz), levels {:.3e} / {:.3e} m/N",
            l.0, u.0, pp.0 - split, pp.0 + split, l.1, u.1
        );
        // Within 1 Hz (four steps of the 0.25 Hz grid: the two damped peaks' flanks overlap
        // and move each maximum by a fraction of a hertz; measured 0.4 Hz at most).
        assert!((l.0 - (pp.0 - split)).abs() < 1.0 && (u.0 - (pp.0 + split)).abs() < 1.0);
        assert!(l.1.max(u.1) < last_level, "levels fall as the speed rises");
        last_level = l.1.max(u.1);
        // "Practically unchanged" above the sleeper, next to the mid-span change: compare the
        // typical (median) change of |H| over 900–1200 Hz; the largest one sits in the
        // above-sleeper anti-resonance, which the moving load partly fills.
        let changes = |j: usize| {
            let mut c: Vec<f64> = r.h[j]
                .iter()
                .zip(&stat)
                .map(|(a, s)| (a.norm() / s[j].norm() - 1.0).abs())
                .collect();
            c.sort_by(|a, b| a.total_cmp(b));
            (c[c.len() / 2], c[c.len() - 1])
        };
        let (sl, mid) = (changes(1), changes(0));
        println!(
            "  change of |H| over 900-1200 Hz: above the sleeper median {:.1} % (largest {:.1} %), mid-span median {:.1} % (largest {:.1} %)",
            sl.0 * 100.0, sl.1 * 100.0, mid.0 * 100.0, mid.1 * 100.0
        );
        assert!(sl.0 < 0.1 && sl.0 < mid.0);
    }
}

/// The paper's Fig. 3.4: the loading-point displacement is modulated with the sleeper-passing
/// period; at 480 Hz its envelope does not depend on the speed (20 vs 80 m/s), at 1074 Hz it
/// does (lower at 80 m/s).
#[test]
fn speed_matters_at_pinned_pinned_not_at_480_hz() {
    let p = Params::default();
    let env = |v: f64, f: f64| -> (f64, f64) {
        let xs: Vec<f64> = (0..12).map(|i| f64::from(i) * p.d / 12.0).collect();
        let r = moving::moving_receptance(&p, v, &[f], &xs).unwrap();
        let m: Vec<f64> = r.h.iter().map(|h| h[0].norm()).collect();
        (
            m.iter().cloned().fold(f64::MAX, f64::min),
            m.iter().cloned().fold(0.0, f64::max),
        )
    };
    let mut ratios = vec![];
    for f in [480.0, 1074.0] {
        let (a, b) = (env(20.0, f), env(80.0, f));
        println!("f = {f} Hz: envelope |H_V| over a bay, 20 m/s: {:.3e}..{:.3e}; 80 m/s: {:.3e}..{:.3e} m/N", a.0, a.1, b.0, b.1);
        ratios.push(b.1 / a.1);
    }
    println!(
        "ratio of the envelope maxima 80/20 m/s: 480 Hz {:.3}, 1074 Hz {:.3}",
        ratios[0], ratios[1]
    );
    assert!((ratios[0] - 1.0).abs() < 0.05);
    assert!(ratios[1] < 0.8);
}

/// ∫ g(x, ξ, t) dt over `duration` (trapezoid on g's own samples), 2 kHz band.
fn green_integral(p: &Params, x: f64, xi: f64, duration: f64) -> f64 {
    let g = trackvib::green::green(p, x, xi, duration, 2000.0).unwrap();
    let dt = g.t[1];
    g.w.iter()
        .enumerate()
        .map(|(i, v)| if i == 0 { 0.5 * v } else { *v })
        .sum::<f64>()
        * dt
}

/// Independent static calculation of the same transfer (1.5 m from a load at 0.3 m): exact
/// static Timoshenko elements, nodes at 0 and 0.3 m of every bay, 401 supports with springs
/// from the support's element energies.
fn static_beam_transfer(p: &Params) -> f64 {
    let s = ind::section(p, 0.0);
    let ks = ind::support_stiffness(p, 0.0);
    let (mut elems, mut springs) = (Vec::new(), Vec::new());
    for _ in 0..401 {
        springs.push((elems.len(), ks));
        elems.push(ind::static_element(&s, 0.3));
        elems.push(ind::static_element(&s, p.d - 0.3));
    }
    springs.push((elems.len(), ks));
    let load = 2 * 200 + 1;
    ind::solve_beam(&elems, &springs, load)[load + 4][0].re
}

/// Causality 10 bays away (the band limit smears a front over ~1/f_stop): (largest |g| before
/// half the shear wave's arrival, the peak |g|, the arrival time).
fn before_the_shear_wave(p: &Params, xi: f64) -> (f64, f64, f64) {
    let far = trackvib::green::green(p, 6.3, xi, 0.05, 2000.0).unwrap();
    let arrival = 6.0 / (p.kappa * p.G / p.rho).sqrt();
    let peak = far.w.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let early = far
        .w
        .iter()
        .zip(&far.t)
        .filter(|(_, t)| **t < 0.5 * arrival)
        .fold(0.0f64, |a, (v, _)| a.max(v.abs()));
    (early, peak, arrival)
}

/// Time-domain Green's function g(x, ξ, t) of the infinite track: causal (nothing arrives
/// before the fastest wave, the shear wave at √(κG/ρ)) and its time integral is the static
/// deflection, checked against the exact static beam-element calculation of an independent
/// long track (receiver two bays from the impulse).
#[test]
fn green_function_is_causal_and_integrates_to_the_static_deflection() {
    let p = Params::default();
    let (x, xi) = (1.5, 0.3);
    let integral = green_integral(&p, x, xi, 0.6);
    let stat = static_beam_transfer(&p);
    let rel = (integral - stat).abs() / stat;
    let (early, peak, arrival) = before_the_shear_wave(&p, xi);
    println!(
        "g(1.5, 0.3, t): integral {integral:.6e} m/N vs static beam {stat:.6e} m/N (rel {rel:.1e})"
    );
    println!(
        "g(6.3, 0.3, t) before half the shear-wave arrival ({:.2} ms): {:.1e} of its peak",
        0.5 * arrival * 1e3,
        early / peak
    );
    assert!(rel < 1e-3, "{rel}");
    assert!(early < 1e-2 * peak);
}

/// The Green's matrix (built by the Floquet-row matrix product along the load path, with
/// rail transfers by recurrence) against the same sampled Green's function evaluated point by
/// point for each source position (one point solve per line and source): two code paths of
/// the same transform must agree to round-off.
#[test]
fn greens_matrix_rows_are_the_greens_function_along_the_load_path() {
    let p = Params::default();
    let (v, x0) = (80.0, 0.1);
    let m = moving::greens_matrix(&p, v, x0, 0.02, 1000.0).unwrap();
    let mut worst: f64 = 0.0;
    for i in [0usize, m.x.len() / 2] {
        let peak = m.g[i].iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for j in [0usize, 1, 7, 40, 90, 104] {
            let t = j as f64 * m.dt;
            let g =
                trackvib::green::green_at(&p, m.x[i], m.x[i] - v * t, &[t], m.window).unwrap()[0];
            worst = worst.max((g - m.g[i][j]).abs() / peak);
        }
    }
    println!("Green's matrix vs point-by-point Green's function: {worst:.1e} of the row peak");
    assert!(worst < 1e-9, "{worst}");
}

/// Loss factors (the classic preset: η = 0.02 on the rail, 0.25 on the pad, 1 on the ballast)
/// in the time domain: their causal form gives a causal Green's function — nothing before the
/// shear wave can arrive — whose time integral is the static deflection of the same track with
/// each stiffness k replaced by its causal static value k·φ(0), by the independent static
/// beam elements. (The hysteretic form has no such function: the wheel–rail kernel refused it.)
#[test]
fn loss_factors_in_causal_form_give_a_causal_green_function() {
    let p = Params::preset("classic").unwrap();
    let (x, xi) = (1.5, 0.3);
    // 2 s: below f1 the causal ballast loses its loss, so g decays slower than with the
    // default track's dampers (the integral to 0.6 s is 1.7e-3 short, to 1.2 s 3.9e-4).
    let integral = green_integral(&p, x, xi, 2.0);
    let q = p.for_time_domain();
    let phi0 = |eta: f64| trackvib::loss::factor(&q, eta, C::new(0.0, 0.0), 0.0).re;
    let mut s = p.clone();
    (s.E, s.G, s.kr, s.kb) = (
        p.E * phi0(p.eta_rail),
        p.G * phi0(p.eta_rail),
        p.kr * phi0(p.eta_kr),
        p.kb * phi0(p.eta_kb),
    );
    assert!(p.kx == 0.0 && p.ka == 0.0 && p.ks.is_infinite() && p.kl == 0.0);
    (s.eta_rail, s.eta_kr, s.eta_kb) = (0.0, 0.0, 0.0);
    let stat = static_beam_transfer(&s);
    let rel = (integral - stat).abs() / stat;
    let (early, peak, _) = before_the_shear_wave(&p, xi);
    println!(
        "classic, causal loss (f_eta = {} Hz; static φ: rail {:.3}, pad {:.3}, ballast {:.3}): ∫g = {integral:.6e} m/N vs static beam {stat:.6e} m/N (rel {rel:.1e}); before half the shear wave {:.1e} of the peak; {}",
        q.f_eta,
        phi0(p.eta_rail),
        phi0(p.eta_kr),
        phi0(p.eta_kb),
        early / peak,
        trackvib::loss::time_domain_note(&p, 2000.0).unwrap()
    );
    assert!(rel < 1e-3, "{rel}");
    assert!(early < 1e-2 * peak);
}

/// The time-window figure of H_V says whether the time integral has converged: on the classic
/// track with an undamped rail the waves near pinned-pinned hardly decay, and H_V there
/// changes by more than itself when the window doubles (0.3 → 0.6 s) — the figure must say so
/// (the old one, the size of D's last samples, reported 9e-2). With the classic rail's loss
/// factor (0.02) H_V barely changes, and the figure stays small.
#[test]
fn the_time_window_figure_flags_an_unconverged_moving_receptance() {
    use trackvib::green::Window;
    let freqs: Vec<f64> = (1000..=1150).map(f64::from).collect();
    for (eta_rail, converged) in [(0.0, false), (0.02, true)] {
        let mut p = Params::preset("classic").unwrap();
        p.eta_rail = eta_rail;
        let run = |dur: f64| {
            let w = Window::for_load(1600.0, 80.0, p.d, dur);
            moving::moving_receptance_with(
                &p,
                80.0,
                &freqs,
                &[0.3],
                w,
                dur,
                None,
                Default::default(),
            )
            .unwrap()
        };
        let (a, b) = (run(0.3), run(0.6));
        let change = (0..freqs.len())
            .map(|i| (b.h[0][i] - a.h[0][i]).norm() / b.h[0][i].norm())
            .fold(0.0f64, f64::max);
        println!("classic, eta_rail = {eta_rail}: H_V changes by {change:.2e} from T = 0.3 to 0.6 s; reported time-window figure {:.2e}", a.tail);
        if converged {
            assert!(change < 1e-2 && a.tail < 1e-2, "{change} {}", a.tail);
        } else {
            assert!(change > 1.0 && a.tail > 0.3, "{change} {}", a.tail);
        }
    }
}

/// The page's previews (`Resolution::Preview`: the sampled g repeats after the lags + 0.1 s
/// instead of + 0.5 s, and the moving receptance's high band reaches 2 instead of 4 times the
/// window's stop) against the full results: a convergence check of the two resolutions. The
/// preview's own error figure must cover the difference (it is shown while the full result is
/// being computed), for the paper's track and the classic one (loss factors in causal form,
/// softer damping in the rail), at a slow and a fast speed.
#[test]
fn previews_are_within_their_error_figures_of_the_full_results() {
    use trackvib::green::Resolution::Preview;
    let freqs: Vec<f64> = (1..=1600).map(f64::from).collect();
    for (name, p) in [
        ("mazilu2010", Params::default()),
        ("classic", Params::preset("classic").unwrap()),
    ] {
        for v in [20.0, 80.0] {
            let full = moving::moving_receptance(&p, v, &freqs, &[0.3]).unwrap();
            let pre = moving::moving_receptance_as(&p, v, &freqs, &[0.3], Preview).unwrap();
            let diff = full.h[0]
                .iter()
                .zip(&pre.h[0])
                .map(|(a, b)| (a - b).norm() / a.norm())
                .fold(0.0f64, f64::max);
            println!(
                "{name} H_V at {v} m/s: preview vs full {diff:.1e}, preview's figure {:.1e}",
                pre.band_error
            );
            assert!(
                diff <= pre.band_error,
                "{name}, {v} m/s: {diff} > {}",
                pre.band_error
            );

            let force = Force::Harmonic {
                freq: 1074.0,
                amplitude: 1.0,
                static_: 0.0,
                phase: 0.0,
            };
            let full = moving::history(&p, v, 0.0, &force, 0.2, None).unwrap();
            let pre = moving::history_as(&p, v, 0.0, &force, 0.2, None, Preview).unwrap();
            // The band-error figure leaves out the switch-on (first 20 ms); so does this.
            let from = full.t.iter().position(|&t| t >= 0.02).unwrap();
            let peak = full.w[from..].iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let diff = full.w[from..]
                .iter()
                .zip(&pre.w[from..])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0f64, f64::max)
                / peak;
            println!(
                "{name} history at {v} m/s: preview vs full {diff:.1e}, preview's figure {:.1e}",
                pre.band_error
            );
            assert!(
                diff <= pre.band_error,
                "{name}, {v} m/s: {diff} > {}",
                pre.band_error
            );

            // Support history: every row (sleeper, ballast, pad and subgrade forces) relative
            // to its peak, after the switch-on.
            let full = trackvib::support_forces::moving_history(&p, v, 0.0, &force, 0.15).unwrap();
            let pre =
                trackvib::support_forces::moving_history_as(&p, v, 0.0, &force, 0.15, Preview)
                    .unwrap();
            let from = full.t.iter().position(|&t| t >= 0.02).unwrap();
            let diff = full
                .rows
                .iter()
                .zip(&pre.rows)
                .map(|(a, b)| {
                    let peak = a[from..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    let d = a[from..].iter().zip(&b[from..]);
                    d.map(|(x, y)| (x - y).abs()).fold(0.0f64, f64::max) / peak
                })
                .fold(0.0f64, f64::max);
            println!(
                "{name} support history at {v} m/s: preview vs full {diff:.1e}, preview's figure {:.1e}",
                pre.band_error
            );
            assert!(
                diff <= pre.band_error,
                "{name}, {v} m/s: {diff} > {}",
                pre.band_error
            );
        }

        // The wheel–rail preview resolves half the band and has no error run (its figure is
        // infinite, and the page says "preview"): its sleeper-passing lines below its band
        // against the full run's, relative to the largest dynamic line (a 10 µm, 0.1 m
        // roughness at 80 m/s: the 800 Hz carrier).
        let setup: trackvib::interaction::Setup = serde_json::from_str(
            r#"{"speed": 80, "duration": 1,
                "roughness": {"kind": "harmonic", "wavelength": 0.1, "amplitude": 1e-5}}"#,
        )
        .unwrap();
        let full = trackvib::interaction::interaction(&p, &setup).unwrap();
        let pre = trackvib::interaction::interaction_as(&p, &setup, Preview).unwrap();
        assert!(full.band_error.is_finite() && pre.band_error == f64::INFINITY);
        let carrier = full.harmonics[1..]
            .iter()
            .fold(0.0f64, |m, h| m.max(h.amplitude));
        let worst = pre
            .harmonics
            .iter()
            .zip(&full.harmonics)
            .map(|(a, b)| (a.amplitude - b.amplitude).abs() / carrier)
            .fold(0.0f64, f64::max);
        println!(
            "{name} interaction preview: {} lines (full {}), worst {worst:.1e} of the carrier",
            pre.harmonics.len(),
            full.harmonics.len()
        );
        assert!(pre.harmonics.len() == 8 && worst < 0.1, "{worst}");
    }
}

/// H_V against the exact steady state by the wavenumber integral (tests/independent/
/// wavenumber.rs: Floquet–Bloch over the supports, no time domain, no transfer matrices). The
/// reference is first checked at V = 0 against the periodic-track receptance (two exact
/// methods that share no code); then at 20, 40 and 80 m/s (and the soft-pad track at 20 and
/// 80 m/s), above a sleeper and at mid-span, from 50 Hz to 2 kHz (pinned-pinned included), H_V
/// must be within 1e-3 of |H_V| and within its reported error figure (plus the reference's
/// own error).
#[test]
fn moving_receptance_matches_the_exact_wavenumber_integral() {
    let p = Params::default();
    let fs = [50.0, 300.0, 700.0, 1011.0, 1145.0, 1500.0, 2000.0];
    let at = [0.0, p.d / 2.0];
    let stationary = moving::moving_receptance(&p, 0.0, &fs, &at).unwrap();
    // The paper's track at three speeds, and its soft-pad variant (Fig. 3.2) at two.
    let soft = Params::softpad();
    let runs = [
        (&p, "mazilu2010", 20.0),
        (&p, "mazilu2010", 40.0),
        (&p, "mazilu2010", 80.0),
        (&soft, "softpad", 20.0),
        (&soft, "softpad", 80.0),
    ];
    // Every reference value, in the order the loops below read them.
    let mut points = Vec::new();
    for (t, v) in
        std::iter::once((0, 0.0)).chain(runs.iter().map(|r| (usize::from(r.1 == "softpad"), r.2)))
    {
        for &f in &fs {
            for &x in &at {
                points.push((t, v, f, x));
            }
        }
    }
    let mut exact = exact_hvs("wavenumber-hv", &[&p, &soft], &points).into_iter();
    let mut worst0: f64 = 0.0;
    for (i, &f) in fs.iter().enumerate() {
        for (j, &x) in at.iter().enumerate() {
            let (h, e) = exact.next().unwrap();
            let r = ind::rel(h, stationary.h[j][i]);
            assert!(
                r < 1e-5 && e < 1e-4,
                "V = 0, {f} Hz, x = {x}: reference {r:e} off (own {e:e})"
            );
            worst0 = worst0.max(r);
        }
    }
    println!("wavenumber integral at V = 0 vs the periodic-track receptance: worst {worst0:.1e}");
    println!(
        "H_V vs the exact wavenumber integral, |difference| / |H_V| (above sleeper / mid-span):"
    );
    for (p, name, v) in runs {
        let gf = moving::moving_receptance(p, v, &fs, &at).unwrap();
        let mut row = String::new();
        for (i, &f) in fs.iter().enumerate() {
            let mut cell = Vec::new();
            for (j, &x) in at.iter().enumerate() {
                let (h, e) = exact.next().unwrap();
                let r = ind::rel(gf.h[j][i], h);
                assert!(
                    e < 3e-4,
                    "V = {v}, {f} Hz, x = {x}: reference not converged ({e:e})"
                );
                assert!(
                    r <= 1e-3,
                    "V = {v}, {f} Hz, x = {x}: H_V {r:e} off the exact value"
                );
                assert!(
                    r <= gf.band_error + e,
                    "V = {v}, {f} Hz, x = {x}: {r:e} beyond the error figure {:e}",
                    gf.band_error
                );
                cell.push(format!("{r:.1e}"));
            }
            row += &format!("  {f} Hz {}", cell.join("/"));
        }
        println!("  {name}, {v} m/s (figure {:.1e}):{row}", gf.band_error);
    }
}

/// Histories against the exact steady state: a harmonic force moving at V (switched on at rest,
/// settled after 0.2 s) gives w(t) = Re[H_V(x(t), f) e^{iωt}], with H_V from the wavenumber
/// integral (tests/independent/wavenumber.rs) wherever the load is above a sleeper or at
/// mid-span. At 20, 40 and 80 m/s, 480 Hz and near pinned-pinned (1074 Hz): within 1e-3 of
/// max |w| and within the history's reported figure (plus the reference's own error).
#[test]
fn harmonic_history_matches_the_exact_steady_state() {
    let p = Params::default();
    println!("history vs the exact steady state (wavenumber integral), relative to max |w|:");
    let mut points = Vec::new();
    for v in [20.0, 40.0, 80.0] {
        for f in [480.0, 1074.0] {
            points.extend([(0, v, f, 0.0), (0, v, f, p.d / 2.0)]);
        }
    }
    let exact_all = exact_hvs("wavenumber-history", &[&p], &points);
    let mut exact_pairs = exact_all.chunks(2);
    for v in [20.0, 40.0, 80.0] {
        for f in [480.0, 1074.0] {
            let force = Force::Harmonic {
                static_: 0.0,
                amplitude: 1.0,
                freq: f,
                phase: 0.0,
            };
            let h = moving::history(&p, v, 0.0, &force, 0.4, None).unwrap();
            let om = 2.0 * std::f64::consts::PI * f;
            let exact = exact_pairs.next().unwrap();
            let settled: Vec<usize> = (0..h.t.len()).filter(|&n| h.t[n] > 0.2).collect();
            let peak = settled.iter().map(|&n| h.w[n].abs()).fold(0.0, f64::max);
            let (mut worst, mut count, mut ref_err) = (0.0f64, 0, 0.0f64);
            for &n in &settled {
                let local = h.x[n].rem_euclid(p.d);
                for (j, target) in [0.0, p.d / 2.0].iter().enumerate() {
                    let off = (local - target).abs().min((local - target - p.d).abs());
                    if off < 1e-9 * p.d {
                        let w = (exact[j].0 * C::from_polar(1.0, om * h.t[n])).re;
                        worst = worst.max((h.w[n] - w).abs() / peak);
                        ref_err = ref_err.max(exact[j].1 * exact[j].0.norm() / peak);
                        count += 1;
                    }
                }
            }
            println!(
                "  {v} m/s, {f} Hz: {worst:.1e} at {count} instants (figure {:.1e}, reference {ref_err:.1e})",
                h.band_error
            );
            assert!(
                count >= 5,
                "{v} m/s: only {count} instants over a sleeper or mid-span"
            );
            assert!(
                worst <= 1e-3,
                "{v} m/s, {f} Hz: history {worst:e} off the exact value"
            );
            assert!(
                worst <= h.band_error + ref_err,
                "{v} m/s, {f} Hz: beyond the figure"
            );
        }
    }
}

/// A history too long for twice the load's band within the work limit still runs, on the
/// load's band, and says so through its window and its (larger) error figure; a shorter one
/// resolves twice the band.
#[test]
fn a_long_history_falls_back_to_the_loads_band() {
    let p = Params::default();
    let force = Force::Harmonic {
        static_: 0.0,
        amplitude: 1.0,
        freq: 1600.0,
        phase: 0.0,
    };
    let short = moving::history(&p, 80.0, 0.0, &force, 0.2, None).unwrap();
    let long = moving::history(&p, 80.0, 0.0, &force, 2.0, None).unwrap();
    let ratio = short.window.f_stop / long.window.f_stop;
    println!(
        "0.2 s: {:.0} Hz, figure {:.1e}; 2 s: {:.0} Hz, figure {:.1e}",
        short.window.f_stop, short.band_error, long.window.f_stop, long.band_error
    );
    assert!((ratio - moving::HISTORY_WIDEN).abs() < 1e-9, "{ratio}");
    assert!(long.w.iter().all(|w| w.is_finite()) && long.band_error > short.band_error);
}
