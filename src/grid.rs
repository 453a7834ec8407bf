//! Frequency grids and position lists, as given on the command line or by the web page.

use crate::error::Error;

/// Largest frequency accepted, Hz (the Timoshenko rail is a model for f below a few kHz).
pub const F_MAX: f64 = 20_000.0;
/// Most points in one frequency grid.
pub const MAX_POINTS: usize = 1_000_000;
/// Most periodic-track solves one request may make (frequencies × curves of a sweep or a model
/// comparison): about 10 s natively, so that no request ties up the CLI or the page's worker.
pub const MAX_SOLVES: usize = 4_000_000;
/// Most frequencies × bays of one finite-track request (a bay costs about a sixteenth of a
/// periodic solve): the same 10 s.
pub const MAX_BAY_SOLVES: usize = 64_000_000;

/// Refuses a request of `work` units above `limit`, naming `flag` (what drives the cost);
/// `what` says what was counted.
pub(crate) fn check_work(work: usize, limit: usize, flag: &str, what: &str) -> Result<(), Error> {
    if work > limit {
        return Err(Error::input(
            flag,
            format!("{what} = {work:.1e} is too much work for one request (at most {limit:.0e}); ask for less"),
        ));
    }
    Ok(())
}

/// Frequencies fmin, fmin + df, …, up to fmax inclusive (within round-off).
pub fn frequencies(fmin: f64, fmax: f64, df: f64) -> Result<Vec<f64>, Error> {
    let flag = "freqs";
    if !fmin.is_finite() || fmin < 0.0 {
        return Err(Error::input(
            flag,
            format!("FMIN = {fmin} must be a finite number ≥ 0 Hz (0 is the static case)"),
        ));
    }
    if !fmax.is_finite() || fmax < fmin {
        return Err(Error::input(
            flag,
            format!("FMAX = {fmax} must be finite and ≥ FMIN = {fmin} Hz"),
        ));
    }
    if fmax > F_MAX {
        return Err(Error::input(
            flag,
            format!("FMAX = {fmax} Hz exceeds the limit of {F_MAX} Hz"),
        ));
    }
    if !df.is_finite() || df <= 0.0 {
        return Err(Error::input(
            flag,
            format!("DF = {df} must be a finite number > 0 Hz"),
        ));
    }
    let steps = ((fmax - fmin) / df + 1e-9).floor();
    if steps + 1.0 > MAX_POINTS as f64 {
        return Err(Error::input(
            flag,
            format!("gives {} points, more than {MAX_POINTS}", steps + 1.0),
        ));
    }
    Ok((0..=steps as usize).map(|i| fmin + i as f64 * df).collect())
}

/// Parses "FMIN:FMAX:DF" into its three numbers (checked).
pub fn parse_range(text: &str) -> Result<(f64, f64, f64), Error> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(Error::input(
            "freqs",
            format!("'{text}' is not of the form FMIN:FMAX:DF"),
        ));
    }
    let num = |s: &str, what: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| Error::input("freqs", format!("{what} '{s}' is not a number")))
    };
    let r = (
        num(parts[0], "FMIN")?,
        num(parts[1], "FMAX")?,
        num(parts[2], "DF")?,
    );
    frequencies(r.0, r.1, r.2)?;
    Ok(r)
}

/// Checks a list of positions along the rail, m.
pub(crate) fn positions(xs: &[f64], flag: &str) -> Result<(), Error> {
    if xs.is_empty() {
        return Err(Error::input(flag, "needs at least one position"));
    }
    if let Some(x) = xs.iter().find(|x| !x.is_finite()) {
        return Err(Error::input(
            flag,
            format!("position {x} is not a finite number"),
        ));
    }
    Ok(())
}

/// Parses "X1,X2,..." (metres).
pub fn parse_positions(text: &str, flag: &str) -> Result<Vec<f64>, Error> {
    let xs = text
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| Error::input(flag, format!("position '{s}' is not a number")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    positions(&xs, flag)?;
    Ok(xs)
}

/// Most positions in one request.
pub const MAX_POSITIONS: usize = 1000;
/// Largest |position| accepted, m.
pub const MAX_ABS_POSITION: f64 = 1e5;
/// Most bays of a finite track.
pub const MAX_BAYS: usize = 100_000;
/// Largest model JSON the CLI reads and the page imports (a model is about 2 kB).
pub const MAX_MODEL_BYTES: usize = 1 << 20;
/// Largest measured-data or roughness file the CLI reads and the page loads (16 MiB, about
/// half a million rows).
pub const MAX_DATA_BYTES: usize = 16 << 20;

/// Positions of a request: finite, at most [`MAX_POSITIONS`], within ±[`MAX_ABS_POSITION`].
pub(crate) fn check_positions(at: &[f64], flag: &str) -> Result<(), Error> {
    positions(at, flag)?;
    if at.len() > MAX_POSITIONS {
        return Err(Error::input(
            flag,
            format!("has {} positions, more than {MAX_POSITIONS}", at.len()),
        ));
    }
    if let Some(x) = at.iter().find(|x| x.abs() > MAX_ABS_POSITION) {
        return Err(Error::input(
            flag,
            format!("position {x} m is beyond ±{MAX_ABS_POSITION} m"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// "FMIN:FMAX:DF" into the grid, as the front ends read it.
    fn parse_frequencies(text: &str) -> Result<Vec<f64>, Error> {
        let (a, b, c) = parse_range(text)?;
        frequencies(a, b, c)
    }

    #[test]
    fn grids() {
        assert_eq!(parse_frequencies("1:1600:1").unwrap().len(), 1600);
        assert_eq!(parse_frequencies("0:1:0.1").unwrap().len(), 11);
        assert_eq!(parse_frequencies("5:5:1").unwrap(), vec![5.0]);
        for bad in [
            "10:1:1", "-1:5:1", "1:5:0", "1:5", "a:5:1", "1:5:-1", "1:nan:1", "0:1e6:1",
        ] {
            let e = parse_frequencies(bad).unwrap_err();
            assert_eq!(e.param, "freqs", "{bad}");
        }
        assert!(parse_positions("0.3, 0", "at").is_ok());
        assert!(parse_positions("0.3,x", "at").is_err());
        assert!(parse_positions("inf", "at").is_err());
    }
}
