//! The sleeper at x = 0 under a moving load (time domain, the paper's support Green's
//! functions, eq. 2.6 second line): the plan, one spectral line's product-integration sums
//! along the path, and the lag-0 correction.

use super::Stiffness;
use crate::error::Error;
use crate::params::Params;
use crate::time::force::Force;
use crate::time::plan::{check_duration, Plan, Resolution, Spectrum, Window};
use crate::track::periodic::{mat_pow, split, Frequency};
use crate::track::rail::M2;
use num_complex::Complex64 as C64;

/// The sleeper at x = 0 while a load P(t) moves from x0 at V (from rest at t = 0).
#[derive(Clone, Debug, serde::Serialize)]
pub struct SupportHistory {
    pub t: Vec<f64>,
    /// Load position x0 + V t, m.
    pub x: Vec<f64>,
    /// One series per [`super::ROWS`] entry (m, rad or N).
    pub rows: Vec<Vec<f64>>,
    /// Largest change of any row when the Green's-function band is narrowed by 20 %, relative
    /// to that row's peak, × 4 (the one band-error rule), for t ≥ 20 ms (after the switch-on).
    pub band_error: f64,
    pub window: Window,
}

/// Product-integration weights of ∫₀ʰ f(τ) e^{iν(h − τ)} dτ for f linear between f(0) and
/// f(h): `a` f(0) + `b` f(h) (exact for linear f, any νh; series for small νh).
fn filon(nu: f64, h: f64) -> (C64, C64) {
    let th = nu * h;
    let (e1, e2) = if th.abs() < 1e-3 {
        let i = C64::new(0.0, th);
        (
            1.0 + i / 2.0 + i * i / 6.0 + i * i * i / 24.0,
            0.5 + i / 3.0 + i * i / 8.0 + i * i * i / 30.0,
        )
    } else {
        let i = C64::new(0.0, th);
        let e = i.exp();
        ((e - 1.0) / i, e / i - (e - 1.0) / (i * i))
    };
    (e2 * h, (e1 - e2) * h)
}

/// q_s(t) = ∫₀ᵗ g_s(x0 + Vτ, t − τ) P(τ) dτ with g_s = Σ_k w_k Re[S(ξ, Ω_k) e^{iΩ_k t}]: per
/// spectral line a running sum over the steps, each step integrated exactly for S(ξ(τ))
/// linear between steps and the harmonic force's exponentials (samples: S·P linear), so the
/// cost is lines × steps and no quadrature error grows with Ω_k dt. S(ξ) comes from the rail
/// at the sleeper, by reciprocity the rail w at ξ per unit (force, moment) at the sleeper:
/// [H_ww(ξ, 0), H_wM(ξ, 0)] = (w, θ)(0) per unit force at ξ (G(x, ξ) = G(ξ, x)ᵀ).
pub fn moving_history(
    p: &Params,
    v: f64,
    x0: f64,
    force: &Force,
    duration: f64,
) -> Result<SupportHistory, Error> {
    moving_history_as(p, v, x0, force, duration, Resolution::Full)
}

/// As [`moving_history`] at a given [`Resolution`].
pub fn moving_history_as(
    p: &Params,
    v: f64,
    x0: f64,
    force: &Force,
    duration: f64,
    res: Resolution,
) -> Result<SupportHistory, Error> {
    // Loss factors in causal form (the hysteretic one has no impulse response).
    let p = &p.for_time_domain();
    p.validate()?;
    crate::time::samples::check_speed(v)?;
    force.check()?;
    check_duration(duration)?;
    if !x0.is_finite() || x0.abs() > crate::grid::MAX_ABS_POSITION {
        return Err(Error::input(
            "x0",
            format!("x0 = {x0} m must be finite and within ±1e5 m"),
        ));
    }
    let plan = SupportPlan::new(p, v, x0, force, duration, res)?;
    let steps = plan.t.len();
    let (terms, samples) = force.two_sided_terms(&plan.t);
    let mut out = vec![vec![0.0; steps]; 8];
    let mut out2 = vec![vec![0.0; steps]; 8];
    let mut seen = vec![vec![[C64::new(0.0, 0.0); 8]; steps]; terms.len()];
    let mut seen2 = vec![vec![[C64::new(0.0, 0.0); 8]; steps]; terms.len()];
    for line in &plan.spectrum.lines {
        let mut acc = Accumulators {
            out: &mut out,
            out2: &mut out2,
            seen: &mut seen,
            seen2: &mut seen2,
        };
        add_line(p, &plan, line, &terms, samples.as_deref(), &mut acc)?;
    }
    lag0_correction(
        p,
        &plan,
        &terms,
        samples.as_deref(),
        &seen,
        &seen2,
        &mut out,
        &mut out2,
    )?;
    // After the switch-on, as for the loading-point history: a force that jumps at t = 0 has
    // energy at all frequencies, which no band limit resolves (it made the figure 0.5 where the
    // settled history matched the frequency domain to 1e-6).
    let settled = plan.t.iter().position(|&t| t >= 0.02).unwrap_or(steps);
    let band_error = (0..8)
        .map(|c| {
            let peak = out[c][settled..].iter().fold(0.0f64, |a, b| a.max(b.abs()));
            crate::time::plan::band_error(&out[c][settled..], &out2[c][settled..], peak)
        })
        .fold(0.0f64, f64::max);
    Ok(SupportHistory {
        t: plan.t,
        x: plan.x,
        rows: out,
        band_error,
        window: plan.window,
    })
}

/// The set-up of a support history: spectrum and narrowed window, the steps (a whole number
/// per bay), and each step's bay and distinct local position.
struct SupportPlan {
    window: Window,
    narrow: Window,
    spectrum: Spectrum,
    dt: f64,
    t: Vec<f64>,
    x: Vec<f64>,
    /// Local positions of the first cycle's steps.
    locals: Vec<f64>,
    /// Per step: bay and index into `locals`.
    place: Vec<(i64, usize)>,
}

impl SupportPlan {
    fn new(
        p: &Params,
        v: f64,
        x0: f64,
        force: &Force,
        duration: f64,
        res: Resolution,
    ) -> Result<Self, Error> {
        let window = Window::for_load(force.band(), v, p.d, duration).resolved(res);
        let Plan {
            narrow, spectrum, ..
        } = Plan::new(p, window)?;
        // Steps fine enough for the band (and for sampled forces, which are interpolated); an
        // integer number per bay so the load's positions within a bay repeat.
        // A harmonic force: 10 steps per period. Samples are linear between their own
        // instants, which product integration follows exactly; half their step is enough
        // (10 steps per period of their Nyquist rate cost 2.5× as much for nothing).
        let dt_max = match force {
            Force::Samples { dt, .. } => window.dt_max().min(0.5 * dt),
            Force::Harmonic { .. } => window.dt_max().min(1.0 / (10.0 * force.band().max(1.0))),
        };
        let (dt, per_bay) = if v > 0.0 {
            let n = (p.d / (v * dt_max)).ceil().max(1.0);
            (p.d / (v * n), n as usize)
        } else {
            (dt_max, 1)
        };
        let steps = crate::time::samples::step_count(duration, dt);
        // Cost and memory grow as lines × steps, both ∝ T, plus lines × the distinct positions of
        // a bay's steps (a transfer row each; at a crawl every step is distinct): bound both at
        // about 10 s of work (measured: 0.001 m/s for 10 s, 3.7e7 of each, took 49 s).
        let lines = spectrum.lines.len();
        let work = |count: usize, limit: usize, what: String| {
            crate::grid::check_work(count * lines, limit, "duration", &what)
        };
        work(
            steps,
            50_000_000,
            format!("{steps} time steps × {lines} spectral lines"),
        )?;
        let distinct = per_bay.min(steps);
        work(
            distinct,
            5_000_000,
            format!("{distinct} positions in a bay × {lines} spectral lines"),
        )?;
        if steps > 200_000 {
            return Err(Error::input(
                "duration",
                format!("{steps} time steps are too many (at most 200000)"),
            ));
        }
        let t: Vec<f64> = (0..steps).map(|n| n as f64 * dt).collect();
        let x: Vec<f64> = t.iter().map(|t| x0 + v * t).collect();
        // Bay and local position of every step from the first cycle, so that a step's bay and its
        // row always belong to the same point (no rounding at the bay ends).
        let first: Vec<(i64, f64)> = (0..per_bay.min(steps)).map(|j| split(x[j], p.d)).collect();
        let locals: Vec<f64> = first.iter().map(|c| c.1).collect();
        // A moving load is a bay further on every cycle; a standing one stays in its bay (it was
        // moved a bay every step, so the line sums of a standing load vanished after a few
        // steps and only the lag-0 correction was left: exact once settled for a harmonic
        // force, the quasi-static S(0)·P(t) for a sampled one, no start-up at all).
        let bays_per_cycle = if v > 0.0 { 1 } else { 0 };
        let place: Vec<(i64, usize)> = (0..steps)
            .map(|n| {
                let j = n % first.len();
                (first[j].0 + (n / first.len()) as i64 * bays_per_cycle, j)
            })
            .collect();
        Ok(SupportPlan {
            window,
            narrow,
            spectrum,
            dt,
            t,
            x,
            locals,
            place,
        })
    }
}

/// The sums one spectral line adds to: the rows (full and narrowed window) and the lag-0
/// integrals `seen` per force term and step.
struct Accumulators<'a> {
    out: &'a mut [Vec<f64>],
    out2: &'a mut [Vec<f64>],
    seen: &'a mut [Vec<[C64; 8]>],
    seen2: &'a mut [Vec<[C64; 8]>],
}

/// One spectral line's part of q_s: the running product-integration sums along the path, and
/// its part of the lag-0 integrals.
fn add_line(
    p: &Params,
    plan: &SupportPlan,
    line: &crate::time::plan::Line,
    terms: &[(f64, C64)],
    samples: Option<&[f64]>,
    sums: &mut Accumulators,
) -> Result<(), Error> {
    let q = &line.q;
    let stiff = Stiffness::new(p, q);
    let (wk, wk2) = (plan.window.w(line.k), plan.narrow.w(line.k));
    let src = q.source(0.0)?;
    // The right and left rows at each local position of the path.
    let (rr, rl): (Vec<[C64; 2]>, Vec<[C64; 2]>) = plan
        .locals
        .iter()
        .map(|&r| {
            let t0 = q.rail.transfer_row(r);
            (q.right_row(t0), q.left_row(t0))
        })
        .unzip();
    let weights = TermWeights::new(line.om, terms, plan.dt, 1.0 / plan.window.df - 0.05);
    let mut acc = vec![[C64::new(0.0, 0.0); 2]; terms.len()];
    let mut bay = i64::MIN;
    let mut amp = M2::zeros();
    let mut prev = [C64::new(0.0, 0.0); 2];
    for n in 0..plan.t.len() {
        let (b, j) = plan.place[n];
        if b != bay {
            bay = b;
            amp = if b >= 0 {
                mat_pow(q.right_step(), b as u64) * src.a_r
            } else {
                mat_pow(q.left_step(), b.unsigned_abs()) * src.a_l
            };
        }
        let row = if b >= 0 { rr[j] } else { rl[j] };
        // (w, θ) at the sleeper per unit force at the load, and × the sampled force.
        let scale = samples.as_ref().map_or(1.0, |s| s[n]);
        let per_unit = [
            row[0] * amp[(0, 0)] + row[1] * amp[(1, 0)],
            row[0] * amp[(0, 1)] + row[1] * amp[(1, 1)],
        ];
        let cur = [per_unit[0] * scale, per_unit[1] * scale];
        let total = weights.advance(&mut acc, prev, cur, n, plan.t[n]);
        prev = cur;
        // The lag-0 integrals per unit force (the correction scales them by the sample).
        let unit = stiff.rows(q, per_unit);
        sums.add(n, &unit, &stiff.rows(q, total), &weights.leak, (wk, wk2));
    }
    Ok(())
}

/// One line's weights per force term σ: the rotation over a step and the two
/// product-integration weights, and the lag-0 integrals' factors.
///
/// Lag-0 correction (as for the loading-point history): the band-limited g leaks to negative
/// lags, which a convolution from τ = 0 never sees; near the load (the rail row, the pad force)
/// that part is not small. Per force term σ and step, the lost part is S(ξ_n, σ) −
/// ∫₀^L g_W(0, ξ_n, u) e^{−iσu} du, added as Re[c_σ e^{iσt} (…)]; the integral runs over the
/// lags the spectrum resolves (L = T_g − 0.05 s) and is summed per line:
/// ∫₀^L Re[R e^{iΩu}] e^{−iσu} du = ½ [R I(Ω − σ) + R̄ I(−Ω − σ)], I(ν) = ∫₀^L e^{iνu} du.
struct TermWeights {
    /// (rotation, weight of the previous sample, of the current one, σ, the term's c).
    per_term: Vec<(C64, C64, C64, f64, C64)>,
    /// (½ I(Ω − σ), ½ I(−Ω − σ)).
    leak: Vec<(C64, C64)>,
}

impl TermWeights {
    fn new(om: f64, terms: &[(f64, C64)], dt: f64, lag_span: f64) -> Self {
        let big_i = |nu: f64| -> C64 {
            if (nu * lag_span).abs() < 1e-9 {
                C64::new(lag_span, 0.0)
            } else {
                (C64::from_polar(1.0, nu * lag_span) - 1.0) / C64::new(0.0, nu)
            }
        };
        let per_term = terms
            .iter()
            .map(|&(sigma, c)| {
                let nu = om - sigma;
                let (a, b) = filon(nu, dt);
                (C64::from_polar(1.0, nu * dt), a, b, sigma, c)
            })
            .collect();
        let leak = terms
            .iter()
            .map(|&(sigma, _)| (big_i(om - sigma) * 0.5, big_i(-om - sigma) * 0.5))
            .collect();
        TermWeights { per_term, leak }
    }

    /// Step n of the running sums `acc` (per term) from the previous and the current sample,
    /// and their total with each term's phase at t.
    fn advance(
        &self,
        acc: &mut [[C64; 2]],
        prev: [C64; 2],
        cur: [C64; 2],
        n: usize,
        t: f64,
    ) -> [C64; 2] {
        let mut total = [C64::new(0.0, 0.0); 2];
        for (a, &(rot, wa, wb, sigma, c)) in acc.iter_mut().zip(&self.per_term) {
            if n > 0 {
                for i in 0..2 {
                    a[i] = a[i] * rot + prev[i] * wa + cur[i] * wb;
                }
            }
            // (σ = 0, a sampled force's only term: no rotation.)
            let phase = if sigma == 0.0 {
                c
            } else {
                c * C64::from_polar(1.0, sigma * t)
            };
            total[0] += a[0] * phase;
            total[1] += a[1] * phase;
        }
        total
    }
}

impl Accumulators<'_> {
    /// Step n's part of one line (window weights `w` = (full, narrowed)): the lag-0 integrals
    /// of the per-unit rows `unit`, and the rows `r`.
    // c indexes the 8 rows of every array alike.
    #[allow(clippy::needless_range_loop)]
    fn add(
        &mut self,
        n: usize,
        unit: &[C64; 8],
        r: &[C64; 8],
        leak: &[(C64, C64)],
        (wk, wk2): (f64, f64),
    ) {
        for (ti, &(ia, ib)) in leak.iter().enumerate() {
            for c in 0..8 {
                let v = unit[c] * ia + unit[c].conj() * ib;
                self.seen[ti][n][c] += v * wk;
                self.seen2[ti][n][c] += v * wk2;
            }
        }
        for c in 0..8 {
            self.out[c][n] += wk * r[c].re;
            self.out2[c][n] += wk2 * r[c].re;
        }
    }
}

/// Adds the lag-0 correction: per force term σ and step, the exact per-unit response at σ minus
/// what the band-limited g gave (`seen`), times the term's phase.
#[allow(clippy::too_many_arguments)]
fn lag0_correction(
    p: &Params,
    plan: &SupportPlan,
    terms: &[(f64, C64)],
    samples: Option<&[f64]>,
    seen: &[Vec<[C64; 8]>],
    seen2: &[Vec<[C64; 8]>],
    out: &mut [Vec<f64>],
    out2: &mut [Vec<f64>],
) -> Result<(), Error> {
    let (t, x, steps) = (&plan.t, &plan.x, plan.t.len());
    // The exact per-unit responses at the force terms' frequencies (σ = −ω0 is the conjugate).
    for (ti, &(sigma, coef)) in terms.iter().enumerate() {
        let q = Frequency::new(p, sigma.abs() / (2.0 * std::f64::consts::PI))?;
        let stiff = Stiffness::new(p, &q);
        for n in 0..steps {
            let r = q.response(&q.source(x[n])?, 0.0);
            let mut exact = stiff.rows(&q, [r[(0, 0)], r[(1, 0)]]);
            if sigma < 0.0 {
                exact.iter_mut().for_each(|v| *v = v.conj());
            }
            let scale = samples.map_or(1.0, |s| s[n]);
            let phase = coef * C64::from_polar(1.0, sigma * t[n]) * scale;
            for c in 0..8 {
                out[c][n] += ((exact[c] - seen[ti][n][c]) * phase).re;
                out2[c][n] += ((exact[c] - seen2[ti][n][c]) * phase).re;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reciprocity the moving history relies on: (w, θ) at the sleeper per unit force at ξ
    /// equals the rail w at ξ per unit (force, moment) at the sleeper.
    /// The product-integration weights integrate f linear exactly: compare with a fine
    /// trapezoid sum, for small and large νh.
    #[test]
    fn filon_weights_are_exact_for_linear_integrands() {
        for (nu, h) in [(0.0, 0.1), (1e-3, 0.5), (300.0, 1e-3), (5000.0, 1e-3)] {
            let (a, b) = filon(nu, h);
            let (f0, f1) = (0.7, -1.3);
            let n = 200_000;
            let mut sum = C64::new(0.0, 0.0);
            for k in 0..=n {
                let s = h * k as f64 / n as f64;
                let w = if k == 0 || k == n { 0.5 } else { 1.0 };
                let f = f0 + (f1 - f0) * s / h;
                sum += C64::from_polar(1.0, nu * (h - s)) * (w * f * h / n as f64);
            }
            let got = a * f0 + b * f1;
            assert!(
                (got - sum).norm() < 1e-8 * sum.norm().max(h),
                "ν={nu} h={h}: {got} vs {sum}"
            );
        }
    }

    #[test]
    fn rail_at_the_sleeper_by_reciprocity() {
        let p = Params::default();
        for f in [0.0, 80.0, 1074.0] {
            let q = Frequency::new(&p, f).unwrap();
            let s0 = q.source(0.0).unwrap();
            for xi in [0.17, -0.45, 2.3, -3.1] {
                let direct = q.response(&q.source(xi).unwrap(), 0.0);
                let recip = q.response(&s0, xi);
                for (a, b) in [
                    (direct[(0, 0)], recip[(0, 0)]),
                    (direct[(1, 0)], recip[(0, 1)]),
                ] {
                    assert!(
                        (a - b).norm() <= 1e-9 * a.norm().max(1e-12),
                        "f={f} ξ={xi}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
