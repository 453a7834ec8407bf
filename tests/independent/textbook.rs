//! Textbook receptance method: the closed-form Green's function of the free infinite
//! Timoshenko beam and a Levinson solver for the Toeplitz system of the support forces
//! (the classic route for a periodically supported rail, independent of Floquet waves).

use num_complex::Complex64 as C;
use std::f64::consts::PI;
use trackvib::Params;

use super::*;

/// Green's function of the free infinite Timoshenko beam: w(x) per unit force at 0,
/// w = Σ W_j e^{−γ_j |x|} with Re γ_j > 0 (decaying, outgoing), γ_j² the roots of
/// κGS·EI γ⁴ + (κGS ρI + m EI) ω² γ² + m ω² (ρI ω² − κGS) = 0; θ(0) = 0 and Q(0⁺) = −1/2.
pub fn free_beam_green(s: &Section, f: f64) -> ([C; 2], [C; 2]) {
    let om2 = (2.0 * PI * f).powi(2);
    let a = s.kgs * s.ei;
    let b = (s.kgs * s.rho_i + s.ei * s.m) * om2;
    let cc = s.m * om2 * (s.rho_i * om2 - s.kgs);
    let disc = (b * b - 4.0 * a * cc).sqrt();
    let roots = [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)];
    let g = roots.map(|r| {
        let q = r.sqrt();
        if q.re < 0.0 {
            -q
        } else {
            q
        }
    });
    // For e^{−γx}: Θ = −(κGS γ² + mω²)/(κGS γ) W. Conditions: Σ Θ_j = 0 and
    // κGS Σ (−γ_j W_j − Θ_j) = −1/2.
    let t = g.map(|gj| -(s.kgs * gj * gj + s.m * om2) / (s.kgs * gj));
    // Unknowns W0, W1: t0 W0 + t1 W1 = 0; (−γ0 − t0) W0 + (−γ1 − t1) W1 = −1/(2κGS).
    let (a11, a12, a21, a22) = (t[0], t[1], -g[0] - t[0], -g[1] - t[1]);
    let r2 = -0.5 / s.kgs;
    let det = a11 * a22 - a12 * a21;
    let w0 = (-a12 * r2) / det;
    let w1 = (a11 * r2) / det;
    ([w0, w1], g)
}

/// Solves the symmetric Toeplitz system T x = y, T_ij = t_|i−j| (Levinson recursion, O(N²)).
pub fn levinson(t: &[C], y: &[C]) -> Vec<C> {
    let n = t.len();
    let mut f = vec![c(1.0) / t[0]];
    let mut x = vec![y[0] / t[0]];
    for k in 1..n {
        let ef: C = (0..k).map(|i| t[k - i] * f[i]).sum();
        let den = c(1.0) - ef * ef;
        let mut nf = vec![c(0.0); k + 1];
        for i in 0..k {
            nf[i] += f[i] / den;
            nf[i + 1] -= ef * f[k - 1 - i] / den;
        }
        f = nf;
        let ex: C = (0..k).map(|i| t[k - i] * x[i]).sum();
        x.push(c(0.0));
        for i in 0..=k {
            x[i] += (y[k] - ex) * f[k - i];
        }
    }
    x
}

/// Lower pinned-pinned frequency of a Timoshenko span of length d: the standing wave
/// w ∝ sin(πx/d) solves m ρI ω⁴ − ω² (k² (κGS ρI + m EI) + m κGS) + κGS EI k⁴ = 0, k = π/d.
pub fn span_pinned_pinned_hz(p: &Params) -> f64 {
    let (kgs, ei, ri, k2) = (
        p.kappa * p.G * p.S,
        p.E * p.I,
        p.rho * p.I,
        (PI / p.d).powi(2),
    );
    let (a, b, c) = (
        p.m * ri,
        -(k2 * (kgs * ri + p.m * ei) + p.m * kgs),
        kgs * ei * k2 * k2,
    );
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / (2.0 * PI)
}
