//! Summaries of a force history: band-limited extremes, time without contact, impact peaks
//! P1 and P2, sleeper-passing harmonics and spectra.

use super::lowpass::lowpass_at;
use super::result::{Axle, Harmonic, Peak, Spectra, P2_CUTOFF, PEAK_AFTER};
use super::setup::Setup;
use super::step::Run;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Every wheel's passes over every impact, by time: P1 and P2 over the pass and the
/// [`PEAK_AFTER`] s after it (within the run).
pub(super) fn impact_passes(setup: &Setup, axles: &[Axle], dt: f64) -> Vec<Peak> {
    let v = setup.speed;
    let duration = (axles[0].force.len() - 1) as f64 * dt;
    let mut peaks = Vec::new();
    for (a, axle) in axles.iter().enumerate() {
        for (i, imp) in setup.impacts.iter().enumerate() {
            let x_start = setup.x0 - axle.behind;
            for (enter, leave) in imp.passes(a + 1, x_start, v, duration, setup.wheel.radius) {
                let from = (enter.max(0.0) / dt).floor() as usize;
                let to = ((leave + PEAK_AFTER) / dt).ceil() as usize + 1;
                let (p1, t_p1, p2, t_p2) = impact_peaks(&axle.force, dt, from, to);
                if !(p1.is_finite() && p2.is_finite()) {
                    continue; // no sample of the run in the window
                }
                peaks.push(Peak {
                    wheel: a + 1,
                    impact: i + 1,
                    kind: imp.kind(),
                    enter,
                    leave,
                    p1,
                    t_p1,
                    p2,
                    t_p2,
                    p1_error: f64::INFINITY,
                    p2_error: f64::INFINITY,
                });
            }
        }
    }
    peaks.sort_by(|p, q| p.enter.total_cmp(&q.enter).then(p.wheel.cmp(&q.wheel)));
    peaks
}

/// P1 and P2 of a force history x (step dt) over the samples from..to.
pub(super) fn impact_peaks(x: &[f64], dt: f64, from: usize, to: usize) -> (f64, f64, f64, f64) {
    let to = to.min(x.len());
    if from >= to {
        return (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    }
    let (p1, _) = band_limited_extremes(&x[..to], from);
    let i1 = (from..to).fold(from, |b, k| if x[k] > x[b] { k } else { b });
    let (mut p2, mut i2) = (f64::NEG_INFINITY, from);
    for k in from..to {
        let v = lowpass_at(x, dt, P2_CUTOFF, k as f64 * dt);
        if v > p2 {
            (p2, i2) = (v, k);
        }
    }
    (p1, i1 as f64 * dt, p2, i2 as f64 * dt)
}

/// Largest and smallest value of the band-limited signal behind the samples x[from..]: around
/// each sampled extreme, the Whittaker–Shannon reconstruction (Lanczos window, 16 samples a
/// side) on 64 points per step (the sampled maximum of the smooth-rail force was 255 N below
/// its band-limited peak). Where the signal is clipped (F = 0 without contact) the clipped
/// value is the extreme.
pub(super) fn band_limited_extremes(x: &[f64], from: usize) -> (f64, f64) {
    const A: usize = 16;
    const SUB: usize = 64;
    let n = x.len();
    if from >= n {
        return (f64::NAN, f64::NAN);
    }
    let at = |t: f64| -> f64 {
        let k0 = t.floor() as i64;
        let mut sum = 0.0;
        for k in (k0 - A as i64 + 1)..=(k0 + A as i64) {
            let kk = k.clamp(0, n as i64 - 1) as usize;
            let u = t - k as f64;
            let w = if u.abs() < 1e-12 {
                1.0
            } else if u.abs() >= A as f64 {
                0.0
            } else {
                let pu = PI * u;
                (pu.sin() / pu) * ((pu / A as f64).sin() / (pu / A as f64))
            };
            sum += x[kk] * w;
        }
        sum
    };
    let refine = |i: usize, sign: f64| -> f64 {
        let mut best = sign * x[i];
        // Only away from the ends (the reconstruction needs samples on both sides) and where
        // no sample it uses is clipped at 0 (a clipped signal is not band-limited: the
        // reconstruction would ring, e.g. below 0 next to a loss of contact).
        let unclipped = |a: usize, b: usize| x[a..=b].iter().all(|v| *v != 0.0);
        // Near a clip (the P1 of a wheel landing after contact loss, a few steps later) the
        // smooth peak between its clean neighbours: the quartic through the five samples
        // around it (the largest sample alone was up to ⅛ F'' dt² low, 0.43 kN of a worn
        // flat's 85 kN dynamic P1 at 130 km/h and 2 kHz).
        let quartic = |t: f64| lagrange5(&x[i - 2..=i + 2], t - i as f64 + 2.0);
        let local: Option<&dyn Fn(f64) -> f64> =
            if i >= from.max(A) && i + A < n && unclipped(i + 1 - A, i + A) {
                Some(&at)
            } else if i >= from.max(2) && i + 2 < n && unclipped(i - 2, i + 2) {
                Some(&quartic)
            } else {
                None
            };
        if let Some(f) = local {
            for j in 0..=2 * SUB {
                let t = i as f64 - 1.0 + j as f64 / SUB as f64;
                best = best.max(sign * f(t));
            }
        }
        sign * best
    };
    let win = &x[from..];
    let imax = from + (0..win.len()).fold(0, |b, j| if win[j] > win[b] { j } else { b });
    let imin = from + (0..win.len()).fold(0, |b, j| if win[j] < win[b] { j } else { b });
    (refine(imax, 1.0), refine(imin, -1.0))
}

/// The polynomial through y[0..5] at the nodes 0 … 4, at u.
fn lagrange5(y: &[f64], u: f64) -> f64 {
    (0..5)
        .map(|k| {
            let w: f64 = (0..5)
                .filter(|&m| m != k)
                .map(|m| (u - m as f64) / (k as f64 - m as f64))
                .product();
            w * y[k]
        })
        .sum()
}

/// Time with d < 0 from sample `from` on (d linear between samples, so each sign change is
/// placed at its interpolated zero crossing), and when d first went below 0.
pub(super) fn time_below_zero(d: &[f64], dt: f64, from: usize) -> (f64, Option<f64>) {
    let (mut total, mut first) = (0.0, None);
    for n in from..d.len().saturating_sub(1) {
        let (a, b) = (d[n], d[n + 1]);
        let frac = match (a < 0.0, b < 0.0) {
            (true, true) => 1.0,
            (false, false) => 0.0,
            (true, false) => a / (a - b),
            (false, true) => b / (b - a),
        };
        if frac > 0.0 && first.is_none() {
            let start = if a < 0.0 { 0.0 } else { a / (a - b) };
            first = Some((n as f64 + start) * dt);
        }
        total += frac * dt;
    }
    (total, first)
}

/// Components of F at n·V/d over the last whole number of bay crossings after `s0` (the
/// partition has `per_bay` steps per crossing, so the sums are exact Fourier coefficients of
/// the sampled periodic part).
pub(super) fn sleeper_harmonics(
    force: &[f64],
    dt: f64,
    s0: usize,
    per_bay: usize,
    fp: f64,
    band: f64,
) -> Vec<Harmonic> {
    let avail = force.len().saturating_sub(s0 + 1);
    let cycles = avail / per_bay;
    if cycles == 0 {
        return Vec::new();
    }
    let len = cycles * per_bay;
    let start = force.len() - len;
    // A line exactly at the band edge is in the band: 2000 / (80 / 0.6) = 14.999… in floating
    // point dropped the 2000 Hz line at 80 m/s.
    let nmax = harmonics_in_band(band, fp).min(per_bay / 2).min(20);
    (0..=nmax)
        .map(|n| {
            let om = 2.0 * PI * n as f64 * fp;
            let s: C64 = (start..force.len())
                .map(|j| force[j] * C64::from_polar(1.0, -om * j as f64 * dt))
                .sum::<C64>()
                / len as f64;
            let c = if n == 0 { s } else { 2.0 * s };
            Harmonic {
                n,
                f: n as f64 * fp,
                amplitude: c.norm(),
                phase: if n == 0 { 0.0 } else { c.arg() },
            }
        })
        .collect()
}

/// Highest n with n·fp within the band (a relative tolerance of 1e-9 for the edge).
pub(super) fn harmonics_in_band(band: f64, fp: f64) -> usize {
    (band / fp * (1.0 + 1e-9)).floor() as usize
}

impl Spectra {
    pub(super) fn of(run: &Run, dt: f64, s0: usize, band: f64) -> Self {
        let n = run.force.len() - s0;
        if n < 8 {
            return Spectra::default();
        }
        let len = n.next_power_of_two();
        let hann: Vec<f64> = (0..n)
            .map(|j| 0.5 - 0.5 * (2.0 * PI * j as f64 / (n - 1) as f64).cos())
            .collect();
        let norm: f64 = hann.iter().sum();
        let df = 1.0 / (len as f64 * dt);
        let m = ((band / df).floor() as usize + 1).min(len / 2);
        use rustfft::Fft;
        let fft = rustfft::algorithm::Radix4::<f64>::new(len, rustfft::FftDirection::Forward);
        let amp = |x: &[f64]| -> Vec<f64> {
            let seg = &x[s0..];
            let mean = seg.iter().sum::<f64>() / n as f64;
            let mut buf: Vec<C64> = (0..len)
                .map(|j| {
                    C64::new(
                        if j < n {
                            (seg[j] - mean) * hann[j]
                        } else {
                            0.0
                        },
                        0.0,
                    )
                })
                .collect();
            fft.process(&mut buf);
            (0..m)
                .map(|j| if j == 0 { 1.0 } else { 2.0 } * buf[j].norm() / norm)
                .collect()
        };
        Spectra {
            f: (0..m).map(|j| j as f64 * df).collect(),
            force: amp(&run.force),
            wheel: amp(&run.wheel),
            rail: amp(&run.rail),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The extremes between the samples of a band-limited signal (three tones up to 40 % of
    /// the sampling rate, sampled off their peaks) against the analytic signal evaluated on a
    /// fine grid: the sampled maximum misses by 2 %, the reconstruction by 2e-5.
    #[test]
    fn extremes_are_those_of_the_band_limited_signal() {
        let f = |t: f64| {
            1.0 + 0.5 * (2.0 * PI * 0.05 * t + 0.3).cos()
                + 0.3 * (2.0 * PI * 0.23 * t + 1.1).cos()
                + 0.2 * (2.0 * PI * 0.4 * t + 2.0).cos()
        };
        let x: Vec<f64> = (0..400).map(|n| f(n as f64)).collect();
        let (hi, lo) = band_limited_extremes(&x, 50);
        let fine: Vec<f64> = (50 * 1000..380 * 1000)
            .map(|j| f(j as f64 / 1000.0))
            .collect();
        let (top, bottom) = fine
            .iter()
            .fold((f64::MIN, f64::MAX), |(a, b), v| (a.max(*v), b.min(*v)));
        let sampled = x[50..].iter().cloned().fold(f64::MIN, f64::max);
        println!("max: analytic {top:.7}, sampled {sampled:.7}, reconstructed {hi:.7}; min: {bottom:.7} vs {lo:.7}");
        assert!((hi - top).abs() < 2e-3 * top && (top - sampled) > 10.0 * (hi - top).abs());
        assert!((lo - bottom).abs() < 2e-3);
    }

    /// P1 and P2 of an analytic impact: a smooth 20 kN bump 12 ms long (the P2 kind) and, 5 ms
    /// before its crest, an 800 Hz burst of 40 kN lasting a few ms (the P1 kind), sampled at
    /// 8 kHz: P1 is the sum's largest value (the analytic signal on a fine grid), P2 the bump's
    /// crest alone (the burst has nothing below 200 Hz), each to a small fraction of its size.
    #[test]
    fn impact_peaks_separate_p1_and_p2() {
        let (dt, tb, tc, p) = (1.25e-4, 0.05, 0.055, 1e5);
        let f = |t: f64| {
            let gauss = |u: f64, s: f64| (-0.5 * (u / s).powi(2)).exp();
            let bump = 2e4 * gauss(t - tc, 6e-3);
            let burst = 4e4 * gauss(t - tb, 1e-3) * (2.0 * PI * 800.0 * (t - tb)).cos();
            p + bump + burst
        };
        let x: Vec<f64> = (0..1200).map(|n| f(n as f64 * dt)).collect();
        let (from, to) = (((tb - 0.01) / dt) as usize, ((tc + 0.02) / dt) as usize);
        let (p1, t_p1, p2, t_p2) = impact_peaks(&x, dt, from, to);
        let top = (0..((to - from) * 100))
            .map(|j| f((from as f64 + j as f64 / 100.0) * dt))
            .fold(f64::MIN, f64::max);
        println!("P1 {p1:.1} (analytic {top:.1}) at {t_p1} s; P2 {p2:.1} (bump crest 120000) at {t_p2} s");
        assert!((p1 - top).abs() < 1e-3 * 4e4, "P1 {p1} vs {top}");
        assert!((p2 - 1.2e5).abs() < 5e-3 * 2e4, "P2 {p2}");
        assert!((t_p2 - tc).abs() <= 2.0 * dt, "t_P2 {t_p2}");
        assert!((t_p1 - tb).abs() <= 2.0 * dt, "t_P1 {t_p1}");
    }

    /// Time below zero of a sampled offset sine against the analytic fraction of the period:
    /// sin(ωt) < −0.5 for a third of each period; the first crossing at 7/12 of the period.
    #[test]
    fn time_without_contact_is_resolved_between_steps() {
        let (period, dt) = (1.0, 0.013);
        let d: Vec<f64> = (0..=(10.0 / dt) as usize)
            .map(|n| (2.0 * PI * n as f64 * dt / period).sin() + 0.5)
            .collect();
        let span = (d.len() - 1) as f64 * dt;
        let (total, first) = time_below_zero(&d, dt, 0);
        // Below zero on (k + 7/12, k + 11/12) periods.
        let exact: f64 = (0..12)
            .map(|k| {
                let (a, b) = (
                    (k as f64 + 7.0 / 12.0) * period,
                    (k as f64 + 11.0 / 12.0) * period,
                );
                (b.min(span) - a.min(span)).max(0.0)
            })
            .sum();
        println!("below zero {total:.5} s of {span:.3} s (analytic {exact:.5}); first {first:?}");
        assert!((total - exact).abs() < 2e-3, "{total} vs {exact}");
        assert!((first.unwrap() - 7.0 / 12.0).abs() < 1e-3);
    }

    /// The sleeper-passing lines up to the band edge, the edge included: at 80 m/s over 0.6 m
    /// bays (133.3 Hz) a 2 kHz band holds n = 0…15 (15 · 133.3 = 2000 Hz), not 0…14; each
    /// line is the signal's own: a force of known harmonics n·fp (n = 0…15, amplitudes and
    /// phases chosen here) is given back line by line, the edge's line too.
    #[test]
    fn the_line_at_the_band_edge_is_kept() {
        let fp = 80.0 / 0.6;
        assert_eq!(harmonics_in_band(2000.0, fp), 15);
        assert_eq!(harmonics_in_band(1999.0, fp), 14);
        let dt = 0.6 / 80.0 / 60.0;
        let line = |n: usize| (100.0 + 7.0 * n as f64, 0.3 * n as f64 - 2.0);
        let force: Vec<f64> = (0..4000)
            .map(|j| {
                let t = j as f64 * dt;
                5e4 + (1..=15)
                    .map(|n| {
                        let (a, phi) = line(n);
                        a * (2.0 * PI * n as f64 * fp * t + phi).cos()
                    })
                    .sum::<f64>()
            })
            .collect();
        let h = sleeper_harmonics(&force, dt, 0, 60, fp, 2000.0);
        assert_eq!(h.len(), 16);
        assert!((h[0].amplitude - 5e4).abs() < 1e-9 * 5e4, "{:?}", h[0]);
        for k in &h[1..] {
            let (a, phi) = line(k.n);
            // Phases are of t = 0 (the lines are taken over whole bays at the end).
            let want = C64::from_polar(a, phi);
            let got = C64::from_polar(k.amplitude, k.phase);
            assert!(
                (got - want).norm() < 1e-9 * a,
                "line {}: {got} vs {want}",
                k.n
            );
        }
        let h = sleeper_harmonics(&force, dt, 0, 60, fp, 1999.0);
        assert_eq!(h.last().map(|h| h.n), Some(14));
    }
}
