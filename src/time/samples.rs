//! The time axis of a moving load: the speeds accepted and the samples a duration holds.

use crate::error::Error;

/// Highest load speed accepted, m/s. The subgrade model assumes the load is much slower than
/// the waves in the subgrade (paper §2); 200 m/s = 720 km/h is well above service speeds.
pub const V_MAX: f64 = 200.0;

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
