//! The text syntaxes of the command line's specs, read once here for both front ends (the CLI's
//! flags and the page's fields): roughness, track defects, wheel modes, fit ranges, measured
//! quantities, FROM:TO pairs. Each returns the object the requests take, or an error naming
//! the input.

use crate::analysis::fit::{Free, Quantity};
use crate::error::Error;
use crate::track::defects::Defect;
use crate::wheel_rail::impacts::{FlatShape, Impact};
use crate::wheel_rail::roughness::{parse_columns, Roughness, RoughnessSpectrum};
use crate::wheel_rail::vehicle::Vehicle;
use crate::wheel_rail::wheel::Mode;

/// The CLI's spec: `smooth`, `harmonic:λ:a[:φ]` (m, m, rad), `fra:CLASS[:SEED]`, or with a
/// file's text: `samples` (x m, r m rows) and `bands[:SEED]` (λ m, L dB re 1 µm rows).
pub fn roughness(spec: &str, file: Option<&str>) -> Result<Roughness, Error> {
    let parts: Vec<&str> = spec.split(':').collect();
    let num = |i: usize, what: &str| -> Result<f64, Error> {
        parts
            .get(i)
            .and_then(|s| s.trim().parse::<f64>().ok())
            .ok_or_else(|| {
                Error::input(
                    "roughness",
                    format!("'{spec}': {what} missing or not a number"),
                )
            })
    };
    let seed = |i: usize| -> Result<u64, Error> {
        match parts.get(i) {
            None => Ok(1),
            Some(s) => s.trim().parse().map_err(|_| {
                Error::input(
                    "roughness",
                    format!("'{spec}': seed must be a whole number"),
                )
            }),
        }
    };
    let file_text = || {
        file.ok_or_else(|| {
            Error::input("roughness-file", format!("'{spec}' needs `roughness-file`"))
        })
    };
    let r = match parts[0].trim() {
        "smooth" => Roughness::Smooth,
        "harmonic" => Roughness::Harmonic {
            wavelength: num(1, "wavelength (m)")?,
            amplitude: num(2, "amplitude (m)")?,
            phase: if parts.len() > 3 {
                num(3, "phase (rad)")?
            } else {
                0.0
            },
        },
        "fra" => Roughness::Random {
            spectrum: RoughnessSpectrum::Fra {
                class: num(1, "FRA class (1-6)")? as u8,
            },
            seed: seed(2)?,
        },
        "samples" => {
            let (x, r) = parse_columns(file_text()?, "roughness samples")?;
            Roughness::Samples { x, r }
        }
        "bands" => {
            let (wavelength, level) = parse_columns(file_text()?, "roughness bands")?;
            Roughness::Random {
                spectrum: RoughnessSpectrum::Bands { wavelength, level },
                seed: seed(1)?,
            }
        }
        other => {
            return Err(Error::input(
                "roughness",
                format!("'{other}' is not smooth, harmonic, fra, samples or bands"),
            ))
        }
    };
    r.validate()?;
    Ok(r)
}

/// `N:NAME=VALUE,NAME*FACTOR,…` (the CLI's --defect).
pub fn defect(spec: &str) -> Result<Defect, Error> {
    let bad = || {
        Error::input(
            "defect",
            format!("'{spec}' is not SLEEPER:NAME=VALUE,NAME*FACTOR,… (e.g. 0:kb*0.01)"),
        )
    };
    let (n, changes) = spec.split_once(':').ok_or_else(bad)?;
    let mut d = Defect {
        sleeper: n.trim().parse().map_err(|_| bad())?,
        ..Defect::default()
    };
    for c in changes.split(',').filter(|c| !c.trim().is_empty()) {
        if let Some((name, v)) = c.split_once('=') {
            d.set.insert(
                name.trim().to_string(),
                v.trim().parse().map_err(|_| bad())?,
            );
        } else if let Some((name, f)) = c.split_once('*') {
            d.scale.insert(
                name.trim().to_string(),
                f.trim().parse().map_err(|_| bad())?,
            );
        } else {
            return Err(bad());
        }
    }
    Ok(d)
}

/// Defect specs one per entry (the command line's repeated --defect).
pub fn defect_list(specs: &[String]) -> Result<Vec<Defect>, Error> {
    specs.iter().map(|s| defect(s)).collect()
}

/// Defect specs separated by semicolons (the page's field; empty items are skipped).
pub fn defects(text: &str) -> Result<Vec<Defect>, Error> {
    text.split(';')
        .filter(|s| !s.trim().is_empty())
        .map(defect)
        .collect()
}

/// A vehicle preset with changes `NAME=VALUE,NAME*FACTOR,…` (SI; the names of
/// [`crate::wheel_rail::vehicle::FIELDS`]; the CLI's --vehicle-set, the page's field), checked.
pub fn vehicle(preset: &str, changes: &str) -> Result<Vehicle, Error> {
    let mut v = Vehicle::preset(preset)?;
    let bad = |c: &str| {
        Error::input(
            "vehicle-set",
            format!("'{c}' is not NAME=VALUE or NAME*FACTOR (e.g. coupler_k=2e6, c2*2)"),
        )
    };
    for c in changes.split(',').map(str::trim).filter(|c| !c.is_empty()) {
        let (name, value) = if let Some((name, x)) = c.split_once('=') {
            let x: f64 = x.trim().parse().map_err(|_| bad(c))?;
            (name.trim(), x)
        } else if let Some((name, f)) = c.split_once('*') {
            let f: f64 = f.trim().parse().map_err(|_| bad(c))?;
            let name = name.trim();
            let now = v.get(name).ok_or_else(|| {
                Error::input(
                    "vehicle-set",
                    format!("'{name}' is not a vehicle parameter"),
                )
            })?;
            (name, now * f)
        } else {
            return Err(bad(c));
        };
        // A name the vehicle does not have is a fault of the changes, not of the preset.
        v.set(name, value)
            .map_err(|e| Error::input("vehicle-set", e.message))?;
    }
    v.validate()?;
    Ok(v)
}

/// `F:MASS:ZETA` (Hz, kg, –): one wheel mode (the CLI's --wheel-mode).
pub fn wheel_mode(spec: &str) -> Result<Mode, Error> {
    let v: Vec<f64> = spec
        .split(':')
        .filter_map(|x| x.trim().parse().ok())
        .collect();
    match v[..] {
        [f, mass, zeta] => Ok(Mode { f, mass, zeta }),
        _ => Err(Error::input(
            "wheel-mode",
            format!("'{spec}' is not F:MASS:ZETA"),
        )),
    }
}

/// Wheel modes separated by commas (the page's field; empty items are skipped).
pub fn wheel_modes(text: &str) -> Result<Vec<Mode>, Error> {
    text.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| wheel_mode(s.trim()))
        .collect()
}

/// One impact (the CLI's --impact; lengths and positions m, angles rad):
/// `flat:LENGTH[:new|worn[:FIRST[:WHEEL]]]` (FIRST: rolled distance at which the flat first
/// meets the rail; WHEEL: 1 = the first), `joint:AT:ANGLE[:ANGLE_OUT[:LENGTH]]`,
/// `step:AT:HEIGHT`, `gap:AT:LENGTH`, `weld:AT:LENGTH:HEIGHT`.
pub fn impact(spec: &str) -> Result<Impact, Error> {
    let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
    let bad = || {
        Error::input(
            "impact",
            format!("'{spec}' is not flat:LENGTH[:new|worn[:FIRST[:WHEEL]]], joint:AT:ANGLE[:ANGLE_OUT[:LENGTH]], step:AT:HEIGHT, gap:AT:LENGTH or weld:AT:LENGTH:HEIGHT"),
        )
    };
    let num = |i: usize| -> Result<f64, Error> {
        parts
            .get(i)
            .and_then(|t| t.parse::<f64>().ok())
            .ok_or_else(bad)
    };
    let opt = |i: usize, default: f64| -> Result<f64, Error> {
        if parts.len() > i {
            num(i)
        } else {
            Ok(default)
        }
    };
    let count = |lo: usize, hi: usize| {
        if (lo..=hi).contains(&parts.len()) {
            Ok(())
        } else {
            Err(bad())
        }
    };
    Ok(match parts[0] {
        "flat" => {
            count(2, 5)?;
            let shape = match parts.get(2).copied().unwrap_or("new") {
                "new" => FlatShape::New,
                "worn" => FlatShape::Worn,
                _ => return Err(bad()),
            };
            let wheel = match parts.get(4) {
                Some(t) => t.parse::<usize>().map_err(|_| bad())?,
                None => 1,
            };
            Impact::Flat {
                wheel,
                length: num(1)?,
                shape,
                first: opt(3, 0.0)?,
            }
        }
        "joint" => {
            count(3, 5)?;
            let angle_in = num(2)?;
            Impact::Joint {
                at: num(1)?,
                angle_in,
                angle_out: opt(3, angle_in)?,
                length: opt(4, 0.5)?,
            }
        }
        "step" => {
            count(3, 3)?;
            Impact::Step {
                at: num(1)?,
                height: num(2)?,
            }
        }
        "gap" => {
            count(3, 3)?;
            Impact::Gap {
                at: num(1)?,
                length: num(2)?,
            }
        }
        "weld" => {
            count(4, 4)?;
            Impact::Weld {
                at: num(1)?,
                length: num(2)?,
                height: num(3)?,
            }
        }
        _ => return Err(bad()),
    })
}

/// Impacts separated by `;` (the page's field; empty items are skipped).
pub fn impacts(text: &str) -> Result<Vec<Impact>, Error> {
    text.split(';')
        .filter(|s| !s.trim().is_empty())
        .map(|s| impact(s.trim()))
        .collect()
}

/// `NAME:LO:HI,…`: the parameters to fit and their bounds (the CLI's --fit).
pub fn fit_ranges(text: &str) -> Result<Vec<Free>, Error> {
    text.split(',')
        .map(|item| {
            let parts: Vec<&str> = item.split(':').map(str::trim).collect();
            let parsed = match parts[..] {
                [name, lo, hi] => {
                    lo.parse::<f64>()
                        .ok()
                        .zip(hi.parse::<f64>().ok())
                        .map(|(lo, hi)| Free {
                            name: name.to_string(),
                            lo,
                            hi,
                        })
                }
                _ => None,
            };
            parsed.ok_or_else(|| Error::input("fit", format!("'{item}' is not NAME:LO:HI")))
        })
        .collect()
}

/// `receptance`, `mobility` or `accelerance` (the CLI's --quantity).
pub fn quantity(text: &str) -> Result<Quantity, Error> {
    serde_json::from_value(serde_json::Value::String(text.to_string())).map_err(|_| {
        Error::input(
            "quantity",
            format!("'{text}' is not receptance, mobility or accelerance"),
        )
    })
}

/// "A:B" → (A, B), or an error naming `flag` and the expected `form` (--range, --bands).
pub fn pair(text: &str, flag: &str, form: &str) -> Result<(f64, f64), Error> {
    text.split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse().ok()?, b.trim().parse().ok()?)))
        .ok_or_else(|| Error::input(flag, format!("'{text}' is not {form}")))
}
