//! g along a moving load's path for all spectral lines at once (the machinery of the moving
//! receptance and the Green's matrix, [`crate::time::moving`]).

use super::plan::{Line, Spectrum, Window};
use super::samples::Partition;
use crate::error::Error;
use crate::track::periodic::split;
use crate::track::rail::{mul_col, mul_row, row_times};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// g(x, x − V t_j, t_j), j < steps — minus g(x, x, t_j) if `subtract` (the difference D of
/// the moving receptance) — for the weights of `wins` (one output per window, all on the
/// spectrum's grid).
///
/// With t_j = (m·N + i) dt (N steps per bay), the source sits i steps behind x in cycle m, so
/// H(x, ξ_j, Ω_k) e^{iΩ_k t_j} = [row_k(i) e^{iΩ_k i dt}] · [R_k^m a_k e^{iΩ_k m d/V}]: one real
/// matrix product (rows i, columns m) over the lines k instead of a sum per sample, done in
/// blocks of lines to bound memory.
pub(crate) fn along_path(
    s: &Spectrum,
    wins: &[Window],
    v: f64,
    x: f64,
    part: Partition,
    steps: usize,
    subtract: bool,
) -> Result<Vec<Vec<f64>>, Error> {
    const BLOCK: usize = 256;
    let d = s.lines.first().map_or(1.0, |l| l.q.d);
    let rows = part.per_bay.unwrap_or(steps).min(steps).max(1);
    let cycles = steps.div_ceil(rows);
    let ds = v * part.dt;
    let mut g: Vec<DMatrix<f64>> = wins.iter().map(|_| DMatrix::zeros(rows, cycles)).collect();
    let lines: Vec<&Line> = s.lines.iter().collect();
    // A is the large factor (rows × 6·BLOCK): allocated once and overwritten per block.
    let mut a_all = DMatrix::<f64>::zeros(rows, 6 * BLOCK.min(lines.len().max(1)));
    for block in lines.chunks(BLOCK) {
        let n = block.len();
        // Real layout: A = [Re a | Im a] (rows × 2·3n), B = [Re b; −Im b], so Re(a b) = A B.
        let mut am = a_all.columns_mut(0, 6 * n);
        let mut bm = DMatrix::<f64>::zeros(6 * n, cycles);
        for (kk, line) in block.iter().enumerate() {
            let src = line.q.source(x)?;
            let hxx = if subtract {
                src.u[(0, 0)]
            } else {
                C64::new(0.0, 0.0)
            };
            path_rows(line, x, ds, part.dt, rows, |i, vals| {
                for c in 0..3 {
                    am[(i, 3 * kk + c)] = vals[c].re;
                    am[(i, 3 * n + 3 * kk + c)] = vals[c].im;
                }
            });
            // Columns: m whole bays further back, m·d/V later.
            let mut col = src.left_amplitude();
            let cyc = C64::from_polar(1.0, line.om * d / v);
            let mut ph = C64::new(1.0, 0.0);
            for m in 0..cycles {
                let vals = [col[0] * ph, col[1] * ph, -hxx * ph];
                for c in 0..3 {
                    bm[(3 * kk + c, m)] = vals[c].re;
                    bm[(3 * n + 3 * kk + c, m)] = -vals[c].im;
                }
                col = mul_col(line.q.left_step(), col);
                ph *= cyc;
            }
        }
        add_windows(&mut g, &a_all, &bm, block, wins);
    }
    for wi in 1..g.len() {
        let (first, rest) = g.split_at_mut(1);
        rest[wi - 1] += &first[0];
    }
    Ok(g.iter()
        .map(|gw| (0..steps).map(|j| gw[(j % rows, j / rows)]).collect())
        .collect())
}

/// One line's rows of [`along_path`]'s A: for the source i steps behind x (i < `rows`, step
/// `ds`), ρ(i) e^{iΩ i dt} (its two components) and e^{iΩ i dt}. Only the first row of the
/// rail transfer T(r) is needed; it follows r → r − ds by row(T(r − ds)) = row(T(r)) · T(−ds),
/// restarted exactly at each sleeper crossed. Each row goes to `put(i, row)` as it is made.
fn path_rows(
    line: &Line,
    x: f64,
    ds: f64,
    dt: f64,
    rows: usize,
    mut put: impl FnMut(usize, [C64; 3]),
) {
    let (om, q) = (line.om, &line.q);
    let d = q.d;
    let (bay_x, r_x) = split(x, d);
    let step = q.left_step();
    let t_back = q.rail.transfer(-ds);
    let mut tr = q.rail.transfer_row(r_x);
    let mut cur_bay = bay_x;
    let mut local = r_x;
    let rot = C64::from_polar(1.0, om * dt);
    let mut ph = C64::new(1.0, 0.0);
    for i in 0..rows {
        if i % 128 == 0 {
            ph = C64::from_polar(1.0, om * i as f64 * dt);
        } else {
            ph *= rot;
        }
        if i > 0 {
            local -= ds;
            if local < -1e-12 * d {
                // Crossed a sleeper: restart the recurrence exactly in the bay behind.
                let (b, r) = split(x - i as f64 * ds, d);
                cur_bay = b;
                local = r;
                tr = q.rail.transfer_row(r);
            } else {
                tr = row_times(tr, &t_back);
            }
        }
        let mut row = q.left_row(tr);
        if cur_bay < bay_x {
            row = mul_row(row, step);
        }
        put(i, [row[0] * ph, row[1] * ph, ph]);
    }
}

/// Adds a block's products A B to `g`, B's rows scaled by each window's weights: the first
/// window in full, each further one as its difference from the first, only where they differ.
fn add_windows(
    g: &mut [DMatrix<f64>],
    a_all: &DMatrix<f64>,
    bm: &DMatrix<f64>,
    block: &[&Line],
    wins: &[Window],
) {
    let n = block.len();
    let am = a_all.columns(0, 6 * n);
    for (wi, win) in wins.iter().enumerate() {
        let weights: Vec<f64> = block
            .iter()
            .map(|l| {
                if wi == 0 {
                    win.w(l.k)
                } else {
                    win.w(l.k) - wins[0].w(l.k)
                }
            })
            .collect();
        if weights.iter().all(|w| *w == 0.0) {
            continue;
        }
        let mut bw = bm.clone();
        for (kk, w) in weights.iter().enumerate() {
            for r in (0..3).flat_map(|c| [3 * kk + c, 3 * n + 3 * kk + c]) {
                bw.row_mut(r).scale_mut(*w);
            }
        }
        g[wi] += am * bw;
    }
}
