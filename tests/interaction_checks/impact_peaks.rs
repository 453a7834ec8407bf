//! Impact peaks and their error figures: a worn wheel flat's P1 and P2 at 50, 100 and
//! 130 km/h against the element-based FE, refined until its peaks settle.

use super::*;

/// A worn 50 mm wheel flat (raised cosine of depth L²/16R), its middle first under the contact
/// after `first` m, written out here again: the profile at distance `dist` rolled.
fn worn_flat(radius: f64, length: f64, first: f64, dist: f64) -> f64 {
    let c = 2.0 * PI * radius;
    let u = (dist - first).rem_euclid(c);
    let u = if u > 0.5 * c { u - c } else { u };
    if u.abs() < 0.5 * length {
        let depth = length * length / (16.0 * radius);
        -0.5 * depth * (1.0 + (2.0 * PI * u / length).cos())
    } else {
        0.0
    }
}

/// The P2 definition (the force low-passed at 200 Hz by a sinc under a Lanczos window of 8
/// zero crossings a side, its taps normalised), written out here again, at time t.
fn p2_filter(x: &[f64], dt: f64, t: f64) -> f64 {
    let (fc, zeros) = (200.0, 8.0);
    let half = zeros / (2.0 * fc);
    let k0 = ((t - half) / dt).ceil().max(0.0) as usize;
    let k1 = (((t + half) / dt).floor() as usize).min(x.len() - 1);
    let (mut sum, mut norm) = (0.0, 0.0);
    for (k, xk) in x.iter().enumerate().take(k1 + 1).skip(k0) {
        let u = 2.0 * fc * (t - k as f64 * dt);
        let h = if u.abs() < 1e-12 {
            1.0
        } else {
            let (a, b) = (PI * u, PI * u / zeros);
            (a.sin() / a) * (b.sin() / b)
        };
        sum += h * xk;
        norm += h;
    }
    sum / norm
}

/// The flat's passes under the wheel: (enter, leave) s, for a wheel of `radius` at `v` over
/// `duration` (its middle at first + k·2πR).
fn passes(radius: f64, length: f64, first: f64, v: f64, duration: f64) -> Vec<(f64, f64)> {
    (0..)
        .map(|k| first + k as f64 * 2.0 * PI * radius)
        .map(|mid| ((mid - 0.5 * length) / v, (mid + 0.5 * length) / v))
        .take_while(|&(_, leave)| leave + 0.02 <= duration)
        .collect()
}

/// The largest value of the samples x[range] (step 1), between the samples too: the vertex of
/// the parabola through the largest and its two neighbours (its error is of order F‴ Δt³,
/// below a newton on these meshes' steps), written out here.
fn peak_between(x: &[f64], range: std::ops::Range<usize>) -> f64 {
    let i = range
        .clone()
        .fold(range.start, |b, k| if x[k] > x[b] { k } else { b });
    if i < 1 || i + 1 >= x.len() || x[i - 1] == 0.0 || x[i + 1] == 0.0 {
        return x[i];
    }
    let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
    let curvature = a - 2.0 * b + c;
    if curvature >= 0.0 {
        return b;
    }
    b - (a - c) * (a - c) / (8.0 * curvature)
}

/// Per FE mesh and pass: P1 (the largest force over the pass and the 20 ms after it,
/// [`peak_between`]) and P2 ([`p2_filter`] every 10 µs there); and the finest mesh's time
/// without contact. The FE with the contact on a node at every step (h = V Δt, as the
/// node-aligned references: no element-passing excitation, which in the FE with the wheel
/// between nodes rippled its raw peaks and slowed their convergence to first order or less),
/// h = d/480, d/960, d/1920. Kept as `fe-worn-flat-KMH`.
#[derive(serde::Serialize, serde::Deserialize)]
struct FePeaks {
    p1: Vec<Vec<f64>>,
    p2: Vec<Vec<f64>>,
    lost: f64,
}

fn fe_peaks(p: &Params, s: &Setup, flat: (f64, f64)) -> FePeaks {
    let name = format!("fe-worn-flat-{:.0}", s.speed * 3.6);
    stored(&name, &format!("{p:?}; {s:?}"), || {
        let (length, first) = flat;
        let w = &s.wheel;
        let rough = |dist: f64| worn_flat(w.radius, length, first, dist);
        let windows = passes(w.radius, length, first, s.speed, s.duration);
        let (mut p1, mut p2, mut lost) = (Vec::new(), Vec::new(), 0.0);
        for ne in [480, 960, 1920] {
            let dt = p.d / (ne as f64 * s.speed);
            let f: Vec<f64> = ind::fe_wheels(
                p,
                s.speed,
                (w.mass, w.load, w.c_h),
                &rough,
                &[0.0],
                80,
                ne,
                dt,
                20.0 * p.d + s.x0,
                s.duration,
                1,
                None,
                None,
                None,
            )
            .iter()
            .map(|x| x.1[0].1)
            .collect();
            let span = |(a, b): (f64, f64)| (a / dt) as usize..((b + 0.02) / dt) as usize;
            p1.push(windows.iter().map(|&w| peak_between(&f, span(w))).collect());
            let every = ((1e-5 / dt).round() as usize).max(1);
            p2.push(
                windows
                    .iter()
                    .map(|&w| {
                        span(w)
                            .step_by(every)
                            .map(|k| p2_filter(&f, dt, k as f64 * dt))
                            .fold(f64::MIN, f64::max)
                    })
                    .collect(),
            );
            lost = f.iter().filter(|x| **x == 0.0).count() as f64 * dt;
        }
        FePeaks { p1, p2, lost }
    })
}

/// Issue 34 (2): a worn 50 mm flat on the 600 kg wheel at the defaults (2 kHz band) at 50 and
/// 100 km/h, where the wheel keeps contact, and at 130 km/h, where it leaves the rail at the
/// first impact and lands. The FE's peaks must converge at least at first order (each halving
/// of h at least halves the change, so the finest mesh is within its change from the one
/// before); every P1 and P2 the run reports must lie within its own error figure of the
/// FE's, up to that FE error; and P1 within 5e-3 of the dynamic peak P1 − P at all three
/// speeds. Contact is lost in both at 130 km/h only.
#[test]
fn worn_flat_peaks_lie_within_their_error_figures_of_the_fe() {
    let p = Params::default();
    let flat = (0.05, 2.025);
    println!("worn 50 mm flat, 600 kg wheel, default band: peaks (kN) vs the FE (h = d/1920):");
    for (kmh, duration) in [(50.0, 0.17), (100.0, 0.161), (130.0, 0.161)] {
        let mut s = fe_case(Roughness::Smooth, vec![]);
        s.speed = kmh / 3.6;
        s.x0 = 0.0;
        s.duration = duration;
        s.settle = None;
        s.impacts = vec![trackvib::impacts::Impact::Flat {
            wheel: 1,
            length: flat.0,
            shape: trackvib::impacts::FlatShape::Worn,
            first: flat.1,
        }];
        let fe = fe_peaks(&p, &s, flat);
        let gf = interaction(&p, &s).unwrap();
        let load = s.wheel.load;
        assert_eq!(gf.peaks.len(), fe.p1[2].len());
        // The FE's value on the finest mesh, its error (the last change) and its ratio.
        let fe_at = |x: &[Vec<f64>], i: usize| {
            let (a, b, c) = (x[0][i], x[1][i], x[2][i]);
            (c, (c - b).abs(), (b - a).abs() / (c - b).abs())
        };
        for (i, k) in gf.peaks.iter().enumerate() {
            let ((fe1, err1, r1), (fe2, err2, r2)) = (fe_at(&fe.p1, i), fe_at(&fe.p2, i));
            let (d1, d2) = (k.p1 - fe1, k.p2 - fe2);
            let share = d1.abs() / (fe1 - load);
            println!(
                "  {kmh} km/h pass {}: P1 {:.3} ± {:.3} vs FE {:.3} ± {:.3} (ratio {r1:.1}; {:+.3}: {share:.1e} of P1 − P); P2 {:.3} ± {:.3} vs FE {:.3} ± {:.3} (ratio {r2:.1}; {:+.3})",
                i + 1, k.p1 / 1e3, k.p1_error / 1e3, fe1 / 1e3, err1 / 1e3, d1 / 1e3,
                k.p2 / 1e3, k.p2_error / 1e3, fe2 / 1e3, err2 / 1e3, d2 / 1e3
            );
            assert!(
                r1 >= 2.0 && r2 >= 2.0,
                "FE peaks not converging: {r1}, {r2}"
            );
            assert!(d1.abs() <= k.p1_error + err1, "P1 {} vs FE {fe1}", k.p1);
            assert!(d2.abs() <= k.p2_error + err2, "P2 {} vs FE {fe2}", k.p2);
            assert!(share < 5e-3, "P1 {share} of the dynamic peak off");
        }
        let loses = kmh > 120.0;
        assert_eq!(gf.loss_time > 0.0, loses, "GF contact loss");
        assert_eq!(fe.lost > 0.0, loses, "FE contact loss");
    }
}
