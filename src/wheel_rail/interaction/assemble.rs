//! The result of a run ([`Interaction`]) from its runs: per wheel the extremes, contact loss
//! and error figure, the impact peaks, the first wheel's harmonics and spectra.

use super::cache::kept_run;
use super::figure::coarse_errors;
use super::result::{Axle, Body, Interaction, Peak, Spectra, PEAK_AFTER};
use super::roll::{roll, Rolled};
use super::setup::{Setup, MIN_BAND};
use super::step::Run;
use super::summary::{band_limited_extremes, impact_peaks, sleeper_harmonics, time_below_zero};
use super::train::whole_steps;
use super::{as_rolled, coarse_roll, Figure};
use crate::error::Error;
use crate::params::Params;
use crate::time::green::Resolution;
use crate::time::samples::step_count;

pub(super) fn interaction_with(
    p: &Params,
    setup: &Setup,
    res: Resolution,
    figure: Figure,
) -> Result<Interaction, Error> {
    let (p, setup) = as_rolled(p, setup)?;
    let (p, setup) = (&p, &setup);
    if let Figure::Given(e) = figure {
        if !(e.dt.is_finite() && e.dt > 0.0)
            || e.forces.len() != setup.axles.len() + 1
            || e.forces
                .iter()
                .any(|f| f.len() != step_count(setup.duration, e.dt))
        {
            return Err(Error::input(
                "error_run",
                "the error figure's run does not fit this setup (its wheels or steps differ)",
            ));
        }
    }
    let v = setup.speed;
    let scale = match res {
        Resolution::Full => 1.0,
        Resolution::Preview => (MIN_BAND / setup.band).clamp(0.5, 1.0),
    };
    let band = setup.band * scale;
    // The run and, at full resolution, the error figure's run: band and time step narrowed
    // together (a consistent coarser discretisation, so the figure sees the step's error as
    // well as the band's; narrowing the band at the same step missed the first, and
    // under-reported). Natively side by side on two threads (the browser has none).
    let coarse_run = || coarse_roll(p, setup);
    // The run `prepare` kept where it is this one's.
    let full_run = || kept_run(p, setup).map_or_else(|| roll(p, setup, 1.0, res), Ok);
    let (rolled, coarse) = match (res, figure) {
        // A preview: half the band at one step per sample of g.
        (Resolution::Preview, _) => (roll(p, setup, scale, res), None),
        (Resolution::Full, Figure::Skip) => (full_run(), None),
        (Resolution::Full, Figure::Given(e)) => (full_run(), Some(Ok(e.clone()))),
        (Resolution::Full, Figure::Here) if cfg!(target_arch = "wasm32") => {
            (roll(p, setup, scale, res), Some(coarse_run()))
        }
        (Resolution::Full, Figure::Here) => std::thread::scope(|s| {
            let other = s.spawn(coarse_run);
            let main = roll(p, setup, scale, res);
            let coarse = other
                .join()
                .unwrap_or_else(|_| Err(Error::param("model", "the error figure's run failed")));
            (main, Some(coarse))
        }),
    };
    let Rolled {
        runs,
        bodies,
        kernel: k,
        roughness: r,
        train,
    } = rolled?;
    if !runs
        .iter()
        .flat_map(|run| run.force.iter().chain(&run.wheel))
        .all(|x| x.is_finite() && x.abs() < 1e6 * setup.wheel.load)
    {
        return Err(Error::param("model", "the interaction diverged"));
    }
    let coarse = coarse.transpose()?;
    let (dt, steps) = (k.dt, runs[0].force.len());
    let t: Vec<f64> = (0..steps).map(|n| n as f64 * dt).collect();
    let settle = setup.settle_time();
    let s0 = t.iter().position(|&x| x >= settle).unwrap_or(steps - 1);
    // Per wheel: roughness under it, extremes, contact loss (the compression δ = wheel − rail
    // + roughness, its zero crossings resolved between steps), error figure.
    let band_errors = match &coarse {
        Some(coarse) => {
            // Each wheel of the coarser run, at its own whole steps, is where the run's is
            // (B_c − B)/V later: the track under it (sleepers, roughness, joints) follows
            // its place, a flat its time. Compared at both, the closer one is the figure: the
            // discretisation, not the two roundings of its place (which made it up to 40
            // times too large for a four-axle car on a smooth rail).
            let ahead = whole_steps(&setup.axles, v * coarse.dt);
            let shifts: Vec<f64> = (0..runs.len())
                .map(|a| ahead[a] as f64 * coarse.dt - train.behind[a] as f64 * dt)
                .collect();
            coarse_errors(
                &runs.iter().map(|r| &r.force[..]).collect::<Vec<_>>(),
                dt,
                &coarse.forces.iter().map(|f| &f[..]).collect::<Vec<_>>(),
                (coarse.dt, &shifts),
                settle,
                band,
                setup.wheel.load,
            )
        }
        None => vec![f64::INFINITY; runs.len()],
    };
    let mut axles: Vec<Axle> = runs
        .into_iter()
        .zip(r)
        .enumerate()
        .map(|(a, (run, rough))| {
            // A contact force is never negative: where an impact's reconstruction between
            // samples rings below zero, the extreme is the contact's zero.
            let (max_force, min_force) = band_limited_extremes(&run.force, s0);
            let min_force = min_force.max(0.0);
            let delta: Vec<f64> = (0..steps)
                .map(|n| run.wheel[n] - run.rail[n] + rough[n])
                .collect();
            let (loss_time, first_loss) = time_below_zero(&delta, dt, 0);
            let (loss_time_window, _) = time_below_zero(&delta, dt, s0);
            let band_error = band_errors[a];
            Axle {
                behind: train.behind[a] as f64 * v * dt,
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
        })
        .collect();
    let duration = (steps - 1) as f64 * dt;
    let mut peaks = Vec::new();
    if v > 0.0 {
        for (a, axle) in axles.iter().enumerate() {
            for (i, imp) in setup.impacts.iter().enumerate() {
                let x_start = setup.x0 - axle.behind;
                for (enter, leave) in imp.passes(a + 1, x_start, v, duration, setup.wheel.radius) {
                    let from = (enter.max(0.0) / dt).floor() as usize;
                    let to = ((leave + PEAK_AFTER) / dt).ceil() as usize + 1;
                    let (p1, t_p1, p2, t_p2) = impact_peaks(&axle.force, dt, from, to);
                    if !(p1.is_finite() && p2.is_finite()) {
                        continue; // no sample of the run in the window
                    }
                    peaks.push(Peak {
                        wheel: a + 1,
                        impact: i + 1,
                        kind: imp.kind(),
                        enter,
                        leave,
                        p1,
                        t_p1,
                        p2,
                        t_p2,
                    });
                }
            }
        }
        peaks.sort_by(|p, q| p.enter.total_cmp(&q.enter).then(p.wheel.cmp(&q.wheel)));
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
        bodies: bodies
            .into_iter()
            .map(|b| Body {
                bounce: b.iter().map(|x| x[0]).collect(),
                pitch: b.iter().map(|x| x[1]).collect(),
            })
            .collect(),
        pair_kernels: train.kernels.len(),
        pair_cut: train.cut,
        peaks,
    })
}
