//! The time axis of a moving load: the speeds accepted and the samples a duration holds.

use crate::error::Error;
use num_complex::Complex64 as C64;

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

/// Time partition: step dt with the load crossing a bay in exactly `per_bay` steps (or, for
/// very slow loads, never within the window: `per_bay` = None).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Partition {
    pub(crate) dt: f64,
    pub(crate) per_bay: Option<usize>,
}

impl Partition {
    pub(crate) fn new(dt_max: f64, v: f64, d: f64, steps: usize) -> Self {
        if v == 0.0 {
            return Partition {
                dt: dt_max,
                per_bay: None,
            };
        }
        let n = (d / (v * dt_max)).ceil();
        if n > (steps as f64) + 1.0 {
            Partition {
                dt: dt_max,
                per_bay: None,
            }
        } else {
            let n = n.max(1.0);
            Partition {
                dt: d / (v * n),
                per_bay: Some(n as usize),
            }
        }
    }
}

impl Partition {
    /// The partition with its steps per bay raised to the next multiple of `multiple` (a
    /// shorter step), if that is at most [`crate::time::kernel::COMMENSURATE_SLACK`] times
    /// as many; else unchanged.
    pub(crate) fn commensurate(self, multiple: usize, v: f64, d: f64) -> Self {
        match self.per_bay {
            Some(n) if multiple > 1 => {
                let m = n.div_ceil(multiple) * multiple;
                if m as f64 <= crate::time::kernel::COMMENSURATE_SLACK * n as f64 {
                    Partition {
                        dt: d / (v * m as f64),
                        per_bay: Some(m),
                    }
                } else {
                    self
                }
            }
            _ => self,
        }
    }
}

/// dt [Σ_{j=0}^{lags} e^{iνj dt} − ½]: the trapezoid sum (c_0 = ½) of e^{iν t_j} dt over
/// lags 0..=`lags`, in closed form — the kernel of the lag-0 corrections.
pub(crate) fn trapezoid_phasor_sum(nu: f64, dt: f64, lags: f64) -> C64 {
    let z = C64::from_polar(1.0, nu * dt);
    let s = if (z - 1.0).norm() < 1e-9 {
        C64::new(lags + 1.0, 0.0)
    } else {
        (C64::new(1.0, 0.0) - C64::from_polar(1.0, nu * dt * (lags + 1.0)))
            / (C64::new(1.0, 0.0) - z)
    };
    (s - 0.5) * dt
}
