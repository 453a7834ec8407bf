//! Support energies: the support's elements (pad, sleeper, ballast, subgrade) written from
//! their strain energies and kinematics (docs/model.md), condensed onto the rail's (w, θ) by
//! Gaussian elimination, in the frequency domain (complex stiffness) and as real stiffness
//! and damping matrices for the time-stepping references.

use num_complex::Complex64 as C;
use std::f64::consts::PI;
use trackvib::Params;

use super::*;

/// Support dynamic stiffness on the rail (w, θ), from the element energies of docs/model.md:
/// dofs q = [w, θ, x, z, α, u, v]; each element adds k · (cᵀq)² / 2 with strain cᵀq; the five
/// support dofs are then eliminated by Gaussian elimination. Returns (k_ww, k_wθ, k_θθ).
pub fn support_stiffness(p: &Params, f: f64) -> [C; 3] {
    let om = 2.0 * PI * f;
    let sgn = if f > 0.0 { 1.0 } else { 0.0 };
    let kv = |k: f64, eta: f64, cdamp: f64| C::new(k, k * eta * sgn + om * cdamp);
    let mut kmat = [[c(0.0); 7]; 7];
    let (w, th, x, z, al, u, v) = (0usize, 1, 2, 3, 4, 5, 6);
    let mut element = |strain: &[(usize, f64)], k: C| {
        for &(i, ci) in strain {
            for &(j, cj) in strain {
                kmat[i][j] += k * ci * cj;
            }
        }
    };
    element(&[(th, p.h), (x, 1.0), (al, p.h1)], kv(p.kx, p.eta_kx, p.cx)); // pad, longitudinal
    element(&[(w, 1.0), (z, -1.0)], kv(p.kr, p.eta_kr, p.cr)); // pad, vertical
    element(&[(th, 1.0), (al, -1.0)], kv(p.ka, p.eta_ka, p.ca)); // pad, rotation
    element(&[(z, 1.0), (u, -1.0)], kv(p.kb, p.eta_kb, p.cb)); // ballast, vertical
    element(&[(x, 1.0)], kv(p.kl, p.eta_kl, p.cl)); // ballast, longitudinal
    element(&[(al, 1.0)], kv(p.kbeta, p.eta_kbeta, p.cbeta)); // ballast, rotation
    let rigid = p.ks.is_infinite();
    if !rigid {
        element(&[(u, 1.0)], kv(p.ks, p.eta_ks, p.cs)); // subgrade
        element(&[(u, 1.0), (v, -1.0)], kv(p.ks1, p.eta_ks1, 0.0)); // Maxwell spring
        element(&[(v, 1.0)], C::new(0.0, om * p.cs1)); // Maxwell dashpot
    }
    for (dof, mass) in [(x, p.Ms), (z, p.Ms), (al, p.Js), (u, p.Mb)] {
        kmat[dof][dof] -= om * om * mass;
    }
    // Dofs held (rigid ground) or carrying nothing at all are removed.
    let mut keep: Vec<usize> = vec![w, th];
    for dof in [x, z, al, u, v] {
        let held = rigid && (dof == u || dof == v);
        let empty = (0..7).all(|j| kmat[dof][j].norm() == 0.0);
        if !held && !empty {
            keep.push(dof);
        }
    }
    let mut m: Vec<Vec<C>> = keep
        .iter()
        .map(|&i| keep.iter().map(|&j| kmat[i][j]).collect())
        .collect();
    // Eliminate the internal dofs (indices ≥ 2), last first.
    let n = m.len();
    for piv in (2..n).rev() {
        let d = m[piv][piv];
        for i in 0..piv {
            let factor = m[i][piv] / d;
            for j in 0..piv {
                let t = m[piv][j];
                m[i][j] -= factor * t;
            }
        }
    }
    [m[0][0], m[0][1], m[1][1]]
}

/// Element list of one support in the time domain, on dofs [w, θ, x, z, α, u, v] (rail w, θ
/// first): (strain vector, stiffness, damping). Kinematics of docs/model.md. Hysteretic loss
/// factors have no time-domain form and are not supported here.
/// (strain as (dof, coefficient) pairs, stiffness, damping).
pub(super) type SupportElement = (Vec<(usize, f64)>, f64, f64);

pub(super) fn support_elements(p: &Params) -> Vec<SupportElement> {
    let (w, th, x, z, al, u, v) = (0usize, 1, 2, 3, 4, 5, 6);
    vec![
        (vec![(th, p.h), (x, 1.0), (al, p.h1)], p.kx, p.cx),
        (vec![(w, 1.0), (z, -1.0)], p.kr, p.cr),
        (vec![(th, 1.0), (al, -1.0)], p.ka, p.ca),
        (vec![(z, 1.0), (u, -1.0)], p.kb, p.cb),
        (vec![(x, 1.0)], p.kl, p.cl),
        (vec![(al, 1.0)], p.kbeta, p.cbeta),
        (vec![(u, 1.0)], p.ks, p.cs),
        (vec![(u, 1.0), (v, -1.0)], p.ks1, 0.0),
        (vec![(v, 1.0)], 0.0, p.cs1),
    ]
}

/// Stiffness, damping and mass matrices of one support on [w, θ, x, z, α, u, v] (rail w, θ
/// first), assembled from the elements of [`support_elements`].
pub(super) type M7 = [[f64; 7]; 7];
pub(super) fn support_matrices(p: &Params) -> (M7, M7, M7) {
    let (mut ks, mut cs, mut ms) = ([[0.0; 7]; 7], [[0.0; 7]; 7], [[0.0; 7]; 7]);
    for (strain, k, cd) in support_elements(p) {
        for &(i, ci) in &strain {
            for &(j, cj) in &strain {
                ks[i][j] += k * ci * cj;
                cs[i][j] += cd * ci * cj;
            }
        }
    }
    for (dof, m) in [(2usize, p.Ms), (3, p.Ms), (4, p.Js), (5, p.Mb)] {
        ms[dof][dof] += m;
    }
    (ks, cs, ms)
}

/// Inverse of the internal 5×5 block of a 7×7 support matrix (Gauss–Jordan, partial
/// pivoting) and the support condensed onto the rail (w, θ): K_rr − K_ri K_ii⁻¹ K_ir.
pub(super) fn condense(k7: &M7) -> ([[f64; 5]; 5], [[f64; 2]; 2]) {
    let mut a = [[0.0; 10]; 5];
    for i in 0..5 {
        for j in 0..5 {
            a[i][j] = k7[i + 2][j + 2];
        }
        a[i][5 + i] = 1.0;
    }
    for c in 0..5 {
        let piv = (c..5)
            .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
            .unwrap();
        a.swap(c, piv);
        let d = a[c][c];
        for j in 0..10 {
            a[c][j] /= d;
        }
        for r in 0..5 {
            if r != c {
                let f = a[r][c];
                for j in 0..10 {
                    a[r][j] -= f * a[c][j];
                }
            }
        }
    }
    let mut inv = [[0.0; 5]; 5];
    for i in 0..5 {
        for j in 0..5 {
            inv[i][j] = a[i][5 + j];
        }
    }
    let mut cond = [[0.0; 2]; 2];
    for r in 0..2 {
        for s in 0..2 {
            cond[r][s] = k7[r][s];
            for i in 0..5 {
                for j in 0..5 {
                    cond[r][s] -= k7[r][i + 2] * inv[i][j] * k7[j + 2][s];
                }
            }
        }
    }
    (inv, cond)
}
