//! Parameter sweeps: the receptance over a frequency grid for a range of one parameter
//! (a frequency × parameter map). Values are computed independently, so the work splits
//! across threads natively and across Web Workers in the page.

use crate::error::Error;
use crate::params::{self, Params};
use crate::track::receptance::{table, Method};
use num_complex::Complex64 as C64;

/// Most values in one sweep.
pub const MAX_VALUES: usize = 2000;

/// `n` values from `from` to `to` (both included), evenly spaced or, with `log`, evenly on a
/// log scale (then both must be > 0).
pub fn values(name: &str, from: f64, to: f64, n: usize, log: bool) -> Result<Vec<f64>, Error> {
    params::info(name)?;
    if !(from.is_finite() && to.is_finite()) {
        return Err(Error::input("range", format!("{from}:{to} must be finite")));
    }
    if !(2..=MAX_VALUES).contains(&n) {
        return Err(Error::input(
            "n",
            format!("= {n} must be in 2..={MAX_VALUES}"),
        ));
    }
    if log && !(from > 0.0 && to > 0.0) {
        return Err(Error::input("range", "a log sweep needs both ends > 0"));
    }
    let v: Vec<f64> = (0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            if log {
                (from.ln() + s * (to.ln() - from.ln())).exp()
            } else {
                from + s * (to - from)
            }
        })
        .collect();
    // Every value must be a valid model (reported before any work is done): the typed ends
    // first, so that an error shows what was typed rather than an interior value.
    let mut p = Params::default();
    for x in [from, to].iter().chain(&v) {
        p.set(name, *x)?;
    }
    Ok(v)
}

/// H(x, x, f) for each value of `name` (rows) and frequency (columns), m/N.
pub fn sweep(
    base: &Params,
    name: &str,
    values: &[f64],
    freqs: &[f64],
    x: f64,
    threads: usize,
) -> Result<Vec<Vec<C64>>, Error> {
    let one = |v: f64| -> Result<Vec<C64>, Error> {
        let mut p = base.clone();
        p.set(name, v)?;
        let t = table(&p, freqs, &[x], Method::Periodic, None, &[])?;
        Ok(t.into_iter().map(|row| row[0]).collect())
    };
    // No threads in the browser: the page splits a sweep across Web Workers instead.
    let threads = if cfg!(target_arch = "wasm32") {
        1
    } else {
        threads.clamp(1, 64).min(values.len().max(1))
    };
    if threads == 1 {
        return values.iter().map(|&v| one(v)).collect();
    }
    let chunk = values.len().div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = values
            .chunks(chunk)
            .map(|c| s.spawn(move || c.iter().map(|&v| one(v)).collect::<Result<Vec<_>, _>>()))
            .collect();
        let mut out = Vec::with_capacity(values.len());
        for h in handles {
            out.extend(
                h.join()
                    .map_err(|_| Error::param("sweep", "a worker thread failed"))??,
            );
        }
        Ok(out)
    })
}
