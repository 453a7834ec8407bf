//! Beam elements: Timoshenko rail elements (linear with reduced shear integration, exact
//! static), a block-tridiagonal solver, static deflections and receptances of long finite
//! tracks, and the real element and absorbing zones the time-stepping references share.

use num_complex::Complex64 as C;
use std::f64::consts::PI;
use trackvib::Params;

use super::*;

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

/// Linear Timoshenko rail element of length h (real, undamped): bending + one-point shear
/// stiffness, consistent mass, on (w1, θ1, w2, θ2).
pub(super) fn rail_element(p: &Params, h: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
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
pub(super) fn absorbing_zones(nel: usize, h: f64) -> Vec<f64> {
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
