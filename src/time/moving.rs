//! Moving loads by the Green's-function method (paper §2, eq. 2.6–2.8), on the Green's
//! functions of [`crate::green`].
//!
//! Loading point (eq. 2.8): w(Vt, t) = ∫₀ᵗ g(Vt, Vτ, t − τ) P(τ) dτ on a time partition whose
//! step makes the load cross a bay in a whole number of steps, so the Green's matrix of the
//! track g(Vt_n, Vt_j, t_n − t_j) repeats every bay.
//!
//! Moving receptance (docs/model.md): H_V(x, f) = ∫₀^∞ g(x, x − Vt, t) e^{−iωt} dt, computed as
//! H(x, x, f) + ∫₀^T [g(x, x − Vt, t) − g(x, x, t)] e^{−iωt} dt: the stationary part is exact and
//! the difference vanishes at t = 0 and as V → 0, so the window barely touches it.

use crate::error::Error;
use crate::green::{
    along_path, check_band, check_duration, mul_col, mul_row, trapezoid_phasor_sum, Line,
    Partition, Plan, Resolution, Spectrum, Window, BAND_BOUND,
};
use crate::params::Params;
use crate::periodic::{split, Frequency};
use crate::rail::row_times;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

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

/// Moving receptance with its error estimate.
#[derive(Clone, Debug)]
pub struct MovingReceptance {
    /// `h[j][i]`: position j, frequency i, m/N.
    pub h: Vec<Vec<C64>>,
    /// Estimated error of H_V from the band limit and the time step, relative to |H_V|
    /// (largest over the table).
    pub band_error: f64,
    /// Truncation of the time integral: the largest change of H_V, relative to |H_V|, when the
    /// integral of g(x, x − Vt, t) − g(x, x, t) stops at 0.8 T instead of T (an estimate).
    pub tail: f64,
    pub window: Window,
    pub dt: f64,
    pub duration: f64,
}

/// H_V(x, f) for a load moving at `v` ≥ 0 m/s (docs/model.md definition); H_0 = H(x, x, f).
pub fn moving_receptance(
    p: &Params,
    v: f64,
    freqs: &[f64],
    at: &[f64],
) -> Result<MovingReceptance, Error> {
    moving_receptance_as(p, v, freqs, at, Resolution::Full)
}

/// As [`moving_receptance`] at a given [`Resolution`].
pub fn moving_receptance_as(
    p: &Params,
    v: f64,
    freqs: &[f64],
    at: &[f64],
    res: Resolution,
) -> Result<MovingReceptance, Error> {
    let fmax = freqs.iter().cloned().fold(0.0, f64::max);
    let duration = 0.3;
    let window = Window::for_load(fmax, v, p.d, duration).resolved(res);
    moving_receptance_with(p, v, freqs, at, window, duration, None, res)
}

/// As [`moving_receptance`] with a given window, time-integral length and largest time step
/// (convergence studies); a preview's high band reaches 2 (not 3) × the window's stop.
#[allow(clippy::too_many_arguments)]
pub fn moving_receptance_with(
    p: &Params,
    v: f64,
    freqs: &[f64],
    at: &[f64],
    window: Window,
    duration: f64,
    dt_max: Option<f64>,
    res: Resolution,
) -> Result<MovingReceptance, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    check_speed(v)?;
    let exact: Vec<Frequency> = freqs
        .iter()
        .map(|&f| Frequency::new(p, f))
        .collect::<Result<_, _>>()?;
    let stationary = |j: usize| -> Result<Vec<C64>, Error> {
        exact.iter().map(|q| q.driving_point(at[j])).collect()
    };
    if v == 0.0 {
        let h = (0..at.len()).map(stationary).collect::<Result<_, _>>()?;
        return Ok(MovingReceptance {
            h,
            band_error: 0.0,
            tail: 0.0,
            window,
            dt: 0.0,
            duration: 0.0,
        });
    }
    let spectrum = Plan::new(p, window)?.spectrum;
    // Twice the Nyquist rate: the trapezoid sum of ∫ D e^{−iωt} then errs by O(dt²) at the
    // kinks of D (the source crossing a sleeper), and the same sum over every other sample
    // (still at the Nyquist rate) measures that error.
    let dt_max = dt_max.unwrap_or(0.5 * window.dt_max());
    let steps = (duration / dt_max).ceil() as usize;
    let part = Partition::new(dt_max, v, p.d, steps);
    let steps = (duration / part.dt).ceil() as usize;
    let high = HighBand::new(p, &window, v, res)?;
    let (mut h, mut band_error, mut tail) = (Vec::new(), 0.0f64, 0.0f64);
    for (j, &x) in at.iter().enumerate() {
        let d_low = along_path(&spectrum, &[window], v, x, part, steps, true)?
            .pop()
            .unwrap_or_default();
        // Truncation of the time integral at T: the same transform stopped at 0.8 T. (The size
        // of D's last samples, used before, ignored that an undamped rail's slowly decaying
        // but oscillating D integrates to little: it reported 9e-2 where a rail loss factor of
        // 1e-4 changed H_V by a few per cent.)
        let cut = steps * 4 / 5;
        let d_short: Vec<f64> = d_low
            .iter()
            .enumerate()
            .map(|(n, v)| if n < cut { *v } else { 0.0 })
            .collect();
        let short = Transform::new(&d_short, part.dt, freqs);
        let d_high = match &high {
            Some(hb) => {
                let mut both = along_path(
                    &hb.spectrum,
                    &[hb.spectrum.window, hb.narrow],
                    v,
                    x,
                    hb.part,
                    hb.steps,
                    true,
                )?;
                let n = both.pop().unwrap_or_default();
                Some((both.pop().unwrap_or_default(), n, hb.part.dt))
            }
            None => None,
        };
        let h0 = stationary(j)?;
        let mut row = Vec::with_capacity(freqs.len());
        let low = Transform::new(&d_low, part.dt, freqs);
        for (i, &f) in freqs.iter().enumerate() {
            let [a, a2] = low.at(i, &d_low, part.dt, f);
            // Trapezoid errors fall ~4–5× when dt halves: a quarter of the change bounds them.
            let dt_err = (a - a2).norm() / 4.0;
            let [a_short, _] = short.at(i, &d_short, part.dt, f);
            let (hi, err) = match &d_high {
                Some((full, narrow, dt)) => {
                    let [c, e] = fourier2(full, narrow, *dt, f);
                    (c, (c - e).norm())
                }
                None => (C64::new(0.0, 0.0), f64::NAN),
            };
            let hv = h0[i] + a + hi;
            band_error = band_error.max((BAND_BOUND * err + dt_err) / hv.norm());
            tail = tail.max((a - a_short).norm() / hv.norm());
            row.push(hv);
        }
        let fmax = freqs.iter().cloned().fold(0.0, f64::max);
        h.push(crate::receptance::finite_or_error(row, fmax)?);
    }
    if band_error.is_nan() {
        band_error = f64::INFINITY;
    }
    Ok(MovingReceptance {
        h,
        band_error,
        tail,
        window,
        dt: part.dt,
        duration,
    })
}

/// The high band of the moving receptance: lines from the main window's taper up to three
/// times its stop frequency (against the exact wavenumber integral, 3× was closer than 4× at
/// 10–80 m/s: 2.6e-5 vs 7.1e-5 of |H_V| at 10 m/s, 3.6e-4 vs 3.7e-4 at 80 m/s; 8.1e-4 vs 3.7e-4
/// at 200 m/s), on a coarse grid and for early lags only ([`HighBand::lags`]:
/// 30 ms at 80 m/s, two bays' crossing time at lower speeds). The sharp early part of
/// g(x, x − Vt, t) − g(x, x, t) — shear-wave fronts reflected by the pad dampers of the
/// sleepers near the load — is all that needs those frequencies; it has died out long before
/// the coarse grid's period (3.3 × the lags). Low and high weights add up to the wide window
/// exactly.
struct HighBand {
    spectrum: Spectrum,
    narrow: Window,
    part: Partition,
    steps: usize,
}

impl HighBand {
    /// Lags of the high band, s: at least 30 ms and until the source has moved two bays on
    /// (at most 0.12 s). At low speed the high-frequency ringing of an undamped rail under
    /// the sleepers next to the load lasts as long as the load is near them: a fixed 30 ms left
    /// H_V at 20 m/s 6.5e-3 off the exact wavenumber-integral reference at 2 kHz mid-span
    /// (2.4e-5 with two bays and the band to 3×, tests/moving_checks.rs).
    fn lags(p: &Params, v: f64) -> f64 {
        (2.0 * p.d / v).clamp(0.03, 0.12)
    }

    fn new(p: &Params, low: &Window, v: f64, res: Resolution) -> Result<Option<Self>, Error> {
        // Highest stop frequency the rail transfer handles to full precision (|γ|d ≤ 15).
        let reach = match res {
            Resolution::Full => 3.0,
            Resolution::Preview => 2.0,
        };
        let mut f_stop = reach * low.f_stop;
        while f_stop > low.f_stop * 1.2 && !rail_transfer_exact(p, f_stop) {
            f_stop *= 0.85;
        }
        if f_stop <= low.f_stop * 1.2 {
            return Ok(None);
        }
        let lags = Self::lags(p, v);
        let window = Window {
            // The sampled g repeats after 1/df: 3.3 × the lags (0.1 s at 30 ms).
            df: 0.3 / lags,
            f_pass: 0.75 * f_stop,
            f_stop,
            low_cut: Some((low.f_pass, low.f_stop)),
        };
        let Plan {
            narrow, spectrum, ..
        } = Plan::new(p, window)?;
        let dt = window.dt_max();
        let steps = (lags / dt).ceil() as usize;
        let part = Partition::new(dt, v, p.d, steps);
        let steps = (lags / part.dt).ceil() as usize;
        Ok(Some(HighBand {
            spectrum,
            narrow,
            part,
            steps,
        }))
    }
}

/// Whether the rail's transfer over a bay is computed to full precision at f Hz (its
/// evanescent wave grows by e^{|γ|d}: |γ|d ≤ 15), within the frequency grid's range.
fn rail_transfer_exact(p: &Params, f: f64) -> bool {
    let rail = crate::rail::Rail::new(p, C64::new(2.0 * PI * f, 0.0), 1.0);
    let g = rail
        .gamma2
        .iter()
        .map(|g| g.sqrt().re.abs())
        .fold(0.0, f64::max);
    g * p.d <= 15.0 && f <= crate::grid::F_MAX
}

/// ∫₀ D(t) e^{−iωt} dt on a frequency list: on a uniform grid f_i = f0 + i·df by the chirp-z
/// transform (Bluestein: three FFTs instead of one sum per frequency), else directly.
/// Both the trapezoid sum with step dt and the one over every other sample (step 2 dt).
enum Transform {
    Grid(Vec<[C64; 2]>),
    Direct,
}

impl Transform {
    fn new(d: &[f64], dt: f64, freqs: &[f64]) -> Self {
        let m = freqs.len();
        if m < 64 {
            return Transform::Direct;
        }
        let df = (freqs[m - 1] - freqs[0]) / (m - 1) as f64;
        let uniform = df > 0.0
            && freqs.iter().enumerate().all(|(i, f)| {
                (f - (freqs[0] + i as f64 * df)).abs() <= 1e-9 * freqs[m - 1].max(1.0)
            });
        if !uniform {
            return Transform::Direct;
        }
        let weights = |j: usize, even_only: bool| -> f64 {
            if even_only && j % 2 == 1 {
                0.0
            } else {
                let c = if j == 0 { 0.5 } else { 1.0 };
                c * if even_only { 2.0 * dt } else { dt }
            }
        };
        let full: Vec<f64> = d
            .iter()
            .enumerate()
            .map(|(j, v)| v * weights(j, false))
            .collect();
        let even: Vec<f64> = d
            .iter()
            .enumerate()
            .map(|(j, v)| v * weights(j, true))
            .collect();
        let a = czt(&full, 2.0 * PI * freqs[0] * dt, 2.0 * PI * df * dt, m);
        let b = czt(&even, 2.0 * PI * freqs[0] * dt, 2.0 * PI * df * dt, m);
        Transform::Grid(a.into_iter().zip(b).map(|(x, y)| [x, y]).collect())
    }

    fn at(&self, i: usize, d: &[f64], dt: f64, f: f64) -> [C64; 2] {
        match self {
            Transform::Grid(v) => v[i],
            Transform::Direct => fourier_dt2(d, dt, f),
        }
    }
}

/// X_i = Σ_j y_j e^{−i(θ0 + iφ) j}, i < m (chirp-z, Bluestein's algorithm with rustfft).
fn czt(y: &[f64], theta0: f64, phi: f64, m: usize) -> Vec<C64> {
    let n = y.len();
    let len = (n + m - 1).next_power_of_two();
    let chirp = |k: f64| C64::from_polar(1.0, -0.5 * phi * k * k);
    let mut a: Vec<C64> = (0..len)
        .map(|j| {
            if j < n {
                C64::from_polar(y[j], -theta0 * j as f64) * chirp(j as f64)
            } else {
                C64::new(0.0, 0.0)
            }
        })
        .collect();
    let mut b = vec![C64::new(0.0, 0.0); len];
    for k in 0..m.max(n) {
        let c = chirp(k as f64).conj();
        if k < m {
            b[k] = c;
        }
        if k > 0 && k < n {
            b[len - k] = c;
        }
    }
    // Power-of-two lengths only: the radix-4 algorithm alone (the general planner would put
    // every odd-size butterfly into the wasm module).
    use rustfft::Fft;
    let fwd = rustfft::algorithm::Radix4::<f64>::new(len, rustfft::FftDirection::Forward);
    let inv = rustfft::algorithm::Radix4::<f64>::new(len, rustfft::FftDirection::Inverse);
    fwd.process(&mut a);
    fwd.process(&mut b);
    for (x, y) in a.iter_mut().zip(&b) {
        *x *= y / len as f64;
    }
    inv.process(&mut a);
    (0..m).map(|i| a[i] * chirp(i as f64)).collect()
}

/// ∫₀ D(t) e^{−iωt} dt by the trapezoid rule with step dt, and with step 2 dt (every other
/// sample), in one pass.
fn fourier_dt2(d: &[f64], dt: f64, f: f64) -> [C64; 2] {
    let step = C64::from_polar(1.0, -2.0 * PI * f * dt);
    let mut ph = C64::new(1.0, 0.0);
    let (mut a1, mut a2) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    for (j, &v) in d.iter().enumerate() {
        let c = if j == 0 { 0.5 } else { 1.0 };
        let term = ph * v;
        a1 += term * c;
        if j % 2 == 0 {
            a2 += term * c;
        }
        ph *= step;
        if j % 256 == 255 {
            ph = C64::from_polar(1.0, -2.0 * PI * f * dt * (j + 1) as f64);
        }
    }
    [a1 * dt, a2 * (2.0 * dt)]
}

/// ∫₀ D(t) e^{−iωt} dt by the trapezoid rule, for two sampled functions at once.
fn fourier2(d1: &[f64], d2: &[f64], dt: f64, f: f64) -> [C64; 2] {
    let step = C64::from_polar(1.0, -2.0 * PI * f * dt);
    let mut ph = C64::new(1.0, 0.0);
    let (mut a1, mut a2) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    for (j, (&v1, &v2)) in d1.iter().zip(d2).enumerate() {
        let c = if j == 0 { 0.5 } else { 1.0 };
        a1 += ph * (c * v1);
        a2 += ph * (c * v2);
        ph *= step;
        if j % 256 == 255 {
            ph = C64::from_polar(1.0, -2.0 * PI * f * dt * (j + 1) as f64);
        }
    }
    [a1 * dt, a2 * dt]
}

/// Largest force magnitude accepted, N.
pub const MAX_FORCE: f64 = 1e9;
/// Most spectral lines × time steps of one history (its cost grows as T²).
pub const MAX_LINE_STEPS: usize = 500_000_000;

/// A force history P(t), N, switched on at t = 0 (as the requests take it, `{kind: "harmonic",
/// freq, amplitude?, static?, phase?}` or `{kind: "samples", dt, values}`).
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Force {
    /// P = static + amplitude · cos(2π freq t + phase), N.
    Harmonic {
        freq: f64,
        #[serde(default = "one")]
        amplitude: f64,
        #[serde(default, rename = "static")]
        static_: f64,
        #[serde(default)]
        phase: f64,
    },
    /// Samples P(k·dt), linearly interpolated, 0 after the last one.
    Samples { dt: f64, values: Vec<f64> },
}

fn one() -> f64 {
    1.0
}

impl Force {
    pub(crate) fn check(&self) -> Result<(), Error> {
        match self {
            Force::Harmonic {
                static_: p0,
                amplitude: p1,
                freq: f,
                phase,
            } => {
                if ![p0, p1]
                    .iter()
                    .all(|v| v.is_finite() && v.abs() <= MAX_FORCE)
                    || !phase.is_finite()
                {
                    return Err(Error::param("force", format!("amplitudes must be finite and within ±{MAX_FORCE:e} N, the phase finite")));
                }
                if !(f.is_finite() && *f >= 0.0 && *f <= 10_000.0) {
                    return Err(Error::input(
                        "freq",
                        format!("F = {f} Hz must be in [0, 10000] Hz"),
                    ));
                }
            }
            Force::Samples { dt, values } => {
                if !(dt.is_finite() && *dt > 0.0) {
                    return Err(Error::param(
                        "force",
                        format!("sample step dt = {dt} s must be > 0"),
                    ));
                }
                if values.is_empty()
                    || values.len() > 10_000_000
                    || !values.iter().all(|v| v.is_finite())
                {
                    return Err(Error::param("force", "needs 1 to 10^7 finite samples"));
                }
                if 0.5 / dt > 10_000.0 {
                    return Err(Error::param("force", format!("sample step dt = {dt} s resolves more than 10 kHz; resample to dt ≥ 5e-5 s")));
                }
            }
        }
        Ok(())
    }

    /// Highest frequency the force carries, Hz.
    pub(crate) fn band(&self) -> f64 {
        match self {
            Force::Harmonic { freq: f, .. } => *f,
            Force::Samples { dt, .. } => 0.5 / dt,
        }
    }

    pub(crate) fn at(&self, t: f64) -> f64 {
        match self {
            Force::Harmonic {
                static_: p0,
                amplitude: p1,
                freq: f,
                phase,
            } => p0 + p1 * (2.0 * PI * f * t + phase).cos(),
            Force::Samples { dt, values } => {
                let u = t / dt;
                let i = u.floor() as usize;
                match (values.get(i), values.get(i + 1)) {
                    (Some(a), Some(b)) => a + (b - a) * (u - i as f64),
                    (Some(a), None) if u - i as f64 == 0.0 => *a,
                    _ => 0.0,
                }
            }
        }
    }
}

/// Loading-point displacement history.
#[derive(Clone, Debug, serde::Serialize)]
pub struct History {
    pub t: Vec<f64>,
    /// Load position x0 + V t, m.
    pub x: Vec<f64>,
    /// w(Vt, t), m.
    pub w: Vec<f64>,
    /// Estimated error from the band limit, relative to max |w|, for t ≥ 20 ms (after the
    /// switch-on).
    pub band_error: f64,
    pub window: Window,
}

/// w(Vt, t) = ∫₀ᵗ g(Vt, Vτ, t − τ) P(τ) dτ (eq. 2.8), load at x0 + Vt, system at rest at t = 0.
/// The step is at most `dt` (and fine enough for the window), made to divide the bay crossing
/// time d/V into whole steps (the paper's periodic Green's matrix).
///
/// Stages: the plan (spectrum, partition, positions), the convolution per block of lines
/// (running sums along the path), the lag-0 correction per harmonic component of the force,
/// the band error.
pub fn history(
    p: &Params,
    v: f64,
    x0: f64,
    force: &Force,
    duration: f64,
    dt: Option<f64>,
) -> Result<History, Error> {
    history_as(p, v, x0, force, duration, dt, Resolution::Full)
}

/// As [`history`] at a given [`Resolution`].
pub fn history_as(
    p: &Params,
    v: f64,
    x0: f64,
    force: &Force,
    duration: f64,
    dt: Option<f64>,
    res: Resolution,
) -> Result<History, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    check_speed(v)?;
    force.check()?;
    check_duration(duration)?;
    if !x0.is_finite() || x0.abs() > crate::grid::MAX_ABS_POSITION {
        return Err(Error::input(
            "x0",
            format!(
                "x0 = {x0} m must be finite and within ±{} m",
                crate::grid::MAX_ABS_POSITION
            ),
        ));
    }
    if let Some(h) = dt {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::input("dt", format!("DT = {h} s must be > 0")));
        }
    }
    let plan = HistoryPlan::new(p, v, x0, force, duration, dt, res)?;
    let (part, steps) = (plan.part, plan.steps);
    let force_n: Vec<f64> = (0..steps).map(|n| force.at(n as f64 * part.dt)).collect();
    let (mut out, mut out_narrow) = (vec![0.0; steps], vec![0.0; steps]);
    let comps = force_components(force);
    let lags = ((1.0 / plan.window.df - 0.05) / part.dt).floor().max(1.0);
    let mut missing = vec![vec![[C64::new(0.0, 0.0); 2]; comps.len()]; plan.cells.len()];
    // Lines in blocks, state stored by line (structure of arrays) so the per-step update over
    // the lines of a block is a straight loop the compiler vectorises.
    const BLOCK: usize = 64;
    let active: Vec<&Line> = plan.spectrum.lines.iter().collect();
    for block in active.chunks(BLOCK) {
        let state = BlockState::new(&plan, block, &comps, lags, &mut missing);
        state.convolve(&plan, block, &force_n, &mut out, &mut out_narrow);
    }
    let t: Vec<f64> = (0..steps).map(|n| n as f64 * part.dt).collect();
    lag0_correction(
        p,
        &plan,
        &comps,
        &mut missing,
        force,
        &force_n,
        &t,
        &mut out,
        &mut out_narrow,
    )?;
    let wv: Vec<f64> = out.iter().map(|o| o * part.dt).collect();
    // Error estimate after the switch-on (a force jump at t = 0 has energy at all frequencies,
    // which no band limit resolves; the first 20 ms are left out of the estimate).
    let settled = t.iter().position(|&t| t >= 0.02).unwrap_or(steps);
    let peak = wv[settled..].iter().fold(0.0f64, |a, b| a.max(b.abs()));
    // `out` is w / dt: the peak on the same scale.
    let band_error =
        crate::green::band_error(&out[settled..], &out_narrow[settled..], peak / part.dt);
    if !wv.iter().all(|w| w.is_finite()) {
        return Err(Error::param(
            "model",
            "history is unbounded (an undamped resonance?)",
        ));
    }
    Ok(History {
        x: t.iter().map(|t| x0 + v * t).collect(),
        t,
        w: wv,
        band_error,
        window: plan.window,
    })
}

/// The set-up of a history: the sampled spectrum and its narrowed window (error estimate), the
/// time partition, and the distinct load positions of one cycle.
struct HistoryPlan {
    window: Window,
    narrow: Window,
    spectrum: Spectrum,
    part: Partition,
    steps: usize,
    /// Distinct positions of one cycle: bay offset from `bay0` and local coordinate.
    cells: Vec<(i64, f64)>,
    bay0: i64,
    r0: f64,
    ds: f64,
}

/// How much wider than the load's band a full history resolves ([`HistoryPlan::new`]).
pub const HISTORY_WIDEN: f64 = 2.0;

impl HistoryPlan {
    fn new(
        p: &Params,
        v: f64,
        x0: f64,
        force: &Force,
        duration: f64,
        dt: Option<f64>,
        res: Resolution,
    ) -> Result<Self, Error> {
        // The full result resolves twice the load's band: against the exact steady state
        // (tests/moving_checks.rs) a 1074 Hz history was 1.7e-3 (40 m/s) and 3.1e-3 (80 m/s) of
        // max |w| off with the load's band, 3.8e-4 and 5.6e-4 with twice it (the error falls
        // about as band⁻²: the lag-0 correction restores the stationary leak of the band-limited
        // g, not its moving part). A preview keeps the load's band, and so does a history too
        // long for twice it within the work limit (its error figure says what that costs).
        let base = Window::for_load(force.band(), v, p.d, duration).resolved(res);
        let widened = |k: f64| Window {
            f_pass: k * base.f_pass,
            f_stop: k * base.f_stop,
            ..base
        };
        let step = |w: &Window| {
            w.dt_max()
                .min(1.0 / (10.0 * force.band().max(1.0)))
                .min(dt.unwrap_or(f64::INFINITY))
        };
        let work = |w: &Window| (w.f_stop / w.df + 1.0) * (duration / step(w) + 1.0);
        let wide = widened(HISTORY_WIDEN);
        let window = match res {
            Resolution::Full if work(&wide) <= 0.9 * MAX_LINE_STEPS as f64 => wide,
            _ => base,
        };
        // A history has no frequency grid: its lines grow with the duration (and the force's
        // frequency), so that is the flag to name.
        let Plan {
            narrow, spectrum, ..
        } = Plan::new(p, window).map_err(|e| Error::input("duration", e.message))?;
        // Fine enough for the window's band and for 10 samples per period of the force.
        let dt_max = step(&window);
        let est = (duration / dt_max).ceil() as usize;
        if est > 2_000_000 {
            return Err(Error::input(
                "dt",
                format!("{est} time steps are too many (at most 2e6)"),
            ));
        }
        let part = Partition::new(dt_max, v, p.d, est);
        let steps = step_count(duration, part.dt);
        // The cost grows as spectral lines × time steps, both ∝ T: bound it (about 30 s natively).
        crate::grid::check_work(
            spectrum.lines.len() * steps,
            MAX_LINE_STEPS,
            "duration",
            &format!(
                "{} spectral lines × {steps} time steps",
                spectrum.lines.len()
            ),
        )?;
        let ds = v * part.dt;
        let distinct = part.per_bay.unwrap_or(steps).min(steps);
        let (bay0, r0) = split(x0, p.d);
        // Distinct positions of one cycle: local coordinate and bay offset from bay0.
        let mut cells = Vec::with_capacity(distinct);
        for i in 0..distinct {
            let (b, r) = split(x0 + i as f64 * ds, p.d);
            cells.push((b - bay0, r));
        }
        Ok(HistoryPlan {
            window,
            narrow,
            spectrum,
            part,
            steps,
            cells,
            bay0,
            r0,
            ds,
        })
    }
}

/// The force's harmonic components (ω_c, complex amplitude p̂_c) for the lag-0 correction.
///
/// Lag-0 correction ("missing mass"): g has a jump at lag 0 that no band limit resolves, and
/// the band-limited g leaks to negative lags, which a convolution from τ = 0 never sees.
/// For each harmonic component ω_c of the force the lost part is exactly
/// c(x, ω_c) = H(x, x, ω_c) − Σ_j c_j g_W(x, x, t_j) e^{−iω_c t_j} dt (lags over the decay of
/// g), added as Re[p̂_c e^{iω_c t} c(x, ω_c)]; sampled forces get the static part P(t) c(x, 0).
fn force_components(force: &Force) -> Vec<(f64, C64)> {
    match force {
        Force::Harmonic {
            static_: p0,
            amplitude: p1,
            freq: f,
            phase,
        } if *f > 0.0 => {
            vec![
                (0.0, C64::new(*p0, 0.0)),
                (2.0 * PI * f, C64::from_polar(*p1, *phase)),
            ]
        }
        Force::Harmonic {
            static_: p0,
            amplitude: p1,
            phase,
            ..
        } => vec![(0.0, C64::new(p0 + p1 * phase.cos(), 0.0))],
        Force::Samples { .. } => vec![(0.0, C64::new(1.0, 0.0))],
    }
}

/// One block of lines: per distinct position i and line kk (index i·nb + kk) the left row ρ
/// and amplitude a (re/im split), the bay step, window weights and the step's phase rotation.
struct BlockState {
    rho: [Vec<f64>; 4],
    amp: [Vec<f64>; 4],
    steps_m: Vec<crate::rail::M2>,
    wf: Vec<f64>,
    wn: Vec<f64>,
    rot: Vec<C64>,
}

impl BlockState {
    /// Rows and amplitudes along the path, and each line's part of the lag-0 sums `missing`.
    fn new(
        plan: &HistoryPlan,
        block: &[&Line],
        comps: &[(f64, C64)],
        lags: f64,
        missing: &mut [Vec<[C64; 2]>],
    ) -> Self {
        let (window, narrow, part, cells, r0) =
            (&plan.window, &plan.narrow, plan.part, &plan.cells, plan.r0);
        let distinct = cells.len();
        let t_step = |q: &Frequency| q.rail.transfer(plan.ds);
        let kernel = |nu: f64| trapezoid_phasor_sum(nu, part.dt, lags);
        let nb = block.len();
        // Per distinct position i and line kk (index i·nb + kk): left row ρ and amplitude a.
        let mut rho = [
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
        ];
        let mut amp = [
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
        ];
        let mut steps_m = Vec::with_capacity(nb);
        let (mut wf, mut wn, mut rot) =
            (vec![0.0; nb], vec![0.0; nb], vec![C64::new(0.0, 0.0); nb]);
        for (kk, line) in block.iter().enumerate() {
            let (om, q, k) = (line.om, &line.q, line.k);
            wf[kk] = window.w(k);
            wn[kk] = narrow.w(k);
            rot[kk] = C64::from_polar(1.0, om * part.dt);
            steps_m.push(*q.left_step());
            // First row of T(r) at every distinct position, by recurrence
            // row(T(r + ds)) = row(T(r)) · T(ds).
            let ts = t_step(q);
            let mut tr = q.rail.transfer_row(r0);
            let (kp, km): (Vec<C64>, Vec<C64>) = comps
                .iter()
                .map(|&(oc, _)| (kernel(om - oc), kernel(-om - oc)))
                .unzip();
            for (i, &(b, r)) in cells.iter().enumerate() {
                if i > 0 {
                    if b != cells[i - 1].0 {
                        tr = q.rail.transfer_row(r);
                    } else {
                        tr = row_times(tr, &ts);
                    }
                }
                let (ro, a) = (q.left_row(tr), q.left_amplitude_at(tr));
                let at = i * nb + kk;
                (rho[0][at], rho[1][at], rho[2][at], rho[3][at]) =
                    (ro[0].re, ro[0].im, ro[1].re, ro[1].im);
                (amp[0][at], amp[1][at], amp[2][at], amp[3][at]) =
                    (a[0].re, a[0].im, a[1].re, a[1].im);
                let hk = ro[0] * a[0] + ro[1] * a[1];
                for c in 0..comps.len() {
                    let term = (hk * kp[c] + hk.conj() * km[c]) * 0.5;
                    missing[i][c][0] += term * wf[kk];
                    missing[i][c][1] += term * wn[kk];
                }
            }
        }
        BlockState {
            rho,
            amp,
            steps_m,
            wf,
            wn,
            rot,
        }
    }

    /// Adds the block's part of the convolution to `out` and `out_narrow` (w / dt).
    fn convolve(
        &self,
        plan: &HistoryPlan,
        block: &[&Line],
        force_n: &[f64],
        out: &mut [f64],
        out_narrow: &mut [f64],
    ) {
        let BlockState {
            rho,
            amp,
            steps_m,
            wf,
            wn,
            rot,
        } = self;
        let (part, cells, steps, nb) = (plan.part, &plan.cells, plan.steps, block.len());
        // Running sums S = Σ_j c_j P_j e^{−iΩ t_j} ρ(r_j) R^{bay_n − bay_j} per line.
        let (mut s0r, mut s0i, mut s1r, mut s1i) =
            (vec![0.0; nb], vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]);
        let (mut phr, mut phi) = (vec![1.0; nb], vec![0.0; nb]);
        let mut vals = vec![0.0; nb];
        let mut prev_bay = 0i64;
        for n in 0..steps {
            let (cycle, i) = match part.per_bay {
                Some(per) => (n / per, n % per),
                None => (0, n),
            };
            let bay = cycle as i64 + cells[i].0;
            while prev_bay < bay {
                for kk in 0..nb {
                    let sr = mul_row(
                        [C64::new(s0r[kk], s0i[kk]), C64::new(s1r[kk], s1i[kk])],
                        &steps_m[kk],
                    );
                    (s0r[kk], s0i[kk], s1r[kk], s1i[kk]) = (sr[0].re, sr[0].im, sr[1].re, sr[1].im);
                }
                prev_bay += 1;
            }
            if n % 512 == 0 {
                for (kk, line) in block.iter().enumerate() {
                    let ph = C64::from_polar(1.0, line.om * n as f64 * part.dt);
                    (phr[kk], phi[kk]) = (ph.re, ph.im);
                }
            }
            let c = if n == 0 { 0.5 } else { 1.0 };
            let pn = force_n[n];
            let sl = i * nb..(i + 1) * nb;
            let (r0r, r0i, r1r, r1i) = (
                &rho[0][sl.clone()],
                &rho[1][sl.clone()],
                &rho[2][sl.clone()],
                &rho[3][sl.clone()],
            );
            let (a0r, a0i, a1r, a1i) = (
                &amp[0][sl.clone()],
                &amp[1][sl.clone()],
                &amp[2][sl.clone()],
                &amp[3][sl],
            );
            for kk in 0..nb {
                // load = conj(ph) P_n; t = ρ · load
                let (lr, li) = (phr[kk] * pn, -phi[kk] * pn);
                let (t0r, t0i) = (r0r[kk] * lr - r0i[kk] * li, r0r[kk] * li + r0i[kk] * lr);
                let (t1r, t1i) = (r1r[kk] * lr - r1i[kk] * li, r1r[kk] * li + r1i[kk] * lr);
                s0r[kk] += c * t0r;
                s0i[kk] += c * t0i;
                s1r[kk] += c * t1r;
                s1i[kk] += c * t1i;
                // Half of the j = n term off (trapezoid end point), then · a, · e^{iΩ t_n}.
                let (u0r, u0i) = (s0r[kk] - 0.5 * t0r, s0i[kk] - 0.5 * t0i);
                let (u1r, u1i) = (s1r[kk] - 0.5 * t1r, s1i[kk] - 0.5 * t1i);
                let dr = u0r * a0r[kk] - u0i * a0i[kk] + u1r * a1r[kk] - u1i * a1i[kk];
                let di = u0r * a0i[kk] + u0i * a0r[kk] + u1r * a1i[kk] + u1i * a1r[kk];
                vals[kk] = phr[kk] * dr - phi[kk] * di;
                let (rr, ri) = (rot[kk].re, rot[kk].im);
                (phr[kk], phi[kk]) = (phr[kk] * rr - phi[kk] * ri, phr[kk] * ri + phi[kk] * rr);
            }
            out[n] += vals.iter().zip(wf).map(|(v, w)| v * w).sum::<f64>();
            out_narrow[n] += vals.iter().zip(wn).map(|(v, w)| v * w).sum::<f64>();
        }
    }
}

/// Adds the lag-0 correction to `out` and `out_narrow`: `missing` holds Σ_j c_j g_W e^{−iω_c t_j}
/// dt per position and component; c = H(x, x, ω_c) − that.
#[allow(clippy::too_many_arguments)]
fn lag0_correction(
    p: &Params,
    plan: &HistoryPlan,
    comps: &[(f64, C64)],
    missing: &mut [Vec<[C64; 2]>],
    force: &Force,
    force_n: &[f64],
    t: &[f64],
    out: &mut [f64],
    out_narrow: &mut [f64],
) -> Result<(), Error> {
    let (part, steps, cells, bay0) = (plan.part, plan.steps, &plan.cells, plan.bay0);
    for (c, &(oc, _)) in comps.iter().enumerate() {
        let q = Frequency::new(p, oc / (2.0 * PI))?;
        for (i, &(b, r)) in cells.iter().enumerate() {
            let h = q.driving_point((bay0 + b) as f64 * p.d + r)?;
            for m in missing[i][c].iter_mut() {
                *m = h - *m;
            }
        }
    }
    let correction = |n: usize, which: usize| -> f64 {
        let i = match part.per_bay {
            Some(nb) => n % nb,
            None => n,
        };
        comps
            .iter()
            .enumerate()
            .map(|(c, &(oc, amp))| match force {
                Force::Samples { .. } => force_n[n] * missing[i][c][which].re,
                _ => (amp * C64::from_polar(1.0, oc * t[n]) * missing[i][c][which]).re,
            })
            .sum()
    };
    for n in 1..steps {
        out[n] += correction(n, 0) / part.dt;
        out_narrow[n] += correction(n, 1) / part.dt;
    }
    Ok(())
}

/// The Green's matrix of the track (paper §2): g^w(x_i, x_i − V t_j, t_j) for the receivers
/// x_i = x0 + i·V·dt of one sleeper bay (the partition repeats every bay) and lags t_j = j·dt:
/// the loading point's response to the unit impulses the moving load gave t_j earlier.
/// Band-limited like every sampled g (see [`History`] for the lag-0 correction it needs in a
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
    let est = (duration / dt_max).ceil() as usize;
    let part = Partition::new(dt_max, v, p.d, est);
    let steps = (duration / part.dt).floor() as usize + 1;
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

/// The convolution kernel of a moving contact (wheel–rail interaction, eq. 2.8 with the
/// Green's matrix): for the receivers x_i of one bay (one receiver for V = 0), lags
/// j = 0..=`lags` (the memory, over which g has decayed) and per window (the full band, then
/// narrowed by 20 % for the error estimate),
///
/// ```text
///   w_n = w_s(x_{i(n)}) + Σ_{j=1}^{lags} (G_ij dt + s_j) f_{n−j} + α_i f_n,
///   α_i = ½ G_i0 dt + c_i + s_0,   w_s(x_i) = P (Σ_{j≥1} (G_ij dt + s_j) + α_i),
/// ```
///
/// for a force P + f(t) with f = 0 before t = 0: w_s is the steady response to the constant
/// force P moving at V (the start in static equilibrium), α_i the instantaneous compliance.
/// c_i = H(x_i, x_i, 0) − Σ_j c_j g_W(x_i, x_i, t_j) dt restores what the band limit and the
/// truncation take from the static compliance (the lag-0 correction of [`history`] at ω = 0,
/// exact for constant forces); the moving part of the tail beyond the memory is what is left
/// out (reported as `tail`). s_j puts the rail's shear step back that the band limit smears
/// over negative lags (`shear_step_taps`; s_j sum to 0 up to round-off).
#[derive(Clone, Debug)]
pub struct Kernel {
    pub dt: f64,
    /// Receiver positions from the sleeper, one bay, m: step n is at receiver
    /// (`first` + n) mod N (the partition repeats every bay).
    pub x: Vec<f64>,
    pub first: usize,
    pub lags: usize,
    /// Per window: `g[w][i][j]` = G_ij, m/(N s) (the band-limited line sums).
    pub g: Vec<Vec<Vec<f64>>>,
    /// Per window: the shear step's change of each lag's weight, m/N (`shear_step_taps`; lag 0
    /// is in α): the convolution weights are G_ij dt + `shear[w][j]`.
    pub shear: [Vec<f64>; 2],
    /// Per window: α_i, m/N.
    pub alpha: Vec<Vec<f64>>,
    /// Per window: Σ_{j≥1} (G_ij dt + shear_j) + α_i = steady moving static compliance at x_i,
    /// m/N.
    pub compliance: Vec<Vec<f64>>,
    /// max |G| over the last 10 % of the memory relative to max |G|.
    pub tail: f64,
    pub window: Window,
    /// The window before the widening ([`Steps::widen`]; the same without): the pair kernels
    /// and the defects' path carry this band, as the contact's own kernel does after its
    /// first [`wide_cycles`].
    pub base: Window,
    /// The lags the wheel–rail stepping reads: built for it ([`Steps::coarse`]), the others
    /// are 0 in `g` here and in the pair kernels; every lag otherwise.
    pub read: CoarseLags,
}

/// How a contact's kernel is discretised ([`kernel_and_plan`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Steps {
    /// Band (and with it the time step) scaled by this (≤ 1).
    pub(crate) scale: f64,
    /// Steps per sample of the band-limited g ([`STEP_REFINE`], 1 for a preview).
    pub(crate) refine: f64,
    /// The kernel's window widened by this (≥ 1, [`WINDOW_WIDEN`]; 1 for a preview) at the
    /// same step, up to [`WIDEN_NYQUIST`] of the step's Nyquist frequency.
    pub(crate) widen: f64,
    /// Stiffness of the contact the kernel carries, N/m (0 if none): the shear step's last
    /// interval ([`STIFF_CONTACT`]).
    pub(crate) contact: f64,
    /// Spacing of the sources summed over the lines at most, m ([`OWN_NODES`]; 0: all).
    pub(crate) nodes: f64,
    /// The kernel is read as the wheel–rail stepping reads it ([`CoarseLags`]): the entries it
    /// skips are not built (0), nor are its pair kernels'.
    pub(crate) coarse: bool,
}

impl Default for Steps {
    fn default() -> Self {
        Steps {
            scale: 1.0,
            refine: STEP_REFINE,
            widen: 1.0,
            contact: 0.0,
            nodes: 0.0,
            coarse: false,
        }
    }
}

/// Bays per block of the wheel–rail stepping's far lags (`interaction::Blocks`): 4 where
/// they leave at least 3/4 of the `lags` far, else none (0; slow wheels, short memories).
pub(crate) fn block_bays(lags: usize, n: usize) -> usize {
    if n == 0 || 16 * n > lags {
        0
    } else {
        4
    }
}

/// Lags over which the coarse lags of [`CoarseLags`] fade in and out (2.7 ms at 80 m/s, 2 kHz).
pub(crate) const BLEND: usize = 64;

/// The reach of the half-band filter the coarse lags meet (`interaction::Lags`), steps.
pub(crate) const HALF_BAND: usize = 31;

/// Every second lag is read from k1 on only where the step's Nyquist frequency is at least
/// this many times the base band's stop (r = [`STEP_REFINE`] = 3; a run whose kernel work
/// lowered r, and a preview, read every lag).
const COARSE_NYQUIST: f64 = 2.9;

/// Which lags of a kernel the wheel–rail stepping reads (`interaction::Lags` sums them): every
/// lag 1 … k1 + [`BLEND`] − 1 and the last [`BLEND`], and every second one, k1 + 2m, from k1 to
/// the memory, the coarse ones fading in over the [`BLEND`] lags after k1 and out over the
/// last [`BLEND`] as the fine ones fade out and in. Beyond the widened window's lags
/// ([`wide_cycles`]) the kernel rows carry only the base band, which the steps sample r times
/// finer than it needs; between the fades only every second lag is read, and a kernel built
/// for it ([`Steps::coarse`]) leaves the other ones out (zero), in its pair kernels too.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseLags {
    /// The memory L, steps.
    pub lags: usize,
    /// The first coarse lag (L + 1: none, every lag read).
    pub k1: usize,
}

impl CoarseLags {
    /// Every lag read.
    pub(crate) fn none(lags: usize) -> Self {
        CoarseLags { lags, k1: lags + 1 }
    }

    /// For a kernel of `n` receivers per bay at step `dt` over `lags`, base band to `f_stop`:
    /// k1 after the widened lags and after the blocks' near lags (`block_bays`) plus the
    /// filter's reach (the filtered history it meets is then all known).
    pub(crate) fn new(n: usize, dt: f64, lags: usize, f_stop: f64) -> Self {
        let near = block_bays(lags, n) * n;
        let k1 = (wide_cycles(n, dt) * n).max(near + HALF_BAND + 1);
        let fine_enough = 1.0 / (2.0 * dt) >= COARSE_NYQUIST * f_stop;
        Self::with(lags, if fine_enough { k1 } else { lags + 1 })
    }

    /// Coarse from k1 on (none where the memory is too short for the fades).
    pub(crate) fn with(lags: usize, k1: usize) -> Self {
        if k1 + 4 * BLEND > lags {
            Self::none(lags)
        } else {
            CoarseLags { lags, k1 }
        }
    }

    /// The number of coarse lags k1 + 2m (0: none).
    pub(crate) fn count(&self) -> usize {
        if self.k1 > self.lags {
            0
        } else {
            (self.lags - self.k1) / 2 + 1
        }
    }

    /// The coarse part's share of lag j: 0 up to k1 and from L on, 1 between the fades.
    pub(crate) fn share(&self, j: usize) -> f64 {
        let fade = |d: usize| 0.5 * (1.0 - (PI * d as f64 / BLEND as f64).cos());
        if self.count() == 0 || j <= self.k1 || j >= self.lags {
            0.0
        } else if j < self.k1 + BLEND {
            fade(j - self.k1)
        } else if j > self.lags - BLEND {
            fade(self.lags - j)
        } else {
            1.0
        }
    }

    /// What lag j weighs in the stepping's sums relative to its own weight: its fine part
    /// 1 − share, and twice its share where it is a coarse lag.
    pub(crate) fn multiplier(&self, j: usize) -> f64 {
        let share = self.share(j);
        let coarse = j >= self.k1 && (j - self.k1).is_multiple_of(2);
        (1.0 - share) + if coarse { 2.0 * share } else { 0.0 }
    }

    /// [`CoarseLags::multiplier`] of every lag 0 … L.
    pub(crate) fn multipliers(&self) -> Vec<f64> {
        (0..=self.lags).map(|j| self.multiplier(j)).collect()
    }

    /// The lags read only every second one, [k1 + BLEND, L − BLEND], if any.
    fn sparse(&self) -> Option<(usize, usize)> {
        // Lazily: without coarse lags the memory may be shorter than a fade.
        (self.count() > 0).then(|| (self.k1 + BLEND, self.lags - BLEND))
    }
}

/// The spacing of the sources a contact's own kernel is summed for over the lines, at most,
/// m: the others are interpolated along the bay cycles' diagonals (see `Thinned`; finer than
/// the pair kernels' [`PAIR_NODES`], as the own kernel is larger and its early lags carry the
/// widened band). At 80 m/s and 2 kHz every second step (6.7 mm), at 100 km/h every fourth:
/// against the direct sums the entries are within 1.6e-6 of the kernel's peak
/// (`thinned_kernel_entries_are_the_direct_sum`); a wheel's force at 80 m/s moves by 0.11 N,
/// a 50 mm flat's 266 kN impact at 100 km/h by 0.16 N.
pub const OWN_NODES: f64 = 0.007;

/// Most receivers × lags × spectral lines of one kernel (about a second of work natively).
pub const MAX_KERNEL_WORK: f64 = 6e8;

/// Kernel steps per sample of the band-limited g (dt = 1/(2 f_stop · r)), where the work
/// allows. Against the node-aligned FE reference (docs/validation.md) the smooth-rail force at
/// 80 m/s, 2 kHz, was 2.4e-2 of the dynamic force off with r = 1 (no shear-step split),
/// 6.5e-3 with the split at r = 2, and with the window widened ([`WINDOW_WIDEN`]) 2.24e-3 …
/// 1.87e-3 at r = 3 and 1.40e-3 at r = 4 (the step's part).
pub const STEP_REFINE: f64 = 3.0;

/// The interaction kernel's window (pass and stop band) widened by this at its step, for the
/// kernel's first [`wide_cycles`] only (see [`Steps::widen`]): the part of the receptance
/// above the band that a band-limited kernel leaves out and that the sleeper-passing sidebands
/// carry back into the band (Hill). Smooth rail at r = 3 against the reference: 5.1e-3 at 1,
/// 1.87e-3 at 2; at most where the rail's transfer is exact (|γ|d ≤ 15, ~8 kHz here).
pub const WINDOW_WIDEN: f64 = 2.0;

/// The widened window's stop frequency at most this fraction of the step's Nyquist frequency.
const WIDEN_NYQUIST: f64 = 0.7;

/// Lags that carry the widened window's part above the base band, s (at least; see
/// [`wide_cycles`]).
pub const WIDE_LAGS: f64 = 0.01;

/// Bay cycles of each receiver's kernel row with the widened window (the rest has the base
/// band): [`WIDE_LAGS`], plus one for the receivers late in their bay. The high band is the
/// sharp early part of g — the shear-wave front and its reflections from the nearest pads —
/// which has died out by then: against the node-aligned FE reference the smooth-rail force was
/// 1.87e-3 of the dynamic force off with the widened window over all lags, 1.86e-3 over 30 ms
/// and 1.83e-3 over 10 ms (80 m/s). The pair kernels carry the base band (low-passed at
/// 1.9 kHz, a coach's four forces moved by 3e-5 … 5e-5 with the widened one).
pub(crate) fn wide_cycles(receivers: usize, dt: f64) -> usize {
    (WIDE_LAGS / (receivers as f64 * dt)).ceil() as usize + 1
}

/// Decay rate a of the shear step s(τ) = Y∞ e^{−aτ} taken out of the band limit, 1/s (at
/// least 40/memory, so that s has decayed within the memory). Slower is smoother: the rest
/// g − s then bends less at τ = 0 and leaks less (a = 500, 1000, 3000 s⁻¹: 1.7e-3, 1.9e-3,
/// 2.4e-3 of the carrier at worst in the linear-limit check, 0.5–1.9 kHz).
pub const SHEAR_STEP_DECAY: f64 = 500.0;

/// Largest k_c Y∞ dt (k_c the contact stiffness, Y∞ the shear step) for which the shear
/// step's last interval is integrated with the one-sided cubic; above it linearly. A wheel
/// pressed by its contact spring onto the rail's shear impedance relaxes at the rate k_c Y∞,
/// and the one-sided cubic (the weights of Adams–Moulton's fourth order) is stable only for
/// small rate × step: the wheel rolling at 0.5 m/s with a 500 Hz band (k_c Y∞ dt = 1.7 and
/// 2.7) went unstable with it, not with the linear rule; at 2 kHz k_c Y∞ dt is 0.4–0.5.
/// Margin for impacts, whose contact stiffness grows as F^{1/3}.
pub const STIFF_CONTACT: f64 = 0.9;

/// The moving-contact kernel for speed V ≥ 0 from x0, memory `memory` s, resolving `f_band` Hz.
pub fn moving_kernel(
    p: &Params,
    v: f64,
    x0: f64,
    memory: f64,
    f_band: f64,
) -> Result<Kernel, Error> {
    kernel_and_plan(p, v, x0, memory, f_band, None).map(|(k, _)| k)
}

/// [`moving_kernel`] and the plan it was built on (the interaction's defects reuse its solved
/// spectrum).
///
/// `alone` = Some(steps): the band (and with it the time step) scaled by s = `steps.scale` ≤ 1
/// and no separate error window (both window entries of the kernel are that band, the second
/// costs nothing): the interaction's run (s = 1) and the consistent coarser one its error figure compares with
/// (s = [`crate::green::NARROW`]).
pub(crate) fn kernel_and_plan(
    p: &Params,
    v: f64,
    x0: f64,
    memory: f64,
    f_band: f64,
    alone: Option<Steps>,
) -> Result<(Kernel, Plan), Error> {
    let Steps {
        refine,
        widen,
        contact,
        nodes,
        coarse,
        ..
    } = alone.unwrap_or_default();
    let alone = alone.map(|s| s.scale);
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    check_speed(v)?;
    check_band(f_band)?;
    if !(memory.is_finite() && (0.01..=2.0).contains(&memory)) {
        return Err(Error::input(
            "memory",
            format!("{memory} s must be in [0.01, 2] s (the time over which the track's Green's function decays)"),
        ));
    }
    crate::grid::check_positions(&[x0], "x0")?;
    let base = Window::for_load(f_band, v, p.d, memory);
    // Period P of the sampled g: T + max(T/4, 30 ms), T the memory. The lines alias g(t + P)
    // onto the lags t ≤ T; that part of g lies at least 30 ms beyond the memory's own cut,
    // so it is smaller than what the truncation leaves out (reported as `tail`; the standard
    // track's g halves every ~20 ms there: tail 6.7e-3, 2.5e-3, 1.2e-3, 5.8e-4, 2.8e-4 at
    // T = 0.04 … 0.12 s at 80 m/s). At the default 0.12 s that is 0.15 s, 17 % fewer lines
    // than the 1.5 T before.
    let window = Window {
        df: 1.0 / (memory + (0.25 * memory).max(0.03)),
        ..base
    };
    // The widening, from the full band (the same for the error figure's narrowed run): at most
    // where the rail's transfer is exact, and at most 0.7 of the step's Nyquist frequency.
    let mut reach = widen.max(1.0);
    while reach > 1.0 && !rail_transfer_exact(p, reach * window.f_stop) {
        reach = (reach * 0.95).max(1.0);
    }
    let full = window;
    let window = alone.map_or(window, |s| window.narrowed(s));
    // Steps of 1/(2 f_stop · r), r = STEP_REFINE where the work allows (at least 1): a force
    // linear over a step and the cubic quadrature of the shear step (`shear_step_taps`) carry
    // O((ω dt)²) and O((ω dt)⁴) errors, 1.6 rad at 2 kHz with r = 1. The work (receivers ×
    // lags × lines) is that of the full band, so that both runs have the same r and widening.
    let plan_steps = |r: f64, win: &Window| {
        let x = reach.min(WIDEN_NYQUIST * r).max(1.0);
        // Force a periodic partition (per_bay) for every V > 0, however slow.
        let part = Partition::new(win.dt_max() / r, v, p.d, usize::MAX / 4);
        let lags = (memory / part.dt).floor() as usize;
        let receivers = part.per_bay.unwrap_or(1);
        let cycles = wide_cycles(receivers, part.dt);
        // Receivers × lags × lines: the base band over the memory, the widening's part over
        // its cycles.
        let base = (win.f_stop / win.df).ceil();
        let extra = ((x - 1.0) * win.f_stop / win.df).ceil();
        let wide_lags = (cycles * receivers).min(lags + 1);
        let work = receivers as f64 * ((lags + 1) as f64 * base + wide_lags as f64 * extra);
        (part, lags, receivers, work, x, cycles)
    };
    let mut r = refine;
    for _ in 0..8 {
        let work = plan_steps(r, &full).3;
        if work <= MAX_KERNEL_WORK || r <= 1.0 {
            break;
        }
        // The work grows as r².
        r = (r * (MAX_KERNEL_WORK / work).sqrt() * 0.98).max(1.0);
    }
    let (part, lags, receivers, work, x, cycles) = plan_steps(r, &window);
    if plan_steps(r, &full).3 > MAX_KERNEL_WORK {
        return Err(Error::input(
            "speed",
            format!(
                "at V = {v} m/s the wheel crosses a bay in {receivers} steps of {:.3e} s: the kernel needs {work:.2e} operations (at most {MAX_KERNEL_WORK:.0e}); raise the speed, lower --band or --memory",
                part.dt
            ),
        ));
    }
    let base = window;
    let window = window.narrowed(x);
    let short = (x > 1.0).then_some(Short { base, cycles });
    let plan = Plan::new(p, window)?;
    let (spectrum, narrow) = (&plan.spectrum, plan.narrow);
    let dt = part.dt;
    // Receivers by local position from the sleeper, l_s = r0' + s·ds, s < N, r0' = r0 mod ds:
    // all in one bay; step n is at receiver (first + n) mod N.
    let ds = v * dt;
    let (_, r0) = split(x0, p.d);
    let (rstart, first) = if v > 0.0 {
        let s = (r0 / ds + 1e-9).floor();
        (r0 - s * ds, s as usize % receivers)
    } else {
        (r0, 0)
    };
    let locals: Vec<f64> = (0..receivers).map(|s| rstart + s as f64 * ds).collect();
    let narrow = if alone.is_some() { window } else { narrow };
    let wins = [window, narrow];
    let thin = if v > 0.0 {
        Thinned::every(nodes, ds)
    } else {
        1
    };
    let read = if coarse && v > 0.0 {
        CoarseLags::new(receivers, dt, lags, base.f_stop)
    } else {
        CoarseLags::none(lags)
    };
    let (g, hxx) = kernel_matrix(spectrum, &wins, &locals, part, read, v > 0.0, short, thin);
    // The shear step taken out of the band limit and put back exactly (`shear_step_taps`).
    let decay = SHEAR_STEP_DECAY.max(40.0 / memory);
    let y_inf = crate::rail::shear_step(p);
    let cubic = contact * y_inf * dt <= STIFF_CONTACT;
    let taps = |win: &Window| shear_step_taps(spectrum, win, y_inf, decay, dt, lags, cubic);
    let full = taps(&wins[0]);
    // The interaction's kernels carry one window twice (`alone`).
    let other = if wins[1] == wins[0] {
        full.clone()
    } else {
        taps(&wins[1])
    };
    let (lag0, shear) = ([full.0, other.0], [full.1, other.1]);
    let q0 = Frequency::new(p, 0.0)?;
    let (mut alpha, mut compliance) = (vec![vec![]; 2], vec![vec![]; 2]);
    let weighs = read.multipliers();
    for w in 0..2 {
        for (i, &xi) in locals.iter().enumerate() {
            let c = q0.driving_point(xi)?.re - hxx[w][i];
            let a = 0.5 * g[w][i][0] * dt + c + lag0[w];
            alpha[w].push(a);
            // As the stepping weighs the lags (every one unless built for the coarse lags).
            let sum: f64 = g[w][i][1..]
                .iter()
                .zip(&shear[w][1..])
                .enumerate()
                .map(|(j, (g, s))| (g * dt + s) * weighs[j + 1])
                .sum();
            compliance[w].push(sum + a);
        }
    }
    let x = locals;
    let peak = g[0].iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    let from = lags - lags / 10;
    let last = g[0]
        .iter()
        .flat_map(|r| &r[from..])
        .fold(0.0f64, |a, b| a.max(b.abs()));
    if !(peak.is_finite() && alpha.iter().flatten().all(|a| a.is_finite() && *a > 0.0)) {
        return Err(Error::param(
            "model",
            "the track's Green's function is not bounded and decaying (an undamped resonance?)",
        ));
    }
    let kernel = Kernel {
        dt,
        x,
        first,
        lags,
        g,
        shear,
        alpha,
        compliance,
        tail: if peak > 0.0 { last / peak } else { 0.0 },
        window,
        base: short.map_or(window, |sh| sh.base),
        read,
    };
    Ok((kernel, plan))
}

/// The shear step of the rail at the contact, out of the band limit. A Timoshenko rail answers
/// an impulse at the loading point at once with its shear wave: g(x, x, 0⁺) = Y∞
/// ([`crate::rail::shear_step`]), for a moving contact too (the wave outruns the wheel).
/// Band-limited, that step rings to negative lags, which a causal convolution never sees; α
/// restores the lost part at ω = 0 only, so the driving point's kernel was 4–18 % of |H| off
/// at 1–2 kHz (V = 0, 2 kHz band). So the step s(τ) = Y∞ e^{−aτ} (S = Y∞/(iΩ + a)) is
/// subtracted from every line of the kernel and added back as exact quadrature weights h_j of
/// ∫₀^∞ s(τ) f(t_n − τ) dτ for the force interpolated by cubics through the four samples
/// around each step; for the step ending now, by the cubic through the four latest samples if
/// `cubic_last`, else linearly (that one-sided cubic is not A-stable: see
/// [`STIFF_CONTACT`]). What is left, g − s, is continuous at τ = 0. Returns the change of the lag-0 weight (m/N) and of each lag's
/// weight G_ij dt (m/N; index 0 unused): h_j − s_W(t_j) dt for j ≥ 1, and at lag 0 h_0 minus
/// the band-limited s's own α (½ s_W(0) dt + S(0) − Σ_j c_j s_W(t_j) dt), so the static
/// compliance is the same as without the split up to the quadrature's round-off.
fn shear_step_taps(
    spectrum: &Spectrum,
    win: &Window,
    y_inf: f64,
    a: f64,
    dt: f64,
    lags: usize,
    cubic_last: bool,
) -> (f64, Vec<f64>) {
    // s_W(t_j) = Σ_k w_k Re[S(Ω_k) e^{iΩ_k t_j}]: the band-limited step, as the kernel has it.
    let mut sw = vec![0.0; lags + 1];
    for line in &spectrum.lines {
        let wk = win.w(line.k);
        if wk == 0.0 {
            continue;
        }
        let mut z = C64::new(y_inf * wk, 0.0) / C64::new(a, line.om);
        let step = C64::from_polar(1.0, line.om * dt);
        for v in sw.iter_mut() {
            *v += z.re;
            z *= step;
        }
    }
    let trapezoid = (sw.iter().sum::<f64>() - 0.5 * sw[0]) * dt;
    let alpha_s = 0.5 * sw[0] * dt + y_inf / a - trapezoid;
    // ∫ over each step [j, j + 1] (in steps) of s × the cubic through samples lo … lo + 3,
    // by 8-point Gauss–Legendre (exact to round-off for the smooth s).
    const GAUSS: [(f64, f64); 8] = [
        (0.019_855_071_751_231_9, 0.050_614_268_145_188_1),
        (0.101_666_761_293_186_6, 0.111_190_517_226_687_2),
        (0.237_233_795_041_835_5, 0.156_853_322_938_943_6),
        (0.408_282_678_752_175, 0.181_341_891_689_181),
        (0.591_717_321_247_825, 0.181_341_891_689_181),
        (0.762_766_204_958_164_5, 0.156_853_322_938_943_6),
        (0.898_333_238_706_813_4, 0.111_190_517_226_687_2),
        (0.980_144_928_248_768_1, 0.050_614_268_145_188_1),
    ];
    let mut h = vec![0.0; lags + 1];
    // Steps until s < 1e-18 Y∞ (e^{−41}).
    let reach = ((41.0 / (a * dt)).ceil() as usize).min(lags);
    for j in 0..reach {
        let (lo, nn) = if j == 0 {
            (0, if cubic_last { 4 } else { 2 })
        } else {
            (j.saturating_sub(1).min(lags - 3), 4)
        };
        for &(u, wq) in &GAUSS {
            let lag = j as f64 + u;
            let sv = y_inf * (-a * lag * dt).exp() * wq * dt;
            for m in 0..nn {
                let mut l = 1.0;
                for q in (0..nn).filter(|&q| q != m) {
                    l *= (lag - (lo + q) as f64) / (m as f64 - q as f64);
                }
                h[lo + m] += sv * l;
            }
        }
    }
    let taps = (0..=lags)
        .map(|j| if j == 0 { 0.0 } else { h[j] - sw[j] * dt })
        .collect();
    (h[0] - alpha_s, taps)
}

/// G_ij = Σ_k w_k Re[H_k(x_i, x_i − V t_j) e^{iΩ_k t_j}] for receivers at the local positions
/// l_i (one bay, step ds apart), per window, and Σ_j c_j g_W(l_i, l_i, t_j) dt (trapezoid,
/// c_0 = ½) of the stationary driving point, for the lag-0 correction.
///
/// With the source s = (i − j) mod N steps along the bay and m bays back, j = i − s + mN, so
/// H_k e^{iΩ_k t_j} = [ρ_k(s) e^{−iΩ_k s dt}] · [R_k e^{iΩ_k N dt}]^m · [a_k(i) e^{iΩ_k i dt}]
/// (ρ the left row, R = R_L⁻¹ the bay step, a the left amplitude, [`Frequency::left_row`]):
/// for each m one real matrix product (sources × receivers) over the lines, rows and
/// amplitudes computed once per line. For a standing load (`moving` false) the source stays
/// at the receiver: N = 1 and the cycle is one step without a bay step.
#[allow(clippy::too_many_arguments)]
fn kernel_matrix(
    spectrum: &Spectrum,
    wins: &[Window; 2],
    locals: &[f64],
    part: Partition,
    read: CoarseLags,
    moving: bool,
    short: Option<Short>,
    thin: usize,
) -> (Vec<Vec<Vec<f64>>>, Vec<Vec<f64>>) {
    let n = locals.len();
    let lags = read.lags;
    let own = Target::new((0, lags), 0).reading(read, 1, 0);
    let weights = Weights { wins: *wins, short };
    let (gm, hsum) = path_sums(spectrum, weights, locals, part, &[own], moving, 1.0, thin);
    let rows = |gw: &[nalgebra::DMatrix<f64>]| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| (0..=lags).map(|j| path_entry(gw, i, j)).collect())
            .collect()
    };
    let full = rows(&gm[0][0]);
    // The narrow window's (the full one's where they are the same window).
    let narrow = if wins[1] != wins[0] {
        rows(&gm[0][1])
    } else {
        full.clone()
    };
    (vec![full, narrow], hsum)
}

/// The kernel between two contacts on one path, both at V (wheels of a train): the source
/// contact `steps` steps of V·dt behind the receiving one (ahead if negative),
///
/// ```text
///   G_ij = Σ_k w_k Re[H_k(x_i, x_i − (j + steps)·V dt) e^{iΩ_k t_j}],   j = 0 … lags,
/// ```
///
/// on the receivers and lags of the contact's own [`Kernel`] (rows and amplitudes once per
/// line, one product per bay cycle, as there). While the source is still ahead of the
/// receiver (j < −steps) H(x, x + L) = H(x + L, x) (the receptance is symmetric) is the
/// same machinery with the phase reversed, read at the receiver L further on.
#[derive(Clone, Debug)]
pub(crate) struct PairKernel {
    /// `g[i][j]`, m/(N s).
    pub(crate) g: Vec<Vec<f64>>,
    /// c_i = H(x_i, x_i − D, 0) − Σ_j c_j g_W(x_i, x_i − D, t_j) dt (trapezoid, D = steps·V dt):
    /// the static transfer compliance that the band limit and the memory leave out, m/N.
    pub(crate) c: Vec<f64>,
    /// Σ_j c_j G_ij dt + c_i: the steady deflection at x_i per newton of the source, m/N.
    pub(crate) compliance: Vec<f64>,
    /// max |G| relative to max |G| of the contact's own kernel.
    pub(crate) peak: f64,
}

/// The spacing of the sources a pair kernel is summed for over the lines, at most, m (the
/// others interpolated along the diagonals, see `Thinned`). At 80 m/s and a 2 kHz band that
/// is every third step (10 mm): a third of the products. Against the direct sums the entries
/// move by at most 1e-6 of the contact's own kernel's peak
/// (`thinned_pair_kernels_at_the_default_band_are_the_direct_sum`), a coach's forces by
/// 0.05 N (1e-6 of its wheel load).
pub(crate) const PAIR_NODES: f64 = 0.012;

/// The pair kernels for sources `steps` steps behind the receiving contact (each ahead if
/// negative), in one pass over the lines (see [`path_sums`]).
pub(crate) fn pair_kernels(
    p: &Params,
    k: &Kernel,
    plan: &Plan,
    steps: &[i64],
) -> Result<Vec<PairKernel>, Error> {
    let ds = if k.x.len() > 1 { k.x[1] - k.x[0] } else { p.d };
    pair_kernels_thinned(p, k, plan, steps, Thinned::every(PAIR_NODES, ds))
}

/// [`pair_kernels`] with every `thin`-th source summed (1: all of them).
fn pair_kernels_thinned(
    p: &Params,
    k: &Kernel,
    plan: &Plan,
    steps: &[i64],
    thin: usize,
) -> Result<Vec<PairKernel>, Error> {
    let p = &p.for_time_domain();
    let n = k.x.len();
    let lags = k.lags;
    let wins = [k.base, k.base];
    let part = Partition {
        dt: k.dt,
        per_bay: Some(n),
    };
    let spectrum = &plan.spectrum;
    // The parts of each pair: (pair, target) with the source behind (σ = 1: behind, or ahead
    // but already passed) and ahead (σ = −1).
    let (mut behind, mut ahead) = (Vec::new(), Vec::new());
    for (pair, &st) in steps.iter().enumerate() {
        let a = (-st).max(0) as usize; // steps the source starts ahead
        if st >= 0 {
            let sh = st as usize;
            let range = (sh, lags + sh);
            let target = Target::new(range, st).reading(k.read, 1, st);
            behind.push((pair, target));
        } else {
            if lags >= a {
                let range = (0, lags - a);
                let target = Target::new(range, st).reading(k.read, 1, st);
                behind.push((pair, target));
            }
            let range = (a.saturating_sub(lags).max(1), a);
            ahead.push((pair, Target::new(range, st).reading(k.read, -1, a as i64)));
        }
    }
    let mut g = vec![vec![vec![0.0; lags + 1]; n]; steps.len()];
    for (parts, sigma) in [(&behind, 1.0), (&ahead, -1.0)] {
        if parts.is_empty() {
            continue;
        }
        let targets: Vec<Target> = parts.iter().map(|(_, t)| *t).collect();
        let weights = Weights { wins, short: None };
        let (gm, _) = path_sums(spectrum, weights, &k.x, part, &targets, true, sigma, thin);
        for ((pair, t), gt) in parts.iter().zip(&gm) {
            let (st, gp) = (steps[*pair], &mut g[*pair]);
            let a = (-st).max(0) as usize;
            for (i, row) in gp.iter_mut().enumerate() {
                if sigma < 0.0 {
                    // While the source is still ahead: H(x, x + L) = H(x + L, x), read at
                    // the receiver L further on.
                    for (j, v) in row.iter_mut().enumerate().take(a) {
                        let back = a - j;
                        *v = path_entry(&gt[0], (i + back) % n, back);
                    }
                } else if st >= 0 {
                    for (j, v) in row.iter_mut().enumerate() {
                        *v = path_entry(&gt[0], i, j + t.range.0);
                    }
                } else {
                    for (j, v) in row.iter_mut().enumerate().skip(a) {
                        *v = path_entry(&gt[0], i, j - a);
                    }
                }
            }
        }
    }
    // The static correction, as the contact's own α (the lag-0 correction at ω = 0): the
    // stationary transfer H(x_i, x_i − D) per line from the left rows and amplitudes at the
    // bay's receivers (the one ahead is the receiver: the receptance is symmetric).
    let ds = if n > 1 { k.x[1] - k.x[0] } else { p.d };
    let q0 = Frequency::new(p, 0.0)?;
    // Receiver r, source s = r − far steps along the path, m = ⌊far/n⌋ or one more bays back
    // (the two powers of the bay step once per line).
    let transfer = |st: i64, q: &Frequency, waves: &[([C64; 2], [C64; 2])]| -> Vec<C64> {
        let far = st.unsigned_abs() as usize;
        let m0 = far / n;
        let powers = [
            crate::periodic::mat_pow(q.left_step(), m0 as u64),
            crate::periodic::mat_pow(q.left_step(), m0 as u64 + 1),
        ];
        (0..n)
            .map(|i| {
                let (r, s) = if st >= 0 {
                    (i, (i + n * far - far) % n)
                } else {
                    ((i + far) % n, i)
                };
                let m = (far + s - r) / n;
                let a = mul_col(&powers[m - m0], waves[r].1);
                waves[s].0[0] * a[0] + waves[s].0[1] * a[1]
            })
            .collect()
    };
    let mut sums = vec![vec![0.0; n]; steps.len()];
    for line in &spectrum.lines {
        let waves = local_waves(&line.q, &k.x, ds);
        let ks = trapezoid_phasor_sum(line.om, k.dt, lags as f64) * k.base.w(line.k);
        for (sum, &st) in sums.iter_mut().zip(steps) {
            for (acc, h) in sum.iter_mut().zip(transfer(st, &line.q, &waves)) {
                *acc += (h * ks).re;
            }
        }
    }
    let waves0 = local_waves(&q0, &k.x, ds);
    let own = k.g[0].iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let weighs = k.read.multipliers();
    let mut out = Vec::with_capacity(steps.len());
    for ((g, sum), &st) in g.into_iter().zip(&sums).zip(steps) {
        let c: Vec<f64> = transfer(st, &q0, &waves0)
            .iter()
            .zip(sum)
            .map(|(h, s)| h.re - s)
            .collect();
        if !c.iter().all(|c| c.is_finite()) {
            return Err(Error::param(
                "model",
                "a pair kernel of the wheels is not finite",
            ));
        }
        // As the stepping weighs the lags (every one unless built for the coarse lags).
        let compliance = g
            .iter()
            .zip(&c)
            .map(|(row, ci)| {
                let sum: f64 = match k.read.count() {
                    0 => row.iter().sum(),
                    _ => row.iter().zip(&weighs).map(|(g, w)| g * w).sum(),
                };
                (sum - 0.5 * row[0]) * k.dt + ci
            })
            .collect();
        let peak = g.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())) / own;
        out.push(PairKernel {
            g,
            c,
            compliance,
            peak,
        });
    }
    Ok(out)
}

/// The left row ρ and left amplitude a ([`Frequency::left_row`]) at local positions
/// `locals` (ds apart) of one line, by the rail's transfer recurrence.
fn local_waves(q: &Frequency, locals: &[f64], ds: f64) -> Vec<([C64; 2], [C64; 2])> {
    let ts = q.rail.transfer(ds);
    let mut tr = q.rail.transfer_row(locals[0]);
    (0..locals.len())
        .map(|s| {
            if s > 0 {
                tr = row_times(tr, &ts);
            }
            (q.left_row(tr), q.left_amplitude_at(tr))
        })
        .collect()
}

/// Entry J (source J steps back along the path) of receiver i of [`path_sums`]' blocks.
fn path_entry(gw: &[nalgebra::DMatrix<f64>], i: usize, j: usize) -> f64 {
    let n = gw[gw.len() - 1].ncols();
    // j = i − s + m·n with 0 ≤ s < n.
    let s = (i as i64 - j as i64).rem_euclid(n as i64);
    let m = ((j as i64 - i as i64 + s) / n as i64) as usize;
    gw[m][(s as usize, i)]
}

/// Per window, per bay cycle: the blocks of [`path_sums`] (sources × receivers).
type Blocks = Vec<Vec<nalgebra::DMatrix<f64>>>;

/// One set of sums of [`path_sums`]: sources J ∈ `range` = [jlo, jhi] steps back along the
/// path, phase shift `shift` steps.
#[derive(Clone, Copy, Debug)]
struct Target {
    range: (usize, usize),
    shift: i64,
    /// [Jlo, Jhi] and a residue: there only the J ≡ residue (mod 2) are read (and built).
    sparse: Option<(usize, usize, usize)>,
}

impl Target {
    fn new(range: (usize, usize), shift: i64) -> Self {
        Target {
            range,
            shift,
            sparse: None,
        }
    }

    /// The target whose kernel lag j is its J = `dir`·j + `off` (dir ±1), read as `read`
    /// reads the lags: J ≡ k1·dir + off where only the coarse lags are.
    fn reading(self, read: CoarseLags, dir: i64, off: i64) -> Self {
        let Some((lo, hi)) = read.sparse() else {
            return self;
        };
        let (a, b) = (dir * lo as i64 + off, dir * hi as i64 + off);
        let (a, b) = (
            a.min(b).max(self.range.0 as i64),
            a.max(b).min(self.range.1 as i64),
        );
        let residue = (dir * read.k1 as i64 + off).rem_euclid(2) as usize;
        Target {
            sparse: (a <= b).then_some((a as usize, b as usize, residue)),
            ..self
        }
    }

    /// In bay cycle m (J = i − s + m·N, N receivers) only the J ≡ residue are read: every J
    /// of the cycle lies in the sparse range.
    fn half(&self, m: usize, n: usize) -> Option<usize> {
        let (lo, hi, residue) = self.sparse?;
        (m * n + 1 >= lo + n && m * n + n - 1 <= hi).then_some(residue)
    }
}

/// The line weights of [`path_sums`]: two windows, and the first one's widening for early
/// lags only.
#[derive(Clone, Copy, Debug)]
struct Weights {
    wins: [Window; 2],
    short: Option<Short>,
}

/// A widened window's part above its base for early lags only: the wide weights for the first
/// `cycles` bay cycles of each receiver, the `base` window's after.
#[derive(Clone, Copy, Debug)]
struct Short {
    base: Window,
    cycles: usize,
}

/// The sums behind [`kernel_matrix`] and [`pair_kernels`], per target (sources J ∈ its range
/// steps back along the path, its shift):
/// Σ_k w_k Re[H_k(l_i, l_i − J·ds) e^{iσΩ_k J dt} e^{−iΩ_k shift dt}] per window, as blocks
/// per bay cycle m (sources × receivers; read with [`path_entry`]). σ = 1, shift 0 is the
/// moving contact's own kernel; the pair kernels of several contacts on one path take their
/// step offset as the shift and σ = −1 where the source is ahead (by reciprocity). The targets
/// share one pass over the lines: the rows, the amplitudes and their march over the bay cycles
/// are the same for all of them; a shift is a phase per line on the rows (U_t = U e^{−iΩ shift
/// dt}), so each target costs only its own products. Also Σ_j c_j g_W(l_i, l_i, t_j) dt over
/// the first target's lags (the stationary driving point, for the lag-0 correction).
// The window index picks each target's blocks and its weights.
#[allow(clippy::needless_range_loop, clippy::too_many_arguments)]
fn path_sums(
    spectrum: &Spectrum,
    weights: Weights,
    locals: &[f64],
    part: Partition,
    targets: &[Target],
    moving: bool,
    sigma: f64,
    thin: usize,
) -> (Vec<Blocks>, Vec<Vec<f64>>) {
    use nalgebra::DMatrix;
    let Weights { wins, short } = weights;
    const BLOCK: usize = 128;
    let n = locals.len();
    // The sources summed: all, or every `thin`-th and the last (the rest by interpolation
    // along the diagonals, see `Thinned`).
    let thinned = Thinned::new(n, thin);
    let ns = thinned.rows.len();
    // The summed sources (their places in `thinned.rows`) and the receivers by parity, for the
    // cycles read every second lag (`Target::half`).
    let any_half = targets.iter().any(|t| t.sparse.is_some());
    let par_rows: [Vec<usize>; 2] =
        [0, 1].map(|p| (0..ns).filter(|&k| thinned.rows[k] % 2 == p).collect());
    let par_cols: [Vec<usize>; 2] = [0, 1].map(|p| (0..n).filter(|&i| i % 2 == p).collect());
    // A second window that is the first one gets no blocks (its callers read the first's).
    let narrow_any = wins[1] != wins[0];
    let dt = part.dt;
    let ds = if n > 1 { locals[1] - locals[0] } else { 0.0 };
    // Per target: its first bay cycle with a source J ≥ jlo (far pairs start late) and its
    // number of cycles.
    let first: Vec<usize> = targets
        .iter()
        .map(|t| (t.range.0 + 1).saturating_sub(n).div_ceil(n))
        .collect();
    let cycles: Vec<usize> = targets.iter().map(|t| t.range.1.div_ceil(n) + 1).collect();
    let m_first = first.iter().copied().min().unwrap_or(0);
    let m_end = cycles.iter().copied().max().unwrap_or(0);
    // Per target, window and cycle: the summed source rows (and, thinned, the first and
    // last receivers' columns for all sources: the diagonals' ends).
    let zeros = || -> (Vec<Blocks>, Vec<Blocks>, Vec<Vec<f64>>) {
        let blocks = |rows: usize, cols: usize| -> Vec<Blocks> {
            cycles
                .iter()
                .enumerate()
                .map(|(t, &c)| {
                    (0..2)
                        .map(|which| {
                            // None before the target's first cycle (a far pair's would be most),
                            // and none for a second window that is the first.
                            let none = |m: usize| m < first[t] || (which == 1 && !narrow_any);
                            (0..c)
                                .map(|m| DMatrix::zeros(if none(m) { 0 } else { rows }, cols))
                                .collect()
                        })
                        .collect()
                })
                .collect()
        };
        let ends = if thin > 1 {
            blocks(n, thinned.cols.len())
        } else {
            Vec::new()
        };
        (blocks(ns, n), ends, vec![vec![0.0; n]; 2])
    };
    let hsum_lags = targets.first().map_or(0, |t| t.range.1) as f64;
    let lines: Vec<&Line> = spectrum.lines.iter().collect();
    let blocks: Vec<&[&Line]> = lines.chunks(BLOCK).collect();
    // Cycles a block runs: all, or only the widened ones where the base window is zero.
    let m_wide = short.map_or(usize::MAX, |sh| sh.cycles);
    let block_cycles = |block: &[&Line]| -> usize {
        let base_zero = block.iter().all(|l| match short {
            Some(sh) => sh.base.w(l.k) == 0.0,
            None => wins[0].w(l.k) == 0.0,
        });
        if base_zero {
            m_end.min(m_wide)
        } else {
            m_end
        }
    };
    // The sums over the blocks of one group of blocks.
    let sum_group = |group: &[usize]| -> (Vec<Blocks>, Vec<Blocks>, Vec<Vec<f64>>) {
        let (mut gm, mut ge, mut hsum) = zeros();
        // Per target, window and cycle read every second lag (else empty): the sums of the
        // sources of parity p with the receivers they meet ([`Target::half`]), put into the
        // blocks at the end (the same sums the blocks would get, in the same order).
        let mut halves: Vec<Vec<Vec<[DMatrix<f64>; 2]>>> = targets
            .iter()
            .enumerate()
            .map(|(t, target)| {
                (0..2)
                    .map(|which| {
                        (0..cycles[t])
                            .map(|m| {
                                [0, 1].map(|p| match target.half(m, n) {
                                    Some(res) if gm[t][which][m].nrows() > 0 => DMatrix::zeros(
                                        par_rows[p].len(),
                                        par_cols[(p + res + m * n) % 2].len(),
                                    ),
                                    _ => DMatrix::zeros(0, 0),
                                })
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        for block in group.iter().map(|&b| blocks[b]) {
            let nb = block.len();
            let wf: Vec<f64> = block.iter().map(|l| wins[0].w(l.k)).collect();
            // The weights from cycle `short.cycles` on (the base window's; all of them without).
            let wl: Vec<f64> = match short {
                Some(sh) => block.iter().map(|l| sh.base.w(l.k)).collect(),
                None => wf.clone(),
            };
            let m_stop = block_cycles(block);
            let dw: Vec<f64> = block
                .iter()
                .zip(&wf)
                .map(|(l, w)| wins[1].w(l.k) - w)
                .collect();
            let narrow_differs = dw.iter().any(|w| *w != 0.0);
            if !narrow_differs && wf.iter().all(|w| *w == 0.0) {
                continue; // a block beyond the windows (a pair kernel's base band)
            }
            // U: sources × [Re | Im] of the 2 components per line; state of the amplitudes.
            let mut um = DMatrix::<f64>::zeros(n, 4 * nb);
            let mut amp = vec![[C64::new(0.0, 0.0); 2]; n * nb];
            let mut steps = Vec::with_capacity(nb);
            for (kk, line) in block.iter().enumerate() {
                let (om, q) = (line.om, &line.q);
                let ks = trapezoid_phasor_sum(om, dt, hsum_lags);
                for (s, &(ro, a)) in local_waves(q, locals, ds).iter().enumerate() {
                    let h0 = ro[0] * a[0] + ro[1] * a[1];
                    let h = h0 * ks;
                    // Receiver s has the wide weights up to lag s + (cycles − 1)·n.
                    let wide = match short {
                        Some(sh) => {
                            let last = (s + (sh.cycles - 1) * n) as f64;
                            (h0 * trapezoid_phasor_sum(om, dt, last.min(hsum_lags))).re
                                * (wf[kk] - wl[kk])
                        }
                        None => 0.0,
                    };
                    hsum[0][s] += wl[kk] * h.re + wide;
                    hsum[1][s] += (wl[kk] + dw[kk]) * h.re + wide;
                    let ph = C64::from_polar(1.0, sigma * om * s as f64 * dt);
                    for c in 0..2 {
                        let u = ro[c] * ph.conj();
                        um[(s, 2 * kk + c)] = u.re;
                        um[(s, 2 * nb + 2 * kk + c)] = u.im;
                    }
                    amp[s * nb + kk] = [a[0] * ph, a[1] * ph];
                }
                let cyc = C64::from_polar(1.0, sigma * om * n as f64 * dt);
                let step = if moving {
                    q.left_step() * cyc
                } else {
                    crate::rail::M2::identity() * cyc
                };
                steps.push(step);
            }
            // Each target's rows: U with its shift's phase per line (the same U for shift 0).
            let ut_all: Vec<DMatrix<f64>> = targets
                .iter()
                .map(|t| {
                    let mut u = um.clone();
                    if t.shift != 0 {
                        for (kk, line) in block.iter().enumerate() {
                            let ph = C64::from_polar(1.0, -line.om * t.shift as f64 * dt);
                            for c in 0..2 {
                                let (re, im) = (2 * kk + c, 2 * nb + 2 * kk + c);
                                for s in 0..n {
                                    let v = C64::new(um[(s, re)], um[(s, im)]) * ph;
                                    u[(s, re)] = v.re;
                                    u[(s, im)] = v.im;
                                }
                            }
                        }
                    }
                    u
                })
                .collect();
            // The summed sources' rows of each (all of them unthinned).
            let ut: Vec<DMatrix<f64>> = if thin > 1 {
                ut_all
                    .iter()
                    .map(|u| u.select_rows(&thinned.rows))
                    .collect()
            } else {
                Vec::new()
            };
            let ut = if thin > 1 { &ut } else { &ut_all };
            // Where a cycle is read only every second lag: each target's summed rows by their
            // source's parity.
            let ut_par: Vec<[DMatrix<f64>; 2]> = if any_half {
                ut.iter()
                    .map(|u| [0, 1].map(|p| u.select_rows(&par_rows[p])))
                    .collect()
            } else {
                Vec::new()
            };
            // Cycles where no target has a source add nothing (before the first one's, and
            // between far pairs): the amplitudes jump over them.
            let jump = |amp: &mut [[C64; 2]], by: usize| {
                for (kk, step) in steps.iter().enumerate() {
                    let power = crate::periodic::mat_pow(step, by as u64);
                    for i in 0..n {
                        amp[i * nb + kk] = mul_col(&power, amp[i * nb + kk]);
                    }
                }
            };
            let active = |m: usize| (0..targets.len()).any(|t| first[t] <= m && m < cycles[t]);
            if m_first > 0 {
                jump(&mut amp, m_first);
            }
            let mut bm = DMatrix::<f64>::zeros(4 * nb, n);
            let mut m = m_first;
            while m < m_stop {
                if !active(m) {
                    let next = (m..m_end).find(|&k| active(k)).unwrap_or(m_end);
                    jump(&mut amp, next - m);
                    m = next;
                    continue;
                }
                for which in 0..2 {
                    if which == 1 && !narrow_differs {
                        continue;
                    }
                    let wts = match which {
                        0 if m < m_wide => &wf,
                        0 => &wl,
                        _ => &dw,
                    };
                    for i in 0..n {
                        for kk in 0..nb {
                            let a = amp[i * nb + kk];
                            for c in 0..2 {
                                let v = a[c] * wts[kk];
                                bm[(2 * kk + c, i)] = v.re;
                                bm[(2 * nb + 2 * kk + c, i)] = -v.im;
                            }
                        }
                    }
                    let ends = if thin > 1 {
                        bm.select_columns(&thinned.cols)
                    } else {
                        DMatrix::zeros(0, 0)
                    };
                    // The receivers by parity, where a target reads this cycle every second lag.
                    let bm_par = if targets.iter().any(|t| t.half(m, n).is_some()) {
                        Some([0, 1].map(|p| bm.select_columns(&par_cols[p])))
                    } else {
                        None
                    };
                    for (t, target) in targets.iter().enumerate() {
                        if m < first[t] || m >= cycles[t] {
                            continue;
                        }
                        if let (Some(res), Some(bm_par)) = (target.half(m, n), &bm_par) {
                            // J = i − s + m·N ≡ res: the sources of parity p meet the
                            // receivers of parity p + res + m·N.
                            for (p, c) in halves[t][which][m].iter_mut().enumerate() {
                                let (rows, cols) = (c.nrows(), c.ncols());
                                let b = &bm_par[(p + res + m * n) % 2];
                                super::matmul::add_product(c, &ut_par[t][p], b, 0..rows, 0..cols);
                            }
                        }
                        let (jlo, jhi) = target.range;
                        if target.half(m, n).is_none() {
                            // Only the pairs with J = i − s + m·n in [jlo, jhi]: receivers in chunks,
                            // sources s ∈ [i + m·n − jhi, i + m·n − jlo] (banded when n > lags, slow
                            // loads).
                            const CHUNK: usize = 64;
                            for i0 in (0..n).step_by(CHUNK) {
                                let i1 = (i0 + CHUNK).min(n);
                                let lo = (i0 + m * n).saturating_sub(jhi);
                                if i1 - 1 + m * n < jlo {
                                    continue;
                                }
                                let hi = (i1 - 1 + m * n - jlo).min(n - 1);
                                let rows = thinned.within(lo, hi);
                                if rows.is_empty() {
                                    continue;
                                }
                                super::matmul::add_product(
                                    &mut gm[t][which][m],
                                    &ut[t],
                                    &bm,
                                    rows,
                                    i0..i1,
                                );
                            }
                        }
                        // Thinned: the first and last receivers from all their sources.
                        // (The sources any of them needs: J = i − s + m·N in [jlo, jhi].)
                        if thin > 1 && n - 1 + m * n >= jlo {
                            let lo = (m * n).saturating_sub(jhi);
                            let hi = (n - 1 + m * n - jlo).min(n - 1);
                            if lo <= hi {
                                super::matmul::add_product(
                                    &mut ge[t][which][m],
                                    &ut_all[t],
                                    &ends,
                                    lo..hi + 1,
                                    0..thinned.cols.len(),
                                );
                            }
                        }
                    }
                }
                for i in 0..n {
                    for kk in 0..nb {
                        amp[i * nb + kk] = mul_col(&steps[kk], amp[i * nb + kk]);
                    }
                }
                m += 1;
            }
        }
        for (t, g) in gm.iter_mut().enumerate() {
            for (which, gw) in g.iter_mut().enumerate() {
                for (m, block) in gw.iter_mut().enumerate() {
                    let Some(res) = targets[t].half(m, n) else {
                        continue;
                    };
                    for (p, c) in halves[t][which][m].iter().enumerate() {
                        let cols = &par_cols[(p + res + m * n) % 2];
                        for (b, &i) in cols.iter().enumerate().take(c.ncols()) {
                            for (a, &k) in par_rows[p].iter().enumerate().take(c.nrows()) {
                                block[(k, i)] = c[(a, b)];
                            }
                        }
                    }
                }
            }
        }
        (gm, ge, hsum)
    };
    // The full blocks from the summed rows (thinned: interpolated along the diagonals).
    let full = |gm: Vec<Blocks>, ge: Vec<Blocks>| -> Vec<Blocks> {
        if thin <= 1 {
            return gm;
        }
        gm.into_iter()
            .zip(ge)
            .zip(targets)
            .map(|((g, e), target)| {
                g.into_iter()
                    .zip(e)
                    .map(|(gw, ew)| {
                        gw.into_iter()
                            .zip(ew)
                            .enumerate()
                            .map(|(m, (rows, ends))| {
                                if rows.nrows() == 0 {
                                    rows
                                } else {
                                    thinned.expand(&rows, &ends, m, target)
                                }
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect()
    };
    // Natively two fixed groups of blocks of about equal work (lines × cycles; the heaviest
    // first to the lighter group) summed on two threads and added (the error figure's run
    // takes its own two). In wasm (no threads, and no second copy of the blocks: a coach's
    // pair kernels take tens of MB) all blocks in order; the two orders of the sums agree
    // to round-off.
    if cfg!(target_arch = "wasm32") {
        let all: Vec<usize> = (0..blocks.len()).collect();
        let (gm, ge, hsum) = sum_group(&all);
        let mut gm = full(gm, ge);
        if narrow_any {
            narrow_from_full(&mut gm);
        }
        return (gm, hsum);
    }
    let mut order: Vec<usize> = (0..blocks.len()).collect();
    let cost = |b: usize| blocks[b].len() * block_cycles(blocks[b]).saturating_sub(m_first);
    order.sort_by_key(|&b| (std::cmp::Reverse(cost(b)), b));
    let (mut groups, mut load) = ([Vec::new(), Vec::new()], [0usize; 2]);
    for b in order {
        let g = usize::from(load[1] < load[0]);
        groups[g].push(b);
        load[g] += cost(b);
    }
    for g in groups.iter_mut() {
        g.sort_unstable();
    }
    let ((mut gm, mut ge, mut hsum), (gm1, ge1, hsum1)) = std::thread::scope(|sc| {
        let other = sc.spawn(|| sum_group(&groups[1]));
        let mine = sum_group(&groups[0]);
        let other = other
            .join()
            .unwrap_or_else(|e| std::panic::resume_unwind(e));
        (mine, other)
    });
    for (gm, gm1) in [(&mut gm, gm1), (&mut ge, ge1)] {
        for (g, g1) in gm.iter_mut().zip(gm1) {
            for (w, w1) in g.iter_mut().zip(g1) {
                for (b, b1) in w.iter_mut().zip(w1) {
                    *b += b1;
                }
            }
        }
    }
    for (h, h1) in hsum.iter_mut().zip(hsum1) {
        for (x, x1) in h.iter_mut().zip(h1) {
            *x += x1;
        }
    }
    let mut gm = full(gm, ge);
    if narrow_any {
        narrow_from_full(&mut gm);
    }
    (gm, hsum)
}

/// The sources of [`path_sums`] that are summed over the lines when they are thinned: every
/// `thin`-th and the last. Within a bay cycle the entry for source s and receiver i is
/// g(l_i, l_s − m·d, t) at the time t = (i − s + m·N) dt − shift: along a diagonal (i − s
/// fixed) the time is fixed and both points move together inside their bays, where the rail
/// carries only its free waves (the sleepers' kinks are at the bays' ends, the blocks'
/// edges). There it is as smooth as the band's shortest waves (≥ 0.7 m at 4 kHz), so the
/// other sources follow by cubic interpolation along the diagonal, between the summed rows
/// and the diagonal's ends (the first and last `thin` receivers, summed for all sources).
struct Thinned {
    n: usize,
    /// The summed sources, ascending (0 and n − 1 among them).
    rows: Vec<usize>,
    /// Per source, its place in `rows`.
    at: Vec<Option<usize>>,
    /// The receivers summed for all sources (the first and last few), ascending.
    cols: Vec<usize>,
    /// Per receiver, its place in `cols`.
    col_at: Vec<Option<usize>>,
}

impl Thinned {
    /// Every how many steps ds the sources are summed to be at most `spacing` apart (m; 0:
    /// every one).
    fn every(spacing: f64, ds: f64) -> usize {
        ((spacing / ds) as usize).max(1)
    }

    fn new(n: usize, thin: usize) -> Self {
        let mut rows: Vec<usize> = (0..n).step_by(thin.max(1)).collect();
        if rows.last() != Some(&(n - 1)) {
            rows.push(n - 1);
        }
        let mut at = vec![None; n];
        for (k, &s) in rows.iter().enumerate() {
            at[s] = Some(k);
        }
        // The first and last `thin` receivers: every diagonal starts and ends with nodes no
        // further apart than the summed rows (a corner's short diagonals are all nodes).
        let h = thin.max(1).min(n);
        let cols: Vec<usize> = (0..n).filter(|&i| i < h || i >= n - h).collect();
        let mut col_at = vec![None; n];
        for (c, &i) in cols.iter().enumerate() {
            col_at[i] = Some(c);
        }
        Thinned {
            n,
            rows,
            at,
            cols,
            col_at,
        }
    }

    /// The places in `rows` of the summed sources within [lo, hi].
    fn within(&self, lo: usize, hi: usize) -> std::ops::Range<usize> {
        let a = self.rows.partition_point(|&s| s < lo);
        let b = self.rows.partition_point(|&s| s <= hi);
        a..b.max(a)
    }

    /// Cycle m's full block (sources × receivers) from its summed rows and end columns, on
    /// the diagonals with J = i − s + m·N in `range` (zero elsewhere, as unthinned).
    fn expand(
        &self,
        rows: &nalgebra::DMatrix<f64>,
        ends: &nalgebra::DMatrix<f64>,
        m: usize,
        target: &Target,
    ) -> nalgebra::DMatrix<f64> {
        let n = self.n;
        let (range, half) = (target.range, target.half(m, n));
        let mut out = nalgebra::DMatrix::zeros(n, n);
        // Between evenly spaced nodes −h, 0, h, 2h: the weights at r = 1 … h − 1.
        let h = self.rows.get(1).copied().unwrap_or(1).max(1);
        let even: Vec<[f64; 4]> = (0..h)
            .map(|r| {
                let x = [-(h as f64), 0.0, h as f64, 2.0 * h as f64];
                std::array::from_fn(|a| {
                    let mut e = [0.0; 4];
                    e[a] = 1.0;
                    lagrange(&x, &e, r as f64)
                })
            })
            .collect();
        let mut nodes: Vec<(usize, f64)> = Vec::new();
        for u in -(n as i64 - 1)..n as i64 {
            let j = u + (m * n) as i64;
            if j < range.0 as i64 || j > range.1 as i64 {
                continue;
            }
            // Unread (and not built) in a cycle read every second lag.
            if half.is_some_and(|res| j.rem_euclid(2) as usize != res) {
                continue;
            }
            // The diagonal i = s + u, s ∈ [sa, sb]: its nodes are the summed sources and the
            // summed first and last receivers.
            let (sa, sb) = (
                (-u).max(0) as usize,
                (n as i64 - 1 - u).min(n as i64 - 1) as usize,
            );
            nodes.clear();
            for s in sa..=sb {
                let i = (s as i64 + u) as usize;
                if let Some(c) = self.col_at[i] {
                    nodes.push((s, ends[(s, c)]));
                } else if let Some(k) = self.at[s] {
                    nodes.push((s, rows[(k, i)]));
                }
            }
            for (k, &(s0, y0)) in nodes.iter().enumerate() {
                out[(s0, (s0 as i64 + u) as usize)] = y0;
                let Some(&(s1, _)) = nodes.get(k + 1) else {
                    break;
                };
                // The gap (s0, s1): the four nearest nodes, two each side where there are.
                let lo = k.saturating_sub(1).min(nodes.len().saturating_sub(4));
                let stencil = &nodes[lo..(lo + 4).min(nodes.len())];
                let uniform = stencil.len() == 4
                    && lo + 1 == k
                    && stencil.windows(2).all(|w| w[1].0 - w[0].0 == h);
                let (mut xs, mut ys) = ([0.0; 4], [0.0; 4]);
                for (c, &(x, y)) in stencil.iter().enumerate() {
                    (xs[c], ys[c]) = (x as f64, y);
                }
                let (xs, ys) = (&xs[..stencil.len()], &ys[..stencil.len()]);
                for s in s0 + 1..s1 {
                    let i = (s as i64 + u) as usize;
                    out[(s, i)] = if uniform {
                        let w = &even[s - s0];
                        w[0] * ys[0] + w[1] * ys[1] + w[2] * ys[2] + w[3] * ys[3]
                    } else {
                        lagrange(xs, ys, s as f64)
                    };
                }
            }
        }
        out
    }
}

/// The polynomial through (xs, ys) at x (Lagrange's form; a few nodes).
fn lagrange(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let mut sum = 0.0;
    for (a, (&xa, &ya)) in xs.iter().zip(ys).enumerate() {
        let mut w = ya;
        for (b, &xb) in xs.iter().enumerate() {
            if a != b {
                w *= (x - xb) / (xa - xb);
            }
        }
        sum += w;
    }
    sum
}

/// The narrow window's blocks of [`path_sums`] are the full one's plus their difference.
fn narrow_from_full(gm: &mut [Blocks]) {
    for g in gm.iter_mut() {
        let (full, narrow) = g.split_at_mut(1);
        for (nw, fw) in narrow[0].iter_mut().zip(&full[0]) {
            *nw += fw;
        }
    }
}

#[cfg(test)]
mod kernel_tests {
    use super::*;
    use crate::green::green_at;

    /// Kernel entries = the direct sum over lines of H(x_i, x_i − V t_j) e^{iΩ t_j}
    /// ([`green_at`], one point solve per line), for receivers before and after the memory's
    /// reach into the bay and sources one bay back.
    #[test]
    fn kernel_entries_are_the_direct_sum() {
        let p = Params::default();
        for (v, x0) in [(80.0, 0.17), (2.0, 0.0), (0.0, 0.2)] {
            let k = moving_kernel(&p, v, x0, 0.05, 200.0).unwrap();
            let n = k.x.len();
            let mut worst: f64 = 0.0;
            let peak = k.g[0].iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            for i in [0, n / 3, n / 2, n - 1] {
                for j in [0, 1, k.lags / 3, k.lags / 2, k.lags] {
                    let t = j as f64 * k.dt;
                    let g = green_at(&p, k.x[i], k.x[i] - v * t, &[t], k.window).unwrap()[0];
                    worst = worst.max((g - k.g[0][i][j]).abs() / peak);
                }
            }
            println!("V = {v}: N = {n}, lags = {}, worst {worst:.2e}", k.lags);
            assert!(worst < 1e-10, "V = {v}: {worst}");
        }
    }

    /// With the window widened ([`Steps::widen`]) the entries are the direct sum with the wide
    /// window for lags up to i + (cycles − 1)·N of receiver i and with the base window after,
    /// and the pair kernels' weights are the base window's.
    #[test]
    fn widened_kernel_entries_are_the_direct_sum() {
        let p = Params::default();
        for (v, x0) in [(80.0, 0.17), (0.0, 0.2)] {
            let steps = Steps {
                widen: 2.0,
                ..Steps::default()
            };
            let (k, _) = kernel_and_plan(&p, v, x0, 0.05, 200.0, Some(steps)).unwrap();
            assert!(k.window.f_stop > 1.9 * k.base.f_stop, "{:?}", k.window);
            let n = k.x.len();
            let cycles = wide_cycles(n, k.dt);
            let peak = k.g[0].iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            let (mut worst, mut wide, mut base) = (0.0f64, 0, 0);
            for i in [0, n / 3, n - 1] {
                let last = i + (cycles - 1) * n;
                for j in [0, 1, last, last + 1, k.lags / 2, k.lags] {
                    let j = j.min(k.lags);
                    let t = j as f64 * k.dt;
                    let win = if j <= last { k.window } else { k.base };
                    if j <= last {
                        wide += 1
                    } else {
                        base += 1
                    }
                    let g = green_at(&p, k.x[i], k.x[i] - v * t, &[t], win).unwrap()[0];
                    worst = worst.max((g - k.g[0][i][j]).abs() / peak);
                }
            }
            println!("V = {v}: N = {n}, cycles {cycles}, worst {worst:.2e}");
            assert!(wide > 0 && base > 0);
            assert!(worst < 1e-10, "V = {v}: {worst}");
        }
    }

    /// The kernel's own receptance: a standing contact's convolution (weights G_j dt + s_j, α
    /// at lag 0) answers a sampled harmonic force e^{iωt_n} with K(ω) = α + Σ_j (G_j dt + s_j)
    /// e^{−iω t_j}, which must be the periodic track's driving-point receptance H(x, x, ω) (one
    /// exact frequency-domain solve per ω) across the band. Without the shear-step split the
    /// band-limited step lost to negative lags left K 1.3e-2 … 2.8e-2 of |H| off at 1 kHz and
    /// 0.18–0.21 at 2 kHz (at any time step); with it 1.3e-3 … 3.6e-3 and 2.0e-2 … 3.7e-2.
    #[test]
    fn a_standing_contacts_kernel_has_the_driving_point_receptance() {
        let p = Params::default();
        let pt = p.for_time_domain();
        for x0 in [0.0, 0.15, 0.3] {
            let k = moving_kernel(&p, 0.0, x0, 0.15, 2000.0).unwrap();
            let mut worst = [0.0f64; 3];
            for f in (1..=40).map(|i| 50.0 * i as f64) {
                let om = 2.0 * PI * f;
                let kw: C64 = (1..=k.lags)
                    .map(|j| {
                        let w = k.g[0][0][j] * k.dt + k.shear[0][j];
                        C64::from_polar(w, -om * j as f64 * k.dt)
                    })
                    .sum::<C64>()
                    + k.alpha[0][0];
                let h = Frequency::new(&pt, f).unwrap().driving_point(x0).unwrap();
                let e = (kw - h).norm() / h.norm();
                let band = if f <= 1000.0 {
                    0
                } else if f <= 1500.0 {
                    1
                } else {
                    2
                };
                for w in &mut worst[band..] {
                    *w = w.max(e);
                }
            }
            println!("x = {x0}: worst |K − H|/|H| to 1, 1.5, 2 kHz: {worst:?}");
            assert!(
                worst[0] < 5e-3 && worst[1] < 2e-2 && worst[2] < 5e-2,
                "x = {x0}: {worst:?}"
            );
        }
    }

    /// The interaction's own kernel, its sources thinned to [`OWN_NODES`] and its early lags
    /// widened, = the direct sums (at 2 kHz, at 80 m/s and at 100 km/h, where every second
    /// and, with this memory's step, every fifth source is summed).
    #[test]
    fn thinned_kernel_entries_are_the_direct_sum() {
        let p = Params::default();
        for (v, x0, tol) in [(80.0, 0.17, 5e-6), (27.7778, 0.05, 5e-6)] {
            let steps = Steps {
                widen: WINDOW_WIDEN,
                nodes: OWN_NODES,
                ..Steps::default()
            };
            let (k, _) = kernel_and_plan(&p, v, x0, 0.03, 2000.0, Some(steps)).unwrap();
            let n = k.x.len();
            let cycles = wide_cycles(n, k.dt);
            let peak = k.g[0].iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            let mut worst = 0.0f64;
            for i in [0, 1, n / 3, n / 2 + 1, n - 2, n - 1] {
                let last = i + (cycles - 1) * n;
                for j in [1, 2, 7, 40, last, last + 1, k.lags / 2 + 1, k.lags - 1] {
                    let j = j.min(k.lags);
                    let t = j as f64 * k.dt;
                    let win = if j <= last { k.window } else { k.base };
                    let g = green_at(&p, k.x[i], k.x[i] - v * t, &[t], win).unwrap()[0];
                    worst = worst.max((g - k.g[0][i][j]).abs() / peak);
                }
            }
            println!(
                "V = {v}: N = {n}, every {} sources, worst {worst:.2e}",
                Thinned::every(OWN_NODES, v * k.dt)
            );
            assert!(worst < tol, "V = {v}: {worst}");
        }
    }

    /// A kernel built for the wheel–rail stepping's coarse lags ([`Steps::coarse`]) has every
    /// entry the stepping reads as the kernel built whole has it (the same sums: bit for bit),
    /// and zeros where it reads none (between the fades, every other lag, in the bay cycles
    /// that lie there; other cycles are built whole); its pair kernels the
    /// same, for sources behind, ahead for part of the memory and ahead for all of it. The
    /// steady compliances, weighed as the stepping weighs the lags, are the whole sums'
    /// (the rows carry nothing at the step's Nyquist frequency).
    #[test]
    fn coarse_kernels_build_the_lags_read_and_only_those() {
        let p = Params::default();
        let steps = Steps {
            widen: WINDOW_WIDEN,
            nodes: OWN_NODES,
            contact: 1.4e9,
            ..Steps::default()
        };
        let build = |coarse: bool| {
            let steps = Steps { coarse, ..steps };
            kernel_and_plan(&p, 80.0, 0.17, 0.08, 2000.0, Some(steps)).unwrap()
        };
        let ((whole, plan), (part, _)) = (build(false), build(true));
        let read = part.read;
        println!(
            "n {} lags {} k1 {} dt {:e}",
            part.x.len(),
            read.lags,
            read.k1,
            part.dt
        );
        assert_eq!(whole.read.count(), 0);
        assert!(read.count() > 0 && read.k1 > BLEND && read.lags == whole.lags);
        let offsets = [746, -746, -50, -5221, 3];
        let pw = pair_kernels(&p, &whole, &plan, &offsets).unwrap();
        let pp = pair_kernels(&p, &part, &plan, &offsets).unwrap();
        let mut kernels = vec![(&whole.g[0], &part.g[0])];
        kernels.extend(pw.iter().zip(&pp).map(|(w, p)| (&w.g, &p.g)));
        for (k, (gw, gp)) in kernels.iter().enumerate() {
            let (mut zeros, mut built) = (0, 0);
            for (rw, rp) in gw.iter().zip(gp.iter()) {
                for j in 0..=read.lags {
                    let is_read = read.multiplier(j) != 0.0;
                    if is_read {
                        assert_eq!(rw[j], rp[j], "kernel {k}, lag {j}");
                        built += 1;
                    } else if rp[j] == 0.0 {
                        zeros += 1;
                    } else {
                        // Unread, but in a bay cycle built whole (cycles cross the fades).
                        assert_eq!(rw[j], rp[j], "kernel {k}, lag {j}");
                    }
                }
            }
            println!("kernel {k}: {built} entries built, {zeros} not read");
            assert!(zeros > built / 5, "kernel {k}: {zeros} of {built}");
        }
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let worst = whole.compliance[0]
            .iter()
            .zip(&part.compliance[0])
            .fold(0.0f64, |a, (cw, cp)| a.max(rel(*cp, *cw)));
        println!("own compliance: {worst:.1e}");
        assert!(worst < 1e-7, "{worst}");
        // The pairs' relative to the wheel's own (its static deflection per newton).
        let scale = whole.compliance[0]
            .iter()
            .fold(0.0f64, |a, c| a.max(c.abs()));
        for (k, (w, q)) in pw.iter().zip(&pp).enumerate() {
            let worst = w
                .compliance
                .iter()
                .zip(&q.compliance)
                .fold(0.0f64, |a, (cw, cp)| a.max((cp - cw).abs() / scale));
            println!("pair {k} compliance: {worst:.1e}");
            assert!(worst < 1e-7, "{worst}");
        }
    }

    /// Pair kernels (a second contact behind or ahead on the same path) = the direct sum over
    /// lines of H(x_i, x_i − (j + steps)·V dt) e^{iΩ t_j}, for the source behind, ahead for part
    /// of the memory and ahead for all of it; the static correction makes the steady
    /// deflection the static transfer receptance's (a constant force, moving slowly). With
    /// every source summed the machinery is exact (1e-10); thinned as the interaction builds
    /// them, the interpolated sources are within the interpolation's error.
    #[test]
    fn pair_kernel_entries_are_the_direct_sum() {
        pair_kernel_entries_against_direct_sums(200.0, 0.05, 1, 1e-10);
        // Every third source summed (27 mm here): measured 5.5e-6 of the own kernel's peak.
        pair_kernel_entries_against_direct_sums(200.0, 0.05, 3, 2e-5);
    }

    /// As [`pair_kernel_entries_are_the_direct_sum`] at the interaction's default band and
    /// memory (2 kHz, 0.12 s; every third source summed, 10 mm apart, where the band's
    /// shortest waves are 0.7 m): measured 9.7e-7 of the own kernel's peak.
    #[test]
    fn thinned_pair_kernels_at_the_default_band_are_the_direct_sum() {
        pair_kernel_entries_against_direct_sums(2000.0, 0.12, 3, 3e-6);
    }

    fn pair_kernel_entries_against_direct_sums(band: f64, memory: f64, thin: usize, tol: f64) {
        let p = Params::default();
        let (v, x0) = (80.0, 0.17);
        let (k, plan) = kernel_and_plan(&p, v, x0, memory, band, Some(Steps::default())).unwrap();
        let n = k.x.len();
        let ds = v * k.dt;
        let peak = k.g[0].iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        // In one batch, as the interaction builds them (the last one far behind: the batch's
        // amplitudes jump over the bay cycles where no pair has a source).
        let lags = k.lags as i64;
        let all = [37i64, -25, -lags - 40, 37 + 3 * lags];
        let kernels = pair_kernels_thinned(&p, &k, &plan, &all, thin).unwrap();
        for (&steps, pk) in all.iter().zip(&kernels) {
            let mut worst: f64 = 0.0;
            for i in [0, 1, n / 3, n / 2 + 1, n - 2, n - 1] {
                for j in [
                    0,
                    1,
                    24,
                    25,
                    26,
                    k.lags / 2,
                    k.lags / 2 + 1,
                    k.lags - 1,
                    k.lags,
                ] {
                    let t = j as f64 * k.dt;
                    let src = k.x[i] - (j as f64 + steps as f64) * ds;
                    let g = green_at(&p, k.x[i], src, &[t], k.base).unwrap()[0];
                    worst = worst.max((g - pk.g[i][j]).abs() / peak);
                }
            }
            // The static correction from its definition: the static transfer receptance less
            // the kernel's sum over its lags of the band-limited g (a point solve of g at
            // every lag, summed here with the kernel's weights: ½ at lag 0, 1 after), not the
            // closed-form phasor sums the kernel uses.
            let pq = p.for_time_domain();
            let q0 = Frequency::new(&pq, 0.0).unwrap();
            let lags: Vec<f64> = (0..=k.lags).map(|j| j as f64 * k.dt).collect();
            let mut worst_c: f64 = 0.0;
            for i in [0, n / 2, n - 1] {
                let src = k.x[i] - steps as f64 * ds;
                let g = green_at(&p, k.x[i], src, &lags, k.base).unwrap();
                let sum = k.dt * (g.iter().sum::<f64>() - 0.5 * g[0]);
                let c = q0.receptance(k.x[i], src).unwrap().re - sum;
                let h0 = q0.driving_point(k.x[i]).unwrap().re;
                worst_c = worst_c.max((c - pk.c[i]).abs() / h0);
            }
            println!("band {band} Hz, every {thin}: steps {steps}: N = {n}, lags = {}, worst {worst:.2e}, static correction {worst_c:.2e}, peak {:.2e}", k.lags, pk.peak);
            assert!(
                worst < tol && worst_c < 1e-10,
                "steps {steps}: {worst}, {worst_c}"
            );
        }
    }
}
