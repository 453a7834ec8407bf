//! The page's previews against the full results, within their error figures.

use super::*;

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
