//! Rail roughness r(x) under the rolling wheel (height of the running surface, m, positive up):
//! smooth, one harmonic, measured samples, or a seeded random profile from a spectrum.
//!
//! Random profiles are sums of cosines with independent uniform phases (the spectral
//! representation), r(x) = Σ_m √(2 S(k_m) Δk) cos(k_m x + φ_m) on the wavenumber grid
//! k_m = mΔk of an inverse FFT, S one-sided in m²/(rad/m): the mean square of r is ∫ S dk.

use crate::error::Error;
use rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A roughness spectrum S(k), one-sided, m²/(rad/m), k in rad/m. JSON: `{"kind": "fra",
/// "class": 4}` or `{"kind": "bands", "wavelength": [...], "level": [...]}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Flat", into = "Flat")]
pub enum RoughnessSpectrum {
    /// US Federal Railroad Administration vertical profile, classes 1 (worst) to 6:
    /// S(k) = κ A_v k_c² / (k² (k² + k_c²)) cm²/(rad/m), κ = 0.25, k_c = 0.8245 rad/m,
    /// A_v = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm²·rad/m; stated for
    /// wavelengths 1.5–300 m (long-wave irregularity: low frequencies only).
    Fra { class: u8 },
    /// One-third-octave roughness levels L(λ) in dB re 1 µm at band-centre wavelengths λ (m),
    /// as EN 15610 / ISO 3095 spectra are given: in each band S = r²_rms/Δk_band.
    Bands {
        wavelength: Vec<f64>,
        level: Vec<f64>,
    },
}

const FRA_AV: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];

impl RoughnessSpectrum {
    fn validate(&self) -> Result<(), Error> {
        match self {
            RoughnessSpectrum::Fra { class } => {
                if !(1..=6).contains(class) {
                    return Err(Error::input(
                        "roughness",
                        format!("FRA class {class} must be 1 to 6"),
                    ));
                }
            }
            RoughnessSpectrum::Bands { wavelength, level } => {
                if wavelength.is_empty()
                    || wavelength.len() != level.len()
                    || wavelength.len() > 200
                {
                    return Err(Error::input(
                        "roughness",
                        "give 1 to 200 bands, one level (dB re 1 µm) per wavelength (m)",
                    ));
                }
                for (l, db) in wavelength.iter().zip(level) {
                    if !(l.is_finite()
                        && *l > 0.0
                        && *l < 1e4
                        && db.is_finite()
                        && db.abs() < 200.0)
                    {
                        return Err(Error::input(
                            "roughness",
                            format!("band λ = {l} m, L = {db} dB: wavelengths must be > 0 m, levels finite (|L| < 200 dB)"),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// S(k), m²/(rad/m).
    pub fn density(&self, k: f64) -> f64 {
        match self {
            RoughnessSpectrum::Fra { class } => {
                let (kap, kc) = (0.25, 0.8245);
                let av = FRA_AV[(*class as usize).clamp(1, 6) - 1];
                1e-4 * kap * av * kc * kc / (k * k * (k * k + kc * kc))
            }
            RoughnessSpectrum::Bands { wavelength, level } => {
                let step = 2f64.powf(1.0 / 6.0);
                for (l, db) in wavelength.iter().zip(level) {
                    let kc = 2.0 * PI / l;
                    let (lo, hi) = (kc / step, kc * step);
                    if k >= lo && k < hi {
                        let rms = 1e-6 * 10f64.powf(db / 20.0);
                        return rms * rms / (hi - lo);
                    }
                }
                0.0
            }
        }
    }

    /// Wavelength range the spectrum is stated for, m.
    fn range(&self) -> (f64, f64) {
        match self {
            RoughnessSpectrum::Fra { .. } => (1.5, 300.0),
            RoughnessSpectrum::Bands { wavelength, .. } => {
                let step = 2f64.powf(1.0 / 6.0);
                let lo = wavelength.iter().cloned().fold(f64::INFINITY, f64::min);
                let hi = wavelength.iter().cloned().fold(0.0, f64::max);
                (lo / step, hi * step)
            }
        }
    }
}

/// JSON: `{"kind": "smooth" | "harmonic" | "samples" | "random", …}` with the variant's fields.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Flat", into = "Flat")]
pub enum Roughness {
    /// Smooth rail: only the periodic support excites (parametric excitation).
    Smooth,
    /// r = a cos(2π x/λ + φ), amplitude a (m), wavelength λ (m), phase φ (rad).
    Harmonic {
        wavelength: f64,
        amplitude: f64,
        #[serde(default)]
        phase: f64,
    },
    /// Measured heights r (m) at increasing positions x (m), linearly interpolated.
    Samples { x: Vec<f64>, r: Vec<f64> },
    /// Seeded random profile with the given spectrum, wavelengths clipped to what the path
    /// and the sampling resolve.
    Random {
        spectrum: RoughnessSpectrum,
        seed: u64,
    },
}

/// The JSON of [`Roughness`] and [`RoughnessSpectrum`]: one flat object tagged by `kind` (a plain
/// struct, so that the wasm module does not carry serde's buffering of tagged enums).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Flat {
    kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    wavelength: Option<Values>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    phase: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    x: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    r: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    spectrum: Option<Box<Flat>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    class: Option<u8>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    level: Option<Vec<f64>>,
}

/// One number (a harmonic's wavelength) or a list (band wavelengths).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum Values {
    One(f64),
    Many(Vec<f64>),
}

fn need<T>(v: Option<T>, kind: &str, field: &str) -> Result<T, String> {
    v.ok_or_else(|| format!("roughness kind '{kind}' needs '{field}'"))
}

impl TryFrom<Flat> for RoughnessSpectrum {
    type Error = String;
    fn try_from(f: Flat) -> Result<Self, String> {
        match f.kind.as_str() {
            "fra" => Ok(RoughnessSpectrum::Fra {
                class: need(f.class, "fra", "class")?,
            }),
            "bands" => Ok(RoughnessSpectrum::Bands {
                wavelength: match need(f.wavelength, "bands", "wavelength")? {
                    Values::Many(v) => v,
                    Values::One(v) => vec![v],
                },
                level: need(f.level, "bands", "level")?,
            }),
            k => Err(format!("spectrum kind '{k}' is not fra or bands")),
        }
    }
}

impl From<RoughnessSpectrum> for Flat {
    fn from(s: RoughnessSpectrum) -> Self {
        match s {
            RoughnessSpectrum::Fra { class } => Flat {
                kind: "fra".into(),
                class: Some(class),
                ..Flat::default()
            },
            RoughnessSpectrum::Bands { wavelength, level } => Flat {
                kind: "bands".into(),
                wavelength: Some(Values::Many(wavelength)),
                level: Some(level),
                ..Flat::default()
            },
        }
    }
}

impl TryFrom<Flat> for Roughness {
    type Error = String;
    fn try_from(f: Flat) -> Result<Self, String> {
        match f.kind.as_str() {
            "smooth" => Ok(Roughness::Smooth),
            "harmonic" => Ok(Roughness::Harmonic {
                wavelength: match need(f.wavelength, "harmonic", "wavelength")? {
                    Values::One(v) => v,
                    Values::Many(_) => return Err("a harmonic has one wavelength".into()),
                },
                amplitude: need(f.amplitude, "harmonic", "amplitude")?,
                phase: f.phase.unwrap_or(0.0),
            }),
            "samples" => Ok(Roughness::Samples {
                x: need(f.x, "samples", "x")?,
                r: need(f.r, "samples", "r")?,
            }),
            "random" => Ok(Roughness::Random {
                spectrum: RoughnessSpectrum::try_from(*need(f.spectrum, "random", "spectrum")?)?,
                seed: f.seed.unwrap_or(1),
            }),
            k => Err(format!(
                "roughness kind '{k}' is not smooth, harmonic, samples or random"
            )),
        }
    }
}

impl From<Roughness> for Flat {
    fn from(r: Roughness) -> Self {
        match r {
            Roughness::Smooth => Flat {
                kind: "smooth".into(),
                ..Flat::default()
            },
            Roughness::Harmonic {
                wavelength,
                amplitude,
                phase,
            } => Flat {
                kind: "harmonic".into(),
                wavelength: Some(Values::One(wavelength)),
                amplitude: Some(amplitude),
                phase: Some(phase),
                ..Flat::default()
            },
            Roughness::Samples { x, r } => Flat {
                kind: "samples".into(),
                x: Some(x),
                r: Some(r),
                ..Flat::default()
            },
            Roughness::Random { spectrum, seed } => Flat {
                kind: "random".into(),
                spectrum: Some(Box::new(spectrum.into())),
                seed: Some(seed),
                ..Flat::default()
            },
        }
    }
}

/// Most samples of a random profile's FFT grid.
const MAX_GRID: usize = 1 << 22;

impl Roughness {
    pub fn validate(&self) -> Result<(), Error> {
        match self {
            Roughness::Smooth => Ok(()),
            Roughness::Harmonic {
                wavelength,
                amplitude,
                phase,
            } => {
                if !(wavelength.is_finite() && *wavelength > 0.0) {
                    return Err(Error::input(
                        "roughness",
                        format!("wavelength {wavelength} m must be > 0"),
                    ));
                }
                if !(amplitude.is_finite() && amplitude.abs() <= 0.01 && phase.is_finite()) {
                    return Err(Error::input(
                        "roughness",
                        format!("amplitude {amplitude} m must be finite and at most 10 mm; phase finite"),
                    ));
                }
                Ok(())
            }
            Roughness::Samples { x, r } => {
                if x.len() < 2 || x.len() != r.len() {
                    return Err(Error::input(
                        "roughness",
                        "roughness samples need at least two (x, r) rows",
                    ));
                }
                for (i, (a, b)) in x.iter().zip(r).enumerate() {
                    if !(a.is_finite() && b.is_finite() && b.abs() <= 0.01) {
                        return Err(Error::input(
                            "roughness",
                            format!(
                                "sample {}: x = {a} m, r = {b} m must be finite, |r| ≤ 10 mm",
                                i + 1
                            ),
                        ));
                    }
                    if i > 0 && *a <= x[i - 1] {
                        return Err(Error::input(
                            "roughness",
                            format!(
                                "sample {}: positions must increase (x = {a} m after {} m)",
                                i + 1,
                                x[i - 1]
                            ),
                        ));
                    }
                }
                Ok(())
            }
            Roughness::Random { spectrum, .. } => spectrum.validate(),
        }
    }

    /// Heights at x0 + i·ds, i < n, m.
    pub fn profile(&self, x0: f64, ds: f64, n: usize) -> Result<Vec<f64>, Error> {
        Ok(self.profiles(&[x0], ds, n)?.remove(0))
    }

    /// Heights at `starts[a]` + i·ds, i < n, m: one rail under wheels at any places (a
    /// random profile is one realization for all, anchored at the first place on the rail,
    /// read between its samples exactly by the Fourier shift).
    pub fn profiles(&self, starts: &[f64], ds: f64, n: usize) -> Result<Vec<Vec<f64>>, Error> {
        self.validate()?;
        match self {
            Roughness::Smooth => Ok(vec![vec![0.0; n]; starts.len()]),
            Roughness::Harmonic {
                wavelength,
                amplitude,
                phase,
            } => Ok(starts
                .iter()
                .map(|&x0| {
                    (0..n)
                        .map(|i| {
                            let x = x0 + i as f64 * ds;
                            amplitude * (2.0 * PI * x / wavelength + phase).cos()
                        })
                        .collect()
                })
                .collect()),
            Roughness::Samples { x, r } => {
                starts.iter().map(|&x0| sampled(x, r, x0, ds, n)).collect()
            }
            Roughness::Random { spectrum, seed } => random_profiles(spectrum, *seed, starts, ds, n),
        }
    }
}

/// A measured profile (x, r) read at x0 + i·ds, i < n, linearly between its samples.
fn sampled(x: &[f64], r: &[f64], x0: f64, ds: f64, n: usize) -> Result<Vec<f64>, Error> {
    let end = x0 + n.saturating_sub(1) as f64 * ds;
    if x0 < x[0] || end > x[x.len() - 1] {
        return Err(Error::input(
            "roughness",
            format!(
                "the samples cover {} to {} m but the wheel runs from {x0} to {end} m",
                x[0],
                x[x.len() - 1]
            ),
        ));
    }
    let mut j = 0;
    Ok((0..n)
        .map(|i| {
            let xi = x0 + i as f64 * ds;
            while j + 2 < x.len() && x[j + 1] < xi {
                j += 1;
            }
            let s = (xi - x[j]) / (x[j + 1] - x[j]);
            r[j] + s.clamp(0.0, 1.0) * (r[j + 1] - r[j])
        })
        .collect())
}

/// A random profile's windows from `starts` (one realization on the grid of `ds` from the
/// first start, long enough for all): a start a whole number of samples on is read by index,
/// one between samples from the spectrum shifted by its fraction (e^{ik·δ}: exact for the
/// band-limited profile). One inverse FFT per distinct fraction.
fn random_profiles(
    s: &RoughnessSpectrum,
    seed: u64,
    starts: &[f64],
    ds: f64,
    n: usize,
) -> Result<Vec<Vec<f64>>, Error> {
    let first = starts.iter().copied().fold(f64::INFINITY, f64::min);
    let places: Vec<(usize, f64)> = starts
        .iter()
        .map(|&x| {
            let steps = ((x - first) / ds + 1e-9).floor().max(0.0);
            (steps as usize, x - first - steps * ds)
        })
        .collect();
    let reach = places.iter().map(|p| p.0).max().unwrap_or(0);
    let spec = random_spectrum(s, seed, ds, n + reach)?;
    if spec.is_empty() {
        return Ok(vec![vec![0.0; n]; starts.len()]); // a standing wheel sees one height
    }
    let mut read: Vec<(u64, Vec<f64>)> = Vec::new();
    places
        .iter()
        .map(|&(whole, frac)| {
            let frac = if frac.abs() < 1e-12 * ds { 0.0 } else { frac };
            let key = frac.to_bits();
            let k = match read.iter().position(|(f, _)| *f == key) {
                Some(k) => k,
                None => {
                    read.push((key, shifted(&spec, ds, frac)));
                    read.len() - 1
                }
            };
            Ok(read[k].1[whole..whole + n].to_vec())
        })
        .collect()
}

/// The random profile's Fourier coefficients on a grid of m ≥ 2n samples of `ds` (one
/// realization per seed, step and length); empty for a standing wheel (ds = 0).
fn random_spectrum(
    s: &RoughnessSpectrum,
    seed: u64,
    ds: f64,
    n: usize,
) -> Result<Vec<num_complex::Complex64>, Error> {
    if !(ds.is_finite() && ds > 0.0) {
        return Ok(Vec::new());
    }
    let (lmin, lmax) = s.range();
    let m = (2 * n).max((lmax / ds).ceil() as usize).next_power_of_two();
    let m = m.min(MAX_GRID).max((2 * n).next_power_of_two());
    if m > MAX_GRID {
        return Err(Error::input(
            "duration",
            format!("the random profile would need {m} samples (at most {MAX_GRID})"),
        ));
    }
    let dk = 2.0 * PI / (m as f64 * ds);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut spec = vec![num_complex::Complex64::new(0.0, 0.0); m];
    for (j, c) in spec.iter_mut().enumerate().take(m / 2).skip(1) {
        let phase = 2.0 * PI * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let k = j as f64 * dk;
        let lambda = 2.0 * PI / k;
        if lambda < lmin || lambda > lmax || lambda < 2.0 * ds {
            continue;
        }
        let amp = (2.0 * s.density(k) * dk).sqrt();
        *c = num_complex::Complex64::from_polar(amp, phase);
    }
    Ok(spec)
}

/// The profile of coefficients `spec` at δ + i·ds (the real part of the inverse FFT, each
/// coefficient turned by e^{ik_j δ}).
fn shifted(spec: &[num_complex::Complex64], ds: f64, delta: f64) -> Vec<f64> {
    let m = spec.len();
    let dk = 2.0 * PI / (m as f64 * ds);
    let mut line: Vec<num_complex::Complex64> = if delta == 0.0 {
        spec.to_vec()
    } else {
        spec.iter()
            .enumerate()
            .map(|(j, c)| c * num_complex::Complex64::from_polar(1.0, j as f64 * dk * delta))
            .collect()
    };
    use rustfft::Fft;
    rustfft::algorithm::Radix4::<f64>::new(m, rustfft::FftDirection::Inverse).process(&mut line);
    line.iter().map(|c| c.re).collect()
}

/// Two numeric columns of a CSV text (the row rule of [`crate::table`]: comma, semicolon, tab
/// or space separated; lines that are not numbers are headers or comments), naming `what` in
/// errors.
pub(crate) fn parse_columns(text: &str, what: &str) -> Result<(Vec<f64>, Vec<f64>), Error> {
    use crate::table::Row;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let fail = |why: &str| Error::input("roughness", format!("{what} line {}: {why}", i + 1));
        match crate::table::row(line) {
            Row::Blank => continue,
            Row::Text if a.is_empty() => continue, // a header
            Row::Text => return Err(fail("is not two numbers")),
            Row::DecimalComma => {
                return Err(fail(
                    "has decimal commas: write decimal points (1.5, not 1,5)",
                ))
            }
            Row::Numbers(v) if v.len() >= 2 => {
                a.push(v[0]);
                b.push(v[1]);
            }
            Row::Numbers(_) => return Err(fail("needs two numbers")),
        }
    }
    if a.is_empty() {
        return Err(Error::input(
            "roughness",
            format!("{what}: no numeric rows"),
        ));
    }
    Ok((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A harmonic roughness is refused naming `roughness` where its wavelength is not
    /// positive, its amplitude above 10 mm or not finite, or its phase not finite; the paper's
    /// corrugation (10 µm at 0.1 m) and the 10 mm edge are taken.
    #[test]
    fn harmonic_roughness_outside_its_range_is_refused() {
        let h = |wavelength: f64, amplitude: f64, phase: f64| Roughness::Harmonic {
            wavelength,
            amplitude,
            phase,
        };
        for bad in [
            h(0.0, 1e-5, 0.0),
            h(0.1, 0.02, 0.0),
            h(0.1, -0.02, 0.0),
            h(0.1, f64::NAN, 0.0),
            h(0.1, 1e-5, f64::NAN),
            h(0.1, 1e-5, f64::INFINITY),
        ] {
            let e = bad.validate().expect_err("refused");
            assert_eq!(e.param, "roughness", "{bad:?}: {e}");
        }
        assert!(h(0.1, 1e-5, 0.3).validate().is_ok() && h(0.1, 0.01, 0.0).validate().is_ok());
    }

    /// The FRA classes' vertical-profile density as the US Federal Railroad Administration's
    /// track classes state it, transcribed here again in its own units: S(Ω) = κ A_v Ω_c² /
    /// (Ω² (Ω² + Ω_c²)) cm²/(rad/m), κ = 0.25, Ω_c = 0.8245 rad/m, A_v = 1.2107 (class 1) …
    /// 0.0339 (class 6) cm²·rad/m; at wavelengths over the whole stated range 1.5–300 m, in m².
    /// (The random profile's variance checks the sampling of whatever `density` says, not the
    /// density itself.)
    #[test]
    fn fra_densities_are_the_published_spectra() {
        let a_v = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
        for (c, a) in a_v.iter().enumerate() {
            let spectrum = RoughnessSpectrum::Fra { class: c as u8 + 1 };
            for wavelength in [1.5, 5.0, 20.0, 100.0, 300.0] {
                let om = 2.0 * PI / wavelength;
                let cm2 = 0.25 * a * 0.8245f64.powi(2) / (om * om * (om * om + 0.8245f64.powi(2)));
                let m2 = cm2 * 1e-4;
                let got = spectrum.density(om);
                assert!(
                    (got / m2 - 1.0).abs() < 1e-12,
                    "class {}, {wavelength} m: {got} vs {m2}",
                    c + 1
                );
            }
        }
    }

    /// The random profile's mean square equals ∫ S dk over the resolved band (Parseval), and
    /// the same seed gives the same profile.
    #[test]
    fn random_profile_has_the_spectrum_variance() {
        let s = RoughnessSpectrum::Bands {
            wavelength: vec![0.1, 0.05, 0.025],
            level: vec![10.0, 5.0, 0.0],
        };
        let r = Roughness::Random {
            spectrum: s.clone(),
            seed: 7,
        };
        let n = 1 << 16;
        let a = r.profile(0.0, 0.001, n).unwrap();
        let ms = a.iter().map(|x| x * x).sum::<f64>() / n as f64;
        let expect: f64 = [10.0f64, 5.0, 0.0]
            .iter()
            .map(|db| (1e-6 * 10f64.powf(db / 20.0)).powi(2))
            .sum();
        assert!((ms / expect - 1.0).abs() < 0.05, "{ms} vs {expect}");
        assert_eq!(a, r.profile(0.0, 0.001, n).unwrap());
    }
}
