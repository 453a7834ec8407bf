//! The windowed-sinc low-pass of sampled histories (the error figure's comparison, P2).

use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Zero crossings a side of the windowed-sinc low-pass of [`lowpass_at`].
pub(crate) const LOWPASS_ZEROS: usize = 8;

/// Samples x (step dt) low-passed to `fc` Hz at time t: Σ x_k h(t − t_k) / Σ h(t − t_k) with
/// h(τ) = sinc(2 fc τ) × the Lanczos window over [`LOWPASS_ZEROS`] zero crossings a side
/// (normalised: a constant passes exactly).
pub(crate) fn lowpass_at(x: &[f64], dt: f64, fc: f64, t: f64) -> f64 {
    lowpass_taps(x.len(), dt, fc, t).apply(x)
}

/// The taps h(t − t_k) of [`lowpass_at`] for samples 0 … len − 1 at t.
pub(super) struct Taps {
    pub(super) k0: usize,
    pub(super) h: Vec<f64>,
}

impl Taps {
    pub(super) fn apply(&self, x: &[f64]) -> f64 {
        self.apply_from(x, 0)
    }

    /// The taps moved `by` samples later.
    pub(super) fn apply_from(&self, x: &[f64], by: usize) -> f64 {
        let (mut sum, mut norm) = (0.0, 0.0);
        for (xk, h) in x[self.k0 + by..].iter().zip(&self.h) {
            sum += xk * h;
            norm += h;
        }
        sum / norm
    }
}

pub(super) fn lowpass_taps(len: usize, dt: f64, fc: f64, t: f64) -> Taps {
    let half = LOWPASS_ZEROS as f64 / (2.0 * fc);
    let k0 = ((t - half) / dt).ceil().max(0.0) as usize;
    let k1 = (((t + half) / dt).floor() as usize).min(len - 1);
    let mut taps = Vec::with_capacity((k1 + 1).saturating_sub(k0));
    // sin(πu) and sin(πu/Z) by rotation from tap to tap (u falls by 2 fc dt per tap): two
    // complex products instead of two sines per tap.
    let z = LOWPASS_ZEROS as f64;
    let u0 = 2.0 * fc * (t - k0 as f64 * dt);
    let du = 2.0 * fc * dt;
    let (mut e1, mut e2) = (
        C64::from_polar(1.0, PI * u0),
        C64::from_polar(1.0, PI * u0 / z),
    );
    let (r1, r2) = (
        C64::from_polar(1.0, -PI * du),
        C64::from_polar(1.0, -PI * du / z),
    );
    for k in k0..=k1 {
        let u = u0 - (k - k0) as f64 * du;
        let h = if u.abs() < 1e-12 {
            1.0
        } else {
            let (pu, pw) = (PI * u, PI * u / z);
            (e1.im / pu) * (e2.im / pw)
        };
        taps.push(h);
        e1 *= r1;
        e2 *= r2;
    }
    Taps { k0, h: taps }
}
