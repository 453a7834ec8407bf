//! The requests the CLI and the web page make, in one place: both parse their input into
//! these, call them, and only format the result (CSV or typed arrays). No physics here.

use crate::error::Error;
use crate::grid;
use crate::params::Params;
use crate::receptance::{self, Method};
use serde::Deserialize;
use serde_json::Value;

/// Most positions in one request.
pub const MAX_POSITIONS: usize = 1000;
/// Largest |position| accepted, m.
pub const MAX_ABS_POSITION: f64 = 1e5;
/// Most bays of a finite track.
pub const MAX_BAYS: usize = 100_000;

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
}

/// Receptance table: `re[j][i]`, `im[j][i]` for position j and frequency i, m/N.
#[derive(Clone, Debug, PartialEq)]
pub struct ReceptanceResult {
    pub f: Vec<f64>,
    pub at: Vec<f64>,
    pub re: Vec<Vec<f64>>,
    pub im: Vec<Vec<f64>>,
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
        ("periodic", Some(_)) => Err(Error::param("--bays", "only applies to --method finite")),
        ("finite", Some(b)) if (1..=MAX_BAYS).contains(&b) => Ok(Method::Finite { bays: b }),
        ("finite", Some(b)) => Err(Error::param(
            "--bays",
            format!("= {b} must be in 1..={MAX_BAYS}"),
        )),
        ("finite", None) => Err(Error::param("--bays", "is required with --method finite")),
        (other, _) => Err(Error::param(
            "--method",
            format!("'{other}' is unknown; use periodic or finite"),
        )),
    }
}

pub fn check_positions(at: &[f64], flag: &str) -> Result<(), Error> {
    grid::positions(at, flag)?;
    if at.len() > MAX_POSITIONS {
        return Err(Error::param(
            flag,
            format!("has {} positions, more than {MAX_POSITIONS}", at.len()),
        ));
    }
    if let Some(x) = at.iter().find(|x| x.abs() > MAX_ABS_POSITION) {
        return Err(Error::param(
            flag,
            format!("position {x} m is beyond ±{MAX_ABS_POSITION} m"),
        ));
    }
    Ok(())
}

impl ReceptanceRequest {
    pub fn run(&self) -> Result<ReceptanceResult, Error> {
        let p = model(self.model.as_ref())?;
        let m = method(self.method.as_deref(), self.bays)?;
        let f = grid::frequencies(self.fmin, self.fmax, self.df)?;
        check_positions(&self.at, "--at")?;
        if let Some(xi) = self.source {
            check_positions(&[xi], "--source")?;
        }
        let table = receptance::table(&p, &f, &self.at, m, self.source)?;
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
