//! The wheels of one run ([`Train`]): their places behind the first in whole steps, and the
//! pair kernels between them (nearest first, the negligible ones left out).

use crate::error::Error;
use crate::params::Params;
use crate::time::kernel::{pair_kernels, Kernel, PairKernel};
use crate::time::plan::Plan;

/// The wheels of one run: how many steps of V·dt each one is behind the first, and the pair
/// kernels between them (`pair[a][b]`: wheel b's force at wheel a; none on the diagonal and
/// for pairs too far apart to feel each other, see [`Train::new`]).
#[derive(Clone)]
pub(super) struct Train {
    pub(super) behind: Vec<usize>,
    pub(super) kernels: Vec<PairKernel>,
    pub(super) pair: Vec<Vec<Option<usize>>>,
    /// Largest rounding of a wheel's position to whole steps, m.
    pub(super) rounding: f64,
    /// Largest pair kernel left out, relative to the contact's own kernel.
    pub(super) cut: f64,
}

/// The wheels' places behind the first (0 for it) in whole steps of `ds`, m: the axles'
/// distances rounded, at least one step.
pub(super) fn whole_steps(axles: &[f64], ds: f64) -> Vec<usize> {
    std::iter::once(0)
        .chain(axles.iter().map(|&a| (a / ds).round().max(1.0) as usize))
        .collect()
}

/// Pair kernels below this fraction of the contact's own kernel (over the memory) are left
/// out, with all pairs further apart (the coupling falls with distance).
pub const PAIR_CUT: f64 = 1e-4;

/// Pair kernels built in one pass over the spectral lines (a four-axle car has 8 distances).
pub(super) const PAIR_BATCH: usize = 8;

impl Train {
    pub(super) fn new(
        p: &Params,
        speed: f64,
        axles: &[f64],
        k: &Kernel,
        plan: &Plan,
    ) -> Result<Self, Error> {
        let ds = speed * k.dt;
        let behind = whole_steps(axles, ds);
        let rounding = behind[1..]
            .iter()
            .zip(axles)
            .fold(0.0f64, |m, (&s, &a)| m.max((s as f64 * ds - a).abs()));
        let w = behind.len();
        let mut offsets: Vec<i64> = Vec::new();
        for a in 0..w {
            for b in 0..w {
                let d = behind[b] as i64 - behind[a] as i64;
                if a != b && !offsets.contains(&d) {
                    offsets.push(d);
                }
            }
        }
        // Nearest first: once a distance's kernel is negligible, the farther ones are too.
        offsets.sort_by_key(|d| (d.abs(), *d));
        let (mut kernels, mut index, mut cut) = (Vec::new(), Vec::new(), 0.0f64);
        let mut far: Option<i64> = None;
        // In batches of the nearest (one pass over the lines each, see `pair_kernels`).
        for batch in offsets.chunks(PAIR_BATCH) {
            let needed = |far: Option<i64>, d: i64| far.is_none_or(|f| d.abs() <= f);
            let mut built = if batch.iter().any(|&d| needed(far, d)) {
                pair_kernels(p, k, plan, batch)?.into_iter()
            } else {
                Vec::new().into_iter()
            };
            for &d in batch {
                let pk = built.next();
                let Some(pk) = pk.filter(|_| needed(far, d)) else {
                    index.push((d, None));
                    continue;
                };
                if pk.peak < PAIR_CUT {
                    cut = cut.max(pk.peak);
                    far = Some(d.abs());
                    index.push((d, None));
                } else {
                    index.push((d, Some(kernels.len())));
                    kernels.push(pk);
                }
            }
        }
        let pair = (0..w)
            .map(|a| {
                (0..w)
                    .map(|b| {
                        let d = behind[b] as i64 - behind[a] as i64;
                        if a == b {
                            None
                        } else {
                            index.iter().find(|(x, _)| *x == d).and_then(|(_, i)| *i)
                        }
                    })
                    .collect()
            })
            .collect();
        Ok(Train {
            behind,
            kernels,
            pair,
            rounding,
            cut,
        })
    }
}
