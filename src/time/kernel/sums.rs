//! The sums over the spectral lines behind the own and the pair kernels (the path-sum
//! engine): blocks per bay cycle, targets sharing one pass over the lines.

use super::read::CoarseLags;
use super::thinned::Thinned;
use crate::time::green::{mul_col, trapezoid_phasor_sum, Line, Partition, Spectrum, Window};
use crate::track::periodic::Frequency;
use crate::track::rail::row_times;
use num_complex::Complex64 as C64;

/// The left row ρ and left amplitude a ([`Frequency::left_row`]) at local positions
/// `locals` (ds apart) of one line, by the rail's transfer recurrence.
pub(super) fn local_waves(q: &Frequency, locals: &[f64], ds: f64) -> Vec<([C64; 2], [C64; 2])> {
    let ts = q.rail.transfer(ds);
    let mut tr = q.rail.transfer_row(locals[0]);
    (0..locals.len())
        .map(|s| {
            if s > 0 {
                tr = row_times(tr, &ts);
            }
            (q.left_row(tr), q.left_amplitude_at(tr))
        })
        .collect()
}

/// Entry J (source J steps back along the path) of receiver i of [`path_sums`]' blocks.
pub(super) fn path_entry(gw: &[nalgebra::DMatrix<f64>], i: usize, j: usize) -> f64 {
    let n = gw[gw.len() - 1].ncols();
    // j = i − s + m·n with 0 ≤ s < n.
    let s = (i as i64 - j as i64).rem_euclid(n as i64);
    let m = ((j as i64 - i as i64 + s) / n as i64) as usize;
    gw[m][(s as usize, i)]
}

/// Per window, per bay cycle: the blocks of [`path_sums`] (sources × receivers).
type Blocks = Vec<Vec<nalgebra::DMatrix<f64>>>;

/// One set of sums of [`path_sums`]: sources J ∈ `range` = [jlo, jhi] steps back along the
/// path, phase shift `shift` steps.
#[derive(Clone, Copy, Debug)]
pub(super) struct Target {
    pub(super) range: (usize, usize),
    pub(super) shift: i64,
    /// [Jlo, Jhi] and a residue: there only the J ≡ residue (mod 2) are read (and built).
    pub(super) sparse: Option<(usize, usize, usize)>,
}

impl Target {
    pub(super) fn new(range: (usize, usize), shift: i64) -> Self {
        Target {
            range,
            shift,
            sparse: None,
        }
    }

    /// The target whose kernel lag j is its J = `dir`·j + `off` (dir ±1), read as `read`
    /// reads the lags: J ≡ k1·dir + off where only the coarse lags are.
    pub(super) fn reading(self, read: CoarseLags, dir: i64, off: i64) -> Self {
        let Some((lo, hi)) = read.sparse() else {
            return self;
        };
        let (a, b) = (dir * lo as i64 + off, dir * hi as i64 + off);
        let (a, b) = (
            a.min(b).max(self.range.0 as i64),
            a.max(b).min(self.range.1 as i64),
        );
        let residue = (dir * read.k1 as i64 + off).rem_euclid(2) as usize;
        Target {
            sparse: (a <= b).then_some((a as usize, b as usize, residue)),
            ..self
        }
    }

    /// In bay cycle m (J = i − s + m·N, N receivers) only the J ≡ residue are read: every J
    /// of the cycle lies in the sparse range.
    pub(super) fn half(&self, m: usize, n: usize) -> Option<usize> {
        let (lo, hi, residue) = self.sparse?;
        (m * n + 1 >= lo + n && m * n + n - 1 <= hi).then_some(residue)
    }
}

/// The line weights of [`path_sums`]: two windows, and the first one's widening for early
/// lags only.
#[derive(Clone, Copy, Debug)]
pub(super) struct Weights {
    pub(super) wins: [Window; 2],
    pub(super) short: Option<Short>,
}

/// A widened window's part above its base for early lags only: the wide weights for the first
/// `cycles` bay cycles of each receiver, the `base` window's after.
#[derive(Clone, Copy, Debug)]
pub(super) struct Short {
    pub(super) base: Window,
    pub(super) cycles: usize,
}

/// The sums behind [`kernel_matrix`] and [`pair_kernels`], per target (sources J ∈ its range
/// steps back along the path, its shift):
/// Σ_k w_k Re[H_k(l_i, l_i − J·ds) e^{iσΩ_k J dt} e^{−iΩ_k shift dt}] per window, as blocks
/// per bay cycle m (sources × receivers; read with [`path_entry`]). σ = 1, shift 0 is the
/// moving contact's own kernel; the pair kernels of several contacts on one path take their
/// step offset as the shift and σ = −1 where the source is ahead (by reciprocity). The targets
/// share one pass over the lines: the rows, the amplitudes and their march over the bay cycles
/// are the same for all of them; a shift is a phase per line on the rows (U_t = U e^{−iΩ shift
/// dt}), so each target costs only its own products. Also Σ_j c_j g_W(l_i, l_i, t_j) dt over
/// the first target's lags (the stationary driving point, for the lag-0 correction).
// The window index picks each target's blocks and its weights.
#[allow(clippy::needless_range_loop, clippy::too_many_arguments)]
pub(super) fn path_sums(
    spectrum: &Spectrum,
    weights: Weights,
    locals: &[f64],
    part: Partition,
    targets: &[Target],
    moving: bool,
    sigma: f64,
    thin: usize,
) -> (Vec<Blocks>, Vec<Vec<f64>>) {
    use nalgebra::DMatrix;
    let Weights { wins, short } = weights;
    const BLOCK: usize = 128;
    let n = locals.len();
    // The sources summed: all, or every `thin`-th and the last (the rest by interpolation
    // along the diagonals, see `Thinned`).
    let thinned = Thinned::new(n, thin);
    let ns = thinned.rows.len();
    // The summed sources (their places in `thinned.rows`) and the receivers by parity, for the
    // cycles read every second lag (`Target::half`).
    let any_half = targets.iter().any(|t| t.sparse.is_some());
    let par_rows: [Vec<usize>; 2] =
        [0, 1].map(|p| (0..ns).filter(|&k| thinned.rows[k] % 2 == p).collect());
    let par_cols: [Vec<usize>; 2] = [0, 1].map(|p| (0..n).filter(|&i| i % 2 == p).collect());
    // A second window that is the first one gets no blocks (its callers read the first's).
    let narrow_any = wins[1] != wins[0];
    let dt = part.dt;
    let ds = if n > 1 { locals[1] - locals[0] } else { 0.0 };
    // Per target: its first bay cycle with a source J ≥ jlo (far pairs start late) and its
    // number of cycles.
    let first: Vec<usize> = targets
        .iter()
        .map(|t| (t.range.0 + 1).saturating_sub(n).div_ceil(n))
        .collect();
    let cycles: Vec<usize> = targets.iter().map(|t| t.range.1.div_ceil(n) + 1).collect();
    let m_first = first.iter().copied().min().unwrap_or(0);
    let m_end = cycles.iter().copied().max().unwrap_or(0);
    // Per target, window and cycle: the summed source rows (and, thinned, the first and
    // last receivers' columns for all sources: the diagonals' ends).
    let zeros = || -> (Vec<Blocks>, Vec<Blocks>, Vec<Vec<f64>>) {
        let blocks = |rows: usize, cols: usize| -> Vec<Blocks> {
            cycles
                .iter()
                .enumerate()
                .map(|(t, &c)| {
                    (0..2)
                        .map(|which| {
                            // None before the target's first cycle (a far pair's would be most),
                            // and none for a second window that is the first.
                            let none = |m: usize| m < first[t] || (which == 1 && !narrow_any);
                            (0..c)
                                .map(|m| DMatrix::zeros(if none(m) { 0 } else { rows }, cols))
                                .collect()
                        })
                        .collect()
                })
                .collect()
        };
        let ends = if thin > 1 {
            blocks(n, thinned.cols.len())
        } else {
            Vec::new()
        };
        (blocks(ns, n), ends, vec![vec![0.0; n]; 2])
    };
    let hsum_lags = targets.first().map_or(0, |t| t.range.1) as f64;
    let lines: Vec<&Line> = spectrum.lines.iter().collect();
    let blocks: Vec<&[&Line]> = lines.chunks(BLOCK).collect();
    // Cycles a block runs: all, or only the widened ones where the base window is zero.
    let m_wide = short.map_or(usize::MAX, |sh| sh.cycles);
    let block_cycles = |block: &[&Line]| -> usize {
        let base_zero = block.iter().all(|l| match short {
            Some(sh) => sh.base.w(l.k) == 0.0,
            None => wins[0].w(l.k) == 0.0,
        });
        if base_zero {
            m_end.min(m_wide)
        } else {
            m_end
        }
    };
    // The sums over the blocks of one group of blocks.
    let sum_group = |group: &[usize]| -> (Vec<Blocks>, Vec<Blocks>, Vec<Vec<f64>>) {
        let (mut gm, mut ge, mut hsum) = zeros();
        // Per target, window and cycle read every second lag (else empty): the sums of the
        // sources of parity p with the receivers they meet ([`Target::half`]), put into the
        // blocks at the end (the same sums the blocks would get, in the same order).
        let mut halves: Vec<Vec<Vec<[DMatrix<f64>; 2]>>> = targets
            .iter()
            .enumerate()
            .map(|(t, target)| {
                (0..2)
                    .map(|which| {
                        (0..cycles[t])
                            .map(|m| {
                                [0, 1].map(|p| match target.half(m, n) {
                                    Some(res) if gm[t][which][m].nrows() > 0 => DMatrix::zeros(
                                        par_rows[p].len(),
                                        par_cols[(p + res + m * n) % 2].len(),
                                    ),
                                    _ => DMatrix::zeros(0, 0),
                                })
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        for block in group.iter().map(|&b| blocks[b]) {
            let nb = block.len();
            let wf: Vec<f64> = block.iter().map(|l| wins[0].w(l.k)).collect();
            // The weights from cycle `short.cycles` on (the base window's; all of them without).
            let wl: Vec<f64> = match short {
                Some(sh) => block.iter().map(|l| sh.base.w(l.k)).collect(),
                None => wf.clone(),
            };
            let m_stop = block_cycles(block);
            let dw: Vec<f64> = block
                .iter()
                .zip(&wf)
                .map(|(l, w)| wins[1].w(l.k) - w)
                .collect();
            let narrow_differs = dw.iter().any(|w| *w != 0.0);
            if !narrow_differs && wf.iter().all(|w| *w == 0.0) {
                continue; // a block beyond the windows (a pair kernel's base band)
            }
            // U: sources × [Re | Im] of the 2 components per line; state of the amplitudes.
            let mut um = DMatrix::<f64>::zeros(n, 4 * nb);
            let mut amp = vec![[C64::new(0.0, 0.0); 2]; n * nb];
            let mut steps = Vec::with_capacity(nb);
            for (kk, line) in block.iter().enumerate() {
                let (om, q) = (line.om, &line.q);
                let ks = trapezoid_phasor_sum(om, dt, hsum_lags);
                for (s, &(ro, a)) in local_waves(q, locals, ds).iter().enumerate() {
                    let h0 = ro[0] * a[0] + ro[1] * a[1];
                    let h = h0 * ks;
                    // Receiver s has the wide weights up to lag s + (cycles − 1)·n.
                    let wide = match short {
                        Some(sh) => {
                            let last = (s + (sh.cycles - 1) * n) as f64;
                            (h0 * trapezoid_phasor_sum(om, dt, last.min(hsum_lags))).re
                                * (wf[kk] - wl[kk])
                        }
                        None => 0.0,
                    };
                    hsum[0][s] += wl[kk] * h.re + wide;
                    hsum[1][s] += (wl[kk] + dw[kk]) * h.re + wide;
                    let ph = C64::from_polar(1.0, sigma * om * s as f64 * dt);
                    for c in 0..2 {
                        let u = ro[c] * ph.conj();
                        um[(s, 2 * kk + c)] = u.re;
                        um[(s, 2 * nb + 2 * kk + c)] = u.im;
                    }
                    amp[s * nb + kk] = [a[0] * ph, a[1] * ph];
                }
                let cyc = C64::from_polar(1.0, sigma * om * n as f64 * dt);
                let step = if moving {
                    q.left_step() * cyc
                } else {
                    crate::track::rail::M2::identity() * cyc
                };
                steps.push(step);
            }
            // Each target's rows: U with its shift's phase per line (the same U for shift 0).
            let ut_all: Vec<DMatrix<f64>> = targets
                .iter()
                .map(|t| {
                    let mut u = um.clone();
                    if t.shift != 0 {
                        for (kk, line) in block.iter().enumerate() {
                            let ph = C64::from_polar(1.0, -line.om * t.shift as f64 * dt);
                            for c in 0..2 {
                                let (re, im) = (2 * kk + c, 2 * nb + 2 * kk + c);
                                for s in 0..n {
                                    let v = C64::new(um[(s, re)], um[(s, im)]) * ph;
                                    u[(s, re)] = v.re;
                                    u[(s, im)] = v.im;
                                }
                            }
                        }
                    }
                    u
                })
                .collect();
            // The summed sources' rows of each (all of them unthinned).
            let ut: Vec<DMatrix<f64>> = if thin > 1 {
                ut_all
                    .iter()
                    .map(|u| u.select_rows(&thinned.rows))
                    .collect()
            } else {
                Vec::new()
            };
            let ut = if thin > 1 { &ut } else { &ut_all };
            // Where a cycle is read only every second lag: each target's summed rows by their
            // source's parity.
            let ut_par: Vec<[DMatrix<f64>; 2]> = if any_half {
                ut.iter()
                    .map(|u| [0, 1].map(|p| u.select_rows(&par_rows[p])))
                    .collect()
            } else {
                Vec::new()
            };
            // Cycles where no target has a source add nothing (before the first one's, and
            // between far pairs): the amplitudes jump over them.
            let jump = |amp: &mut [[C64; 2]], by: usize| {
                for (kk, step) in steps.iter().enumerate() {
                    let power = crate::track::periodic::mat_pow(step, by as u64);
                    for i in 0..n {
                        amp[i * nb + kk] = mul_col(&power, amp[i * nb + kk]);
                    }
                }
            };
            let active = |m: usize| (0..targets.len()).any(|t| first[t] <= m && m < cycles[t]);
            if m_first > 0 {
                jump(&mut amp, m_first);
            }
            let mut bm = DMatrix::<f64>::zeros(4 * nb, n);
            let mut m = m_first;
            while m < m_stop {
                if !active(m) {
                    let next = (m..m_end).find(|&k| active(k)).unwrap_or(m_end);
                    jump(&mut amp, next - m);
                    m = next;
                    continue;
                }
                for which in 0..2 {
                    if which == 1 && !narrow_differs {
                        continue;
                    }
                    let wts = match which {
                        0 if m < m_wide => &wf,
                        0 => &wl,
                        _ => &dw,
                    };
                    for i in 0..n {
                        for kk in 0..nb {
                            let a = amp[i * nb + kk];
                            for c in 0..2 {
                                let v = a[c] * wts[kk];
                                bm[(2 * kk + c, i)] = v.re;
                                bm[(2 * nb + 2 * kk + c, i)] = -v.im;
                            }
                        }
                    }
                    let ends = if thin > 1 {
                        bm.select_columns(&thinned.cols)
                    } else {
                        DMatrix::zeros(0, 0)
                    };
                    // The receivers by parity, where a target reads this cycle every second lag.
                    let bm_par = if targets.iter().any(|t| t.half(m, n).is_some()) {
                        Some([0, 1].map(|p| bm.select_columns(&par_cols[p])))
                    } else {
                        None
                    };
                    for (t, target) in targets.iter().enumerate() {
                        if m < first[t] || m >= cycles[t] {
                            continue;
                        }
                        if let (Some(res), Some(bm_par)) = (target.half(m, n), &bm_par) {
                            // J = i − s + m·N ≡ res: the sources of parity p meet the
                            // receivers of parity p + res + m·N.
                            for (p, c) in halves[t][which][m].iter_mut().enumerate() {
                                let (rows, cols) = (c.nrows(), c.ncols());
                                let b = &bm_par[(p + res + m * n) % 2];
                                crate::time::matmul::add_product(
                                    c,
                                    &ut_par[t][p],
                                    b,
                                    0..rows,
                                    0..cols,
                                );
                            }
                        }
                        let (jlo, jhi) = target.range;
                        if target.half(m, n).is_none() {
                            // Only the pairs with J = i − s + m·n in [jlo, jhi]: receivers in chunks,
                            // sources s ∈ [i + m·n − jhi, i + m·n − jlo] (banded when n > lags, slow
                            // loads).
                            const CHUNK: usize = 64;
                            for i0 in (0..n).step_by(CHUNK) {
                                let i1 = (i0 + CHUNK).min(n);
                                let lo = (i0 + m * n).saturating_sub(jhi);
                                if i1 - 1 + m * n < jlo {
                                    continue;
                                }
                                let hi = (i1 - 1 + m * n - jlo).min(n - 1);
                                let rows = thinned.within(lo, hi);
                                if rows.is_empty() {
                                    continue;
                                }
                                crate::time::matmul::add_product(
                                    &mut gm[t][which][m],
                                    &ut[t],
                                    &bm,
                                    rows,
                                    i0..i1,
                                );
                            }
                        }
                        // Thinned: the first and last receivers from all their sources.
                        // (The sources any of them needs: J = i − s + m·N in [jlo, jhi].)
                        if thin > 1 && n - 1 + m * n >= jlo {
                            let lo = (m * n).saturating_sub(jhi);
                            let hi = (n - 1 + m * n - jlo).min(n - 1);
                            if lo <= hi {
                                crate::time::matmul::add_product(
                                    &mut ge[t][which][m],
                                    &ut_all[t],
                                    &ends,
                                    lo..hi + 1,
                                    0..thinned.cols.len(),
                                );
                            }
                        }
                    }
                }
                for i in 0..n {
                    for kk in 0..nb {
                        amp[i * nb + kk] = mul_col(&steps[kk], amp[i * nb + kk]);
                    }
                }
                m += 1;
            }
        }
        for (t, g) in gm.iter_mut().enumerate() {
            for (which, gw) in g.iter_mut().enumerate() {
                for (m, block) in gw.iter_mut().enumerate() {
                    let Some(res) = targets[t].half(m, n) else {
                        continue;
                    };
                    for (p, c) in halves[t][which][m].iter().enumerate() {
                        let cols = &par_cols[(p + res + m * n) % 2];
                        for (b, &i) in cols.iter().enumerate().take(c.ncols()) {
                            for (a, &k) in par_rows[p].iter().enumerate().take(c.nrows()) {
                                block[(k, i)] = c[(a, b)];
                            }
                        }
                    }
                }
            }
        }
        (gm, ge, hsum)
    };
    // The full blocks from the summed rows (thinned: interpolated along the diagonals).
    let full = |gm: Vec<Blocks>, ge: Vec<Blocks>| -> Vec<Blocks> {
        if thin <= 1 {
            return gm;
        }
        gm.into_iter()
            .zip(ge)
            .zip(targets)
            .map(|((g, e), target)| {
                g.into_iter()
                    .zip(e)
                    .map(|(gw, ew)| {
                        gw.into_iter()
                            .zip(ew)
                            .enumerate()
                            .map(|(m, (rows, ends))| {
                                if rows.nrows() == 0 {
                                    rows
                                } else {
                                    thinned.expand(&rows, &ends, m, target)
                                }
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect()
    };
    // Natively two fixed groups of blocks of about equal work (lines × cycles; the heaviest
    // first to the lighter group) summed on two threads and added (the error figure's run
    // takes its own two). In wasm (no threads, and no second copy of the blocks: a coach's
    // pair kernels take tens of MB) all blocks in order; the two orders of the sums agree
    // to round-off.
    if cfg!(target_arch = "wasm32") {
        let all: Vec<usize> = (0..blocks.len()).collect();
        let (gm, ge, hsum) = sum_group(&all);
        let mut gm = full(gm, ge);
        if narrow_any {
            narrow_from_full(&mut gm);
        }
        return (gm, hsum);
    }
    let mut order: Vec<usize> = (0..blocks.len()).collect();
    let cost = |b: usize| blocks[b].len() * block_cycles(blocks[b]).saturating_sub(m_first);
    order.sort_by_key(|&b| (std::cmp::Reverse(cost(b)), b));
    let (mut groups, mut load) = ([Vec::new(), Vec::new()], [0usize; 2]);
    for b in order {
        let g = usize::from(load[1] < load[0]);
        groups[g].push(b);
        load[g] += cost(b);
    }
    for g in groups.iter_mut() {
        g.sort_unstable();
    }
    let ((mut gm, mut ge, mut hsum), (gm1, ge1, hsum1)) = std::thread::scope(|sc| {
        let other = sc.spawn(|| sum_group(&groups[1]));
        let mine = sum_group(&groups[0]);
        let other = other
            .join()
            .unwrap_or_else(|e| std::panic::resume_unwind(e));
        (mine, other)
    });
    for (gm, gm1) in [(&mut gm, gm1), (&mut ge, ge1)] {
        for (g, g1) in gm.iter_mut().zip(gm1) {
            for (w, w1) in g.iter_mut().zip(g1) {
                for (b, b1) in w.iter_mut().zip(w1) {
                    *b += b1;
                }
            }
        }
    }
    for (h, h1) in hsum.iter_mut().zip(hsum1) {
        for (x, x1) in h.iter_mut().zip(h1) {
            *x += x1;
        }
    }
    let mut gm = full(gm, ge);
    if narrow_any {
        narrow_from_full(&mut gm);
    }
    (gm, hsum)
}

/// The narrow window's blocks of [`path_sums`] are the full one's plus their difference.
fn narrow_from_full(gm: &mut [Blocks]) {
    for g in gm.iter_mut() {
        let (full, narrow) = g.split_at_mut(1);
        for (nw, fw) in narrow[0].iter_mut().zip(&full[0]) {
            *nw += fw;
        }
    }
}
