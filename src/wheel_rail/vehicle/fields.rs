//! The vehicle's parameters as the front ends list them: name, SI unit, range, meaning.

use serde::Serialize;

/// One parameter of [`super::Vehicle`]: its name (the JSON field), SI unit, range and meaning (the
/// page's form and the validation come from this table).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Field {
    pub name: &'static str,
    pub unit: &'static str,
    pub lo: f64,
    pub hi: f64,
    pub description: &'static str,
}

const fn field(
    name: &'static str,
    unit: &'static str,
    lo: f64,
    hi: f64,
    description: &'static str,
) -> Field {
    Field {
        name,
        unit,
        lo,
        hi,
        description,
    }
}

/// The vehicle's parameters (the whole car's masses and inertias; springs per axle box, per
/// bogie side and per coupling). Ranges: physical at the bottom, generous at the top; two
/// lower bounds depend on others (bogie_half > axle_half + 0.05 m, car_length > the wheel
/// spread + 0.5 m).
pub const FIELDS: [Field; 15] = [
    field("body_mass", "kg", 1.0, 1e6, "car body mass"),
    field("body_pitch", "kg m²", 1.0, 1e9, "car body pitch inertia"),
    field("bogie_mass", "kg", 1.0, 1e5, "one bogie frame's mass"),
    field(
        "bogie_pitch",
        "kg m²",
        1.0,
        1e7,
        "one bogie frame's pitch inertia",
    ),
    field(
        "wheelset_mass",
        "kg",
        1.0,
        1e5,
        "one wheelset's mass (half of it on each rail)",
    ),
    field(
        "k1",
        "N/m",
        1e3,
        1e10,
        "primary suspension stiffness per axle box",
    ),
    field(
        "c1",
        "N s/m",
        0.0,
        1e8,
        "primary suspension damping per axle box",
    ),
    field(
        "k2",
        "N/m",
        1e3,
        1e10,
        "secondary suspension stiffness per bogie side",
    ),
    field(
        "c2",
        "N s/m",
        0.0,
        1e8,
        "secondary suspension damping per bogie side",
    ),
    field(
        "bogie_half",
        "m",
        0.15,
        50.0,
        "half the distance between the bogie centres",
    ),
    field("axle_half", "m", 0.1, 10.0, "half the bogie wheelbase"),
    field(
        "cars",
        "–",
        1.0,
        8.0,
        "cars in the train, one after another",
    ),
    field(
        "car_length",
        "m",
        1.0,
        100.0,
        "first wheel of one car to the next car's (default: the wheel spread + 5 m)",
    ),
    field(
        "coupler_k",
        "N/m",
        0.0,
        1e10,
        "vertical stiffness of the coupling between neighbouring bodies (0: uncoupled)",
    ),
    field(
        "coupler_c",
        "N s/m",
        0.0,
        1e8,
        "vertical damping of the coupling between neighbouring bodies",
    ),
];
