//! The time stepping ([`run`]): per step the convolutions of the past forces with the kernels
//! (own and pair), the defects' part, the contact solved exactly for each wheel, and the
//! wheels' or the cars' dynamics advanced.

use super::setup::Setup;
use super::train::Train;
use crate::time::defect_path::DefectPath;
use crate::time::kernel::blocks::{dot, Blocks};
use crate::time::kernel::read::{Lags, Rows, HALF_BAND};
use crate::time::kernel::Kernel;
use crate::wheel_rail::vehicle::VehicleState;
use crate::wheel_rail::wheel::{hertz, solve_contact, WheelState};

/// The time series of one run with one kernel window.
#[derive(Clone)]
pub(super) struct Run {
    pub(super) force: Vec<f64>,
    pub(super) wheel: Vec<f64>,
    pub(super) rail: Vec<f64>,
}

/// Rolls the wheels of `train` (one for a single wheel) over their roughness `r[a]` (one
/// sample per step).
pub(super) fn run(
    k: &Kernel,
    setup: &Setup,
    train: &Train,
    r: &[Vec<f64>],
    steps: usize,
    mut defects: Option<DefectPath>,
) -> (Vec<Run>, Vec<Vec<[f64; 2]>>) {
    let wh = &setup.wheel;
    let p = wh.load;
    let n_rec = k.x.len() as i64;
    let dt = k.dt;
    let (alpha, comp) = (&k.alpha[0], &k.compliance[0]);
    let lags = k.lags;
    // The far lags a block of bays ahead (see `Blocks`), from `Lags::k1` on every second one
    // (see `Lags`).
    let blocks = Blocks::new(lags, n_rec as usize);
    let plan = Lags::new(k);
    let rev = plan.rows(&k.g[0], dt, Some(&k.shear[0]));
    let pair_rev: Vec<Rows> = train
        .kernels
        .iter()
        .map(|pk| plan.rows(&pk.g, dt, None))
        .collect();
    // Lag 0 of a pair and its static correction act on the source's previous force: a wave
    // needs longer than a step to cross the distance between two wheels.
    let pair_now: Vec<Vec<f64>> = train
        .kernels
        .iter()
        .map(|pk| {
            pk.g.iter()
                .zip(&pk.c)
                .map(|(row, c)| 0.5 * row[0] * dt + c)
                .collect()
        })
        .collect();
    let w = train.behind.len();
    let rough = |a: usize, n: usize| r[a][n];
    let mut hist = vec![vec![0.0; lags + steps]; w];
    // The filtered history's even and odd entries apart (`phases[a][p][j]`: entry 2j + p of
    // `hist[a]` filtered, see `Lags`): the coarse lags' windows are contiguous in one of them.
    let mut phases = vec![
        [
            vec![0.0; (lags + steps).div_ceil(2)],
            vec![0.0; (lags + steps) / 2]
        ];
        w
    ];
    // The head rows' entries before `split` are far (lags from Q·N on), the rest near.
    let split = if blocks.q > 0 {
        plan.head + 1 - blocks.len
    } else {
        0
    };
    // The head rows start `skip` lags short of the memory.
    let skip = lags - plan.head;
    let tail = plan.tail();
    let mut far = vec![vec![0.0; blocks.len]; w];
    let at = |a: usize, n: usize| {
        (k.first as i64 + n as i64 - train.behind[a] as i64).rem_euclid(n_rec) as usize
    };
    // Steady deflection under wheel a from all the wheels' static loads moving at V.
    let track_static = |a: usize, n: usize| {
        let i = at(a, n);
        let mut c = comp[i];
        for kb in train.pair[a].iter().flatten() {
            c += train.kernels[*kb].compliance[i];
        }
        p * c
    };
    // The defects' part of the steady state at the start under each wheel (F = P so far).
    let d0: Vec<f64> = match defects.as_mut().map(|d| d.predict(0, &vec![p; w])) {
        Some(d) => (0..w).map(|a| d.known[a] + d.inst[a] * p).collect(),
        None => vec![0.0; w],
    };
    let mut out = Vec::with_capacity(w);
    let mut v0 = Vec::with_capacity(w);
    let mut z_static = Vec::with_capacity(w);
    for (a, &d0) in d0.iter().enumerate() {
        let zs = wh.static_compression() + track_static(a, 0) + d0 - rough(a, 0);
        // Start at rest relative to the contact: the wheel follows the steady rail and roughness.
        v0.push(if steps > 1 {
            ((track_static(a, 1) - rough(a, 1)) - (track_static(a, 0) - rough(a, 0))) / dt
        } else {
            0.0
        });
        z_static.push(zs);
        let mut run = Run {
            force: Vec::with_capacity(steps),
            wheel: Vec::with_capacity(steps),
            rail: Vec::with_capacity(steps),
        };
        run.force.push(p);
        run.wheel.push(zs);
        run.rail.push(track_static(a, 0) + d0);
        out.push(run);
    }
    // The wheels' own dynamics: lone wheels (mass and modes each), or the cars above them.
    let mut carriage = match &setup.vehicle {
        None => Carriage::Wheels(v0.iter().map(|v| WheelState::new(wh, dt, *v)).collect()),
        Some(v) => Carriage::Cars(VehicleState::new(v, dt, &v0)),
    };
    let mut bodies: Vec<Vec<[f64; 2]>> = match &carriage {
        Carriage::Cars(c) => (0..w / 4).map(|car| vec![c.body(car).into()]).collect(),
        Carriage::Wheels(_) => Vec::new(),
    };
    if let Some(d) = defects.as_mut() {
        d.push(0, &vec![p; w], &vec![p; w]);
    }
    for n in 1..steps {
        let t = (n - 1) % blocks.len;
        if t == 0 && blocks.q > 0 {
            // Each receiver's row once for the block's bays: its own and its pairs' far lags.
            for (a, far) in far.iter_mut().enumerate() {
                far.fill(0.0);
                for r in 0..n_rec as usize {
                    let i = at(a, n + r);
                    let starts = blocks.starts(n + r);
                    let mut add = |row: &Rows, b: usize| {
                        let head = blocks
                            .dots(&row.head[i][..split], starts.map(|m| &hist[b][m + skip..]));
                        let (coarse, tail) = match plan.coarse() {
                            0 => ([0.0; 4], [0.0; 4]),
                            _ => (
                                blocks.dots(
                                    &row.coarse[i],
                                    starts.map(|m| plan.window(&phases[b], m)),
                                ),
                                blocks.dots(&row.tail[i], starts.map(|m| &hist[b][m..])),
                            ),
                        };
                        for q in 0..4 {
                            far[r + q * n_rec as usize] += head[q] + (coarse[q] + tail[q]);
                        }
                    };
                    add(&rev, a);
                    for (b, kb) in train.pair[a].iter().enumerate() {
                        if let Some(kb) = kb {
                            add(&pair_rev[*kb], b);
                        }
                    }
                }
            }
        }
        // A row's lags summed at this step: the near ones (all without blocks, then with the
        // coarse ones and the tail too).
        let near = |row: &Rows, i: usize, b: usize| -> f64 {
            let head = dot(&row.head[i][split..], &hist[b][n + skip + split..n + lags]);
            if blocks.q > 0 || plan.coarse() == 0 {
                head
            } else {
                head + (dot(&row.coarse[i], plan.window(&phases[b], n))
                    + dot(&row.tail[i], &hist[b][n..n + tail]))
            }
        };
        // The other wheels' part, from their past forces (before any wheel's step n).
        let cross: Vec<f64> = (0..w)
            .map(|a| {
                let i = at(a, n);
                let mut sum = 0.0;
                for (b, kb) in train.pair[a].iter().enumerate() {
                    if let Some(kb) = kb {
                        sum +=
                            near(&pair_rev[*kb], i, b) + pair_now[*kb][i] * hist[b][lags + n - 1];
                    }
                }
                sum
            })
            .collect();
        // The rail under each wheel before its force of this step (known part).
        let mut w_star = Vec::with_capacity(w);
        // Per wheel: the rail's instantaneous compliance α_i and the defects' part.
        let mut parts = Vec::with_capacity(w);
        let pred = defects.as_mut().map(|d| {
            let prev: Vec<f64> = (0..w).map(|b| p + hist[b][lags + n - 1]).collect();
            d.predict(n, &prev)
        });
        for a in 0..w {
            let i = at(a, n);
            // Past deviations f_{n−L} … f_{n−1} sit at hist[n .. n + L); the far lags' part
            // (own and pairs) from the block's start.
            let conv = far[a][t] + near(&rev, i, a);
            // Defects: displacement from the past total forces, the instantaneous compliance;
            // the other wheels' forces of this step act through it with their previous ones
            // (as the pair kernels' lag 0; a wave needs longer than a step between wheels, and
            // dropping these terms moved two wheels 2.4 m apart by 1.2e-5 of their force).
            let (dk, da) = pred
                .as_ref()
                .map_or((0.0, 0.0), |d| (d.known[a], d.inst[a]));
            w_star.push(track_static(a, n) + conv + dk + da * p + cross[a]);
            parts.push((alpha[i], da));
        }
        let contact = |a: usize, z: f64, cw: f64| -> f64 {
            let delta_star = z_static[a] + z - w_star[a] + rough(a, n);
            let c = cw + parts[a].0 + parts[a].1;
            hertz(wh.c_h, solve_contact(delta_star, c, wh.c_h, p))
        };
        let forces: Vec<f64> = match &mut carriage {
            Carriage::Wheels(wheels) => (0..w)
                .map(|a| {
                    let (z_star, cw) = wheels[a].predict();
                    let force = contact(a, z_star, cw);
                    wheels[a].advance(force - p);
                    force
                })
                .collect(),
            Carriage::Cars(cars) => {
                // A car's wheels (coupled cars: the train's) pull on each other within a step
                // through the suspension (c_ab, tiny but kept): Gauss–Seidel sweeps until no
                // force moves by 1e-12 P.
                let pred: Vec<(f64, Vec<f64>)> = (0..w).map(|a| cars.predict(a)).collect();
                let group = cars.group_size();
                let mut f: Vec<f64> = (0..w).map(|a| hist[a][lags + n - 1]).collect();
                for _ in 0..20 {
                    let mut change = 0.0f64;
                    for a in 0..w {
                        let (z0, c) = &pred[a];
                        let first = group * (a / group);
                        let others: f64 = (0..group)
                            .filter(|b| first + b != a)
                            .map(|b| c[b] * f[first + b])
                            .sum();
                        let new = contact(a, z0 - others, c[a % group]) - p;
                        change = change.max((new - f[a]).abs());
                        f[a] = new;
                    }
                    if change <= 1e-12 * p {
                        break;
                    }
                }
                cars.advance(&f);
                for (car, b) in bodies.iter_mut().enumerate() {
                    b.push(cars.body(car).into());
                }
                f.iter().map(|x| x + p).collect()
            }
        };
        if let Some(d) = defects.as_mut() {
            // The forces leaving the defects' window: f_{n−L} at hist[n] (0 before t = 0).
            let old: Vec<f64> = (0..w).map(|a| p + hist[a][n]).collect();
            d.push(n, &forces, &old);
        }
        for a in 0..w {
            let force = forces[a];
            let f = force - p;
            hist[a][lags + n] = f;
            if plan.coarse() > 0 {
                // The filtered history as far as it is known (zero before, where the
                // history is; lags > 4 BLEND > 2 HALF_BAND).
                let j = lags + n - HALF_BAND;
                phases[a][j % 2][j / 2] = plan.smooth(&hist[a], j);
            }
            out[a].force.push(force);
            out[a].wheel.push(z_static[a] + carriage.displacement(a));
            out[a].rail.push(w_star[a] + (parts[a].0 + parts[a].1) * f);
        }
    }
    (out, bodies)
}

/// The wheels' own dynamics in [`run`].
pub(super) enum Carriage {
    Wheels(Vec<WheelState>),
    Cars(VehicleState),
}

impl Carriage {
    pub(super) fn displacement(&self, a: usize) -> f64 {
        match self {
            Carriage::Wheels(w) => w[a].displacement(),
            Carriage::Cars(c) => c.displacement(a),
        }
    }
}
