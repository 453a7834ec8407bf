//! Track defects: a few supports with their own parameters (a hanging sleeper, a soft or
//! missing pad) on an otherwise periodic track.
//!
//! How the Green's functions are built then: the defect at sleeper s_a changes the support's
//! dynamic stiffness on the rail, K → K + ΔK_a (2×2 on (w, θ), [`crate::track::support`]). On the
//! periodic track that is an extra point load g_a = −ΔK_a u(s_a) at the sleeper (the same jump
//! the support makes). With Φ(x) the rail w at x per unit (force, moment) at every defect
//! (1 × 2D, from the periodic Floquet solution) and Ψ the (w, θ) at the defects per unit
//! (force, moment) at the defects (2D × 2D), the loads solve (I + ΔK Ψ) g = −ΔK Φ(ξ)ᵀ for a
//! unit force at ξ, so (Woodbury)
//!
//! ```text
//!   H'(x, ξ) = H(x, ξ) + Φ(x) M Φ(ξ)ᵀ,   M = −(I + ΔK Ψ)⁻¹ ΔK,
//! ```
//!
//! exact, symmetric (reciprocity), and cheap: one 2D × 2D solve per frequency, then any
//! receiver/source pair as for the periodic track. In the time domain the correction is a
//! sum over lines of separable terms, so the moving contact adds running sums per line on top
//! of the periodic Green's matrix (`time/defect_path.rs`).

use crate::error::Error;
use crate::params::{Params, PARAMS};
use crate::track::periodic::{Frequency, Source};
use crate::track::support::Support;
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// One support with its own parameters: the sleeper at x = `sleeper`·d, its pad, sleeper,
/// ballast and subgrade parameters set (SI values) or scaled.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Defect {
    pub sleeper: i64,
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    #[serde(default)]
    pub scale: BTreeMap<String, f64>,
}

/// Most defects on one track.
pub const MAX_DEFECTS: usize = 20;

impl Defect {
    /// The support parameters of this sleeper (the track's with the changes), checked.
    pub fn params(&self, p: &Params) -> Result<Params, Error> {
        let mut q = p.clone();
        let group_ok = |name: &str| -> Result<(), Error> {
            let info = PARAMS
                .iter()
                .find(|i| i.name == name)
                .ok_or_else(|| Error::input("defect", format!("unknown parameter '{name}'")))?;
            if matches!(info.group, "rail") || name == "eta_rail" {
                return Err(Error::input(
                    "defect",
                    format!("'{name}' belongs to the rail; a defect changes one support (pad, sleeper, ballast, subgrade)"),
                ));
            }
            Ok(())
        };
        for (name, v) in &self.set {
            group_ok(name)?;
            q.set(name, *v)
                .map_err(|e| Error::input("defect", format!("sleeper {}: {}", self.sleeper, e)))?;
        }
        for (name, f) in &self.scale {
            group_ok(name)?;
            if !(f.is_finite() && *f >= 0.0) {
                return Err(Error::input(
                    "defect",
                    format!(
                        "sleeper {}: factor {f} for {name} must be ≥ 0",
                        self.sleeper
                    ),
                ));
            }
            let v = q.get(name).unwrap_or(f64::NAN) * f;
            q.set(name, v)
                .map_err(|e| Error::input("defect", format!("sleeper {}: {}", self.sleeper, e)))?;
        }
        Ok(q)
    }
}

/// Checks a defect list: at most [`MAX_DEFECTS`], distinct sleepers, valid parameters.
pub fn check(p: &Params, defects: &[Defect]) -> Result<Vec<Params>, Error> {
    if defects.len() > MAX_DEFECTS {
        return Err(Error::input(
            "defect",
            format!("at most {MAX_DEFECTS} defective supports"),
        ));
    }
    for (i, a) in defects.iter().enumerate() {
        if a.sleeper.unsigned_abs() > 100_000 {
            return Err(Error::input(
                "defect",
                format!("sleeper {} is too far out", a.sleeper),
            ));
        }
        if defects[..i].iter().any(|b| b.sleeper == a.sleeper) {
            return Err(Error::input(
                "defect",
                format!("sleeper {} is given twice", a.sleeper),
            ));
        }
    }
    defects.iter().map(|d| d.params(p)).collect()
}

/// The track with defects at one frequency (plan once, evaluate any pair).
pub struct DefectFrequency<'a> {
    pub q: &'a Frequency,
    /// Unit sources at the defective sleepers.
    pub sources: Vec<Source>,
    pub positions: Vec<f64>,
    /// M = −(I + ΔK Ψ)⁻¹ ΔK, 2D × 2D.
    pub m: DMatrix<C64>,
}

impl<'a> DefectFrequency<'a> {
    /// `supports`: the defects' parameters (from [`check`]), sleepers as in `defects`.
    pub fn new(q: &'a Frequency, defects: &[Defect], supports: &[Params]) -> Result<Self, Error> {
        let nd = defects.len();
        let positions: Vec<f64> = defects.iter().map(|d| d.sleeper as f64 * q.d).collect();
        let sources = positions
            .iter()
            .map(|&s| q.source(s))
            .collect::<Result<Vec<_>, _>>()?;
        let om = C64::new(2.0 * PI * q.f, 0.0);
        let sgn = if q.f > 0.0 { 1.0 } else { 0.0 };
        let mut dk = DMatrix::<C64>::zeros(2 * nd, 2 * nd);
        for (a, sp) in supports.iter().enumerate() {
            let k = Support::new(sp, om, sgn)?.k - q.support.k;
            for r in 0..2 {
                for c in 0..2 {
                    dk[(2 * a + r, 2 * a + c)] = k[(r, c)];
                }
            }
        }
        let mut psi = DMatrix::<C64>::zeros(2 * nd, 2 * nd);
        for (b, src) in sources.iter().enumerate() {
            for (a, &s) in positions.iter().enumerate() {
                let r = q.response(src, s);
                for i in 0..2 {
                    for j in 0..2 {
                        psi[(2 * a + i, 2 * b + j)] = r[(i, j)];
                    }
                }
            }
        }
        let lhs = DMatrix::<C64>::identity(2 * nd, 2 * nd) + &dk * &psi;
        let m = lhs
            .lu()
            .solve(&(-dk))
            .filter(|m| m.iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                Error::input(
                    "defect",
                    format!(
                        "the defective supports make the track singular at f = {} Hz (no support left?)",
                        q.f
                    ),
                )
            })?;
        Ok(DefectFrequency {
            q,
            sources,
            positions,
            m,
        })
    }

    /// Φ(x): rail w at x per unit (force, moment) at each defect.
    pub fn phi(&self, x: f64) -> Vec<C64> {
        let mut out = Vec::with_capacity(2 * self.sources.len());
        for src in &self.sources {
            let r = self.q.response(src, x);
            out.push(r[(0, 0)]);
            out.push(r[(0, 1)]);
        }
        out
    }

    /// Φ(x) M Φ(ξ)ᵀ: what the defects add to H(x, ξ).
    pub fn correction(&self, phx: &[C64], phxi: &[C64]) -> C64 {
        bilinear(self.m.as_slice(), phxi, phx)
    }

    /// H'(x, ξ) of the track with the defects, m/N.
    pub fn receptance(&self, x: f64, xi: f64) -> Result<C64, Error> {
        let h = self.q.receptance(x, xi)?;
        Ok(h + self.correction(&self.phi(x), &self.phi(xi)))
    }
}

/// Σ_rc a_r m[r·n + c] b_c for a square matrix stored as a slice (n = len of b). With
/// nalgebra's column-major slice of M this is bᵀ M a.
pub(crate) fn bilinear(m: &[C64], a: &[C64], b: &[C64]) -> C64 {
    let n = b.len();
    a.iter()
        .zip(m.chunks_exact(n))
        .map(|(ar, row)| ar * row.iter().zip(b).map(|(mrc, bc)| mrc * bc).sum::<C64>())
        .sum()
}
