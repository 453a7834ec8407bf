//! The Green's function (causal, integrating to the static deflection) and the Green's matrix
//! (its rows the Green's function along the load's path).

use super::*;

/// ∫ g(x, ξ, t) dt over `duration` (trapezoid on g's own samples), 2 kHz band.
pub(super) fn green_integral(p: &Params, x: f64, xi: f64, duration: f64) -> f64 {
    let g = trackvib::green::green(p, x, xi, duration, 2000.0).unwrap();
    let dt = g.t[1];
    g.w.iter()
        .enumerate()
        .map(|(i, v)| if i == 0 { 0.5 * v } else { *v })
        .sum::<f64>()
        * dt
}

/// Independent static calculation of the same transfer (1.5 m from a load at 0.3 m): exact
/// static Timoshenko elements, nodes at 0 and 0.3 m of every bay, 401 supports with springs
/// from the support's element energies.
pub(super) fn static_beam_transfer(p: &Params) -> f64 {
    let s = ind::section(p, 0.0);
    let ks = ind::support_stiffness(p, 0.0);
    let (mut elems, mut springs) = (Vec::new(), Vec::new());
    for _ in 0..401 {
        springs.push((elems.len(), ks));
        elems.push(ind::static_element(&s, 0.3));
        elems.push(ind::static_element(&s, p.d - 0.3));
    }
    springs.push((elems.len(), ks));
    let load = 2 * 200 + 1;
    ind::solve_beam(&elems, &springs, load)[load + 4][0].re
}

/// Causality 10 bays away (the band limit smears a front over ~1/f_stop): (largest |g| before
/// half the shear wave's arrival, the peak |g|, the arrival time).
pub(super) fn before_the_shear_wave(p: &Params, xi: f64) -> (f64, f64, f64) {
    let far = trackvib::green::green(p, 6.3, xi, 0.05, 2000.0).unwrap();
    let arrival = 6.0 / (p.kappa * p.G / p.rho).sqrt();
    let peak = far.w.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let early = far
        .w
        .iter()
        .zip(&far.t)
        .filter(|(_, t)| **t < 0.5 * arrival)
        .fold(0.0f64, |a, (v, _)| a.max(v.abs()));
    (early, peak, arrival)
}

/// Time-domain Green's function g(x, ξ, t) of the infinite track: causal (nothing arrives
/// before the fastest wave, the shear wave at √(κG/ρ)) and its time integral is the static
/// deflection, checked against the exact static beam-element calculation of an independent
/// long track (receiver two bays from the impulse).
#[test]
fn green_function_is_causal_and_integrates_to_the_static_deflection() {
    let p = Params::default();
    let (x, xi) = (1.5, 0.3);
    let integral = green_integral(&p, x, xi, 0.6);
    let stat = static_beam_transfer(&p);
    let rel = (integral - stat).abs() / stat;
    let (early, peak, arrival) = before_the_shear_wave(&p, xi);
    println!(
        "g(1.5, 0.3, t): integral {integral:.6e} m/N vs static beam {stat:.6e} m/N (rel {rel:.1e})"
    );
    println!(
        "g(6.3, 0.3, t) before half the shear-wave arrival ({:.2} ms): {:.1e} of its peak",
        0.5 * arrival * 1e3,
        early / peak
    );
    assert!(rel < 1e-3, "{rel}");
    assert!(early < 1e-2 * peak);
}

/// The Green's matrix (built by the Floquet-row matrix product along the load path, with
/// rail transfers by recurrence) against the same sampled Green's function evaluated point by
/// point for each source position (one point solve per line and source): two code paths of
/// the same transform must agree to round-off.
#[test]
fn greens_matrix_rows_are_the_greens_function_along_the_load_path() {
    let p = Params::default();
    let (v, x0) = (80.0, 0.1);
    let m = moving::greens_matrix(&p, v, x0, 0.02, 1000.0).unwrap();
    let mut worst: f64 = 0.0;
    for i in [0usize, m.x.len() / 2] {
        let peak = m.g[i].iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for j in [0usize, 1, 7, 40, 90, 104] {
            let t = j as f64 * m.dt;
            let g =
                trackvib::green::green_at(&p, m.x[i], m.x[i] - v * t, &[t], m.window).unwrap()[0];
            worst = worst.max((g - m.g[i][j]).abs() / peak);
        }
    }
    println!("Green's matrix vs point-by-point Green's function: {worst:.1e} of the row peak");
    assert!(worst < 1e-9, "{worst}");
}
