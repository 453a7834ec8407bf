//! The time axis of a moving load: the speeds accepted and the samples a duration holds.

use crate::error::Error;

/// Highest load speed accepted, m/s. The subgrade model assumes the load is much slower than
/// the waves in the subgrade (paper §2); 200 m/s = 720 km/h is well above service speeds.
pub const V_MAX: f64 = 200.0;

/// The two counts of samples a duration holds (every time-domain result uses one of them):
/// [`step_count`] the samples t = 0, dt, 2dt, … up to and including `duration` (a history, a
/// run, a Green's function: their end is a sample), [`samples_within`] those before `span`
/// (a time integral over [0, span), an estimate of a partition's steps).
///
/// The samples t = 0, dt, 2dt, … up to `duration` (an end within round-off of a step is one).
pub(crate) fn step_count(duration: f64, dt: f64) -> usize {
    (duration / dt * (1.0 + 1e-12)).floor() as usize + 1
}

pub(crate) fn check_speed(v: f64) -> Result<(), Error> {
    if !(v.is_finite() && (0.0..=V_MAX).contains(&v)) {
        return Err(Error::input(
            "speed",
            format!("V = {v} m/s must be in [0, {V_MAX}] m/s (the subgrade model assumes loads much slower than its waves)"),
        ));
    }
    Ok(())
}

/// The samples t = 0, dt, … that cover [0, `span`): ⌈span/dt⌉.
pub(crate) fn samples_within(span: f64, dt: f64) -> usize {
    (span / dt).ceil() as usize
}
