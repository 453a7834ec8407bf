//! H_V and the histories' error figure against the beam-element time stepping.

use super::*;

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
