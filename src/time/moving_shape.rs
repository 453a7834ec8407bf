//! The track around a moving load, in frames as the load travels (the Shape view's moving
//! load): the rail at `points` positions per bay, every semi-sleeper and every ballast mass,
//! from the same time-domain Green's functions as the support's history
//! ([`crate::time::support_forces::history`], paper eq. 2.6): one history per point of the
//! first bay, read for every bay through the track's period.
//!
//! Periodicity: the rail at n·d + r while the load is at X is the rail at r while the load is
//! at X − n·d. The load starts from rest S bays behind the first receiver it is read for
//! (S·d ≥ V·[`T_SETTLE`]): then a constant load's response depends on where the load is, not
//! on when it started, so the history at r read n·d/V earlier gives the rail at n·d + r now.
//! A harmonic load's response to e^{iΩt}, W = w_cos + i·w_sin (two runs), carries the force's
//! phase as well: W(t − n·d/V) e^{iΩ·n·d/V}, of which the cosine load's is the real part.

use crate::error::Error;
use crate::params::Params;
use crate::time::force::{Force, MAX_FORCE};
use crate::time::plan::{band_error, Resolution};
use crate::time::support_forces::sums::{run, Receiver, Rows, SupportPlan};
use num_complex::Complex64 as C64;

/// The time the switch-on from rest is given to die away before a frame reads a history, s.
pub const T_SETTLE: f64 = 0.1;

/// What to draw: the load P(t) = `static_` + `amplitude`·cos(2π `freq` t) N moving at `speed`
/// m/s; the rail `bays` bays either side of it at `points` positions per bay; frames every
/// 1/`frames` of a bay while the load travels `travel` bays.
#[derive(Clone, Debug, PartialEq)]
pub struct MovingShapeSpec {
    pub speed: f64,
    pub static_: f64,
    pub amplitude: f64,
    pub freq: f64,
    pub bays: usize,
    pub points: usize,
    pub travel: usize,
    pub frames: usize,
}

/// The frames: positions in the track's frame (the sleeper at 0), and per frame the time, the
/// load's position and the displacements (m, down positive).
#[derive(Clone, Debug, serde::Serialize)]
pub struct MovingShape {
    pub speed: f64,
    pub freq: f64,
    pub x: Vec<f64>,
    pub sleeper_x: Vec<f64>,
    /// Per frame: the time since the load started (s) and its position (m).
    pub t: Vec<f64>,
    pub load: Vec<f64>,
    /// Per frame: the rail at `x`, the semi-sleepers and the ballast masses at `sleeper_x`.
    pub w: Vec<Vec<f64>>,
    pub z: Vec<Vec<f64>>,
    pub u: Vec<Vec<f64>>,
    /// The band-limit error figure of the Green's functions (the histories' rule), relative
    /// to the largest rail displacement drawn.
    pub band_error: f64,
}

fn check(s: &MovingShapeSpec) -> Result<(), Error> {
    crate::time::samples::check_speed(s.speed)?;
    if s.speed < 1.0 {
        return Err(Error::input("speed", format!("V = {} m/s: the moving load's frames need V ≥ 1 m/s (a standing load's shape is the Shape view's, f = 0 for a static one)", s.speed)));
    }
    if ![s.static_, s.amplitude]
        .iter()
        .all(|v| v.is_finite() && v.abs() <= MAX_FORCE)
    {
        return Err(Error::param(
            "force",
            format!("the static load and the amplitude must be finite and within ±{MAX_FORCE:e} N"),
        ));
    }
    if !(s.freq.is_finite() && (0.0..=5000.0).contains(&s.freq)) {
        return Err(Error::input(
            "freq",
            format!("F = {} Hz must be in [0, 5000] Hz", s.freq),
        ));
    }
    for (name, v, lo, hi) in [
        ("bays", s.bays, 1, 10),
        ("points", s.points, 2, 24),
        ("travel", s.travel, 1, 4),
        ("frames", s.frames, 1, 200),
    ] {
        if !(lo..=hi).contains(&v) {
            return Err(Error::input(name, format!("{v}: take {lo} to {hi}")));
        }
    }
    Ok(())
}

/// The frames of a load moving along the track (see the module's text for how).
pub fn moving_shape(
    p: &Params,
    s: &MovingShapeSpec,
    res: Resolution,
) -> Result<MovingShape, Error> {
    check(s)?;
    let p = &p.for_time_domain();
    p.validate()?;
    let (nb, tr) = (s.bays as i64, s.travel as i64);
    let settle = (s.speed * T_SETTLE / p.d).ceil().max(1.0) as i64;
    let start = nb + tr + settle; // bays behind x = 0 where the load starts
    let x0 = -(start as f64) * p.d;
    let duration = (start + nb + tr) as f64 * p.d / s.speed;
    let receivers: Vec<Receiver> = (0..s.points)
        .map(|j| match j {
            0 => Receiver::Sleeper,
            _ => Receiver::Rail(j as f64 * p.d / s.points as f64),
        })
        .collect();
    // Every run on the harmonic force's band, so that all share one time grid.
    let force = |static_: f64, amplitude: f64, phase: f64| Force::Harmonic {
        freq: s.freq,
        amplitude,
        static_,
        phase,
    };
    // The constant, cosine and sine loads in one pass (one time grid, shared sums).
    let harmonic = s.freq > 0.0 && s.amplitude != 0.0;
    let mut forces = vec![force(1.0, 0.0, 0.0)];
    if harmonic {
        forces.extend([
            force(0.0, 1.0, 0.0),
            force(0.0, 1.0, -std::f64::consts::FRAC_PI_2),
        ]);
    }
    let (plan, rows) = run(p, s.speed, x0, &forces, duration, res, &receivers)?;
    let column = |f: usize| -> Vec<Rows> { rows.iter().map(|r| r[f].clone()).collect() };
    let (constant, cos, sin) = (
        column(0),
        harmonic.then(|| column(1)),
        harmonic.then(|| column(2)),
    );
    // A constant load at F = 0: the amplitude adds to the static part.
    let p_static = s.static_ + if s.freq == 0.0 { s.amplitude } else { 0.0 };
    let read = Reader {
        plan: &plan,
        start,
        p_static,
        amplitude: s.amplitude,
        om: 2.0 * std::f64::consts::PI * s.freq,
        constant: &constant,
        harmonic: cos.as_deref().zip(sin.as_deref()),
    };
    Ok(read.frames(p.d, s))
}

/// Reads the frames from the receivers' histories (full and narrowed window).
struct Reader<'a> {
    plan: &'a SupportPlan,
    start: i64,
    p_static: f64,
    amplitude: f64,
    om: f64,
    constant: &'a [Rows],
    harmonic: Option<(&'a [Rows], &'a [Rows])>,
}

impl Reader<'_> {
    /// Row `row` of receiver `j` in bay `n` at frame step `k`; `narrow` picks the narrowed
    /// window's histories.
    fn value(&self, j: usize, row: usize, n: i64, k: usize, narrow: bool) -> f64 {
        let per_bay = self.plan.per_bay;
        let m = k + (self.start - n) as usize * per_bay;
        let pick = |rows: &Rows| {
            if narrow {
                rows.1[row][m]
            } else {
                rows.0[row][m]
            }
        };
        let mut v = self.p_static * pick(&self.constant[j]);
        if let Some((cos, sin)) = self.harmonic {
            let lag = (n * per_bay as i64) as f64 * self.plan.dt;
            let w = C64::new(pick(&cos[j]), pick(&sin[j])) * C64::from_polar(1.0, self.om * lag);
            v += self.amplitude * w.re;
        }
        v
    }

    fn frames(&self, d: f64, s: &MovingShapeSpec) -> MovingShape {
        let (nb, tr) = (s.bays as i64, s.travel as i64);
        let per_bay = self.plan.per_bay;
        let step = (per_bay / s.frames).max(1);
        let ks: Vec<usize> = (0..s.travel * per_bay).step_by(step).collect();
        let spots: Vec<(i64, usize)> = (-nb..=nb + tr)
            .flat_map(|n| (0..s.points).map(move |j| (n, j)))
            .filter(|&(n, j)| n < nb + tr || j == 0)
            .collect();
        let x = spots
            .iter()
            .map(|&(n, j)| n as f64 * d + j as f64 * d / s.points as f64)
            .collect();
        let sleepers: Vec<i64> = (-nb..=nb + tr).collect();
        let field = |row: usize, narrow: bool, at: &[(i64, usize)]| -> Vec<Vec<f64>> {
            ks.iter()
                .map(|&k| {
                    at.iter()
                        .map(|&(n, j)| self.value(j, row, n, k, narrow))
                        .collect()
                })
                .collect()
        };
        let at_sleepers: Vec<(i64, usize)> = sleepers.iter().map(|&n| (n, 0)).collect();
        let w = field(0, false, &spots);
        let w2 = field(0, true, &spots);
        let flat = |f: &[Vec<f64>]| f.concat();
        let peak = flat(&w).iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let t0 = self.start as usize * per_bay;
        MovingShape {
            speed: s.speed,
            freq: s.freq,
            x,
            sleeper_x: sleepers.iter().map(|&n| n as f64 * d).collect(),
            t: ks.iter().map(|&k| self.plan.t[t0 + k]).collect(),
            load: ks.iter().map(|&k| self.plan.x[t0 + k]).collect(),
            band_error: band_error(&flat(&w), &flat(&w2), peak),
            z: field(2, false, &at_sleepers),
            u: field(4, false, &at_sleepers),
            w,
        }
    }
}
