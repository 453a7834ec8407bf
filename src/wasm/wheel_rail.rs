//! The wheel–rail interaction's calls: the setup from the form's specs, the run and its
//! error figure's run, the sleeper loads, the vehicle, the specs' parsers.

use super::*;

/// `interaction({model, setup, resolution?, error_run?})` (setup as
/// [`crate::wheel_rail::interaction::Setup`]; `error_run` from `interactionErrorRun`) → every
/// field of [`crate::wheel_rail::interaction::Interaction`] in camelCase (`{dt, t, x, force,
/// wheel, rail, roughness, spectra: {f, force, wheel, rail}, harmonics: [{n, f, amplitude,
/// phase}], minForce, maxForce, lossTime, lossTimeWindow, firstLoss, staticCompression,
/// contactStiffness, settle, bandError, tail, axles, axleRounding, bodies, pairKernels,
/// pairCut, peaks: [{wheel, impact, kind, enter, leave, p1, tP1, p2, tP2, p1Error, p2Error}]}`, see
/// `to_page`)
/// and the `summary` line.
#[cfg(feature = "full")]
#[wasm_bindgen]
pub fn interaction(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::InteractionRequest = from_js(request, "request")?;
    let r = req.run().map_err(js_err)?;
    let obj = to_page(&r)?;
    let summary = crate::request::api::interaction_summary(&r);
    set(&Object::from(obj.clone()), "summary", &summary.into())?;
    Ok(obj)
}

/// `interactionSetup(specs, model)`: the interaction's inputs as the command line's options
/// ([`crate::request::api::InteractionSpecs`], keys `speed`, `wheel-mode`, `impact`, …, files
/// as their text) → the `setup` that `interaction` takes (checked as the run checks it, its
/// defects against `model`): the page's Wheel–rail form and the CLI assemble the request in
/// one place.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = interactionSetup)]
pub fn interaction_setup(specs: JsValue, model: JsValue) -> Result<JsValue, JsValue> {
    let specs: crate::request::api::InteractionSpecs = from_js(specs, "specs")?;
    let setup = specs.setup().map_err(js_err)?;
    // The run's own checks now, so that the page names a bad input before it computes.
    setup.validate().map_err(js_err)?;
    check_defects(model, &setup.defects)?;
    to_js(&setup)
}

/// `interactionCommandLine(specs)`: the options of `trackvib interaction` that repeat these
/// inputs (after the model's options).
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = interactionCommandLine)]
pub fn interaction_command_line(specs: JsValue) -> Result<String, JsValue> {
    let specs: crate::request::api::InteractionSpecs = from_js(specs, "specs")?;
    Ok(specs.command_line())
}

/// `interactionErrorRun({model, setup})` → `{dt, forces: [[…] per wheel]}`: the error
/// figure's run of the request's full-resolution run alone; the page rolls it in a second
/// worker and passes it on as the request's `error_run` (identical to rolling it there).
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = interactionErrorRun)]
pub fn interaction_error_run(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::InteractionRequest = from_js(request, "request")?;
    to_js(&req.error_run().map_err(js_err)?)
}

/// `interactionRoll({model, setup})`: rolls the full-resolution run without its error figure's
/// run and keeps it (what the page's worker does while the other one rolls the error figure's
/// run); `interaction` with that `error_run` then only adds the error figure.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = interactionRoll)]
pub fn interaction_roll(request: JsValue) -> Result<(), JsValue> {
    let req: crate::request::api::InteractionRequest = from_js(request, "request")?;
    req.prepare().map_err(js_err)
}

/// `forgetKernels()`: drops the kernels `interaction` keeps from its last runs (they are
/// reused by a request that changes only the roughness, impacts, defects, vehicle or
/// duration); the benchmark calls it to time a fresh build.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = forgetKernels)]
pub fn forget_kernels() {
    crate::wheel_rail::interaction::forget_kernels();
}

/// `sleeperLoads({model, setup, resolution?, error_run?})`: the interaction of the request and what the
/// sleeper nearest its first impact passes on ([`crate::wheel_rail::sleeper_loads`]) → `{sleeper, x, t,
/// wRail, fPad, fSubgrade, bandError}`, or null (no impact, or the run ends too soon).
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = sleeperLoads)]
pub fn sleeper_loads(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::InteractionRequest = from_js(request, "request")?;
    let r = req.run().map_err(js_err)?;
    let Some(s) = req.sleeper_loads(&r).map_err(js_err)? else {
        return Ok(JsValue::NULL);
    };
    let obj = Object::new();
    for (name, v) in [
        ("t", &s.t),
        ("wRail", &s.rows[0]),
        ("fPad", &s.rows[6]),
        ("fSubgrade", &s.rows[7]),
    ] {
        set(&obj, name, &Float64Array::from(v.as_slice()).into())?;
    }
    for (name, v) in [
        ("sleeper", s.sleeper as f64),
        ("x", s.x),
        ("bandError", s.band_error),
    ] {
        set(&obj, name, &v.into())?;
    }
    Ok(obj.into())
}

/// `vehiclePreset(name)`: a vehicle preset ("coach") as the object `setup.vehicle` takes.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = vehiclePreset)]
pub fn vehicle_preset(name: String) -> Result<JsValue, JsValue> {
    to_js(&crate::wheel_rail::vehicle::Vehicle::preset(&name).map_err(js_err)?)
}

/// `vehicleFrom(preset, changes)`: a vehicle preset with the CLI's --vehicle-set changes
/// ("coupler_k=2e6, c2*2"), checked, as the object `setup.vehicle` takes.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = vehicleFrom)]
pub fn vehicle_from(preset: String, changes: String) -> Result<JsValue, JsValue> {
    to_js(&crate::request::specs::vehicle(&preset, &changes).map_err(js_err)?)
}

/// `vehicleFields()`: the vehicle's parameters (name, SI unit, lo, hi, description).
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = vehicleFields)]
pub fn vehicle_fields() -> Result<JsValue, JsValue> {
    to_js(&crate::wheel_rail::vehicle::FIELDS)
}

/// `parseImpacts("flat:0.05:new:1; joint:10:0.01")`: the CLI's --impact specs, separated by
/// semicolons → the JSON array `interaction` takes in `setup.impacts`.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = parseImpacts)]
pub fn parse_impacts(text: String) -> Result<JsValue, JsValue> {
    to_js(&crate::request::specs::impacts(&text).map_err(js_err)?)
}

/// `interactionCsv({model, setup})`: the CLI's default CSV (the histories).
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = interactionCsv)]
pub fn interaction_csv(request: JsValue) -> Result<String, JsValue> {
    let req: crate::request::api::InteractionRequest = from_js(request, "request")?;
    // The CSV has no error figure: its run is skipped (the page's last run is kept).
    Ok(crate::request::api::interaction_csv(
        &req.run_without_figure().map_err(js_err)?,
    ))
}

/// `parseDefects("20:kb*0.01,cb*0.01; 25:kr=5e7")`: the CLI's --defect specs, separated by
/// semicolons → the JSON array `interaction` takes in `setup.defects` (checked against
/// `model`).
#[wasm_bindgen(js_name = parseDefects)]
pub fn parse_defects(text: String, model: JsValue) -> Result<JsValue, JsValue> {
    let defects = crate::request::specs::defects(&text).map_err(js_err)?;
    check_defects(model, &defects)?;
    to_js(&defects)
}

/// The defects fit the track of `model` (their sleepers and parameters).
fn check_defects(model: JsValue, defects: &[crate::track::defects::Defect]) -> Result<(), JsValue> {
    let v: serde_json::Value = from_js(model, "model")?;
    let p = crate::request::api::model(Some(&v)).map_err(js_err)?;
    crate::track::defects::check(&p, defects).map_err(js_err)?;
    Ok(())
}

/// `parseRoughness(spec, text?)`: a roughness as the CLI's --roughness spec (with a CSV file's
/// text for samples and bands) → the JSON object `interaction` takes in `setup.roughness`.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = parseRoughness)]
pub fn parse_roughness(spec: String, text: Option<String>) -> Result<JsValue, JsValue> {
    to_js(&crate::request::specs::roughness(&spec, text.as_deref()).map_err(js_err)?)
}

/// `parseWheelModes("400:150:0.02, 900:60:0.01")`: the CLI's --wheel-mode specs, separated by
/// commas → the array `interaction` takes in `setup.wheel.modes`.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = parseWheelModes)]
pub fn parse_wheel_modes(text: String) -> Result<JsValue, JsValue> {
    to_js(&crate::request::specs::wheel_modes(&text).map_err(js_err)?)
}
