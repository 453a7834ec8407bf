//! Checks of the "beyond the paper" computations (dispersion, decay rates, support forces,
//! sweeps, fitting, simpler models) against independent references.

mod independent;

use independent as ind;
use num_complex::Complex64 as C;
use std::f64::consts::PI;
use trackvib::dispersion::{decay_rates, dispersion, third_octave_bands, EN15461_SPANS};
use trackvib::Params;

/// With the supports disconnected the Floquet multipliers are e^{−ikd} of the free Timoshenko
/// rail, k from its own dispersion relation (solved here from the beam equations for
/// w, θ ∝ e^{−ikx}: (mω² − κGS k²)(ρIω² − EI k² − κGS) − (κGS k)² = 0), decaying or outgoing
/// branch — below and above the second (shear) cut-off.
#[test]
fn free_rail_dispersion_is_the_timoshenko_relation() {
    let mut p = Params::mazilu2010();
    for name in ["kr", "cr", "kx", "cx", "ka", "ca"] {
        p.set(name, 0.0).unwrap();
    }
    let (kgs, ei, ri) = (p.kappa * p.G * p.S, p.E * p.I, p.rho * p.I);
    let cutoff = (kgs / ri).sqrt() / (2.0 * PI);
    let mut worst: f64 = 0.0;
    for f in [20.0, 300.0, 1074.0, 3000.0, cutoff * 1.15, cutoff * 1.6] {
        let w2 = (2.0 * PI * f).powi(2);
        // a K² + b K + c = 0 in K = k².
        let a = ei * kgs;
        let b = -w2 * (p.m * ei + kgs * ri);
        let c = p.m * w2 * (ri * w2 - kgs);
        let disc = (C::new(b * b - 4.0 * a * c, 0.0)).sqrt();
        let roots = [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)];
        let expected: Vec<C> = roots
            .iter()
            .map(|k2| {
                let k = k2.sqrt();
                // e^{−ikx} must decay (Im k < 0) or, if real, travel outwards (k > 0).
                let k = if k.im > 1e-12 || (k.im.abs() <= 1e-12 && k.re < 0.0) {
                    -k
                } else {
                    k
                };
                (C::new(0.0, -1.0) * k * p.d).exp()
            })
            .collect();
        let w = &dispersion(&p, &[f]).unwrap()[0];
        let got: Vec<C> = (0..2)
            .map(|i| C::from_polar((-w.alpha[i]).exp(), -w.beta[i]))
            .collect();
        for e in &expected {
            let err = got.iter().map(|g| (g - e).norm()).fold(f64::MAX, f64::min);
            worst = worst.max(err);
            assert!(err < 1e-8, "f={f}: expected multiplier {e}, got {got:?}");
        }
    }
    println!("  free rail: Floquet multipliers = e^(−ikd) of the Timoshenko relation, worst {worst:.1e} (shear cut-off {cutoff:.0} Hz)");
}

/// On an undamped track the bending wave reaches β = π (a node at every support) exactly at
/// the rail's pinned-pinned frequency, where the pass band ends: just below it α = 0, just
/// above it a stop band (α > 0, β = π).
#[test]
fn pinned_pinned_frequency_ends_a_pass_band() {
    let mut p = Params::classic();
    for name in ["eta_rail", "eta_kr", "eta_kb"] {
        p.set(name, 0.0).unwrap();
    }
    let fpp = trackvib::rail::pinned_pinned_hz(&p);
    let w = dispersion(&p, &[fpp * 0.99, fpp, fpp * 1.01]).unwrap();
    println!(
        "  f_pp = {fpp:.3} Hz: β/π = {:.4}, {:.9}, {:.4}; α = {:.2e}, {:.2e}, {:.3} Np/bay",
        w[0].beta[0] / PI,
        w[1].beta[0] / PI,
        w[2].beta[0].abs() / PI,
        w[0].alpha[0],
        w[1].alpha[0],
        w[2].alpha[0]
    );
    assert!(w[0].alpha[0] < 1e-9 && w[0].beta[0] < 0.99 * PI);
    assert!((w[1].beta[0].abs() / PI - 1.0).abs() < 1e-6 && w[1].alpha[0] < 1e-6);
    assert!(w[2].alpha[0] > 0.01 && (w[2].beta[0].abs() / PI - 1.0).abs() < 1e-9);
}

/// EN 15461's TDR from the model's transfer receptances (band energies at the standard's
/// receiver grid) and the decay of the least attenuated Floquet wave (the multipliers of one
/// bay's transfer matrix): where one propagating wave carries the vibration (≥ 3 kHz, the
/// evanescent wave's near field gone within a few centimetres) they agree within 5 %. Lower
/// down they are not expected to agree (the near field and the standard's coarse grid at high
/// decay); there only their order is checked (within 0.75–2×), so that neither drifts far.
#[test]
fn decay_rate_is_the_floquet_waves_where_one_wave_carries_the_vibration() {
    let p = Params::mazilu2010();
    let bands = third_octave_bands(100.0, 5000.0);
    let r = decay_rates(&p, &bands, &EN15461_SPANS, 10).unwrap();
    for b in &r {
        println!(
            "  {:6.0} Hz: EN 15461 {:6.2} dB/m, Floquet wave {:6.2} dB/m",
            b.fc, b.tdr, b.tdr_wave
        );
        assert!(b.tdr > 0.0 && b.tdr_wave > 0.0);
        if b.fc >= 3000.0 {
            assert!((b.tdr / b.tdr_wave - 1.0).abs() < 0.05, "{b:?}");
        }
        assert!(
            b.tdr / b.tdr_wave < 2.0 && b.tdr / b.tdr_wave > 0.75,
            "{b:?}"
        );
    }
}

mod support {
    use super::*;
    use trackvib::moving::Force;
    use trackvib::support_forces::{moving_history, receptance, ROWS};

    /// A harmonic force switched on above a sleeper (V = 0): once the start-up has died away
    /// the time-domain support Green's functions give Re[S(ω) e^{iωt}] with S the stationary
    /// support receptance (frequency domain, solved directly) — rail, sleeper, ballast, forces —
    /// within the support history's reported error figure.
    #[test]
    fn stationary_harmonic_load_settles_to_the_support_receptance() {
        let p = Params::mazilu2010();
        for f in [120.0, 480.0] {
            let force = Force::Harmonic {
                static_: 0.0,
                amplitude: 1.0,
                freq: f,
                phase: 0.0,
            };
            let h = moving_history(&p, 0.0, 0.0, &force, 0.6).unwrap();
            let s = receptance(&p, &[f], 0.0).unwrap()[0];
            let om = 2.0 * PI * f;
            for (c, name) in ROWS.iter().enumerate() {
                if ["x", "alpha"].contains(name) {
                    continue; // zero by symmetry under a vertical load above the sleeper
                }
                let peak = s[c].norm();
                let worst = h
                    .t
                    .iter()
                    .enumerate()
                    .filter(|(_, &t)| t > 0.4)
                    .map(|(n, &t)| (h.rows[c][n] - (s[c] * C::from_polar(1.0, om * t)).re).abs())
                    .fold(0.0f64, f64::max)
                    / peak;
                println!(
                    "  {f} Hz {name}: settled history vs receptance, {worst:.1e} of the amplitude (reported band error {:.1e})",
                    h.band_error
                );
                assert!(worst < 5e-3, "{f} Hz {name}: {worst:e}");
                // The reported error figure bounds the measured one.
                assert!(
                    worst <= h.band_error,
                    "{f} Hz {name}: {worst:e} above the reported {:e}",
                    h.band_error
                );
            }
        }
    }

    /// The same with the force given as samples (linearly interpolated, 30 per period at
    /// 120 Hz): the settled history is Re[S(ω) e^{iωt}] up to the interpolation's own amplitude
    /// loss 1 − sinc²(ωΔt/2) = 3.7e-3 and the band error. (A standing load was moved a bay
    /// every step, so only the lag-0 correction was left: a sampled force came out as the
    /// quasi-static S(0)·P(t), 0.16–3 of the amplitude off; and the lag-0 integrals scaled the
    /// samples twice, 3.8e3 times too large.)
    #[test]
    fn sampled_force_settles_to_the_support_receptance() {
        let p = Params::mazilu2010();
        let f = 120.0;
        let dt = 1.0 / (30.0 * f);
        let om = 2.0 * PI * f;
        let values: Vec<f64> = (0..=(0.6 / dt) as usize)
            .map(|n| (om * n as f64 * dt).cos())
            .collect();
        let h = moving_history(&p, 0.0, 0.0, &Force::Samples { dt, values }, 0.6).unwrap();
        let s = receptance(&p, &[f], 0.0).unwrap()[0];
        let u = 0.5 * om * dt;
        let interpolation = 1.0 - (u.sin() / u).powi(2);
        for (c, name) in ROWS.iter().enumerate() {
            if ["x", "alpha"].contains(name) {
                continue;
            }
            let worst =
                h.t.iter()
                    .enumerate()
                    .filter(|(_, &t)| t > 0.4)
                    .map(|(n, &t)| (h.rows[c][n] - (s[c] * C::from_polar(1.0, om * t)).re).abs())
                    .fold(0.0f64, f64::max)
                    / s[c].norm();
            println!(
                "  sampled {f} Hz {name}: {worst:.1e} of the amplitude (interpolation {interpolation:.1e}, band error {:.1e})",
                h.band_error
            );
            assert!(
                worst <= interpolation + h.band_error,
                "{name}: {worst:e} beyond {interpolation:e} + {:e}",
                h.band_error
            );
        }
    }

    /// A constant force moving slowly over the sleeper: the support follows the static
    /// influence line S(f = 0, ξ = x(t)) of the stationary solution, up to the viscous lag of
    /// the dampers, which is linear in V (halving V halves the difference); and the subgrade
    /// force integrated over the passage equals the static influence line's integral over the
    /// same path (Newton: every support carries the load in turn).
    #[test]
    fn slow_constant_load_follows_the_static_influence_line() {
        let p = Params::mazilu2010();
        let force = Force::Harmonic {
            static_: 1.0,
            amplitude: 0.0,
            freq: 0.0,
            phase: 0.0,
        };
        let peak = receptance(&p, &[0.0], 0.0).unwrap()[0];
        let mut lag = Vec::new();
        for v in [1.0, 2.0] {
            let h = moving_history(&p, v, -3.0, &force, 6.0 / v).unwrap();
            let mut worst: f64 = 0.0;
            let (mut integral, mut reference) = (0.0, 0.0);
            let dt = h.t[1];
            for n in 0..h.t.len() {
                let s = receptance(&p, &[0.0], h.x[n]).unwrap()[0];
                integral += h.rows[7][n] * dt * v;
                reference += s[7].re * dt * v;
                if h.t[n] > 0.4 {
                    for c in [0usize, 2, 4, 6, 7] {
                        worst = worst.max((h.rows[c][n] - s[c].re).abs() / peak[c].norm());
                    }
                }
            }
            println!("  {v} m/s constant load: support vs static influence line {worst:.2e} of the peak; ∫ F_subgrade V dt = {integral:.5} N m, static path integral {reference:.5} N m");
            assert!(
                (integral / reference - 1.0).abs() < 1e-3,
                "{integral} vs {reference}"
            );
            lag.push(worst);
        }
        let ratio = lag[1] / lag[0];
        println!("  difference ratio 2 m/s : 1 m/s = {ratio:.3} (viscous lag ∝ V)");
        assert!(lag[0] < 1e-2 && (ratio - 2.0).abs() < 0.1, "{lag:?}");
    }

    /// The two ways to the force into the subgrade agree: the ballast block's balance
    /// (kb, cb, Mb; used by the solver) and the subgrade's own elements ks, cs on u plus the
    /// Maxwell dashpot cs1 on v.
    #[test]
    fn subgrade_force_from_the_ballast_equals_the_subgrade_elements() {
        let p = Params::mazilu2010();
        let f: Vec<f64> = (0..=40).map(|i| f64::from(i) * 40.0).collect();
        let r = receptance(&p, &f, 0.3).unwrap();
        for (fi, row) in f.iter().zip(&r) {
            let om = 2.0 * PI * fi;
            let (u, v) = (row[4], row[5]);
            let direct = C::new(p.ks, om * p.cs) * u + C::new(0.0, om * p.cs1) * v;
            assert!(
                (direct - row[7]).norm() <= 1e-9 * row[7].norm(),
                "{fi} Hz: {direct} vs {}",
                row[7]
            );
        }
    }
}

/// The continuous-support model with an Euler–Bernoulli rail is the textbook infinite beam on
/// a Winkler foundation: H = 1/(8 EI λ³), λ⁴ = (k_f − mω²)/4EI with k_f = K_ww/d the support's
/// dynamic stiffness per metre, λ the root with Re λ > |Im λ| (both waves decay) — closed form,
/// no transfer matrices, k_f from the support's element energies written out independently.
/// (Pad rotation off so the foundation has no rotational part.)
#[test]
fn continuous_euler_bernoulli_model_is_the_beam_on_winkler_foundation() {
    let mut p = Params::mazilu2010();
    for name in ["kx", "cx", "ka", "ca"] {
        p.set(name, 0.0).unwrap();
    }
    let (q, _) = trackvib::models::variant(&p, "euler-bernoulli").unwrap();
    let mut worst: f64 = 0.0;
    for f in [0.0, 30.0, 120.0, 480.0, 1074.0, 1500.0] {
        let om = 2.0 * PI * f;
        // The support's dynamic stiffness from its element energies (tests/independent), not
        // from the solver's support matrices.
        let k = ind::support_stiffness(&p, f)[0] / p.d;
        let l4 = (k - p.m * om * om) / (4.0 * p.E * p.I);
        let lam = (0..4)
            .map(|j| l4.powf(0.25) * C::from_polar(1.0, f64::from(j) * PI / 2.0))
            .find(|l| l.re > l.im.abs())
            .unwrap();
        let exact = 1.0 / (8.0 * p.E * p.I * lam * lam * lam);
        let got = trackvib::models::receptance(&q, "continuous", &[f], 0.3).unwrap()[0];
        let err = (got - exact).norm() / exact.norm();
        worst = worst.max(err);
        assert!(err < 1e-5, "{f} Hz: {got} vs {exact}");
    }
    println!("  continuous EB model = beam on Winkler foundation, worst {worst:.1e}");
}

/// A sweep is the receptance of each model in turn, in order, also when split across threads;
/// and its map shows the physics: the track-on-pad resonance (~480 Hz) rises with the pad
/// stiffness, the pinned-pinned peak (a rail resonance of the span between sleepers) stays
/// within 2 % of the free span's lower pinned-pinned frequency while kr changes eightfold.
#[test]
fn sweep_rows_are_the_receptances_and_show_the_pad_resonance_moving() {
    use trackvib::sweep::{sweep, values};
    let p = Params::mazilu2010();
    let v = values("kr", 100e6, 800e6, 8, true).unwrap();
    let f: Vec<f64> = (150..=1300).map(f64::from).collect();
    let one = sweep(&p, "kr", &v, &f, 0.3, 1).unwrap();
    let many = sweep(&p, "kr", &v, &f, 0.3, 3).unwrap();
    assert_eq!(one, many);
    // The highest local maximum of |H| in [lo, hi].
    let peak = |row: &[C], lo: f64, hi: f64| -> f64 {
        let (mut best, mut at) = (0.0, 0.0);
        for i in 1..f.len() - 1 {
            let m = row[i].norm();
            let local = m > row[i - 1].norm() && m >= row[i + 1].norm();
            if local && f[i] >= lo && f[i] <= hi && m > best {
                best = m;
                at = f[i];
            }
        }
        at
    };
    let f_pp = ind::span_pinned_pinned_hz(&p);
    let mut last = 0.0;
    for (kr, row) in v.iter().zip(&one) {
        let mut q = p.clone();
        q.kr = *kr;
        let h = trackvib::periodic::Frequency::new(&q, 700.0)
            .unwrap()
            .driving_point(0.3)
            .unwrap();
        assert_eq!(row[550], h, "f = 700 Hz, kr = {kr}");
        let res = peak(row, 150.0, 950.0);
        let pp = peak(row, 1000.0, 1300.0);
        println!(
            "  kr = {:5.0} MN/m: pad resonance {res} Hz, pinned-pinned {pp} Hz",
            kr / 1e6
        );
        assert!(res > last, "the pad resonance rises with kr");
        assert!(
            (pp / f_pp - 1.0).abs() < 0.02,
            "pinned-pinned {pp} Hz, span {f_pp} Hz"
        );
        last = res;
    }
}

mod fitting {
    use super::*;
    use trackvib::fit::{fit, parse_measured, Free, Quantity};

    /// Deterministic standard normal numbers (xorshift64* and Box–Muller), for repeatable noise.
    fn normals(n: usize, mut s: u64) -> Vec<f64> {
        let mut next = move || {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            (s.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (a, b) = (next().max(1e-300), next());
                (-2.0 * a.ln()).sqrt() * (2.0 * PI * b).cos()
            })
            .collect()
    }

    /// A "measured" mobility written as CSV (dB re 1 m/(s N), phase in degrees) from a track
    /// with known pad and ballast parameters, with 0.3 dB of noise: read back as receptance,
    /// the fit starting from the paper's values recovers the known parameters within their
    /// reported standard errors (×4) and a few per cent, and the residual falls to the noise.
    #[test]
    fn fit_recovers_known_parameters_from_a_noisy_synthetic_curve() {
        let mut truth = Params::mazilu2010();
        truth.kr = 200e6;
        truth.kb = 90e6;
        truth.cb = 50e3;
        let f: Vec<f64> = (4..=300).map(|i| f64::from(i) * 5.0).collect();
        let noise = normals(f.len(), 0x5eed);
        let mut csv = String::from("# synthetic mobility\nfrequency,level_dB,phase_deg\n");
        for (i, &fi) in f.iter().enumerate() {
            let h = trackvib::periodic::Frequency::new(&truth, fi)
                .unwrap()
                .driving_point(0.3)
                .unwrap();
            let y = h * C::new(0.0, 2.0 * PI * fi); // mobility iωH
            csv.push_str(&format!(
                "{fi},{},{}\n",
                20.0 * y.norm().log10() + 0.3 * noise[i],
                y.arg().to_degrees()
            ));
        }
        let data = parse_measured(&csv, Quantity::Mobility, true).unwrap();
        // The conversion back to receptance (phase unaffected by the noise).
        let h0 = trackvib::periodic::Frequency::new(&truth, f[0])
            .unwrap()
            .driving_point(0.3)
            .unwrap();
        let ph = data.phase.as_ref().unwrap()[0];
        assert!(
            (ph - h0.arg().to_degrees()).abs() < 1e-9,
            "{ph} vs {}",
            h0.arg().to_degrees()
        );
        let free = [
            Free {
                name: "kr".into(),
                lo: 50e6,
                hi: 1e9,
            },
            Free {
                name: "kb".into(),
                lo: 20e6,
                hi: 500e6,
            },
            Free {
                name: "cb".into(),
                lo: 5e3,
                hi: 500e3,
            },
        ];
        let r = fit(&Params::mazilu2010(), &data, 0.3, &free).unwrap();
        println!(
            "  fit: rms {:.2} dB → {:.3} dB in {} evaluations ({})",
            r.rms_start_db, r.rms_db, r.evaluations, r.termination
        );
        for (k, want) in [truth.kr, truth.kb, truth.cb].iter().enumerate() {
            let rel = r.values[k] / want - 1.0;
            println!(
                "    {} = {:.4e} (true {want:.4e}, {:+.2} %), ±{:.2} %, sensitivity {:.2} dB",
                r.names[k],
                r.values[k],
                100.0 * rel,
                100.0 * r.rel_std_error[k],
                r.sensitivity_db[k]
            );
            assert!(rel.abs() < 0.03, "{}: {rel}", r.names[k]);
            assert!(
                rel.abs() < 4.0 * r.rel_std_error[k] + 1e-4,
                "{}: {rel} vs ±{}",
                r.names[k],
                r.rel_std_error[k]
            );
        }
        assert!(
            r.rms_db < 0.33 && r.rms_db > 0.25,
            "the residual is the noise: {}",
            r.rms_db
        );
    }

    #[test]
    fn bad_measured_files_name_the_line() {
        for (text, what) in [
            ("f,m\n10,1e-9\n5,2e-9\n", "line 3"),
            ("10,1e-9\n20,abc\n", "line 2"),
            ("10,-1\n20,1\n", "line 1"),
            ("10,1,0\n20,1\n", "line 2"),
            ("10,1\n", "two points"),
        ] {
            let e = parse_measured(text, Quantity::Receptance, false)
                .unwrap_err()
                .to_string();
            assert!(e.contains("data") && e.contains(what), "{text:?}: {e}");
        }
    }
}
