//! Wheel–rail interaction in the time domain on the Green's matrix of the track (paper §1–2:
//! the reason the Green's matrix is built).
//!
//! The rail under the moving contact is the convolution of eq. 2.8 with the moving kernel
//! ([`crate::moving::moving_kernel`]); the wheel ([`crate::wheel`]) is integrated by the
//! trapezoidal rule; at each step the Hertz contact is solved exactly (one scalar monotone
//! equation, [`crate::wheel`]), contact loss included. Everything is written for the deviation
//! f = F − P from the static load, starting from the steady state of the constant load P
//! moving at V (static equilibrium: no start-up transient from switching the load on).
//!
//! Independent of the periodic-track machinery: the frequency-domain linear limit
//! ([`linear_harmonic`], Hill's method over the sleeper-passing harmonics with H_V) and, in the
//! tests, direct time stepping of a finite beam-element track with the same wheel and contact.

use crate::defect_path::DefectPath;
use crate::defects::Defect;
use crate::error::Error;
use crate::green::Resolution;
use crate::impacts::Impact;
use crate::params::Params;
use crate::roughness::Roughness;
use crate::time::kernel::read::{CoarseLags, BLEND, HALF_BAND};
use crate::time::kernel::{
    kernel_and_plan, pair_kernels, Kernel, PairKernel, Steps, STEP_REFINE, WINDOW_WIDEN,
};
use crate::time::moving::receptance::moving_receptance;
use crate::time::samples::step_count;
use crate::vehicle::{Vehicle, VehicleState};
use crate::wheel::{hertz, solve_contact, Wheel, WheelState};
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

/// What to roll: wheel, speed, path, excitation and resolution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// Speed V, m/s (0: a standing wheel).
    pub speed: f64,
    /// Start position from a sleeper, m.
    #[serde(default)]
    pub x0: f64,
    /// Rolling time, s.
    pub duration: f64,
    /// Frequency band resolved, Hz (at least [`MIN_BAND`]).
    #[serde(default = "default_band")]
    pub band: f64,
    /// Memory of the kernel (lags over which the track's Green's function has decayed), s.
    #[serde(default = "default_memory")]
    pub memory: f64,
    /// Start of the analysis window (spectra, harmonics, extremes), s.
    #[serde(default)]
    pub settle: Option<f64>,
    #[serde(default)]
    pub wheel: Wheel,
    #[serde(default = "smooth")]
    pub roughness: Roughness,
    /// Supports with their own parameters along the path (sleeper n at n·d).
    #[serde(default)]
    pub defects: Vec<Defect>,
    /// Further wheels on the same rail, m behind the first (a train's axle spacing), each
    /// the same wheel on the same roughness; coupled to the others through the track (pair
    /// kernels). Rounded to whole time steps of V·dt (at most half a step, reported).
    #[serde(default)]
    pub axles: Vec<f64>,
    /// Wheel flats, dipped joints, steps, gaps and welds ([`crate::impacts`]), on top of the
    /// roughness (rail positions in m from the sleeper the path starts next to, like x0).
    #[serde(default)]
    pub impacts: Vec<Impact>,
    /// The cars above the wheels ([`crate::vehicle`]): their wheels' positions, unsprung
    /// masses and static loads then come from the vehicle (leave `axles` empty; `wheel`
    /// gives the Hertz constant and the radius).
    #[serde(default)]
    pub vehicle: Option<Vehicle>,
}

/// Default memory of the kernel, s: against the node-aligned FE reference 0.12 s was no
/// further off than 0.15 s at a fifth less work, 0.1 s left the rough cases 3.1e-3 and 3.4e-3
/// of the dynamic force off (docs/validation.md); what it leaves out is reported (`tail`).
pub const DEFAULT_MEMORY: f64 = 0.12;

fn default_band() -> f64 {
    2000.0
}
fn default_memory() -> f64 {
    DEFAULT_MEMORY
}
fn smooth() -> Roughness {
    Roughness::Smooth
}

/// Lowest band of the kernel, Hz: the time step must resolve the wheel–rail contact
/// resonance (wheel and rail bouncing on the Hertz spring, several hundred Hz). With a 200 Hz
/// band (Nyquist 720 Hz) the coupled discrete system was measured to go unstable at slow
/// speeds; from 250 Hz it is stable, so a margin of 2× is kept.
pub const MIN_BAND: f64 = 500.0;

/// Longest rolling time, s.
pub const MAX_ROLLING: f64 = 10.0;
/// Most further wheels, and their largest distance behind the first, m.
pub const MAX_AXLES: usize = 31;
pub const MAX_TRAIN: f64 = 1000.0;

impl Setup {
    /// The setup as rolled: with a vehicle, its wheels (positions, unsprung mass, load).
    fn resolved(&self) -> Result<Setup, Error> {
        let mut s = self.clone();
        if let Some(v) = &self.vehicle {
            v.validate()?;
            if !self.axles.is_empty() || !self.wheel.modes.is_empty() {
                return Err(Error::input(
                    "vehicle",
                    "a vehicle sets its own wheels: leave out --axles and --wheel-mode",
                ));
            }
            if self.speed.is_nan() || self.speed <= 0.0 {
                return Err(Error::input(
                    "vehicle",
                    "a vehicle's wheels roll on one path: it needs a speed V > 0",
                ));
            }
            s.wheel.mass = v.unsprung();
            s.wheel.load = v.wheel_load();
            s.axles = v.wheel_positions()[1..].to_vec();
        }
        Ok(s)
    }

    pub fn validate(&self) -> Result<(), Error> {
        self.wheel.validate()?;
        self.roughness.validate()?;
        if !(self.duration.is_finite() && self.duration > 0.0 && self.duration <= MAX_ROLLING) {
            return Err(Error::input(
                "duration",
                format!("T = {} s must be in (0, {MAX_ROLLING}] s", self.duration),
            ));
        }
        // A narrower band was silently raised to this one; say so instead.
        if !(self.band.is_finite() && self.band >= MIN_BAND) {
            return Err(Error::input(
                "band",
                format!(
                    "{} Hz is below {MIN_BAND} Hz, the lowest band that resolves the wheel bouncing on the contact spring",
                    self.band
                ),
            ));
        }
        if !self.axles.is_empty() {
            if self.axles.len() > MAX_AXLES {
                return Err(Error::input(
                    "axles",
                    format!(
                        "{} further wheels are more than {MAX_AXLES}",
                        self.axles.len()
                    ),
                ));
            }
            if let Some(a) = self
                .axles
                .iter()
                .find(|a| !(a.is_finite() && **a > 0.0 && **a <= MAX_TRAIN))
            {
                return Err(Error::input(
                    "axles",
                    format!("{a} m: each further wheel is behind the first, in (0, {MAX_TRAIN}] m"),
                ));
            }
            if self.speed.is_nan() || self.speed <= 0.0 {
                return Err(Error::input(
                    "axles",
                    "several wheels need a speed V > 0 (they roll on one path)",
                ));
            }
        }
        if self.impacts.len() > 100 {
            return Err(Error::input("impact", "at most 100 impacts"));
        }
        for i in &self.impacts {
            i.validate(self.wheel.radius, self.axles.len() + 1)?;
        }
        if let Some(s) = self.settle {
            if !(s.is_finite() && s >= 0.0 && s < self.duration) {
                return Err(Error::input(
                    "settle",
                    format!("{s} s must be in [0, duration)"),
                ));
            }
        }
        Ok(())
    }

    /// Analysis window start: as given, else 0.1 s (the wheel–track resonance's transient
    /// from the initial conditions has decayed) or a fifth of a shorter run.
    pub fn settle_time(&self) -> f64 {
        self.settle.unwrap_or(0.1f64.min(0.2 * self.duration))
    }
}

/// A spectral component at the sleeper-passing frequency n·V/d.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Harmonic {
    pub n: usize,
    /// Hz.
    pub f: f64,
    /// Amplitude (for n = 0 the mean), N.
    pub amplitude: f64,
    /// Phase of cos(2π n V t/d + φ) with t = 0 at the start, rad.
    pub phase: f64,
}

/// One-sided amplitude spectra (Hann window, amplitude-corrected) over the analysis window.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Spectra {
    pub f: Vec<f64>,
    /// Contact force, N.
    pub force: Vec<f64>,
    /// Wheel displacement, m.
    pub wheel: Vec<f64>,
    /// Rail displacement under the wheel, m.
    pub rail: Vec<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Interaction {
    pub dt: f64,
    pub t: Vec<f64>,
    /// Contact position x0 + Vt, m.
    pub x: Vec<f64>,
    /// Contact force F, N (compressive positive).
    pub force: Vec<f64>,
    /// Wheel contact-point displacement, m (down positive, from the unloaded state).
    pub wheel: Vec<f64>,
    /// Rail displacement under the wheel, m.
    pub rail: Vec<f64>,
    /// Roughness under the wheel, m.
    pub roughness: Vec<f64>,
    /// Static Hertz compression (P/C_H)^{2/3}, m.
    pub static_compression: f64,
    /// Linearised contact stiffness 1.5 C_H^{2/3} P^{1/3}, N/m.
    pub contact_stiffness: f64,
    pub settle: f64,
    /// Over t ≥ settle, of the band-limited force (between the samples, not only at them).
    pub max_force: f64,
    pub min_force: f64,
    /// Time without contact (compression δ < 0, its zero crossings interpolated between steps),
    /// s: over the whole run and over t ≥ settle; and when contact was first lost.
    pub loss_time: f64,
    pub loss_time_window: f64,
    pub first_loss: Option<f64>,
    /// Sleeper-passing harmonics of the contact force (V > 0).
    pub harmonics: Vec<Harmonic>,
    pub spectra: Spectra,
    /// Estimated error of F from the band limit, relative to P (4 × the change when the band
    /// is narrowed by 20 %), over t ≥ settle.
    pub band_error: f64,
    /// Kernel truncation: max |G| over the last 10 % of the memory relative to max |G|.
    pub tail: f64,
    /// The further wheels of `Setup::axles`, in that order (the fields above are the first
    /// wheel's; `band_error` is the largest of all).
    pub axles: Vec<Axle>,
    /// Largest shift of a further wheel to whole steps of V·dt, m.
    pub axle_rounding: f64,
    /// Per car (with a vehicle): the body's motion.
    pub bodies: Vec<Body>,
    /// Pair kernels used (distinct distances between wheels, both directions).
    pub pair_kernels: usize,
    /// Largest pair kernel left out as negligible, relative to the wheel's own kernel.
    pub pair_cut: f64,
    /// Every wheel's passes over every impact, by time.
    pub peaks: Vec<Peak>,
}

/// Low-pass of the P2 force, Hz: the dipped joint's P2 (the unsprung mass bouncing on the
/// track's stiffness, 30–100 Hz) passes, the P1 (the wheel and the rail's mass on the Hertz
/// spring, 500–1000 Hz) does not.
pub const P2_CUTOFF: f64 = 200.0;
/// Time after a wheel has left an irregularity over which its peaks are sought, s (longer
/// than a quarter of the P2 period, where the P2 peak comes).
pub const PEAK_AFTER: f64 = 0.02;

/// The largest forces at an impact, for every kind (a dipped joint's P1 and P2): over the
/// pass and the [`PEAK_AFTER`] s after it (within the run).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// Wheel (1 = the first) and impact (1 = the first of `Setup::impacts`).
    pub wheel: usize,
    pub impact: usize,
    pub kind: &'static str,
    /// When the wheel entered and left the irregularity, s.
    pub enter: f64,
    pub leave: f64,
    /// P1: the largest force (band-limited, between the samples too), N, and when (to a step).
    pub p1: f64,
    pub t_p1: f64,
    /// P2: the largest force low-passed at [`P2_CUTOFF`], N, and when.
    pub p2: f64,
    pub t_p2: f64,
}

/// P1 and P2 of a force history x (step dt) over the samples from..to.
fn impact_peaks(x: &[f64], dt: f64, from: usize, to: usize) -> (f64, f64, f64, f64) {
    let to = to.min(x.len());
    if from >= to {
        return (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    }
    let (p1, _) = band_limited_extremes(&x[..to], from);
    let i1 = (from..to).fold(from, |b, k| if x[k] > x[b] { k } else { b });
    let (mut p2, mut i2) = (f64::NEG_INFINITY, from);
    for k in from..to {
        let v = lowpass_at(x, dt, P2_CUTOFF, k as f64 * dt);
        if v > p2 {
            (p2, i2) = (v, k);
        }
    }
    (p1, i1 as f64 * dt, p2, i2 as f64 * dt)
}

/// A car body's motion: bounce (m, down positive) and pitch (rad, lowering its rear).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Body {
    pub bounce: Vec<f64>,
    pub pitch: Vec<f64>,
}

/// One further wheel of a train: its histories and summary, as the first wheel's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axle {
    /// Distance behind the first wheel as rolled (whole steps of V·dt), m.
    pub behind: f64,
    pub force: Vec<f64>,
    pub wheel: Vec<f64>,
    pub rail: Vec<f64>,
    pub roughness: Vec<f64>,
    pub max_force: f64,
    pub min_force: f64,
    pub loss_time: f64,
    pub loss_time_window: f64,
    pub first_loss: Option<f64>,
    pub band_error: f64,
}

/// The time series of one run with one kernel window.
#[derive(Clone)]
struct Run {
    force: Vec<f64>,
    wheel: Vec<f64>,
    rail: Vec<f64>,
}

/// The wheels of one run: how many steps of V·dt each one is behind the first, and the pair
/// kernels between them (`pair[a][b]`: wheel b's force at wheel a; none on the diagonal and
/// for pairs too far apart to feel each other, see [`Train::new`]).
#[derive(Clone)]
struct Train {
    behind: Vec<usize>,
    kernels: Vec<PairKernel>,
    pair: Vec<Vec<Option<usize>>>,
    /// Largest rounding of a wheel's position to whole steps, m.
    rounding: f64,
    /// Largest pair kernel left out, relative to the contact's own kernel.
    cut: f64,
}

/// The wheels' places behind the first (0 for it) in whole steps of `ds`, m: the axles'
/// distances rounded, at least one step.
fn whole_steps(axles: &[f64], ds: f64) -> Vec<usize> {
    std::iter::once(0)
        .chain(axles.iter().map(|&a| (a / ds).round().max(1.0) as usize))
        .collect()
}

/// Pair kernels below this fraction of the contact's own kernel (over the memory) are left
/// out, with all pairs further apart (the coupling falls with distance).
pub const PAIR_CUT: f64 = 1e-4;

/// Pair kernels built in one pass over the spectral lines (a four-axle car has 8 distances).
const PAIR_BATCH: usize = 8;

impl Train {
    fn new(
        p: &Params,
        speed: f64,
        axles: &[f64],
        k: &Kernel,
        plan: &crate::green::Plan,
    ) -> Result<Self, Error> {
        let ds = speed * k.dt;
        let behind = whole_steps(axles, ds);
        let rounding = behind[1..]
            .iter()
            .zip(axles)
            .fold(0.0f64, |m, (&s, &a)| m.max((s as f64 * ds - a).abs()));
        let w = behind.len();
        let mut offsets: Vec<i64> = Vec::new();
        for a in 0..w {
            for b in 0..w {
                let d = behind[b] as i64 - behind[a] as i64;
                if a != b && !offsets.contains(&d) {
                    offsets.push(d);
                }
            }
        }
        // Nearest first: once a distance's kernel is negligible, the farther ones are too.
        offsets.sort_by_key(|d| (d.abs(), *d));
        let (mut kernels, mut index, mut cut) = (Vec::new(), Vec::new(), 0.0f64);
        let mut far: Option<i64> = None;
        // In batches of the nearest (one pass over the lines each, see `pair_kernels`).
        for batch in offsets.chunks(PAIR_BATCH) {
            let needed = |far: Option<i64>, d: i64| far.is_none_or(|f| d.abs() <= f);
            let mut built = if batch.iter().any(|&d| needed(far, d)) {
                pair_kernels(p, k, plan, batch)?.into_iter()
            } else {
                Vec::new().into_iter()
            };
            for &d in batch {
                let pk = built.next();
                let Some(pk) = pk.filter(|_| needed(far, d)) else {
                    index.push((d, None));
                    continue;
                };
                if pk.peak < PAIR_CUT {
                    cut = cut.max(pk.peak);
                    far = Some(d.abs());
                    index.push((d, None));
                } else {
                    index.push((d, Some(kernels.len())));
                    kernels.push(pk);
                }
            }
        }
        let pair = (0..w)
            .map(|a| {
                (0..w)
                    .map(|b| {
                        let d = behind[b] as i64 - behind[a] as i64;
                        if a == b {
                            None
                        } else {
                            index.iter().find(|(x, _)| *x == d).and_then(|(_, i)| *i)
                        }
                    })
                    .collect()
            })
            .collect();
        Ok(Train {
            behind,
            kernels,
            pair,
            rounding,
            cut,
        })
    }
}

/// Rolls the wheels of `train` (one for a single wheel) over their roughness `r[a]` (one
/// sample per step).
fn run(
    k: &Kernel,
    setup: &Setup,
    train: &Train,
    r: &[Vec<f64>],
    steps: usize,
    mut defects: Option<DefectPath>,
) -> (Vec<Run>, Vec<Vec<[f64; 2]>>) {
    let wh = &setup.wheel;
    let p = wh.load;
    let n_rec = k.x.len() as i64;
    let dt = k.dt;
    let (alpha, comp) = (&k.alpha[0], &k.compliance[0]);
    let lags = k.lags;
    // The far lags a block of bays ahead (see `Blocks`), from `Lags::k1` on every second one
    // (see `Lags`).
    let blocks = Blocks::new(lags, n_rec as usize);
    let plan = Lags::new(k);
    let rev = plan.rows(&k.g[0], dt, Some(&k.shear[0]));
    let pair_rev: Vec<Rows> = train
        .kernels
        .iter()
        .map(|pk| plan.rows(&pk.g, dt, None))
        .collect();
    // Lag 0 of a pair and its static correction act on the source's previous force: a wave
    // needs longer than a step to cross the distance between two wheels.
    let pair_now: Vec<Vec<f64>> = train
        .kernels
        .iter()
        .map(|pk| {
            pk.g.iter()
                .zip(&pk.c)
                .map(|(row, c)| 0.5 * row[0] * dt + c)
                .collect()
        })
        .collect();
    let w = train.behind.len();
    let rough = |a: usize, n: usize| r[a][n];
    let mut hist = vec![vec![0.0; lags + steps]; w];
    // The filtered history's even and odd entries apart (`phases[a][p][j]`: entry 2j + p of
    // `hist[a]` filtered, see `Lags`): the coarse lags' windows are contiguous in one of them.
    let mut phases = vec![
        [
            vec![0.0; (lags + steps).div_ceil(2)],
            vec![0.0; (lags + steps) / 2]
        ];
        w
    ];
    // The head rows' entries before `split` are far (lags from Q·N on), the rest near.
    let split = if blocks.q > 0 {
        plan.head + 1 - blocks.len
    } else {
        0
    };
    // The head rows start `skip` lags short of the memory.
    let skip = lags - plan.head;
    let tail = plan.tail();
    let mut far = vec![vec![0.0; blocks.len]; w];
    let at = |a: usize, n: usize| {
        (k.first as i64 + n as i64 - train.behind[a] as i64).rem_euclid(n_rec) as usize
    };
    // Steady deflection under wheel a from all the wheels' static loads moving at V.
    let track_static = |a: usize, n: usize| {
        let i = at(a, n);
        let mut c = comp[i];
        for kb in train.pair[a].iter().flatten() {
            c += train.kernels[*kb].compliance[i];
        }
        p * c
    };
    // The defects' part of the steady state at the start under each wheel (F = P so far).
    let d0: Vec<f64> = match defects.as_mut().map(|d| d.predict(0, &vec![p; w])) {
        Some(d) => (0..w).map(|a| d.known[a] + d.inst[a] * p).collect(),
        None => vec![0.0; w],
    };
    let mut out = Vec::with_capacity(w);
    let mut v0 = Vec::with_capacity(w);
    let mut z_static = Vec::with_capacity(w);
    for (a, &d0) in d0.iter().enumerate() {
        let zs = wh.static_compression() + track_static(a, 0) + d0 - rough(a, 0);
        // Start at rest relative to the contact: the wheel follows the steady rail and roughness.
        v0.push(if steps > 1 {
            ((track_static(a, 1) - rough(a, 1)) - (track_static(a, 0) - rough(a, 0))) / dt
        } else {
            0.0
        });
        z_static.push(zs);
        let mut run = Run {
            force: Vec::with_capacity(steps),
            wheel: Vec::with_capacity(steps),
            rail: Vec::with_capacity(steps),
        };
        run.force.push(p);
        run.wheel.push(zs);
        run.rail.push(track_static(a, 0) + d0);
        out.push(run);
    }
    // The wheels' own dynamics: lone wheels (mass and modes each), or the cars above them.
    let mut carriage = match &setup.vehicle {
        None => Carriage::Wheels(v0.iter().map(|v| WheelState::new(wh, dt, *v)).collect()),
        Some(v) => Carriage::Cars(VehicleState::new(v, dt, &v0)),
    };
    let mut bodies: Vec<Vec<[f64; 2]>> = match &carriage {
        Carriage::Cars(c) => (0..w / 4).map(|car| vec![c.body(car).into()]).collect(),
        Carriage::Wheels(_) => Vec::new(),
    };
    if let Some(d) = defects.as_mut() {
        d.push(0, &vec![p; w], &vec![p; w]);
    }
    for n in 1..steps {
        let t = (n - 1) % blocks.len;
        if t == 0 && blocks.q > 0 {
            // Each receiver's row once for the block's bays: its own and its pairs' far lags.
            for (a, far) in far.iter_mut().enumerate() {
                far.fill(0.0);
                for r in 0..n_rec as usize {
                    let i = at(a, n + r);
                    let starts = blocks.starts(n + r);
                    let mut add = |row: &Rows, b: usize| {
                        let head = blocks
                            .dots(&row.head[i][..split], starts.map(|m| &hist[b][m + skip..]));
                        let (coarse, tail) = match plan.coarse() {
                            0 => ([0.0; 4], [0.0; 4]),
                            _ => (
                                blocks.dots(
                                    &row.coarse[i],
                                    starts.map(|m| plan.window(&phases[b], m)),
                                ),
                                blocks.dots(&row.tail[i], starts.map(|m| &hist[b][m..])),
                            ),
                        };
                        for q in 0..4 {
                            far[r + q * n_rec as usize] += head[q] + (coarse[q] + tail[q]);
                        }
                    };
                    add(&rev, a);
                    for (b, kb) in train.pair[a].iter().enumerate() {
                        if let Some(kb) = kb {
                            add(&pair_rev[*kb], b);
                        }
                    }
                }
            }
        }
        // A row's lags summed at this step: the near ones (all without blocks, then with the
        // coarse ones and the tail too).
        let near = |row: &Rows, i: usize, b: usize| -> f64 {
            let head = dot(&row.head[i][split..], &hist[b][n + skip + split..n + lags]);
            if blocks.q > 0 || plan.coarse() == 0 {
                head
            } else {
                head + (dot(&row.coarse[i], plan.window(&phases[b], n))
                    + dot(&row.tail[i], &hist[b][n..n + tail]))
            }
        };
        // The other wheels' part, from their past forces (before any wheel's step n).
        let cross: Vec<f64> = (0..w)
            .map(|a| {
                let i = at(a, n);
                let mut sum = 0.0;
                for (b, kb) in train.pair[a].iter().enumerate() {
                    if let Some(kb) = kb {
                        sum +=
                            near(&pair_rev[*kb], i, b) + pair_now[*kb][i] * hist[b][lags + n - 1];
                    }
                }
                sum
            })
            .collect();
        // The rail under each wheel before its force of this step (known part).
        let mut w_star = Vec::with_capacity(w);
        // Per wheel: the rail's instantaneous compliance α_i and the defects' part.
        let mut parts = Vec::with_capacity(w);
        let pred = defects.as_mut().map(|d| {
            let prev: Vec<f64> = (0..w).map(|b| p + hist[b][lags + n - 1]).collect();
            d.predict(n, &prev)
        });
        for a in 0..w {
            let i = at(a, n);
            // Past deviations f_{n−L} … f_{n−1} sit at hist[n .. n + L); the far lags' part
            // (own and pairs) from the block's start.
            let conv = far[a][t] + near(&rev, i, a);
            // Defects: displacement from the past total forces, the instantaneous compliance;
            // the other wheels' forces of this step act through it with their previous ones
            // (as the pair kernels' lag 0; a wave needs longer than a step between wheels, and
            // dropping these terms moved two wheels 2.4 m apart by 1.2e-5 of their force).
            let (dk, da) = pred
                .as_ref()
                .map_or((0.0, 0.0), |d| (d.known[a], d.inst[a]));
            w_star.push(track_static(a, n) + conv + dk + da * p + cross[a]);
            parts.push((alpha[i], da));
        }
        let contact = |a: usize, z: f64, cw: f64| -> f64 {
            let delta_star = z_static[a] + z - w_star[a] + rough(a, n);
            let c = cw + parts[a].0 + parts[a].1;
            hertz(wh.c_h, solve_contact(delta_star, c, wh.c_h, p))
        };
        let forces: Vec<f64> = match &mut carriage {
            Carriage::Wheels(wheels) => (0..w)
                .map(|a| {
                    let (z_star, cw) = wheels[a].predict();
                    let force = contact(a, z_star, cw);
                    wheels[a].advance(force - p);
                    force
                })
                .collect(),
            Carriage::Cars(cars) => {
                // A car's wheels (coupled cars: the train's) pull on each other within a step
                // through the suspension (c_ab, tiny but kept): Gauss–Seidel sweeps until no
                // force moves by 1e-12 P.
                let pred: Vec<(f64, Vec<f64>)> = (0..w).map(|a| cars.predict(a)).collect();
                let group = cars.group_size();
                let mut f: Vec<f64> = (0..w).map(|a| hist[a][lags + n - 1]).collect();
                for _ in 0..20 {
                    let mut change = 0.0f64;
                    for a in 0..w {
                        let (z0, c) = &pred[a];
                        let first = group * (a / group);
                        let others: f64 = (0..group)
                            .filter(|b| first + b != a)
                            .map(|b| c[b] * f[first + b])
                            .sum();
                        let new = contact(a, z0 - others, c[a % group]) - p;
                        change = change.max((new - f[a]).abs());
                        f[a] = new;
                    }
                    if change <= 1e-12 * p {
                        break;
                    }
                }
                cars.advance(&f);
                for (car, b) in bodies.iter_mut().enumerate() {
                    b.push(cars.body(car).into());
                }
                f.iter().map(|x| x + p).collect()
            }
        };
        if let Some(d) = defects.as_mut() {
            // The forces leaving the defects' window: f_{n−L} at hist[n] (0 before t = 0).
            let old: Vec<f64> = (0..w).map(|a| p + hist[a][n]).collect();
            d.push(n, &forces, &old);
        }
        for a in 0..w {
            let force = forces[a];
            let f = force - p;
            hist[a][lags + n] = f;
            if plan.coarse() > 0 {
                // The filtered history as far as it is known (zero before, where the
                // history is; lags > 4 BLEND > 2 HALF_BAND).
                let j = lags + n - HALF_BAND;
                phases[a][j % 2][j / 2] = plan.smooth(&hist[a], j);
            }
            out[a].force.push(force);
            out[a].wheel.push(z_static[a] + carriage.displacement(a));
            out[a].rail.push(w_star[a] + (parts[a].0 + parts[a].1) * f);
        }
    }
    (out, bodies)
}

/// The wheels' own dynamics in [`run`].
enum Carriage {
    Wheels(Vec<WheelState>),
    Cars(VehicleState),
}

impl Carriage {
    fn displacement(&self, a: usize) -> f64 {
        match self {
            Carriage::Wheels(w) => w[a].displacement(),
            Carriage::Cars(c) => c.displacement(a),
        }
    }
}

/// The lags of the convolutions as the stepping sums them: every lag 1 … `head` and the last
/// [`BLEND`] (`L − BLEND < j ≤ L`), and where there are coarse lags between them every second
/// one, k1 + 2m (m < [`Lags::coarse`]), with twice the weight, against the force history low-passed by a
/// half-band filter ([`Lags::smooth`]). Beyond the widened window's lags
/// ([`crate::moving::wide_cycles`]) the kernel rows carry only the base band (up to its
/// f_stop), which the steps (1/(2 f_stop r), r = [`STEP_REFINE`]) sample r times finer than
/// it needs. Twice the even terms minus all of them is the alternating sum Σ (−1)^k h_k of
/// h = weight × force: their product's content at the step's Nyquist frequency 1/(2dt), the
/// force's content within f_stop of it times the rows' (mostly their static part). The
/// coach's forces have a few newtons there (the stepping's own), which moved them by 1 N
/// unfiltered; the filter passes the base band (within 2.4e-5 up to f_stop, r = 3) and stops
/// that part (to 2.4e-5, exactly 0 at the Nyquist frequency). The coarse part fades in over
/// [`BLEND`] lags after k1 and out over the last [`BLEND`] (raised cosines) as the fine part
/// fades out and in: no edge for the coarse rule, whose end error (the memory's cut met by an
/// impact's steep force) moved forces by 24 N with the coarse part running to the cut.
struct Lags {
    /// Which lags are read ([`Kernel::read`]: the memory L, k1, the coarse lags).
    read: CoarseLags,
    /// The fine lags 1 … head (L without coarse lags; then no tail either).
    head: usize,
    /// The half-band filter's taps at offsets ±1, ±3, … ±[`HALF_BAND`] (½ at 0, 0 at the
    /// other even offsets).
    taps: Vec<f64>,
}

impl Lags {
    /// The lags kernel `k` is read at ([`Kernel::read`], the first lags summed every step
    /// up to the block's near ones, [`Blocks`], and the filter's reach: see
    /// [`CoarseLags::new`]).
    fn new(k: &Kernel) -> Self {
        Self::of(k.read)
    }

    /// Every lag up to k1, every second one after (none where the memory is too short).
    #[cfg(test)]
    fn with(lags: usize, k1: usize) -> Self {
        Self::of(CoarseLags::with(lags, k1))
    }

    fn of(read: CoarseLags) -> Self {
        if read.count() == 0 {
            return Lags {
                read,
                head: read.lags,
                taps: Vec::new(),
            };
        }
        // Windowed sinc sin(πk/2)/(πk), the odd taps scaled to sum to ½: gain 1 at 0 and 0 at
        // the Nyquist frequency exactly.
        let i0 = |x: f64| {
            let (mut sum, mut term) = (1.0, 1.0);
            for j in 1..50 {
                term *= (x / (2.0 * j as f64)).powi(2);
                sum += term;
            }
            sum
        };
        let beta = 9.0;
        let mut taps: Vec<f64> = (1..=HALF_BAND)
            .step_by(2)
            .map(|j| {
                let r = j as f64 / HALF_BAND as f64;
                let window = i0(beta * (1.0 - r * r).sqrt()) / i0(beta);
                (PI * j as f64 / 2.0).sin() / (PI * j as f64) * window
            })
            .collect();
        let sum: f64 = taps.iter().sum();
        taps.iter_mut().for_each(|t| *t *= 0.25 / sum);
        Lags {
            read,
            head: read.k1 + BLEND - 1,
            taps,
        }
    }

    /// The number of coarse lags (0: none).
    fn coarse(&self) -> usize {
        self.read.count()
    }

    /// The filtered history at entry j of `h` (needs j ± [`HALF_BAND`]).
    fn smooth(&self, h: &[f64], j: usize) -> f64 {
        let mut sum = 0.5 * h[j];
        for (t, k) in self.taps.iter().zip((1..).step_by(2)) {
            sum += t * (h[j - k] + h[j + k]);
        }
        sum
    }

    /// The fine lags at the end, L − tail < j ≤ L (none without coarse lags).
    fn tail(&self) -> usize {
        if self.coarse() > 0 {
            BLEND
        } else {
            0
        }
    }

    /// Per receiver its weights w_j = G_ij dt + s_j (`shear`: s_j of a contact's own kernel,
    /// [`Kernel::shear`]) as reversed rows (for dot products with the history in time order):
    /// the head's lags `head` … 1, the coarse ones farthest first, the tail's L … L − tail + 1.
    fn rows(&self, g: &[Vec<f64>], dt: f64, shear: Option<&[f64]>) -> Rows {
        let wt = |row: &[f64], j: usize| row[j] * dt + shear.map_or(0.0, |s| s[j]);
        // The coarse part's share per lag, once for all rows.
        let share: Vec<f64> = (0..=self.read.lags).map(|j| self.read.share(j)).collect();
        let fine = |row: &[f64], j: usize| wt(row, j) * (1.0 - share[j]);
        let per_row = |f: &dyn Fn(&[f64]) -> Vec<f64>| g.iter().map(|row| f(row)).collect();
        Rows {
            head: per_row(&|row| (1..=self.head).rev().map(|j| fine(row, j)).collect()),
            coarse: per_row(&|row| {
                (0..self.coarse())
                    .rev()
                    .map(|m| {
                        let j = self.read.k1 + 2 * m;
                        2.0 * wt(row, j) * share[j]
                    })
                    .collect()
            }),
            tail: per_row(&|row| {
                (self.read.lags + 1 - self.tail()..=self.read.lags)
                    .rev()
                    .map(|j| fine(row, j))
                    .collect()
            }),
        }
    }

    /// The filtered history a coarse row meets at step s (`phases`: its even and odd entries,
    /// see [`run`]): entries L + s − k1 − 2(coarse − 1) … L + s − k1 in steps of 2.
    fn window<'a>(&self, phases: &'a [Vec<f64>; 2], s: usize) -> &'a [f64] {
        let b = self.read.lags + s - self.read.k1 - 2 * (self.coarse() - 1);
        &phases[b % 2][b / 2..b / 2 + self.coarse()]
    }
}

/// A kernel's convolution weights per receiver as [`Lags::rows`] lays them out.
struct Rows {
    head: Vec<Vec<f64>>,
    coarse: Vec<Vec<f64>>,
    tail: Vec<Vec<f64>>,
}

/// The convolutions' far lags a block of Q bays at a time. Receiver i's row is used once per
/// bay (every N steps), so the lags from B = Q·N on, whose forces are all known at the
/// block's start, are summed there for the block's Q bays at once: each row is read once per
/// block instead of once per bay. The coach's rows (own and pair kernels, 37 MB) no longer
/// fit in the cache, and per step the dot products were limited by reading them.
struct Blocks {
    /// Bays per block Q (0: no blocking, every lag near).
    q: usize,
    /// Steps per bay N.
    n: usize,
    /// Steps per block Q·N (1 without blocking).
    len: usize,
}

impl Blocks {
    /// Q = 4 bays where they leave at least 3/4 of the lags far, else no blocking (slow
    /// wheels, short memories).
    fn new(lags: usize, n: usize) -> Self {
        match crate::time::kernel::read::block_bays(lags, n) {
            0 => Blocks { q: 0, n, len: 1 },
            q => Blocks { q, n, len: q * n },
        }
    }

    /// The history windows of the steps m, m + N, m + 2N, m + 3N (one receiver).
    fn starts(&self, m: usize) -> [usize; 4] {
        std::array::from_fn(|k| m + k * self.n)
    }

    /// Σ row_j h_j for four histories h (one pass over the row; each at least as long).
    fn dots(&self, row: &[f64], hs: [&[f64]; 4]) -> [f64; 4] {
        debug_assert_eq!(self.q, 4);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked just above).
            return unsafe { dots_avx2(row, hs) };
        }
        #[cfg(target_arch = "wasm32")]
        // SAFETY: the module is built with simd128 (.cargo/config.toml).
        return unsafe { wasm_simd::dots(row, hs) };
        #[cfg(not(target_arch = "wasm32"))]
        dots_body(row, hs)
    }
}

/// [`Blocks::dots`] in AVX2: the same operations in the same order as [`dots_body`] (a
/// window's four lanes in one register, no fused multiply–add), so the same sums. (The
/// compiler kept `dots_body`'s sixteen sums in scalars on the stack.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dots_avx2(row: &[f64], hs: [&[f64]; 4]) -> [f64; 4] {
    use std::arch::x86_64::*;
    let len = row.len();
    let hs: [&[f64]; 4] = hs.map(|h| &h[..len]);
    let chunks = len / 4;
    let mut acc = [_mm256_setzero_pd(); 4];
    for c in 0..chunks {
        // SAFETY: 4c + 4 ≤ len, the length of the row and of every window.
        let x = _mm256_loadu_pd(row.as_ptr().add(4 * c));
        for (a, h) in acc.iter_mut().zip(&hs) {
            let y = _mm256_loadu_pd(h.as_ptr().add(4 * c));
            *a = _mm256_add_pd(*a, _mm256_mul_pd(x, y));
        }
    }
    std::array::from_fn(|k| {
        let mut l = [0.0; 4];
        // SAFETY: l has four lanes.
        _mm256_storeu_pd(l.as_mut_ptr(), acc[k]);
        let tail: f64 = (4 * chunks..len).map(|j| row[j] * hs[k][j]).sum();
        (l[0] + l[1]) + (l[2] + l[3]) + tail
    })
}

// The reference the vector versions keep to (wasm uses its own, see `wasm_simd`).
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
#[inline(always)]
fn dots_body(row: &[f64], hs: [&[f64]; 4]) -> [f64; 4] {
    let len = row.len();
    let hs: [&[f64]; 4] = hs.map(|h| &h[..len]);
    let mut acc = [[0.0; 4]; 4];
    let chunks = len / 4;
    for c in 0..chunks {
        let x = &row[4 * c..4 * c + 4];
        for (k, hk) in hs.iter().enumerate() {
            let y = &hk[4 * c..4 * c + 4];
            for l in 0..4 {
                acc[k][l] += x[l] * y[l];
            }
        }
    }
    std::array::from_fn(|k| {
        let tail: f64 = (4 * chunks..len).map(|j| row[j] * hs[k][j]).sum();
        (acc[k][0] + acc[k][1]) + (acc[k][2] + acc[k][3]) + tail
    })
}

/// Σ a_i b_i with sixteen running sums in a fixed order ([`dot_body`]; in AVX2 natively where
/// the processor has it, in simd128 in wasm: the same sums, so native and wasm agree to
/// round-off).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2 (checked just above).
        return unsafe { dot_avx2(a, b) };
    }
    #[cfg(target_arch = "wasm32")]
    // SAFETY: the module is built with simd128 (.cargo/config.toml).
    return unsafe { wasm_simd::dot(a, b) };
    #[cfg(not(target_arch = "wasm32"))]
    dot_body(a, b)
}

/// [`dot`] and [`Blocks::dots`] in wasm's simd128: the same operations in the same order as
/// [`dot_body`] and [`dots_body`] (four lanes in two registers, no fused multiply–add), so
/// the same sums as natively.
#[cfg(target_arch = "wasm32")]
mod wasm_simd {
    use core::arch::wasm32::*;

    /// Lanes 0–3 of two registers.
    #[inline(always)]
    fn lanes(v: [v128; 2]) -> [f64; 4] {
        [
            f64x2_extract_lane::<0>(v[0]),
            f64x2_extract_lane::<1>(v[0]),
            f64x2_extract_lane::<0>(v[1]),
            f64x2_extract_lane::<1>(v[1]),
        ]
    }

    /// Four consecutive values from `p` as two registers (p + 4 in bounds).
    #[inline(always)]
    unsafe fn load4(p: *const f64) -> [v128; 2] {
        [
            v128_load(p as *const v128),
            v128_load(p.add(2) as *const v128),
        ]
    }

    #[inline(always)]
    fn add_mul(acc: &mut [v128; 2], x: [v128; 2], y: [v128; 2]) {
        acc[0] = f64x2_add(acc[0], f64x2_mul(x[0], y[0]));
        acc[1] = f64x2_add(acc[1], f64x2_mul(x[1], y[1]));
    }

    pub(super) unsafe fn dots(row: &[f64], hs: [&[f64]; 4]) -> [f64; 4] {
        let len = row.len();
        let hs: [&[f64]; 4] = hs.map(|h| &h[..len]);
        let chunks = len / 4;
        let mut acc = [[f64x2_splat(0.0); 2]; 4];
        for c in 0..chunks {
            // 4c + 4 ≤ len, the length of the row and of every window.
            let x = load4(row.as_ptr().add(4 * c));
            for (a, h) in acc.iter_mut().zip(&hs) {
                add_mul(a, x, load4(h.as_ptr().add(4 * c)));
            }
        }
        std::array::from_fn(|k| {
            let l = lanes(acc[k]);
            let tail: f64 = (4 * chunks..len).map(|j| row[j] * hs[k][j]).sum();
            (l[0] + l[1]) + (l[2] + l[3]) + tail
        })
    }

    pub(super) unsafe fn dot(a: &[f64], b: &[f64]) -> f64 {
        let len = a.len().min(b.len());
        let (a, b) = (&a[..len], &b[..len]);
        let chunks = len / 16;
        let mut acc = [[f64x2_splat(0.0); 2]; 4];
        for i in 0..chunks {
            for (c, s) in acc.iter_mut().enumerate() {
                // 16i + 4c + 4 ≤ len.
                let at = 16 * i + 4 * c;
                add_mul(s, load4(a.as_ptr().add(at)), load4(b.as_ptr().add(at)));
            }
        }
        let tail: f64 = a[16 * chunks..]
            .iter()
            .zip(&b[16 * chunks..])
            .map(|(x, y)| x * y)
            .sum();
        let l: [[f64; 4]; 4] = acc.map(lanes);
        let lanes: [f64; 4] = std::array::from_fn(|k| (l[0][k] + l[1][k]) + (l[2][k] + l[3][k]));
        (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
    }
}

/// [`dot`] in AVX2: the same operations in the same order as [`dot_body`] (its four sums of
/// four lanes in four registers), so the same sum.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dot_avx2(a: &[f64], b: &[f64]) -> f64 {
    use std::arch::x86_64::*;
    let len = a.len().min(b.len());
    let (a, b) = (&a[..len], &b[..len]);
    let chunks = len / 16;
    let mut acc = [_mm256_setzero_pd(); 4];
    for i in 0..chunks {
        for (c, s) in acc.iter_mut().enumerate() {
            // SAFETY: 16i + 4c + 4 ≤ 16 chunks ≤ len.
            let x = _mm256_loadu_pd(a.as_ptr().add(16 * i + 4 * c));
            let y = _mm256_loadu_pd(b.as_ptr().add(16 * i + 4 * c));
            *s = _mm256_add_pd(*s, _mm256_mul_pd(x, y));
        }
    }
    let tail: f64 = a[16 * chunks..]
        .iter()
        .zip(&b[16 * chunks..])
        .map(|(x, y)| x * y)
        .sum();
    let v = _mm256_add_pd(_mm256_add_pd(acc[0], acc[1]), _mm256_add_pd(acc[2], acc[3]));
    let mut l = [0.0; 4];
    // SAFETY: l has four lanes.
    _mm256_storeu_pd(l.as_mut_ptr(), v);
    (l[0] + l[1]) + (l[2] + l[3]) + tail
}

#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
#[inline(always)]
fn dot_body(a: &[f64], b: &[f64]) -> f64 {
    // Four independent sums of four lanes: the additions' latency is hidden.
    let mut acc = [[0.0; 4]; 4];
    let (ca, cb) = (a.chunks_exact(16), b.chunks_exact(16));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for (c, acc) in acc.iter_mut().enumerate() {
            for k in 0..4 {
                acc[k] += x[4 * c + k] * y[4 * c + k];
            }
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    let lanes: [f64; 4] =
        std::array::from_fn(|k| (acc[0][k] + acc[1][k]) + (acc[2][k] + acc[3][k]));
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

/// Rolls the wheel over the track of `p` (periodic supports) as `setup` says.
pub fn interaction(p: &Params, setup: &Setup) -> Result<Interaction, Error> {
    interaction_as(p, setup, Resolution::Full)
}

/// As [`interaction`] at a given [`Resolution`]: a preview resolves half the band (at least
/// [`MIN_BAND`]) and skips the error figure's second run (its `band_error` is infinite).
pub fn interaction_as(p: &Params, setup: &Setup, res: Resolution) -> Result<Interaction, Error> {
    interaction_given(p, setup, res, None)
}

/// The error figure's run ([`error_run`]): per wheel its contact forces, one per step of `dt`, N.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErrorRun {
    pub dt: f64,
    pub forces: Vec<Vec<f64>>,
}

/// The error figure's run of a full-resolution [`interaction`] alone (band and time step
/// narrowed to [`crate::green::NARROW`]): the page rolls it in a second worker beside the run
/// and hands its forces to [`interaction_given`] (natively it has a thread of its own).
pub fn error_run(p: &Params, setup: &Setup) -> Result<ErrorRun, Error> {
    let (p, setup) = as_rolled(p, setup)?;
    coarse_roll(&p, &setup)
}

/// The error figure's run on a model and setup as rolled ([`as_rolled`]).
fn coarse_roll(p: &Params, setup: &Setup) -> Result<ErrorRun, Error> {
    let c = roll(p, setup, crate::green::NARROW, Resolution::Full)?;
    Ok(ErrorRun {
        dt: c.kernel.dt,
        forces: c.runs.into_iter().map(|r| r.force).collect(),
    })
}

/// The model and setup as rolled: the loss factors in causal form (the hysteretic one has no
/// impulse response), the vehicle's wheels in the setup, both checked.
fn as_rolled(p: &Params, setup: &Setup) -> Result<(Params, Setup), Error> {
    let setup = setup.resolved()?;
    setup.validate()?;
    Ok((p.for_time_domain(), setup))
}

/// Rolls a full-resolution run without its error figure's run and keeps it (and its kernels):
/// [`interaction_given`] on the same model and setup then only adds the error figure. The page
/// does this in one worker while a second one rolls the [`error_run`].
pub fn prepare(p: &Params, setup: &Setup) -> Result<(), Error> {
    let (p, setup) = as_rolled(p, setup)?;
    let rolled = roll(&p, &setup, 1.0, Resolution::Full)?;
    *ROLLED.lock().unwrap_or_else(|e| e.into_inner()) = Some((p, setup, rolled));
    Ok(())
}

/// The run [`prepare`] kept, with its model and setup (both as rolled).
static ROLLED: Mutex<Option<(Params, Setup, Rolled)>> = Mutex::new(None);

/// The full-resolution run of `p` and `setup` (as rolled): the one [`prepare`] kept, or rolled.
fn full_run(p: &Params, setup: &Setup) -> Result<Rolled, Error> {
    let kept = ROLLED.lock().unwrap_or_else(|e| e.into_inner());
    match kept.as_ref() {
        Some((kp, ks, r)) if kp == p && ks == setup => Ok(r.clone()),
        _ => {
            drop(kept);
            roll(p, setup, 1.0, Resolution::Full)
        }
    }
}

/// [`interaction_as`] with the error figure's run done elsewhere (`given`, from [`error_run`]
/// on the same model and setup; none: rolled here). Identical to rolling it here.
pub fn interaction_given(
    p: &Params,
    setup: &Setup,
    res: Resolution,
    given: Option<&ErrorRun>,
) -> Result<Interaction, Error> {
    let figure = match given {
        Some(e) => Figure::Given(e),
        None => Figure::Here,
    };
    interaction_with(p, setup, res, figure)
}

/// The full-resolution run without its error figure (`band_error` infinite, as a preview's):
/// what a CSV of the histories needs, on the run [`prepare`] kept where it fits.
pub fn interaction_alone(p: &Params, setup: &Setup) -> Result<Interaction, Error> {
    interaction_with(p, setup, Resolution::Full, Figure::Skip)
}

/// Where a full-resolution run's error figure comes from.
enum Figure<'a> {
    /// Its run rolled here.
    Here,
    /// Its run rolled elsewhere ([`error_run`]).
    Given(&'a ErrorRun),
    /// None (infinite).
    Skip,
}

fn interaction_with(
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
    let (rolled, coarse) = match (res, figure) {
        // A preview: half the band at one step per sample of g.
        (Resolution::Preview, _) => (roll(p, setup, scale, res), None),
        (Resolution::Full, Figure::Skip) => (full_run(p, setup), None),
        (Resolution::Full, Figure::Given(e)) => (full_run(p, setup), Some(Ok(e.clone()))),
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

/// One rolling run with the band (and so the time step) scaled by `scale`: its kernel, the
/// wheels' pair kernels, the roughness on its steps (from the last wheel's start), the
/// defects' path, the time stepping. A preview takes one step per sample of g and the base
/// window; a full run [`STEP_REFINE`] steps and the window widened for early lags.
fn roll(p: &Params, setup: &Setup, scale: f64, res: Resolution) -> Result<Rolled, Error> {
    let v = setup.speed;
    let Kernels {
        kernel: k,
        plan,
        train,
    } = kernels(kernel_key(p, setup, scale, res))?;
    let steps = step_count(setup.duration, k.dt);
    if steps > 2_000_000 {
        return Err(Error::input(
            "duration",
            format!("{steps} time steps are too many (at most 2e6)"),
        ));
    }
    let r = wheel_roughness(setup, &train, v * k.dt, steps)?;
    let defects = defect_path(p, setup, &k, &plan, steps, &train.behind)?;
    let (runs, bodies) = run(&k, setup, &train, &r, steps, defects);
    Ok(Rolled {
        runs,
        bodies,
        kernel: k,
        roughness: r,
        train,
    })
}

/// The key of [`roll`]'s kernels.
fn kernel_key(p: &Params, setup: &Setup, scale: f64, res: Resolution) -> KernelKey {
    let (refine, widen) = match res {
        Resolution::Preview => (1.0, 1.0),
        Resolution::Full => (STEP_REFINE, WINDOW_WIDEN),
    };
    KernelKey {
        p: p.clone(),
        x0: setup.x0,
        memory: setup.memory,
        band: setup.band,
        steps: Steps {
            scale,
            refine,
            widen,
            contact: setup.wheel.contact_stiffness(),
            nodes: crate::time::kernel::OWN_NODES,
            coarse: true,
        },
        speed: setup.speed,
        axles: setup.axles.clone(),
    }
}

/// What [`roll`] gives: per wheel the run and its roughness, the kernel, the wheels.
#[derive(Clone)]
struct Rolled {
    runs: Vec<Run>,
    /// Per car (with a vehicle): body bounce and pitch per step.
    bodies: Vec<Vec<[f64; 2]>>,
    kernel: Arc<Kernel>,
    roughness: Vec<Vec<f64>>,
    train: Arc<Train>,
}

/// Everything a run's kernels depend on: the track, the start position, memory, band, the
/// discretisation (with the contact's stiffness), the speed and the wheels' spacing. Not the
/// roughness, impacts, defects, vehicle, duration: a request that changes only those rolls on
/// the kernels of the one before.
#[derive(Clone, Debug, PartialEq)]
struct KernelKey {
    p: Params,
    x0: f64,
    memory: f64,
    band: f64,
    steps: Steps,
    speed: f64,
    axles: Vec<f64>,
}

/// A run's kernels: the contact's own, its plan (the solved lines), the wheels' pair kernels.
#[derive(Clone)]
struct Kernels {
    kernel: Arc<Kernel>,
    plan: Arc<crate::green::Plan>,
    train: Arc<Train>,
}

/// The kernels of the last few runs ([`KERNELS_KEPT`]), newest last: a page that rolls again
/// after a change of the roughness or the vehicle (a preview, the run and the error figure's
/// run each have their own) skips building them. Bit-identical to building them again.
static KERNELS: Mutex<Vec<(KernelKey, Kernels)>> = Mutex::new(Vec::new());

/// Kernel sets kept: a preview's, a run's and its error figure's.
const KERNELS_KEPT: usize = 3;

/// The kernels for `key`, from [`KERNELS`] or built (and kept).
fn kernels(key: KernelKey) -> Result<Kernels, Error> {
    let kept = || KERNELS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, k)) = kept().iter().find(|(k, _)| *k == key) {
        return Ok(k.clone());
    }
    let (k, plan) = kernel_and_plan(
        &key.p,
        key.speed,
        key.x0,
        key.memory,
        key.band,
        Some(key.steps),
    )?;
    let train = Train::new(&key.p, key.speed, &key.axles, &k, &plan)?;
    let built = Kernels {
        kernel: Arc::new(k),
        plan: Arc::new(plan),
        train: Arc::new(train),
    };
    let mut kept = kept();
    kept.retain(|(k, _)| *k != key);
    kept.push((key, built.clone()));
    if kept.len() > KERNELS_KEPT {
        kept.remove(0);
    }
    Ok(built)
}

/// Forgets the kept kernels (benchmarks of a fresh build, tests that compare one).
pub fn forget_kernels() {
    KERNELS.lock().unwrap_or_else(|e| e.into_inner()).clear();
}

/// Per wheel, the roughness under it at each step: the rail's (one profile for all wheels,
/// from the last wheel's start) plus the impacts it meets (the rail's, and its own flats).
fn wheel_roughness(
    setup: &Setup,
    train: &Train,
    ds: f64,
    steps: usize,
) -> Result<Vec<Vec<f64>>, Error> {
    let last = *train.behind.iter().max().unwrap_or(&0);
    let rail = setup
        .roughness
        .profile(setup.x0 - last as f64 * ds, ds, steps + last)?;
    let radius = setup.wheel.radius;
    Ok(train
        .behind
        .iter()
        .enumerate()
        .map(|(a, &b)| {
            let from = last - b;
            (0..steps)
                .map(|n| {
                    let x = setup.x0 + (n as f64 - b as f64) * ds;
                    let s = n as f64 * ds;
                    let hits: f64 = setup
                        .impacts
                        .iter()
                        .map(|i| i.at(a + 1, x, s, radius))
                        .sum();
                    rail[from + n] + hits
                })
                .collect()
        })
        .collect())
}

/// The defects' path for a kernel and its plan (none without defects).
fn defect_path(
    p: &Params,
    setup: &Setup,
    k: &Kernel,
    plan: &crate::green::Plan,
    steps: usize,
    behind: &[usize],
) -> Result<Option<DefectPath>, Error> {
    if setup.defects.is_empty() {
        return Ok(None);
    }
    let weights: Vec<f64> = plan.spectrum.lines.iter().map(|l| k.base.w(l.k)).collect();
    DefectPath::new(
        p,
        &setup.defects,
        &plan.spectrum,
        &weights,
        &k.x,
        k.first,
        crate::periodic::split(setup.x0, p.d).0,
        k.dt,
        k.lags,
        steps,
        setup.wheel.load,
        setup.speed > 0.0,
        behind,
    )
    .map(Some)
}

/// Per wheel, the band-error rule ([`crate::green::band_error`]) between the run and the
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
                let placed = crate::green::band_error(&a[k], &b[k], load);
                placed.min(crate::green::band_error(&a[k], &c[k], load))
            } else {
                f64::INFINITY
            }
        })
        .collect()
}

/// Zero crossings a side of the windowed-sinc low-pass of [`lowpass_at`].
const LOWPASS_ZEROS: usize = 8;

/// Samples x (step dt) low-passed to `fc` Hz at time t: Σ x_k h(t − t_k) / Σ h(t − t_k) with
/// h(τ) = sinc(2 fc τ) × the Lanczos window over [`LOWPASS_ZEROS`] zero crossings a side
/// (normalised: a constant passes exactly).
fn lowpass_at(x: &[f64], dt: f64, fc: f64, t: f64) -> f64 {
    lowpass_taps(x.len(), dt, fc, t).apply(x)
}

/// The taps h(t − t_k) of [`lowpass_at`] for samples 0 … len − 1 at t.
struct Taps {
    k0: usize,
    h: Vec<f64>,
}

impl Taps {
    fn apply(&self, x: &[f64]) -> f64 {
        self.apply_from(x, 0)
    }

    /// The taps moved `by` samples later.
    fn apply_from(&self, x: &[f64], by: usize) -> f64 {
        let (mut sum, mut norm) = (0.0, 0.0);
        for (xk, h) in x[self.k0 + by..].iter().zip(&self.h) {
            sum += xk * h;
            norm += h;
        }
        sum / norm
    }
}

fn lowpass_taps(len: usize, dt: f64, fc: f64, t: f64) -> Taps {
    let half = LOWPASS_ZEROS as f64 / (2.0 * fc);
    let k0 = ((t - half) / dt).ceil().max(0.0) as usize;
    let k1 = (((t + half) / dt).floor() as usize).min(len - 1);
    let mut taps = Vec::with_capacity((k1 + 1).saturating_sub(k0));
    // sin(πu) and sin(πu/Z) by rotation from tap to tap (u falls by 2 fc dt per tap): two
    // complex products instead of two sines per tap.
    let z = LOWPASS_ZEROS as f64;
    let u0 = 2.0 * fc * (t - k0 as f64 * dt);
    let du = 2.0 * fc * dt;
    let (mut e1, mut e2) = (
        C64::from_polar(1.0, PI * u0),
        C64::from_polar(1.0, PI * u0 / z),
    );
    let (r1, r2) = (
        C64::from_polar(1.0, -PI * du),
        C64::from_polar(1.0, -PI * du / z),
    );
    for k in k0..=k1 {
        let u = u0 - (k - k0) as f64 * du;
        let h = if u.abs() < 1e-12 {
            1.0
        } else {
            let (pu, pw) = (PI * u, PI * u / z);
            (e1.im / pu) * (e2.im / pw)
        };
        taps.push(h);
        e1 *= r1;
        e2 *= r2;
    }
    Taps { k0, h: taps }
}

/// Largest and smallest value of the band-limited signal behind the samples x[from..]: around
/// each sampled extreme, the Whittaker–Shannon reconstruction (Lanczos window, 16 samples a
/// side) on 64 points per step (the sampled maximum of the smooth-rail force was 255 N below
/// its band-limited peak). Where the signal is clipped (F = 0 without contact) the clipped
/// value is the extreme.
fn band_limited_extremes(x: &[f64], from: usize) -> (f64, f64) {
    const A: usize = 16;
    const SUB: usize = 64;
    let n = x.len();
    if from >= n {
        return (f64::NAN, f64::NAN);
    }
    let at = |t: f64| -> f64 {
        let k0 = t.floor() as i64;
        let mut sum = 0.0;
        for k in (k0 - A as i64 + 1)..=(k0 + A as i64) {
            let kk = k.clamp(0, n as i64 - 1) as usize;
            let u = t - k as f64;
            let w = if u.abs() < 1e-12 {
                1.0
            } else if u.abs() >= A as f64 {
                0.0
            } else {
                let pu = PI * u;
                (pu.sin() / pu) * ((pu / A as f64).sin() / (pu / A as f64))
            };
            sum += x[kk] * w;
        }
        sum
    };
    let refine = |i: usize, sign: f64| -> f64 {
        let mut best = sign * x[i];
        // Only away from the ends (the reconstruction needs samples on both sides) and where
        // no sample it uses is clipped at 0 (a clipped signal is not band-limited: the
        // reconstruction would ring, e.g. below 0 next to a loss of contact).
        if i >= from.max(A) && i + A < n && x[i + 1 - A..=i + A].iter().all(|v| *v != 0.0) {
            for j in 0..=2 * SUB {
                let t = i as f64 - 1.0 + j as f64 / SUB as f64;
                best = best.max(sign * at(t));
            }
        }
        sign * best
    };
    let win = &x[from..];
    let imax = from + (0..win.len()).fold(0, |b, j| if win[j] > win[b] { j } else { b });
    let imin = from + (0..win.len()).fold(0, |b, j| if win[j] < win[b] { j } else { b });
    (refine(imax, 1.0), refine(imin, -1.0))
}

/// Time with d < 0 from sample `from` on (d linear between samples, so each sign change is
/// placed at its interpolated zero crossing), and when d first went below 0.
fn time_below_zero(d: &[f64], dt: f64, from: usize) -> (f64, Option<f64>) {
    let (mut total, mut first) = (0.0, None);
    for n in from..d.len().saturating_sub(1) {
        let (a, b) = (d[n], d[n + 1]);
        let frac = match (a < 0.0, b < 0.0) {
            (true, true) => 1.0,
            (false, false) => 0.0,
            (true, false) => a / (a - b),
            (false, true) => b / (b - a),
        };
        if frac > 0.0 && first.is_none() {
            let start = if a < 0.0 { 0.0 } else { a / (a - b) };
            first = Some((n as f64 + start) * dt);
        }
        total += frac * dt;
    }
    (total, first)
}

/// Components of F at n·V/d over the last whole number of bay crossings after `s0` (the
/// partition has `per_bay` steps per crossing, so the sums are exact Fourier coefficients of
/// the sampled periodic part).
fn sleeper_harmonics(
    force: &[f64],
    dt: f64,
    s0: usize,
    per_bay: usize,
    fp: f64,
    band: f64,
) -> Vec<Harmonic> {
    let avail = force.len().saturating_sub(s0 + 1);
    let cycles = avail / per_bay;
    if cycles == 0 {
        return Vec::new();
    }
    let len = cycles * per_bay;
    let start = force.len() - len;
    // A line exactly at the band edge is in the band: 2000 / (80 / 0.6) = 14.999… in floating
    // point dropped the 2000 Hz line at 80 m/s.
    let nmax = harmonics_in_band(band, fp).min(per_bay / 2).min(20);
    (0..=nmax)
        .map(|n| {
            let om = 2.0 * PI * n as f64 * fp;
            let s: C64 = (start..force.len())
                .map(|j| force[j] * C64::from_polar(1.0, -om * j as f64 * dt))
                .sum::<C64>()
                / len as f64;
            let c = if n == 0 { s } else { 2.0 * s };
            Harmonic {
                n,
                f: n as f64 * fp,
                amplitude: c.norm(),
                phase: if n == 0 { 0.0 } else { c.arg() },
            }
        })
        .collect()
}

/// Highest n with n·fp within the band (a relative tolerance of 1e-9 for the edge).
fn harmonics_in_band(band: f64, fp: f64) -> usize {
    (band / fp * (1.0 + 1e-9)).floor() as usize
}

impl Spectra {
    fn of(run: &Run, dt: f64, s0: usize, band: f64) -> Self {
        let n = run.force.len() - s0;
        if n < 8 {
            return Spectra::default();
        }
        let len = n.next_power_of_two();
        let hann: Vec<f64> = (0..n)
            .map(|j| 0.5 - 0.5 * (2.0 * PI * j as f64 / (n - 1) as f64).cos())
            .collect();
        let norm: f64 = hann.iter().sum();
        let df = 1.0 / (len as f64 * dt);
        let m = ((band / df).floor() as usize + 1).min(len / 2);
        use rustfft::Fft;
        let fft = rustfft::algorithm::Radix4::<f64>::new(len, rustfft::FftDirection::Forward);
        let amp = |x: &[f64]| -> Vec<f64> {
            let seg = &x[s0..];
            let mean = seg.iter().sum::<f64>() / n as f64;
            let mut buf: Vec<C64> = (0..len)
                .map(|j| {
                    C64::new(
                        if j < n {
                            (seg[j] - mean) * hann[j]
                        } else {
                            0.0
                        },
                        0.0,
                    )
                })
                .collect();
            fft.process(&mut buf);
            (0..m)
                .map(|j| if j == 0 { 1.0 } else { 2.0 } * buf[j].norm() / norm)
                .collect()
        };
        Spectra {
            f: (0..m).map(|j| j as f64 * df).collect(),
            force: amp(&run.force),
            wheel: amp(&run.wheel),
            rail: amp(&run.rail),
        }
    }
}

/// Linear limit for a harmonic roughness a cos(2πx/λ + φ) (frequency-domain, independent of
/// the time stepping): with the linearised contact stiffness k_H, the wheel receptance α_W and
/// the moving receptance H_V(x, f) (periodic in x), the dynamic contact force is
/// Σ_l F_l e^{i(ω + lΩ)t}, Ω = 2πV/d, from the harmonic balance (Hill's method)
///
/// ```text
///   (α_W(f_l) + 1/k_H) F_l + Σ_n ĥ_{l−n}(f_n) e^{i2π(l−n)x0/d} F_n = r̂ δ_l0,
/// ```
///
/// ĥ_m(f) the Fourier coefficients of H_V over a bay (`positions` per bay), r̂ = a e^{i(2πx0/λ+φ)}.
/// Returns (f_l, F_l) for l = −`sidebands`..=`sidebands` with f_l > 0.
pub fn linear_harmonic(
    p: &Params,
    setup: &Setup,
    sidebands: usize,
    positions: usize,
) -> Result<Vec<(f64, C64)>, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    setup.validate()?;
    // The harmonics ĥ_m reach |m| = 2·sidebands; fewer than twice that many positions per bay
    // alias them (24 positions for 7 sidebands: 1e-3 of the carrier against the exact bay
    // harmonics, 96: 4e-5; tests/interaction_checks.rs).
    if positions <= 4 * sidebands {
        return Err(Error::input(
            "positions",
            format!("{positions} positions per bay alias the harmonics of {sidebands} sidebands: take more than {}", 4 * sidebands),
        ));
    }
    let (lambda, a, phase) = match setup.roughness {
        Roughness::Harmonic {
            wavelength,
            amplitude,
            phase,
        } => (wavelength, amplitude, phase),
        _ => {
            return Err(Error::input(
                "roughness",
                "the linear limit needs a harmonic roughness",
            ))
        }
    };
    let v = setup.speed;
    let f0 = v / lambda;
    let fp = v / p.d;
    let ls: Vec<i64> = (-(sidebands as i64)..=sidebands as i64)
        .filter(|&l| f0 + l as f64 * fp > 0.0)
        .collect();
    let freqs: Vec<f64> = ls.iter().map(|&l| f0 + l as f64 * fp).collect();
    let xs: Vec<f64> = (0..positions)
        .map(|q| q as f64 * p.d / positions as f64)
        .collect();
    let hv = moving_receptance(p, v, &freqs, &xs)?;
    // ĥ_m(f_n), m = l − n.
    let hhat = |m: i64, n: usize| -> C64 {
        xs.iter()
            .enumerate()
            .map(|(q, &x)| hv.h[q][n] * C64::from_polar(1.0, -2.0 * PI * m as f64 * x / p.d))
            .sum::<C64>()
            / positions as f64
    };
    let nl = ls.len();
    let kh = setup.wheel.contact_stiffness();
    let mut m = nalgebra::DMatrix::<C64>::zeros(nl, nl);
    let mut rhs = nalgebra::DVector::<C64>::zeros(nl);
    for (row, &l) in ls.iter().enumerate() {
        for (col, &n) in ls.iter().enumerate() {
            let mm = l - n;
            m[(row, col)] +=
                hhat(mm, col) * C64::from_polar(1.0, 2.0 * PI * mm as f64 * setup.x0 / p.d);
        }
        m[(row, row)] += setup.wheel.receptance(freqs[row]) + 1.0 / kh;
        if l == 0 {
            rhs[row] = C64::from_polar(a, 2.0 * PI * setup.x0 / lambda + phase);
        }
    }
    let sol = m
        .lu()
        .solve(&rhs)
        .ok_or_else(|| Error::input("roughness", "the linear system is singular"))?;
    Ok(freqs.into_iter().zip(sol.iter().cloned()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocked convolution's sums (one row against the four windows N steps apart) and the
    /// sixteen-sum dot product against plain sums written here: equal to round-off, for
    /// lengths that leave every remainder of the unrolled loops.
    #[test]
    fn blocked_and_unrolled_sums_are_the_plain_sums() {
        let blocks = Blocks::new(16 * 7, 7);
        assert_eq!((blocks.q, blocks.len), (4, 28));
        let x = |k: usize| ((k as f64) * 0.37).sin() + 0.1;
        let h: Vec<f64> = (0..400).map(|k| x(k + 1000)).collect();
        for len in [1, 3, 4, 15, 16, 17, 33, 85] {
            let row: Vec<f64> = (0..len).map(x).collect();
            let plain = |s: usize| (0..len).map(|j| row[j] * h[s + j]).sum::<f64>();
            let scale: f64 = row.iter().map(|r| r.abs()).sum();
            let starts = blocks.starts(5);
            let windows = starts.map(|m| &h[m..]);
            let sums = blocks.dots(&row, windows);
            for (k, d) in sums.into_iter().enumerate() {
                assert!((d - plain(starts[k])).abs() <= 1e-14 * scale, "{len} {k}");
            }
            let one = dot(&row, &h[9..9 + len]);
            assert!((one - plain(9)).abs() <= 1e-14 * scale, "{len}");
            // The processor's vector code (where it runs) gives the portable code's sums,
            // bit for bit (wasm runs the portable one).
            assert_eq!(
                sums.map(f64::to_bits),
                dots_body(&row, windows).map(f64::to_bits)
            );
            assert_eq!(one.to_bits(), dot_body(&row, &h[9..9 + len]).to_bits());
        }
        // Too few lags for four bays a quarter of the memory: no blocking.
        assert_eq!(Blocks::new(16 * 7 - 1, 7).q, 0);
    }

    /// The coarse far lags (`Lags`) against every lag summed plainly: a decaying row of the
    /// base band (dt = 1, f_stop = 1/6: three steps per sample, as run) against forces of
    /// that band, with a component at the step's Nyquist frequency (the stepping's own, which
    /// the half-band filter must stop) and a steep pulse (an impact rising in 4 steps)
    /// crossing the coarse lags and the memory's cut (where the fade must hand over to the
    /// fine rule). Within 5.8e-6 of Σ|w f| (2.1e-7 without the pulse); unfiltered the
    /// Nyquist part is 7.5e-2 off, and with the coarse lags run to the cut 1.6e-2.
    #[test]
    fn coarse_far_lags_are_the_sum_over_every_lag() {
        use std::f64::consts::PI;
        let (lags, k1) = (1500, 300);
        let plan = Lags::with(lags, k1);
        assert!(plan.coarse() > 0 && plan.head == k1 + BLEND - 1);
        let w: Vec<f64> = (0..=lags)
            .map(|j| {
                let j = j as f64;
                (-j / 600.0).exp()
                    * (1.2 + (2.0 * PI * 0.04 * j).cos() + 0.5 * (2.0 * PI * 0.13 * j + 1.0).cos())
            })
            .collect();
        let rows = plan.rows(std::slice::from_ref(&w), 1.0, None);
        let steps = 3 * lags;
        let force = |n: usize, nyquist: f64| -> f64 {
            let t = n as f64;
            let pulse = (-((t - 1700.0) / 4.0).powi(2)).exp() * 50.0;
            (2.0 * PI * 0.021 * t).sin()
                + 0.3 * (2.0 * PI * 0.11 * t + 0.4).cos()
                + pulse
                + nyquist * if n.is_multiple_of(2) { 1.0 } else { -1.0 }
        };
        for (nyquist, filtered, tol) in [(0.05, true, 1e-5), (0.0, true, 1e-5), (0.05, false, 0.0)]
        {
            // History as in `run`: L zeros (before t = 0), then the forces.
            let mut hist = vec![0.0; lags];
            hist.extend((0..steps).map(|n| force(n, nyquist)));
            let mut phases = [vec![0.0; hist.len().div_ceil(2)], vec![0.0; hist.len() / 2]];
            for j in HALF_BAND..hist.len() - HALF_BAND {
                phases[j % 2][j / 2] = if filtered {
                    plan.smooth(&hist, j)
                } else {
                    hist[j]
                };
            }
            let mut worst = 0.0f64;
            for n in (lags..steps - lags / 2).step_by(7) {
                // f_{n−j} at hist[L + n − j]; the far lags only (the head's near part is
                // the plain sum by construction).
                let plain: f64 = (k1..=lags).map(|j| w[j] * hist[lags + n - j]).sum();
                let scale: f64 = (k1..=lags).map(|j| (w[j] * hist[lags + n - j]).abs()).sum();
                let head_far: f64 = (k1..=plan.head)
                    .map(|j| rows.head[0][plan.head - j] * hist[lags + n - j])
                    .sum();
                let coarse = dot(&rows.coarse[0], plan.window(&phases, n));
                let tail = dot(&rows.tail[0], &hist[n..n + plan.tail()]);
                worst = worst.max((head_far + coarse + tail - plain).abs() / scale);
            }
            if tol > 0.0 {
                assert!(worst <= tol, "Nyquist part {nyquist}: {worst:.2e}");
            } else {
                assert!(worst > 1e-3, "unfiltered: {worst:.2e}");
            }
        }
    }

    /// Kept kernels are reused only for the same track, start, band, memory, discretisation,
    /// speed and wheel spacing: a run at 60 m/s after one at 80 m/s (and two wheels after one)
    /// is bit-identical to the same run with nothing kept, and a second run on a new
    /// roughness rolls on the kept kernels to the same result as a fresh build.
    #[test]
    fn kept_kernels_are_those_a_fresh_build_gives() {
        let p = Params::default();
        let setup = |speed: f64, axles: Vec<f64>, amplitude: f64| -> Setup {
            serde_json::from_value(serde_json::json!({
                "speed": speed, "duration": 0.03, "axles": axles,
                "roughness": {"kind": "harmonic", "wavelength": 0.1, "amplitude": amplitude},
            }))
            .unwrap()
        };
        let force = |s: &Setup| -> Vec<f64> {
            let r = interaction(&p, s).unwrap();
            let mut f = r.force.clone();
            for a in &r.axles {
                f.extend(&a.force);
            }
            f.push(r.band_error);
            f
        };
        let cases = [
            (setup(80.0, vec![], 5e-6), setup(60.0, vec![], 5e-6)),
            (setup(80.0, vec![], 5e-6), setup(80.0, vec![2.5], 5e-6)),
            (setup(80.0, vec![2.5], 5e-6), setup(80.0, vec![2.5], 2e-5)),
        ];
        for (first, second) in &cases {
            forget_kernels();
            force(first);
            let after = force(second);
            forget_kernels();
            let fresh = force(second);
            assert!(
                after.len() == fresh.len()
                    && after
                        .iter()
                        .zip(&fresh)
                        .all(|(a, b)| a.to_bits() == b.to_bits())
            );
        }
        // And the forces do depend on what changed (the check could fail).
        let (a, b) = (force(&cases[0].0), force(&cases[0].1));
        assert!(a.iter().zip(&b).any(|(x, y)| x != y));
    }

    /// The page rolls the error figure's run in a second worker while the first rolls the run
    /// (`prepare`, `error_run`, then `interaction_given`): the same forces and error figure
    /// as one call, bit for bit; an error figure's run of another setup is refused by name.
    #[test]
    fn an_error_run_rolled_elsewhere_is_the_one_rolled_here() {
        let p = Params::default();
        let setup = |axles: Vec<f64>, duration: f64| -> Setup {
            serde_json::from_value(serde_json::json!({
                "speed": 80.0, "duration": duration, "axles": axles,
                "roughness": {"kind": "harmonic", "wavelength": 0.1, "amplitude": 5e-6},
            }))
            .unwrap()
        };
        let bits = |r: &Interaction| -> Vec<u64> {
            let mut f = r.force.clone();
            for a in &r.axles {
                f.extend(&a.force);
                f.push(a.band_error);
            }
            f.push(r.band_error);
            f.iter().map(|x| x.to_bits()).collect()
        };
        let s = setup(vec![2.5], 0.03);
        let here = interaction(&p, &s).unwrap();
        forget_kernels();
        prepare(&p, &s).unwrap();
        let e = error_run(&p, &s).unwrap();
        let given = interaction_given(&p, &s, Resolution::Full, Some(&e)).unwrap();
        assert!(here.band_error.is_finite() && here.band_error > 0.0);
        assert_eq!(bits(&here), bits(&given));
        // The run kept by `prepare` serves only its own setup: after another one's (the same
        // kernels, another roughness) this one is rolled.
        let mut rougher = s.clone();
        rougher.roughness = serde_json::from_value(
            serde_json::json!({"kind": "harmonic", "wavelength": 0.1, "amplitude": 2e-5}),
        )
        .unwrap();
        prepare(&p, &rougher).unwrap();
        let again = interaction_given(&p, &s, Resolution::Full, Some(&e)).unwrap();
        assert_eq!(bits(&here), bits(&again));
        // Without the error figure (a CSV's export): the same histories.
        let alone = interaction_alone(&p, &s).unwrap();
        assert_eq!(here.force, alone.force);
        assert!(alone.band_error.is_infinite());
        for other in [setup(vec![], 0.03), setup(vec![2.5], 0.02)] {
            let err = interaction_given(&p, &other, Resolution::Full, Some(&e)).unwrap_err();
            assert_eq!(err.param, "error_run", "{err:?}");
        }
    }

    /// The error figure measures the discretisation, not where each run puts its wheels: two
    /// wheels 2.5 m apart on a smooth rail (rounded to whole steps by the run and its coarser
    /// run 0.14 mm apart) get the figure of two wheels 2.4 m apart (four bays: whole steps in
    /// both), within 1.5 times. Compared at the same time it was 6 times that, and a four-axle
    /// power car's 40 times: the steep sleeper-passing force of a wheel shifted by a step's
    /// fraction counted as error.
    #[test]
    fn error_figures_do_not_count_the_wheels_rounding() {
        let p = Params::default();
        let figure = |behind: f64| -> f64 {
            let s: Setup = serde_json::from_value(serde_json::json!({
                "speed": 80.0, "duration": 0.5, "axles": [behind],
                "roughness": {"kind": "smooth"},
            }))
            .unwrap();
            interaction(&p, &s).unwrap().band_error
        };
        let (whole, rounded) = (figure(2.4), figure(2.5));
        assert!(
            rounded < 1.5 * whole,
            "2.5 m apart: {rounded:.2e}, 2.4 m: {whole:.2e}"
        );
    }

    /// The extremes between the samples of a band-limited signal (three tones up to 40 % of
    /// the sampling rate, sampled off their peaks) against the analytic signal evaluated on a
    /// fine grid: the sampled maximum misses by 2 %, the reconstruction by 2e-5.
    #[test]
    fn extremes_are_those_of_the_band_limited_signal() {
        let f = |t: f64| {
            1.0 + 0.5 * (2.0 * PI * 0.05 * t + 0.3).cos()
                + 0.3 * (2.0 * PI * 0.23 * t + 1.1).cos()
                + 0.2 * (2.0 * PI * 0.4 * t + 2.0).cos()
        };
        let x: Vec<f64> = (0..400).map(|n| f(n as f64)).collect();
        let (hi, lo) = band_limited_extremes(&x, 50);
        let fine: Vec<f64> = (50 * 1000..380 * 1000)
            .map(|j| f(j as f64 / 1000.0))
            .collect();
        let (top, bottom) = fine
            .iter()
            .fold((f64::MIN, f64::MAX), |(a, b), v| (a.max(*v), b.min(*v)));
        let sampled = x[50..].iter().cloned().fold(f64::MIN, f64::max);
        println!("max: analytic {top:.7}, sampled {sampled:.7}, reconstructed {hi:.7}; min: {bottom:.7} vs {lo:.7}");
        assert!((hi - top).abs() < 2e-3 * top && (top - sampled) > 10.0 * (hi - top).abs());
        assert!((lo - bottom).abs() < 2e-3);
    }

    /// P1 and P2 of an analytic impact: a smooth 20 kN bump 12 ms long (the P2 kind) and, 5 ms
    /// before its crest, an 800 Hz burst of 40 kN lasting a few ms (the P1 kind), sampled at
    /// 8 kHz: P1 is the sum's largest value (the analytic signal on a fine grid), P2 the bump's
    /// crest alone (the burst has nothing below 200 Hz), each to a small fraction of its size.
    #[test]
    fn impact_peaks_separate_p1_and_p2() {
        let (dt, tb, tc, p) = (1.25e-4, 0.05, 0.055, 1e5);
        let f = |t: f64| {
            let gauss = |u: f64, s: f64| (-0.5 * (u / s).powi(2)).exp();
            let bump = 2e4 * gauss(t - tc, 6e-3);
            let burst = 4e4 * gauss(t - tb, 1e-3) * (2.0 * PI * 800.0 * (t - tb)).cos();
            p + bump + burst
        };
        let x: Vec<f64> = (0..1200).map(|n| f(n as f64 * dt)).collect();
        let (from, to) = (((tb - 0.01) / dt) as usize, ((tc + 0.02) / dt) as usize);
        let (p1, t_p1, p2, t_p2) = impact_peaks(&x, dt, from, to);
        let top = (0..((to - from) * 100))
            .map(|j| f((from as f64 + j as f64 / 100.0) * dt))
            .fold(f64::MIN, f64::max);
        println!("P1 {p1:.1} (analytic {top:.1}) at {t_p1} s; P2 {p2:.1} (bump crest 120000) at {t_p2} s");
        assert!((p1 - top).abs() < 1e-3 * 4e4, "P1 {p1} vs {top}");
        assert!((p2 - 1.2e5).abs() < 5e-3 * 2e4, "P2 {p2}");
        assert!((t_p2 - tc).abs() <= 2.0 * dt, "t_P2 {t_p2}");
        assert!((t_p1 - tb).abs() <= 2.0 * dt, "t_P1 {t_p1}");
    }

    /// Time below zero of a sampled offset sine against the analytic fraction of the period:
    /// sin(ωt) < −0.5 for a third of each period; the first crossing at 7/12 of the period.
    #[test]
    fn time_without_contact_is_resolved_between_steps() {
        let (period, dt) = (1.0, 0.013);
        let d: Vec<f64> = (0..=(10.0 / dt) as usize)
            .map(|n| (2.0 * PI * n as f64 * dt / period).sin() + 0.5)
            .collect();
        let span = (d.len() - 1) as f64 * dt;
        let (total, first) = time_below_zero(&d, dt, 0);
        // Below zero on (k + 7/12, k + 11/12) periods.
        let exact: f64 = (0..12)
            .map(|k| {
                let (a, b) = (
                    (k as f64 + 7.0 / 12.0) * period,
                    (k as f64 + 11.0 / 12.0) * period,
                );
                (b.min(span) - a.min(span)).max(0.0)
            })
            .sum();
        println!("below zero {total:.5} s of {span:.3} s (analytic {exact:.5}); first {first:?}");
        assert!((total - exact).abs() < 2e-3, "{total} vs {exact}");
        assert!((first.unwrap() - 7.0 / 12.0).abs() < 1e-3);
    }

    /// The sleeper-passing lines up to the band edge, the edge included: at 80 m/s over 0.6 m
    /// bays (133.3 Hz) a 2 kHz band holds n = 0…15 (15 · 133.3 = 2000 Hz), not 0…14; each
    /// line is the signal's own: a force of known harmonics n·fp (n = 0…15, amplitudes and
    /// phases chosen here) is given back line by line, the edge's line too.
    #[test]
    fn the_line_at_the_band_edge_is_kept() {
        let fp = 80.0 / 0.6;
        assert_eq!(harmonics_in_band(2000.0, fp), 15);
        assert_eq!(harmonics_in_band(1999.0, fp), 14);
        let dt = 0.6 / 80.0 / 60.0;
        let line = |n: usize| (100.0 + 7.0 * n as f64, 0.3 * n as f64 - 2.0);
        let force: Vec<f64> = (0..4000)
            .map(|j| {
                let t = j as f64 * dt;
                5e4 + (1..=15)
                    .map(|n| {
                        let (a, phi) = line(n);
                        a * (2.0 * PI * n as f64 * fp * t + phi).cos()
                    })
                    .sum::<f64>()
            })
            .collect();
        let h = sleeper_harmonics(&force, dt, 0, 60, fp, 2000.0);
        assert_eq!(h.len(), 16);
        assert!((h[0].amplitude - 5e4).abs() < 1e-9 * 5e4, "{:?}", h[0]);
        for k in &h[1..] {
            let (a, phi) = line(k.n);
            // Phases are of t = 0 (the lines are taken over whole bays at the end).
            let want = C64::from_polar(a, phi);
            let got = C64::from_polar(k.amplitude, k.phase);
            assert!(
                (got - want).norm() < 1e-9 * a,
                "line {}: {got} vs {want}",
                k.n
            );
        }
        let h = sleeper_harmonics(&force, dt, 0, 60, fp, 1999.0);
        assert_eq!(h.last().map(|h| h.n), Some(14));
    }
}
