//! The force history P(t) of a moving or standing load, as the requests give it, its checks,
//! and its harmonic components (for the lag-0 corrections of the histories).

use crate::error::Error;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Largest force magnitude accepted, N.
pub const MAX_FORCE: f64 = 1e9;

/// A force history P(t), N, switched on at t = 0 (as the requests take it, `{kind: "harmonic",
/// freq, amplitude?, static?, phase?}` or `{kind: "samples", dt, values}`).
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Force {
    /// P = static + amplitude · cos(2π freq t + phase), N.
    Harmonic {
        freq: f64,
        #[serde(default = "one")]
        amplitude: f64,
        #[serde(default, rename = "static")]
        static_: f64,
        #[serde(default)]
        phase: f64,
    },
    /// Samples P(k·dt), linearly interpolated, 0 after the last one.
    Samples { dt: f64, values: Vec<f64> },
}

fn one() -> f64 {
    1.0
}

impl Force {
    pub(crate) fn check(&self) -> Result<(), Error> {
        match self {
            Force::Harmonic {
                static_: p0,
                amplitude: p1,
                freq: f,
                phase,
            } => {
                if ![p0, p1]
                    .iter()
                    .all(|v| v.is_finite() && v.abs() <= MAX_FORCE)
                    || !phase.is_finite()
                {
                    return Err(Error::param("force", format!("amplitudes must be finite and within ±{MAX_FORCE:e} N, the phase finite")));
                }
                if !(f.is_finite() && *f >= 0.0 && *f <= 10_000.0) {
                    return Err(Error::input(
                        "freq",
                        format!("F = {f} Hz must be in [0, 10000] Hz"),
                    ));
                }
            }
            Force::Samples { dt, values } => {
                if !(dt.is_finite() && *dt > 0.0) {
                    return Err(Error::param(
                        "force",
                        format!("sample step dt = {dt} s must be > 0"),
                    ));
                }
                if values.is_empty()
                    || values.len() > 10_000_000
                    || !values.iter().all(|v| v.is_finite())
                {
                    return Err(Error::param("force", "needs 1 to 10^7 finite samples"));
                }
                if 0.5 / dt > 10_000.0 {
                    return Err(Error::param("force", format!("sample step dt = {dt} s resolves more than 10 kHz; resample to dt ≥ 5e-5 s")));
                }
            }
        }
        Ok(())
    }

    /// Highest frequency the force carries, Hz.
    pub(crate) fn band(&self) -> f64 {
        match self {
            Force::Harmonic { freq: f, .. } => *f,
            Force::Samples { dt, .. } => 0.5 / dt,
        }
    }

    pub(crate) fn at(&self, t: f64) -> f64 {
        match self {
            Force::Harmonic {
                static_: p0,
                amplitude: p1,
                freq: f,
                phase,
            } => p0 + p1 * (2.0 * PI * f * t + phase).cos(),
            Force::Samples { dt, values } => {
                let u = t / dt;
                let i = u.floor() as usize;
                match (values.get(i), values.get(i + 1)) {
                    (Some(a), Some(b)) => a + (b - a) * (u - i as f64),
                    (Some(a), None) if u - i as f64 == 0.0 => *a,
                    _ => 0.0,
                }
            }
        }
    }
}

/// The force's two decompositions into harmonic terms, one for each lag-0 correction that
/// uses it (the loading point's, `crate::time::moving::history`; the support's,
/// `crate::time::support_forces`).
///
/// Lag-0 correction ("missing mass"): g has a jump at lag 0 that no band limit resolves, and
/// the band-limited g leaks to negative lags, which a convolution from τ = 0 never sees.
/// For each harmonic component ω_c of the force the lost part is exactly
/// c(x, ω_c) = H(x, x, ω_c) − Σ_j c_j g_W(x, x, t_j) e^{−iω_c t_j} dt (lags over the decay of
/// g), added as Re[p̂_c e^{iω_c t} c(x, ω_c)]; sampled forces get the static part P(t) c(x, 0).
impl Force {
    /// One-sided: (ω_c ≥ 0, complex amplitude p̂_c), P = Re Σ p̂_c e^{iω_c t} (a harmonic force
    /// at 0 Hz is one static term; a sampled force one unit term the samples multiply).
    pub(crate) fn components(&self) -> Vec<(f64, C64)> {
        match self {
            Force::Harmonic {
                static_: p0,
                amplitude: p1,
                freq: f,
                phase,
            } if *f > 0.0 => {
                vec![
                    (0.0, C64::new(*p0, 0.0)),
                    (2.0 * PI * f, C64::from_polar(*p1, *phase)),
                ]
            }
            Force::Harmonic {
                static_: p0,
                amplitude: p1,
                phase,
                ..
            } => vec![(0.0, C64::new(p0 + p1 * phase.cos(), 0.0))],
            Force::Samples { .. } => vec![(0.0, C64::new(1.0, 0.0))],
        }
    }

    /// Two-sided: P = Σ c_σ e^{iστ} (harmonic: σ = 0, ±ω0), or one term c = 1 with the samples
    /// at `t` multiplying it.
    pub(crate) fn two_sided_terms(&self, t: &[f64]) -> (Vec<(f64, C64)>, Option<Vec<f64>>) {
        match self {
            Force::Harmonic {
                static_: p0,
                amplitude: p1,
                freq: f,
                phase,
            } => {
                let w0 = 2.0 * PI * f;
                let half = C64::from_polar(0.5 * p1, *phase);
                (
                    vec![(0.0, C64::new(*p0, 0.0)), (w0, half), (-w0, half.conj())],
                    None,
                )
            }
            Force::Samples { .. } => (
                vec![(0.0, C64::new(1.0, 0.0))],
                Some(t.iter().map(|&t| self.at(t)).collect()),
            ),
        }
    }
}
