//! The wheel–rail interaction request and its one-paragraph summary.

use super::*;
use crate::wheel_rail::interaction::Interaction;

/// A wheel rolling over the track (wheel–rail interaction in the time domain).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionRequest {
    #[serde(default)]
    pub model: Option<Value>,
    pub setup: crate::wheel_rail::interaction::Setup,
    /// `preview`: the page's first answer while the user types (docs/usage.md).
    #[serde(default)]
    pub resolution: crate::time::plan::Resolution,
    /// The error figure's run, rolled elsewhere (the page's second worker, from
    /// [`InteractionRequest::error_run`] on the same model and setup); none: rolled here.
    #[serde(default)]
    pub error_run: Option<crate::wheel_rail::interaction::ErrorRun>,
}

impl InteractionRequest {
    pub fn run(&self) -> Result<crate::wheel_rail::interaction::Interaction, Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::interaction::interaction_given(
            &p,
            &self.setup,
            self.resolution,
            self.error_run.as_ref(),
        )
    }

    /// The run without its error figure (the histories a CSV carries; at the request's
    /// resolution).
    pub fn run_without_figure(&self) -> Result<crate::wheel_rail::interaction::Interaction, Error> {
        match self.resolution {
            crate::time::plan::Resolution::Full => {
                let p = model(self.model.as_ref())?;
                crate::wheel_rail::interaction::interaction_without_figure(&p, &self.setup)
            }
            crate::time::plan::Resolution::Preview => self.run(),
        }
    }

    /// The error figure's run of this request's full-resolution run alone.
    pub fn error_run(&self) -> Result<crate::wheel_rail::interaction::ErrorRun, Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::interaction::error_run(&p, &self.setup)
    }

    /// Rolls this request's full-resolution run without its error figure's run and keeps it.
    pub fn prepare(&self) -> Result<(), Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::interaction::prepare(&p, &self.setup)
    }

    /// What the sleeper nearest the first impact passes on, for this request's run `r`.
    pub fn sleeper_loads(
        &self,
        r: &crate::wheel_rail::interaction::Interaction,
    ) -> Result<Option<crate::wheel_rail::sleeper_loads::SleeperLoads>, Error> {
        let p = model(self.model.as_ref())?;
        crate::wheel_rail::sleeper_loads::sleeper_loads_as(&p, &self.setup, r, self.resolution)
    }
}

/// One paragraph for people: extremes, contact loss, harmonics, error estimates.
pub fn interaction_summary(r: &Interaction) -> String {
    let mut s = format!(
        "contact force {:.1} to {:.1} kN after {:.3} s; static Hertz compression {:.2} µm, k_H = {:.3e} N/m; ",
        r.min_force / 1e3,
        r.max_force / 1e3,
        r.settle,
        r.static_compression * 1e6,
        r.contact_stiffness
    );
    match r.first_loss {
        Some(t) => s.push_str(&format!(
            "contact LOST for {:.5} s after {:.3} s ({:.5} s in the whole run, first at {t:.5} s); ",
            r.loss_time_window, r.settle, r.loss_time
        )),
        None => s.push_str("contact never lost; "),
    }
    let h: Vec<String> = r
        .harmonics
        .iter()
        .skip(1)
        .take(4)
        .map(|h| format!("{:.0} Hz {:.2} kN", h.f, h.amplitude / 1e3))
        .collect();
    if !h.is_empty() {
        s.push_str(&format!("sleeper passing: {}; ", h.join(", ")));
    }
    s.push_str(&impacts_part(r));
    let largest = if r.axles.is_empty() {
        ""
    } else {
        ", the wheels' largest"
    };
    s.push_str(&format!(
        "step {:.3e} s; error bound {:.1e} of the static load (band and time step{largest}), kernel tail {:.1e}",
        r.dt, r.band_error, r.tail
    ));
    s.push_str(&further_wheels_part(r));
    s
}

/// The summary's impacts: the first four peaks (none: empty).
fn impacts_part(r: &Interaction) -> String {
    if r.peaks.is_empty() {
        return String::new();
    }
    let each: Vec<String> = r
        .peaks
        .iter()
        .take(4)
        .map(|k| {
            let within = |e: f64| {
                if e.is_finite() {
                    format!(" ± {:.2}", e / 1e3)
                } else {
                    String::new()
                }
            };
            format!(
                "wheel {} {} at {:.4} s P1 {:.1}{} kN, P2 {:.1}{} kN",
                k.wheel,
                k.kind,
                k.enter.max(0.0),
                k.p1 / 1e3,
                within(k.p1_error),
                k.p2 / 1e3,
                within(k.p2_error)
            )
        })
        .collect();
    let more = if r.peaks.len() > 4 {
        format!(" (and {} more: --output peaks)", r.peaks.len() - 4)
    } else {
        String::new()
    };
    let advice = r.band_advice.map_or(String::new(), |b| {
        format!(
            "; a P1's error figure is above {:.0e} of its dynamic peak P1 − P: --band {b:.0} brings it within",
            crate::wheel_rail::interaction::PEAK_TARGET
        )
    });
    format!(
        "impacts (P2 low-passed at {:.0} Hz): {}{more}{advice}; ",
        crate::wheel_rail::interaction::P2_CUTOFF,
        each.join("; ")
    )
}

/// The summary's further wheels, their rounding and pair kernels (one wheel: empty).
fn further_wheels_part(r: &Interaction) -> String {
    if r.axles.is_empty() {
        return String::new();
    }
    let each: Vec<String> = r
        .axles
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let lost = if a.first_loss.is_some() {
                format!(", contact lost {:.5} s", a.loss_time_window)
            } else {
                String::new()
            };
            format!(
                "wheel {} ({:.3} m behind) {:.1} to {:.1} kN{lost}, error bound {:.1e}",
                k + 2,
                a.behind,
                a.min_force / 1e3,
                a.max_force / 1e3,
                a.band_error
            )
        })
        .collect();
    // The wheels sit where asked; only where a spacing is no whole number of steps at any
    // step this band allows do their receivers of the track (the sleepers under them) round.
    let rounded = if r.axle_rounding > 0.0 {
        format!(
            "; each wheel's place on the bay within {:.2} mm (its roughness, impacts and pair kernels where asked)",
            r.axle_rounding * 1e3
        )
    } else {
        String::new()
    };
    format!(
        "; {}{rounded}; {} pair kernels (left out: those below {:.1e} of a wheel's own)",
        each.join("; "),
        r.pair_kernels,
        r.pair_cut.max(crate::wheel_rail::interaction::PAIR_CUT)
    )
}
