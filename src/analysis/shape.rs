//! The track's deflection shape under a unit harmonic load (what the page's Shape view draws
//! and animates): the rail's displacement along the track, H(x, ξ, f) = w(x) per newton at ξ,
//! and at each sleeper the rail above it, the semi-sleeper's and the ballast's vertical
//! displacement (the support dofs z and u of docs/model.md), all complex amplitudes for
//! exp(+i 2π f t), m/N, down positive. Re{H e^{iωt}} at time t is the shape the track has then.
//!
//! Exact (the periodic track's Floquet solution, [`crate::track::periodic`]): one solve for
//! the source, then a row per position; each sleeper's dofs follow from the rail's (w, θ)
//! above it ([`crate::time::support_forces`]' rows, the same at every support).

use crate::error::Error;
use crate::grid;
use crate::params::Params;
use crate::time::support_forces;
use crate::track::periodic::Frequency;
use crate::track::receptance::finite_or_error;
use serde::Serialize;

/// Most positions along the rail of one shape.
pub const MAX_SHAPE_POINTS: usize = 4000;

/// A deflection shape (see the module's conventions).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shape {
    /// Frequency, Hz, and the load's position, m.
    pub f: f64,
    pub source: f64,
    /// Rail positions, m, and the rail's displacement there (real and imaginary parts, m/N).
    pub x: Vec<f64>,
    pub w_re: Vec<f64>,
    pub w_im: Vec<f64>,
    /// The sleepers within [from, to]: positions n·d, m; the rail above each, the sleeper's and
    /// the ballast's vertical displacement (real and imaginary parts, m/N).
    pub sleeper_x: Vec<f64>,
    pub rail_re: Vec<f64>,
    pub rail_im: Vec<f64>,
    pub sleeper_re: Vec<f64>,
    pub sleeper_im: Vec<f64>,
    pub ballast_re: Vec<f64>,
    pub ballast_im: Vec<f64>,
}

/// The shape at `f` Hz for a unit load at `source`, the rail at `points` evenly spaced
/// positions from `from` to `to` (m, from the sleeper at x = 0).
pub fn shape(
    p: &Params,
    f: f64,
    source: f64,
    from: f64,
    to: f64,
    points: usize,
) -> Result<Shape, Error> {
    p.validate()?;
    check(f, source, from, to, points)?;
    let q = Frequency::new(p, f)?;
    let src = q.source(source)?;
    let x: Vec<f64> = (0..points)
        .map(|i| from + (to - from) * i as f64 / (points - 1) as f64)
        .collect();
    let w = finite_or_error(x.iter().map(|&x| q.response(&src, x)[(0, 0)]).collect(), f)?;
    let (first, last) = ((from / p.d).ceil() as i64, (to / p.d).floor() as i64);
    let sleeper_x: Vec<f64> = (first..=last).map(|n| n as f64 * p.d).collect();
    let dofs = sleeper_x
        .iter()
        .map(|&xs| {
            let r = q.response(&src, xs);
            support_forces::rows(p, &q, [r[(0, 0)], r[(1, 0)]])
        })
        .collect::<Vec<_>>();
    let col = |c: usize| finite_or_error(dofs.iter().map(|r| r[c]).collect(), f);
    let (rail, sleeper, ballast) = (col(0)?, col(2)?, col(4)?);
    let re = |v: &[num_complex::Complex64]| v.iter().map(|z| z.re).collect();
    let im = |v: &[num_complex::Complex64]| v.iter().map(|z| z.im).collect();
    Ok(Shape {
        f,
        source,
        w_re: re(&w),
        w_im: im(&w),
        x,
        sleeper_x,
        rail_re: re(&rail),
        rail_im: im(&rail),
        sleeper_re: re(&sleeper),
        sleeper_im: im(&sleeper),
        ballast_re: re(&ballast),
        ballast_im: im(&ballast),
    })
}

/// The frequency, the positions and their number a shape accepts.
fn check(f: f64, source: f64, from: f64, to: f64, points: usize) -> Result<(), Error> {
    if !(f.is_finite() && (0.0..=grid::F_MAX).contains(&f)) {
        return Err(Error::input(
            "freq",
            format!("F = {f} Hz must be in [0, {}] Hz", grid::F_MAX),
        ));
    }
    grid::check_positions(&[source], "source")?;
    grid::check_positions(&[from, to], "range")?;
    if from >= to {
        return Err(Error::input(
            "range",
            format!("from {from} m must lie before to {to} m"),
        ));
    }
    if !(2..=MAX_SHAPE_POINTS).contains(&points) {
        return Err(Error::input(
            "points",
            format!("{points} positions: take 2 to {MAX_SHAPE_POINTS}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bad input is refused by name, never a panic or NaN.
    #[test]
    fn bad_shapes_are_refused_by_name() {
        let p = Params::default();
        for (f, xi, a, b, n, name) in [
            (-1.0, 0.3, -3.0, 3.0, 100, "freq"),
            (f64::NAN, 0.3, -3.0, 3.0, 100, "freq"),
            (500.0, f64::INFINITY, -3.0, 3.0, 100, "source"),
            (500.0, 0.3, 3.0, -3.0, 100, "range"),
            (500.0, 0.3, -3.0, 3.0, 1, "points"),
            (500.0, 0.3, -3.0, 3.0, 1_000_000, "points"),
        ] {
            let e = shape(&p, f, xi, a, b, n).unwrap_err();
            assert_eq!(e.param, name, "{e}");
        }
    }
}
