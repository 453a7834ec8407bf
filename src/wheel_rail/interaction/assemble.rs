//! The result of a run ([`Interaction`]) from its runs: per wheel the extremes, contact loss
//! and error figure, the impact peaks, the first wheel's harmonics and spectra.

use super::figure::{band_advice, band_errors, peak_errors};
use super::result::{Axle, Body, Bogie, Interaction, Spectra};
use super::roll::Rolled;
use super::setup::Setup;
use super::step::Run;
use super::summary::{band_limited_extremes, impact_passes, sleeper_harmonics, time_below_zero};
use super::ErrorRun;
use crate::error::Error;
use crate::params::Params;

/// The result from the run and the error figure's run (none: an infinite figure), band
/// `band` Hz (the run's).
pub(super) fn interaction_from(
    p: &Params,
    setup: &Setup,
    band: f64,
    rolled: Rolled,
    coarse: Option<Result<ErrorRun, Error>>,
) -> Result<Interaction, Error> {
    let Rolled {
        runs,
        bodies,
        kernel: k,
        roughness: r,
        train,
    } = rolled;
    if !runs
        .iter()
        .flat_map(|run| run.force.iter().chain(&run.wheel))
        .all(|x| x.is_finite() && x.abs() < 1e6 * setup.wheel.load)
    {
        return Err(Error::param("model", "the interaction diverged"));
    }
    let coarse = coarse.transpose()?;
    let (v, dt, steps) = (setup.speed, k.dt, runs[0].force.len());
    let t: Vec<f64> = (0..steps).map(|n| n as f64 * dt).collect();
    let settle = setup.settle_time();
    let s0 = t.iter().position(|&x| x >= settle).unwrap_or(steps - 1);
    let errors = match &coarse {
        Some(coarse) => band_errors(setup, &runs, &train.behind, dt, coarse, settle, band),
        None => vec![f64::INFINITY; runs.len()],
    };
    let mut axles: Vec<Axle> = runs
        .into_iter()
        .zip(r)
        .zip(errors)
        .enumerate()
        .map(|(a, ((run, rough), e))| wheel_summary(run, rough, s0, dt, e, train.at[a]))
        .collect();
    let mut peaks = if v > 0.0 {
        impact_passes(setup, &axles, dt)
    } else {
        Vec::new()
    };
    if let Some(coarse) = &coarse {
        let forces: Vec<&[f64]> = axles.iter().map(|a| &a.force[..]).collect();
        peak_errors(&mut peaks, (&forces, dt), coarse, band);
    }
    let first = axles.remove(0);
    let band_error = axles
        .iter()
        .fold(first.band_error, |m, a| m.max(a.band_error));
    let lead = Run {
        force: first.force,
        wheel: first.wheel,
        rail: first.rail,
    };
    let harmonics = if v > 0.0 {
        sleeper_harmonics(&lead.force, dt, s0, k.x.len(), v / p.d, band)
    } else {
        Vec::new()
    };
    let spectra = Spectra::of(&lead, dt, s0, band);
    Ok(Interaction {
        dt,
        x: t.iter().map(|t| setup.x0 + v * t).collect(),
        t,
        force: lead.force,
        wheel: lead.wheel,
        rail: lead.rail,
        roughness: first.roughness,
        static_compression: setup.wheel.static_compression(),
        contact_stiffness: setup.wheel.contact_stiffness(),
        settle,
        max_force: first.max_force,
        min_force: first.min_force,
        loss_time: first.loss_time,
        loss_time_window: first.loss_time_window,
        first_loss: first.first_loss,
        harmonics,
        spectra,
        band_error,
        tail: k.tail,
        axles,
        axle_rounding: train.rounding,
        bodies: bodies.into_iter().map(body).collect(),
        pair_kernels: train.kernels.len(),
        pair_cut: train.cut,
        band_advice: band_advice(p, setup, band, &peaks),
        peaks,
    })
}

/// One wheel's histories and summary: the roughness under it, extremes, contact loss (the
/// compression δ = wheel − rail + roughness, its zero crossings resolved between steps), its
/// error figure and its place `behind` the first, m.
fn wheel_summary(
    run: Run,
    rough: Vec<f64>,
    s0: usize,
    dt: f64,
    band_error: f64,
    behind: f64,
) -> Axle {
    // A contact force is never negative: where an impact's reconstruction between samples
    // rings below zero, the extreme is the contact's zero.
    let (max_force, min_force) = band_limited_extremes(&run.force, s0);
    let min_force = min_force.max(0.0);
    let delta: Vec<f64> = (0..run.force.len())
        .map(|n| run.wheel[n] - run.rail[n] + rough[n])
        .collect();
    let (loss_time, first_loss) = time_below_zero(&delta, dt, 0);
    let (loss_time_window, _) = time_below_zero(&delta, dt, s0);
    Axle {
        behind,
        force: run.force,
        wheel: run.wheel,
        rail: run.rail,
        roughness: rough,
        max_force,
        min_force,
        loss_time,
        loss_time_window,
        first_loss,
        band_error,
    }
}

/// A car's body and bogies, bounce and pitch at every step.
fn body(b: Vec<[f64; 6]>) -> Body {
    let history = |i: usize| b.iter().map(|x| x[i]).collect();
    Body {
        bounce: history(0),
        pitch: history(1),
        bogies: [2, 4].map(|i| Bogie {
            bounce: history(i),
            pitch: history(i + 1),
        }),
    }
}
