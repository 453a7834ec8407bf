//! Thinned sources: the sums over the lines for every few sources, the others interpolated
//! along the bay cycles' diagonals.

use super::sums::Target;

/// The sources of [`path_sums`] that are summed over the lines when they are thinned: every
/// `thin`-th and the last. Within a bay cycle the entry for source s and receiver i is
/// g(l_i, l_s − m·d, t) at the time t = (i − s + m·N) dt − shift: along a diagonal (i − s
/// fixed) the time is fixed and both points move together inside their bays, where the rail
/// carries only its free waves (the sleepers' kinks are at the bays' ends, the blocks'
/// edges). There it is as smooth as the band's shortest waves (≥ 0.7 m at 4 kHz), so the
/// other sources follow by cubic interpolation along the diagonal, between the summed rows
/// and the diagonal's ends (the first and last `thin` receivers, summed for all sources).
pub(super) struct Thinned {
    n: usize,
    /// The summed sources, ascending (0 and n − 1 among them).
    pub(super) rows: Vec<usize>,
    /// Per source, its place in `rows`.
    at: Vec<Option<usize>>,
    /// The receivers summed for all sources (the first and last few), ascending.
    pub(super) cols: Vec<usize>,
    /// Per receiver, its place in `cols`.
    col_at: Vec<Option<usize>>,
}

impl Thinned {
    /// Every how many steps ds the sources are summed to be at most `spacing` apart (m; 0:
    /// every one).
    pub(super) fn every(spacing: f64, ds: f64) -> usize {
        ((spacing / ds) as usize).max(1)
    }

    pub(super) fn new(n: usize, thin: usize) -> Self {
        let mut rows: Vec<usize> = (0..n).step_by(thin.max(1)).collect();
        if rows.last() != Some(&(n - 1)) {
            rows.push(n - 1);
        }
        let mut at = vec![None; n];
        for (k, &s) in rows.iter().enumerate() {
            at[s] = Some(k);
        }
        // The first and last `thin` receivers: every diagonal starts and ends with nodes no
        // further apart than the summed rows (a corner's short diagonals are all nodes).
        let h = thin.max(1).min(n);
        let cols: Vec<usize> = (0..n).filter(|&i| i < h || i >= n - h).collect();
        let mut col_at = vec![None; n];
        for (c, &i) in cols.iter().enumerate() {
            col_at[i] = Some(c);
        }
        Thinned {
            n,
            rows,
            at,
            cols,
            col_at,
        }
    }

    /// The places in `rows` of the summed sources within [lo, hi].
    pub(super) fn within(&self, lo: usize, hi: usize) -> std::ops::Range<usize> {
        let a = self.rows.partition_point(|&s| s < lo);
        let b = self.rows.partition_point(|&s| s <= hi);
        a..b.max(a)
    }

    /// Cycle m's full block (sources × receivers) from its summed rows and end columns, on
    /// the diagonals with J = i − s + m·N in `range` (zero elsewhere, as unthinned).
    pub(super) fn expand(
        &self,
        rows: &nalgebra::DMatrix<f64>,
        ends: &nalgebra::DMatrix<f64>,
        m: usize,
        target: &Target,
    ) -> nalgebra::DMatrix<f64> {
        let n = self.n;
        let (range, half) = (target.range, target.half(m, n));
        let mut out = nalgebra::DMatrix::zeros(n, n);
        // Between evenly spaced nodes −h, 0, h, 2h: the weights at r = 1 … h − 1.
        let h = self.rows.get(1).copied().unwrap_or(1).max(1);
        let even: Vec<[f64; 4]> = (0..h)
            .map(|r| {
                let x = [-(h as f64), 0.0, h as f64, 2.0 * h as f64];
                std::array::from_fn(|a| {
                    let mut e = [0.0; 4];
                    e[a] = 1.0;
                    lagrange(&x, &e, r as f64)
                })
            })
            .collect();
        let mut nodes: Vec<(usize, f64)> = Vec::new();
        for u in -(n as i64 - 1)..n as i64 {
            let j = u + (m * n) as i64;
            if j < range.0 as i64 || j > range.1 as i64 {
                continue;
            }
            // Unread (and not built) in a cycle read every second lag.
            if half.is_some_and(|res| j.rem_euclid(2) as usize != res) {
                continue;
            }
            // The diagonal i = s + u, s ∈ [sa, sb]: its nodes are the summed sources and the
            // summed first and last receivers.
            let (sa, sb) = (
                (-u).max(0) as usize,
                (n as i64 - 1 - u).min(n as i64 - 1) as usize,
            );
            nodes.clear();
            for s in sa..=sb {
                let i = (s as i64 + u) as usize;
                if let Some(c) = self.col_at[i] {
                    nodes.push((s, ends[(s, c)]));
                } else if let Some(k) = self.at[s] {
                    nodes.push((s, rows[(k, i)]));
                }
            }
            for (k, &(s0, y0)) in nodes.iter().enumerate() {
                out[(s0, (s0 as i64 + u) as usize)] = y0;
                let Some(&(s1, _)) = nodes.get(k + 1) else {
                    break;
                };
                // The gap (s0, s1): the four nearest nodes, two each side where there are.
                let lo = k.saturating_sub(1).min(nodes.len().saturating_sub(4));
                let stencil = &nodes[lo..(lo + 4).min(nodes.len())];
                let uniform = stencil.len() == 4
                    && lo + 1 == k
                    && stencil.windows(2).all(|w| w[1].0 - w[0].0 == h);
                let (mut xs, mut ys) = ([0.0; 4], [0.0; 4]);
                for (c, &(x, y)) in stencil.iter().enumerate() {
                    (xs[c], ys[c]) = (x as f64, y);
                }
                let (xs, ys) = (&xs[..stencil.len()], &ys[..stencil.len()]);
                for s in s0 + 1..s1 {
                    let i = (s as i64 + u) as usize;
                    out[(s, i)] = if uniform {
                        let w = &even[s - s0];
                        w[0] * ys[0] + w[1] * ys[1] + w[2] * ys[2] + w[3] * ys[3]
                    } else {
                        lagrange(xs, ys, s as f64)
                    };
                }
            }
        }
        out
    }
}

/// The polynomial through (xs, ys) at x (Lagrange's form; a few nodes).
fn lagrange(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let mut sum = 0.0;
    for (a, (&xa, &ya)) in xs.iter().zip(ys).enumerate() {
        let mut w = ya;
        for (b, &xb) in xs.iter().enumerate() {
            if a != b {
                w *= (x - xb) / (xa - xb);
            }
        }
        sum += w;
    }
    sum
}
