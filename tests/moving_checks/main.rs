//! Moving loads: the Green's-function route (src/time/moving/) against an independent direct
//! time-stepping simulation, limits, and the paper's observations (§3, Fig. 3.3–3.4). One file
//! per family of checks:
//!
//! - `fe`: H_V and the histories' error figure against the beam-element time stepping;
//! - `limits`: V → 0, a harmonic force switched on, a slow constant force;
//! - `paper`: the paper's Fig. 3.3 and 3.4;
//! - `green`: the Green's function and the Green's matrix;
//! - `loss_and_window`: causal loss factors, the time-window figure;
//! - `previews`: the page's previews against the full results;
//! - `exact`: H_V and histories against the exact wavenumber integral, the long history;
//! - here: the references they share.

#[path = "../independent/mod.rs"]
mod independent;
#[path = "../common/stored.rs"]
mod stored;

mod exact;
mod fe;
mod green;
mod limits;
mod loss_and_window;
mod paper;
mod previews;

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
