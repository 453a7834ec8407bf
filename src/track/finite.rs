//! A finite track of N bays (the paper's own route, §3: "50 sleeper bays"), to show what
//! truncation does. N + 1 identical supports at 0, d, …, N·d; the rail ends free (Q = M = 0)
//! directly above the two end supports. The load acts in bay b = ⌊(N − 1)/2⌋ (the middle bay
//! for odd N), at local position x ∈ [0, d) from its left support.
//!
//! Solved exactly per frequency by sweeping the end impedances (Q, M) = Z (w, θ) from each free
//! end to the load point (a Riccati sweep, stable in the sweep direction), then
//! (w, θ) = (Z_L − Z_R)⁻¹ g at the load.

use crate::error::Error;
use crate::params::Params;
use crate::track::periodic::split;
use crate::track::rail::{Rail, M2, M4};
use crate::track::support::Support;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

fn carry(t: &M4, z: &M2) -> Option<M2> {
    let u = t.fixed_view::<2, 2>(0, 0) + t.fixed_view::<2, 2>(0, 2) * z;
    let f = t.fixed_view::<2, 2>(2, 0) + t.fixed_view::<2, 2>(2, 2) * z;
    u.try_inverse().map(|ui| f * ui)
}

/// Driving-point receptance H(x, x) of the N-bay track at frequency f, m/N.
pub fn driving_point(p: &Params, f: f64, x: f64, bays: usize) -> Result<C64, Error> {
    if bays == 0 {
        return Err(Error::input("bays", "must be at least 1"));
    }
    let omega = C64::new(2.0 * PI * f, 0.0);
    let sgn = if f > 0.0 { 1.0 } else { 0.0 };
    let rail = Rail::new(p, omega, sgn);
    let k = Support::new(p, omega, sgn)?.k;
    let (_, local) = split(x, p.d);
    let b = (bays - 1) / 2;
    let singular = || {
        Error::param(
            "model",
            format!("finite track is singular at f = {f} Hz (an undamped resonance?)"),
        )
    };
    let (t_fwd, t_back) = (rail.transfer(p.d), rail.transfer(-p.d));
    // Left part: free end at 0⁻, then support 0, then b bays.
    let mut zl = k;
    for _ in 0..b {
        zl = carry(&t_fwd, &zl).ok_or_else(singular)? + k;
    }
    let zl = carry(&rail.transfer(local), &zl).ok_or_else(singular)?;
    // Right part: free end at N·d⁺, then supports N … b + 1 going left.
    let mut zr = -k;
    for _ in (b + 1)..bays {
        zr = carry(&t_back, &zr).ok_or_else(singular)? - k;
    }
    let zr = carry(&rail.transfer(-(p.d - local)), &zr).ok_or_else(singular)?;
    let h = (zl - zr).try_inverse().ok_or_else(singular)?[(0, 0)];
    Ok(h)
}
