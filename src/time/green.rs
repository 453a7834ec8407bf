//! Time-domain Green's functions of the infinite periodic track (paper §2, eq. 2.6–2.7).
//!
//! g is the inverse Fourier transform of the exact receptance,
//!
//! ```text
//!   g(x, ξ, t) = (1/π) Re ∫₀^∞ H(x, ξ, Ω) e^{iΩt} dΩ  ≈  Σ_k w_k Re[H(x, ξ, Ω_k) e^{iΩ_k t}],
//! ```
//!
//! sampled on Ω_k = k ΔΩ with trapezoid weights times a window W(Ω) (1 up to `f_pass`, raised
//! cosine to 0 at `f_stop`). ΔΩ = 2π/T_g sets the period T_g of the sampled g (aliasing), `f_stop`
//! its time resolution. Each Ω_k is solved once ([`crate::track::periodic::Frequency`]); for a receiver x at or ahead of
//! the source ξ, H(x, ξ) = H(ξ, x) = row(ξ) · R_L⁻ᵐ · a_L(x) (left Floquet waves, m bays
//! apart), so sources anywhere along the track cost the same — the track is never truncated.
//! [`crate::time::path`] evaluates g along a moving load's path for all lines at once; the
//! set-up every time-domain result shares is [`crate::time::plan`] (re-exported here for
//! outside callers, as before the split).

pub use super::plan::{
    Plan, Resolution, Spectrum, Window, MAX_DURATION, MAX_LINES, PREVIEW_MARGIN,
};

use crate::error::Error;
use crate::params::Params;
use crate::time::plan::{band_error, check_band, check_duration};
use crate::track::periodic::split;
use num_complex::Complex64 as C64;

/// Time-domain Green's functions of the track for a unit impulse at ξ at t = 0: the rail w at
/// x, and the dofs (x, z, α, u, v) of the support at the sleeper that starts x's bay.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Green {
    pub t: Vec<f64>,
    pub w: Vec<f64>,
    pub support: [Vec<f64>; 5],
    pub band_error: f64,
    pub window: Window,
}

/// g(x, ξ, t) on t = 0, dt, … up to `duration`, band-limited to `f_band` Hz (+ margin).
pub fn green(p: &Params, x: f64, xi: f64, duration: f64, f_band: f64) -> Result<Green, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    check_duration(duration)?;
    check_band(f_band)?;
    crate::grid::check_positions(&[x, xi], "at")?;
    let Plan {
        window,
        narrow,
        spectrum,
    } = Plan::new(p, Window::for_load(f_band, 0.0, p.d, duration))?;
    let dt = window.dt_max();
    let steps = crate::time::samples::step_count(duration, dt);
    let node = split(x, p.d).0 as f64 * p.d;
    let mut out = vec![vec![0.0; steps]; 6];
    let mut out2 = vec![0.0; steps];
    for line in &spectrum.lines {
        let (om, q) = (line.om, &line.q);
        let (w, w2) = (window.w(line.k), narrow.w(line.k));
        let src = q.source(xi)?;
        let hw = q.response(&src, x)[(0, 0)];
        let rail_at_node = q.response(&src, node);
        let s = q.support.responses * rail_at_node.column(0);
        let rot = C64::from_polar(1.0, om * dt);
        let mut ph = C64::new(1.0, 0.0);
        for n in 0..steps {
            if n % 512 == 0 {
                ph = C64::from_polar(1.0, om * n as f64 * dt);
            }
            let v = (hw * ph).re;
            out[0][n] += w * v;
            out2[n] += w2 * v;
            for c in 0..5 {
                out[c + 1][n] += w * (s[c] * ph).re;
            }
            ph *= rot;
        }
    }
    // Very far apart on a weak rail the bay steps' powers overflow (found by the property test:
    // G = 0.47 Pa, 31 000 bays): say so, naming the positions, rather than return NaN.
    if !out.iter().flatten().all(|v| v.is_finite()) {
        let bays = ((x - xi) / p.d).abs().round();
        return Err(Error::input(
            "at",
            format!("g at x = {x} m from a source at {xi} m ({bays} bays apart) is not representable for this model: bring the points closer"),
        ));
    }
    let peak = out[0].iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let band_error = band_error(&out[0], &out2, peak);
    let w = out.remove(0);
    let support = [
        out.remove(0),
        out.remove(0),
        out.remove(0),
        out.remove(0),
        out.remove(0),
    ];
    Ok(Green {
        t: (0..steps).map(|n| n as f64 * dt).collect(),
        w,
        support,
        band_error,
        window,
    })
}

/// g^w(x, ξ, t) at the given times for the sampled spectrum of `window` (direct sum, one
/// point solve per line): a reference for the faster paths.
pub fn green_at(
    p: &Params,
    x: f64,
    xi: f64,
    times: &[f64],
    window: Window,
) -> Result<Vec<f64>, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    crate::grid::check_positions(&[x, xi], "at")?;
    let spectrum = Plan::new(p, window)?.spectrum;
    let mut out = vec![0.0; times.len()];
    for line in &spectrum.lines {
        let h = line.q.receptance(x, xi)?;
        let w = window.w(line.k);
        for (o, &t) in out.iter_mut().zip(times) {
            *o += w * (h * C64::from_polar(1.0, line.om * t)).re;
        }
    }
    Ok(out)
}
