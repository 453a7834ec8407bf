//! Fourier integrals ∫₀ D(t) e^{−iωt} dt of sampled functions (the moving receptance's
//! transforms): the chirp-z transform on uniform frequency grids, trapezoid sums otherwise,
//! each also with every other sample (the step's error).

use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// ∫₀ D(t) e^{−iωt} dt on a frequency list: on a uniform grid f_i = f0 + i·df by the chirp-z
/// transform (Bluestein: three FFTs instead of one sum per frequency), else directly.
/// Both the trapezoid sum with step dt and the one over every other sample (step 2 dt).
pub(crate) enum Transform {
    Grid(Vec<[C64; 2]>),
    Direct,
}

impl Transform {
    pub(crate) fn new(d: &[f64], dt: f64, freqs: &[f64]) -> Self {
        let m = freqs.len();
        if m < 64 {
            return Transform::Direct;
        }
        let df = (freqs[m - 1] - freqs[0]) / (m - 1) as f64;
        let uniform = df > 0.0
            && freqs.iter().enumerate().all(|(i, f)| {
                (f - (freqs[0] + i as f64 * df)).abs() <= 1e-9 * freqs[m - 1].max(1.0)
            });
        if !uniform {
            return Transform::Direct;
        }
        let weights = |j: usize, even_only: bool| -> f64 {
            if even_only && j % 2 == 1 {
                0.0
            } else {
                let c = if j == 0 { 0.5 } else { 1.0 };
                c * if even_only { 2.0 * dt } else { dt }
            }
        };
        let full: Vec<f64> = d
            .iter()
            .enumerate()
            .map(|(j, v)| v * weights(j, false))
            .collect();
        let even: Vec<f64> = d
            .iter()
            .enumerate()
            .map(|(j, v)| v * weights(j, true))
            .collect();
        let a = czt(&full, 2.0 * PI * freqs[0] * dt, 2.0 * PI * df * dt, m);
        let b = czt(&even, 2.0 * PI * freqs[0] * dt, 2.0 * PI * df * dt, m);
        Transform::Grid(a.into_iter().zip(b).map(|(x, y)| [x, y]).collect())
    }

    pub(crate) fn at(&self, i: usize, d: &[f64], dt: f64, f: f64) -> [C64; 2] {
        match self {
            Transform::Grid(v) => v[i],
            Transform::Direct => fourier_dt2(d, dt, f),
        }
    }
}

/// X_i = Σ_j y_j e^{−i(θ0 + iφ) j}, i < m (chirp-z, Bluestein's algorithm with rustfft).
fn czt(y: &[f64], theta0: f64, phi: f64, m: usize) -> Vec<C64> {
    let n = y.len();
    let len = (n + m - 1).next_power_of_two();
    let chirp = |k: f64| C64::from_polar(1.0, -0.5 * phi * k * k);
    let mut a: Vec<C64> = (0..len)
        .map(|j| {
            if j < n {
                C64::from_polar(y[j], -theta0 * j as f64) * chirp(j as f64)
            } else {
                C64::new(0.0, 0.0)
            }
        })
        .collect();
    let mut b = vec![C64::new(0.0, 0.0); len];
    for k in 0..m.max(n) {
        let c = chirp(k as f64).conj();
        if k < m {
            b[k] = c;
        }
        if k > 0 && k < n {
            b[len - k] = c;
        }
    }
    // Power-of-two lengths only: the radix-4 algorithm alone (the general planner would put
    // every odd-size butterfly into the wasm module).
    use rustfft::Fft;
    let fwd = rustfft::algorithm::Radix4::<f64>::new(len, rustfft::FftDirection::Forward);
    let inv = rustfft::algorithm::Radix4::<f64>::new(len, rustfft::FftDirection::Inverse);
    fwd.process(&mut a);
    fwd.process(&mut b);
    for (x, y) in a.iter_mut().zip(&b) {
        *x *= y / len as f64;
    }
    inv.process(&mut a);
    (0..m).map(|i| a[i] * chirp(i as f64)).collect()
}

/// ∫₀ D(t) e^{−iωt} dt by the trapezoid rule with step dt, and with step 2 dt (every other
/// sample), in one pass.
fn fourier_dt2(d: &[f64], dt: f64, f: f64) -> [C64; 2] {
    let step = C64::from_polar(1.0, -2.0 * PI * f * dt);
    let mut ph = C64::new(1.0, 0.0);
    let (mut a1, mut a2) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    for (j, &v) in d.iter().enumerate() {
        let c = if j == 0 { 0.5 } else { 1.0 };
        let term = ph * v;
        a1 += term * c;
        if j % 2 == 0 {
            a2 += term * c;
        }
        ph *= step;
        if j % 256 == 255 {
            ph = C64::from_polar(1.0, -2.0 * PI * f * dt * (j + 1) as f64);
        }
    }
    [a1 * dt, a2 * (2.0 * dt)]
}

/// ∫₀ D(t) e^{−iωt} dt by the trapezoid rule, for two sampled functions at once.
pub(crate) fn fourier2(d1: &[f64], d2: &[f64], dt: f64, f: f64) -> [C64; 2] {
    let step = C64::from_polar(1.0, -2.0 * PI * f * dt);
    let mut ph = C64::new(1.0, 0.0);
    let (mut a1, mut a2) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    for (j, (&v1, &v2)) in d1.iter().zip(d2).enumerate() {
        let c = if j == 0 { 0.5 } else { 1.0 };
        a1 += ph * (c * v1);
        a2 += ph * (c * v2);
        ph *= step;
        if j % 256 == 255 {
            ph = C64::from_polar(1.0, -2.0 * PI * f * dt * (j + 1) as f64);
        }
    }
    [a1 * dt, a2 * dt]
}
