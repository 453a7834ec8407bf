//! Notable frequencies of a receptance curve: resonances (peaks of |H|), anti-resonances
//! (dips) and the pinned-pinned peak, found from the computed curve itself (not assumed), for
//! the page's markers and the CLI.

use serde::Serialize;

/// One notable frequency of a curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Feature {
    /// "resonance", "anti-resonance" or "pinned-pinned".
    pub kind: &'static str,
    /// Frequency, Hz (vertex of the parabola through the three grid points around the extremum).
    pub f: f64,
    /// Level at the grid extremum, dB re 1 (of the curve's unit).
    pub level_db: f64,
    /// Topographic prominence, dB: how far the level falls (peak) or rises (dip) before the
    /// curve passes it again.
    pub prominence_db: f64,
}

/// Peaks and dips of |H| (`mag` on the frequency grid `f`, ascending) whose prominence is at
/// least `min_prominence_db`. The peak nearest `f_pp` (Hz, within 10 %) is labelled
/// "pinned-pinned"; pass 0 to label none. Non-finite or non-positive values end a run and are
/// never reported.
pub fn notable(f: &[f64], mag: &[f64], f_pp: f64, min_prominence_db: f64) -> Vec<Feature> {
    let n = f.len().min(mag.len());
    let level: Vec<f64> = mag[..n]
        .iter()
        .map(|&m| {
            if m.is_finite() && m > 0.0 {
                20.0 * m.log10()
            } else {
                f64::NAN
            }
        })
        .collect();
    let mut out = Vec::new();
    for i in 1..n.saturating_sub(1) {
        let (l0, l1, l2) = (level[i - 1], level[i], level[i + 1]);
        if !(l0.is_finite() && l1.is_finite() && l2.is_finite()) {
            continue;
        }
        // s = +1 for a peak, −1 for a dip; plateaus count once (strict on the right).
        let s = if l1 > l0 && l1 >= l2 {
            1.0
        } else if l1 < l0 && l1 <= l2 {
            -1.0
        } else {
            continue;
        };
        let prominence = prominence(&level, i, s);
        if prominence < min_prominence_db {
            continue;
        }
        let kind = if s > 0.0 {
            "resonance"
        } else {
            "anti-resonance"
        };
        out.push(Feature {
            kind,
            f: vertex(&f[i - 1..=i + 1], &level[i - 1..=i + 1]),
            level_db: l1,
            prominence_db: prominence,
        });
    }
    if f_pp > 0.0 {
        let nearest = out
            .iter_mut()
            .filter(|x| x.kind == "resonance" && (x.f / f_pp - 1.0).abs() < 0.1)
            .min_by(|a, b| (a.f - f_pp).abs().total_cmp(&(b.f - f_pp).abs()));
        if let Some(x) = nearest {
            x.kind = "pinned-pinned";
        }
    }
    out
}

/// Prominence of the extremum at i (s = +1 peak, −1 dip): on each side, the largest excursion
/// from it before the curve passes it (or ends); the smaller of the two sides.
fn prominence(level: &[f64], i: usize, s: f64) -> f64 {
    let side = |range: &mut dyn Iterator<Item = usize>| -> f64 {
        let mut deepest = 0.0f64;
        for j in range {
            let d = s * (level[i] - level[j]);
            if !d.is_finite() || d < 0.0 {
                break;
            }
            deepest = deepest.max(d);
        }
        deepest
    };
    side(&mut (0..i).rev()).min(side(&mut (i + 1..level.len())))
}

/// Abscissa of the vertex of the parabola through three points (any spacing).
fn vertex(x: &[f64], y: &[f64]) -> f64 {
    let (x0, x1, x2) = (x[0], x[1], x[2]);
    let (y0, y1, y2) = (y[0], y[1], y[2]);
    let num = (x1 - x0).powi(2) * (y1 - y2) - (x1 - x2).powi(2) * (y1 - y0);
    let den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
    if den == 0.0 || !num.is_finite() {
        return x1;
    }
    let v = x1 - 0.5 * num / den;
    v.clamp(x0, x2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64 as C64;

    /// Two-mass chain (ground–k1–m1–k2–m2), force on m1, light damping: |H| of m1 peaks near
    /// the two undamped natural frequencies and dips exactly at √(k2/m2)/2π (the absorber).
    #[test]
    fn finds_the_resonances_and_the_anti_resonance_of_a_two_mass_chain() {
        let (m1, m2, k1, k2, eta) = (10.0, 2.0, 1e6, 4e5, 1e-3);
        let f: Vec<f64> = (1..=4000).map(|i| i as f64 * 0.1).collect();
        let mag: Vec<f64> = f
            .iter()
            .map(|&fi| {
                let w2 = (2.0 * std::f64::consts::PI * fi).powi(2);
                let (k1c, k2c) = (C64::new(k1, k1 * eta), C64::new(k2, k2 * eta));
                let d22 = k2c - m2 * w2;
                let det = (k1c + k2c - m1 * w2) * d22 - k2c * k2c;
                (d22 / det).norm()
            })
            .collect();
        // Undamped natural frequencies: roots of m1 m2 λ² − (m1 k2 + m2 (k1 + k2)) λ + k1 k2.
        let (a, b, c) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
        let disc = (b * b - 4.0 * a * c).sqrt();
        let fn_ = |l: f64| l.sqrt() / (2.0 * std::f64::consts::PI);
        let (fa, fb) = (fn_((-b - disc) / (2.0 * a)), fn_((-b + disc) / (2.0 * a)));
        let fz = fn_(k2 / m2);
        let found = notable(&f, &mag, 0.0, 3.0);
        let kinds: Vec<_> = found.iter().map(|x| x.kind).collect();
        assert_eq!(
            kinds,
            ["resonance", "anti-resonance", "resonance"],
            "{found:?}"
        );
        for (x, want) in found.iter().zip([fa, fz, fb]) {
            assert!((x.f - want).abs() < 0.02, "{} vs {want}", x.f);
            assert!(x.prominence_db > 20.0);
        }
        // The pinned-pinned label goes to the peak nearest the given frequency only.
        let pp = notable(&f, &mag, fb * 1.05, 3.0);
        assert_eq!(pp[2].kind, "pinned-pinned");
        assert_eq!(pp[0].kind, "resonance");
    }

    #[test]
    fn small_ripples_and_bad_values_are_not_features() {
        let f: Vec<f64> = (0..200).map(f64::from).collect();
        let mut mag: Vec<f64> = f.iter().map(|x| 1.0 + 0.01 * (x * 0.7).sin()).collect();
        mag[50] = f64::NAN;
        mag[80] = 0.0;
        assert!(notable(&f, &mag, 0.0, 1.0).is_empty());
        assert!(notable(&[], &[], 0.0, 1.0).is_empty());
        assert!(notable(&[1.0], &[2.0], 1.0, 1.0).is_empty());
    }
}
