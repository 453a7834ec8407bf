//! The error figure: each wheel's force against the consistent coarser run's, low-passed to
//! the band both resolve.

use super::lowpass::{lowpass_at, lowpass_taps, Taps, LOWPASS_ZEROS};
use super::result::{Peak, PEAK_AFTER, PEAK_TARGET};
use super::roll::kernel_key;
use super::setup::Setup;
use super::step::Run;
use super::summary::impact_peaks;
use super::train::whole_steps;
use super::ErrorRun;
use crate::params::Params;
use crate::time::plan::Resolution;

/// Per wheel, the error figure of the run (wheels `behind` the first, in steps of dt) against
/// the coarser one. Each wheel of the coarser run, at its own whole steps, is where the run's is
/// (B_c − B)/V later: the track under it (sleepers, roughness, joints) follows its place, a
/// flat its time. Compared at both, the closer one is the figure: the discretisation, not the
/// two roundings of its place (which made it up to 40 times too large for a four-axle car on a
/// smooth rail).
pub(super) fn band_errors(
    setup: &Setup,
    runs: &[Run],
    behind: &[usize],
    dt: f64,
    coarse: &ErrorRun,
    settle: f64,
    band: f64,
) -> Vec<f64> {
    let ahead = whole_steps(&setup.axles, setup.speed * coarse.dt);
    let shifts: Vec<f64> = (0..runs.len())
        .map(|a| ahead[a] as f64 * coarse.dt - behind[a] as f64 * dt)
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

/// Per wheel, the band-error rule ([`crate::time::plan::band_error`]) between the run and the
/// coarser one (step dt_c; wheel k compared at the same time and `shifts[k]` s later, where it
/// is at the run's place: the smaller of the two), both low-passed to the band `f_band` they
/// resolve (as the force is compared with a reference: near the sleepers' kinks unfiltered
/// samples of two resolutions differ by what neither resolves), at the coarse samples from
/// `settle` on, relative to the static load. The wheels share the filters' taps.
fn coarse_errors(
    fine: &[&[f64]],
    dt: f64,
    coarse: &[&[f64]],
    (dt_c, shifts): (f64, &[f64]),
    settle: f64,
    f_band: f64,
    load: f64,
) -> Vec<f64> {
    let (nf, nc) = (fine[0].len(), coarse[0].len());
    let half = LOWPASS_ZEROS as f64 / (2.0 * f_band);
    let reach = shifts.iter().fold(0.0f64, |m, s| m.max(s.abs()));
    let t_end = ((nf - 1) as f64 * dt).min((nc - 1) as f64 * dt_c) - reach;
    let w = fine.len();
    let (mut a, mut b, mut c) = (
        vec![Vec::new(); w],
        vec![Vec::new(); w],
        vec![Vec::new(); w],
    );
    let inside = |n: usize| {
        let t = n as f64 * dt_c;
        t >= settle.max(half + reach) && t <= t_end - half
    };
    // On the coarse run's own grid the taps at n·dt_c + s are those at the first sample's,
    // moved by whole samples: computed once, at the same time and per wheel's shift (the
    // run's grid needs them per sample).
    let first = (0..nc).find(|&n| inside(n)).unwrap_or(nc);
    let taps_at = |s: f64| lowpass_taps(nc, dt_c, f_band, first as f64 * dt_c + s);
    let same = taps_at(0.0);
    let placed: Vec<Taps> = shifts.iter().map(|&s| taps_at(s)).collect();
    for n in (first..nc).filter(|&n| inside(n)) {
        let tf = lowpass_taps(nf, dt, f_band, n as f64 * dt_c);
        let by = n - first;
        for k in 0..w {
            a[k].push(tf.apply(fine[k]));
            b[k].push(placed[k].apply_from(coarse[k], by));
            c[k].push(same.apply_from(coarse[k], by));
        }
    }
    (0..w)
        .map(|k| {
            if coarse[k].iter().all(|x| x.is_finite()) {
                let placed = crate::time::plan::band_error(&a[k], &b[k], load);
                placed.min(crate::time::plan::band_error(&a[k], &c[k], load))
            } else {
                f64::INFINITY
            }
        })
        .collect()
}

/// Each impact's error figures: [`crate::time::plan::BAND_BOUND`] × what the peak changes by
/// between the run (forces `fine`, step `dt`) and the error figure's run over the same pass,
/// at least the largest change of the force there, both low-passed to the band `f_band` (the
/// histories' rule, over the pass: a P1 within a few steps of a landing, where the two runs'
/// peaks agreed by chance to 4 N, changed by 57 N around it; P2, the force low-passed further,
/// changes by at most about as much, and alone it came out at 2 N where the FE differed by
/// 6 N at 50 km/h). Both runs meet an impact at
/// the same time: a flat turns with the wheel, and each wheel reads the rail's irregularities
/// at its own place in both (`Roughness::profiles`). A pass the coarser run does not reach
/// keeps an infinite figure.
pub(super) fn peak_errors(
    peaks: &mut [Peak],
    (fine, dt): (&[&[f64]], f64),
    coarse: &ErrorRun,
    f_band: f64,
) {
    let dc = coarse.dt;
    let bound = crate::time::plan::BAND_BOUND;
    for k in peaks.iter_mut() {
        let (x, xc) = (fine[k.wheel - 1], &coarse.forces[k.wheel - 1][..]);
        let from = (k.enter.max(0.0) / dc).floor() as usize;
        let to = (((k.leave + PEAK_AFTER) / dc).ceil() as usize + 1).min(xc.len());
        let (p1, _, p2, _) = impact_peaks(xc, dc, from, to);
        let last = (x.len() - 1) as f64 * dt;
        let change = (from..to)
            .map(|n| n as f64 * dc)
            .filter(|&t| t <= last)
            .map(|t| (lowpass_at(x, dt, f_band, t) - lowpass_at(xc, dc, f_band, t)).abs())
            .fold(0.0f64, f64::max);
        if p1.is_finite() && p2.is_finite() {
            k.p1_error = bound * (k.p1 - p1).abs().max(change);
            k.p2_error = bound * (k.p2 - p2).abs().max(change);
        }
    }
}

/// The band that brings every P1's error figure within [`PEAK_TARGET`] of its dynamic peak
/// P1 − P (the figures fall at least as 1/band: `band` × the largest ratio, up to the next
/// 100 Hz), lowered by tenths until its kernel fits the limits; none where every figure is
/// within (or infinite: a preview), or no higher band fits.
pub(super) fn band_advice(p: &Params, setup: &Setup, band: f64, peaks: &[Peak]) -> Option<f64> {
    let load = setup.wheel.load;
    let ratio = peaks
        .iter()
        .filter(|k| k.p1_error.is_finite() && k.p1 > load)
        .map(|k| k.p1_error / (PEAK_TARGET * (k.p1 - load)))
        .fold(0.0f64, f64::max);
    if ratio <= 1.0 {
        return None;
    }
    let mut want = (band * ratio / 100.0).ceil() * 100.0;
    while want > band {
        let at = Setup {
            band: want,
            ..setup.clone()
        };
        let k = kernel_key(p, &at, 1.0, Resolution::Full);
        if crate::time::kernel::plan_fits(&k.p, k.speed, k.x0, k.memory, k.band, k.steps) {
            return Some(want);
        }
        want = (0.9 * want / 100.0).floor() * 100.0;
    }
    None
}
