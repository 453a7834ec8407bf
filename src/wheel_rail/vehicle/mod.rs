//! The standard vertical model of a railway car above its wheels (one rail: half the car):
//! car body (bounce, pitch) on two secondary suspensions, two bogie frames (bounce, pitch)
//! each on two primary suspensions, four wheelsets (bounce) on the rail through the Hertz
//! contacts — ten degrees of freedom per car; several cars roll one after another, uncoupled
//! or joined by vertical couplings between neighbouring bodies (a spring and a damper at the
//! midpoint between one car's last wheel and the next car's first, ±car_length/2 from the two
//! body centres).
//!
//! Conventions: displacements down positive from the static equilibrium on a rigid rail,
//! positions ξ measured backwards from the car's first wheel, a body's point ξ moving by
//! z + β(ξ − ξ_c) (β > 0 lowers the points behind its centre). Masses and pitch inertias are
//! the whole car's, halved for one rail; k₁, c₁ per axle box, k₂, c₂ per bogie side (one each
//! per rail). Static wheel load P = g (m_c/8 + m_b/4 + m_w/2) for this symmetric car.
//!
//! Each car (coupled cars: the whole train) is integrated exactly for contact forces linear
//! over a time step (as the lone wheel, [`crate::wheel_rail::wheel`]): x_{n+1} = Φ x_n + Γ₀ f_n + Γ₁ f_{n+1}
//! on its 20 states per car, Φ and Γ from RK4 on the linear ODE with 50 substeps per step (the
//! fastest vehicle mode, a wheelset on its primary springs, has ω dt ≈ 5e-3: far below RK4's
//! error scale). RK4 on a linear ODE with forces linear in time is one matrix R per substep on
//! the states augmented by the force and its slope, so Φ̃ = R⁵⁰ by repeated squaring.

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Standard gravity, m/s².
pub const G: f64 = 9.81;

/// A railway car's vertical model (see the module's conventions).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Car body mass and pitch inertia, kg, kg m².
    pub body_mass: f64,
    pub body_pitch: f64,
    /// One bogie frame's mass and pitch inertia, kg, kg m².
    pub bogie_mass: f64,
    pub bogie_pitch: f64,
    /// One wheelset's mass, kg.
    pub wheelset_mass: f64,
    /// Primary suspension per axle box: N/m, N s/m.
    pub k1: f64,
    pub c1: f64,
    /// Secondary suspension per bogie side: N/m, N s/m.
    pub k2: f64,
    pub c2: f64,
    /// Half the distance between the bogie centres, m.
    pub bogie_half: f64,
    /// Half the bogie wheelbase, m.
    pub axle_half: f64,
    /// Cars in the train (uncoupled, each this one).
    #[serde(default = "one_car")]
    pub cars: usize,
    /// Distance from one car's first wheel to the next car's, m (default: the car's own
    /// wheel spread plus 5 m).
    #[serde(default)]
    pub car_length: Option<f64>,
    /// Vertical coupling between neighbouring car bodies (the whole coupling, halved for one
    /// rail): N/m, N s/m; 0 and 0 leave the cars uncoupled.
    #[serde(default)]
    pub coupler_k: f64,
    #[serde(default)]
    pub coupler_c: f64,
}

fn one_car() -> usize {
    1
}

mod fields;
mod matrices;
mod state;

pub use fields::{Field, FIELDS};
pub(crate) use state::VehicleState;

impl Vehicle {
    /// A passenger coach: the parameters of Table 1 of F. Huo and H. Dai, "Formulation of a
    /// linearized model for vehicle–track interactions", Shock and Vibration, 2019, 2015465
    /// (vertical values: body 34.5 t, 1.5604e6 kg m²; bogie 3.5 t, 1722 kg m²; wheelset
    /// 2.2 t; k₁ 1.173 MN/m, c₁ 19.6 kN s/m; k₂ 0.61 MN/m, c₂ 9.8 kN s/m; bogie centres
    /// 2 × 8.75 m, wheelbase 2 × 1.25 m).
    pub fn coach() -> Self {
        Vehicle {
            body_mass: 34_500.0,
            body_pitch: 1.5604e6,
            bogie_mass: 3_500.0,
            bogie_pitch: 1_722.0,
            wheelset_mass: 2_200.0,
            k1: 1.173e6,
            c1: 19.6e3,
            k2: 0.61e6,
            c2: 9.8e3,
            bogie_half: 8.75,
            axle_half: 1.25,
            cars: 1,
            car_length: None,
            coupler_k: 0.0,
            coupler_c: 0.0,
        }
    }

    /// A heavy four-axle vehicle, the China Star high-speed train's power car (19.5 t per
    /// axle): the vertical parameters of W. Zhai, K. Wang and C. Cai, "Fundamentals of
    /// vehicle–track coupled dynamics", Vehicle System Dynamics 47(11), 2009, 1349–1376, as
    /// tabulated (per axle box and per bogie side) in D. Cantero's TTB-2D toolbox (body 59.3642
    /// t, 1.723e6 kg m²; bogie 5.6308 t, 9487 kg m²; wheelset 1.8435 t; k₁ 2.3996 MN/m, c₁ 30
    /// kN s/m; k₂ 0.8858 MN/m, c₂ 45 kN s/m; bogie centres 2 × 5.73 m, wheelbase 2 × 1.5 m).
    pub fn power_car() -> Self {
        Vehicle {
            body_mass: 59_364.2,
            body_pitch: 1.723e6,
            bogie_mass: 5_630.8,
            bogie_pitch: 9_487.0,
            wheelset_mass: 1_843.5,
            k1: 2.3996e6,
            c1: 30e3,
            k2: 0.8858e6,
            c2: 45e3,
            bogie_half: 5.73,
            axle_half: 1.5,
            cars: 1,
            car_length: None,
            coupler_k: 0.0,
            coupler_c: 0.0,
        }
    }

    /// The presets' names (the CLI's `--vehicle`, the page's list).
    pub const PRESETS: [&'static str; 2] = ["coach", "powercar"];

    /// The presets by name.
    pub fn preset(name: &str) -> Result<Self, Error> {
        match name {
            "coach" => Ok(Self::coach()),
            "powercar" => Ok(Self::power_car()),
            other => Err(Error::input(
                "vehicle",
                format!(
                    "'{other}' is not a vehicle preset ({})",
                    Self::PRESETS.join(", ")
                ),
            )),
        }
    }

    /// The field `name`'s value (the numbers of [`FIELDS`]; `car_length` as rolled).
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "body_mass" => self.body_mass,
            "body_pitch" => self.body_pitch,
            "bogie_mass" => self.bogie_mass,
            "bogie_pitch" => self.bogie_pitch,
            "wheelset_mass" => self.wheelset_mass,
            "k1" => self.k1,
            "c1" => self.c1,
            "k2" => self.k2,
            "c2" => self.c2,
            "bogie_half" => self.bogie_half,
            "axle_half" => self.axle_half,
            "cars" => self.cars as f64,
            "car_length" => self.car_length(),
            "coupler_k" => self.coupler_k,
            "coupler_c" => self.coupler_c,
            _ => return None,
        })
    }

    /// Sets the field `name` (checked by [`Vehicle::validate`], not here).
    pub fn set(&mut self, name: &str, v: f64) -> Result<(), Error> {
        let slot = match name {
            "body_mass" => &mut self.body_mass,
            "body_pitch" => &mut self.body_pitch,
            "bogie_mass" => &mut self.bogie_mass,
            "bogie_pitch" => &mut self.bogie_pitch,
            "wheelset_mass" => &mut self.wheelset_mass,
            "k1" => &mut self.k1,
            "c1" => &mut self.c1,
            "k2" => &mut self.k2,
            "c2" => &mut self.c2,
            "bogie_half" => &mut self.bogie_half,
            "axle_half" => &mut self.axle_half,
            "coupler_k" => &mut self.coupler_k,
            "coupler_c" => &mut self.coupler_c,
            "cars" => {
                if !(v.is_finite() && v.fract() == 0.0 && v >= 0.0) {
                    return Err(Error::input(
                        "vehicle",
                        format!("cars = {v}: a whole number"),
                    ));
                }
                self.cars = v as usize;
                return Ok(());
            }
            "car_length" => {
                self.car_length = Some(v);
                return Ok(());
            }
            other => {
                let names: Vec<&str> = FIELDS.iter().map(|f| f.name).collect();
                return Err(Error::input(
                    "vehicle",
                    format!(
                        "'{other}' is not a vehicle parameter ({})",
                        names.join(", ")
                    ),
                ));
            }
        };
        *slot = v;
        Ok(())
    }

    pub fn validate(&self) -> Result<(), Error> {
        let spread = 2.0 * (self.bogie_half + self.axle_half);
        for f in FIELDS {
            let v = self.get(f.name).unwrap_or(f64::NAN);
            // Two ranges follow from others: the bogies outside the axles, the cars apart.
            let lo = match f.name {
                "bogie_half" => self.axle_half + 0.05,
                "car_length" => spread + 0.5,
                _ => f.lo,
            };
            if !(v.is_finite() && v >= lo && v <= f.hi) {
                // Plain numbers where short (cars, metres), else exponents.
                let num = |x: f64| {
                    if x == x.round() && x.abs() < 1e5 {
                        format!("{x}")
                    } else {
                        format!("{x:e}")
                    }
                };
                let unit = if f.unit == "–" {
                    String::new()
                } else {
                    format!(" {}", f.unit)
                };
                return Err(Error::input(
                    "vehicle",
                    format!(
                        "{} = {v}{unit} must be in [{}, {}]{unit} ({})",
                        f.name,
                        num(lo),
                        num(f.hi),
                        f.description
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Static wheel load, N.
    pub fn wheel_load(&self) -> f64 {
        G * (self.body_mass / 8.0 + self.bogie_mass / 4.0 + self.wheelset_mass / 2.0)
    }

    /// The car's unsprung mass on one rail (half a wheelset), kg.
    pub fn unsprung(&self) -> f64 {
        0.5 * self.wheelset_mass
    }

    /// Whether the cars are joined (then they move as one system).
    pub(super) fn coupled(&self) -> bool {
        self.cars > 1 && (self.coupler_k > 0.0 || self.coupler_c > 0.0)
    }

    pub(super) fn car_length(&self) -> f64 {
        self.car_length
            .unwrap_or(2.0 * (self.bogie_half + self.axle_half) + 5.0)
    }

    /// Every wheel's distance behind the first, m (4 per car).
    pub fn wheel_positions(&self) -> Vec<f64> {
        let (lb, lt) = (self.bogie_half, self.axle_half);
        (0..self.cars)
            .flat_map(|c| {
                let base = c as f64 * self.car_length();
                [0.0, 2.0 * lt, 2.0 * lb, 2.0 * lb + 2.0 * lt].map(|x| base + x)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// The number of cars is a whole, non-negative, finite number: 2.5, −1, NaN and ∞ are
    /// refused naming `vehicle`; 2 is taken.
    #[test]
    fn cars_are_a_whole_number() {
        for v in [2.5, -1.0, f64::NAN, f64::INFINITY] {
            let e = Vehicle::coach().set("cars", v).expect_err("refused");
            assert_eq!(e.param, "vehicle", "{v}: {e}");
        }
        let mut car = Vehicle::coach();
        car.set("cars", 2.0).unwrap();
        assert_eq!(car.cars, 2);
    }

    /// The car's stiffness matrix: symmetric, no force for rigid motion of the whole car
    /// (bounce and pitch: nothing but the rail holds it), and with the wheelsets held a
    /// newton on the body lowers it by 1/(2k₂) + 1/(4k₁) (two secondaries, then four axle
    /// boxes, in series).
    /// Every preset is valid, and on a rigid rail its car's statics (gravity on the bodies'
    /// and bogies' masses, K solved with the wheelsets held) puts on each wheelset the load the
    /// closed form P − g m_w/2 gives: its share of the body and of one bogie; the power car's
    /// masses sum to 19.5 t per axle.
    #[test]
    fn presets_carry_their_weight_on_their_wheels() {
        for name in Vehicle::PRESETS {
            let v = Vehicle::preset(name).unwrap();
            v.validate().unwrap();
            let (m, _, k) = v.car_matrices();
            let f = DVector::from_fn(6, |i, _| if i % 2 == 0 { G * m[(i, i)] } else { 0.0 });
            let held = k.view((0, 0), (6, 6)).into_owned();
            let x = held.lu().solve(&f).unwrap();
            let reaction = -(k.view((6, 0), (4, 6)) * x);
            let expect = v.wheel_load() - G * 0.5 * v.wheelset_mass;
            for r in reaction.iter() {
                assert!(
                    (r - expect).abs() < 1e-9 * expect,
                    "{name}: {r} vs {expect}"
                );
            }
        }
        let axle = 2.0 * Vehicle::power_car().wheel_load() / G;
        assert!((axle - 19_500.0).abs() < 10.0, "{axle} kg");
    }

    #[test]
    fn stiffness_is_the_springs_in_series() {
        for v in Vehicle::PRESETS.map(|p| Vehicle::preset(p).unwrap()) {
            springs_in_series(&v);
        }
    }

    fn springs_in_series(v: &Vehicle) {
        let (_, _, k) = v.car_matrices();
        assert!((&k - k.transpose()).norm() < 1e-9 * k.norm());
        let (lb, lt) = (v.bogie_half, v.axle_half);
        let body_c = lb + lt;
        // Rigid bounce and pitch (about the body centre) of every body.
        let mut bounce = DVector::zeros(10);
        let mut pitch = DVector::zeros(10);
        let at = |xi: f64| xi - body_c;
        let points = [
            (0, body_c),
            (2, lt),
            (4, 2.0 * lb + lt),
            (6, 0.0),
            (7, 2.0 * lt),
            (8, 2.0 * lb),
            (9, 2.0 * lb + 2.0 * lt),
        ];
        for (i, xi) in points {
            bounce[i] = 1.0;
            pitch[i] = at(xi);
        }
        for i in [1, 3, 5] {
            pitch[i] = 1.0;
        }
        assert!((&k * bounce).norm() < 1e-6 && (&k * pitch).norm() < 1e-6);
        let held = k.view((0, 0), (6, 6)).into_owned();
        let mut f = DVector::zeros(6);
        f[0] = 1.0;
        let q = held.lu().solve(&f).unwrap();
        let expect = 0.5 / v.k2 + 0.25 / v.k1;
        assert!(
            (q[0] - expect).abs() < 1e-9 * expect,
            "{} vs {expect}",
            q[0]
        );
    }
}
