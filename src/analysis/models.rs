//! Simpler track models a user knows, beside the paper's, to show what each refinement of the
//! paper changes. Each is the paper's model with one simplification:
//!
//! - `euler-bernoulli`: Euler–Bernoulli rail (no shear deformation: κG ×10⁶; no rotary
//!   inertia: ρ = 0) instead of Timoshenko;
//! - `continuous`: the support's dynamic stiffness spread over its bay (K/d) instead of discrete
//!   supports (no pinned-pinned resonance, no difference mid-span / above a sleeper);
//! - `vertical-pad`: the rail pad acts vertically only (kx = cx = ka = ca = 0);
//! - `zhai`: the subgrade as one Kelvin–Voigt element (ks, cs) as in Zhai et al. (no Maxwell
//!   branch);
//! - `nielsen`: ballast and subgrade as two Kelvin–Voigt elements in series as in Nielsen (no
//!   ballast mass, no Maxwell branch).

use crate::error::Error;
use crate::params::Params;
use crate::track::periodic::Frequency;
use num_complex::Complex64 as C64;

/// Names and one-line descriptions, in display order.
pub const MODELS: &[(&str, &str)] = &[
    ("paper", "the paper's model (Timoshenko rail, 3-directional pad, 3-dof sleeper, ballast mass, KV/Maxwell subgrade)"),
    ("euler-bernoulli", "Euler–Bernoulli rail instead of Timoshenko (no shear, no rotary inertia)"),
    ("continuous", "continuous support (K/d per metre) instead of discrete sleepers"),
    ("vertical-pad", "rail pad acting vertically only (kx = cx = ka = ca = 0)"),
    ("zhai", "subgrade as one Kelvin–Voigt element (Zhai et al.; no Maxwell branch)"),
    ("nielsen", "ballast and subgrade as two Kelvin–Voigt elements in series (Nielsen; no ballast mass, no Maxwell branch)"),
];

/// The parameters of a simpler model and whether its supports are continuous.
pub fn variant(p: &Params, name: &str) -> Result<(Params, bool), Error> {
    let mut q = p.clone();
    let continuous = match name {
        "paper" => false,
        "euler-bernoulli" => {
            q.G *= 1e6;
            q.rho = 0.0;
            false
        }
        "continuous" => true,
        "vertical-pad" => {
            q.kx = 0.0;
            q.cx = 0.0;
            q.ka = 0.0;
            q.ca = 0.0;
            false
        }
        "zhai" => {
            q.ks1 = 0.0;
            q.cs1 = 0.0;
            false
        }
        "nielsen" => {
            q.Mb = 0.0;
            q.ks1 = 0.0;
            q.cs1 = 0.0;
            false
        }
        _ => {
            return Err(Error::input(
                "models",
                format!(
                    "'{name}' is unknown; known: {}",
                    MODELS.iter().map(|m| m.0).collect::<Vec<_>>().join(", ")
                ),
            ))
        }
    };
    Ok((q, continuous))
}

/// Driving-point receptance H(x, x, f) of model `name` at each frequency, m/N.
pub fn receptance(p: &Params, name: &str, freqs: &[f64], x: f64) -> Result<Vec<C64>, Error> {
    p.validate()?;
    let (q, continuous) = variant(p, name)?;
    freqs
        .iter()
        .map(|&f| {
            let plan = if continuous {
                Frequency::continuous(&q, f)?
            } else {
                Frequency::new(&q, f)?
            };
            plan.driving_point(x)
        })
        .collect()
}
