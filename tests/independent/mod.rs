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

/// Element list of one support in the time domain, on dofs [w, θ, x, z, α, u, v] (rail w, θ
/// first): (strain vector, stiffness, damping). Kinematics of design.md. Hysteretic loss
/// factors have no time-domain form and are not supported here.
/// (strain as (dof, coefficient) pairs, stiffness, damping).
type SupportElement = (Vec<(usize, f64)>, f64, f64);

fn support_elements(p: &Params) -> Vec<SupportElement> {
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
type M7 = [[f64; 7]; 7];
fn support_matrices(p: &Params) -> (M7, M7, M7) {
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
fn condense(k7: &M7) -> ([[f64; 5]; 5], [[f64; 2]; 2]) {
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

/// Linear Timoshenko rail element of length h (real, undamped): bending + one-point shear
/// stiffness, consistent mass, on (w1, θ1, w2, θ2).
fn rail_element(p: &Params, h: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let (ei, kgs) = (p.E * p.I, p.kappa * p.G * p.S);
    let mut ke = [[0.0; 4]; 4];
    let bs = [-1.0 / h, -0.5, 1.0 / h, -0.5];
    for i in 0..4 {
        for j in 0..4 {
            ke[i][j] = kgs * h * bs[i] * bs[j];
        }
    }
    ke[1][1] += ei / h;
    ke[3][3] += ei / h;
    ke[1][3] -= ei / h;
    ke[3][1] -= ei / h;
    let mut me = [[0.0; 4]; 4];
    for (a, b, mass) in [(0usize, 2usize, p.m), (1, 3, p.rho * p.I)] {
        let m = mass * h / 6.0;
        me[a][a] = 2.0 * m;
        me[b][b] = 2.0 * m;
        me[a][b] = m;
        me[b][a] = m;
    }
    (ke, me)
}

/// Absorbing zones at both free ends of `nel` elements: mass-proportional damping α(x) M per
/// element, α rising quadratically to 3000 1/s over the outer fifth of the track.
fn absorbing_zones(nel: usize, h: f64) -> Vec<f64> {
    let len = nel as f64 * h;
    let zone = 0.2 * len;
    (0..nel)
        .map(|e| {
            let xm = (e as f64 + 0.5) * h;
            let s = (zone - xm.min(len - xm)).max(0.0) / zone;
            3000.0 * s * s
        })
        .collect()
}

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

/// A wheel (rigid mass `mass`, static load `load`, Hertz constant `c_h`) rolling at `v` over a
/// long finite track of linear Timoshenko elements on the discrete supports, integrated
/// directly in time: Newmark's average-acceleration rule for rail, supports and wheel, the
/// supports' five dofs condensed into the effective stiffness, the effective matrix
/// factorised once (block LU, 2×2 blocks). Each step solves the Hertz contact by bisection on
/// the force, with the rail's contact-point compliance from a second solve for the shape
/// vector (linear shape functions). Free ends with absorbing zones (as
/// [`fe_moving_harmonic`]). The system starts in static equilibrium under the load at
/// `x_start` (m from the left end, on `nb` bays); `rough(s)` is the roughness at distance s
/// travelled. Returns (t, x, F, wheel z, rail w under the wheel) every `out_every` steps.
#[allow(clippy::too_many_arguments)]
pub fn fe_wheel_rail(
    p: &Params,
    v: f64,
    wheel: (f64, f64, f64),
    rough: &dyn Fn(f64) -> f64,
    nb: usize,
    ne: usize,
    dt: f64,
    x_start: f64,
    t_end: f64,
    out_every: usize,
    defect: Option<(usize, &Params)>,
) -> Vec<(f64, f64, f64, f64, f64)> {
    assert!(p.eta_rail == 0.0 && p.eta_kr == 0.0 && p.eta_kb == 0.0 && p.ks.is_finite());
    let (mass, load, c_h) = wheel;
    let h = p.d / ne as f64;
    let nel = nb * ne;
    let nn = nel + 1;
    let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
    let (ke, me) = rail_element(p, h);
    let el_alpha = absorbing_zones(nel, h);
    // Support matrices on [w, θ, x, z, α, u, v], per support (one may be a defect).
    struct Sup {
        ks: [[f64; 7]; 7],
        cs: [[f64; 7]; 7],
        ms: [[f64; 7]; 7],
        keff: [[f64; 7]; 7],
        kii_inv: [[f64; 5]; 5],
        cond: [[f64; 2]; 2],
        kii_static: [[f64; 5]; 5],
        cond_static: [[f64; 2]; 2],
    }
    let make = |q: &Params| -> Sup {
        let (ks, cs, ms) = support_matrices(q);
        let mut keff = [[0.0; 7]; 7];
        for i in 0..7 {
            for j in 0..7 {
                keff[i][j] = ks[i][j] + a0 * ms[i][j] + a1 * cs[i][j];
            }
        }
        let (kii_inv, cond) = condense(&keff);
        let (kii_static, cond_static) = condense(&ks);
        Sup {
            ks,
            cs,
            ms,
            keff,
            kii_inv,
            cond,
            kii_static,
            cond_static,
        }
    };
    let normal = make(p);
    let odd = defect.map(|(_, q)| make(q));
    let sup_of = |si: usize| -> &Sup {
        match (&odd, defect) {
            (Some(o), Some((b, _))) if b == si => o,
            _ => &normal,
        }
    };
    let supports: Vec<usize> = (0..=nb).map(|b| b * ne).collect();
    // Block LU of a symmetric block-tridiagonal matrix (2×2 blocks), factorised once.
    type B = [[f64; 2]; 2];
    let mul = |a: &B, b: &B| -> B {
        let mut c = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
            }
        }
        c
    };
    let inv = |a: &B| -> B {
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        [
            [a[1][1] / det, -a[0][1] / det],
            [-a[1][0] / det, a[0][0] / det],
        ]
    };
    let mulv = |a: &B, v: [f64; 2]| {
        [
            a[0][0] * v[0] + a[0][1] * v[1],
            a[1][0] * v[0] + a[1][1] * v[1],
        ]
    };
    struct Lu {
        dinv: Vec<[[f64; 2]; 2]>,
        up: Vec<[[f64; 2]; 2]>,
        lo: Vec<[[f64; 2]; 2]>,
    }
    let factor = |mass_coef: f64, damp_coef: f64, statik: bool| -> Lu {
        let (mut di, mut up, mut lo) = (
            vec![[[0.0; 2]; 2]; nn],
            vec![[[0.0; 2]; 2]; nn],
            vec![[[0.0; 2]; 2]; nn],
        );
        for e in 0..nel {
            for r in 0..2 {
                for s in 0..2 {
                    let kk = |a: usize, b: usize| {
                        ke[a][b] + (mass_coef + damp_coef * el_alpha[e]) * me[a][b]
                    };
                    di[e][r][s] += kk(r, s);
                    up[e][r][s] += kk(r, s + 2);
                    lo[e + 1][r][s] += kk(r + 2, s);
                    di[e + 1][r][s] += kk(r + 2, s + 2);
                }
            }
        }
        for (si, &n) in supports.iter().enumerate() {
            let s7 = sup_of(si);
            let sup = if statik { &s7.cond_static } else { &s7.cond };
            for r in 0..2 {
                for s in 0..2 {
                    di[n][r][s] += sup[r][s];
                }
            }
        }
        // D'_0 = D_0, D'_i = D_i − L_i D'_{i−1}⁻¹ U_{i−1}.
        let mut dinv = vec![[[0.0; 2]; 2]; nn];
        dinv[0] = inv(&di[0]);
        for i in 1..nn {
            let t = mul(&mul(&lo[i], &dinv[i - 1]), &up[i - 1]);
            let mut d = di[i];
            for r in 0..2 {
                for s in 0..2 {
                    d[r][s] -= t[r][s];
                }
            }
            dinv[i] = inv(&d);
        }
        Lu { dinv, up, lo }
    };
    let solve = |lu: &Lu, rhs: &mut Vec<[f64; 2]>| {
        for i in 1..nn {
            let y = mulv(&mul(&lu.lo[i], &lu.dinv[i - 1]), rhs[i - 1]);
            rhs[i] = [rhs[i][0] - y[0], rhs[i][1] - y[1]];
        }
        rhs[nn - 1] = mulv(&lu.dinv[nn - 1], rhs[nn - 1]);
        for i in (0..nn - 1).rev() {
            let y = mulv(&lu.up[i], rhs[i + 1]);
            rhs[i] = mulv(&lu.dinv[i], [rhs[i][0] - y[0], rhs[i][1] - y[1]]);
        }
    };
    let dynamic = factor(a0, a1, false);
    let statik = factor(0.0, 0.0, true);
    let shape = |xl: f64| -> (usize, f64) {
        let e = ((xl / h).floor() as usize).min(nel - 1);
        (e, xl / h - e as f64)
    };
    // Static equilibrium under the load at x_start.
    let (e0, xi0) = shape(x_start);
    let mut u = vec![[0.0; 2]; nn];
    u[e0][0] += load * (1.0 - xi0);
    u[e0 + 1][0] += load * xi0;
    solve(&statik, &mut u);
    let internal =
        |kinv: &[[f64; 5]; 5], k7: &[[f64; 7]; 7], rail: [f64; 2], ri: [f64; 5]| -> [f64; 5] {
            let mut r = ri;
            for i in 0..5 {
                r[i] -= k7[i + 2][0] * rail[0] + k7[i + 2][1] * rail[1];
            }
            let mut out = [0.0; 5];
            for i in 0..5 {
                for j in 0..5 {
                    out[i] += kinv[i][j] * r[j];
                }
            }
            out
        };
    let ns = supports.len();
    let mut us: Vec<[f64; 5]> = supports
        .iter()
        .enumerate()
        .map(|(si, &n)| internal(&sup_of(si).kii_static, &sup_of(si).ks, u[n], [0.0; 5]))
        .collect();
    let (mut vel, mut acc) = (vec![[0.0; 2]; nn], vec![[0.0; 2]; nn]);
    let (mut vs, mut as_) = (vec![[0.0; 5]; ns], vec![[0.0; 5]; ns]);
    let w_at = |u: &[[f64; 2]], (e, xi): (usize, f64)| u[e][0] * (1.0 - xi) + u[e + 1][0] * xi;
    let delta0 = (load / c_h).powf(2.0 / 3.0);
    let mut z = delta0 + w_at(&u, (e0, xi0)) - rough(0.0);
    let (mut zv, mut za) = (0.0, 0.0);
    let mut out = vec![(0.0, x_start, load, z, w_at(&u, (e0, xi0)))];
    let nsteps = (t_end / dt).round() as usize;
    let mut rhs = vec![[0.0; 2]; nn];
    let mut phi = vec![[0.0; 2]; nn];
    let mut ri_all = vec![[0.0; 5]; ns];
    for step in 1..=nsteps {
        let t = step as f64 * dt;
        for r in rhs.iter_mut() {
            *r = [0.0; 2];
        }
        for e in 0..nel {
            let q = [u[e][0], u[e][1], u[e + 1][0], u[e + 1][1]];
            let qv = [vel[e][0], vel[e][1], vel[e + 1][0], vel[e + 1][1]];
            let qa = [acc[e][0], acc[e][1], acc[e + 1][0], acc[e + 1][1]];
            for a in 0..4 {
                let mut sum = 0.0;
                for b in 0..4 {
                    sum += (q[b] * a0
                        + qv[b] * (4.0 / dt)
                        + qa[b]
                        + (q[b] * a1 + qv[b]) * el_alpha[e])
                        * me[a][b];
                }
                rhs[e + a / 2][a % 2] += sum;
            }
        }
        for (si, &n) in supports.iter().enumerate() {
            let sp = sup_of(si);
            let fu = [
                u[n][0], u[n][1], us[si][0], us[si][1], us[si][2], us[si][3], us[si][4],
            ];
            let fv = [
                vel[n][0], vel[n][1], vs[si][0], vs[si][1], vs[si][2], vs[si][3], vs[si][4],
            ];
            let fa = [
                acc[n][0], acc[n][1], as_[si][0], as_[si][1], as_[si][2], as_[si][3], as_[si][4],
            ];
            let mut r7 = [0.0; 7];
            for i in 0..7 {
                for j in 0..7 {
                    r7[i] += (fu[j] * a0 + fv[j] * (4.0 / dt) + fa[j]) * sp.ms[i][j]
                        + (fu[j] * a1 + fv[j]) * sp.cs[i][j];
                }
            }
            let ri = [r7[2], r7[3], r7[4], r7[5], r7[6]];
            for r in 0..2 {
                rhs[n][r] += r7[r];
                for i in 0..5 {
                    for j in 0..5 {
                        rhs[n][r] -= sp.keff[r][i + 2] * sp.kii_inv[i][j] * ri[j];
                    }
                }
            }
            ri_all[si] = ri;
        }
        let xl = x_start + v * t;
        let sh = shape(xl);
        solve(&dynamic, &mut rhs);
        for r in phi.iter_mut() {
            *r = [0.0; 2];
        }
        phi[sh.0][0] = 1.0 - sh.1;
        phi[sh.0 + 1][0] = sh.1;
        solve(&dynamic, &mut phi);
        let (w_star, comp) = (w_at(&rhs, sh), w_at(&phi, sh));
        // Wheel: M z̈ = P − F; Newmark gives z = z* − F/(a0 M).
        let z_star = z + (4.0 / dt) * zv / a0 + za / a0 + load / (a0 * mass);
        let cz = 1.0 / (a0 * mass);
        let r = rough(v * t);
        let delta = |f: f64| z_star - cz * f - (w_star + comp * f) + r;
        // F = C_H δ(F)₊^{3/2}: the right side falls as F grows; bisection on [0, F_hi].
        let gap = |f: f64| f - c_h * delta(f).max(0.0).powf(1.5);
        let (mut lo, mut hi) = (0.0, 1e3 * load);
        let force = if gap(0.0) >= 0.0 {
            0.0
        } else {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if gap(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let znew = z_star - cz * force;
        let zanew = a0 * (znew - z) - (4.0 / dt) * zv - za;
        zv += 0.5 * dt * (za + zanew);
        za = zanew;
        z = znew;
        for n in 0..nn {
            for k in 0..2 {
                let un = rhs[n][k] + force * phi[n][k];
                let an = (un - u[n][k]) * a0 - vel[n][k] * (4.0 / dt) - acc[n][k];
                vel[n][k] += (acc[n][k] + an) * (dt / 2.0);
                acc[n][k] = an;
                u[n][k] = un;
            }
        }
        for (si, &n) in supports.iter().enumerate() {
            let sp = sup_of(si);
            let val = internal(&sp.kii_inv, &sp.keff, u[n], ri_all[si]);
            for i in 0..5 {
                let an = (val[i] - us[si][i]) * a0 - vs[si][i] * (4.0 / dt) - as_[si][i];
                vs[si][i] += (as_[si][i] + an) * (dt / 2.0);
                as_[si][i] = an;
                us[si][i] = val[i];
            }
        }
        if step % out_every == 0 {
            out.push((t, xl, force, z, w_at(&u, sh)));
        }
    }
    out
}

/// Static rail deflection per unit load at x (m from a sleeper, 0 ≤ x < d) of the periodic
/// track, from exact static beam elements on `2·side + 1` bays of support springs.
pub fn static_deflection(p: &Params, x: f64, side: usize) -> C {
    let s = section(p, 0.0);
    let ks = support_stiffness(p, 0.0);
    let (mut elems, mut springs, mut load) = (Vec::new(), Vec::new(), 0);
    for b in 0..(2 * side + 1) {
        springs.push((elems.len(), ks));
        if b == side && x > 0.0 {
            elems.push(static_element(&s, x));
            load = elems.len();
            elems.push(static_element(&s, p.d - x));
        } else {
            if b == side {
                load = elems.len();
            }
            elems.push(static_element(&s, p.d));
        }
    }
    springs.push((elems.len(), ks));
    solve_beam(&elems, &springs, load)[load][0]
}

/// Receptances of a long finite track of linear Timoshenko elements (2·side + 1 bays of
/// `ne` elements, free ends) with support `spring(b)` at bay b's sleeper: rail w at the load
/// node (bay `side`'s sleeper + `load_offset` elements) + each of `recv` (in elements).
pub fn fe_receptances(
    p: &Params,
    f: f64,
    ne: usize,
    side: usize,
    load_offset: usize,
    recv: &[i64],
    spring: &dyn Fn(usize) -> [C; 3],
) -> Vec<C> {
    let h = p.d / ne as f64;
    let s = section(p, f);
    let el = linear_element(&s, h, 2.0 * PI * f);
    let bays = 2 * side + 1;
    let elems = vec![el; bays * ne];
    let springs: Vec<(usize, [C; 3])> = (0..=bays).map(|b| (b * ne, spring(b))).collect();
    let load = side * ne + load_offset;
    let u = solve_beam(&elems, &springs, load);
    recv.iter()
        .map(|&r| u[(load as i64 + r) as usize][0])
        .collect()
}
