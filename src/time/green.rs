//! Time-domain Green's functions of the infinite periodic track (paper §2, eq. 2.6–2.7).
//!
//! g is the inverse Fourier transform of the exact receptance,
//!
//! ```text
//!   g(x, ξ, t) = (1/π) Re ∫₀^∞ H(x, ξ, Ω) e^{iΩt} dΩ  ≈  Σ_k w_k Re[H(x, ξ, Ω_k) e^{iΩ_k t}],
//! ```
//!
//! sampled on Ω_k = k ΔΩ with trapezoid weights times a window W(Ω) (1 up to `f_pass`, raised
//! cosine to 0 at `f_stop`). ΔΩ = 2π/T_g sets the period T_g of the sampled g (aliasing), `f_stop`
//! its time resolution. Each Ω_k is solved once ([`Frequency`]); for a receiver x at or ahead of
//! the source ξ, H(x, ξ) = H(ξ, x) = row(ξ) · R_L⁻ᵐ · a_L(x) (left Floquet waves, m bays
//! apart), so sources anywhere along the track cost the same — the track is never truncated.
//! `along_path` evaluates g along a moving load's path for all lines at once (the machinery of
//! the moving-load receptance and the Green's matrix in [`crate::time::moving`]).

use crate::error::Error;
use crate::params::Params;
use crate::track::periodic::{split, Frequency};
use crate::track::rail::{row_times, M2};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// How finely a time-domain result is resolved. `Preview` is the page's first answer while
/// the user types (the full result follows): the sampled g repeats after the lags needed +
/// [`PREVIEW_MARGIN`] (+ 0.5 s in full), so a 0.3 s window solves half the spectral lines.
/// On the paper's and the classic track previews are within their error figures of the full
/// results (tests/moving_checks.rs: H_V 2.2e-3, histories 1.3e-4); the figures do not count
/// the aliasing of a track so lightly damped that g rings past 0.1 s — its preview is coarser.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Resolution {
    #[default]
    Full,
    Preview,
}

/// Period margin of a preview's sampled g beyond the lags needed, s.
pub const PREVIEW_MARGIN: f64 = 0.1;

/// The frequency grid and window of the sampled Green's functions.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Window {
    /// Grid step ΔΩ/2π, Hz (= 1/T_g).
    pub df: f64,
    /// Full weight up to here, Hz.
    pub f_pass: f64,
    /// Zero weight from here, Hz.
    pub f_stop: f64,
    /// Complement of a lower window (f_pass, f_stop): weight × (1 − W_low), so that a low and
    /// a high spectrum together carry exactly the weights of the wide one.
    pub low_cut: Option<(f64, f64)>,
}

impl Window {
    /// A window for loads up to `f_load` Hz moving at V over bays d, and lags up to `span` s.
    /// The moving load sees its frequency shifted by multiples of V/d (sleeper passing), so
    /// the band reaches f_load + 4V/d + 300 Hz at full weight; the period of the sampled g is
    /// span + 0.5 s (the track's impulse response has decayed far below 1e-6 by then).
    pub fn for_load(f_load: f64, v: f64, d: f64, span: f64) -> Self {
        let f_pass = f_load + 4.0 * v / d + 300.0;
        Window {
            df: 1.0 / (span + 0.5),
            f_pass,
            f_stop: 1.4 * f_pass,
            low_cut: None,
        }
    }

    /// The same band for a [`Resolution`]: a preview's sampled g has the period of the lags
    /// needed + [`PREVIEW_MARGIN`] instead of + 0.5 s (fewer spectral lines, the same band).
    pub(crate) fn resolved(self, res: Resolution) -> Self {
        match res {
            Resolution::Full => self,
            Resolution::Preview => Window {
                df: 1.0 / (1.0 / self.df - 0.5 + PREVIEW_MARGIN),
                ..self
            },
        }
    }

    /// The window of the band-error estimate: the band narrowed to [`NARROW`] of itself.
    pub(crate) fn for_error(&self) -> Self {
        self.narrowed(NARROW)
    }

    /// The longest time step that resolves the window: half the period of its stop frequency.
    pub(crate) fn dt_max(&self) -> f64 {
        1.0 / (2.0 * self.f_stop)
    }

    /// The same grid with a band narrowed by `factor` (for the error estimate).
    pub(crate) fn narrowed(&self, factor: f64) -> Self {
        Window {
            f_pass: self.f_pass * factor,
            f_stop: self.f_stop * factor,
            ..*self
        }
    }

    fn taper(f: f64, f_pass: f64, f_stop: f64) -> f64 {
        if f <= f_pass {
            1.0
        } else if f >= f_stop {
            0.0
        } else {
            0.5 * (1.0 + (PI * (f - f_pass) / (f_stop - f_pass)).cos())
        }
    }

    fn weight(&self, f: f64) -> f64 {
        let high = Self::taper(f, self.f_pass, self.f_stop);
        match self.low_cut {
            Some((a, b)) => high * (1.0 - Self::taper(f, a, b)),
            None => high,
        }
    }

    /// Number of grid lines with non-zero weight.
    fn lines(&self) -> usize {
        (self.f_stop / self.df).ceil() as usize
    }

    /// Trapezoid weight × window × ΔΩ/π of line k.
    pub(crate) fn w(&self, k: usize) -> f64 {
        let f = k as f64 * self.df;
        let trap = if k == 0 { 0.5 } else { 1.0 };
        trap * self.weight(f) * 2.0 * PI * self.df / PI
    }
}

/// One grid line: index k (f = k·df), ω, and the track solved there.
pub(crate) struct Line {
    pub(crate) k: usize,
    pub(crate) om: f64,
    pub(crate) q: Frequency,
}

/// The track solved on every line of a window's grid that has weight (plan once, evaluate
/// many).
pub struct Spectrum {
    pub window: Window,
    pub(crate) lines: Vec<Line>,
}

/// Most grid lines in one spectrum (memory bound: about 1 kB each).
pub const MAX_LINES: usize = 40_000;

impl Spectrum {
    pub fn new(p: &Params, window: Window) -> Result<Self, Error> {
        let n = window.lines();
        if n > MAX_LINES {
            return Err(Error::input(
                "freqs",
                format!("needs {n} spectral lines for the Green's functions, more than {MAX_LINES}; lower the frequency or the duration"),
            ));
        }
        let lines = (0..n)
            .filter(|&k| window.w(k) != 0.0)
            .map(|k| {
                let f = k as f64 * window.df;
                Ok(Line {
                    k,
                    om: 2.0 * PI * f,
                    q: Frequency::new(p, f)?,
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(Spectrum { window, lines })
    }
}

/// The set-up every time-domain result shares, planned once and then executed (as RustFFT
/// plans a transform): the window, its narrowed twin for the band error (`Window::for_error`)
/// and the track solved on every line of the grid. Used by the Green's functions, the moving
/// receptance, histories, the Green's matrix, the moving-contact kernel (and through it the
/// wheel–rail interaction and its defects) and the support history; each adds its own time
/// partition (a whole number of steps per bay, or none for a standing load).
pub struct Plan {
    pub window: Window,
    pub narrow: Window,
    pub spectrum: Spectrum,
}

impl Plan {
    pub fn new(p: &Params, window: Window) -> Result<Self, Error> {
        Ok(Plan {
            window,
            narrow: window.for_error(),
            spectrum: Spectrum::new(p, window)?,
        })
    }
}

pub(crate) fn check_duration(duration: f64) -> Result<(), Error> {
    if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION) {
        return Err(Error::input(
            "duration",
            format!("T = {duration} s must be in (0, {MAX_DURATION}] s"),
        ));
    }
    Ok(())
}

pub(crate) fn check_band(f_band: f64) -> Result<(), Error> {
    if !(f_band.is_finite() && f_band > 0.0 && f_band <= 10_000.0) {
        return Err(Error::input(
            "band",
            format!("{f_band} Hz must be in (0, 10000] Hz"),
        ));
    }
    Ok(())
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

pub(crate) fn mul_row(r: [C64; 2], m: &M2) -> [C64; 2] {
    [
        r[0] * m[(0, 0)] + r[1] * m[(1, 0)],
        r[0] * m[(0, 1)] + r[1] * m[(1, 1)],
    ]
}

pub(crate) fn mul_col(m: &M2, c: [C64; 2]) -> [C64; 2] {
    [
        m[(0, 0)] * c[0] + m[(0, 1)] * c[1],
        m[(1, 0)] * c[0] + m[(1, 1)] * c[1],
    ]
}

/// The band of the error estimate, as a fraction of the full band.
pub(crate) const NARROW: f64 = 0.8;

/// Error estimates come from the same computation with the window band narrowed by 20 %: the
/// result converges algebraically in the band (the sleepers make the moving load's influence
/// line kinked, so its sidebands decay slowly), at least as fast as 1/f_stop, so the error
/// of the full band is at most |Δ|/(1/0.8 − 1) = 4|Δ|, which is what is reported.
pub(crate) const BAND_BOUND: f64 = 4.0;

/// The band-limit error figure of every time-domain result (one rule): [`BAND_BOUND`] × the
/// largest change between the full-band and the narrowed-band samples, relative to `scale`
/// (the result's peak or, for the wheel–rail force, the static load).
pub(crate) fn band_error(full: &[f64], narrow: &[f64], scale: f64) -> f64 {
    if scale.is_nan() || scale <= 0.0 {
        return 0.0;
    }
    let diff = full
        .iter()
        .zip(narrow)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    BAND_BOUND * diff / scale
}

/// g(x, x − V t_j, t_j), j < steps — minus g(x, x, t_j) if `subtract` (the difference D of
/// the moving receptance) — for the weights of `wins` (one output per window, all on the
/// spectrum's grid).
///
/// With t_j = (m·N + i) dt (N steps per bay), the source sits i steps behind x in cycle m, so
/// H(x, ξ_j, Ω_k) e^{iΩ_k t_j} = [row_k(i) e^{iΩ_k i dt}] · [R_k^m a_k e^{iΩ_k m d/V}]: one real
/// matrix product (rows i, columns m) over the lines k instead of a sum per sample, done in
/// blocks of lines to bound memory.
pub(crate) fn along_path(
    s: &Spectrum,
    wins: &[Window],
    v: f64,
    x: f64,
    part: Partition,
    steps: usize,
    subtract: bool,
) -> Result<Vec<Vec<f64>>, Error> {
    const BLOCK: usize = 256;
    let d = s.lines.first().map_or(1.0, |l| l.q.d);
    let rows = part.per_bay.unwrap_or(steps).min(steps).max(1);
    let cycles = steps.div_ceil(rows);
    let ds = v * part.dt;
    let mut g: Vec<DMatrix<f64>> = wins.iter().map(|_| DMatrix::zeros(rows, cycles)).collect();
    let lines: Vec<&Line> = s.lines.iter().collect();
    // A is the large factor (rows × 6·BLOCK): allocated once and overwritten per block.
    let mut a_all = DMatrix::<f64>::zeros(rows, 6 * BLOCK.min(lines.len().max(1)));
    for block in lines.chunks(BLOCK) {
        let n = block.len();
        // Real layout: A = [Re a | Im a] (rows × 2·3n), B = [Re b; −Im b], so Re(a b) = A B.
        let mut am = a_all.columns_mut(0, 6 * n);
        let mut bm = DMatrix::<f64>::zeros(6 * n, cycles);
        for (kk, line) in block.iter().enumerate() {
            let src = line.q.source(x)?;
            let hxx = if subtract {
                src.u[(0, 0)]
            } else {
                C64::new(0.0, 0.0)
            };
            for (i, vals) in path_rows(line, x, ds, part.dt, rows).iter().enumerate() {
                for c in 0..3 {
                    am[(i, 3 * kk + c)] = vals[c].re;
                    am[(i, 3 * n + 3 * kk + c)] = vals[c].im;
                }
            }
            // Columns: m whole bays further back, m·d/V later.
            let mut col = src.left_amplitude();
            let cyc = C64::from_polar(1.0, line.om * d / v);
            let mut ph = C64::new(1.0, 0.0);
            for m in 0..cycles {
                let vals = [col[0] * ph, col[1] * ph, -hxx * ph];
                for c in 0..3 {
                    bm[(3 * kk + c, m)] = vals[c].re;
                    bm[(3 * n + 3 * kk + c, m)] = -vals[c].im;
                }
                col = mul_col(line.q.left_step(), col);
                ph *= cyc;
            }
        }
        add_windows(&mut g, &a_all, &bm, block, wins);
    }
    for wi in 1..g.len() {
        let (first, rest) = g.split_at_mut(1);
        rest[wi - 1] += &first[0];
    }
    Ok(g.iter()
        .map(|gw| (0..steps).map(|j| gw[(j % rows, j / rows)]).collect())
        .collect())
}

/// One line's rows of [`along_path`]'s A: for the source i steps behind x (i < `rows`, step
/// `ds`), ρ(i) e^{iΩ i dt} (its two components) and e^{iΩ i dt}. Only the first row of the
/// rail transfer T(r) is needed; it follows r → r − ds by row(T(r − ds)) = row(T(r)) · T(−ds),
/// restarted exactly at each sleeper crossed.
fn path_rows(line: &Line, x: f64, ds: f64, dt: f64, rows: usize) -> Vec<[C64; 3]> {
    let (om, q) = (line.om, &line.q);
    let d = q.d;
    let (bay_x, r_x) = split(x, d);
    let step = q.left_step();
    let t_back = q.rail.transfer(-ds);
    let mut tr = q.rail.transfer_row(r_x);
    let mut cur_bay = bay_x;
    let mut local = r_x;
    let rot = C64::from_polar(1.0, om * dt);
    let mut ph = C64::new(1.0, 0.0);
    let mut out = Vec::with_capacity(rows);
    for i in 0..rows {
        if i % 128 == 0 {
            ph = C64::from_polar(1.0, om * i as f64 * dt);
        } else {
            ph *= rot;
        }
        if i > 0 {
            local -= ds;
            if local < -1e-12 * d {
                // Crossed a sleeper: restart the recurrence exactly in the bay behind.
                let (b, r) = split(x - i as f64 * ds, d);
                cur_bay = b;
                local = r;
                tr = q.rail.transfer_row(r);
            } else {
                tr = row_times(tr, &t_back);
            }
        }
        let mut row = q.left_row(tr);
        if cur_bay < bay_x {
            row = mul_row(row, step);
        }
        out.push([row[0] * ph, row[1] * ph, ph]);
    }
    out
}

/// Adds a block's products A B to `g`, B's rows scaled by each window's weights: the first
/// window in full, each further one as its difference from the first, only where they differ.
fn add_windows(
    g: &mut [DMatrix<f64>],
    a_all: &DMatrix<f64>,
    bm: &DMatrix<f64>,
    block: &[&Line],
    wins: &[Window],
) {
    let n = block.len();
    let am = a_all.columns(0, 6 * n);
    for (wi, win) in wins.iter().enumerate() {
        let weights: Vec<f64> = block
            .iter()
            .map(|l| {
                if wi == 0 {
                    win.w(l.k)
                } else {
                    win.w(l.k) - wins[0].w(l.k)
                }
            })
            .collect();
        if weights.iter().all(|w| *w == 0.0) {
            continue;
        }
        let mut bw = bm.clone();
        for (kk, w) in weights.iter().enumerate() {
            for r in (0..3).flat_map(|c| [3 * kk + c, 3 * n + 3 * kk + c]) {
                bw.row_mut(r).scale_mut(*w);
            }
        }
        g[wi] += am * bw;
    }
}

/// Longest history, s.
pub const MAX_DURATION: f64 = 10.0;

/// Time-domain Green's functions of the track for a unit impulse at ξ at t = 0: the rail w at
/// x, and the dofs (x, z, α, u, v) of the support at the sleeper that starts x's bay.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Green {
    pub t: Vec<f64>,
    pub w: Vec<f64>,
    pub support: [Vec<f64>; 5],
    pub band_error: f64,
    pub window: Window,
}

/// g(x, ξ, t) on t = 0, dt, … up to `duration`, band-limited to `f_band` Hz (+ margin).
pub fn green(p: &Params, x: f64, xi: f64, duration: f64, f_band: f64) -> Result<Green, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    check_duration(duration)?;
    check_band(f_band)?;
    crate::grid::check_positions(&[x, xi], "at")?;
    let Plan {
        window,
        narrow,
        spectrum,
    } = Plan::new(p, Window::for_load(f_band, 0.0, p.d, duration))?;
    let dt = window.dt_max();
    let steps = crate::time::samples::step_count(duration, dt);
    let node = split(x, p.d).0 as f64 * p.d;
    let mut out = vec![vec![0.0; steps]; 6];
    let mut out2 = vec![0.0; steps];
    for line in &spectrum.lines {
        let (om, q) = (line.om, &line.q);
        let (w, w2) = (window.w(line.k), narrow.w(line.k));
        let src = q.source(xi)?;
        let hw = q.response(&src, x)[(0, 0)];
        let rail_at_node = q.response(&src, node);
        let s = q.support.responses * rail_at_node.column(0);
        let rot = C64::from_polar(1.0, om * dt);
        let mut ph = C64::new(1.0, 0.0);
        for n in 0..steps {
            if n % 512 == 0 {
                ph = C64::from_polar(1.0, om * n as f64 * dt);
            }
            let v = (hw * ph).re;
            out[0][n] += w * v;
            out2[n] += w2 * v;
            for c in 0..5 {
                out[c + 1][n] += w * (s[c] * ph).re;
            }
            ph *= rot;
        }
    }
    // Very far apart on a weak rail the bay steps' powers overflow (found by the property test:
    // G = 0.47 Pa, 31 000 bays): say so, naming the positions, rather than return NaN.
    if !out.iter().flatten().all(|v| v.is_finite()) {
        let bays = ((x - xi) / p.d).abs().round();
        return Err(Error::input(
            "at",
            format!("g at x = {x} m from a source at {xi} m ({bays} bays apart) is not representable for this model: bring the points closer"),
        ));
    }
    let peak = out[0].iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let band_error = band_error(&out[0], &out2, peak);
    let w = out.remove(0);
    let support = [
        out.remove(0),
        out.remove(0),
        out.remove(0),
        out.remove(0),
        out.remove(0),
    ];
    Ok(Green {
        t: (0..steps).map(|n| n as f64 * dt).collect(),
        w,
        support,
        band_error,
        window,
    })
}

/// g^w(x, ξ, t) at the given times for the sampled spectrum of `window` (direct sum, one
/// point solve per line): a reference for the faster paths.
pub fn green_at(
    p: &Params,
    x: f64,
    xi: f64,
    times: &[f64],
    window: Window,
) -> Result<Vec<f64>, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    crate::grid::check_positions(&[x, xi], "at")?;
    let spectrum = Plan::new(p, window)?.spectrum;
    let mut out = vec![0.0; times.len()];
    for line in &spectrum.lines {
        let h = line.q.receptance(x, xi)?;
        let w = window.w(line.k);
        for (o, &t) in out.iter_mut().zip(times) {
            *o += w * (h * C64::from_polar(1.0, line.om * t)).re;
        }
    }
    Ok(out)
}
