//! What the support feels: the rail, sleeper and ballast displacements at a sleeper and the
//! forces the support passes on (through the pad to the sleeper, and into the subgrade), per
//! unit force on the rail — for a stationary harmonic force (frequency domain) and for a
//! moving load (time domain, the paper's support Green's functions, eq. 2.6 second line).
//!
//! Forces are positive along the load: F_pad = (kr(1 + iη) + iω cr)(w − z) (pad vertical
//! strain w − z, docs/model.md), F_subgrade = (kb(1 + iη) + iω cb)(z − u) + Mb ω² u (the ballast
//! block's balance, valid for rigid ground too).
//!
//! - here: the rows, the support's stiffness, the stationary receptance;
//! - [`history`]: the sleeper under a moving load (time domain);
//! - `sums`: the moving-load sums at a fixed point (the sleeper, or the rail at any point).

pub mod history;
pub(crate) mod sums;

pub use history::{moving_history, moving_history_as, SupportHistory};

use crate::error::Error;
use crate::params::Params;
use crate::track::periodic::Frequency;
use num_complex::Complex64 as C64;

/// The rows, in order: rail w at the sleeper, the support dofs, the two forces.
pub const ROWS: [&str; 8] = ["w_rail", "x", "z", "alpha", "u", "v", "f_pad", "f_subgrade"];

/// Rows of [`ROWS`] from the rail's (w, θ) at the sleeper (any normalisation).
pub(crate) fn rows(p: &Params, q: &Frequency, rail: [C64; 2]) -> [C64; 8] {
    Stiffness::new(p, q).rows(q, rail)
}

/// The pad's and the subgrade's dynamic stiffness at one frequency (what [`rows`] needs
/// besides the rail: computed once per spectral line, not per step).
struct Stiffness {
    pad: C64,
    sub: C64,
    /// M_b ω², the ballast's inertia.
    mass: f64,
}

impl Stiffness {
    fn new(p: &Params, q: &Frequency) -> Self {
        let om = 2.0 * std::f64::consts::PI * q.f;
        let sgn = if q.f > 0.0 { 1.0 } else { 0.0 };
        let w = C64::new(om, 0.0);
        let kv = |k: f64, eta: f64, c: f64| {
            k * crate::track::loss::factor(p, eta, w, sgn) + C64::new(0.0, om * c)
        };
        Stiffness {
            pad: kv(p.kr, p.eta_kr, p.cr),
            sub: kv(p.kb, p.eta_kb, p.cb),
            mass: p.Mb * om * om,
        }
    }

    /// [`rows`] at the frequency of `q`.
    fn rows(&self, q: &Frequency, rail: [C64; 2]) -> [C64; 8] {
        let s = q.support.responses * nalgebra::Vector2::new(rail[0], rail[1]);
        let (z, u) = (s[1], s[3]);
        let f_pad = self.pad * (rail[0] - z);
        let f_sub = self.sub * (z - u) + self.mass * u;
        [rail[0], s[0], s[1], s[2], s[3], s[4], f_pad, f_sub]
    }
}

/// Per unit harmonic force at `source`: the rows at the sleeper x = 0, at each frequency.
pub fn receptance(p: &Params, freqs: &[f64], source: f64) -> Result<Vec<[C64; 8]>, Error> {
    p.validate()?;
    freqs
        .iter()
        .map(|&f| {
            let q = Frequency::new(p, f)?;
            let src = q.source(source)?;
            let r = q.response(&src, 0.0);
            let out = rows(p, &q, [r[(0, 0)], r[(1, 0)]]);
            if out.iter().all(|v| v.is_finite()) {
                Ok(out)
            } else {
                Err(Error::param(
                    "model",
                    format!("support response is unbounded at {f} Hz (an undamped resonance?)"),
                ))
            }
        })
        .collect()
}
