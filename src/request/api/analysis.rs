//! The analyses beyond the paper's figures: a parameter sweep, the simpler models beside the
//! paper's, the fit to a measured receptance.

use super::*;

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
