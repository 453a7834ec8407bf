//! The convolution of a loading-point history, one block of spectral lines at a time: running
//! sums along the path per line, state stored by line (structure of arrays) so that the
//! per-step update over a block's lines is a straight loop the compiler vectorises.

use super::history::HistoryPlan;
use crate::time::plan::Line;
use crate::time::samples::trapezoid_phasor_sum;
use crate::track::periodic::Frequency;
use crate::track::rail::mul_row;
use crate::track::rail::row_times;
use num_complex::Complex64 as C64;

/// One block of lines: per distinct position i and line kk (index i·nb + kk) the left row ρ
/// and amplitude a (re/im split), the bay step, window weights and the step's phase rotation.
pub(super) struct BlockState {
    rho: [Vec<f64>; 4],
    amp: [Vec<f64>; 4],
    steps_m: Vec<crate::track::rail::M2>,
    wf: Vec<f64>,
    wn: Vec<f64>,
    rot: Vec<C64>,
}

impl BlockState {
    /// Rows and amplitudes along the path, and each line's part of the lag-0 sums `missing`.
    pub(super) fn new(
        plan: &HistoryPlan,
        block: &[&Line],
        comps: &[(f64, C64)],
        lags: f64,
        missing: &mut [Vec<[C64; 2]>],
    ) -> Self {
        let (window, narrow, part, cells, r0) =
            (&plan.window, &plan.narrow, plan.part, &plan.cells, plan.r0);
        let distinct = cells.len();
        let t_step = |q: &Frequency| q.rail.transfer(plan.ds);
        let kernel = |nu: f64| trapezoid_phasor_sum(nu, part.dt, lags);
        let nb = block.len();
        // Per distinct position i and line kk (index i·nb + kk): left row ρ and amplitude a.
        let mut rho = [
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
        ];
        let mut amp = [
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
            vec![0.0; distinct * nb],
        ];
        let mut steps_m = Vec::with_capacity(nb);
        let (mut wf, mut wn, mut rot) =
            (vec![0.0; nb], vec![0.0; nb], vec![C64::new(0.0, 0.0); nb]);
        for (kk, line) in block.iter().enumerate() {
            let (om, q, k) = (line.om, &line.q, line.k);
            wf[kk] = window.w(k);
            wn[kk] = narrow.w(k);
            rot[kk] = C64::from_polar(1.0, om * part.dt);
            steps_m.push(*q.left_step());
            // First row of T(r) at every distinct position, by recurrence
            // row(T(r + ds)) = row(T(r)) · T(ds).
            let ts = t_step(q);
            let mut tr = q.rail.transfer_row(r0);
            let (kp, km): (Vec<C64>, Vec<C64>) = comps
                .iter()
                .map(|&(oc, _)| (kernel(om - oc), kernel(-om - oc)))
                .unzip();
            for (i, &(b, r)) in cells.iter().enumerate() {
                if i > 0 {
                    if b != cells[i - 1].0 {
                        tr = q.rail.transfer_row(r);
                    } else {
                        tr = row_times(tr, &ts);
                    }
                }
                let (ro, a) = (q.left_row(tr), q.left_amplitude_at(tr));
                let at = i * nb + kk;
                (rho[0][at], rho[1][at], rho[2][at], rho[3][at]) =
                    (ro[0].re, ro[0].im, ro[1].re, ro[1].im);
                (amp[0][at], amp[1][at], amp[2][at], amp[3][at]) =
                    (a[0].re, a[0].im, a[1].re, a[1].im);
                let hk = ro[0] * a[0] + ro[1] * a[1];
                for c in 0..comps.len() {
                    let term = (hk * kp[c] + hk.conj() * km[c]) * 0.5;
                    missing[i][c][0] += term * wf[kk];
                    missing[i][c][1] += term * wn[kk];
                }
            }
        }
        BlockState {
            rho,
            amp,
            steps_m,
            wf,
            wn,
            rot,
        }
    }

    /// Adds the block's part of the convolution to `out` and `out_narrow` (w / dt).
    pub(super) fn convolve(
        &self,
        plan: &HistoryPlan,
        block: &[&Line],
        force_n: &[f64],
        out: &mut [f64],
        out_narrow: &mut [f64],
    ) {
        let BlockState {
            rho,
            amp,
            steps_m,
            wf,
            wn,
            rot,
        } = self;
        let (part, cells, steps, nb) = (plan.part, &plan.cells, plan.steps, block.len());
        // Running sums S = Σ_j c_j P_j e^{−iΩ t_j} ρ(r_j) R^{bay_n − bay_j} per line.
        let (mut s0r, mut s0i, mut s1r, mut s1i) =
            (vec![0.0; nb], vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]);
        let (mut phr, mut phi) = (vec![1.0; nb], vec![0.0; nb]);
        let mut vals = vec![0.0; nb];
        let mut prev_bay = 0i64;
        for n in 0..steps {
            let (cycle, i) = match part.per_bay {
                Some(per) => (n / per, n % per),
                None => (0, n),
            };
            let bay = cycle as i64 + cells[i].0;
            while prev_bay < bay {
                for kk in 0..nb {
                    let sr = mul_row(
                        [C64::new(s0r[kk], s0i[kk]), C64::new(s1r[kk], s1i[kk])],
                        &steps_m[kk],
                    );
                    (s0r[kk], s0i[kk], s1r[kk], s1i[kk]) = (sr[0].re, sr[0].im, sr[1].re, sr[1].im);
                }
                prev_bay += 1;
            }
            if n % 512 == 0 {
                for (kk, line) in block.iter().enumerate() {
                    let ph = C64::from_polar(1.0, line.om * n as f64 * part.dt);
                    (phr[kk], phi[kk]) = (ph.re, ph.im);
                }
            }
            let c = if n == 0 { 0.5 } else { 1.0 };
            let pn = force_n[n];
            let sl = i * nb..(i + 1) * nb;
            let (r0r, r0i, r1r, r1i) = (
                &rho[0][sl.clone()],
                &rho[1][sl.clone()],
                &rho[2][sl.clone()],
                &rho[3][sl.clone()],
            );
            let (a0r, a0i, a1r, a1i) = (
                &amp[0][sl.clone()],
                &amp[1][sl.clone()],
                &amp[2][sl.clone()],
                &amp[3][sl],
            );
            for kk in 0..nb {
                // load = conj(ph) P_n; t = ρ · load
                let (lr, li) = (phr[kk] * pn, -phi[kk] * pn);
                let (t0r, t0i) = (r0r[kk] * lr - r0i[kk] * li, r0r[kk] * li + r0i[kk] * lr);
                let (t1r, t1i) = (r1r[kk] * lr - r1i[kk] * li, r1r[kk] * li + r1i[kk] * lr);
                s0r[kk] += c * t0r;
                s0i[kk] += c * t0i;
                s1r[kk] += c * t1r;
                s1i[kk] += c * t1i;
                // Half of the j = n term off (trapezoid end point), then · a, · e^{iΩ t_n}.
                let (u0r, u0i) = (s0r[kk] - 0.5 * t0r, s0i[kk] - 0.5 * t0i);
                let (u1r, u1i) = (s1r[kk] - 0.5 * t1r, s1i[kk] - 0.5 * t1i);
                let dr = u0r * a0r[kk] - u0i * a0i[kk] + u1r * a1r[kk] - u1i * a1i[kk];
                let di = u0r * a0i[kk] + u0i * a0r[kk] + u1r * a1i[kk] + u1i * a1r[kk];
                vals[kk] = phr[kk] * dr - phi[kk] * di;
                let (rr, ri) = (rot[kk].re, rot[kk].im);
                (phr[kk], phi[kk]) = (phr[kk] * rr - phi[kk] * ri, phr[kk] * ri + phi[kk] * rr);
            }
            out[n] += vals.iter().zip(wf).map(|(v, w)| v * w).sum::<f64>();
            out_narrow[n] += vals.iter().zip(wn).map(|(v, w)| v * w).sum::<f64>();
        }
    }
}
