//! A contact's own kernel: the checks, the plan of its steps (the work limit), the receivers
//! of one bay, the sums over the lines, the shear step, α and the static compliance.

use super::read::CoarseLags;
use super::shear_step::shear_step_taps;
use super::sums::{path_entry, path_sums, Short, Target, Weights};
use super::thinned::Thinned;
use super::*;
use crate::time::green::{check_band, Partition, Plan, Spectrum};
use crate::time::moving::receptance::rail_transfer_exact;
use crate::time::samples::check_speed;
use crate::track::periodic::{split, Frequency};

/// [`moving_kernel`] and the plan it was built on (the interaction's defects reuse its solved
/// spectrum).
///
/// `alone` = Some(steps): the band (and with it the time step) scaled by s = `steps.scale` ≤ 1
/// and no separate error window (both window entries of the kernel are that band, the second
/// costs nothing): the interaction's run (s = 1) and the consistent coarser one its error figure compares with
/// (s = [`crate::time::green::NARROW`]).
pub(crate) fn kernel_and_plan(
    p: &Params,
    v: f64,
    x0: f64,
    memory: f64,
    f_band: f64,
    alone: Option<Steps>,
) -> Result<(Kernel, Plan), Error> {
    let Steps {
        refine,
        widen,
        contact,
        nodes,
        coarse,
        ..
    } = alone.unwrap_or_default();
    let alone = alone.map(|s| s.scale);
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    check_speed(v)?;
    check_band(f_band)?;
    if !(memory.is_finite() && (0.01..=2.0).contains(&memory)) {
        return Err(Error::input(
            "memory",
            format!("{memory} s must be in [0.01, 2] s (the time over which the track's Green's function decays)"),
        ));
    }
    crate::grid::check_positions(&[x0], "x0")?;
    let base = Window::for_load(f_band, v, p.d, memory);
    // Period P of the sampled g: T + max(T/4, 30 ms), T the memory. The lines alias g(t + P)
    // onto the lags t ≤ T; that part of g lies at least 30 ms beyond the memory's own cut,
    // so it is smaller than what the truncation leaves out (reported as `tail`; the standard
    // track's g halves every ~20 ms there: tail 6.7e-3, 2.5e-3, 1.2e-3, 5.8e-4, 2.8e-4 at
    // T = 0.04 … 0.12 s at 80 m/s). At the default 0.12 s that is 0.15 s, 17 % fewer lines
    // than the 1.5 T before.
    let window = Window {
        df: 1.0 / (memory + (0.25 * memory).max(0.03)),
        ..base
    };
    // The widening, from the full band (the same for the error figure's narrowed run): at most
    // where the rail's transfer is exact, and at most 0.7 of the step's Nyquist frequency.
    let mut reach = widen.max(1.0);
    while reach > 1.0 && !rail_transfer_exact(p, reach * window.f_stop) {
        reach = (reach * 0.95).max(1.0);
    }
    let full = window;
    let window = alone.map_or(window, |s| window.narrowed(s));
    // Steps of 1/(2 f_stop · r), r = STEP_REFINE where the work allows (at least 1): a force
    // linear over a step and the cubic quadrature of the shear step (`shear_step_taps`) carry
    // O((ω dt)²) and O((ω dt)⁴) errors, 1.6 rad at 2 kHz with r = 1. The work (receivers ×
    // lags × lines) is that of the full band, so that both runs have the same r and widening.
    let plan_steps = |r: f64, win: &Window| {
        let x = reach.min(WIDEN_NYQUIST * r).max(1.0);
        // Force a periodic partition (per_bay) for every V > 0, however slow.
        let part = Partition::new(win.dt_max() / r, v, p.d, usize::MAX / 4);
        let lags = (memory / part.dt).floor() as usize;
        let receivers = part.per_bay.unwrap_or(1);
        let cycles = wide_cycles(receivers, part.dt);
        // Receivers × lags × lines: the base band over the memory, the widening's part over
        // its cycles.
        let base = (win.f_stop / win.df).ceil();
        let extra = ((x - 1.0) * win.f_stop / win.df).ceil();
        let wide_lags = (cycles * receivers).min(lags + 1);
        let work = receivers as f64 * ((lags + 1) as f64 * base + wide_lags as f64 * extra);
        (part, lags, receivers, work, x, cycles)
    };
    let mut r = refine;
    for _ in 0..8 {
        let work = plan_steps(r, &full).3;
        if work <= MAX_KERNEL_WORK || r <= 1.0 {
            break;
        }
        // The work grows as r².
        r = (r * (MAX_KERNEL_WORK / work).sqrt() * 0.98).max(1.0);
    }
    let (part, lags, receivers, work, x, cycles) = plan_steps(r, &window);
    if plan_steps(r, &full).3 > MAX_KERNEL_WORK {
        return Err(Error::input(
            "speed",
            format!(
                "at V = {v} m/s the wheel crosses a bay in {receivers} steps of {:.3e} s: the kernel needs {work:.2e} operations (at most {MAX_KERNEL_WORK:.0e}); raise the speed, lower --band or --memory",
                part.dt
            ),
        ));
    }
    let base = window;
    let window = window.narrowed(x);
    let short = (x > 1.0).then_some(Short { base, cycles });
    let plan = Plan::new(p, window)?;
    let (spectrum, narrow) = (&plan.spectrum, plan.narrow);
    let dt = part.dt;
    // Receivers by local position from the sleeper, l_s = r0' + s·ds, s < N, r0' = r0 mod ds:
    // all in one bay; step n is at receiver (first + n) mod N.
    let ds = v * dt;
    let (_, r0) = split(x0, p.d);
    let (rstart, first) = if v > 0.0 {
        let s = (r0 / ds + 1e-9).floor();
        (r0 - s * ds, s as usize % receivers)
    } else {
        (r0, 0)
    };
    let locals: Vec<f64> = (0..receivers).map(|s| rstart + s as f64 * ds).collect();
    let narrow = if alone.is_some() { window } else { narrow };
    let wins = [window, narrow];
    let thin = if v > 0.0 {
        Thinned::every(nodes, ds)
    } else {
        1
    };
    let read = if coarse && v > 0.0 {
        CoarseLags::new(receivers, dt, lags, base.f_stop)
    } else {
        CoarseLags::none(lags)
    };
    let (g, hxx) = kernel_matrix(spectrum, &wins, &locals, part, read, v > 0.0, short, thin);
    // The shear step taken out of the band limit and put back exactly (`shear_step_taps`).
    let decay = SHEAR_STEP_DECAY.max(40.0 / memory);
    let y_inf = crate::track::rail::shear_step(p);
    let cubic = contact * y_inf * dt <= STIFF_CONTACT;
    let taps = |win: &Window| shear_step_taps(spectrum, win, y_inf, decay, dt, lags, cubic);
    let full = taps(&wins[0]);
    // The interaction's kernels carry one window twice (`alone`).
    let other = if wins[1] == wins[0] {
        full.clone()
    } else {
        taps(&wins[1])
    };
    let (lag0, shear) = ([full.0, other.0], [full.1, other.1]);
    let q0 = Frequency::new(p, 0.0)?;
    let (mut alpha, mut compliance) = (vec![vec![]; 2], vec![vec![]; 2]);
    let weighs = read.multipliers();
    for w in 0..2 {
        for (i, &xi) in locals.iter().enumerate() {
            let c = q0.driving_point(xi)?.re - hxx[w][i];
            let a = 0.5 * g[w][i][0] * dt + c + lag0[w];
            alpha[w].push(a);
            // As the stepping weighs the lags (every one unless built for the coarse lags).
            let sum: f64 = g[w][i][1..]
                .iter()
                .zip(&shear[w][1..])
                .enumerate()
                .map(|(j, (g, s))| (g * dt + s) * weighs[j + 1])
                .sum();
            compliance[w].push(sum + a);
        }
    }
    let x = locals;
    let peak = g[0].iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    let from = lags - lags / 10;
    let last = g[0]
        .iter()
        .flat_map(|r| &r[from..])
        .fold(0.0f64, |a, b| a.max(b.abs()));
    if !(peak.is_finite() && alpha.iter().flatten().all(|a| a.is_finite() && *a > 0.0)) {
        return Err(Error::param(
            "model",
            "the track's Green's function is not bounded and decaying (an undamped resonance?)",
        ));
    }
    let kernel = Kernel {
        dt,
        x,
        first,
        lags,
        g,
        shear,
        alpha,
        compliance,
        tail: if peak > 0.0 { last / peak } else { 0.0 },
        window,
        base: short.map_or(window, |sh| sh.base),
        read,
    };
    Ok((kernel, plan))
}

/// G_ij = Σ_k w_k Re[H_k(x_i, x_i − V t_j) e^{iΩ_k t_j}] for receivers at the local positions
/// l_i (one bay, step ds apart), per window, and Σ_j c_j g_W(l_i, l_i, t_j) dt (trapezoid,
/// c_0 = ½) of the stationary driving point, for the lag-0 correction.
///
/// With the source s = (i − j) mod N steps along the bay and m bays back, j = i − s + mN, so
/// H_k e^{iΩ_k t_j} = [ρ_k(s) e^{−iΩ_k s dt}] · [R_k e^{iΩ_k N dt}]^m · [a_k(i) e^{iΩ_k i dt}]
/// (ρ the left row, R = R_L⁻¹ the bay step, a the left amplitude, [`Frequency::left_row`]):
/// for each m one real matrix product (sources × receivers) over the lines, rows and
/// amplitudes computed once per line. For a standing load (`moving` false) the source stays
/// at the receiver: N = 1 and the cycle is one step without a bay step.
#[allow(clippy::too_many_arguments)]
fn kernel_matrix(
    spectrum: &Spectrum,
    wins: &[Window; 2],
    locals: &[f64],
    part: Partition,
    read: CoarseLags,
    moving: bool,
    short: Option<Short>,
    thin: usize,
) -> (Vec<Vec<Vec<f64>>>, Vec<Vec<f64>>) {
    let n = locals.len();
    let lags = read.lags;
    let own = Target::new((0, lags), 0).reading(read, 1, 0);
    let weights = Weights { wins: *wins, short };
    let (gm, hsum) = path_sums(spectrum, weights, locals, part, &[own], moving, 1.0, thin);
    let rows = |gw: &[nalgebra::DMatrix<f64>]| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| (0..=lags).map(|j| path_entry(gw, i, j)).collect())
            .collect()
    };
    let full = rows(&gm[0][0]);
    // The narrow window's (the full one's where they are the same window).
    let narrow = if wins[1] != wins[0] {
        rows(&gm[0][1])
    } else {
        full.clone()
    };
    (vec![full, narrow], hsum)
}
