//! Moving-load FE: a moving harmonic force on a long beam-element track, integrated directly
//! in time (Newmark), for H_V and the loading-point histories.

use num_complex::Complex64 as C;
use std::f64::consts::PI;
use trackvib::Params;

use super::*;

/// Moving harmonic load e^{iωt} (smoothly ramped on over `ramp` s) on a long finite track of
/// linear Timoshenko elements, integrated in time by Newmark's average-acceleration rule with
/// every support's five dofs condensed exactly into the effective stiffness. `nb` bays with
/// free ends and absorbing zones (mass-proportional rail damping ramped up over the outer
/// fifth of the track at each end). The load starts at `x_start` (m from the left end) and
/// moves at `v`; the load-point displacement is returned at every step as (t, x, w).
#[allow(clippy::too_many_arguments)]
pub fn fe_moving_harmonic(
    p: &Params,
    v: f64,
    f: f64,
    nb: usize,
    ne: usize,
    steps_per_bay: usize,
    x_start: f64,
    t_end: f64,
    ramp: f64,
) -> Vec<(f64, f64, C)> {
    assert!(p.eta_rail == 0.0 && p.eta_kr == 0.0 && p.eta_kb == 0.0 && p.ks.is_finite());
    let om = 2.0 * PI * f;
    let h = p.d / ne as f64;
    let dt = p.d / (v * steps_per_bay as f64);
    let nel = nb * ne;
    let nn = nel + 1;
    let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
    let (ke, me) = rail_element(p, h);
    let el_alpha = absorbing_zones(nel, h);
    let (ks, cs, ms) = support_matrices(p);
    let mut keff_s = [[0.0; 7]; 7];
    for i in 0..7 {
        for j in 0..7 {
            keff_s[i][j] = ks[i][j] + a0 * ms[i][j] + a1 * cs[i][j];
        }
    }
    let (kii_inv, cond) = condense(&keff_s);
    // Global effective rail matrix (block tridiagonal), factorised once.
    type B = [[C; 2]; 2];
    let zb = [[c(0.0); 2]; 2];
    let (mut lo, mut di, mut up): (Vec<B>, Vec<B>, Vec<B>) =
        (vec![zb; nn], vec![zb; nn], vec![zb; nn]);
    for e in 0..nel {
        for r in 0..2 {
            for s in 0..2 {
                let kk = |a: usize, b: usize| c(ke[a][b] + (a0 + a1 * el_alpha[e]) * me[a][b]);
                di[e][r][s] += kk(r, s);
                up[e][r][s] += kk(r, s + 2);
                lo[e + 1][r][s] += kk(r + 2, s);
                di[e + 1][r][s] += kk(r + 2, s + 2);
            }
        }
    }
    let supports: Vec<usize> = (0..=nb).map(|b| b * ne).collect();
    for &n in &supports {
        for r in 0..2 {
            for s in 0..2 {
                di[n][r][s] += c(cond[r][s]);
            }
        }
    }
    // State: rail (w, θ) per node; support internal dofs per support.
    let mut u = vec![[c(0.0); 2]; nn];
    let mut vel = vec![[c(0.0); 2]; nn];
    let mut acc = vec![[c(0.0); 2]; nn];
    let ns = supports.len();
    let mut us = vec![[c(0.0); 5]; ns];
    let mut vs = vec![[c(0.0); 5]; ns];
    let mut as_ = vec![[c(0.0); 5]; ns];
    let mut out = Vec::new();
    let nsteps = (t_end / dt).round() as usize;
    let mut rhs = vec![[c(0.0); 2]; nn];
    for step in 1..=nsteps {
        let t = step as f64 * dt;
        // Predictor terms: M (a0 u + 4/dt v + a) + C (a1 u + v).
        for r in rhs.iter_mut() {
            *r = [c(0.0); 2];
        }
        for e in 0..nel {
            let q: [C; 4] = [u[e][0], u[e][1], u[e + 1][0], u[e + 1][1]];
            let qv: [C; 4] = [vel[e][0], vel[e][1], vel[e + 1][0], vel[e + 1][1]];
            let qa: [C; 4] = [acc[e][0], acc[e][1], acc[e + 1][0], acc[e + 1][1]];
            for a in 0..4 {
                let mut sum = c(0.0);
                for b in 0..4 {
                    let mterm = q[b] * a0 + qv[b] * (4.0 / dt) + qa[b];
                    let cterm = (q[b] * a1 + qv[b]) * el_alpha[e];
                    sum += (mterm + cterm) * me[a][b];
                }
                rhs[e + a / 2][a % 2] += sum;
            }
        }
        // Support internal predictor and condensation of its rhs onto the rail node.
        let mut ri_all = vec![[c(0.0); 5]; ns];
        for (si, &n) in supports.iter().enumerate() {
            let full_u = [
                u[n][0], u[n][1], us[si][0], us[si][1], us[si][2], us[si][3], us[si][4],
            ];
            let full_v = [
                vel[n][0], vel[n][1], vs[si][0], vs[si][1], vs[si][2], vs[si][3], vs[si][4],
            ];
            let full_a = [
                acc[n][0], acc[n][1], as_[si][0], as_[si][1], as_[si][2], as_[si][3], as_[si][4],
            ];
            let mut r7 = [c(0.0); 7];
            for i in 0..7 {
                for j in 0..7 {
                    r7[i] += (full_u[j] * a0 + full_v[j] * (4.0 / dt) + full_a[j]) * ms[i][j]
                        + (full_u[j] * a1 + full_v[j]) * cs[i][j];
                }
            }
            rhs[n][0] += r7[0];
            rhs[n][1] += r7[1];
            let ri = [r7[2], r7[3], r7[4], r7[5], r7[6]];
            for r in 0..2 {
                for i in 0..5 {
                    for j in 0..5 {
                        rhs[n][r] -= keff_s[r][i + 2] * kii_inv[i][j] * ri[j];
                    }
                }
            }
            ri_all[si] = ri;
        }
        // Moving load (linear shape functions).
        let xl = x_start + v * t;
        let e = ((xl / h).floor() as usize).min(nel - 1);
        let xi = xl / h - e as f64;
        let ramp_f = if t < ramp {
            0.5 * (1.0 - (PI * t / ramp).cos())
        } else {
            1.0
        };
        let force = C::from_polar(ramp_f, om * t);
        rhs[e][0] += force * (1.0 - xi);
        rhs[e + 1][0] += force * xi;
        let unew = block_tridiagonal(&lo, &di, &up, &rhs);
        // Newmark updates.
        for n in 0..nn {
            for k in 0..2 {
                let anew = (unew[n][k] - u[n][k]) * a0 - vel[n][k] * (4.0 / dt) - acc[n][k];
                vel[n][k] += (acc[n][k] + anew) * (dt / 2.0);
                acc[n][k] = anew;
                u[n][k] = unew[n][k];
            }
        }
        for (si, &n) in supports.iter().enumerate() {
            let mut rhs_i = ri_all[si];
            for i in 0..5 {
                rhs_i[i] -= keff_s[i + 2][0] * u[n][0] + keff_s[i + 2][1] * u[n][1];
            }
            for i in 0..5 {
                let mut val = c(0.0);
                for j in 0..5 {
                    val += rhs_i[j] * kii_inv[i][j];
                }
                let anew = (val - us[si][i]) * a0 - vs[si][i] * (4.0 / dt) - as_[si][i];
                vs[si][i] += (as_[si][i] + anew) * (dt / 2.0);
                as_[si][i] = anew;
                us[si][i] = val;
            }
        }
        let wl = u[e][0] * (1.0 - xi) + u[e + 1][0] * xi;
        out.push((t, xl, wl));
    }
    out
}
