//! The requests the CLI and the web page make, in one place: both parse their input into
//! these, call them, and only format the result (CSV or typed arrays). No physics here.

use crate::error::Error;
use crate::grid;
use crate::params::Params;
use crate::track::receptance::{self, Method};
use serde::Deserialize;
use serde_json::Value;

// The request limits live with the grids at the bottom (physics modules check them too).
use crate::grid::check_positions;
pub use crate::grid::{MAX_ABS_POSITION, MAX_BAYS, MAX_DATA_BYTES, MAX_MODEL_BYTES, MAX_POSITIONS};

/// A receptance request, as the web page sends it (JSON / plain JS object).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReceptanceRequest {
    /// Model JSON (see `Params::from_json`); absent = the default preset.
    #[serde(default)]
    pub model: Option<Value>,
    pub fmin: f64,
    pub fmax: f64,
    pub df: f64,
    pub at: Vec<f64>,
    /// "periodic" (default) or "finite".
    #[serde(default)]
    pub method: Option<String>,
    #[serde(default)]
    pub bays: Option<usize>,
    /// Source position ξ, m: if given, the transfer receptance H(x, ξ) at each x in `at`;
    /// otherwise the driving-point receptance H(x, x).
    #[serde(default)]
    pub source: Option<f64>,
    /// Supports with their own parameters (a hanging sleeper, a soft pad, …).
    #[serde(default)]
    pub defects: Vec<crate::track::defects::Defect>,
}

/// Receptance table: `re[j][i]`, `im[j][i]` for position j and frequency i, m/N.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ReceptanceResult {
    pub f: Vec<f64>,
    pub at: Vec<f64>,
    pub re: Vec<Vec<f64>>,
    pub im: Vec<Vec<f64>>,
}

impl ReceptanceResult {
    /// CSV per docs/usage.md: `f_hz`, then re and im per position in m/N (shortest exact digits).
    /// The CLI prints it and the page exports it.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("f_hz");
        for x in &self.at {
            out.push_str(&format!(",re_x{x},im_x{x}"));
        }
        out.push('\n');
        for (i, f) in self.f.iter().enumerate() {
            out.push_str(&format!("{f}"));
            for (re, im) in self.re.iter().zip(&self.im) {
                out.push_str(&format!(",{:e},{:e}", re[i], im[i]));
            }
            out.push('\n');
        }
        out
    }
}

/// A loading-point history as CSV `t_s,x_m,w_m` (docs/model.md).
pub fn history_csv(h: &crate::time::moving::History) -> String {
    let mut out = String::from("t_s,x_m,w_m\n");
    for i in 0..h.t.len() {
        out.push_str(&format!("{},{},{:e}\n", h.t[i], h.x[i], h.w[i]));
    }
    out
}

/// Complex rows → (real parts, imaginary parts), row by row (for CSV-free outputs: wasm arrays,
/// golden files).
pub fn split_complex(rows: &[Vec<num_complex::Complex64>]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let part = |g: fn(&num_complex::Complex64) -> f64| -> Vec<Vec<f64>> {
        rows.iter().map(|r| r.iter().map(g).collect()).collect()
    };
    (part(|v| v.re), part(|v| v.im))
}

pub fn model(v: Option<&Value>) -> Result<Params, Error> {
    let p = match v {
        None | Some(Value::Null) => Params::default(),
        Some(v) => Params::from_json(v)?,
    };
    p.validate()?;
    Ok(p)
}

pub fn method(name: Option<&str>, bays: Option<usize>) -> Result<Method, Error> {
    match (name.unwrap_or("periodic"), bays) {
        ("periodic", None) => Ok(Method::Periodic),
        ("periodic", Some(_)) => Err(Error::input("bays", "only applies to `method` finite")),
        ("finite", Some(b)) if (1..=MAX_BAYS).contains(&b) => Ok(Method::Finite { bays: b }),
        ("finite", Some(b)) => Err(Error::input(
            "bays",
            format!("= {b} must be in 1..={MAX_BAYS}"),
        )),
        ("finite", None) => Err(Error::input("bays", "is required with `method` finite")),
        (other, _) => Err(Error::input(
            "method",
            format!("'{other}' is unknown; use periodic or finite"),
        )),
    }
}

impl ReceptanceRequest {
    pub fn run(&self) -> Result<ReceptanceResult, Error> {
        let p = model(self.model.as_ref())?;
        let m = method(self.method.as_deref(), self.bays)?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        if let Method::Finite { bays } = m {
            grid::check_work(
                f.len() * bays,
                grid::MAX_BAY_SOLVES,
                "bays",
                &format!("{} frequencies × {bays} bays", f.len()),
            )?;
        }
        check_positions(&self.at, "at")?;
        if let Some(xi) = self.source {
            check_positions(&[xi], "source")?;
        }
        let table = receptance::table(&p, &f, &self.at, m, self.source, &self.defects)?;
        let n = self.at.len();
        let re = (0..n)
            .map(|j| table.iter().map(|row| row[j].re).collect())
            .collect();
        let im = (0..n)
            .map(|j| table.iter().map(|row| row[j].im).collect())
            .collect();
        Ok(ReceptanceResult {
            f,
            at: self.at.clone(),
            re,
            im,
        })
    }
}

/// A moving-load receptance request: H_V(x, f) at each x of `at`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingRequest {
    #[serde(default)]
    pub model: Option<Value>,
    /// Load speed V, m/s.
    pub speed: f64,
    pub fmin: f64,
    pub fmax: f64,
    pub df: f64,
    pub at: Vec<f64>,
    /// `preview`: the page's first answer while the user types (docs/usage.md).
    #[serde(default)]
    pub resolution: crate::time::green::Resolution,
}

/// H_V table plus the accuracy report of the Green's functions behind it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MovingResult {
    pub table: ReceptanceResult,
    pub band_error: f64,
    pub tail: f64,
    pub window: crate::time::green::Window,
}

impl MovingRequest {
    pub fn run(&self) -> Result<MovingResult, Error> {
        let p = model(self.model.as_ref())?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        check_positions(&self.at, "at")?;
        let r = crate::time::moving::moving_receptance_as(
            &p,
            self.speed,
            &f,
            &self.at,
            self.resolution,
        )?;
        let re =
            r.h.iter()
                .map(|row| row.iter().map(|h| h.re).collect())
                .collect();
        let im =
            r.h.iter()
                .map(|row| row.iter().map(|h| h.im).collect())
                .collect();
        Ok(MovingResult {
            table: ReceptanceResult {
                f,
                at: self.at.clone(),
                re,
                im,
            },
            band_error: r.band_error,
            tail: r.tail,
            window: r.window,
        })
    }
}

pub use super::interaction_specs::InteractionSpecs;
/// The force of a time history (one type for the requests and the solver).
pub use crate::time::moving::Force;

/// A loading-point time history request (paper eq. 2.8).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HistoryRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub speed: f64,
    pub force: Force,
    pub duration: f64,
    /// Start position of the load, m from a sleeper.
    #[serde(default)]
    pub x0: f64,
    /// Largest time step wanted, s (the solver may take a smaller one).
    #[serde(default)]
    pub dt: Option<f64>,
    /// `preview`: the page's first answer while the user types (docs/usage.md).
    #[serde(default)]
    pub resolution: crate::time::green::Resolution,
}

impl HistoryRequest {
    pub fn run(&self) -> Result<crate::time::moving::History, Error> {
        let p = model(self.model.as_ref())?;
        let force = self.force.clone();
        crate::time::moving::history_as(
            &p,
            self.speed,
            self.x0,
            &force,
            self.duration,
            self.dt,
            self.resolution,
        )
    }
}

/// A Green's-function request: unit impulse at `source` at t = 0, response at `at`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GreenRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub at: f64,
    pub source: f64,
    pub duration: f64,
    /// Frequency band to resolve, Hz (the window adds a margin).
    pub band: f64,
}

impl GreenRequest {
    pub fn run(&self) -> Result<crate::time::green::Green, Error> {
        let p = model(self.model.as_ref())?;
        crate::time::green::green(&p, self.at, self.source, self.duration, self.band)
    }
}

/// A Green's-matrix request (paper §2): load at `speed` starting at `x0`, lags to `duration`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GreensMatrixRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub speed: f64,
    #[serde(default)]
    pub x0: f64,
    pub duration: f64,
    /// Frequency band to resolve, Hz.
    pub band: f64,
}

impl GreensMatrixRequest {
    pub fn run(&self) -> Result<crate::time::moving::GreensMatrix, Error> {
        let p = model(self.model.as_ref())?;
        crate::time::moving::greens_matrix(&p, self.speed, self.x0, self.duration, self.band)
    }
}

/// The support alone over a frequency grid: its dynamic stiffness on (w, θ) and the
/// responses of its own dofs per unit rail motion.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub fmin: f64,
    pub fmax: f64,
    pub df: f64,
}

/// `k[c][i]`: K_ww (c = 0) and K_θθ (c = 1) at frequency i (N/m, N m/rad; K is diagonal);
/// `per_w[dof][i]`, `per_theta[dof][i]`: support dof (x, z, α, u, v) per unit w / per unit θ.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SupportResult {
    pub f: Vec<f64>,
    pub k: [Vec<num_complex::Complex64>; 2],
    pub per_w: Vec<Vec<num_complex::Complex64>>,
    pub per_theta: Vec<Vec<num_complex::Complex64>>,
}

impl SupportRequest {
    pub fn run(&self) -> Result<SupportResult, Error> {
        let p = model(self.model.as_ref())?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        let mut r = SupportResult {
            f: f.clone(),
            k: [Vec::new(), Vec::new()],
            per_w: vec![Vec::new(); 5],
            per_theta: vec![Vec::new(); 5],
        };
        for &fi in &f {
            let om = num_complex::Complex64::new(2.0 * std::f64::consts::PI * fi, 0.0);
            let s = crate::track::support::Support::new(&p, om, if fi > 0.0 { 1.0 } else { 0.0 })?;
            r.k[0].push(s.k[(0, 0)]);
            r.k[1].push(s.k[(1, 1)]);
            for d in 0..5 {
                r.per_w[d].push(s.responses[(d, 0)]);
                r.per_theta[d].push(s.responses[(d, 1)]);
            }
        }
        let all = r.k.iter().chain(&r.per_w).chain(&r.per_theta).flatten();
        if !all.clone().all(|v| v.is_finite()) {
            return Err(Error::param(
                "model",
                "support response is unbounded (an undamped support resonance on the grid?)",
            ));
        }
        Ok(r)
    }
}

/// The support at the sleeper x = 0 under a unit vertical force on the rail at `source`
/// (default 0, above that sleeper): rail w there and the support dofs (x, z, α, u, v), per N.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportReceptanceRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub fmin: f64,
    pub fmax: f64,
    pub df: f64,
    #[serde(default)]
    pub source: Option<f64>,
}

/// `rows[c][i]`: row c of [`crate::time::support_forces::ROWS`] (rail w at the sleeper, the support
/// dofs, pad and subgrade force) at frequency i, per newton at `source` (m/N, rad/N, N/N).
#[derive(Clone, Debug, serde::Serialize)]
pub struct SupportReceptanceResult {
    pub f: Vec<f64>,
    pub source: f64,
    pub rows: Vec<Vec<num_complex::Complex64>>,
}

impl SupportReceptanceRequest {
    pub fn run(&self) -> Result<SupportReceptanceResult, Error> {
        let p = model(self.model.as_ref())?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        let source = self.source.unwrap_or(0.0);
        check_positions(&[source], "source")?;
        let table = crate::time::support_forces::receptance(&p, &f, source)?;
        let rows = (0..crate::time::support_forces::ROWS.len())
            .map(|c| table.iter().map(|r| r[c]).collect())
            .collect();
        Ok(SupportReceptanceResult { f, source, rows })
    }
}

/// The sleeper at x = 0 under a moving load (time domain).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportHistoryRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub speed: f64,
    pub force: Force,
    pub duration: f64,
    #[serde(default)]
    pub x0: f64,
    /// `preview`: the page's first answer while the user types (docs/usage.md).
    #[serde(default)]
    pub resolution: crate::time::green::Resolution,
}

impl SupportHistoryRequest {
    pub fn run(&self) -> Result<crate::time::support_forces::SupportHistory, Error> {
        let p = model(self.model.as_ref())?;
        crate::time::support_forces::moving_history_as(
            &p,
            self.speed,
            self.x0,
            &self.force,
            self.duration,
            self.resolution,
        )
    }
}

/// CSV `t_s,x_m`, then every row of [`crate::time::support_forces::ROWS`] (m, rad, N).
pub fn support_history_csv(h: &crate::time::support_forces::SupportHistory) -> String {
    let mut out = String::from("t_s,x_m");
    for r in crate::time::support_forces::ROWS {
        out.push_str(&format!(",{r}"));
    }
    out.push('\n');
    for i in 0..h.t.len() {
        out.push_str(&format!("{},{}", h.t[i], h.x[i]));
        for r in &h.rows {
            out.push_str(&format!(",{:e}", r[i]));
        }
        out.push('\n');
    }
    out
}

/// CSV `f_hz`, then re/im of every row of [`crate::time::support_forces::ROWS`] per unit force.
pub fn support_receptance_csv(r: &SupportReceptanceResult) -> String {
    let mut out = String::from("f_hz");
    for d in crate::time::support_forces::ROWS {
        out.push_str(&format!(",re_{d},im_{d}"));
    }
    out.push('\n');
    for (i, f) in r.f.iter().enumerate() {
        out.push_str(&format!("{f}"));
        for row in &r.rows {
            out.push_str(&format!(",{:e},{:e}", row[i].re, row[i].im));
        }
        out.push('\n');
    }
    out
}

/// Floquet propagation constants over a frequency grid (dispersion diagram).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispersionRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub fmin: f64,
    pub fmax: f64,
    pub df: f64,
}

impl DispersionRequest {
    pub fn run(&self) -> Result<(Params, Vec<crate::track::dispersion::Waves>), Error> {
        let p = model(self.model.as_ref())?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        Ok((p.clone(), crate::track::dispersion::dispersion(&p, &f)?))
    }
}

/// CSV: per wave (least attenuated first) α (Np/bay), β (rad/bay) and the decay in dB/m.
pub fn dispersion_csv(p: &Params, waves: &[crate::track::dispersion::Waves]) -> String {
    let mut out = String::from(
        "f_hz,alpha1_np_per_bay,beta1_rad_per_bay,decay1_db_per_m,alpha2_np_per_bay,beta2_rad_per_bay,decay2_db_per_m\n",
    );
    for w in waves {
        let db = w.decay_db_per_m(p.d);
        out.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            w.f, w.alpha[0], w.beta[0], db[0], w.alpha[1], w.beta[1], db[1]
        ));
    }
    out
}

/// Track decay rates per one-third-octave band (EN 15461 and from the Floquet wave).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecayRequest {
    #[serde(default)]
    pub model: Option<Value>,
    /// Lowest and highest band centre, Hz (default 100 and 5000, EN 15461's range).
    #[serde(default)]
    pub fmin: Option<f64>,
    #[serde(default)]
    pub fmax: Option<f64>,
    /// Receiver distances from the mid-span excitation in sleeper spans (default EN 15461's).
    #[serde(default)]
    pub spans: Option<Vec<f64>>,
    /// Frequencies per band (default 10).
    #[serde(default)]
    pub per_band: Option<usize>,
}

impl DecayRequest {
    pub fn run(&self) -> Result<Vec<crate::track::dispersion::BandDecay>, Error> {
        let p = model(self.model.as_ref())?;
        let (lo, hi) = (self.fmin.unwrap_or(100.0), self.fmax.unwrap_or(5000.0));
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi >= lo && hi <= 20_000.0) {
            return Err(Error::input(
                "bands",
                format!("{lo}:{hi} must be 0 < FMIN ≤ FMAX ≤ 20000 Hz"),
            ));
        }
        let bands = crate::track::dispersion::third_octave_bands(lo, hi);
        if bands.is_empty() {
            return Err(Error::input(
                "bands",
                "contains no one-third-octave band centre",
            ));
        }
        let spans = self
            .spans
            .clone()
            .unwrap_or_else(|| crate::track::dispersion::EN15461_SPANS.to_vec());
        if spans.len() > 500 || spans.iter().any(|s| !s.is_finite() || *s > 1000.0) {
            return Err(Error::input(
                "spans",
                "at most 500 finite distances ≤ 1000 spans",
            ));
        }
        crate::track::dispersion::decay_rates(&p, &bands, &spans, self.per_band.unwrap_or(10))
    }
}

pub fn decay_csv(r: &[crate::track::dispersion::BandDecay]) -> String {
    let mut out =
        String::from("band_hz,tdr_en15461_db_per_m,tdr_floquet_db_per_m,exact_centre_hz\n");
    for b in r {
        out.push_str(&format!(
            "{},{},{},{}\n",
            b.nominal, b.tdr, b.tdr_wave, b.fc
        ));
    }
    out
}

/// A parameter sweep: `param` over `values` (or `from`..`to` in `n` steps, `log` spacing).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub param: String,
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    #[serde(default)]
    pub from: Option<f64>,
    #[serde(default)]
    pub to: Option<f64>,
    #[serde(default)]
    pub n: Option<usize>,
    #[serde(default)]
    pub log: bool,
    pub fmin: f64,
    pub fmax: f64,
    pub df: f64,
    pub x: f64,
}

/// `re[v][i]`, `im[v][i]`: H(x, x, f_i) for value v, m/N.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SweepResult {
    pub param: String,
    pub values: Vec<f64>,
    pub f: Vec<f64>,
    pub x: f64,
    pub re: Vec<Vec<f64>>,
    pub im: Vec<Vec<f64>>,
}

impl SweepRequest {
    pub fn values(&self) -> Result<Vec<f64>, Error> {
        match (&self.values, self.from, self.to, self.n) {
            (Some(v), None, None, None) => {
                crate::params::info(&self.param)?;
                if v.is_empty() || v.len() > crate::analysis::sweep::MAX_VALUES {
                    return Err(Error::input(
                        "n",
                        format!("needs 1..={} values", crate::analysis::sweep::MAX_VALUES),
                    ));
                }
                let mut p = Params::default();
                for x in v {
                    p.set(&self.param, *x)?;
                }
                Ok(v.clone())
            }
            (None, Some(a), Some(b), Some(n)) => {
                crate::analysis::sweep::values(&self.param, a, b, n, self.log)
            }
            _ => Err(Error::input(
                "range",
                "give either values, or from, to and n",
            )),
        }
    }

    pub fn run(&self, threads: usize) -> Result<SweepResult, Error> {
        let p = model(self.model.as_ref())?;
        let values = self.values()?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        check_positions(&[self.x], "at")?;
        grid::check_work(
            values.len() * f.len(),
            grid::MAX_SOLVES,
            "n",
            &format!("{} values × {} frequencies", values.len(), f.len()),
        )?;
        let rows = crate::analysis::sweep::sweep(&p, &self.param, &values, &f, self.x, threads)?;
        let (re, im) = split_complex(&rows);
        Ok(SweepResult {
            param: self.param.clone(),
            values,
            f,
            x: self.x,
            re,
            im,
        })
    }
}

/// CSV, one row per (value, frequency): `<param>,f_hz,re,im` (SI, m/N).
pub fn sweep_csv(r: &SweepResult) -> String {
    let mut out = format!("{},f_hz,re_x{},im_x{}\n", r.param, r.x, r.x);
    for (v, (re, im)) in r.values.iter().zip(r.re.iter().zip(&r.im)) {
        for i in 0..r.f.len() {
            out.push_str(&format!("{v},{},{:e},{:e}\n", r.f[i], re[i], im[i]));
        }
    }
    out
}

/// The paper's model beside simpler ones ([`crate::analysis::models::MODELS`]) at one position.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelsRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub fmin: f64,
    pub fmax: f64,
    pub df: f64,
    pub x: f64,
    /// Which models (default all).
    #[serde(default)]
    pub models: Option<Vec<String>>,
}

/// `re[m][i]`, `im[m][i]`: H(x, x, f_i) of model `names[m]`, m/N.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ModelsResult {
    pub names: Vec<String>,
    pub f: Vec<f64>,
    pub re: Vec<Vec<f64>>,
    pub im: Vec<Vec<f64>>,
}

impl ModelsRequest {
    pub fn run(&self) -> Result<ModelsResult, Error> {
        let p = model(self.model.as_ref())?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        check_positions(&[self.x], "at")?;
        let names: Vec<String> = match &self.models {
            Some(m) if !m.is_empty() => m.clone(),
            _ => crate::analysis::models::MODELS
                .iter()
                .map(|m| m.0.to_string())
                .collect(),
        };
        grid::check_work(
            f.len() * names.len(),
            grid::MAX_SOLVES,
            "freqs",
            &format!("{} frequencies × {} models", f.len(), names.len()),
        )?;
        let rows = names
            .iter()
            .map(|name| crate::analysis::models::receptance(&p, name, &f, self.x))
            .collect::<Result<Vec<_>, _>>()?;
        let (re, im) = split_complex(&rows);
        Ok(ModelsResult { names, f, re, im })
    }
}

/// CSV `f_hz`, then re/im per model (m/N).
pub fn models_csv(r: &ModelsResult) -> String {
    let mut out = String::from("f_hz");
    for n in &r.names {
        out.push_str(&format!(",re_{n},im_{n}"));
    }
    out.push('\n');
    for i in 0..r.f.len() {
        out.push_str(&format!("{}", r.f[i]));
        for (re, im) in r.re.iter().zip(&r.im) {
            out.push_str(&format!(",{:e},{:e}", re[i], im[i]));
        }
        out.push('\n');
    }
    out
}

/// Measured data as the page sends it: either parsed arrays or the CSV text with its units.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum DataSpec {
    Arrays {
        f: Vec<f64>,
        mag: Vec<f64>,
    },
    Text {
        text: String,
        quantity: crate::analysis::fit::Quantity,
        #[serde(default)]
        db: bool,
    },
}

impl DataSpec {
    pub fn measured(&self) -> Result<crate::analysis::fit::Measured, Error> {
        match self {
            DataSpec::Text { text, quantity, db } => {
                crate::analysis::fit::parse_measured(text, *quantity, *db)
            }
            DataSpec::Arrays { f, mag } => {
                if f.len() != mag.len() {
                    return Err(Error::param("data", "f and mag differ in length"));
                }
                let rows: Vec<_> = (0..f.len()).map(|i| (i + 1, f[i], mag[i], None)).collect();
                crate::analysis::fit::from_points(&rows, crate::analysis::fit::Quantity::Receptance)
            }
        }
    }
}

/// Fit chosen parameters to a measured driving-point receptance at `x`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub data: DataSpec,
    pub x: f64,
    pub free: Vec<crate::analysis::fit::Free>,
}

impl FitRequest {
    pub fn run(
        &self,
    ) -> Result<(crate::analysis::fit::Measured, crate::analysis::fit::Fitted), Error> {
        let p = model(self.model.as_ref())?;
        check_positions(&[self.x], "at")?;
        let data = self.data.measured()?;
        let r = crate::analysis::fit::fit(&p, &data, self.x, &self.free)?;
        Ok((data, r))
    }
}

/// CSV `name,start,fitted,rel_std_error,sensitivity_db` (SI values).
pub fn fit_csv(r: &crate::analysis::fit::Fitted) -> String {
    let mut out = String::from("name,start,fitted,rel_std_error,sensitivity_db\n");
    for k in 0..r.names.len() {
        out.push_str(&format!(
            "{},{},{},{},{}\n",
            r.names[k], r.start[k], r.values[k], r.rel_std_error[k], r.sensitivity_db[k]
        ));
    }
    out
}

/// A wheel rolling over the track (wheel–rail interaction in the time domain).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub setup: crate::wheel_rail::interaction::Setup,
    /// `preview`: the page's first answer while the user types (docs/usage.md).
    #[serde(default)]
    pub resolution: crate::time::green::Resolution,
    /// The error figure's run, rolled elsewhere (the page's second worker, from
    /// [`InteractionRequest::error_run`] on the same model and setup); none: rolled here.
    #[serde(default)]
    pub error_run: Option<crate::wheel_rail::interaction::ErrorRun>,
}

impl InteractionRequest {
    pub fn run(&self) -> Result<crate::wheel_rail::interaction::Interaction, Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::interaction::interaction_given(
            &p,
            &self.setup,
            self.resolution,
            self.error_run.as_ref(),
        )
    }

    /// The run without its error figure (the histories a CSV carries; at the request's
    /// resolution).
    pub fn run_without_figure(&self) -> Result<crate::wheel_rail::interaction::Interaction, Error> {
        match self.resolution {
            crate::time::green::Resolution::Full => {
                let p = model(self.model.as_ref())?;
                crate::wheel_rail::interaction::interaction_without_figure(&p, &self.setup)
            }
            crate::time::green::Resolution::Preview => self.run(),
        }
    }

    /// The error figure's run of this request's full-resolution run alone.
    pub fn error_run(&self) -> Result<crate::wheel_rail::interaction::ErrorRun, Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::interaction::error_run(&p, &self.setup)
    }

    /// Rolls this request's full-resolution run without its error figure's run and keeps it.
    pub fn prepare(&self) -> Result<(), Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::interaction::prepare(&p, &self.setup)
    }

    /// What the sleeper nearest the first impact passes on, for this request's run `r`.
    pub fn sleeper_loads(
        &self,
        r: &crate::wheel_rail::interaction::Interaction,
    ) -> Result<Option<crate::wheel_rail::sleeper_loads::SleeperLoads>, Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::sleeper_loads::sleeper_loads_as(&p, &self.setup, r, self.resolution)
    }
}

/// CSV `t_s`, then every row of [`crate::time::support_forces::ROWS`] (as `support_history_csv`: m,
/// rad, N) of the sleeper nearest the first impact (its index, position and band error in a
/// comment line first); an error naming `output` when there is none (no impact met, or the run
/// ends before the wheels are 1.5 m past).
pub fn sleeper_loads_csv(
    s: &Option<crate::wheel_rail::sleeper_loads::SleeperLoads>,
) -> Result<String, Error> {
    let Some(s) = s else {
        return Err(Error::input(
            "output",
            "no impact with the wheels 1.5 m past its sleeper within the run: nothing for `output` sleeper (lengthen `duration`)",
        ));
    };
    let mut out = format!(
        "# sleeper {} at x = {} m (nearest the first impact's P1); band error {:.1e}\n",
        s.sleeper, s.x, s.band_error
    );
    out.push_str("t_s");
    for r in crate::time::support_forces::ROWS {
        out.push_str(&format!(",{r}"));
    }
    out.push('\n');
    for i in 0..s.t.len() {
        out.push_str(&format!("{}", s.t[i]));
        for row in &s.rows {
            out.push_str(&format!(",{:e}", row[i]));
        }
        out.push('\n');
    }
    Ok(out)
}

/// CSV `t_s,x_m,force_N,wheel_m,rail_m,roughness_m` (displacements down positive, roughness
/// up positive).
/// Further wheels add `force_N_k,wheel_m_k,rail_m_k,roughness_m_k` (k = 2, 3, …; x is the
/// first wheel's).
pub fn interaction_csv(r: &crate::wheel_rail::interaction::Interaction) -> String {
    let mut out = String::from("t_s,x_m,force_N,wheel_m,rail_m,roughness_m");
    for k in 2..r.axles.len() + 2 {
        out.push_str(&format!(
            ",force_N_{k},wheel_m_{k},rail_m_{k},roughness_m_{k}"
        ));
    }
    out.push('\n');
    for i in 0..r.t.len() {
        out.push_str(&format!(
            "{},{},{},{:e},{:e},{:e}",
            r.t[i], r.x[i], r.force[i], r.wheel[i], r.rail[i], r.roughness[i]
        ));
        for a in &r.axles {
            out.push_str(&format!(
                ",{},{:e},{:e},{:e}",
                a.force[i], a.wheel[i], a.rail[i], a.roughness[i]
            ));
        }
        out.push('\n');
    }
    out
}

/// CSV `f_hz,force_N,wheel_m,rail_m`: amplitude spectra over the analysis window.
pub fn interaction_spectrum_csv(r: &crate::wheel_rail::interaction::Interaction) -> String {
    let s = &r.spectra;
    let mut out = String::from("f_hz,force_N,wheel_m,rail_m\n");
    for i in 0..s.f.len() {
        out.push_str(&format!(
            "{},{:e},{:e},{:e}\n",
            s.f[i], s.force[i], s.wheel[i], s.rail[i]
        ));
    }
    out
}

/// CSV `n,f_hz,amplitude_N,phase_rad`: contact force at the sleeper-passing harmonics.
pub fn interaction_harmonics_csv(r: &crate::wheel_rail::interaction::Interaction) -> String {
    let mut out = String::from("n,f_hz,amplitude_N,phase_rad\n");
    for h in &r.harmonics {
        out.push_str(&format!("{},{},{},{}\n", h.n, h.f, h.amplitude, h.phase));
    }
    out
}

/// CSV `wheel,impact,kind,enter_s,leave_s,p1_N,t_p1_s,p2_N,t_p2_s`: the largest forces of every
/// wheel at every impact ([`crate::wheel_rail::interaction::Peak`]; P2 low-passed at 200 Hz).
pub fn interaction_peaks_csv(r: &crate::wheel_rail::interaction::Interaction) -> String {
    let mut out = String::from("wheel,impact,kind,enter_s,leave_s,p1_N,t_p1_s,p2_N,t_p2_s\n");
    for k in &r.peaks {
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            k.wheel, k.impact, k.kind, k.enter, k.leave, k.p1, k.t_p1, k.p2, k.t_p2
        ));
    }
    out
}

/// One paragraph for people: extremes, contact loss, harmonics, error estimates.
pub fn interaction_summary(r: &crate::wheel_rail::interaction::Interaction) -> String {
    let mut s = format!(
        "contact force {:.1} to {:.1} kN after {:.3} s; static Hertz compression {:.2} µm, k_H = {:.3e} N/m; ",
        r.min_force / 1e3,
        r.max_force / 1e3,
        r.settle,
        r.static_compression * 1e6,
        r.contact_stiffness
    );
    match r.first_loss {
        Some(t) => s.push_str(&format!(
            "contact LOST for {:.5} s after {:.3} s ({:.5} s in the whole run, first at {t:.5} s); ",
            r.loss_time_window, r.settle, r.loss_time
        )),
        None => s.push_str("contact never lost; "),
    }
    let h: Vec<String> = r
        .harmonics
        .iter()
        .skip(1)
        .take(4)
        .map(|h| format!("{:.0} Hz {:.2} kN", h.f, h.amplitude / 1e3))
        .collect();
    if !h.is_empty() {
        s.push_str(&format!("sleeper passing: {}; ", h.join(", ")));
    }
    if !r.peaks.is_empty() {
        let each: Vec<String> = r
            .peaks
            .iter()
            .take(4)
            .map(|k| {
                format!(
                    "wheel {} {} at {:.4} s P1 {:.1} kN, P2 {:.1} kN",
                    k.wheel,
                    k.kind,
                    k.enter.max(0.0),
                    k.p1 / 1e3,
                    k.p2 / 1e3
                )
            })
            .collect();
        let more = if r.peaks.len() > 4 {
            format!(" (and {} more: --output peaks)", r.peaks.len() - 4)
        } else {
            String::new()
        };
        s.push_str(&format!(
            "impacts (P2 low-passed at {:.0} Hz): {}{more}; ",
            crate::wheel_rail::interaction::P2_CUTOFF,
            each.join("; ")
        ));
    }
    let largest = if r.axles.is_empty() {
        ""
    } else {
        ", the wheels' largest"
    };
    s.push_str(&format!(
        "step {:.3e} s; error bound {:.1e} of the static load (band and time step{largest}), kernel tail {:.1e}",
        r.dt, r.band_error, r.tail
    ));
    if !r.axles.is_empty() {
        let each: Vec<String> = r
            .axles
            .iter()
            .enumerate()
            .map(|(k, a)| {
                let lost = if a.first_loss.is_some() {
                    format!(", contact lost {:.5} s", a.loss_time_window)
                } else {
                    String::new()
                };
                format!(
                    "wheel {} ({:.3} m behind) {:.1} to {:.1} kN{lost}, error bound {:.1e}",
                    k + 2,
                    a.behind,
                    a.min_force / 1e3,
                    a.max_force / 1e3,
                    a.band_error
                )
            })
            .collect();
        s.push_str(&format!(
            "; {}; positions rounded to whole steps by at most {:.1} mm; {} pair kernels (left out: those below {:.1e} of a wheel's own)",
            each.join("; "),
            r.axle_rounding * 1e3,
            r.pair_kernels,
            r.pair_cut.max(crate::wheel_rail::interaction::PAIR_CUT)
        ));
    }
    s
}

/// The time-domain Green's functions as CSV `t_s,g_w,g_x,g_z,g_alpha,g_u,g_v`.
pub fn green_csv(g: &crate::time::green::Green) -> String {
    let mut out = String::new();
    out.push_str("t_s,g_w,g_x,g_z,g_alpha,g_u,g_v\n");
    for i in 0..g.t.len() {
        out.push_str(&format!("{},{:e}", g.t[i], g.w[i]));
        for s in &g.support {
            out.push_str(&format!(",{:e}", s[i]));
        }
        out.push('\n');
    }
    out
}

/// The Green's matrix as CSV: header `x_m/t_s` and the lags, one row per receiver.
pub fn greens_matrix_csv(m: &crate::time::moving::GreensMatrix) -> String {
    let mut out = String::new();
    out.push_str("x_m/t_s");
    for j in 0..m.g.first().map_or(0, |r| r.len()) {
        out.push_str(&format!(",{}", j as f64 * m.dt));
    }
    out.push('\n');
    for (x, row) in m.x.iter().zip(&m.g) {
        out.push_str(&format!("{x}"));
        for v in row {
            out.push_str(&format!(",{v:e}"));
        }
        out.push('\n');
    }
    out
}

/// The support alone as CSV: K_ww, K_tt, then the support dofs per unit rail displacement.
pub fn support_csv(r: &SupportResult) -> String {
    let mut out = String::new();
    out.push_str("f_hz,re_kww,im_kww,re_ktt,im_ktt");
    for d in crate::track::support::SUPPORT_DOFS {
        out.push_str(&format!(",re_{d}_per_w,im_{d}_per_w"));
    }
    out.push('\n');
    for i in 0..r.f.len() {
        out.push_str(&format!("{}", r.f[i]));
        for v in [r.k[0][i], r.k[1][i]]
            .iter()
            .chain(r.per_w.iter().map(|c| &c[i]))
        {
            out.push_str(&format!(",{:e},{:e}", v.re, v.im));
        }
        out.push('\n');
    }
    out
}

/// The parameter table of a model as CSV (name, symbol, value, SI unit, display unit, power,
/// group, allowed range, description).
pub fn params_csv(p: &crate::params::Params) -> String {
    let mut out = String::new();
    out.push_str("name,symbol,value,unit,shown_as,power,group,range,description\n");
    let quote = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
    for info in crate::params::PARAMS {
        let v = p.get(info.name).unwrap_or(f64::NAN);
        let v = if v == f64::INFINITY {
            "rigid".to_string()
        } else {
            format!("{v}")
        };
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            info.name,
            info.symbol,
            v,
            info.unit,
            info.display_unit,
            info.power,
            info.group,
            quote(&info.range.describe()),
            quote(info.description)
        ));
    }
    out
}
