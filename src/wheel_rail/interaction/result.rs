//! What a run gives ([`Interaction`]): the first wheel's histories and summary, the further
//! wheels ([`Axle`]), the car bodies, harmonics, spectra and impact peaks.

use serde::Serialize;

/// A spectral component at the sleeper-passing frequency n·V/d.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Harmonic {
    pub n: usize,
    /// Hz.
    pub f: f64,
    /// Amplitude (for n = 0 the mean), N.
    pub amplitude: f64,
    /// Phase of cos(2π n V t/d + φ) with t = 0 at the start, rad.
    pub phase: f64,
}

/// One-sided amplitude spectra (Hann window, amplitude-corrected) over the analysis window.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Spectra {
    pub f: Vec<f64>,
    /// Contact force, N.
    pub force: Vec<f64>,
    /// Wheel displacement, m.
    pub wheel: Vec<f64>,
    /// Rail displacement under the wheel, m.
    pub rail: Vec<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Interaction {
    pub dt: f64,
    pub t: Vec<f64>,
    /// Contact position x0 + Vt, m.
    pub x: Vec<f64>,
    /// Contact force F, N (compressive positive).
    pub force: Vec<f64>,
    /// Wheel contact-point displacement, m (down positive, from the unloaded state).
    pub wheel: Vec<f64>,
    /// Rail displacement under the wheel, m.
    pub rail: Vec<f64>,
    /// Roughness under the wheel, m.
    pub roughness: Vec<f64>,
    /// Static Hertz compression (P/C_H)^{2/3}, m.
    pub static_compression: f64,
    /// Linearised contact stiffness 1.5 C_H^{2/3} P^{1/3}, N/m.
    pub contact_stiffness: f64,
    pub settle: f64,
    /// Over t ≥ settle, of the band-limited force (between the samples, not only at them).
    pub max_force: f64,
    pub min_force: f64,
    /// Time without contact (compression δ < 0, its zero crossings interpolated between steps),
    /// s: over the whole run and over t ≥ settle; and when contact was first lost.
    pub loss_time: f64,
    pub loss_time_window: f64,
    pub first_loss: Option<f64>,
    /// Sleeper-passing harmonics of the contact force (V > 0).
    pub harmonics: Vec<Harmonic>,
    pub spectra: Spectra,
    /// Estimated error of F from the band limit, relative to P (4 × the change when the band
    /// is narrowed by 20 %), over t ≥ settle.
    pub band_error: f64,
    /// Kernel truncation: max |G| over the last 10 % of the memory relative to max |G|.
    pub tail: f64,
    /// The further wheels of `Setup::axles`, in that order (the fields above are the first
    /// wheel's; `band_error` is the largest of all).
    pub axles: Vec<Axle>,
    /// Largest distance between a further wheel's place and its receiver of the track's
    /// kernels (whole steps of V·dt), m.
    pub axle_rounding: f64,
    /// Per car (with a vehicle): the body's motion.
    pub bodies: Vec<Body>,
    /// Pair kernels used (distinct distances between wheels, both directions).
    pub pair_kernels: usize,
    /// Largest pair kernel left out as negligible, relative to the wheel's own kernel.
    pub pair_cut: f64,
    /// Every wheel's passes over every impact, by time.
    pub peaks: Vec<Peak>,
    /// Where a P1's error figure is above [`PEAK_TARGET`] of its dynamic peak P1 − P: the band
    /// that brings every one within it (the figures fall at least as 1/band) and whose kernel
    /// fits the limits, Hz (none: every P1 is within, or no band that fits would be).
    pub band_advice: Option<f64>,
}

/// The share of the dynamic peak P1 − P that a P1's error figure should stay within
/// (`band_advice`).
pub const PEAK_TARGET: f64 = 5e-3;

/// Low-pass of the P2 force, Hz: the dipped joint's P2 (the unsprung mass bouncing on the
/// track's stiffness, 30–100 Hz) passes, the P1 (the wheel and the rail's mass on the Hertz
/// spring, 500–1000 Hz) does not.
pub const P2_CUTOFF: f64 = 200.0;
/// Time after a wheel has left an irregularity over which its peaks are sought, s (longer
/// than a quarter of the P2 period, where the P2 peak comes).
pub const PEAK_AFTER: f64 = 0.02;

/// The largest forces at an impact, for every kind (a dipped joint's P1 and P2): over the
/// pass and the [`PEAK_AFTER`] s after it (within the run).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// Wheel (1 = the first) and impact (1 = the first of `Setup::impacts`).
    pub wheel: usize,
    pub impact: usize,
    pub kind: &'static str,
    /// When the wheel entered and left the irregularity, s.
    pub enter: f64,
    pub leave: f64,
    /// P1: the largest force (band-limited, between the samples too), N, and when (to a step).
    pub p1: f64,
    pub t_p1: f64,
    /// P2: the largest force low-passed at [`P2_CUTOFF`], N, and when.
    pub p2: f64,
    pub t_p2: f64,
    /// Error figures of P1 and P2, N (`figure::peak_errors`; infinite without the error
    /// figure's run, as a preview's).
    pub p1_error: f64,
    pub p2_error: f64,
}

/// A car body's motion: bounce (m, down positive) and pitch (rad, lowering its rear); and
/// its bogie frames', the front one first.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Body {
    pub bounce: Vec<f64>,
    pub pitch: Vec<f64>,
    pub bogies: [Bogie; 2],
}

/// A bogie frame's motion: bounce (m, down positive) and pitch (rad, lowering its rear).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bogie {
    pub bounce: Vec<f64>,
    pub pitch: Vec<f64>,
}

/// One further wheel of a train: its histories and summary, as the first wheel's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axle {
    /// Distance behind the first wheel as asked, m (its roughness and impacts are read
    /// there; its receiver of the track's kernels is within `axle_rounding` of it).
    pub behind: f64,
    pub force: Vec<f64>,
    pub wheel: Vec<f64>,
    pub rail: Vec<f64>,
    pub roughness: Vec<f64>,
    pub max_force: f64,
    pub min_force: f64,
    pub loss_time: f64,
    pub loss_time_window: f64,
    pub first_loss: Option<f64>,
    pub band_error: f64,
}
