//! Wheel–rail interaction (issue 6): the Green's-matrix time stepping against an independent
//! direct time stepping of a finite beam-element track with the same wheel and contact, the
//! linear limit against the frequency-domain solution, and the static limit.
mod independent;
#[path = "common/stored.rs"]
mod stored;

use independent as ind;
use std::f64::consts::PI;
use stored::stored;
use trackvib::interaction::{interaction, Setup, DEFAULT_MEMORY};
use trackvib::roughness::Roughness;
use trackvib::wheel::Wheel;
use trackvib::Params;

/// The element-based FE's step for `s`, independent of the Green's-matrix run's: a quarter
/// period of the stop frequency of the load's window (f_band + 4V/d + 300 Hz, × 1.4).
fn fe_step(p: &Params, s: &Setup) -> f64 {
    1.0 / (4.0 * 1.4 * (s.band + 4.0 * s.speed / p.d + 300.0))
}

/// FE contact force (t, F) of a lone wheel with the setup's harmonic roughness and new wheel
/// flats ([`new_flat`]) on an 80-bay track, the wheel starting 20 bays + x0 from the left
/// end, on `ne` elements per bay with `sub` steps per [`fe_step`], every step.
fn fe_force(p: &Params, s: &Setup, ne: usize, sub: usize) -> Vec<(f64, f64)> {
    assert!(s.axles.is_empty() && s.vehicle.is_none() && s.defects.is_empty());
    let rail = harmonic_profile(s);
    let radius = s.wheel.radius;
    let flat = |dist: f64| -> f64 {
        s.impacts
            .iter()
            .map(|i| match *i {
                trackvib::impacts::Impact::Flat { length, first, .. } => {
                    new_flat(radius, length, first, dist)
                }
                _ => panic!("the FE reference takes new wheel flats only"),
            })
            .sum()
    };
    let rough = |dist: f64| rail(dist) + flat(dist);
    fe_lone_wheel(p, s, &rough, ne, sub, None)
        .into_iter()
        .map(|(t, w, _)| (t, w[0].1))
        .collect()
}

/// The FE run of [`fe_force`] on the profile `rough` (every step: t, the wheel's samples, the
/// pad force at sleeper `probe`).
fn fe_lone_wheel(
    p: &Params,
    s: &Setup,
    rough: &dyn Fn(f64) -> f64,
    ne: usize,
    sub: usize,
    probe: Option<usize>,
) -> Vec<(f64, Vec<ind::WheelSample>, f64)> {
    let w = &s.wheel;
    ind::fe_wheels(
        p,
        s.speed,
        (w.mass, w.load, w.c_h),
        rough,
        &[0.0],
        80,
        ne,
        fe_step(p, s) / sub as f64,
        20.0 * p.d + s.x0,
        s.duration,
        1,
        None,
        None,
        probe,
    )
}

/// A new wheel flat of `length` on a wheel of `radius`, first under the contact after `first`
/// m, written out here again: the wheel pivots about the chord's edges, its centre at
/// R cos(β − |θ|) while |θ| < β (sin β = L/2R, θ = u/R); the profile at distance `dist` rolled.
fn new_flat(radius: f64, length: f64, first: f64, dist: f64) -> f64 {
    let c = 2.0 * PI * radius;
    let u = (dist - first).rem_euclid(c);
    let u = if u > 0.5 * c { u - c } else { u };
    let beta = (length / (2.0 * radius)).asin();
    let th = u.abs() / radius;
    if th < beta {
        radius * (beta - th).cos() - radius
    } else {
        0.0
    }
}

/// The Green's-matrix contact force of `gf` against the element-based FE on three meshes
/// (h = d/24, d/48, d/96 with Δt = [`fe_step`]/4, /8, /16), extrapolated with the observed
/// order, after t = 0.15 s. Both are low-passed at 0.9 × the band (what the Green's-matrix run
/// resolves) and compared on the grid of [`fe_step`], which does not depend on the run's own
/// step.
struct FeComparison {
    /// Largest |F − P| of the GF run (low-passed), N.
    amp: f64,
    /// max |GF − FE extrapolated|, the FE's own error, relative to `amp`.
    diff: f64,
    fe_err: f64,
    /// Error ratio per mesh halving.
    order: f64,
    /// Time without contact after 0.15 s, s: GF and finest FE.
    lost: (f64, f64),
}

/// The FE comparisons' run: default wheel at 80 m/s from 0.17 m, 0.3 s, 2 kHz band.
fn fe_case(roughness: Roughness, defects: Vec<trackvib::defects::Defect>) -> Setup {
    Setup {
        speed: 80.0,
        x0: 0.17,
        duration: 0.3,
        band: 2000.0,
        memory: DEFAULT_MEMORY,
        settle: Some(0.15),
        wheel: Wheel::default(),
        roughness,
        defects,
        axles: vec![],
        impacts: vec![],
        vehicle: None,
    }
}

/// The FE part of [`compare_with_fe`]: each mesh's force low-passed on the grid of
/// [`fe_step`] from 0.15 s, and the finest mesh's time without contact; kept as `fe-NAME`.
#[derive(serde::Serialize, serde::Deserialize)]
struct FeRuns {
    f: Vec<Vec<f64>>,
    lost: f64,
}

fn fe_runs(name: &str, p: &Params, s: &Setup) -> FeRuns {
    stored(&format!("fe-{name}"), &format!("{p:?}; {s:?}"), || {
        let dt = fe_step(p, s);
        let fc = 0.9 * s.band;
        let meshes = [(24, 4), (48, 8), (96, 16), (192, 32)];
        let runs: Vec<Vec<(f64, f64)>> = meshes
            .iter()
            .map(|&(ne, sub)| fe_force(p, s, ne, sub))
            .collect();
        let n = (s.duration / dt).floor() as usize - (0.01 / dt).ceil() as usize;
        let s0 = (0.15 / dt).ceil() as usize;
        let f = runs
            .iter()
            .zip(meshes.map(|m| m.1 as f64))
            .map(|(r, sub)| {
                let x: Vec<f64> = r.iter().map(|x| x.1).collect();
                (s0..n)
                    .map(|k| lowpass_at(&x, dt / sub, fc, k as f64 * dt))
                    .collect()
            })
            .collect();
        let finest = runs[3].iter().filter(|x| x.0 >= 0.15 && x.1 == 0.0).count();
        FeRuns {
            f,
            lost: finest as f64 * dt / meshes[3].1 as f64,
        }
    })
}

fn compare_with_fe(
    name: &str,
    p: &Params,
    s: &Setup,
    gf: &trackvib::interaction::Interaction,
) -> FeComparison {
    let dt = fe_step(p, s);
    let fc = 0.9 * s.band;
    let FeRuns { f, lost } = fe_runs(name, p, s);
    let n = (s.duration / dt).floor() as usize - (0.01 / dt).ceil() as usize;
    let s0 = (0.15 / dt).ceil() as usize;
    let fg: Vec<f64> = (s0..n)
        .map(|k| lowpass_at(&gf.force, gf.dt, fc, k as f64 * dt))
        .collect();
    let load = s.wheel.load;
    let amp = fg.iter().fold(0.0f64, |m, f| m.max((f - load).abs()));
    let dmax = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / amp
    };
    // The finest three meshes: the observed ratio per halving, the extrapolation with it.
    let order = dmax(&f[1], &f[2]) / dmax(&f[2], &f[3]);
    let rich: Vec<f64> = f[2]
        .iter()
        .zip(&f[3])
        .map(|(b, c)| c + (c - b) / (order - 1.0))
        .collect();
    FeComparison {
        amp,
        diff: dmax(&fg, &rich),
        fe_err: dmax(&f[3], &rich),
        order,
        lost: (gf.loss_time_window, lost),
    }
}

/// Static limit: a constant load on a smooth rail. A standing wheel sits at the Hertz
/// compression (P/C_H)^{2/3} plus the static track deflection P·w(x) (static beam elements);
/// a slowly rolling one follows that influence line, the difference ∝ V (inertia and damping
/// of the moving load ∝ V, the wheel's inertia ∝ V²): each halving of V must at least halve it.
#[test]
fn static_limit_is_hertz_plus_static_deflection() {
    let p = Params::default();
    let wheel = Wheel::default();
    let d0 = (wheel.load / wheel.c_h).powf(2.0 / 3.0);
    let standing = |x0: f64| Setup {
        speed: 0.0,
        x0,
        duration: 0.05,
        band: 500.0, // the lowest band (200 Hz was silently raised to it)
        memory: 0.15,
        settle: None,
        wheel: wheel.clone(),
        roughness: Roughness::Smooth,
        defects: vec![],
        axles: vec![],
        impacts: vec![],
        vehicle: None,
    };
    for x0 in [0.0, 0.15, 0.3] {
        let r = interaction(&p, &standing(x0)).unwrap();
        let expect = d0 + wheel.load * ind::static_deflection(&p, x0, 150).re;
        let worst = r
            .wheel
            .iter()
            .fold(0.0f64, |m, z| m.max((z / expect - 1.0).abs()));
        println!("standing wheel at x = {x0}: z = {:.9e} m, Hertz + static beam {expect:.9e} m (rel. {worst:.1e}); F = {:.3} N", r.wheel[0], r.force[r.force.len() - 1]);
        assert!(worst < 1e-8);
        assert!(r.force.iter().all(|f| (f / wheel.load - 1.0).abs() < 1e-9));
    }
    // Rolling slowly over three bays.
    let mut devs = Vec::new();
    for v in [2.0, 1.0, 0.5] {
        let s = Setup {
            speed: v,
            duration: 3.0 * p.d / v,
            settle: Some(0.0),
            ..standing(0.0)
        };
        let r = interaction(&p, &s).unwrap();
        let step = (r.x.len() / 40).max(1);
        let (mut dev, mut top) = (0.0f64, 0.0f64);
        for n in (r.x.len() / 3..r.x.len()).step_by(step) {
            let expect =
                d0 + wheel.load * ind::static_deflection(&p, r.x[n].rem_euclid(p.d), 150).re;
            dev = dev.max((r.wheel[n] - expect).abs());
            top = top.max(expect);
        }
        println!(
            "rolling at {v} m/s: max |z − (Hertz + static influence line)| = {:.3e} of z",
            dev / top
        );
        devs.push(dev / top);
    }
    let ratios = [devs[0] / devs[1], devs[1] / devs[2]];
    println!(
        "  ratios per halving of V: {:.3}, {:.3}",
        ratios[0], ratios[1]
    );
    // Vanishes at least linearly in V (a damping term ∝ V plus wheel inertia ∝ V²).
    assert!(devs[0] < 1e-3 && ratios.iter().all(|r| (1.8..4.2).contains(r)));
}

/// Linear limit: for a small harmonic roughness (0.05 µm, so the contact is linear to 1e-4),
/// the roughness-driven contact force (the run minus the same run on a smooth rail) must be
/// the frequency-domain solution of [`hill_wheels`] on one wheel: the sleeper-passing
/// sidebands f ± n·V/d coupled through the moving receptance's bay harmonics from the
/// wavenumber integral (no Green's functions), the wheel receptance −1/(Mω²) plus its modes,
/// and the contact compliance 1/(1.5 C_H^{2/3} F^{1/3}) along the smooth run's force (the
/// sleeper passing modulates it). Components by least squares over 0.1–1 s.
///
/// At 500 Hz, rigid wheel: the carrier and the first sidebands within 5e-4 of the carrier
/// (measured 2026-12-22: 1.3e-4 and 4.7e-5; with a constant k_H, as this check had it before,
/// 1.8e-4 and 1.7e-3). With a wheel mode at 540 Hz the wheel's own receptance dominates, and
/// the time stepping (the force linear between samples, the wheel's dofs integrated exactly
/// for that) carries an O((ωΔt)²) error there; at the pinned-pinned frequency (1067 Hz at
/// 80 m/s) the time stepping converges only algebraically in its band (the sleepers kink the
/// moving load's influence line, as for H_V itself). Both at 1.5, 2 and 3 kHz: the carrier
/// within 2e-3 (measured 1.5e-3, 1.1e-3, 1.3e-3 and 5.9e-4, 5.4e-4, 5.1e-4), the first
/// sidebands within 3e-3 (at most 2.0e-4 and 1.6e-3).
#[test]
fn small_roughness_gives_the_frequency_domain_force() {
    use nalgebra::DMatrix;
    use num_complex::Complex64 as C;
    let p = Params::default();
    let (v, x0, amp, phase) = (80.0, 0.1, 5e-8, 0.3);
    let with_mode = Wheel {
        modes: vec![trackvib::wheel::Mode {
            f: 540.0,
            mass: 80.0,
            zeta: 0.03,
        }],
        ..Wheel::default()
    };
    let mut carriers = Vec::new();
    for (wavelength, bands, wheel) in [
        (0.16, vec![2000.0], Wheel::default()),
        (0.16, vec![1500.0, 2000.0, 3000.0], with_mode),
        (0.075, vec![1500.0, 2000.0, 3000.0], Wheel::default()),
    ] {
        let (f0, fp) = (v / wavelength, v / p.d);
        // Seven sidebands (with four the outermost lines were 2e-3 … 9e-3 off: a truncation).
        let ls: Vec<i64> = (-7..=7).filter(|&l| f0 + l as f64 * fp > 0.0).collect();
        let freqs: Vec<f64> = ls.iter().map(|&l| f0 + l as f64 * fp).collect();
        let orders = 2 * ls.iter().map(|l| l.abs()).max().unwrap();
        let carrier = ls.iter().position(|&l| l == 0).unwrap();
        // The wheel's receptance, written out: −1/(Mω²) + Σ 1/(m(ω_k² − ω² + 2iζω_kω)).
        let w = wheel.clone();
        let receptance = move |f: f64| {
            let om = 2.0 * PI * f;
            let mut h = C::new(-1.0 / (w.mass * om * om), 0.0);
            for m in &w.modes {
                let wk = 2.0 * PI * m.f;
                h += 1.0 / (m.mass * C::new(wk * wk - om * om, 2.0 * m.zeta * wk * om));
            }
            DMatrix::from_element(1, 1, h)
        };
        let kh = 1.5 * wheel.c_h.powf(2.0 / 3.0) * wheel.load.powf(1.0 / 3.0);
        let constant: Vec<Vec<C>> = vec![(-orders..=orders)
            .map(|m| C::new(if m == 0 { 1.0 / kh } else { 0.0 }, 0.0))
            .collect()];
        // Per band: the roughness-driven force and the contact compliance along its smooth run.
        let mut runs = Vec::new();
        for &band in &bands {
            let s = Setup {
                speed: v,
                x0,
                duration: 1.0,
                band,
                memory: 0.15,
                settle: Some(0.1),
                wheel: wheel.clone(),
                roughness: Roughness::Harmonic {
                    wavelength,
                    amplitude: amp,
                    phase,
                },
                defects: vec![],
                axles: vec![],
                impacts: vec![],
                vehicle: None,
            };
            let rough = interaction(&p, &s).unwrap();
            let smooth = interaction(
                &p,
                &Setup {
                    roughness: Roughness::Smooth,
                    ..s.clone()
                },
            )
            .unwrap();
            let x: Vec<f64> = rough
                .force
                .iter()
                .zip(&smooth.force)
                .map(|(r, s)| r - s)
                .collect();
            let fit = fit_lines(&rough.t, &x, &freqs, 0.1);
            let per_bay = (p.d / (v * rough.dt)).round() as usize;
            let from = rough.t.iter().position(|&t| t >= 0.1).unwrap();
            let modulated = vec![contact_compliance(
                &smooth.force,
                per_bay,
                from,
                orders,
                wheel.c_h,
            )];
            runs.push((band, fit, modulated));
        }
        let mut cases: Vec<HillCase> = runs
            .iter()
            .map(|(_, _, m)| {
                (
                    &receptance as &dyn Fn(f64) -> DMatrix<C>,
                    true,
                    m.as_slice(),
                )
            })
            .collect();
        cases.push((&receptance, true, &constant));
        let (hill, ref_err) = hill_wheels(&p, v, x0, &[0.0], (wavelength, amp, phase), &ls, &cases);
        let fixed = &hill[runs.len()][0];
        let mut carrier_err = Vec::new();
        for (r, (band, fit, _)) in runs.iter().enumerate() {
            let h = &hill[r][0];
            let big = h[carrier].norm();
            carriers.push(big);
            println!("λ = {wavelength} m (f = {f0:.1} Hz), band {band} Hz:");
            let mut worst = [0.0f64; 2];
            for (c, (f, l)) in freqs.iter().zip(&ls).enumerate() {
                let err = (fit[c] - h[c]).norm() / big;
                println!("  {f:8.2} Hz: time stepping {:8.4} N ∠{:+.4}, frequency domain {:8.4} N ∠{:+.4} (diff {err:.1e} of the carrier; constant k_H {:.1e})", fit[c].norm(), fit[c].arg(), h[c].norm(), h[c].arg(), (fit[c] - fixed[c]).norm() / big);
                if l.abs() <= 1 {
                    worst[l.unsigned_abs() as usize] = worst[l.unsigned_abs() as usize].max(err);
                }
            }
            println!(
                "  carrier {:.1e}, first sidebands {:.1e} (reference error {ref_err:.1e})",
                worst[0], worst[1]
            );
            if wavelength > 0.1 && wheel.modes.is_empty() {
                assert!(worst[0] < 5e-4 && worst[1] < 5e-4, "{worst:?}");
            }
            assert!(worst[1] < 3e-3, "first sidebands: {worst:?}");
            carrier_err.push(worst[0]);
        }
        if carrier_err.len() > 1 {
            println!("  carrier difference by band: {carrier_err:?}");
            // Converged with the step: within 2e-3 of the carrier at every band (with two
            // steps per sample and the base window it fell with the band from 3.5e-3 and
            // 2.5e-3 at 1.5 kHz).
            assert!(carrier_err.iter().all(|e| *e < 2e-3), "{carrier_err:?}");
        }
    }
    // The wheel mode near the excitation changes the force (else its check shows nothing).
    println!(
        "carrier with the 540 Hz wheel mode / rigid wheel: {:.3}",
        carriers[1] / carriers[0]
    );
    assert!((carriers[1] / carriers[0] - 1.0).abs() > 0.1);
}

/// Issue 15 (e): the linear limit of two wheels 2.4 m (four bays) apart. For a small harmonic
/// roughness (0.05 µm) each wheel's roughness-driven force must be the frequency-domain
/// solution in which the rail under wheel a answers wheel b's force through the moving
/// transfer receptance at their offset: Hill's method over the sleeper-passing harmonics of
/// both wheels at once ([`hill_wheels`]), the bay harmonics ĥ from the wavenumber integral
/// ([`ind::moving_bay_harmonics`]: Floquet–Bloch, exact in the bay's Fourier index, no time
/// domain, no transfer matrices, no Green's functions), the wheel receptance −1/(Mω²) and the
/// contact compliance 1/k_H = 1/(1.5 C_H^{2/3} F^{1/3}) written out here, along each wheel's
/// smooth-rail force (the sleeper passing modulates it by 1.3 %). Every line within 5e-4 of
/// the carrier (measured 2026-12-22: 1.3e-4 and 1.5e-4; with a constant k_H 3.8e-3 and 3.4e-3,
/// the first sidebands carrying the modulation). The coupling matters: without the cross
/// receptances the solution moves by 1.4e-1 and 6.8e-2 of the carrier. Seven sidebands: with
/// four, the outermost (1033 Hz, next to the pinned-pinned peak) was 1e-2 off, a truncation.
#[test]
fn two_wheels_small_roughness_give_the_frequency_domain_force_with_cross_receptances() {
    use nalgebra::DMatrix;
    use num_complex::Complex64 as C;
    use trackvib::interaction::linear_harmonic;
    let p = Params::default();
    let (v, x0, lambda, amp, phase) = (80.0, 0.1, 0.16, 5e-8, 0.3);
    let spacing = 4.0 * p.d;
    let s = Setup {
        speed: v,
        x0,
        duration: 1.0,
        band: 2000.0,
        memory: DEFAULT_MEMORY,
        settle: Some(0.1),
        wheel: Wheel::default(),
        roughness: Roughness::Harmonic {
            wavelength: lambda,
            amplitude: amp,
            phase,
        },
        defects: vec![],
        axles: vec![spacing],
        impacts: vec![],
        vehicle: None,
    };
    let rough = interaction(&p, &s).unwrap();
    let smooth = interaction(
        &p,
        &Setup {
            roughness: Roughness::Smooth,
            ..s.clone()
        },
    )
    .unwrap();
    assert!((rough.axles[0].behind - spacing).abs() < 1e-12);
    assert!(rough.pair_kernels > 0, "the wheels are coupled");
    // Positive lines only: the one below (−33 Hz) carries next to nothing.
    let (f0, fp) = (v / lambda, v / p.d);
    let ls: Vec<i64> = (-7..=7).filter(|&l| f0 + l as f64 * fp > 0.0).collect();
    let freqs: Vec<f64> = ls.iter().map(|&l| f0 + l as f64 * fp).collect();
    let orders = 2 * ls.iter().map(|l| l.abs()).max().unwrap();
    let (nl, carrier) = (ls.len(), ls.iter().position(|&l| l == 0).unwrap());
    let mass = s.wheel.mass;
    let lone = move |f: f64| {
        let om = 2.0 * PI * f;
        DMatrix::from_fn(2, 2, |a, b| {
            C::new(if a == b { -1.0 / (mass * om * om) } else { 0.0 }, 0.0)
        })
    };
    let kh = 1.5 * s.wheel.c_h.powf(2.0 / 3.0) * s.wheel.load.powf(1.0 / 3.0);
    let constant: Vec<Vec<C>> = (0..2)
        .map(|_| {
            (-orders..=orders)
                .map(|m| C::new(if m == 0 { 1.0 / kh } else { 0.0 }, 0.0))
                .collect()
        })
        .collect();
    let per_bay = (p.d / (v * rough.dt)).round() as usize;
    let from = rough.t.iter().position(|&t| t >= 0.1).unwrap();
    let modulated: Vec<Vec<C>> = [&smooth.force, &smooth.axles[0].force]
        .iter()
        .map(|f| contact_compliance(f, per_bay, from, orders, s.wheel.c_h))
        .collect();
    let started = std::time::Instant::now();
    let (hill, ref_err) = hill_wheels(
        &p,
        v,
        x0,
        &[0.0, spacing],
        (lambda, amp, phase),
        &ls,
        &[
            (&lone, true, &modulated),
            (&lone, false, &modulated),
            (&lone, true, &constant),
            (&lone, false, &constant),
        ],
    );
    println!(
        "wavenumber bay harmonics and Hill: {nl} lines, {:.1} s, error {ref_err:.1e}",
        started.elapsed().as_secs_f64()
    );
    // The reference itself, on one wheel: its self terms against the library's Hill solution
    // (H_V from the Green's functions, its bay harmonics from 96 positions, constant k_H), two
    // routes that share nothing but the parameters. With 24, 48, 96 positions they differ by
    // 1.0e-3, 2.3e-4, 4.0e-5 of the carrier: the library's sampled harmonics alias.
    let one = linear_harmonic(
        &p,
        &Setup {
            axles: vec![],
            ..s.clone()
        },
        7,
        96,
    )
    .unwrap();
    let alone = &hill[3][0];
    let lone_diff = one
        .iter()
        .zip(alone)
        .fold(0.0f64, |m, ((_, a), b)| m.max((a - b).norm()))
        / alone[carrier].norm();
    println!("one wheel: wavenumber Hill vs the library's Hill {lone_diff:.1e} of the carrier");
    assert!(lone_diff < 2e-4, "{lone_diff}");
    println!("two wheels {spacing} m apart, λ = {lambda} m ({f0:.0} Hz) at {v} m/s:");
    let forces = [
        (&rough.force, &smooth.force),
        (&rough.axles[0].force, &smooth.axles[0].force),
    ];
    for (a, (fr, fs)) in forces.iter().enumerate() {
        let x: Vec<f64> = fr.iter().zip(fs.iter()).map(|(r, s)| r - s).collect();
        let fit = fit_lines(&rough.t, &x, &freqs, 0.1);
        let h = &hill[0][a];
        let big = h[carrier].norm();
        let gap = |y: &[C], only_near: bool| {
            y.iter()
                .zip(h)
                .zip(&ls)
                .filter(|(_, l)| !only_near || l.abs() <= 1)
                .fold(0.0f64, |m, ((u, h), _)| m.max((u - h).norm()))
                / big
        };
        for (c, &f) in freqs.iter().enumerate() {
            println!(
                "  wheel {} {f:8.2} Hz: time stepping {:8.4} N ∠{:+.4}, frequency domain {:8.4} N ∠{:+.4} (diff {:.1e} of the carrier)",
                a + 1,
                fit[c].norm(),
                fit[c].arg(),
                h[c].norm(),
                h[c].arg(),
                (fit[c] - h[c]).norm() / big
            );
        }
        let (near, every) = (gap(&fit, true), gap(&fit, false));
        let (coupling, fixed) = (gap(&hill[1][a], false), gap(&hill[2][a], false));
        let with_fixed = fit
            .iter()
            .zip(&hill[2][a])
            .fold(0.0f64, |m, (u, h)| m.max((u - h).norm()))
            / big;
        println!(
            "  wheel {}: carrier and first sidebands {near:.1e}, every line {every:.1e} (with a constant k_H {with_fixed:.1e}); the cross receptances move the solution by {coupling:.1e} of the carrier, the k_H modulation by {fixed:.1e}",
            a + 1
        );
        assert!(near < 5e-4 + ref_err, "wheel {}: {near}", a + 1);
        assert!(every < 5e-4 + ref_err, "wheel {}: {every}", a + 1);
        assert!(
            coupling > 20.0 * 2e-3,
            "the coupling is too weak to test: {coupling}"
        );
    }
}

/// One solution of [`hill_wheels`]: the wheels' receptance matrix at f, whether the rail's
/// cross terms are kept, each wheel's contact compliance harmonics.
type HillCase<'a> = (
    &'a dyn Fn(f64) -> nalgebra::DMatrix<num_complex::Complex64>,
    bool,
    &'a [Vec<num_complex::Complex64>],
);

/// Hill's method for wheels on the rail (issue 15 (e)), from the wavenumber integral's moving
/// transfer receptances ([`ind::moving_bay_harmonics`]): wheel a at `at[a]` m behind the first
/// (whole bays), lines f_l = f₀ + l·V/d for `ls`, the wheels' own receptance matrix `wheels(f)`
/// (wheel displacement, down, per unit upward force deviation on each wheel), each wheel's
/// linearised contact compliance 1/k_H(t) = Σ_m c_{a,m} e^{2πimVt/d} (`contact[a][m + 2L]`:
/// constant, or modulated by the parametric force, see [`contact_compliance`]), a harmonic
/// roughness (wavelength, amplitude, phase) from x₀:
/// Σ_n c_{a,l−n} F_{a,n} + Σ_b W_ab(f_l) F_{b,l} + Σ_b Σ_n ĥ^{ab}_{l−n}(f_n) e^{2πi(l−n)x₀/d} F_{b,n}
/// = r_a δ_{l0}, r_a = a e^{i(2π(x₀ − s_a)/λ + φ)}, solved for each of `cases` (the wheels'
/// receptance, and whether the rail's cross terms are kept) on the same bay harmonics.
/// Returns F[case][a][l] and the reference's quadrature error (relative).
#[allow(clippy::too_many_arguments)]
fn hill_wheels(
    p: &Params,
    v: f64,
    x0: f64,
    at: &[f64],
    (lambda, amp, phase): (f64, f64, f64),
    ls: &[i64],
    cases: &[HillCase],
) -> (Vec<Vec<Vec<num_complex::Complex64>>>, f64) {
    use nalgebra::{DMatrix, DVector};
    use num_complex::Complex64 as C;
    let (nw, nl) = (at.len(), ls.len());
    let f0 = v / lambda;
    let freqs: Vec<f64> = ls.iter().map(|&l| f0 + l as f64 * v / p.d).collect();
    let orders = 2 * ls.iter().map(|l| l.abs()).max().unwrap_or(0);
    // Distinct offsets receiver − source (whole bays: integers of d).
    let bays = |x: f64| (x / p.d).round() as i64;
    let mut offsets: Vec<i64> = Vec::new();
    for a in 0..nw {
        for b in 0..nw {
            let d = bays(at[b]) - bays(at[a]);
            if !offsets.contains(&d) {
                offsets.push(d);
            }
        }
    }
    let metres: Vec<f64> = offsets.iter().map(|&d| d as f64 * p.d).collect();
    // The bay harmonics at every line (the track's part: the wavenumber integral, a minute of
    // work; kept as `hill-Nw-V-λ`) and the quadrature's error.
    let name = format!("hill-{nw}w-{v}-{lambda}");
    let inputs = format!("{p:?}; {v} m/s; {freqs:?}; {metres:?}; {orders}");
    let (bay, ref_err): (Vec<Vec<Vec<C>>>, f64) = stored(&name, &inputs, || {
        let mut ref_err = 0.0f64;
        let bay = freqs
            .iter()
            .map(|&f| {
                let (h, e) = ind::moving_bay_harmonics(p, v, f, &metres, orders);
                ref_err = ref_err.max(e);
                h
            })
            .collect();
        (bay, ref_err)
    });
    let solve = |&(wheels, coupled, contact): &HillCase| -> Vec<Vec<C>> {
        let wheel_rec: Vec<DMatrix<C>> = freqs.iter().map(|&f| wheels(f)).collect();
        let mut m = DMatrix::<C>::zeros(nw * nl, nw * nl);
        let mut rhs = DVector::<C>::zeros(nw * nl);
        for a in 0..nw {
            for (row, &l) in ls.iter().enumerate() {
                for b in 0..nw {
                    if a != b && !coupled {
                        continue;
                    }
                    let d = bays(at[b]) - bays(at[a]);
                    let k = offsets.iter().position(|&x| x == d).unwrap();
                    for (col, &n) in ls.iter().enumerate() {
                        let j = l - n;
                        m[(a * nl + row, b * nl + col)] += bay[col][k][(j + orders) as usize]
                            * C::from_polar(1.0, 2.0 * PI * j as f64 * (x0 - at[a]) / p.d);
                    }
                    m[(a * nl + row, b * nl + row)] += wheel_rec[row][(a, b)];
                }
                for (col, &n) in ls.iter().enumerate() {
                    m[(a * nl + row, a * nl + col)] += contact[a][(l - n + orders) as usize];
                }
                if l == 0 {
                    rhs[a * nl + row] =
                        C::from_polar(amp, 2.0 * PI * (x0 - at[a]) / lambda + phase);
                }
            }
        }
        let sol = m.lu().solve(&rhs).unwrap();
        (0..nw)
            .map(|a| (0..nl).map(|c| sol[a * nl + c]).collect())
            .collect()
    };
    (cases.iter().map(solve).collect(), ref_err)
}

/// The bay harmonics c_m, |m| ≤ `orders`, of the linearised contact compliance 1/k_H(F(t)) =
/// 1/(1.5 C_H^{2/3} F^{1/3}) along the smooth run's force `force` (periodic over a bay: `per_bay`
/// steps), averaged over the whole bays from step `from`: the sleeper passing modulates k_H
/// (±1 % of P moves it by ±0.3 %), which a constant k_H leaves out.
fn contact_compliance(
    force: &[f64],
    per_bay: usize,
    from: usize,
    orders: i64,
    c_h: f64,
) -> Vec<num_complex::Complex64> {
    let bays = (force.len() - from) / per_bay;
    let n = bays * per_bay;
    (-orders..=orders)
        .map(|m| {
            (from..from + n)
                .map(|k| {
                    let comp = 1.0 / (1.5 * c_h.powf(2.0 / 3.0) * force[k].powf(1.0 / 3.0));
                    num_complex::Complex64::from_polar(
                        comp,
                        -2.0 * PI * m as f64 * k as f64 / per_bay as f64,
                    )
                })
                .sum::<num_complex::Complex64>()
                / n as f64
        })
        .collect()
}

/// Least-squares components of `x` at the lines `freqs` (negative ones fitted at |f|, their
/// amplitude conjugated: Re F e^{iωt} with ω < 0) over the samples t ≥ `from`.
fn fit_lines(t: &[f64], x: &[f64], freqs: &[f64], from: f64) -> Vec<num_complex::Complex64> {
    use nalgebra::{DMatrix, DVector};
    let rows: Vec<usize> = (0..t.len()).filter(|&n| t[n] >= from).collect();
    let mut basis = DMatrix::<f64>::zeros(rows.len(), 2 * freqs.len());
    for (r, &n) in rows.iter().enumerate() {
        for (c, f) in freqs.iter().enumerate() {
            let w = 2.0 * PI * f.abs() * t[n];
            basis[(r, 2 * c)] = w.cos();
            basis[(r, 2 * c + 1)] = -w.sin();
        }
    }
    let b = DVector::from_iterator(rows.len(), rows.iter().map(|&n| x[n]));
    let sol = basis.svd(true, true).solve(&b, 1e-12).unwrap();
    freqs
        .iter()
        .enumerate()
        .map(|(c, f)| {
            let a = num_complex::Complex64::new(sol[2 * c], sol[2 * c + 1]);
            if *f < 0.0 {
                a.conj()
            } else {
                a
            }
        })
        .collect()
}

/// Issue 15 (e) with a vehicle: two coaches joined by a vertical coupling (2 MN/m, 20 kN s/m),
/// eight wheels on the rail, at 40 m/s over a 1 µm roughness 8 m long (5 Hz: the bodies and
/// bogies move, and the coupling between the bodies acts). The linear limit: each wheel's
/// roughness-driven force against [`hill_wheels`] with the train's receptance matrix at the
/// wheels, W(f) = Eᵀ(K + iωC − ω²M)⁻¹E, from the independently assembled car matrices
/// ([`ind::fe_car`]: Hessians of the spring energies) and the coupling's energy written out
/// here, the rail's cross receptances between all eight wheels, and each wheel's contact
/// compliance modulated by its smooth-rail force ([`contact_compliance`]). The secondary
/// dampers are raised to 73 kN s/m (body bounce ζ ≈ 0.5) so that the start from rest has died
/// out (fit over 1.5–2.5 s; from 1 s the carrier of one wheel was still 3.5e-3 off, from
/// 1.5 s 3.7e-5). Per wheel, every line within 1e-3 of the wheel's largest (measured
/// 2026-12-22: 1.5e-4 … 4.5e-4; with a constant k_H 3.6e-3 … 4.6e-3); the coupling and the
/// rail's cross terms must each move the solution by more (leaving the coupling out of the
/// reference moves the wheels' forces by 1.4e-2 … 9.8e-2, the rail's cross terms 0.14 … 1.7).
#[test]
fn coupled_cars_small_roughness_give_the_frequency_domain_force() {
    use nalgebra::DMatrix;
    use num_complex::Complex64 as C;
    let p = Params::default();
    let (v, x0, lambda, amp, phase) = (40.0, 0.1, 8.0, 1e-6, 0.3);
    let (dur, fit_from) = (2.5, 1.5);
    let car = trackvib::vehicle::Vehicle {
        bogie_half: 8.7,
        axle_half: 1.2,
        c2: 7.3e4,
        cars: 2,
        car_length: Some(25.2),
        coupler_k: 2e6,
        coupler_c: 2e4,
        ..trackvib::vehicle::Vehicle::coach()
    };
    let s = Setup {
        speed: v,
        x0,
        duration: dur,
        band: 2000.0,
        memory: DEFAULT_MEMORY,
        settle: Some(fit_from),
        wheel: Wheel::default(),
        roughness: Roughness::Harmonic {
            wavelength: lambda,
            amplitude: amp,
            phase,
        },
        defects: vec![],
        axles: vec![],
        impacts: vec![],
        vehicle: Some(car.clone()),
    };
    let started = std::time::Instant::now();
    let rough = interaction(&p, &s).unwrap();
    let smooth = interaction(
        &p,
        &Setup {
            roughness: Roughness::Smooth,
            ..s.clone()
        },
    )
    .unwrap();
    println!("two GF runs: {:.1} s", started.elapsed().as_secs_f64());
    let at: Vec<f64> = std::iter::once(0.0)
        .chain(rough.axles.iter().map(|a| a.behind))
        .collect();
    for (x, want) in at
        .iter()
        .zip([0.0, 2.4, 17.4, 19.8, 25.2, 27.6, 42.6, 45.0])
    {
        assert!((x - want).abs() < 1e-9, "{x} vs {want}");
    }
    // The train's matrices, independently: two cars of ind::fe_car and the coupling's energy
    // ½ (k_c/2) e², e = (z₁ + (L/2) β₁) − (z₂ − (L/2) β₂) (body pitch about its centre).
    let one = ind::fe_car(
        (car.body_mass, car.body_pitch),
        (car.bogie_mass, car.bogie_pitch),
        car.wheelset_mass,
        (car.k1, car.c1),
        (car.k2, car.c2),
        car.bogie_half,
        car.axle_half,
    );
    let train = |with_coupler: bool| {
        let (mut m, mut c, mut k) = (
            DMatrix::<f64>::zeros(20, 20),
            DMatrix::<f64>::zeros(20, 20),
            DMatrix::<f64>::zeros(20, 20),
        );
        for o in [0, 10] {
            for i in 0..10 {
                m[(o + i, o + i)] = one.m[i];
                for j in 0..10 {
                    c[(o + i, o + j)] = one.c[i][j];
                    k[(o + i, o + j)] = one.k[i][j];
                }
            }
        }
        if with_coupler {
            let half_l = 0.5 * 25.2;
            let mut e = [0.0; 20];
            (e[0], e[1], e[10], e[11]) = (1.0, half_l, -1.0, half_l);
            for i in 0..20 {
                for j in 0..20 {
                    k[(i, j)] += 0.5 * car.coupler_k * e[i] * e[j];
                    c[(i, j)] += 0.5 * car.coupler_c * e[i] * e[j];
                }
            }
        }
        (m, c, k)
    };
    let wheel_dofs = [6, 7, 8, 9, 16, 17, 18, 19];
    let receptance = |with_coupler: bool| {
        let (m, c, k) = train(with_coupler);
        move |f: f64| -> DMatrix<C> {
            let om = 2.0 * PI * f;
            let d = DMatrix::from_fn(20, 20, |i, j| {
                C::new(k[(i, j)] - om * om * m[(i, j)], om * c[(i, j)])
            });
            let inv = d.try_inverse().unwrap();
            DMatrix::from_fn(8, 8, |a, b| inv[(wheel_dofs[a], wheel_dofs[b])])
        }
    };
    let load = rough.force[0];
    assert!((load - car.wheel_load()).abs() < 1e-6 * load);
    let ls: Vec<i64> = (-4..=4).collect();
    let orders = 8;
    // The contact compliance: constant (1/k_H at P), and modulated by each wheel's force on
    // the smooth rail (from the smooth run, settled: the parametric excitation's force).
    let kh = 1.5 * s.wheel.c_h.powf(2.0 / 3.0) * load.powf(1.0 / 3.0);
    let constant: Vec<Vec<C>> = (0..8)
        .map(|_| {
            (-orders..=orders)
                .map(|m| C::new(if m == 0 { 1.0 / kh } else { 0.0 }, 0.0))
                .collect()
        })
        .collect();
    let per_bay = (p.d / (v * rough.dt)).round() as usize;
    let from = rough.t.iter().position(|&t| t >= fit_from).unwrap();
    let smooth_forces: Vec<&Vec<f64>> = std::iter::once(&smooth.force)
        .chain(smooth.axles.iter().map(|a| &a.force))
        .collect();
    let modulated: Vec<Vec<C>> = smooth_forces
        .iter()
        .map(|f| contact_compliance(f, per_bay, from, orders, s.wheel.c_h))
        .collect();
    println!(
        "contact compliance modulation, first wheel: |c₁|/c₀ = {:.2e}",
        modulated[0][orders as usize + 1].norm() / modulated[0][orders as usize].norm()
    );
    let started = std::time::Instant::now();
    let (coupled, uncoupled) = (receptance(true), receptance(false));
    let (hill, ref_err) = hill_wheels(
        &p,
        v,
        x0,
        &at,
        (lambda, amp, phase),
        &ls,
        &[
            (&coupled, true, &modulated),
            (&coupled, false, &modulated),
            (&uncoupled, true, &modulated),
            (&coupled, true, &constant),
        ],
    );
    println!(
        "Hill, 8 wheels × {} lines: {:.1} s, reference error {ref_err:.1e}",
        ls.len(),
        started.elapsed().as_secs_f64()
    );
    let freqs: Vec<f64> = ls
        .iter()
        .map(|&l| v / lambda + l as f64 * v / p.d)
        .collect();
    let forces: Vec<(&Vec<f64>, &Vec<f64>)> = std::iter::once((&rough.force, &smooth.force))
        .chain(
            rough
                .axles
                .iter()
                .zip(&smooth.axles)
                .map(|(r, s)| (&r.force, &s.force)),
        )
        .collect();
    println!(
        "two coupled coaches at {v} m/s, λ = {lambda:.2} m ({:.0} Hz):",
        v / lambda
    );
    for (a, (fr, fs)) in forces.iter().enumerate() {
        let x: Vec<f64> = fr.iter().zip(fs.iter()).map(|(r, s)| r - s).collect();
        let fit = fit_lines(&rough.t, &x, &freqs, fit_from);
        let hill0 = &hill[0][a];
        let big = hill0.iter().fold(0.0f64, |m, h| m.max(h.norm()));
        let gap = |y: &[C]| {
            y.iter()
                .zip(hill0)
                .fold(0.0f64, |m, (u, h)| m.max((u - h).norm()))
                / big
        };
        let (diff, rail, coupler) = (gap(&fit), gap(&hill[1][a]), gap(&hill[2][a]));
        let fixed = gap(&hill[3][a]);
        println!(
            "    constant k_H: GF − Hill {:.1e}, the modulation {fixed:.1e}",
            {
                let h3 = &hill[3][a];
                fit.iter()
                    .zip(h3)
                    .fold(0.0f64, |m, (u, h)| m.max((u - h).norm()))
                    / big
            }
        );
        println!(
            "  wheel {}: carrier {:.3} N (time stepping {:.3} N); GF − Hill {diff:.1e} of the largest line; the rail's cross terms move it by {rail:.1e}, the coupling by {coupler:.1e}",
            a + 1,
            hill0[4].norm(),
            fit[4].norm()
        );
        assert!(diff < 1e-3 + ref_err, "wheel {}: {diff}", a + 1);
        assert!(
            rail > 1e-2 && coupler > 5e-3,
            "wheel {}: {rail}, {coupler}",
            a + 1
        );
    }
}

/// Issue 15 (d): two wheels 200 m apart do not feel each other (the pair kernel at 200 m is
/// below the cut and left out): each rolls as a lone wheel from its own start.
#[test]
fn wheels_far_apart_roll_as_lone_wheels() {
    let p = Params::default();
    let mut s = fe_case(
        Roughness::Harmonic {
            wavelength: 0.13,
            amplitude: 20e-6,
            phase: 0.3,
        },
        vec![],
    );
    s.axles = vec![200.0];
    let two = interaction(&p, &s).unwrap();
    let mut one = s.clone();
    one.axles.clear();
    let first = interaction(&p, &one).unwrap();
    one.x0 -= two.axles[0].behind;
    let second = interaction(&p, &one).unwrap();
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    };
    let (d1, d2) = (
        diff(&two.force, &first.force),
        diff(&two.axles[0].force, &second.force),
    );
    println!(
        "200 m apart: {} pair kernels (cut below {:.1e}); first wheel vs lone {d1:.1e} N, second {d2:.1e} N; rounding {:.1e} m",
        two.pair_kernels, two.pair_cut, two.axle_rounding
    );
    assert_eq!(two.pair_kernels, 0);
    assert!(two.pair_cut < 1e-4 && two.axle_rounding <= 0.5 * s.speed * two.dt);
    assert!(
        d1 <= 1e-9 * s.wheel.load && d2 <= 1e-9 * s.wheel.load,
        "{d1}, {d2}"
    );
}

/// Impacts (issue 15 (c)): a new 30 mm wheel flat (0.98 mm deep on a 0.46 m wheel) at 20 m/s,
/// where the wheel keeps contact, and at 40 m/s, where it leaves the rail after the flat and
/// lands, against the element-based direct FE ([`compare_with_fe`]) with the flat's geometry
/// written out independently, 3 kHz band, both low-passed at 2.7 kHz, on h = d/24 … d/192
/// (stored). The FE must converge at second order on the finest three (error ratio 3–4.5 per
/// halving; on d/24 … d/96 it was still 1.5 at 20 m/s, before its asymptotic range); the
/// force must lie within the FE's own error plus the reported bound, and within 2.5 % of the
/// dynamic force (measured 1.8e-2 at 20 m/s and 6.4e-3 at 40 m/s, the FE's error 1e-3: the
/// Green's matrix's own error here, which its bound, 2.8e-2 and 4.5e-2, covers); contact lost
/// at 40 m/s in both, at 20 m/s in neither.
#[test]
fn wheel_flat_matches_direct_time_stepping() {
    let p = Params::default();
    println!("new 30 mm wheel flat: Green's matrix vs direct FE (3 kHz band):");
    for (v, loses) in [(20.0, false), (40.0, true)] {
        let mut s = fe_case(Roughness::Smooth, vec![]);
        s.speed = v;
        s.band = 3000.0;
        // The flat meets the rail at t = 0.2 s.
        s.impacts = vec![trackvib::impacts::Impact::Flat {
            wheel: 1,
            length: 0.03,
            shape: trackvib::impacts::FlatShape::New,
            first: 0.2 * v,
        }];
        let gf = interaction(&p, &s).unwrap();
        let c = compare_with_fe(&format!("flat-{v}"), &p, &s, &gf);
        let band = gf.band_error * s.wheel.load / c.amp;
        println!(
            "  {v} m/s: dynamic {:.0} N, F {:.0}..{:.0} N; GF − FE {:.2e} (FE error {:.2e}, mesh ratio {:.2}, GF bound {band:.2e}); contact lost GF {:.3} ms, FE {:.3} ms",
            c.amp, gf.min_force, gf.max_force, c.diff, c.fe_err, c.order, c.lost.0 * 1e3, c.lost.1 * 1e3
        );
        assert!(
            (3.0..4.5).contains(&c.order),
            "FE not at second order: ratio {}",
            c.order
        );
        assert!(
            c.diff <= c.fe_err + band && c.diff < 2.5e-2,
            "{} vs {} + {band}",
            c.diff,
            c.fe_err
        );
        assert_eq!(c.lost.0 > 0.0, loses);
        assert_eq!(c.lost.1 > 0.0, loses);
    }
}

/// A vehicle (issue 15 (b)): the passenger coach (body, two bogie frames, four wheelsets on
/// primary and secondary suspensions; one rail) on the Green's matrix with pair kernels,
/// against the node-aligned FE reference with the car's matrices assembled independently (as
/// Hessians of its spring energy) and integrated by Newmark with the four contacts solved
/// together, each on a node at every step. The coach's wheelbase and bogie spacing rounded to
/// whole bays here (2.4 m, 17.4 m: the Green's matrix rolls each wheel at whole steps behind the
/// first, the reference at whole elements of every mesh). A 60 µm, 0.2 m roughness at 80 m/s
/// from a sleeper: per wheel within its reported bound plus the reference's error, and within
/// issue 14's 2e-3 of its dynamic force plus the reference's error. Measured (December 2026):
/// 5.9e-4 … 6.0e-4, within the bound 7.8e-4 (see docs/validation.md). The leading wheel had been 2.5e-3 off while the
/// reference's track had a fixed 20 bays beyond it: the car's wheel spread lengthened the track
/// and with it the absorbing zone (0.2 of the length), which the leading wheel entered in the
/// last 20 ms. The static wheel load follows from gravity on the car.
#[test]
fn coach_against_the_node_aligned_fe_reference() {
    let p = Params::default();
    let car = trackvib::vehicle::Vehicle {
        bogie_half: 8.7,
        axle_half: 1.2,
        ..trackvib::vehicle::Vehicle::coach()
    };
    let mut s = Setup {
        x0: 0.0,
        ..fe_case(harmonic(0.2, 60e-6), vec![])
    };
    s.vehicle = Some(car.clone());
    let gf = interaction(&p, &s).unwrap();
    let fe_vehicle = ind::fe_car(
        (car.body_mass, car.body_pitch),
        (car.bogie_mass, car.bogie_pitch),
        car.wheelset_mass,
        (car.k1, car.c1),
        (car.k2, car.c2),
        car.bogie_half,
        car.axle_half,
    );
    let load = 9.81 * (car.body_mass / 8.0 + car.bogie_mass / 4.0 + car.wheelset_mass / 2.0);
    let behind = [2.4, 17.4, 19.8];
    for (a, b) in gf.axles.iter().zip(behind) {
        assert!(
            (a.behind - b).abs() < 1e-9,
            "the GF rounds an axle: {}",
            a.behind
        );
    }
    let mut fe_setup = s.clone();
    fe_setup.vehicle = None;
    fe_setup.wheel.mass = car.wheelset_mass / 2.0;
    fe_setup.wheel.load = load;
    fe_setup.axles = behind.to_vec();
    let refs = NodeReference::with_car("coach", &p, &fe_setup, Some(&fe_vehicle));
    println!("coach (4 wheels, body and bogies), node-aligned FE reference, 80 m/s, default band; static wheel load {load:.0} N");
    assert!((gf.force[0] - load).abs() < 1e-9 * load);
    let forces = std::iter::once(&gf.force).chain(gf.axles.iter().map(|a| &a.force));
    let bound = gf.band_error * load;
    let diffs: Vec<(f64, f64, f64, f64)> = refs
        .iter()
        .zip(forces)
        .enumerate()
        .map(|(a, (r, force))| {
            let diff = r.diff(&r.at_force(force, gf.dt));
            println!(
                "  wheel {}: dynamic force {:.0} N, FE ratio {:.2}, FE finest mesh {:.1e}; GF − FE {diff:.2e}, reported bound {:.2e}",
                a + 1, r.amp, r.order, r.fe_err, bound / r.amp
            );
            (r.order, diff, r.fe_err, bound / r.amp)
        })
        .collect();
    for (a, &(order, diff, fe_err, bound)) in diffs.iter().enumerate() {
        assert!(
            (3.0..4.5).contains(&order),
            "wheel {}: FE ratio {order}",
            a + 1
        );
        assert!(
            diff <= bound + fe_err && diff < 2e-3 + fe_err,
            "wheel {}: {diff}",
            a + 1
        );
    }
}

/// Literature (issue 15): the P2 force of a dipped joint
/// against Jenkins' closed form (British Rail, 1974),
///   P2 = P0 + 2α V √(M_u/(M_u + M_t)) [1 − C_t π / (4 √(K_t (M_u + M_t)))] √(K_t M_u),
/// with the track's equivalent stiffness, mass and damping from its exact point receptance at
/// the joint (mid-span): K_t = Re 1/H(0), and at the first resonance ω_t of |H|
/// M_t = K_t/ω_t², C_t = Im 1/H(ω_t)/ω_t (a fit at the P2 frequency itself gave a negative
/// mass: the track's dynamic stiffness there is above the static one).
/// The simulated P1 and P2 are the interaction's own (`Interaction::peaks`: over the dip and
/// 20 ms after it, P2 of the force low-passed at 200 Hz, which removes the short P1 peak;
/// the definition is checked on an analytic signal in its unit test). Jenkins' track is one
/// mass, the model's the periodic Timoshenko track, so their values agree only in order (the
/// dynamic parts within a factor 2; measured +32 … +58 %); their scaling with speed is
/// Jenkins' to 5 % (the dynamic P2 ∝ V at a given angle).
#[test]
fn dipped_joint_p2_is_of_jenkins_order_and_scales_with_speed_as_his_formula() {
    let p = Params::default();
    let wheel = Wheel::default();
    let x_joint = 17.0 * p.d + 0.5 * p.d;
    let dyn_stiffness = |f: f64| {
        let q = trackvib::periodic::Frequency::new(&p, f).unwrap();
        1.0 / q.driving_point(0.5 * p.d).unwrap()
    };
    // The single-degree-of-freedom track that has the receptance's static value and its first
    // resonance (the first maximum of |H| above 10 Hz): K_t, M_t = K_t/ω_t², C_t from the
    // imaginary part of the dynamic stiffness there.
    let k_t = dyn_stiffness(0.0).re;
    let mag = |f: f64| 1.0 / dyn_stiffness(f).norm();
    let mut f_t = 10.0;
    while !(mag(f_t) > mag(f_t - 1.0) && mag(f_t) >= mag(f_t + 1.0)) && f_t < 2000.0 {
        f_t += 1.0;
    }
    let w_t = 2.0 * PI * f_t;
    let m_t = k_t / (w_t * w_t);
    let c_t = dyn_stiffness(f_t).im / w_t;
    let w2 = (k_t / (wheel.mass + m_t)).sqrt();
    let f2 = w2 / (2.0 * PI);
    println!(
        "dipped joint (mid-span) P2 vs Jenkins: track K_t = {:.1} MN/m, M_t = {m_t:.0} kg (resonance {f_t} Hz), C_t = {:.1} kN s/m, f_P2 = {f2:.0} Hz",
        k_t / 1e6,
        c_t / 1e3
    );
    let mu = wheel.mass;
    let mut dynamic = Vec::new();
    for (two_alpha, v) in [(0.01, 20.0), (0.01, 40.0), (0.02, 30.0)] {
        let jenkins = wheel.load
            + two_alpha
                * v
                * (mu / (mu + m_t)).sqrt()
                * (1.0 - c_t * PI / (4.0 * (k_t * (mu + m_t)).sqrt()))
                * (k_t * mu).sqrt();
        let s = Setup {
            speed: v,
            x0: 0.0,
            duration: x_joint / v + 3.0 / f2,
            band: 2000.0,
            memory: 0.15,
            settle: None,
            wheel: wheel.clone(),
            roughness: Roughness::Smooth,
            defects: vec![],
            axles: vec![],
            impacts: vec![trackvib::impacts::Impact::Joint {
                at: x_joint,
                angle_in: 0.5 * two_alpha,
                angle_out: 0.5 * two_alpha,
                length: 0.5,
            }],
            vehicle: None,
        };
        let r = interaction(&p, &s).unwrap();
        // The library's P1 and P2 of the joint (P2: the force low-passed at 200 Hz).
        let pk = &r.peaks[0];
        assert_eq!((r.peaks.len(), pk.kind), (1, "joint"));
        let (p1, p2) = (pk.p1, pk.p2);
        println!(
            "  2α = {two_alpha} rad, V = {v} m/s: P1 {:.0} kN, P2 {:.0} kN; Jenkins P2 {:.0} kN ({:+.0} %)",
            p1 / 1e3,
            p2 / 1e3,
            jenkins / 1e3,
            100.0 * (p2 - jenkins) / (jenkins - wheel.load)
        );
        assert!(p1 >= p2 && p2 > wheel.load);
        assert!(
            ((p2 - jenkins) / (jenkins - wheel.load)).abs() < 1.0,
            "{p2} vs {jenkins}"
        );
        dynamic.push(p2 - wheel.load);
    }
    // Jenkins' dynamic P2 is proportional to 2α·V: at one angle, twice the speed gives twice
    // the dynamic force. The periodic track's does so within 5 % (measured 1.97; the third
    // case, twice the angle, is nonlinear in the contact and left out).
    let doubling = dynamic[1] / dynamic[0];
    println!("  dynamic P2 at 40 m/s over 20 m/s (2α = 0.01 rad): {doubling:.3} (Jenkins: 2)");
    assert!((doubling / 2.0 - 1.0).abs() < 0.05, "{doubling}");
}

/// Literature (issue 15, a trend, not a value): a new 50 mm wheel flat's largest contact force
/// against speed, with the time the wheel flies after the flat; published simulations and
/// measurements show the force rising with speed to a first maximum at low speed, and
/// contact lost above some speed. Checked: the force at 10 m/s above the crawl's (3 m/s),
/// contact kept at the crawl and lost at 30 m/s (the force's values are checked against the
/// direct FE in `wheel_flat_matches_direct_time_stepping`). The error figure is printed with
/// each: where it exceeds 0.3 of the static load the band (2 kHz) does not resolve the landing
/// impact.
#[test]
fn wheel_flat_force_rises_from_a_crawl_and_contact_is_lost_at_speed() {
    let p = Params::default();
    println!("new 50 mm flat (0.68 mm deep), 2 kHz band: largest force, time without contact");
    let mut rows = Vec::new();
    for v in [3.0, 5.0, 8.0, 10.0, 15.0, 20.0, 30.0] {
        let s = Setup {
            speed: v,
            x0: 0.0,
            duration: 0.3,
            band: 2000.0,
            memory: 0.1,
            settle: None,
            wheel: Wheel::default(),
            roughness: Roughness::Smooth,
            defects: vec![],
            axles: vec![],
            impacts: vec![trackvib::impacts::Impact::Flat {
                wheel: 1,
                length: 0.05,
                shape: trackvib::impacts::FlatShape::New,
                first: 0.2 * v,
            }],
            vehicle: None,
        };
        let r = interaction(&p, &s).unwrap();
        println!(
            "  {v:4} m/s ({:3.0} km/h): max {:.0} kN, no contact {:.2} ms, error figure {:.2} P",
            3.6 * v,
            r.max_force / 1e3,
            1e3 * r.loss_time_window,
            r.band_error
        );
        rows.push((v, r.max_force, r.loss_time_window));
    }
    // Rises from the crawl, contact kept at the slowest speeds and lost at the fastest.
    assert!(rows[3].1 > rows[0].1 && rows[0].2 == 0.0 && rows[6].2 > 0.0);
}

/// The forces a sleeper passes on near an impact (issue 15, outputs): the support history of
/// the interaction's contact force at the sleeper nearest the P1 of a new 30 mm flat at
/// 20 m/s (3 kHz band, first under the contact after 2.5 m), against the pad force at that
/// sleeper in the direct FE (h = d/24 … d/192, its own steps [`fe_step`]/4 … /32, stored;
/// the finest three extrapolated with the observed ratio), after the switch-on. Both are
/// low-passed at 0.9 × the band (what the run resolves: the flat's edge has content far above
/// it) on the FE's grid. The dynamic pad force (its largest departure from the force before
/// the wheel came near) must agree within the FE's own error plus the GF's reported figures
/// (interaction and support history), and within 2 % of it.
#[test]
fn sleeper_loads_near_a_flat_match_direct_time_stepping() {
    let p = Params::default();
    let mut s = fe_case(Roughness::Smooth, vec![]);
    s.speed = 20.0;
    s.band = 3000.0;
    s.impacts = vec![trackvib::impacts::Impact::Flat {
        wheel: 1,
        length: 0.03,
        shape: trackvib::impacts::FlatShape::New,
        first: 2.5,
    }];
    let gf = interaction(&p, &s).unwrap();
    let sl = trackvib::sleeper_loads::sleeper_loads(&p, &s, &gf)
        .unwrap()
        .expect("a sleeper near the flat");
    let lead = 20usize;
    let probe = lead as i64 + sl.sleeper;
    let w = &s.wheel;
    let rough = |dist: f64| new_flat(w.radius, 0.03, 2.5, dist);
    let (dt, fc) = (fe_step(&p, &s), 0.9 * s.band);
    // The FE pad force of each mesh low-passed on the grid k·dt of the whole run (kept as
    // `fe-sleeper-flat`).
    let inputs = format!("{p:?}; {s:?}; sleeper {probe}");
    let fe_all: Vec<Vec<f64>> = stored("fe-sleeper-flat", &inputs, || {
        let run = |ne: usize, sub: usize| -> Vec<f64> {
            let pad: Vec<f64> = fe_lone_wheel(&p, &s, &rough, ne, sub, Some(probe as usize))
                .into_iter()
                .map(|(_, _, pad)| pad)
                .collect();
            let n = (s.duration / dt).floor() as usize;
            (0..=n)
                .map(|k| lowpass_at(&pad, dt / sub as f64, fc, k as f64 * dt))
                .collect()
        };
        vec![run(24, 4), run(48, 8), run(96, 16), run(192, 32)]
    });
    // The GF sleeper history (its own steps from sl.t[0]).
    let (pad, t_first) = (&sl.rows[6], sl.t[0]);
    let dt_sl = sl.t[1] - sl.t[0];
    let from = ((t_first + 0.05) / dt).ceil() as usize;
    let to = ((*sl.t.last().unwrap() - 0.01) / dt).floor() as usize;
    let low = |x: &[f64], step: f64, t0: f64, k: usize| lowpass_at(x, step, fc, k as f64 * dt - t0);
    let gf_pad: Vec<f64> = (from..=to).map(|k| low(pad, dt_sl, t_first, k)).collect();
    let fe: Vec<Vec<f64>> = fe_all.iter().map(|r| r[from..=to].to_vec()).collect();
    let base = gf_pad[0];
    let dynamic = gf_pad.iter().map(|x| (x - base).abs()).fold(0.0, f64::max);
    let gap = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / dynamic
    };
    // Richardson on the finest three meshes with the observed ratio (the FE converges slowly
    // under a flat).
    let ratio = gap(&fe[1], &fe[2]) / gap(&fe[2], &fe[3]);
    let rich: Vec<f64> = fe[2]
        .iter()
        .zip(&fe[3])
        .map(|(b, c)| c + (c - b) / (ratio - 1.0))
        .collect();
    let (diff, fe_err) = (gap(&gf_pad, &rich), gap(&fe[3], &rich));
    let figures = sl.band_error + gf.band_error * w.load / dynamic;
    println!(
        "sleeper {} at {:.2} m under a 30 mm flat at 20 m/s: dynamic pad force {:.0} N (from {:.0} N); GF − FE {diff:.2e} (FE error ratio {ratio:.2}, finest mesh {fe_err:.2e}; GF figures {figures:.2e})",
        sl.sleeper, sl.x, dynamic, base
    );
    // At least second order on the finest three meshes (measured 7.7: the pad force converges
    // faster than the contact force), within 2 % of the dynamic pad force (measured 1.3e-2, the
    // FE's own error 9e-5: the Green's matrix's, which its figures cover).
    assert!(ratio > 3.0, "the FE does not converge: ratio {ratio}");
    assert!(diff <= fe_err + figures && diff < 2e-2, "{diff:e}");
}

/// Zero-phase windowed-sinc low-pass (Blackman window, ±10 ms: flat to ~1.7 kHz and ≈ 0 above
/// ~2.1 kHz for fc = 1.9 kHz) of samples x (step dt) evaluated at time t — between samples too,
/// so it also resamples a band-limited signal exactly (a cubic between samples 3.6 per period
/// of 1.9 kHz apart was 10 % off there); the ends held constant.
fn lowpass_at(x: &[f64], dt: f64, fc: f64, t: f64) -> f64 {
    let half = 0.01;
    let last = x.len() as i64 - 1;
    let (k0, k1) = (
        ((t - half) / dt).ceil() as i64,
        ((t + half) / dt).floor() as i64,
    );
    let (mut sum, mut norm) = (0.0, 0.0);
    for k in k0..=k1 {
        let u = t - k as f64 * dt;
        let sinc = if u.abs() < 1e-15 {
            1.0
        } else {
            (2.0 * PI * fc * u).sin() / (2.0 * PI * fc * u)
        };
        let a = PI * u / half;
        let h = sinc * (0.42 + 0.5 * a.cos() + 0.08 * (2.0 * a).cos());
        sum += h * x[k.clamp(0, last) as usize];
        norm += h;
    }
    sum / norm
}

/// The node-aligned FE reference of [`contact_force_against_a_node_aligned_fe_reference`] for
/// `s` (x0 at a node) on the grid of its Green's-matrix run `gf` (low-passed at 1.9 kHz,
/// Richardson over h = d/120, d/240, d/480), with the error ratio per halving and the finest
/// mesh's distance from the extrapolation; distances relative to gf's dynamic force after the settle time (0.15 s unless the setup says).
/// Computed once and kept in tests/reference/node-NAME.json (see tests/common/stored.rs).
#[derive(serde::Serialize, serde::Deserialize)]
struct NodeReference {
    dt: f64,
    force: Vec<f64>,
    s0: usize,
    end: usize,
    amp: f64,
    order: f64,
    fe_err: f64,
}

impl NodeReference {
    /// On the grid t_k = k·dt, dt = d/(60 V) (one sample per 1 cm at 80 m/s), over the
    /// setup's duration.
    fn new(name: &str, p: &Params, s: &Setup) -> Self {
        Self::wheels(name, p, s).remove(0)
    }

    /// One reference per wheel of `s` (the first and `s.axles`, each on a node at every step:
    /// their distances must be whole elements of every mesh), from the same FE runs.
    fn wheels(name: &str, p: &Params, s: &Setup) -> Vec<Self> {
        Self::with_car(name, p, s, None)
    }

    /// As [`Self::wheels`] with a car above four wheels (`s.wheel` then gives each wheel's
    /// unsprung mass and static load, `s.axles` their places), kept as `node-NAME`.
    fn with_car(name: &str, p: &Params, s: &Setup, car: Option<&ind::FeCar>) -> Vec<Self> {
        let inputs = format!("{p:?}; {s:?}; {:?}", car.map(|c| (c.m, c.c, c.k)));
        stored(&format!("node-{name}"), &inputs, || {
            Self::computed(p, s, car)
        })
    }

    /// [`Self::with_car`] computed: the three FE runs and their extrapolation.
    fn computed(p: &Params, s: &Setup, car: Option<&ind::FeCar>) -> Vec<Self> {
        let dt = p.d / (60.0 * s.speed);
        let n = (s.duration / dt).round() as usize + 1;
        let rail = harmonic_profile(s);
        let behind: Vec<f64> = std::iter::once(0.0)
            .chain(s.axles.iter().copied())
            .collect();
        // The FE track reaches g bays behind the last wheel's start and beyond the first
        // wheel's end, its absorbing zones (0.2 of its length at each end) at least 4 bays
        // from every wheel throughout: g ≥ 0.2 (2g + span) + 4 (a coach's wheels rode into
        // the zone ahead with a fixed 20 bays: 2.4e-3 off its leading wheel in the last 20 ms).
        let spread = (behind.iter().cloned().fold(0.0, f64::max) / p.d).ceil() as usize;
        let span = spread + (s.speed * s.duration / p.d).ceil() as usize;
        let g = 20.max((span + 20).div_ceil(3));
        // A track defect keeps its sleeper (counted from the first wheel's start).
        let lead = g + spread;
        let nb = lead + span - spread + g;
        assert!(g as f64 >= 0.2 * nb as f64 + 4.0);
        let defect = s
            .defects
            .first()
            .map(|d| (lead + d.sleeper as usize, d.params(p).unwrap()));
        // runs[mesh][wheel]: the FE force low-passed at the reference's times.
        let runs: Vec<Vec<Vec<f64>>> = [2usize, 4, 8]
            .iter()
            .map(|&sub| {
                let h = s.speed * dt / sub as f64;
                let ne = (p.d / h).round() as usize;
                assert!((ne as f64 * h / p.d - 1.0).abs() < 1e-9);
                assert!(behind
                    .iter()
                    .all(|b| ((b / h).round() * h - b).abs() < 1e-9 * p.d));
                let w = &s.wheel;
                let r = ind::fe_wheels(
                    p,
                    s.speed,
                    (w.mass, w.load, w.c_h),
                    &rail,
                    &behind,
                    nb,
                    ne,
                    dt / sub as f64,
                    lead as f64 * p.d + s.x0,
                    s.duration,
                    1,
                    defect.as_ref().map(|(b, q)| (*b, q)),
                    car,
                    None,
                );
                (0..behind.len())
                    .map(|a| {
                        let f: Vec<f64> = r.iter().map(|x| x.1[a].1).collect();
                        (0..n)
                            .map(|k| lowpass_at(&f, dt / sub as f64, 1900.0, k as f64 * dt))
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let s0 = (s.settle.unwrap_or(0.15) / dt).ceil() as usize;
        let end = n - (0.01 / dt).ceil() as usize;
        (0..behind.len())
            .map(|a| {
                let [r0, r1, r2] = [&runs[0][a], &runs[1][a], &runs[2][a]];
                let amp = r2[s0..end]
                    .iter()
                    .fold(0.0f64, |m, f| m.max((f - s.wheel.load).abs()));
                let gap = |x: &[f64], y: &[f64]| {
                    (s0..end).fold(0.0f64, |m, k| m.max((x[k] - y[k]).abs())) / amp
                };
                NodeReference {
                    dt,
                    force: (0..n).map(|k| r2[k] + (r2[k] - r1[k]) / 3.0).collect(),
                    s0,
                    end,
                    amp,
                    order: gap(r0, r1) / gap(r1, r2),
                    fe_err: gap(r1, r2) / 3.0,
                }
            })
            .collect()
    }

    /// max |x − reference| from the settle time to 10 ms before the end (where the low-pass holds the
    /// last value), relative to the dynamic force.
    fn diff(&self, x: &[f64]) -> f64 {
        (self.s0..self.end).fold(0.0f64, |m, k| m.max((x[k] - self.force[k]).abs())) / self.amp
    }

    /// A GF run low-passed like the reference at the reference's times.
    fn at(&self, g: &trackvib::interaction::Interaction) -> Vec<f64> {
        self.at_force(&g.force, g.dt)
    }

    /// A GF force history (step `dt`; any wheel's) low-passed like the reference at its times.
    fn at_force(&self, force: &[f64], dt: f64) -> Vec<f64> {
        (0..self.force.len())
            .map(|k| lowpass_at(force, dt, 1900.0, k as f64 * self.dt))
            .collect()
    }
}

/// A reference an order finer (issue 14): the FE of [`contact_force_matches_direct_time_stepping`]
/// with the contact on a node at every step (element h = V·Δt, so the wheel moves one element per
/// step and the point load never sits inside an element: no shear cusp to interpolate, no
/// element-passing excitation), on three meshes h = d/120, d/240, d/480 (Δt = GF step/2, /4,
/// /8 of the GF run with one step per sample of the band-limited g), every FE sample low-passed
/// at 1.9 kHz before it is compared, Richardson-extrapolated with order 2. The four cases
/// from a sleeper at 80 m/s: smooth rail, 10 µm at 0.1 m, 60 µm at 0.2 m, 130 µm at 0.1 m (the
/// wheel loses contact). The FE must converge at second order (error ratio 3.5–4.5 per halving);
/// the Green's-matrix force at the default 2 kHz band (low-passed the same way) must lie within
/// its reported bound of the reference (and that bound within 4 × the difference plus the
/// reference's error: a figure that bounds by being huge would pass the first test alone),
/// and, on the smooth rail, come closer as --band rises.
/// Measured (of the dynamic force; FE finest mesh 5.2e-4, 1.2e-3, 3.7e-4, 2.0e-3 from its
/// extrapolation): 6.5e-3, 2.0e-3, 1.7e-3, 2.0e-3 (reported 1.4e-2, 5.0e-3, 2.9e-3, 6.8e-3);
/// before the shear-step split and the finer step (December 2026) 2.4e-2, 1.7e-2, 7.6e-3,
/// 2.3e-2. The smooth rail's 6.5e-3 (29 N of 4.5 kN) is in its sleeper-passing lines
/// above 800 Hz (2–4 N each, 1.5–5 %): it falls with the band, 4.0e-3 at 3 kHz.
#[test]
fn contact_force_against_a_node_aligned_fe_reference() {
    let p = Params::default();
    let cases = [
        Roughness::Smooth,
        harmonic(0.1, 10e-6),
        harmonic(0.2, 60e-6),
        harmonic(0.1, 130e-6),
    ];
    println!("node-aligned FE reference, 80 m/s from a sleeper, default band (GF − FE of the dynamic force):");
    // Issue 14's target: within 2e-3 of the dynamic force at the defaults.
    let limit = 2e-3;
    for (c, rough) in cases.into_iter().enumerate() {
        let s = Setup {
            x0: 0.0,
            ..fe_case(rough, vec![])
        };
        let gf = interaction(&p, &s).unwrap();
        let r = NodeReference::new(&name(&s.roughness), &p, &s);
        let (order, fe_err, amp) = (r.order, r.fe_err, r.amp);
        let diff = r.diff(&r.at(&gf));
        let bound = gf.band_error * s.wheel.load / amp;
        println!(
            "  {:?}: dynamic force {amp:.0} N, FE ratio {order:.2}, FE finest mesh {fe_err:.1e}; GF − FE {diff:.2e}, reported bound {bound:.2e}",
            s.roughness
        );
        assert!(
            (3.5..4.5).contains(&order),
            "FE not at second order: {order}"
        );
        assert!(diff <= bound + fe_err, "{diff} > {bound} + {fe_err}");
        assert!(diff < limit, "{:?}: {diff} ≥ {limit}", s.roughness);
        // The figure bounds the difference without hiding it: at most 4 × the difference plus
        // the reference's error (measured 2.2, 0.7, 1.6, 0.8 times).
        assert!(
            bound <= 4.0 * (diff + fe_err),
            "{:?}: the figure {bound} is far above the error {diff} (+ {fe_err})",
            s.roughness
        );
        if c > 0 {
            continue;
        }
        // Wider bands stay within their bounds (their steps are as fine as the kernel's work
        // allows: at 4 kHz about two per sample instead of three, 2.4e-3).
        for band in [3000.0, 4000.0] {
            let g = interaction(&p, &Setup { band, ..s.clone() }).unwrap();
            let diff = r.diff(&r.at(&g));
            let bound = g.band_error * s.wheel.load / amp;
            println!("    band {band} Hz: GF − FE {diff:.2e}, reported bound {bound:.2e}");
            assert!(
                diff <= bound + fe_err,
                "band {band}: {diff} > {bound} + {fe_err}"
            );
        }
    }
}

/// A track defect against the node-aligned reference: the wheel at 80 m/s from a sleeper
/// rolls over a hanging sleeper (ballast stiffness and damping × 0.01) 15 m ahead, smooth rail
/// and 10 µm at 0.2 m; the reference's track gets the same support parameters at that sleeper.
/// The Green's-matrix force (the defect as per-line running sums of the Woodbury correction)
/// must lie within its reported bound plus the reference's error, and within issue 14's 2e-3
/// of the dynamic force (28 kN instead of 4.5 kN without the defect).
#[test]
fn hanging_sleeper_against_the_node_aligned_fe_reference() {
    let p = Params::default();
    println!("hanging sleeper 15 m ahead, node-aligned FE reference, 80 m/s, default band:");
    for rough in [Roughness::Smooth, harmonic(0.2, 10e-6)] {
        let s = Setup {
            x0: 0.0,
            ..fe_case(
                rough,
                vec![trackvib::request::specs::defect("25:kb*0.01,cb*0.01").unwrap()],
            )
        };
        let gf = interaction(&p, &s).unwrap();
        let r = NodeReference::new(&format!("hanging-{}", name(&s.roughness)), &p, &s);
        let diff = r.diff(&r.at(&gf));
        let bound = gf.band_error * s.wheel.load / r.amp;
        println!(
            "  {:?}: dynamic force {:.0} N, FE ratio {:.2}, FE finest mesh {:.1e}; GF − FE {diff:.2e}, reported bound {bound:.2e}",
            s.roughness, r.amp, r.order, r.fe_err
        );
        assert!(
            (3.5..4.5).contains(&r.order),
            "FE not at second order: {}",
            r.order
        );
        assert!(r.amp > 20e3, "the defect must matter: {}", r.amp);
        assert!(
            diff <= bound + r.fe_err && diff < 2e-3,
            "{diff} vs {bound} + {}",
            r.fe_err
        );
    }
}

/// Several wheels over a track defect: two wheels 2.4 m apart roll over the hanging sleeper of
/// [`hanging_sleeper_against_the_node_aligned_fe_reference`] (both wheels' forces in one
/// sliding sum per line of the defect's correction, each wheel reading it at its own place; the
/// other wheel's force of the same step through it one step late, as for the pair kernels).
/// The reference's track has the same support at that sleeper and both contacts on nodes.
/// Each wheel within its reported bound plus the reference's error and within 2e-3 of its
/// dynamic force plus the reference's error (measured 2026-12-22: 4.2e-4 and 5.4e-4 of 27 and
/// 33 kN on both rails; the trailing wheel's dynamic force is 1.23–1.26 × the leading one's).
/// With the trailing wheel's forces left out of the shared sums it was 6.3e-2 off.
#[test]
fn two_wheels_over_a_hanging_sleeper_against_the_node_aligned_fe_reference() {
    let p = Params::default();
    println!("two wheels 2.4 m apart over a hanging sleeper 15 m ahead, node-aligned FE, 80 m/s:");
    for rough in [Roughness::Smooth, harmonic(0.2, 10e-6)] {
        let s = Setup {
            x0: 0.0,
            axles: vec![2.4],
            ..fe_case(
                rough,
                vec![trackvib::request::specs::defect("25:kb*0.01,cb*0.01").unwrap()],
            )
        };
        let gf = interaction(&p, &s).unwrap();
        assert!((gf.axles[0].behind - 2.4).abs() < 1e-12);
        let refs = NodeReference::wheels(&format!("two-hanging-{}", name(&s.roughness)), &p, &s);
        let bound = gf.band_error * s.wheel.load;
        let mut amps = Vec::new();
        for (a, (r, force)) in refs.iter().zip([&gf.force, &gf.axles[0].force]).enumerate() {
            let diff = r.diff(&r.at_force(force, gf.dt));
            println!(
                "  {:?}, wheel {}: dynamic force {:.0} N, FE ratio {:.2}, FE finest mesh {:.1e}; GF − FE {diff:.2e}, reported bound {:.2e}",
                s.roughness, a + 1, r.amp, r.order, r.fe_err, bound / r.amp
            );
            assert!(
                (3.0..4.5).contains(&r.order),
                "FE not near second order: {}",
                r.order
            );
            assert!(r.amp > 20e3, "the defect must matter: {}", r.amp);
            assert!(
                diff <= bound / r.amp + r.fe_err && diff < 2e-3 + r.fe_err,
                "{diff}"
            );
            amps.push(r.amp);
        }
        println!(
            "  trailing / leading dynamic force: {:.3}",
            amps[1] / amps[0]
        );
    }
}

/// Two wheels 2.4 m apart (four bays: whole steps of the Green's matrix and whole elements of
/// every mesh) against the node-aligned reference (both contacts solved together
/// in the FE, each on a node at every step), 80 m/s from a sleeper, smooth rail and 60 µm at
/// 0.2 m: each wheel's force (the other's through the pair kernels) must lie within its
/// reported bound plus the reference's error, and within issue 14's 2e-3 of its dynamic force
/// plus the reference's own error (up to 1.1e-3 here, the first wheel's on the smooth rail).
#[test]
fn two_wheels_against_the_node_aligned_fe_reference() {
    let p = Params::default();
    println!("two wheels 2.4 m apart, node-aligned FE reference, 80 m/s, default band:");
    for rough in [Roughness::Smooth, harmonic(0.2, 60e-6)] {
        let s = Setup {
            x0: 0.0,
            axles: vec![2.4],
            ..fe_case(rough, vec![])
        };
        let gf = interaction(&p, &s).unwrap();
        assert!(
            (gf.axles[0].behind - 2.4).abs() < 1e-12,
            "the GF rounds the axle: {}",
            gf.axles[0].behind
        );
        let refs = NodeReference::wheels(&format!("two-{}", name(&s.roughness)), &p, &s);
        let bound = gf.band_error * s.wheel.load;
        for (a, (r, force)) in refs.iter().zip([&gf.force, &gf.axles[0].force]).enumerate() {
            let diff = r.diff(&r.at_force(force, gf.dt));
            println!(
                "  {:?}, wheel {}: dynamic force {:.0} N, FE ratio {:.2}, FE finest mesh {:.1e}; GF − FE {diff:.2e}, reported bound {:.2e}",
                s.roughness, a + 1, r.amp, r.order, r.fe_err, bound / r.amp
            );
            // The trailing wheel's FE converges a little slower (ratio 3.3 per halving, the
            // lone wheel's 3.8): near second order, its error estimate the less certain.
            assert!(
                (3.0..4.5).contains(&r.order),
                "FE not near second order: {}",
                r.order
            );
            assert!(
                diff <= bound / r.amp + r.fe_err && diff < 2e-3 + r.fe_err,
                "{diff}"
            );
        }
    }
}

/// The setup's harmonic roughness at `dist` m along the path from x0 (0 for any other kind: the
/// FE cases that use it are harmonic or smooth).
fn harmonic_profile(s: &Setup) -> impl Fn(f64) -> f64 + '_ {
    move |dist| match s.roughness {
        Roughness::Harmonic {
            wavelength,
            amplitude,
            phase,
        } => amplitude * (2.0 * PI * (s.x0 + dist) / wavelength + phase).cos(),
        _ => 0.0,
    }
}

/// A stored reference's name for a smooth or harmonic rail: `smooth`, `60um-0.2m`.
fn name(r: &Roughness) -> String {
    match r {
        Roughness::Harmonic {
            wavelength,
            amplitude,
            ..
        } => format!("{:.0}um-{wavelength}m", amplitude * 1e6),
        _ => "smooth".into(),
    }
}

fn harmonic(wavelength: f64, amplitude: f64) -> Roughness {
    Roughness::Harmonic {
        wavelength,
        amplitude,
        phase: 0.0,
    }
}

/// Issue 14's band study (the only check of bands other than the default, and of contact loss
/// off it): the node-aligned reference for the smooth rail and for 130 µm at 0.1 m (contact
/// lost once per wavelength; both stored, shared with
/// [`contact_force_against_a_node_aligned_fe_reference`]), the GF at bands 1.6–4 kHz. Asserts
/// that the reference converges at second order and that the figure bounds the difference at
/// every band (measured numbers: docs/validation.md).
#[test]
fn band_convergence_against_the_node_aligned_fe() {
    let p = Params::default();
    for rough in [Roughness::Smooth, harmonic(0.1, 130e-6)] {
        let s = Setup {
            x0: 0.0,
            ..fe_case(rough, vec![])
        };
        let r = NodeReference::new(&name(&s.roughness), &p, &s);
        let order = r.order;
        println!(
            "{:?}: FE ratio {order:.2}, finest mesh {:.2e}",
            s.roughness, r.fe_err
        );
        assert!(
            (3.5..4.5).contains(&order),
            "FE not at second order: {order}"
        );
        for band in [1600.0, 2000.0, 2500.0, 3000.0, 4000.0] {
            let g = interaction(&p, &Setup { band, ..s.clone() }).unwrap();
            let (diff, bound) = (r.diff(&r.at(&g)), g.band_error * s.wheel.load / r.amp);
            println!("  band {band} Hz: GF − FE {diff:.2e}, reported bound {bound:.2e}");
            assert!(diff <= bound + r.fe_err, "band {band}: {diff} > {bound}");
        }
    }
}
