//! Against the node-aligned FE reference: one wheel, a coach, a track defect, two wheels (also
//! over the defect), and the band study.

use super::*;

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
