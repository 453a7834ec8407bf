//! The wheel and the wheel–rail contact of the interaction model ([`crate::wheel_rail::interaction`]).
//!
//! Conventions: displacements positive downwards (along the static load, as the rail's w);
//! the contact force F is compressive positive and acts down on the rail, up on the wheel.
//!
//! - Wheel: unsprung mass M (rigid) carrying the static load P (gravity and suspension,
//!   constant: the sprung mass is isolated above the frequencies of interest), optionally with
//!   modal terms at the contact point: mode k (modal mass m_k, f_k, ζ_k) adds
//!   1/(m_k (ω_k² − ω² + 2iζ_k ω_k ω)) to the wheel receptance −1/(Mω²).
//! - Hertz contact: F = C_H δ^{3/2} for compression δ > 0, F = 0 otherwise (loss of contact);
//!   δ = z_wheel − w_rail + r with r the rail roughness (height, positive up).

use crate::error::Error;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One wheel mode seen at the contact point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Natural frequency, Hz.
    pub f: f64,
    /// Modal mass at the contact point, kg.
    pub mass: f64,
    /// Damping ratio.
    pub zeta: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wheel {
    /// Unsprung mass per wheel, kg.
    pub mass: f64,
    /// Static wheel load P, N.
    pub load: f64,
    /// Hertz constant C_H, N/m^{3/2}.
    pub c_h: f64,
    #[serde(default)]
    pub modes: Vec<Mode>,
    /// Rolling radius, m (the geometry of flats, steps and gaps).
    #[serde(default = "default_radius")]
    pub radius: f64,
}

fn default_radius() -> f64 {
    0.46
}

impl Default for Wheel {
    /// Half of a 1200 kg wheelset under a 20 t axle; C_H = G^{−3/2} with G = 4.57e-8 m/N^{2/3}
    /// (worn-profile wheel on rail, Zhai's vehicle–track coupled dynamics).
    fn default() -> Self {
        Wheel {
            mass: 600.0,
            load: 98_100.0,
            c_h: 1.0236e11,
            modes: Vec::new(),
            radius: default_radius(),
        }
    }
}

impl Wheel {
    pub fn validate(&self) -> Result<(), Error> {
        let pos = |v: f64, name: &str, what: &str| -> Result<(), Error> {
            if v.is_finite() && v > 0.0 && v < 1e15 {
                Ok(())
            } else {
                Err(Error::input(
                    name,
                    format!("{what} = {v} must be > 0 and finite"),
                ))
            }
        };
        pos(self.mass, "wheel-mass", "the unsprung mass (kg)")?;
        pos(self.load, "load", "the static wheel load (N)")?;
        if self.load > 1e7 {
            return Err(Error::input(
                "load",
                format!("{} N is more than 10 MN", self.load),
            ));
        }
        pos(self.c_h, "hertz", "the Hertz constant (N/m^1.5)")?;
        if !(self.radius.is_finite() && (0.1..=2.0).contains(&self.radius)) {
            return Err(Error::input(
                "wheel-radius",
                format!("the wheel radius {} m must be in [0.1, 2] m", self.radius),
            ));
        }
        if self.modes.len() > 50 {
            return Err(Error::input("wheel-mode", "at most 50 wheel modes"));
        }
        for m in &self.modes {
            pos(m.f, "wheel-mode", "the mode frequency (Hz)")?;
            // Far above any wheel mode; at 1e9 Hz the exact step of the mode (ω Δt ≈ 1e6 rad)
            // lost its precision and the run "diverged" without naming the mode.
            if m.f > 1e5 {
                return Err(Error::input(
                    "wheel-mode",
                    format!("the mode frequency {} Hz must be at most 100 kHz", m.f),
                ));
            }
            pos(m.mass, "wheel-mode", "the modal mass (kg)")?;
            if !(m.zeta.is_finite() && (0.0..10.0).contains(&m.zeta)) {
                return Err(Error::input(
                    "wheel-mode",
                    format!("damping ratio {} must be in [0, 10)", m.zeta),
                ));
            }
        }
        Ok(())
    }

    /// Static Hertz compression (P/C_H)^{2/3}, m.
    pub fn static_compression(&self) -> f64 {
        (self.load / self.c_h).powf(2.0 / 3.0)
    }

    /// Linearised contact stiffness at the static load: dF/dδ = 1.5 C_H^{2/3} P^{1/3}, N/m.
    pub fn contact_stiffness(&self) -> f64 {
        1.5 * self.c_h.powf(2.0 / 3.0) * self.load.powf(1.0 / 3.0)
    }

    /// Wheel receptance at the contact point, m/N (downward displacement per downward force).
    pub fn receptance(&self, f: f64) -> C64 {
        let om = 2.0 * PI * f;
        let rigid = C64::new(-1.0 / (self.mass * om * om), 0.0);
        self.modes.iter().fold(rigid, |acc, m| {
            let wk = 2.0 * PI * m.f;
            acc + 1.0 / (m.mass * C64::new(wk * wk - om * om, 2.0 * m.zeta * wk * om))
        })
    }
}

/// Contact force C_H δ^{3/2} (δ > 0), else 0.
pub fn hertz(c_h: f64, delta: f64) -> f64 {
    if delta > 0.0 {
        c_h * delta * delta.sqrt()
    } else {
        0.0
    }
}

/// The wheel's dofs (rigid mass, then modes) as deviations from static equilibrium under the
/// deviation f = F − P of the contact force: m(ẍ + 2ζωẋ + ω²x) = −f per dof (ω = 0 for the
/// rigid mass). Integrated exactly for a force linear over each step (first-order hold):
/// s_{n+1} = Φ s_n + Γ_0 f_n + Γ_1 f_{n+1}, s = (x, ẋ). A trapezoidal (Newmark) rule would
/// shift a mode by (ωΔt)²/24 — 10 % of the receptance next to a lightly damped wheel mode at
/// the default step, as the linear-limit test showed.
#[derive(Clone, Debug)]
pub(crate) struct WheelState {
    /// Per dof: Φ (2×2, row-major), Γ_0, Γ_1 (per unit f).
    steps: Vec<([f64; 4], [f64; 2], [f64; 2])>,
    x: Vec<f64>,
    v: Vec<f64>,
    /// f at the last step.
    f: f64,
}

/// Φ, Γ_0, Γ_1 of one dof over dt, by RK4 on the exact ODE with fine substeps (once per run;
/// relative error below 1e-12 for ωΔt up to ~10).
fn hold_step(m: f64, w2: f64, c: f64, dt: f64) -> ([f64; 4], [f64; 2], [f64; 2]) {
    let n = 2000;
    let h = dt / n as f64;
    // ẋ = v, v̇ = −w2 x − c v − u(τ)/m with u the force.
    let run = |x0: f64, v0: f64, u: &dyn Fn(f64) -> f64| -> (f64, f64) {
        let (mut x, mut v) = (x0, v0);
        let acc = |x: f64, v: f64, t: f64| -w2 * x - c * v - u(t) / m;
        for k in 0..n {
            let t = k as f64 * h;
            let (k1x, k1v) = (v, acc(x, v, t));
            let (k2x, k2v) = (
                v + 0.5 * h * k1v,
                acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v, t + 0.5 * h),
            );
            let (k3x, k3v) = (
                v + 0.5 * h * k2v,
                acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v, t + 0.5 * h),
            );
            let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v, t + h));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        (x, v)
    };
    let zero = |_: f64| 0.0;
    let (a, b) = run(1.0, 0.0, &zero);
    let (cc, d) = run(0.0, 1.0, &zero);
    // Force 1 − τ/dt (the weight of f_n) and τ/dt (that of f_{n+1}).
    let g0 = run(0.0, 0.0, &|t| 1.0 - t / dt);
    let g1 = run(0.0, 0.0, &|t| t / dt);
    ([a, cc, b, d], [g0.0, g0.1], [g1.0, g1.1])
}

impl WheelState {
    /// At rest relative to static equilibrium, except the rigid mass moving at `v0` m/s.
    pub(crate) fn new(w: &Wheel, dt: f64, v0: f64) -> Self {
        let mut steps = vec![hold_step(w.mass, 0.0, 0.0, dt)];
        for m in &w.modes {
            let wk = 2.0 * PI * m.f;
            steps.push(hold_step(m.mass, wk * wk, 2.0 * m.zeta * wk, dt));
        }
        let n = steps.len();
        let mut v = vec![0.0; n];
        v[0] = v0;
        WheelState {
            steps,
            x: vec![0.0; n],
            v,
            f: 0.0,
        }
    }

    /// Contact-point displacement at the next step as (known part, compliance): z = z* − c·f.
    pub(crate) fn predict(&self) -> (f64, f64) {
        let (mut z, mut c) = (0.0, 0.0);
        for (k, (phi, g0, g1)) in self.steps.iter().enumerate() {
            z += phi[0] * self.x[k] + phi[1] * self.v[k] + g0[0] * self.f;
            c -= g1[0];
        }
        (z, c)
    }

    /// Advance one step with the contact-force deviation f at the new time.
    pub(crate) fn advance(&mut self, f: f64) {
        for (k, (phi, g0, g1)) in self.steps.iter().enumerate() {
            let (x, v) = (self.x[k], self.v[k]);
            self.x[k] = phi[0] * x + phi[1] * v + g0[0] * self.f + g1[0] * f;
            self.v[k] = phi[2] * x + phi[3] * v + g0[1] * self.f + g1[1] * f;
        }
        self.f = f;
    }

    /// Contact-point displacement (sum of the dofs), m.
    pub(crate) fn displacement(&self) -> f64 {
        self.x.iter().sum()
    }
}

/// Solves δ = δ* − c (C_H δ₊^{3/2} − P) for δ (c > 0): the left side minus the right is
/// increasing in δ, so the root is unique; Newton from the linear guess, safeguarded by
/// bisection. Loss of contact (δ < 0) when δ* + cP ≤ 0.
pub(crate) fn solve_contact(delta_star: f64, c: f64, c_h: f64, p: f64) -> f64 {
    let free = delta_star + c * p;
    if free <= 0.0 {
        return free;
    }
    let r = |d: f64| d - delta_star + c * (hertz(c_h, d) - p);
    // Bracket: r(0) = −free < 0, r(free) = c·F(free) > 0.
    let (mut lo, mut hi) = (0.0, free);
    let mut d = free.min((p / c_h).powf(2.0 / 3.0).max(0.0));
    for _ in 0..100 {
        let val = r(d);
        if val.abs() <= 1e-15 * free {
            break;
        }
        if val > 0.0 {
            hi = d;
        } else {
            lo = d;
        }
        let slope = 1.0 + c * 1.5 * c_h * d.max(0.0).sqrt();
        let mut next = d - val / slope;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - d).abs() <= 1e-16 * free.max(1e-30) {
            d = next;
            break;
        }
        d = next;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A static wheel load above 10 MN (no railway wheel carries a thousand tonnes) is refused
    /// naming `load`; 10 MN itself and the default load are taken.
    #[test]
    fn a_wheel_load_above_ten_meganewtons_is_refused() {
        for load in [1.0000001e7, 2e7, 1e9] {
            let e = Wheel {
                load,
                ..Wheel::default()
            }
            .validate()
            .expect_err("refused");
            assert_eq!(e.param, "load", "{load}: {e}");
        }
        for load in [1e7, Wheel::default().load] {
            assert!(
                Wheel {
                    load,
                    ..Wheel::default()
                }
                .validate()
                .is_ok(),
                "{load}"
            );
        }
    }

    #[test]
    fn contact_root_satisfies_the_equation() {
        let (ch, p) = (1e11, 1e5);
        for (ds, c) in [(1e-4, 1e-9), (3e-5, 5e-9), (-1e-4, 2e-9), (2e-3, 1e-12)] {
            let d = solve_contact(ds, c, ch, p);
            let res = d - ds + c * (hertz(ch, d) - p);
            assert!(res.abs() < 1e-12 * (ds.abs() + c * p), "{ds} {c}: {res}");
        }
    }

    #[test]
    fn static_compression_is_hertz_inverse() {
        let w = Wheel::default();
        assert!((hertz(w.c_h, w.static_compression()) / w.load - 1.0).abs() < 1e-12);
    }
}
