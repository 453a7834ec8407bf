//! Loss factors: the complex stiffness k·φ(ω) of a spring with loss factor η.
//!
//! Two forms (parameter `f_eta`):
//! - `f_eta = 0`, hysteretic (the frequency-domain default, docs/model.md): φ = 1 + iη sgn f. Its
//!   loss is η at every frequency, but it has no causal impulse response: the force would
//!   start before the motion. The time-domain routes cannot use it.
//! - `f_eta > 0`, causal constant loss over a band (a continuous spectrum of Maxwell elements,
//!   log-uniform between the relaxation frequencies f1 and f2; Liu, Anderson & Kanamori,
//!   Geophys. J. R. astr. Soc. 47 (1976) 41–58):
//!
//!   ```text
//!   φ(ω) = 1 + c [L(ω) − Re L(ω_r)],   L(ω) = ln(1 + iω/ω1) − ln(1 + iω/ω2),
//!   ```
//!
//!   with ω_r = 2π f_eta and c = η / Im L(ω_r), so that φ(ω_r) = 1 + iη exactly. Between f1
//!   and f2 the loss is nearly η; L is analytic in the lower half plane (causal for exp(iωt)).
//!   Causality ties the stiffness to the loss (Kramers–Kronig): Re φ rises by about (2η/π)
//!   per e-fold of frequency, so a large η cannot hold over a wide band — f1 is set as low as
//!   keeps the static stiffness φ(0) = 1 − c Re L(ω_r) at least ½ (for η = 0.25 that is
//!   f1 ≈ f_eta/23, for η = 1 f1 ≈ 0.9 f_eta), and no lower than 0.1 Hz; f2 = 20 kHz, above
//!   every band the time-domain routes resolve.
//!
//! The time-domain routes use the causal form; for a model with hysteretic loss factors
//! ([`Params::for_time_domain`]) they take f_eta = [`DEFAULT_F_ETA`] and report how far the
//! causal track's receptance is from the hysteretic one ([`causal_mismatch`]).

use crate::params::Params;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Reference frequency of the causal form when the model gives none, Hz: inside the band where
/// track responses are usually read (sleeper and pad resonances, 100 Hz – 1 kHz).
pub const DEFAULT_F_ETA: f64 = 300.0;
/// Upper relaxation frequency of the causal form, Hz.
pub const F2: f64 = 20_000.0;
/// Lowest lower relaxation frequency, Hz.
pub const F1_MIN: f64 = 0.1;

/// (c, Re L(ω_r), ω1, ω2) of a causal form.
type Causal = (f64, f64, f64, f64);

/// The causal form of loss factor η with reference frequency f_r: (c, Re L(ω_r), ω1, ω2).
fn causal(eta: f64, f_r: f64) -> Causal {
    let w2 = 2.0 * PI * F2;
    let wr = 2.0 * PI * f_r;
    let l = |w1: f64| C64::new(1.0, wr / w1).ln() - C64::new(1.0, wr / w2).ln();
    let static_part = |w1: f64| {
        let lr = l(w1);
        eta / lr.im * lr.re
    };
    // Largest f_r/f1 (bisection on its log) with c Re L(ω_r) ≤ ½; it grows with f_r/f1.
    let top = (f_r / F1_MIN).max(1.0 + 1e-9).ln();
    let w1 = if static_part(2.0 * PI * f_r / top.exp()) <= 0.5 {
        2.0 * PI * f_r / top.exp()
    } else {
        let (mut lo, mut hi) = (0.0, top);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if static_part(2.0 * PI * f_r / mid.exp()) <= 0.5 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        2.0 * PI * f_r / lo.exp()
    };
    let lr = l(w1);
    (eta / lr.im, lr.re, w1, w2)
}

/// [`causal`] remembered per (η, f_eta): it runs a bisection, and φ is needed for every element
/// at every frequency line (it was 12 % of a classic-preset interaction).
fn causal_cached(eta: f64, f_r: f64) -> Causal {
    thread_local! {
        static SEEN: std::cell::RefCell<Vec<((u64, u64), Causal)>> =
            const { std::cell::RefCell::new(Vec::new()) };
    }
    let key = (eta.to_bits(), f_r.to_bits());
    SEEN.with(|seen| {
        let mut seen = seen.borrow_mut();
        if let Some((_, v)) = seen.iter().find(|(k, _)| *k == key) {
            return *v;
        }
        let v = causal(eta, f_r);
        if seen.len() >= 64 {
            seen.clear();
        }
        seen.push((key, v));
        v
    })
}

/// φ(ω) for loss factor `eta` in the model's form (`sgn` = sign of the frequency, used by the
/// hysteretic form; `omega` may carry the tiny imaginary part of an undamped track's wave pick).
pub fn factor(p: &Params, eta: f64, omega: C64, sgn: f64) -> C64 {
    if eta == 0.0 {
        return C64::new(1.0, 0.0);
    }
    if p.f_eta == 0.0 {
        return C64::new(1.0, eta * sgn);
    }
    let (c, lr, w1, w2) = causal_cached(eta, p.f_eta);
    let i = C64::new(0.0, 1.0);
    let l = (1.0 + i * omega / w1).ln() - (1.0 + i * omega / w2).ln();
    1.0 + c * (l - lr)
}

/// The loss factors a model uses, by name (rail first).
pub fn loss_factors(p: &Params) -> Vec<(&'static str, f64)> {
    crate::params::PARAMS
        .iter()
        .filter(|i| i.name.starts_with("eta_"))
        .filter_map(|i| p.get(i.name).filter(|v| *v > 0.0).map(|v| (i.name, v)))
        .collect()
}

impl Params {
    /// The model the time-domain routes compute: as given if it has no loss factors or gives
    /// f_eta, else with the causal form at [`DEFAULT_F_ETA`].
    pub fn for_time_domain(&self) -> Params {
        let mut p = self.clone();
        if p.f_eta == 0.0 && !loss_factors(&p).is_empty() {
            p.f_eta = DEFAULT_F_ETA;
        }
        p
    }
}

/// How far the causal form's track is from the hysteretic one: the largest and the RMS level
/// difference (dB) of the driving-point receptance, above a sleeper and at mid-span, on 80
/// log-spaced frequencies from `f_lo` to `f_hi` Hz. None for a model without loss factors.
pub fn causal_mismatch(p: &Params, f_lo: f64, f_hi: f64) -> Option<(f64, f64)> {
    if loss_factors(p).is_empty() {
        return None;
    }
    let mut hyst = p.clone();
    hyst.f_eta = 0.0;
    let causal = p.for_time_domain();
    let n = 80;
    let (mut worst, mut sum, mut count) = (0.0f64, 0.0, 0);
    for k in 0..n {
        let f = f_lo * (f_hi / f_lo).powf(k as f64 / (n - 1) as f64);
        let (a, b) = (
            crate::track::periodic::Frequency::new(&hyst, f).ok()?,
            crate::track::periodic::Frequency::new(&causal, f).ok()?,
        );
        for x in [0.0, 0.5 * p.d] {
            let (ha, hb) = (a.driving_point(x).ok()?, b.driving_point(x).ok()?);
            let db = 20.0 * (hb.norm() / ha.norm()).log10();
            worst = worst.max(db.abs());
            sum += db * db;
            count += 1;
        }
    }
    Some((worst, (sum / count as f64).sqrt()))
}

/// The note the time-domain routes print for a model with loss factors.
pub fn time_domain_note(p: &Params, f_hi: f64) -> Option<String> {
    let q = p.for_time_domain();
    let f_hi = f_hi.max(40.0);
    let (worst, rms) = causal_mismatch(p, 20.0, f_hi)?;
    let given = if p.f_eta == 0.0 {
        format!(
            "the loss factors ({}) are hysteretic, which is not causal; the time domain uses their causal form, exact at f_eta = {} Hz (set f_eta to choose)",
            loss_factors(p)
                .iter()
                .map(|(n, v)| format!("{n} = {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            q.f_eta
        )
    } else {
        format!(
            "loss factors in causal form, exact at f_eta = {} Hz",
            q.f_eta
        )
    };
    Some(format!(
        "{given}; from 20 to {f_hi:.0} Hz its receptance level is within {worst:.1} dB (RMS {rms:.1} dB) of the hysteretic track's"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form is the continuous Maxwell spectrum it stands for: ∫ iωτ/(1 + iωτ) dlnτ
    /// over τ from 1/ω2 to 1/ω1, summed numerically (midpoint rule on 20 000 log-spaced τ).
    #[test]
    fn the_closed_form_is_a_spectrum_of_maxwell_elements() {
        let (w1, w2) = (2.0 * PI * 3.0, 2.0 * PI * F2);
        for f in [0.5, 10.0, 300.0, 5000.0, 40_000.0] {
            let w = 2.0 * PI * f;
            let closed = C64::new(1.0, w / w1).ln() - C64::new(1.0, w / w2).ln();
            let (a, b) = ((1.0 / w2).ln(), (1.0 / w1).ln());
            let n = 20_000;
            let h = (b - a) / n as f64;
            let sum: C64 = (0..n)
                .map(|j| {
                    let tau = (a + (j as f64 + 0.5) * h).exp();
                    let iwt = C64::new(0.0, w * tau);
                    iwt / (1.0 + iwt) * h
                })
                .sum();
            assert!(
                (sum - closed).norm() < 1e-6 * closed.norm(),
                "{f} Hz: {sum} vs {closed}"
            );
        }
    }

    /// At f_eta the causal form is exactly 1 + iη; its loss stays within 20 % of η over a
    /// decade around f_eta for η ≤ 0.25; its static stiffness keeps at least half; and it is
    /// the hysteretic form when f_eta = 0.
    #[test]
    fn causal_form_matches_at_the_reference_and_keeps_half_the_static_stiffness() {
        let mut p = Params {
            f_eta: 300.0,
            ..Params::default()
        };
        for eta in [0.02, 0.1, 0.25, 0.5, 1.0] {
            let at = |f: f64| factor(&p, eta, C64::new(2.0 * PI * f, 0.0), 1.0);
            assert!((at(300.0) - C64::new(1.0, eta)).norm() < 1e-12, "{eta}");
            let stat = at(0.0);
            assert!(
                stat.im.abs() < 1e-15 && stat.re >= 0.5 - 1e-9,
                "{eta}: {stat}"
            );
            if eta <= 0.25 {
                for f in [100.0, 1000.0] {
                    let phi = at(f);
                    assert!(
                        (phi.im / phi.re / eta - 1.0).abs() < 0.2,
                        "{eta} at {f}: {phi}"
                    );
                }
            }
        }
        p.f_eta = 0.0;
        assert_eq!(
            factor(&p, 0.3, C64::new(10.0, 0.0), 1.0),
            C64::new(1.0, 0.3)
        );
    }
}
