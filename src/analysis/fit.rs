//! Measured receptances: reading them (receptance, mobility or accelerance; linear or dB;
//! optional phase) and fitting chosen model parameters to them by least squares on the log
//! magnitude, with bounds, using the `levenberg-marquardt` crate (MINPACK's algorithm).
//!
//! Bounds are kept by the transform p = lo + (hi − lo)(1 + sin u)/2 (the fit runs on u), the
//! residuals are 20 lg(|H_model(f_i)| / |H_measured(f_i)|) dB, the Jacobian is a forward
//! difference in u. Reported: the fitted values, the RMS residual before and after, each
//! parameter's sensitivity (RMS over the data of ∂L/∂ln p, dB per unit of ln p) and its standard
//! error from (JᵀJ)⁻¹ s², s² = RSS/(m − n), J in ln p.

use crate::error::Error;
use crate::params::{self, Params};
use crate::track::periodic::Frequency;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn};
use std::f64::consts::PI;

/// What a measured file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// m/N
    Receptance,
    /// m/(s N)
    Mobility,
    /// m/(s² N)
    Accelerance,
}

/// A measured curve as receptance: f (Hz, ascending), |H| (m/N), phase of H (degrees) if given.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Measured {
    pub f: Vec<f64>,
    pub mag: Vec<f64>,
    pub phase: Option<Vec<f64>>,
}

/// Reads CSV text `f, magnitude[, phase in degrees]` (comma, semicolon or tab separated; lines
/// starting with # and a header line are skipped). `db`: magnitudes are dB re 1 unit.
use crate::table::Row;

/// How the minimiser stopped, in words for the summary (not its Debug form).
fn termination_text(t: &levenberg_marquardt::TerminationReason) -> String {
    use levenberg_marquardt::TerminationReason as T;
    match t {
        T::Converged {
            ftol: true,
            xtol: true,
        } => "converged (residual and parameters)".into(),
        T::Converged { ftol: true, .. } => "converged (residual)".into(),
        T::Converged { .. } => "converged (parameters)".into(),
        T::ResidualsZero => "converged (zero residual)".into(),
        T::Orthogonal => "converged (gradient orthogonal to the residual)".into(),
        T::LostPatience => "stopped: too many evaluations, not converged".into(),
        T::NoImprovementPossible(why) => format!("stopped: no further improvement ({why})"),
        T::Numerical(why) => format!("stopped: numerical trouble ({why})"),
        other => format!("stopped: {other:?}"),
    }
}

pub fn parse_measured(text: &str, quantity: Quantity, db: bool) -> Result<Measured, Error> {
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let nums = match crate::table::row(line) {
            Row::Blank => continue,
            Row::Text if rows.is_empty() => continue, // a header
            Row::Text => {
                return Err(Error::param(
                    "data",
                    format!("line {}: '{}' is not numbers", i + 1, line.trim()),
                ))
            }
            Row::DecimalComma => {
                return Err(Error::param(
                    "data",
                    format!(
                        "line {}: '{}' has decimal commas: write decimal points (1.5, not 1,5)",
                        i + 1,
                        line.trim()
                    ),
                ))
            }
            Row::Numbers(v) => v,
        };
        if nums.len() < 2 || nums.len() > 3 {
            return Err(Error::param(
                "data",
                format!("line {}: needs f, magnitude and optionally phase", i + 1),
            ));
        }
        let m = if db {
            10f64.powf(nums[1] / 20.0)
        } else {
            nums[1]
        };
        rows.push((i + 1, nums[0], m, nums.get(2).copied()));
    }
    from_points(&rows, quantity)
}

/// Checks (line, f, magnitude, phase) points and converts them to receptance: H = Y/(iω) =
/// −A/ω² for mobility Y and accelerance A.
pub fn from_points(
    rows: &[(usize, f64, f64, Option<f64>)],
    quantity: Quantity,
) -> Result<Measured, Error> {
    if rows.len() < 2 {
        return Err(Error::param("data", "needs at least two points"));
    }
    if rows.len() > 100_000 {
        return Err(Error::param("data", "more than 100000 points"));
    }
    let with_phase = rows[0].3.is_some();
    let (mut f, mut mag, mut phase) = (Vec::new(), Vec::new(), Vec::new());
    for &(line, fi, m, ph) in rows {
        if ph.is_some() != with_phase {
            return Err(Error::param(
                "data",
                format!("line {line}: some lines have a phase, some not"),
            ));
        }
        if !(fi.is_finite() && fi > 0.0 && m.is_finite() && m > 0.0) {
            return Err(Error::param(
                "data",
                format!("line {line}: f must be > 0 Hz and the magnitude > 0 (finite)"),
            ));
        }
        if f.last().is_some_and(|&l| fi <= l) {
            return Err(Error::param(
                "data",
                format!("line {line}: frequencies must increase"),
            ));
        }
        let om = 2.0 * PI * fi;
        let (scale, shift) = match quantity {
            Quantity::Receptance => (1.0, 0.0),
            Quantity::Mobility => (1.0 / om, -90.0),
            Quantity::Accelerance => (1.0 / (om * om), -180.0),
        };
        f.push(fi);
        mag.push(m * scale);
        if let Some(p) = ph {
            if !p.is_finite() {
                return Err(Error::param(
                    "data",
                    format!("line {line}: the phase is not finite"),
                ));
            }
            phase.push((p + shift + 180.0).rem_euclid(360.0) - 180.0);
        }
    }
    Ok(Measured {
        f,
        mag,
        phase: with_phase.then_some(phase),
    })
}

/// One parameter to fit, with its bounds (SI).
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
pub struct Free {
    pub name: String,
    pub lo: f64,
    pub hi: f64,
}

/// The outcome of a fit.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Fitted {
    pub names: Vec<String>,
    pub start: Vec<f64>,
    pub values: Vec<f64>,
    /// RMS of the dB residuals at the start and at the end.
    pub rms_start_db: f64,
    pub rms_db: f64,
    /// RMS over the data of ∂L/∂ln p_j, dB.
    pub sensitivity_db: Vec<f64>,
    /// Standard error of ln p_j (≈ relative error of p_j); NaN if not determined.
    pub rel_std_error: Vec<f64>,
    /// Residual evaluations and the solver's reason to stop.
    pub evaluations: usize,
    pub termination: String,
    /// The model's level at the data's frequencies after the fit, dB re 1 m/N.
    pub level_db: Vec<f64>,
}

fn levels(p: &Params, f: &[f64], x: f64) -> Result<Vec<f64>, Error> {
    f.iter()
        .map(|&fi| Ok(20.0 * Frequency::new(p, fi)?.driving_point(x)?.norm().log10()))
        .collect()
}

struct Problem<'a> {
    base: &'a Params,
    free: &'a [Free],
    f: &'a [f64],
    target: Vec<f64>,
    x: f64,
    u: DVector<f64>,
}

impl Problem<'_> {
    fn model(&self, u: &DVector<f64>) -> Result<Params, Error> {
        let mut p = self.base.clone();
        for (fr, ui) in self.free.iter().zip(u.iter()) {
            p.set(&fr.name, fr.lo + (fr.hi - fr.lo) * 0.5 * (1.0 + ui.sin()))?;
        }
        Ok(p)
    }
    fn residuals_at(&self, u: &DVector<f64>) -> Option<DVector<f64>> {
        let p = self.model(u).ok()?;
        let l = levels(&p, self.f, self.x).ok()?;
        let r: Vec<f64> = l.iter().zip(&self.target).map(|(a, b)| a - b).collect();
        r.iter()
            .all(|v| v.is_finite())
            .then(|| DVector::from_vec(r))
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, u: &DVector<f64>) {
        self.u.copy_from(u);
    }
    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        self.residuals_at(&self.u)
    }
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r0 = self.residuals_at(&self.u)?;
        let mut j = DMatrix::zeros(r0.len(), self.u.len());
        for k in 0..self.u.len() {
            let mut u = self.u.clone();
            let h = 1e-6;
            u[k] += h;
            let r = self.residuals_at(&u)?;
            j.set_column(k, &((r - &r0) / h));
        }
        Some(j)
    }
}

/// Fits `free` parameters of `base` to the measured driving-point receptance at x.
pub fn fit(base: &Params, data: &Measured, x: f64, free: &[Free]) -> Result<Fitted, Error> {
    base.validate()?;
    if free.is_empty() || free.len() > 8 {
        return Err(Error::input("fit", "choose 1 to 8 parameters to fit"));
    }
    if data.f.len() <= free.len() {
        return Err(Error::param(
            "data",
            "needs more points than fitted parameters",
        ));
    }
    let u0 = start_point(base, free)?;
    let target: Vec<f64> = data.mag.iter().map(|m| 20.0 * m.log10()).collect();
    let problem = Problem {
        base,
        free,
        f: &data.f,
        target,
        x,
        u: DVector::from_vec(u0),
    };
    let r0 = problem.residuals().ok_or_else(|| {
        Error::param(
            "model",
            "the starting model has no finite receptance at the data",
        )
    })?;
    let rms = |r: &DVector<f64>| (r.norm_squared() / r.len() as f64).sqrt();
    let rms_start_db = rms(&r0);
    let (problem, report) = LevenbergMarquardt::new()
        .with_patience(60)
        .minimize(problem);
    let p = problem.model(&problem.u)?;
    let r = problem.residuals().unwrap_or(r0);
    let (sensitivity_db, rel_std_error) = errors_in_ln_p(&problem, &p, &r, free);
    Ok(Fitted {
        names: free.iter().map(|f| f.name.clone()).collect(),
        start: free
            .iter()
            .map(|f| base.get(&f.name).unwrap_or(f64::NAN).clamp(f.lo, f.hi))
            .collect(),
        values: free
            .iter()
            .map(|f| p.get(&f.name).unwrap_or(f64::NAN))
            .collect(),
        rms_start_db,
        rms_db: rms(&r),
        sensitivity_db,
        rel_std_error,
        evaluations: report.number_of_evaluations,
        termination: termination_text(&report.termination),
        level_db: levels(&p, &data.f, x)?,
    })
}

/// The start of the search in the transformed coordinates u (p = lo + (hi − lo)(1 + sin u)/2),
/// each parameter checked: named once, finite bounds lo < hi that the model accepts.
fn start_point(base: &Params, free: &[Free]) -> Result<Vec<f64>, Error> {
    let mut u0 = Vec::new();
    for (i, fr) in free.iter().enumerate() {
        let info = params::info(&fr.name)?;
        // The same parameter twice makes the Jacobian singular (NaN standard errors).
        if free[..i].iter().any(|other| other.name == fr.name) {
            return Err(Error::input("fit", format!("{} is listed twice", fr.name)));
        }
        if !(fr.lo.is_finite() && fr.hi.is_finite() && fr.lo < fr.hi) {
            return Err(Error::param(
                info.name,
                format!("bounds {}..{} must be finite with lo < hi", fr.lo, fr.hi),
            ));
        }
        let mut probe = base.clone();
        probe.set(&fr.name, fr.lo)?;
        probe.set(&fr.name, fr.hi)?;
        let v = base.get(&fr.name).unwrap_or(fr.lo).clamp(fr.lo, fr.hi);
        let s = (2.0 * (v - fr.lo) / (fr.hi - fr.lo) - 1.0).clamp(-1.0, 1.0);
        // Start inside (not on a bound, where the transform's derivative vanishes).
        u0.push(s.asin().clamp(-1.4, 1.4));
    }
    Ok(u0)
}

/// Per fitted parameter: the sensitivity of the levels to ln p (dB, rms over the points) and
/// the relative standard error of p, from the Jacobian at the solution:
/// ∂L/∂ln p = ∂L/∂u · p / (dp/du).
fn errors_in_ln_p(
    problem: &Problem,
    p: &Params,
    r: &DVector<f64>,
    free: &[Free],
) -> (Vec<f64>, Vec<f64>) {
    let j = problem
        .jacobian()
        .unwrap_or_else(|| DMatrix::zeros(r.len(), free.len()));
    let mut jl = j.clone();
    for (k, fr) in free.iter().enumerate() {
        let u = problem.u[k];
        let dpdu = (fr.hi - fr.lo) * 0.5 * u.cos();
        let pk = p.get(&fr.name).unwrap_or(f64::NAN);
        let factor = if dpdu.abs() > 1e-300 {
            pk / dpdu
        } else {
            f64::NAN
        };
        jl.column_mut(k).scale_mut(factor);
    }
    let m = r.len() as f64;
    let sensitivity_db = (0..free.len())
        .map(|k| (jl.column(k).norm_squared() / m).sqrt())
        .collect();
    let s2 = r.norm_squared() / (m - free.len() as f64);
    let rel_std_error = match (jl.transpose() * &jl).try_inverse() {
        Some(c) => (0..free.len()).map(|k| (c[(k, k)] * s2).sqrt()).collect(),
        None => vec![f64::NAN; free.len()],
    };
    (sensitivity_db, rel_std_error)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A parameter fitted twice is refused naming --fit: its two Jacobian columns are equal,
    /// so the normal equations are singular and the standard errors came out NaN.
    #[test]
    fn a_parameter_listed_twice_is_refused() {
        let data = Measured {
            f: (1..=20).map(|i| 50.0 * i as f64).collect(),
            mag: vec![1e-9; 20],
            phase: None,
        };
        let kr = |lo: f64, hi: f64| Free {
            name: "kr".into(),
            lo,
            hi,
        };
        let e = fit(
            &Params::default(),
            &data,
            0.0,
            &[kr(1e7, 1e9), kr(2e7, 5e8)],
        )
        .unwrap_err();
        assert_eq!(e.param, "fit");
        assert!(e.message.contains("kr is listed twice"), "{e}");
    }
}
