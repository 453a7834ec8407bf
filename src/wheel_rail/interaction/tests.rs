//! The entry points against each other: kept kernels and a prepared run against fresh builds,
//! an error figure's run rolled elsewhere against one rolled here, and the error figure
//! against the wheels' rounding.

use super::*;
use crate::time::plan::Resolution;

/// Kept kernels are reused only for the same track, start, band, memory, discretisation,
/// speed and wheel spacing: a run at 60 m/s after one at 80 m/s (and two wheels after one)
/// is bit-identical to the same run with nothing kept, and a second run on a new
/// roughness rolls on the kept kernels to the same result as a fresh build.
#[test]
fn kept_kernels_are_those_a_fresh_build_gives() {
    let p = Params::default();
    let setup = |speed: f64, axles: Vec<f64>, amplitude: f64| -> Setup {
        serde_json::from_value(serde_json::json!({
            "speed": speed, "duration": 0.03, "axles": axles,
            "roughness": {"kind": "harmonic", "wavelength": 0.1, "amplitude": amplitude},
        }))
        .unwrap()
    };
    let force = |s: &Setup| -> Vec<f64> {
        let r = interaction(&p, s).unwrap();
        let mut f = r.force.clone();
        for a in &r.axles {
            f.extend(&a.force);
        }
        f.push(r.band_error);
        f
    };
    let cases = [
        (setup(80.0, vec![], 5e-6), setup(60.0, vec![], 5e-6)),
        (setup(80.0, vec![], 5e-6), setup(80.0, vec![2.5], 5e-6)),
        (setup(80.0, vec![2.5], 5e-6), setup(80.0, vec![2.5], 2e-5)),
    ];
    for (first, second) in &cases {
        forget_kernels();
        force(first);
        let after = force(second);
        forget_kernels();
        let fresh = force(second);
        assert!(
            after.len() == fresh.len()
                && after
                    .iter()
                    .zip(&fresh)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
        );
    }
    // And the forces do depend on what changed (the check could fail).
    let (a, b) = (force(&cases[0].0), force(&cases[0].1));
    assert!(a.iter().zip(&b).any(|(x, y)| x != y));
}

/// The page rolls the error figure's run in a second worker while the first rolls the run
/// (`prepare`, `error_run`, then `interaction_given`): the same forces and error figure
/// as one call, bit for bit; an error figure's run of another setup is refused by name.
#[test]
fn an_error_run_rolled_elsewhere_is_the_one_rolled_here() {
    let p = Params::default();
    let setup = |axles: Vec<f64>, duration: f64| -> Setup {
        serde_json::from_value(serde_json::json!({
            "speed": 80.0, "duration": duration, "axles": axles,
            "roughness": {"kind": "harmonic", "wavelength": 0.1, "amplitude": 5e-6},
        }))
        .unwrap()
    };
    let bits = |r: &Interaction| -> Vec<u64> {
        let mut f = r.force.clone();
        for a in &r.axles {
            f.extend(&a.force);
            f.push(a.band_error);
        }
        f.push(r.band_error);
        f.iter().map(|x| x.to_bits()).collect()
    };
    let s = setup(vec![2.5], 0.03);
    let here = interaction(&p, &s).unwrap();
    forget_kernels();
    prepare(&p, &s).unwrap();
    let e = error_run(&p, &s).unwrap();
    let given = interaction_given(&p, &s, Resolution::Full, Some(&e)).unwrap();
    assert!(here.band_error.is_finite() && here.band_error > 0.0);
    assert_eq!(bits(&here), bits(&given));
    // The run kept by `prepare` serves only its own setup: after another one's (the same
    // kernels, another roughness) this one is rolled.
    let mut rougher = s.clone();
    rougher.roughness = serde_json::from_value(
        serde_json::json!({"kind": "harmonic", "wavelength": 0.1, "amplitude": 2e-5}),
    )
    .unwrap();
    prepare(&p, &rougher).unwrap();
    let again = interaction_given(&p, &s, Resolution::Full, Some(&e)).unwrap();
    assert_eq!(bits(&here), bits(&again));
    // Without the error figure (a CSV's export): the same histories.
    let alone = interaction_without_figure(&p, &s).unwrap();
    assert_eq!(here.force, alone.force);
    assert!(alone.band_error.is_infinite());
    for other in [setup(vec![], 0.03), setup(vec![2.5], 0.02)] {
        let err = interaction_given(&p, &other, Resolution::Full, Some(&e)).unwrap_err();
        assert_eq!(err.param, "error_run", "{err:?}");
    }
}

/// The error figure measures the discretisation, not where each run puts its wheels: two
/// wheels 2.5 m apart on a smooth rail (25/6 bays: both runs take a multiple of 6 steps per
/// bay; until issue 34 each rounded the second wheel to its own whole steps, 0.14 mm apart)
/// get the figure of two wheels 2.4 m apart (four bays: whole steps in both), within 1.5
/// times. (A spacing that is no whole number of d/120, 2.4137 m, still rounds its place on
/// the bay in each run: 1.36e-3 against 2.28e-4, see docs/validation.md.) Compared at the same time it was 6 times that, and a four-axle
/// power car's 40 times: the steep sleeper-passing force of a wheel shifted by a step's
/// fraction counted as error.
#[test]
fn error_figures_do_not_count_the_wheels_rounding() {
    let p = Params::default();
    let figure = |behind: f64| -> f64 {
        let s: Setup = serde_json::from_value(serde_json::json!({
            "speed": 80.0, "duration": 0.5, "axles": [behind],
            "roughness": {"kind": "smooth"},
        }))
        .unwrap();
        interaction(&p, &s).unwrap().band_error
    };
    let (whole, rounded) = (figure(2.4), figure(2.5));
    println!("2.5 m apart: {rounded:.2e}, 2.4 m: {whole:.2e}");
    assert!(
        rounded < 1.5 * whole,
        "2.5 m apart: {rounded:.2e}, 2.4 m: {whole:.2e}"
    );
}
