//! Independent reference implementations for the cross-checks. Nothing here calls the
//! library's solver: only `Params` (plain numbers) is read. Each function is written from the
//! physics (energies and kinematics of design.md, textbook beam formulas), not from the
//! solver's formulation (transfer matrices, the paper's A/B/C, Floquet waves).
#![allow(dead_code, clippy::needless_range_loop)]

use num_complex::Complex64 as C;
use std::f64::consts::PI;
use trackvib::Params;

pub fn c(re: f64) -> C {
    C::new(re, 0.0)
}

/// Support dynamic stiffness on the rail (w, θ), from the element energies of design.md:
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

/// Rail section properties at frequency f (complex moduli with the loss factor).
pub struct Section {
    pub ei: C,
    pub kgs: C,
    pub m: f64,
    pub rho_i: f64,
}

pub fn section(p: &Params, f: f64) -> Section {
    let loss = C::new(1.0, if f > 0.0 { p.eta_rail } else { 0.0 });
    Section {
        ei: loss * p.E * p.I,
        kgs: loss * p.kappa * p.G * p.S,
        m: p.m,
        rho_i: p.rho * p.I,
    }
}

/// Block-tridiagonal solve with 2×2 blocks (Thomas algorithm): lower[i] couples node i to
/// i − 1, upper[i] node i to i + 1. Overwrites and returns the solution.
pub fn block_tridiagonal(
    lower: &[[[C; 2]; 2]],
    diag: &[[[C; 2]; 2]],
    upper: &[[[C; 2]; 2]],
    rhs: &[[C; 2]],
) -> Vec<[C; 2]> {
    type B = [[C; 2]; 2];
    fn mul(a: &B, b: &B) -> B {
        let mut r = [[c(0.0); 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
            }
        }
        r
    }
    fn mulv(a: &B, v: &[C; 2]) -> [C; 2] {
        [
            a[0][0] * v[0] + a[0][1] * v[1],
            a[1][0] * v[0] + a[1][1] * v[1],
        ]
    }
    fn inv(a: &B) -> B {
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        [
            [a[1][1] / det, -a[0][1] / det],
            [-a[1][0] / det, a[0][0] / det],
        ]
    }
    let n = diag.len();
    let mut cp: Vec<B> = vec![[[c(0.0); 2]; 2]; n];
    let mut dp: Vec<[C; 2]> = vec![[c(0.0); 2]; n];
    let di = inv(&diag[0]);
    cp[0] = mul(&di, &upper[0]);
    dp[0] = mulv(&di, &rhs[0]);
    for i in 1..n {
        let lc = mul(&lower[i], &cp[i - 1]);
        let mut den = diag[i];
        for r in 0..2 {
            for s in 0..2 {
                den[r][s] -= lc[r][s];
            }
        }
        let di = inv(&den);
        cp[i] = mul(&di, &upper[i]);
        let ld = mulv(&lower[i], &dp[i - 1]);
        dp[i] = mulv(&di, &[rhs[i][0] - ld[0], rhs[i][1] - ld[1]]);
    }
    let mut x = dp.clone();
    for i in (0..n - 1).rev() {
        let cx = mulv(&cp[i], &x[i + 1]);
        x[i] = [dp[i][0] - cx[0], dp[i][1] - cx[1]];
    }
    x
}

/// Element matrices are 4×4 on (w1, θ1, w2, θ2).
pub type Elem = [[C; 4]; 4];

/// Two-node Timoshenko element with linear w and θ, one-point (reduced) shear integration and
/// consistent mass: a low-order discretisation, converging as h² (used with Richardson).
pub fn linear_element(s: &Section, h: f64, om: f64) -> Elem {
    let mut k = [[c(0.0); 4]; 4];
    // Bending: EI/h (θ2 − θ1)².
    let bend = [(1usize, -1.0), (3, 1.0)];
    for &(i, a) in &bend {
        for &(j, b) in &bend {
            k[i][j] += s.ei / h * a * b;
        }
    }
    // Shear strain at the midpoint: (w2 − w1)/h − (θ1 + θ2)/2.
    let bs = [-1.0 / h, -0.5, 1.0 / h, -0.5];
    for i in 0..4 {
        for j in 0..4 {
            k[i][j] += s.kgs * h * bs[i] * bs[j];
        }
    }
    // Consistent mass (linear shape functions): m h/6 [2 1; 1 2], ρI h/6 [2 1; 1 2].
    for (a, b, mass) in [(0usize, 2usize, s.m), (1, 3, s.rho_i)] {
        let m = mass * h / 6.0 * om * om;
        k[a][a] -= c(2.0 * m);
        k[b][b] -= c(2.0 * m);
        k[a][b] -= c(m);
        k[b][a] -= c(m);
    }
    k
}

/// Exact static Timoshenko element (nodal loads), Φ = 12 EI/(κGS h²).
pub fn static_element(s: &Section, h: f64) -> Elem {
    let phi = s.ei * 12.0 / (s.kgs * h * h);
    let f = s.ei / ((phi + 1.0) * h * h * h);
    let l = c(h);
    let l2 = l * l;
    let raw = [
        [c(12.0), 6.0 * l, c(-12.0), 6.0 * l],
        [6.0 * l, (phi + 4.0) * l2, -6.0 * l, (c(2.0) - phi) * l2],
        [c(-12.0), -6.0 * l, c(12.0), -6.0 * l],
        [6.0 * l, (c(2.0) - phi) * l2, -6.0 * l, (phi + 4.0) * l2],
    ];
    let mut k = [[c(0.0); 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            k[i][j] = f * raw[i][j];
        }
    }
    k
}

/// A rail of consecutive elements on nodes 0..=n with point springs at some nodes, assembled
/// into 2×2 blocks and solved for a unit vertical force at `load_node`. Returns (w, θ) per node.
pub fn solve_beam(elems: &[Elem], springs: &[(usize, [C; 3])], load_node: usize) -> Vec<[C; 2]> {
    let n = elems.len() + 1;
    let z = [[c(0.0); 2]; 2];
    let (mut lo, mut di, mut up) = (vec![z; n], vec![z; n], vec![z; n]);
    for (e, k) in elems.iter().enumerate() {
        for r in 0..2 {
            for s in 0..2 {
                di[e][r][s] += k[r][s];
                up[e][r][s] += k[r][s + 2];
                lo[e + 1][r][s] += k[r + 2][s];
                di[e + 1][r][s] += k[r + 2][s + 2];
            }
        }
    }
    for &(node, [kww, kwt, ktt]) in springs {
        di[node][0][0] += kww;
        di[node][0][1] += kwt;
        di[node][1][0] += kwt;
        di[node][1][1] += ktt;
    }
    let mut rhs = vec![[c(0.0); 2]; n];
    rhs[load_node][0] = c(1.0);
    block_tridiagonal(&lo, &di, &up, &rhs)
}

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

/// Relative difference |a − b| / |b|.
pub fn rel(a: C, b: C) -> f64 {
    (a - b).norm() / b.norm()
}
