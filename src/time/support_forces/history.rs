//! The sleeper at x = 0 under a moving load (time domain, the paper's support Green's
//! functions, eq. 2.6 second line), from the sums of [`super::sums`].

use super::sums::{run, Receiver};
use crate::error::Error;
use crate::params::Params;
use crate::time::force::Force;
use crate::time::plan::{check_duration, Resolution, Window};

/// The sleeper at x = 0 while a load P(t) moves from x0 at V (from rest at t = 0).
#[derive(Clone, Debug, serde::Serialize)]
pub struct SupportHistory {
    pub t: Vec<f64>,
    /// Load position x0 + V t, m.
    pub x: Vec<f64>,
    /// One series per [`super::ROWS`] entry (m, rad or N).
    pub rows: Vec<Vec<f64>>,
    /// Largest change of any row when the Green's-function band is narrowed by 20 %, relative
    /// to that row's peak, × 4 (the one band-error rule), for t ≥ 20 ms (after the switch-on).
    pub band_error: f64,
    pub window: Window,
}

/// q_s(t) = ∫₀ᵗ g_s(x0 + Vτ, t − τ) P(τ) dτ with g_s = Σ_k w_k Re[S(ξ, Ω_k) e^{iΩ_k t}]: per
/// spectral line a running sum over the steps, each step integrated exactly for S(ξ(τ))
/// linear between steps and the harmonic force's exponentials (samples: S·P linear), so the
/// cost is lines × steps and no quadrature error grows with Ω_k dt. S(ξ) comes from the rail
/// at the sleeper, by reciprocity the rail w at ξ per unit (force, moment) at the sleeper:
/// [H_ww(ξ, 0), H_wM(ξ, 0)] = (w, θ)(0) per unit force at ξ (G(x, ξ) = G(ξ, x)ᵀ).
pub fn moving_history(
    p: &Params,
    v: f64,
    x0: f64,
    force: &Force,
    duration: f64,
) -> Result<SupportHistory, Error> {
    moving_history_as(p, v, x0, force, duration, Resolution::Full)
}

/// As [`moving_history`] at a given [`Resolution`].
pub fn moving_history_as(
    p: &Params,
    v: f64,
    x0: f64,
    force: &Force,
    duration: f64,
    res: Resolution,
) -> Result<SupportHistory, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    crate::time::samples::check_speed(v)?;
    force.check()?;
    check_duration(duration)?;
    if !x0.is_finite() || x0.abs() > crate::grid::MAX_ABS_POSITION {
        return Err(Error::input(
            "x0",
            format!("x0 = {x0} m must be finite and within ±1e5 m"),
        ));
    }
    let (plan, mut read) = run(
        p,
        v,
        x0,
        std::slice::from_ref(force),
        duration,
        res,
        &[Receiver::Sleeper],
    )?;
    let (out, out2) = read.remove(0).remove(0);
    let steps = plan.t.len();
    // After the switch-on, as for the loading-point history: a force that jumps at t = 0 has
    // energy at all frequencies, which no band limit resolves (it made the figure 0.5 where the
    // settled history matched the frequency domain to 1e-6).
    let settled = plan.t.iter().position(|&t| t >= 0.02).unwrap_or(steps);
    let band_error = (0..8)
        .map(|c| {
            let peak = out[c][settled..].iter().fold(0.0f64, |a, b| a.max(b.abs()));
            crate::time::plan::band_error(&out[c][settled..], &out2[c][settled..], peak)
        })
        .fold(0.0f64, f64::max);
    Ok(SupportHistory {
        t: plan.t,
        x: plan.x,
        rows: out,
        band_error,
        window: plan.window,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::periodic::Frequency;

    /// The reciprocity the moving history relies on: (w, θ) at the sleeper per unit force at ξ
    /// equals the rail w at ξ per unit (force, moment) at the sleeper.
    #[test]
    fn rail_at_the_sleeper_by_reciprocity() {
        let p = Params::default();
        for f in [0.0, 80.0, 1074.0] {
            let q = Frequency::new(&p, f).unwrap();
            let s0 = q.source(0.0).unwrap();
            for xi in [0.17, -0.45, 2.3, -3.1] {
                let direct = q.response(&q.source(xi).unwrap(), 0.0);
                let recip = q.response(&s0, xi);
                for (a, b) in [
                    (direct[(0, 0)], recip[(0, 0)]),
                    (direct[(1, 0)], recip[(0, 1)]),
                ] {
                    assert!(
                        (a - b).norm() <= 1e-9 * a.norm().max(1e-12),
                        "f={f} ξ={xi}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
