//! Wheel–rail FE: a wheel with Hertz contact and contact loss rolling over a long
//! beam-element track, integrated directly in time.

use trackvib::Params;

use super::*;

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
    fe_wheels(
        p,
        v,
        wheel,
        rough,
        &[0.0],
        nb,
        ne,
        dt,
        x_start,
        t_end,
        out_every,
        defect,
        None,
        None,
    )
    .into_iter()
    .map(|(t, w, _)| (t, w[0].0, w[0].1, w[0].2, w[0].3))
    .collect()
}

/// One wheel at one output step: x, F, z, w under the wheel.
pub type WheelSample = (f64, f64, f64, f64);

/// [`fe_wheel_rail`] with several equal wheels, `behind[a]` m behind the first (0 for the
/// first), on the same roughness (wheel a at distance travelled s sees `rough(s − behind[a])`).
/// The contact forces of one step are coupled through the rail (each wheel's compliance to
/// every wheel's force, from one solve per wheel): solved by Gauss–Seidel sweeps of the
/// per-wheel bisection until no force changes by more than 1e-9 of the load. Returns, per
/// output step, t, per wheel (x, F, z, w under the wheel) and the vertical pad force at support
/// `probe` (support n at n·d from the left end; NaN without a probe).
#[allow(clippy::too_many_arguments)]
pub fn fe_wheels(
    p: &Params,
    v: f64,
    wheel: (f64, f64, f64),
    rough: &dyn Fn(f64) -> f64,
    behind: &[f64],
    nb: usize,
    ne: usize,
    dt: f64,
    x_start: f64,
    t_end: f64,
    out_every: usize,
    defect: Option<(usize, &Params)>,
    car: Option<&FeCar>,
    probe: Option<usize>,
) -> Vec<(f64, Vec<WheelSample>, f64)> {
    assert!(p.eta_rail == 0.0 && p.eta_kr == 0.0 && p.eta_kb == 0.0 && p.ks.is_finite());
    let (mass, load, c_h) = wheel;
    let h = p.d / ne as f64;
    let nel = nb * ne;
    let nn = nel + 1;
    let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
    let (ke, me) = rail_element(p, h);
    let el_alpha = absorbing_zones(nel, h);
    // Every wheel stays at least a bay clear of the absorbing zones (0.2 of the length at
    // each end): inside one, its damping changes the force the reference stands for.
    let (len, zone) = (nel as f64 * h, 0.2 * nel as f64 * h);
    for b in behind {
        let (first, last) = (x_start - b, x_start - b + v * t_end);
        assert!(
            first >= zone + p.d && last <= len - zone - p.d,
            "a wheel rolls within a bay of an absorbing zone: {first:.2} … {last:.2} m on {len:.2} m"
        );
    }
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
    // Static equilibrium under the loads at x_start − behind.
    let nw = behind.len();
    let mut u = vec![[0.0; 2]; nn];
    for b in behind {
        let (e0, xi0) = shape(x_start - b);
        u[e0][0] += load * (1.0 - xi0);
        u[e0 + 1][0] += load * xi0;
    }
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
    let mut z: Vec<f64> = behind
        .iter()
        .map(|b| delta0 + w_at(&u, shape(x_start - b)) - rough(-b))
        .collect();
    let (mut zv, mut za) = (vec![0.0; nw], vec![0.0; nw]);
    // A car: its Newmark matrix K̂ = K + a0 M + a1 C inverted once, its state from rest.
    assert!(car.is_none() || nw == 4, "a car has four wheels");
    let z0 = z.clone();
    let car_step = car.map(|fe| {
        let mut kh = [[0.0; 10]; 10];
        for i in 0..10 {
            for j in 0..10 {
                kh[i][j] = fe.k[i][j] + a1 * fe.c[i][j] + if i == j { a0 * fe.m[i] } else { 0.0 };
            }
        }
        (invert10(kh), fe)
    });
    let (mut cq, mut cv, mut ca) = ([0.0; 10], [0.0; 10], [0.0; 10]);
    let pad0 = probe.map_or(f64::NAN, |si| p.kr * (u[supports[si]][0] - us[si][1]));
    let mut out = vec![(
        0.0,
        behind
            .iter()
            .zip(&z)
            .map(|(b, z)| (x_start - b, load, *z, w_at(&u, shape(x_start - b))))
            .collect::<Vec<_>>(),
        pad0,
    )];
    let nsteps = (t_end / dt).round() as usize;
    let mut rhs = vec![[0.0; 2]; nn];
    let mut phi = vec![vec![[0.0; 2]; nn]; nw];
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
        let sh: Vec<(usize, f64)> = behind.iter().map(|b| shape(x_start - b + v * t)).collect();
        solve(&dynamic, &mut rhs);
        for (ph, s) in phi.iter_mut().zip(&sh) {
            for r in ph.iter_mut() {
                *r = [0.0; 2];
            }
            ph[s.0][0] = 1.0 - s.1;
            ph[s.0 + 1][0] = s.1;
            solve(&dynamic, ph);
        }
        // comp[a][b]: rail under wheel a per newton at wheel b.
        let comp: Vec<Vec<f64>> = sh
            .iter()
            .map(|s| phi.iter().map(|ph| w_at(ph, *s)).collect())
            .collect();
        let w_star: Vec<f64> = sh.iter().map(|s| w_at(&rhs, *s)).collect();
        // Wheel: M z̈ = P − F; Newmark gives z = z* − F/(a0 M). With a car: its Newmark step
        // K̂ q = R − B(F − P) (q from static equilibrium), so z_a = z0_a + q̂_a − Σ_b S_ab (F_b − P).
        type Step = (Vec<f64>, Vec<Vec<f64>>, Vec<f64>);
        let (z_star, sv, q_free): Step = match &car_step {
            None => (
                (0..nw)
                    .map(|a| z[a] + (4.0 / dt) * zv[a] / a0 + za[a] / a0 + load / (a0 * mass))
                    .collect(),
                (0..nw)
                    .map(|a| {
                        (0..nw)
                            .map(|b| if a == b { 1.0 / (a0 * mass) } else { 0.0 })
                            .collect()
                    })
                    .collect(),
                Vec::new(),
            ),
            Some((kinv, fe)) => {
                let mut r = [0.0; 10];
                for i in 0..10 {
                    r[i] = fe.m[i] * (a0 * cq[i] + (4.0 / dt) * cv[i] + ca[i]);
                    for j in 0..10 {
                        r[i] += fe.c[i][j] * (a1 * cq[j] + cv[j]);
                    }
                }
                let qf: Vec<f64> = (0..10)
                    .map(|i| (0..10).map(|j| kinv[i][j] * r[j]).sum())
                    .collect();
                let s_ab: Vec<Vec<f64>> = (0..nw)
                    .map(|a| (0..nw).map(|b| kinv[6 + a][6 + b]).collect())
                    .collect();
                let zs = (0..nw)
                    .map(|a| z0[a] + qf[6 + a] + (0..nw).map(|b| s_ab[a][b] * load).sum::<f64>())
                    .collect();
                (zs, s_ab, qf)
            }
        };
        let mut forces = vec![load; nw];
        for _sweep in 0..100 {
            let mut change = 0.0f64;
            for a in 0..nw {
                let r = rough(v * t - behind[a]);
                let others: f64 = (0..nw)
                    .filter(|b| *b != a)
                    .map(|b| comp[a][b] * forces[b])
                    .sum();
                let others_car: f64 = (0..nw)
                    .filter(|b| *b != a)
                    .map(|b| sv[a][b] * forces[b])
                    .sum();
                let cz = sv[a][a];
                let delta = |f: f64| {
                    z_star[a] - others_car - cz * f - (w_star[a] + others + comp[a][a] * f) + r
                };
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
                change = change.max((force - forces[a]).abs());
                forces[a] = force;
            }
            if nw == 1 || change <= 1e-9 * load {
                break;
            }
        }
        match &car_step {
            None => {
                for a in 0..nw {
                    let znew = z_star[a] - sv[a][a] * forces[a];
                    let zanew = a0 * (znew - z[a]) - (4.0 / dt) * zv[a] - za[a];
                    zv[a] += 0.5 * dt * (za[a] + zanew);
                    za[a] = zanew;
                    z[a] = znew;
                }
            }
            Some((kinv, _)) => {
                for i in 0..10 {
                    let qn = q_free[i]
                        - (0..nw)
                            .map(|b| kinv[i][6 + b] * (forces[b] - load))
                            .sum::<f64>();
                    let an = a0 * (qn - cq[i]) - (4.0 / dt) * cv[i] - ca[i];
                    cv[i] += 0.5 * dt * (ca[i] + an);
                    ca[i] = an;
                    cq[i] = qn;
                }
                for a in 0..nw {
                    z[a] = z0[a] + cq[6 + a];
                }
            }
        }
        for n in 0..nn {
            for k in 0..2 {
                let un = rhs[n][k] + (0..nw).map(|a| forces[a] * phi[a][n][k]).sum::<f64>();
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
            let each = (0..nw)
                .map(|a| {
                    (
                        x_start - behind[a] + v * t,
                        forces[a],
                        z[a],
                        w_at(&u, sh[a]),
                    )
                })
                .collect();
            // The pad's vertical force at support `probe`: kr (w − z) + cr (ẇ − ż), z the
            // sleeper's vertical dof (second of the five internal ones).
            let pad = probe.map_or(f64::NAN, |si| {
                let n = supports[si];
                p.kr * (u[n][0] - us[si][1]) + p.cr * (vel[n][0] - vs[si][1])
            });
            out.push((t, each, pad));
        }
    }
    out
}

/// A car above four wheels for [`fe_wheels`] (one rail: half the car): M (diagonal), C, K on
/// body z, β; bogie 1 z, β; bogie 2 z, β; wheelsets 1–4 (down positive, β lowering the
/// points behind a body's centre, positions measured backwards from the first wheel).
pub struct FeCar {
    pub m: [f64; 10],
    pub c: [[f64; 10]; 10],
    pub k: [[f64; 10]; 10],
}

/// The car's matrices as the Hessians of its spring energy ½Σk e² and damping function
/// ½Σc ė², each spring's compression e(q) written out (secondary: bogie centre minus the body
/// above it; primary: wheelset minus the bogie point above it), by the polarisation identity
/// (exact for quadratic forms).
pub fn fe_car(
    body: (f64, f64),
    bogie: (f64, f64),
    wheelset: f64,
    primary: (f64, f64),
    secondary: (f64, f64),
    bogie_half: f64,
    axle_half: f64,
) -> FeCar {
    let (lb, lt) = (bogie_half, axle_half);
    let springs = |q: &[f64; 10], k1: f64, k2: f64| -> f64 {
        let sec1 = q[2] - (q[0] - lb * q[1]);
        let sec2 = q[4] - (q[0] + lb * q[1]);
        let p = [
            q[6] - (q[2] - lt * q[3]),
            q[7] - (q[2] + lt * q[3]),
            q[8] - (q[4] - lt * q[5]),
            q[9] - (q[4] + lt * q[5]),
        ];
        0.5 * k2 * (sec1 * sec1 + sec2 * sec2) + 0.5 * k1 * p.iter().map(|e| e * e).sum::<f64>()
    };
    let hessian = |k1: f64, k2: f64| -> [[f64; 10]; 10] {
        let mut h = [[0.0; 10]; 10];
        let unit = |i: usize| {
            let mut q = [0.0; 10];
            q[i] = 1.0;
            q
        };
        for (i, row) in h.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                let mut both = unit(i);
                both[j] += 1.0;
                *v = springs(&both, k1, k2) - springs(&unit(i), k1, k2) - springs(&unit(j), k1, k2);
            }
        }
        h
    };
    let half = |x: f64| 0.5 * x;
    FeCar {
        m: [
            half(body.0),
            half(body.1),
            half(bogie.0),
            half(bogie.1),
            half(bogie.0),
            half(bogie.1),
            half(wheelset),
            half(wheelset),
            half(wheelset),
            half(wheelset),
        ],
        k: hessian(primary.0, secondary.0),
        c: hessian(primary.1, secondary.1),
    }
}

/// Inverse of a 10 × 10 matrix by Gauss–Jordan elimination with partial pivoting.
fn invert10(mut a: [[f64; 10]; 10]) -> [[f64; 10]; 10] {
    let mut inv = [[0.0; 10]; 10];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for col in 0..10 {
        let piv = (col..10)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap();
        a.swap(col, piv);
        inv.swap(col, piv);
        let d = a[col][col];
        for j in 0..10 {
            a[col][j] /= d;
            inv[col][j] /= d;
        }
        for r in 0..10 {
            if r != col {
                let f = a[r][col];
                for j in 0..10 {
                    a[r][j] -= f * a[col][j];
                    inv[r][j] -= f * inv[col][j];
                }
            }
        }
    }
    inv
}
