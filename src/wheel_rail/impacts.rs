//! Discrete irregularities that cause impact loads: wheel flats (on a wheel, once per
//! revolution), dipped rail joints, steps, gaps and welds (on the rail). Each is a vertical
//! profile r (m, up positive: a bump raises the compression) added to the roughness under the
//! wheel that meets it, as the interaction takes roughness.
//!
//! Geometry (wheel radius R, rigid wheel rolling without slip, rolled distance s = R θ):
//! - new (sharp-edged) flat of length L: a chord of half-angle β, sin β = L/2R; while the
//!   chord is under the wheel the wheel pivots about its edges, so the contact point is
//!   lowered by r = R cos(β − |θ|) − R for |θ| < β (depth R(1 − cos β) ≈ L²/8R at the
//!   centre, a kink there);
//! - worn (rounded) flat of length L: r = −(d/2)(1 + cos(2πu/L)) for |u| < L/2, d = L²/16R
//!   (half the new flat's depth: the relation used for worn flats);
//! - dipped joint at x_j: the rail falls at slope α₁ over `length` before the joint and rises
//!   at slope α₂ after it (total dip angle α₁ + α₂, depth α₁·length);
//! - step of height h at x_j (h > 0: the rail after the joint is higher): up, the wheel rides
//!   onto the edge on its circle, r = √(R² − (x_j − x)²) − (R − h) before x_j; down, r drops
//!   by |h| at x_j (the wheel flies, and lands: contact loss);
//! - gap of length g at x_j: over the gap the wheel rests on the nearer edge,
//!   r = √(R² − (x − e)²) − R (e the edge);
//! - weld at x_w of length L and height h: r = (h/2)(1 − cos(2π(x − x_w)/L)) on [x_w, x_w + L].

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Shape of a wheel flat.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FlatShape {
    New,
    Worn,
}

/// A discrete irregularity of a wheel or of the rail.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Impact {
    /// A flat on wheel `wheel` (1 = the first), `length` m, first under the contact after the
    /// wheel has rolled `first` m (its angular position at the start: first/R rad ahead).
    Flat {
        #[serde(default = "first_wheel")]
        wheel: usize,
        length: f64,
        #[serde(default = "new_flat")]
        shape: FlatShape,
        #[serde(default)]
        first: f64,
    },
    /// A dipped joint at `at` m: slopes `angle_in`, `angle_out` (rad) over `length` m.
    Joint {
        at: f64,
        angle_in: f64,
        angle_out: f64,
        #[serde(default = "half_metre")]
        length: f64,
    },
    /// A height mismatch of `height` m at `at` m (positive: a step up).
    Step { at: f64, height: f64 },
    /// A gap of `length` m starting at `at` m.
    Gap { at: f64, length: f64 },
    /// A weld: a cosine bump of `height` m (negative: a dip) over `length` m from `at` m.
    Weld { at: f64, length: f64, height: f64 },
}

/// How far after a dipped joint the rail has risen back, m: the dip's depth at slope
/// `angle_out` (0 without a rise).
fn joint_rise(angle_in: f64, angle_out: f64, length: f64) -> f64 {
    if angle_out > 0.0 {
        angle_in * length / angle_out
    } else {
        0.0
    }
}

/// How far before a step up of `height` a wheel of `radius` first touches its edge, m (0 for a
/// step down).
fn step_reach(radius: f64, height: f64) -> f64 {
    (2.0 * radius * height - height * height).max(0.0).sqrt()
}

fn first_wheel() -> usize {
    1
}
fn new_flat() -> FlatShape {
    FlatShape::New
}
fn half_metre() -> f64 {
    0.5
}

impl Impact {
    /// Checks the geometry against the wheel radius `radius` and the number of wheels.
    pub fn validate(&self, radius: f64, wheels: usize) -> Result<(), Error> {
        let bad = |what: String| Err(Error::input("impact", what));
        let finite_pos = |v: f64, hi: f64| v.is_finite() && v > 0.0 && v <= hi;
        match *self {
            Impact::Flat {
                wheel,
                length,
                first,
                ..
            } => {
                if wheel == 0 || wheel > wheels {
                    return bad(format!(
                        "flat on wheel {wheel}: the wheels are 1 to {wheels}"
                    ));
                }
                if !finite_pos(length, radius) {
                    return bad(format!(
                        "flat length {length} m must be in (0, {radius}] m (at most the wheel radius; a flat longer than that is no longer a flat)"
                    ));
                }
                if !(first.is_finite() && first.abs() <= 1e5) {
                    return bad(format!("flat position {first} m must be finite"));
                }
            }
            Impact::Joint {
                at,
                angle_in,
                angle_out,
                length,
            } => {
                let ok = |a: f64| a.is_finite() && (0.0..=0.1).contains(&a);
                if !(at.is_finite() && ok(angle_in) && ok(angle_out) && finite_pos(length, 10.0)) {
                    return bad(format!(
                        "joint at {at} m: dip angles {angle_in}, {angle_out} rad must be in [0, 0.1], length {length} m in (0, 10]"
                    ));
                }
            }
            Impact::Step { at, height } => {
                if !(at.is_finite() && height.is_finite() && height.abs() <= 0.01) {
                    return bad(format!(
                        "step at {at} m: height {height} m must be within ±0.01 m"
                    ));
                }
            }
            Impact::Gap { at, length } => {
                if !(at.is_finite() && finite_pos(length, radius)) {
                    return bad(format!(
                        "gap at {at} m: length {length} m must be in (0, {radius}] m"
                    ));
                }
            }
            Impact::Weld { at, length, height } => {
                if !(at.is_finite() && finite_pos(length, 10.0) && height.abs() <= 0.01) {
                    return bad(format!(
                        "weld at {at} m: length {length} m in (0, 10], height {height} m within ±0.01 m"
                    ));
                }
            }
        }
        Ok(())
    }

    /// The kind's name, as in a request ("flat", "joint", "step", "gap", "weld").
    pub fn kind(&self) -> &'static str {
        match self {
            Impact::Flat { .. } => "flat",
            Impact::Joint { .. } => "joint",
            Impact::Step { .. } => "step",
            Impact::Gap { .. } => "gap",
            Impact::Weld { .. } => "weld",
        }
    }

    /// When wheel `wheel` (1-based), starting at x_start and rolling at v > 0 for `duration`
    /// s, is on the irregularity: (enter, leave) in s, the passes that overlap [0, duration]
    /// (a flat once per revolution, a rail impact once). Where the profile is not zero: a
    /// flat over its length around each revolution's centre; a joint from the start of its
    /// dip to the end of its rise; a step up from where the wheel first touches the edge to
    /// the edge, a step down at the edge; a gap and a weld over their length.
    pub fn passes(
        &self,
        wheel: usize,
        x_start: f64,
        v: f64,
        duration: f64,
        radius: f64,
    ) -> Vec<(f64, f64)> {
        let rail = |a: f64, b: f64| -> Vec<(f64, f64)> {
            let (t0, t1) = ((a - x_start) / v, (b - x_start) / v);
            if t1 >= 0.0 && t0 <= duration {
                vec![(t0, t1)]
            } else {
                vec![]
            }
        };
        match *self {
            Impact::Flat {
                wheel: on,
                length,
                first,
                ..
            } => {
                if on != wheel {
                    return vec![];
                }
                let c = 2.0 * PI * radius;
                let k0 = ((-0.5 * length - first) / c).ceil() as i64;
                (k0..)
                    .map(|k| first + k as f64 * c)
                    .take_while(|s| (s - 0.5 * length) / v <= duration)
                    .map(|s| ((s - 0.5 * length) / v, (s + 0.5 * length) / v))
                    .collect()
            }
            Impact::Joint {
                at,
                angle_in,
                angle_out,
                length,
            } => rail(at - length, at + joint_rise(angle_in, angle_out, length)),
            Impact::Step { at, height } => rail(at - step_reach(radius, height), at),
            Impact::Gap { at, length } | Impact::Weld { at, length, .. } => rail(at, at + length),
        }
    }

    /// The profile under wheel `wheel` (1-based) at rail position x after it has rolled s, m.
    pub fn at(&self, wheel: usize, x: f64, s: f64, radius: f64) -> f64 {
        let r = radius;
        match *self {
            Impact::Flat {
                wheel: on,
                length,
                shape,
                first,
            } => {
                if on != wheel {
                    return 0.0;
                }
                let c = 2.0 * PI * r;
                let u = (s - first + 0.5 * c).rem_euclid(c) - 0.5 * c;
                flat_depth(shape, length, r, u)
            }
            Impact::Joint {
                at,
                angle_in,
                angle_out,
                length,
            } => {
                let depth = angle_in * length;
                if x > at - length && x <= at {
                    -angle_in * (x - (at - length))
                } else if x > at && x < at + joint_rise(angle_in, angle_out, length) {
                    -depth + angle_out * (x - at)
                } else {
                    0.0
                }
            }
            Impact::Step { at, height } => step_height(at, height, r, x),
            Impact::Gap { at, length } => {
                if x > at && x < at + length {
                    let e = (x - at).min(at + length - x);
                    (r * r - e * e).sqrt() - r
                } else {
                    0.0
                }
            }
            Impact::Weld { at, length, height } => {
                if x >= at && x <= at + length {
                    0.5 * height * (1.0 - (2.0 * PI * (x - at) / length).cos())
                } else {
                    0.0
                }
            }
        }
    }
}

/// A flat's depth at `u` (m of the wheel's circumference from its middle): a new flat's chord
/// (the circle cut by a chord of `length`), or a worn one's raised cosine of depth l²/16r.
fn flat_depth(shape: FlatShape, length: f64, r: f64, u: f64) -> f64 {
    match shape {
        FlatShape::New => {
            let beta = (0.5 * length / r).asin();
            let th = (u / r).abs();
            if th < beta {
                r * (beta - th).cos() - r
            } else {
                0.0
            }
        }
        FlatShape::Worn => {
            if u.abs() < 0.5 * length {
                let d = length * length / (16.0 * r);
                -0.5 * d * (1.0 + (2.0 * PI * u / length).cos())
            } else {
                0.0
            }
        }
    }
}

/// A step's height under the contact at x: a step up is met by the wheel's circle before it
/// (the contact climbs its edge); a step down is the lower rail from `at` on.
fn step_height(at: f64, height: f64, r: f64, x: f64) -> f64 {
    if height >= 0.0 {
        let reach = step_reach(r, height);
        if x >= at {
            height
        } else if x > at - reach {
            (r * r - (at - x) * (at - x)).sqrt() - (r - height)
        } else {
            0.0
        }
    } else if x >= at {
        height
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Depths and continuity: the new flat is the chord's sagitta deep and continuous at its
    /// edges; the worn one L²/16R; the step up meets the upper rail on the wheel's circle; the
    /// joint's rise ends at zero.
    #[test]
    fn profiles_have_their_geometric_depths() {
        let r = 0.46;
        let flat = Impact::Flat {
            wheel: 1,
            length: 0.05,
            shape: FlatShape::New,
            first: 1.0,
        };
        let sag = r - (r * r - 0.025f64 * 0.025).sqrt();
        assert!((flat.at(1, 0.0, 1.0, r) + sag).abs() < 1e-15);
        assert!((flat.at(1, 0.0, 1.0 + 2.0 * PI * r, r) + sag).abs() < 1e-12);
        let beta = (0.025f64 / r).asin();
        assert!(flat.at(1, 0.0, 1.0 + beta * r * (1.0 - 1e-9), r).abs() < 1e-12);
        assert_eq!(flat.at(2, 0.0, 1.0, r), 0.0);
        let worn = Impact::Flat {
            wheel: 1,
            length: 0.05,
            shape: FlatShape::Worn,
            first: 0.0,
        };
        assert!((worn.at(1, 0.0, 0.0, r) + 0.0025 / (16.0 * r)).abs() < 1e-15);
        let step = Impact::Step {
            at: 2.0,
            height: 1e-3,
        };
        let reach = (2.0 * r * 1e-3 - 1e-6f64).sqrt();
        assert!(step.at(1, 2.0 - reach, 0.0, r).abs() < 1e-12);
        assert!((step.at(1, 2.0 - 1e-12, 0.0, r) - 1e-3).abs() < 1e-9);
        let joint = Impact::Joint {
            at: 5.0,
            angle_in: 0.01,
            angle_out: 0.005,
            length: 0.5,
        };
        assert!((joint.at(1, 5.0, 0.0, r) + 0.005).abs() < 1e-15);
        assert!(joint.at(1, 5.0 + 1.0 - 1e-9, 0.0, r).abs() < 1e-10);
    }

    /// The passes bracket exactly where the profile is not zero: a flat on each revolution
    /// within the run, a joint from its dip to the end of its rise.
    #[test]
    fn passes_bracket_the_profile() {
        let r = 0.46;
        let (v, duration) = (20.0, 1.0);
        let flat = Impact::Flat {
            wheel: 1,
            length: 0.05,
            shape: FlatShape::Worn,
            first: 1.0,
        };
        let p = flat.passes(1, 0.0, v, duration, r);
        let c = 2.0 * PI * r;
        // Revolutions centred at 1 + k c ≤ 20 m + L/2: k = 0 … 6.
        assert_eq!(p.len(), 7);
        for (k, (t0, t1)) in p.iter().enumerate() {
            let centre = 1.0 + k as f64 * c;
            assert!((0.5 * (t0 + t1) * v - centre).abs() < 1e-12);
            let inside = flat.at(1, 0.0, 0.5 * (t0 + t1) * v, r);
            let before = flat.at(1, 0.0, t0 * v - 1e-9, r);
            assert!(inside < 0.0 && before == 0.0);
        }
        assert!(flat.passes(2, 0.0, v, duration, r).is_empty());
        let joint = Impact::Joint {
            at: 5.0,
            angle_in: 0.01,
            angle_out: 0.005,
            length: 0.5,
        };
        let [(t0, t1)] = joint.passes(1, 1.0, v, duration, r)[..] else {
            panic!("one pass")
        };
        assert!((t0 * v + 1.0 - 4.5).abs() < 1e-12 && (t1 * v + 1.0 - 6.0).abs() < 1e-12);
        assert!(joint.at(1, t0 * v + 1.0 - 1e-9, 0.0, r) == 0.0);
        assert!(joint.at(1, t0 * v + 1.0 + 1e-6, 0.0, r) < 0.0);
        assert!(joint.passes(1, 100.0, v, duration, r).is_empty());
    }
}
