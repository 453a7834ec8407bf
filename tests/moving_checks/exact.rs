//! H_V and histories against the exact steady state of the wavenumber integral, and the long
//! history that keeps the load's band.

use super::*;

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
