//! The Green's matrix of the track (paper §2) as an output: g for the receivers of one bay
//! and the lags of a moving load.

use crate::error::Error;
use crate::params::Params;
use crate::time::path::along_path;
use crate::time::plan::{check_band, check_duration, Plan, Window};
use crate::time::samples::Partition;
use crate::time::samples::{check_speed, samples_within, step_count};

/// The Green's matrix of the track (paper §2): g^w(x_i, x_i − V t_j, t_j) for the receivers
/// x_i = x0 + i·V·dt of one sleeper bay (the partition repeats every bay) and lags t_j = j·dt:
/// the loading point's response to the unit impulses the moving load gave t_j earlier.
/// Band-limited like every sampled g (see [`super::history::History`] for the lag-0 correction it needs in a
/// convolution).
#[derive(Clone, Debug, serde::Serialize)]
pub struct GreensMatrix {
    pub dt: f64,
    /// Receiver positions (one bay), m.
    pub x: Vec<f64>,
    /// `g[i][j]`, m/(N s).
    pub g: Vec<Vec<f64>>,
    pub window: Window,
}

/// Most entries of an exported Green's matrix.
pub const MAX_MATRIX: usize = 4_000_000;

/// The Green's matrix for a load at speed V > 0 starting at x0, lags up to `duration`,
/// resolving `f_band` Hz.
pub fn greens_matrix(
    p: &Params,
    v: f64,
    x0: f64,
    duration: f64,
    f_band: f64,
) -> Result<GreensMatrix, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    check_speed(v)?;
    if v == 0.0 {
        return Err(Error::input("speed", "the Green's matrix needs a moving load (V > 0); for a standing load use the Green's function"));
    }
    check_duration(duration)?;
    check_band(f_band)?;
    crate::grid::check_positions(&[x0], "x0")?;
    let window = Window::for_load(f_band, v, p.d, duration);
    let spectrum = Plan::new(p, window)?.spectrum;
    let dt_max = window.dt_max();
    let est = samples_within(duration, dt_max);
    let part = Partition::new(dt_max, v, p.d, est);
    let steps = step_count(duration, part.dt);
    let receivers = part.per_bay.unwrap_or(steps).min(steps);
    if receivers * steps > MAX_MATRIX {
        return Err(Error::input("duration", format!("the matrix would have {} entries, more than {MAX_MATRIX}; shorten the duration or raise the speed", receivers * steps)));
    }
    let mut g = Vec::with_capacity(receivers);
    let mut x = Vec::with_capacity(receivers);
    for i in 0..receivers {
        let xi = x0 + i as f64 * v * part.dt;
        g.push(
            along_path(&spectrum, &[window], v, xi, part, steps, false)?
                .pop()
                .unwrap_or_default(),
        );
        x.push(xi);
    }
    Ok(GreensMatrix {
        dt: part.dt,
        x,
        g,
        window,
    })
}
