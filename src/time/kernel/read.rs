//! How the wheel–rail stepping reads a kernel: which lags ([`CoarseLags`]: every one near,
//! every second one far, with fades), and how it lays out and sums them (`Lags`, `Rows`:
//! reversed rows, a half-band filter on the history for the coarse lags).

use super::wide_cycles;
use std::f64::consts::PI;

/// Bays per block of the wheel–rail stepping's far lags (`interaction::Blocks`): 4 where
/// they leave at least 3/4 of the `lags` far, else none (0; slow wheels, short memories).
pub(crate) fn block_bays(lags: usize, n: usize) -> usize {
    if n == 0 || 16 * n > lags {
        0
    } else {
        4
    }
}

/// Lags over which the coarse lags of [`CoarseLags`] fade in and out (2.7 ms at 80 m/s, 2 kHz).
pub(crate) const BLEND: usize = 64;

/// The reach of the half-band filter the coarse lags meet (`interaction::Lags`), steps.
pub(crate) const HALF_BAND: usize = 31;

/// Every second lag is read from k1 on only where the step's Nyquist frequency is at least
/// this many times the base band's stop (r = [`STEP_REFINE`] = 3; a run whose kernel work
/// lowered r, and a preview, read every lag).
const COARSE_NYQUIST: f64 = 2.9;

/// Which lags of a kernel the wheel–rail stepping reads (`interaction::Lags` sums them): every
/// lag 1 … k1 + [`BLEND`] − 1 and the last [`BLEND`], and every second one, k1 + 2m, from k1 to
/// the memory, the coarse ones fading in over the [`BLEND`] lags after k1 and out over the
/// last [`BLEND`] as the fine ones fade out and in. Beyond the widened window's lags
/// ([`wide_cycles`]) the kernel rows carry only the base band, which the steps sample r times
/// finer than it needs; between the fades only every second lag is read, and a kernel built
/// for it ([`Steps::coarse`]) leaves the other ones out (zero), in its pair kernels too.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseLags {
    /// The memory L, steps.
    pub lags: usize,
    /// The first coarse lag (L + 1: none, every lag read).
    pub k1: usize,
}

impl CoarseLags {
    /// Every lag read.
    pub(crate) fn none(lags: usize) -> Self {
        CoarseLags { lags, k1: lags + 1 }
    }

    /// For a kernel of `n` receivers per bay at step `dt` over `lags`, base band to `f_stop`:
    /// k1 after the widened lags and after the blocks' near lags (`block_bays`) plus the
    /// filter's reach (the filtered history it meets is then all known).
    pub(crate) fn new(n: usize, dt: f64, lags: usize, f_stop: f64) -> Self {
        let near = block_bays(lags, n) * n;
        let k1 = (wide_cycles(n, dt) * n).max(near + HALF_BAND + 1);
        let fine_enough = 1.0 / (2.0 * dt) >= COARSE_NYQUIST * f_stop;
        Self::with(lags, if fine_enough { k1 } else { lags + 1 })
    }

    /// Coarse from k1 on (none where the memory is too short for the fades).
    pub(crate) fn with(lags: usize, k1: usize) -> Self {
        if k1 + 4 * BLEND > lags {
            Self::none(lags)
        } else {
            CoarseLags { lags, k1 }
        }
    }

    /// The number of coarse lags k1 + 2m (0: none).
    pub(crate) fn count(&self) -> usize {
        if self.k1 > self.lags {
            0
        } else {
            (self.lags - self.k1) / 2 + 1
        }
    }

    /// The coarse part's share of lag j: 0 up to k1 and from L on, 1 between the fades.
    pub(crate) fn share(&self, j: usize) -> f64 {
        let fade = |d: usize| 0.5 * (1.0 - (PI * d as f64 / BLEND as f64).cos());
        if self.count() == 0 || j <= self.k1 || j >= self.lags {
            0.0
        } else if j < self.k1 + BLEND {
            fade(j - self.k1)
        } else if j > self.lags - BLEND {
            fade(self.lags - j)
        } else {
            1.0
        }
    }

    /// What lag j weighs in the stepping's sums relative to its own weight: its fine part
    /// 1 − share, and twice its share where it is a coarse lag.
    pub(crate) fn multiplier(&self, j: usize) -> f64 {
        let share = self.share(j);
        let coarse = j >= self.k1 && (j - self.k1).is_multiple_of(2);
        (1.0 - share) + if coarse { 2.0 * share } else { 0.0 }
    }

    /// [`CoarseLags::multiplier`] of every lag 0 … L.
    pub(crate) fn multipliers(&self) -> Vec<f64> {
        (0..=self.lags).map(|j| self.multiplier(j)).collect()
    }

    /// The lags read only every second one, [k1 + BLEND, L − BLEND], if any.
    pub(super) fn sparse(&self) -> Option<(usize, usize)> {
        // Lazily: without coarse lags the memory may be shorter than a fade.
        (self.count() > 0).then(|| (self.k1 + BLEND, self.lags - BLEND))
    }
}
