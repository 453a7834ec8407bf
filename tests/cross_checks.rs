//! Independent cross-checks of the exact periodic solver (issue: "What must be shown").
//! The references live in `independent/` and share no code with the solver.

mod independent;

use independent as ind;
use num_complex::Complex64 as C;
use std::f64::consts::PI;
use trackvib::periodic::Frequency;
use trackvib::receptance::{table, Method};
use trackvib::Params;

fn h_exact(p: &Params, f: f64, x: f64, xi: f64) -> C {
    Frequency::new(p, f).unwrap().receptance(x, xi).unwrap()
}

/// (a) The paper's route — a finite track of N bays — converges to the exact infinite track at
/// the central bay as N grows, at every frequency 1–1600 Hz (1 Hz), mid-span and above a
/// sleeper. Truncation error falls with the round trip of the least-decaying Floquet wave.
#[test]
fn finite_track_converges_to_the_periodic_one() {
    let p = Params::default();
    let freqs: Vec<f64> = (1..=1600).map(f64::from).collect();
    let at = [0.3, 0.0];
    let exact = table(&p, &freqs, &at, Method::Periodic, None, &[]).unwrap();
    let mut last = f64::INFINITY;
    println!("finite N-bay track vs exact periodic track, max relative error over 1-1600 Hz:");
    for bays in [11, 51, 201, 401] {
        let fin = table(&p, &freqs, &at, Method::Finite { bays }, None, &[]).unwrap();
        let (mut worst, mut at_f) = (0.0f64, 0.0);
        for (i, (e, n)) in exact.iter().zip(&fin).enumerate() {
            for j in 0..2 {
                let r = ind::rel(n[j], e[j]);
                if r > worst {
                    worst = r;
                    at_f = freqs[i];
                }
            }
        }
        println!("  N = {bays:4}: {worst:.2e} (worst at {at_f} Hz)");
        assert!(worst < last, "error must fall as N grows");
        last = worst;
    }
    assert!(last < 1e-7, "401 bays: {last:e}");
}

/// (b) A second formulation: a long finite track of Timoshenko beam finite elements (linear
/// w and θ, reduced shear integration, consistent mass; supports assembled from their element
/// energies), 601 bays with free ends, h = d/48, d/96, d/192, Richardson-extrapolated twice
/// (h², then h⁴). It must
/// agree with the exact solution for driving-point and transfer receptances, and the FE error
/// must fall ~4× per halving of h (a convergence study, not a tuned tolerance).
#[test]
fn beam_finite_elements_agree_with_the_exact_solution() {
    let p = Params::default();
    let side = 300; // bays either side of the loaded one
    let ks = |f: f64| ind::support_stiffness(&p, f);
    let fe = |f: f64, ne: usize, load_offset: usize, recv: &[i64]| -> Vec<C> {
        let k = ks(f);
        ind::fe_receptances(&p, f, ne, side, load_offset, recv, &|_| k)
    };
    println!("beam FE (601 bays, h = d/48, d/96, d/192, two Richardson steps) vs exact:");
    let mut worst: f64 = 0.0;
    for f in [
        5.0, 60.0, 123.0, 250.0, 480.0, 700.0, 1000.0, 1074.0, 1141.0, 1400.0, 1600.0,
    ] {
        for (xi, off) in [(0.3, 24usize), (0.0, 0)] {
            // Receivers: the load point, 1.0 m ahead, 0.45 m behind (in elements of d/48).
            let recv = [0i64, 80, -36];
            let recv2: Vec<i64> = recv.iter().map(|r| 2 * r).collect();
            let recv4: Vec<i64> = recv.iter().map(|r| 4 * r).collect();
            let coarse = fe(f, 48, off, &recv);
            let fine = fe(f, 96, 2 * off, &recv2);
            let finest = fe(f, 192, 4 * off, &recv4);
            for (k, dx) in [0.0, 1.0, -0.45].iter().enumerate() {
                let exact = h_exact(&p, f, xi + dx, xi);
                let r1 = (fine[k] * 4.0 - coarse[k]) / 3.0;
                let r2 = (finest[k] * 4.0 - fine[k]) / 3.0;
                let rich = (r2 * 16.0 - r1) / 15.0;
                let (e_c, e_f, e_r) = (
                    ind::rel(coarse[k], exact),
                    ind::rel(fine[k], exact),
                    ind::rel(rich, exact),
                );
                if k == 0 {
                    println!(
                        "  f = {f:6} Hz, x = ξ = {xi}: |H| = {:.4e}, FE err {e_c:.1e} -> {e_f:.1e} (ratio {:.2}), Richardson {e_r:.1e}",
                        exact.norm(),
                        e_c / e_f
                    );
                }
                assert!(
                    e_r < 1e-5,
                    "f={f} xi={xi} dx={dx}: Richardson error {e_r:e}"
                );
                assert!(
                    e_c / e_f > 3.0,
                    "f={f} xi={xi} dx={dx}: no h² convergence {e_c:e} {e_f:e}"
                );
                worst = worst.max(e_r);
            }
        }
    }
    println!("  worst Richardson-extrapolated difference: {worst:.1e}");
}

/// (c1) Rail pinned at every sleeper (rigid vertical supports, no rotational restraint): the
/// mid-span receptance peaks at the pinned-pinned frequency of a free span, and the rail above
/// the sleeper does not move.
#[test]
fn pinned_pinned_frequency_of_a_free_span() {
    let mut p = Params::classic();
    for s in [
        "kr=1e13",
        "kb=1e13",
        "Ms=0",
        "eta_kr=0",
        "eta_kb=0",
        "eta_rail=1e-4",
    ] {
        p.set_str(s).unwrap();
    }
    let fpp = ind::span_pinned_pinned_hz(&p);
    let mag = |f: f64| h_exact(&p, f, p.d / 2.0, p.d / 2.0).norm();
    // Golden-section search for the peak within ±5 %.
    let (mut a, mut b) = (0.95 * fpp, 1.05 * fpp);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if mag(c) > mag(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let peak = (a + b) / 2.0;
    let euler = (PI / p.d).powi(2) * (p.E * p.I / p.m).sqrt() / (2.0 * PI);
    println!("pinned-pinned: analytic Timoshenko {fpp:.3} Hz (Euler-Bernoulli {euler:.1} Hz), solver peak {peak:.3} Hz");
    assert!((peak - fpp).abs() < 1e-4 * fpp, "peak {peak} vs {fpp}");
    let above = h_exact(&p, fpp, 0.0, 0.0).norm();
    assert!(
        above < 1e-5 * mag(peak),
        "rail above a pinned support moves: {above:e}"
    );
}

/// (c2) Static deflection (f = 0) against a separate static calculation: exact static
/// Timoshenko beam elements (nodal loads), 401 supports with springs from the support's
/// element energies, load at a node inside the central bay.
#[test]
fn static_deflection_matches_a_static_beam_calculation() {
    for p in [Params::mazilu2010(), Params::classic()] {
        for x in [0.0, 0.1, 0.3] {
            let w = ind::static_deflection(&p, x, 200);
            let h = h_exact(&p, 0.0, x, x);
            println!(
                "static deflection at x = {x}: exact {:.12e} m/N, static beam {:.12e} m/N",
                h.re, w.re
            );
            assert!(ind::rel(h, w) < 1e-9, "x={x}: {h} vs {w}");
        }
    }
}

/// (c3) Reciprocity H(x, ξ) = H(ξ, x) (Maxwell–Betti), including source and receiver in
/// different bays, and passivity Im H(x, x) ≤ 0 of the driving point.
#[test]
fn reciprocity_and_passivity() {
    for p in [Params::mazilu2010(), Params::classic()] {
        for f in [0.0, 37.0, 480.0, 1074.0, 1500.0] {
            let q = Frequency::new(&p, f).unwrap();
            for (x, xi) in [(0.13, 2.71), (-1.9, 0.3), (0.0, 0.45), (0.3, 0.31)] {
                let a = q.receptance(x, xi).unwrap();
                let b = q.receptance(xi, x).unwrap();
                assert!(ind::rel(a, b) < 1e-9, "f={f} ({x},{xi}): {a} vs {b}");
            }
        }
        for f in (1..=160).map(|i| f64::from(i) * 10.0) {
            let q = Frequency::new(&p, f).unwrap();
            for x in [0.0, 0.1, 0.3] {
                assert!(
                    q.driving_point(x).unwrap().im <= 0.0,
                    "f={f} x={x}: active?"
                );
            }
        }
    }
}

/// (d) The `classic` preset against the textbook receptance method for a Timoshenko rail on
/// discrete pad–sleeper–ballast supports: free-beam Green's function (analytic wavenumbers),
/// support reactions R_n = −k_s(ω) w(x_n) for 1201 supports, solved with a Toeplitz (Levinson)
/// recursion; k_s = pad in series with (ballast − ω² sleeper mass) on rigid ground.
#[test]
fn classic_preset_matches_the_textbook_receptance_method() {
    let p = Params::classic();
    let n = 1201;
    let mid = (n / 2) as f64;
    let mut worst: f64 = 0.0;
    for f in (0..31).map(|i| 2.0 + 53.2 * f64::from(i)) {
        let om = 2.0 * PI * f;
        let s = ind::section(&p, f);
        let (wj, gj) = ind::free_beam_green(&s, f);
        let g = |x: f64| wj[0] * (-gj[0] * x.abs()).exp() + wj[1] * (-gj[1] * x.abs()).exp();
        let kp = C::new(p.kr, p.kr * p.eta_kr);
        let kb = C::new(p.kb, p.kb * p.eta_kb) - om * om * p.Ms;
        let ks = kp * kb / (kp + kb);
        let col: Vec<C> = (0..n)
            .map(|k| {
                let v = ks * g(k as f64 * p.d);
                if k == 0 {
                    v + 1.0
                } else {
                    v
                }
            })
            .collect();
        for (x, xi) in [(0.3, 0.3), (0.0, 0.0), (0.12, 0.12), (1.5, 0.3)] {
            let pos = |k: usize| (k as f64 - mid) * p.d;
            let rhs: Vec<C> = (0..n).map(|k| g(pos(k) - xi)).collect();
            let w = ind::levinson(&col, &rhs);
            let h = g(x - xi) - ks * (0..n).map(|k| g(x - pos(k)) * w[k]).sum::<C>();
            let exact = h_exact(&p, f, x, xi);
            let e = ind::rel(exact, h);
            worst = worst.max(e);
            assert!(e < 1e-7, "f={f} x={x} xi={xi}: {exact} vs {h} ({e:e})");
        }
    }
    println!("classic preset vs textbook receptance method: worst relative difference {worst:.1e}");
}

/// Static equilibrium of the whole track under a unit force above a sleeper: the pad forces
/// kr (w − z) of all supports add up to 1 N, and so do the subgrade forces ks u (at f = 0 the
/// Maxwell branch carries nothing). Each support's response comes from the support receptance
/// with the source moved by −n d (periodicity); the sum checks the Floquet solution, the
/// support condensation and the load path together, against Newton's third law only.
#[test]
fn support_forces_balance_the_load_statically() {
    use trackvib::api::SupportReceptanceRequest;
    let p = Params::mazilu2010();
    let (mut pad, mut subgrade) = (0.0, 0.0);
    for n in -300i32..=300 {
        let r = SupportReceptanceRequest {
            model: Some(p.to_json()),
            fmin: 0.0,
            fmax: 0.0,
            df: 1.0,
            source: Some(-f64::from(n) * p.d),
        }
        .run()
        .unwrap();
        let (w, z, u) = (r.rows[0][0], r.rows[2][0], r.rows[4][0]);
        pad += p.kr * (w - z).re;
        subgrade += p.ks * u.re;
    }
    println!("  Σ pad forces {pad:.12} N, Σ subgrade forces {subgrade:.12} N per 1 N");
    assert!((pad - 1.0).abs() < 1e-9, "{pad}");
    assert!((subgrade - 1.0).abs() < 1e-9, "{subgrade}");
}

/// (e) Track defects: the Woodbury correction of the periodic solution (src/track/defects.rs) for a
/// hanging sleeper (ballast stiffness and damping × 0.01) and a soft pad two bays away,
/// against the same beam finite elements as (b) with those two supports' springs changed
/// (601 bays, h = d/48, d/96, d/192, Richardson twice): driving point over the hanging
/// sleeper and at mid-span next to it, transfer to 1 m ahead. The defect must change H
/// visibly (else the check proves nothing) and the two must agree to 1e-5.
#[test]
fn defective_supports_agree_with_beam_finite_elements() {
    use trackvib::defects::DefectFrequency;
    let p = Params::default();
    let defects = vec![
        trackvib::request::specs::defect("0:kb*0.01,cb*0.01").unwrap(),
        trackvib::request::specs::defect("2:kr*0.2").unwrap(),
    ];
    let supports: Vec<Params> = defects.iter().map(|d| d.params(&p).unwrap()).collect();
    let side = 300;
    let fe = |f: f64, ne: usize, load_offset: usize, recv: &[i64]| -> Vec<C> {
        let normal = ind::support_stiffness(&p, f);
        let changed: Vec<[C; 3]> = supports
            .iter()
            .map(|q| ind::support_stiffness(q, f))
            .collect();
        let spring = |b: usize| {
            let sleeper = b as i64 - side as i64;
            defects
                .iter()
                .position(|d| d.sleeper == sleeper)
                .map_or(normal, |i| changed[i])
        };
        ind::fe_receptances(&p, f, ne, side, load_offset, recv, &spring)
    };
    println!("defects (hanging sleeper at 0, soft pad at 2·d) vs beam FE with those supports:");
    let mut worst: f64 = 0.0;
    for f in [0.0, 40.0, 123.0, 300.0, 700.0, 1074.0, 1500.0] {
        let q = Frequency::new(&p, f).unwrap();
        let with = DefectFrequency::new(&q, &defects, &supports).unwrap();
        for (xi, off) in [(0.0, 0usize), (0.3, 24)] {
            let recv = [0i64, 80];
            let recv2: Vec<i64> = recv.iter().map(|r| 2 * r).collect();
            let recv4: Vec<i64> = recv.iter().map(|r| 4 * r).collect();
            let (c1, c2, c4) = (
                fe(f, 48, off, &recv),
                fe(f, 96, 2 * off, &recv2),
                fe(f, 192, 4 * off, &recv4),
            );
            for (k, dx) in [0.0, 1.0].iter().enumerate() {
                let exact = with.receptance(xi + dx, xi).unwrap();
                let periodic = q.receptance(xi + dx, xi).unwrap();
                let r1 = (c2[k] * 4.0 - c1[k]) / 3.0;
                let r2 = (c4[k] * 4.0 - c2[k]) / 3.0;
                let rich = (r2 * 16.0 - r1) / 15.0;
                let e = ind::rel(rich, exact);
                let change = ind::rel(periodic, exact);
                if k == 0 {
                    println!("  f = {f:6} Hz, x = ξ = {xi}: defect changes H by {change:.2}, FE vs Woodbury {e:.1e}");
                }
                assert!(e < 1e-5, "f={f} xi={xi} dx={dx}: {e:e}");
                if k == 0 && f < 800.0 {
                    assert!(change > 0.05, "f={f}: the defect should matter ({change})");
                }
                worst = worst.max(e);
            }
        }
    }
    println!("  worst: {worst:.1e}");
}
