//! One discrete support (paper eq. 2.3–2.4): three-directional rail pad, 3-dof semi-sleeper
//! (x, z, α), ballast block u, Maxwell node v of the subgrade.
//!
//! In the frequency domain (exp(iωt)) every element becomes a complex stiffness
//! k·φ(ω) + iωc (φ = 1 + iη sgn f, or its causal form: [`crate::track::loss`]), masses −ω²M. The support acts on the rail's (w, θ) with
//! A q − B q_s, and its own dofs obey C q_s = Bᵀ q; condensing C gives the 2×2 dynamic
//! stiffness K = A − B C⁻¹ Bᵀ that the support presents to the rail, and the support's
//! responses q_s = C⁻¹ Bᵀ q per unit rail motion.

use crate::error::Error;
use crate::params::Params;
use crate::track::rail::M2;
use nalgebra::SMatrix;
use num_complex::Complex64 as C64;

pub type M25 = SMatrix<C64, 2, 5>;
pub type M5 = SMatrix<C64, 5, 5>;
pub type M52 = SMatrix<C64, 5, 2>;

/// Names of the support dofs, in the paper's order.
pub const SUPPORT_DOFS: [&str; 5] = ["x", "z", "alpha", "u", "v"];

/// The support at one frequency.
#[derive(Clone, Debug)]
pub struct Support {
    /// Dynamic stiffness acting on (w, θ): force/moment on the rail = −K (w, θ).
    pub k: M2,
    /// Support dofs (x, z, α, u, v) per unit rail w (column 0) and per unit θ (column 1).
    pub responses: M52,
}

/// The paper's matrices A (2×2), B (2×5), C (5×5) at angular frequency `omega`.
pub fn matrices(p: &Params, omega: C64, sgn: f64) -> (M2, M25, M5) {
    let i_w = C64::new(0.0, 1.0) * omega;
    let w2 = omega * omega;
    let kv =
        |k: f64, eta: f64, c: f64| k * crate::track::loss::factor(p, eta, omega, sgn) + i_w * c;
    let pad_z = kv(p.kr, p.eta_kr, p.cr);
    let pad_x = kv(p.kx, p.eta_kx, p.cx);
    let pad_a = kv(p.ka, p.eta_ka, p.ca);
    let bal_b = kv(p.kb, p.eta_kb, p.cb);
    let bal_l = kv(p.kl, p.eta_kl, p.cl);
    let bal_beta = kv(p.kbeta, p.eta_kbeta, p.cbeta);
    let rigid_ground = p.ks == f64::INFINITY;
    let sub_s = if rigid_ground {
        C64::new(0.0, 0.0)
    } else {
        kv(p.ks, p.eta_ks, p.cs)
    };
    let sub_s1 = kv(p.ks1, p.eta_ks1, 0.0);
    let z = C64::new(0.0, 0.0);

    let k_theta = pad_a + p.h * p.h * pad_x; // kθ + iω cθ, eq. (2.4)
    let a = M2::new(pad_z, z, z, k_theta);
    let delta_a = pad_a - p.h * p.h1 * pad_x; // Δkα + iω Δcα
    #[rustfmt::skip]
    let b = M25::new(
        z,              pad_z, z,       z, z,
        -p.h * pad_x,   z,     delta_a, z, z,
    );
    let d_x = -w2 * p.Ms + pad_x + bal_l;
    let d_z = -w2 * p.Ms + pad_z + bal_b;
    let d_a = -w2 * p.Js + pad_a + bal_beta + p.h1 * p.h1 * pad_x;
    let d_u = -w2 * p.Mb + bal_b + sub_s + sub_s1;
    let d_v = i_w * p.cs1 + sub_s1;
    let c_xa = p.h1 * pad_x;
    #[rustfmt::skip]
    let mut c = M5::new(
        d_x,  z,      c_xa, z,       z,
        z,    d_z,    z,    -bal_b,  z,
        c_xa, z,      d_a,  z,       z,
        z,    -bal_b, z,    d_u,     -sub_s1,
        z,    z,      z,    -sub_s1, d_v,
    );
    if rigid_ground {
        // Rigid ground holds the ballast block: u = v = 0 (the Maxwell branch is shorted).
        for j in [3, 4] {
            for i in 0..5 {
                c[(i, j)] = z;
                c[(j, i)] = z;
            }
            c[(j, j)] = C64::new(1.0, 0.0);
        }
    }
    (a, b, c)
}

impl Support {
    pub fn new(p: &Params, omega: C64, sgn: f64) -> Result<Self, Error> {
        let (a, b, mut c) = matrices(p, omega, sgn);
        let mut bt = b.transpose();
        // A dof with no stiffness, mass or coupling at all (e.g. a sleeper free to slide at
        // f = 0 when the pad and ballast have no longitudinal part) carries no load: fix it.
        for j in 0..5 {
            let detached =
                (0..5).all(|i| c[(j, i)].norm() == 0.0) && (0..2).all(|i| bt[(j, i)].norm() == 0.0);
            if detached {
                c[(j, j)] = C64::new(1.0, 0.0);
                bt[(j, 0)] = C64::new(0.0, 0.0);
                bt[(j, 1)] = C64::new(0.0, 0.0);
            }
        }
        let f = omega.re / (2.0 * std::f64::consts::PI);
        let responses = c
            .lu()
            .solve(&bt)
            .filter(|r| r.iter().all(|v| v.is_finite()));
        let responses = responses.ok_or_else(|| {
            Error::param(
                "support",
                format!(
                    "matrix C is singular at f = {f} Hz: an undamped support resonance \
                     or an unrestrained sleeper/ballast motion (add damping or stiffness)"
                ),
            )
        })?;
        let k = a - b * responses;
        Ok(Support { k, responses })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// C and A are symmetric (reciprocity) and K is diagonal: w couples only to z, θ only to
    /// (x, α), so the support never couples vertical and rotational rail motion.
    #[test]
    fn support_structure() {
        let p = Params::default();
        let om = C64::new(2.0 * PI * 300.0, 0.0);
        let (_, _, c) = matrices(&p, om, 1.0);
        assert!((c - c.transpose()).norm() == 0.0);
        let s = Support::new(&p, om, 1.0).unwrap();
        assert!(s.k[(0, 1)].norm() < 1e-9 * s.k[(0, 0)].norm());
        assert!(s.k[(1, 0)].norm() < 1e-9 * s.k[(0, 0)].norm());
    }

    /// At f = 0 the vertical chain is pad, ballast and subgrade springs in series (the
    /// Maxwell branch carries no static load): 1/k = 1/kr + 1/kb + 1/ks.
    #[test]
    fn static_vertical_stiffness_is_springs_in_series() {
        let p = Params::default();
        let s = Support::new(&p, C64::new(0.0, 0.0), 0.0).unwrap();
        let expect = 1.0 / (1.0 / p.kr + 1.0 / p.kb + 1.0 / p.ks);
        assert!((s.k[(0, 0)].re - expect).abs() < 1e-9 * expect);
        // Rigid ground: pad and ballast only; classic preset at f = 0 has free x, α dofs.
        let c = Params::classic();
        let s = Support::new(&c, C64::new(0.0, 0.0), 0.0).unwrap();
        let expect = 1.0 / (1.0 / c.kr + 1.0 / c.kb);
        assert!((s.k[(0, 0)].re - expect).abs() < 1e-9 * expect);
        assert_eq!(s.k[(1, 1)].norm(), 0.0);
    }
}
