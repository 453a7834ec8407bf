//! WebAssembly API (wasm-bindgen): the same requests as the CLI, from JS with plain objects.
//! Results come back as Float64Arrays; every error is a JS exception carrying the message
//! (which names the parameter). Nothing here computes: it converts and calls `api`.
//!
//! The page loads two builds of this module: without the `full` feature (what the first views
//! need, so the first plot comes after a small download) and with it (adds the wheel–rail
//! interaction and the fitting: `interaction`, `interactionCsv`, `parseRoughness`,
//! `parseMeasured`, `fit`, `fitCsv`), fetched when the Wheel–rail or Measured & fit view opens.

use crate::error::Error;
use crate::params::{Params, PARAMS, PRESETS};
use crate::request::api::{
    HistoryRequest, MovingRequest, ReceptanceRequest, ReceptanceResult, SupportReceptanceRequest,
};
use js_sys::{Array, Float64Array, Object, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Errors reach JS as an `Error` whose `message` is the whole text and whose `param` names the
/// parameter, flag or field it is about (`detail` is the message without it), so the page
/// marks the field from `param` instead of re-reading the first word of the text.
fn js_err(e: Error) -> JsValue {
    let err = js_sys::Error::new(&crate::request::describe(&e));
    // Setting a property on a fresh Error object cannot fail.
    let _ = Reflect::set(&err, &"param".into(), &crate::request::named(&e).into());
    let _ = Reflect::set(&err, &"detail".into(), &crate::request::detail(&e).into());
    err.into()
}

fn from_js<T: serde::de::DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(v).map_err(|e| js_err(Error::param(what, e.to_string())))
}

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsValue> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| js_err(Error::param("internal", e.to_string())))
}

/// A result as the page reads it, from the result's own `Serialize`: its fields with their
/// names in camelCase (`min_force` → `minForce`, `t_p1` → `tP1`), arrays of numbers as
/// Float64Array, `None` as null. The numbers are the result's, bit for bit.
fn to_page<T: Serialize>(v: &T) -> Result<JsValue, JsValue> {
    page_form(to_js(v)?)
}

fn page_form(v: JsValue) -> Result<JsValue, JsValue> {
    if Array::is_array(&v) {
        let a = Array::from(&v);
        let numbers = a.length() > 0 && a.every(&mut |x, _, _| x.as_f64().is_some());
        if numbers {
            return Ok(Float64Array::new(&a).into());
        }
        let out = Array::new();
        for x in a.iter() {
            out.push(&page_form(x)?);
        }
        return Ok(out.into());
    }
    if !v.is_object() {
        return Ok(v);
    }
    let out = Object::new();
    for entry in Object::entries(&Object::from(v)).iter() {
        let pair = Array::from(&entry);
        let key = pair.get(0).as_string().unwrap_or_default();
        set(&out, &camel_case(&key), &page_form(pair.get(1))?)?;
    }
    Ok(out.into())
}

/// `min_force` → `minForce`.
fn camel_case(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut up = false;
    for c in name.chars() {
        match c {
            '_' => up = true,
            c if up => {
                out.extend(c.to_uppercase());
                up = false;
            }
            c => out.push(c),
        }
    }
    out
}

fn set(obj: &Object, key: &str, value: &JsValue) -> Result<(), JsValue> {
    Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| js_err(Error::param("internal", "cannot build the result object")))
}

fn arrays(rows: &[Vec<f64>]) -> Array {
    rows.iter()
        .map(|r| JsValue::from(Float64Array::from(r.as_slice())))
        .collect()
}

fn receptance_object(r: &ReceptanceResult) -> Result<JsValue, JsValue> {
    let obj = Object::new();
    set(&obj, "f", &Float64Array::from(r.f.as_slice()).into())?;
    set(&obj, "at", &Float64Array::from(r.at.as_slice()).into())?;
    set(&obj, "re", &arrays(&r.re).into())?;
    set(&obj, "im", &arrays(&r.im).into())?;
    Ok(obj.into())
}

/// `receptance({model, fmin, fmax, df, at: [...], method?, bays?})` →
/// `{f, at, re: [Float64Array per position], im: [...]}` (m/N).
#[wasm_bindgen]
pub fn receptance(request: JsValue) -> Result<JsValue, JsValue> {
    let req: ReceptanceRequest = from_js(request, "request")?;
    receptance_object(&req.run().map_err(js_err)?)
}

/// `movingReceptance({model, speed, fmin, fmax, df, at})` → as `receptance`, plus
/// `bandError`, `tail` (error estimates) and `fStop`, `dfGrid` (the Green's-function grid).
#[wasm_bindgen(js_name = movingReceptance)]
pub fn moving_receptance(request: JsValue) -> Result<JsValue, JsValue> {
    let req: MovingRequest = from_js(request, "request")?;
    let r = req.run().map_err(js_err)?;
    let obj = receptance_object(&r.table)?;
    let o: &Object = obj.unchecked_ref();
    set(o, "bandError", &r.band_error.into())?;
    set(o, "tail", &r.tail.into())?;
    set(o, "fStop", &r.window.f_stop.into())?;
    set(o, "dfGrid", &r.window.df.into())?;
    Ok(obj)
}

/// `history({model, speed, force: {kind: "harmonic", freq, amplitude?, static?, phase?} |
/// {kind: "samples", dt, values}, duration, x0?, dt?})` → `{t, x, w, bandError, fStop}`.
#[wasm_bindgen]
pub fn history(request: JsValue) -> Result<JsValue, JsValue> {
    let req: HistoryRequest = from_js(request, "request")?;
    let h = req.run().map_err(js_err)?;
    let obj = Object::new();
    set(&obj, "t", &Float64Array::from(h.t.as_slice()).into())?;
    set(&obj, "x", &Float64Array::from(h.x.as_slice()).into())?;
    set(&obj, "w", &Float64Array::from(h.w.as_slice()).into())?;
    set(&obj, "bandError", &h.band_error.into())?;
    set(&obj, "fStop", &h.window.f_stop.into())?;
    Ok(obj.into())
}

/// `supportReceptance({model, fmin, fmax, df, source?})` → `{f, source, re, im}` with rows
/// rail w at the sleeper x = 0, then its support dofs x, z, α, u, v, per unit force at
/// `source` (m/N, rad/N).
#[wasm_bindgen(js_name = supportReceptance)]
pub fn support_receptance(request: JsValue) -> Result<JsValue, JsValue> {
    let req: SupportReceptanceRequest = from_js(request, "request")?;
    let r = req.run().map_err(js_err)?;
    let (re, im) = crate::request::api::split_complex(&r.rows);
    let obj = Object::new();
    set(&obj, "f", &Float64Array::from(r.f.as_slice()).into())?;
    set(&obj, "source", &r.source.into())?;
    set(&obj, "re", &arrays(&re).into())?;
    set(&obj, "im", &arrays(&im).into())?;
    Ok(obj.into())
}

#[wasm_bindgen(js_name = supportReceptanceCsv)]
pub fn support_receptance_csv(request: JsValue) -> Result<String, JsValue> {
    let req: SupportReceptanceRequest = from_js(request, "request")?;
    Ok(crate::request::api::support_receptance_csv(
        &req.run().map_err(js_err)?,
    ))
}

/// `notable(f, mag, fPinnedPinned, minProminenceDb)` → `[{kind, f, level_db, prominence_db}]`:
/// resonances, anti-resonances and the pinned-pinned peak found from a curve.
#[wasm_bindgen]
pub fn notable(
    f: &[f64],
    mag: &[f64],
    f_pp: f64,
    min_prominence_db: f64,
) -> Result<JsValue, JsValue> {
    to_js(&crate::analysis::features::notable(
        f,
        mag,
        f_pp,
        min_prominence_db,
    ))
}

/// The rail's lower pinned-pinned frequency (Hz) for a model object.
#[wasm_bindgen(js_name = pinnedPinned)]
pub fn pinned_pinned(model: JsValue) -> Result<f64, JsValue> {
    let v: serde_json::Value = from_js(model, "model")?;
    let p = crate::request::api::model(Some(&v)).map_err(js_err)?;
    Ok(crate::track::rail::pinned_pinned_hz(&p))
}

/// `dispersion({model, fmin, fmax, df})` → `{f, alpha: [wave 1, wave 2], beta: [...],
/// decay: [...] (dB/m)}`: Floquet propagation constants per bay, least attenuated first.
#[wasm_bindgen]
pub fn dispersion(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::DispersionRequest = from_js(request, "request")?;
    let (p, waves) = req.run().map_err(js_err)?;
    let col = |g: &dyn Fn(&crate::track::dispersion::Waves) -> [f64; 2], i: usize| -> Vec<f64> {
        waves.iter().map(|w| g(w)[i]).collect()
    };
    let obj = Object::new();
    set(
        &obj,
        "f",
        &Float64Array::from(waves.iter().map(|w| w.f).collect::<Vec<_>>().as_slice()).into(),
    )?;
    for (name, g) in [
        (
            "alpha",
            &(|w: &crate::track::dispersion::Waves| w.alpha)
                as &dyn Fn(&crate::track::dispersion::Waves) -> [f64; 2],
        ),
        ("beta", &|w: &crate::track::dispersion::Waves| w.beta),
        ("decay", &|w: &crate::track::dispersion::Waves| {
            w.decay_db_per_m(p.d)
        }),
    ] {
        set(&obj, name, &arrays(&[col(g, 0), col(g, 1)]).into())?;
    }
    Ok(obj.into())
}

/// `decayRates({model, fmin?, fmax?, spans?, per_band?})` → `{fc, nominal, tdr, tdrWave}`
/// (exact and nominal band centres in Hz, decay rates in dB/m).
#[wasm_bindgen(js_name = decayRates)]
pub fn decay_rates(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::DecayRequest = from_js(request, "request")?;
    let r = req.run().map_err(js_err)?;
    let obj = Object::new();
    set(
        &obj,
        "fc",
        &Float64Array::from(r.iter().map(|b| b.fc).collect::<Vec<_>>().as_slice()).into(),
    )?;
    set(
        &obj,
        "nominal",
        &Float64Array::from(r.iter().map(|b| b.nominal).collect::<Vec<_>>().as_slice()).into(),
    )?;
    set(
        &obj,
        "tdr",
        &Float64Array::from(r.iter().map(|b| b.tdr).collect::<Vec<_>>().as_slice()).into(),
    )?;
    set(
        &obj,
        "tdrWave",
        &Float64Array::from(r.iter().map(|b| b.tdr_wave).collect::<Vec<_>>().as_slice()).into(),
    )?;
    Ok(obj.into())
}

/// `supportHistory({model, speed, force, duration, x0?})` → `{t, x, rows: [w_rail, x, z, alpha,
/// u, v, f_pad, f_subgrade], bandError, fStop}`.
#[wasm_bindgen(js_name = supportHistory)]
pub fn support_history(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::SupportHistoryRequest = from_js(request, "request")?;
    let h = req.run().map_err(js_err)?;
    let obj = Object::new();
    set(&obj, "t", &Float64Array::from(h.t.as_slice()).into())?;
    set(&obj, "x", &Float64Array::from(h.x.as_slice()).into())?;
    set(&obj, "rows", &arrays(&h.rows).into())?;
    set(&obj, "bandError", &h.band_error.into())?;
    set(&obj, "fStop", &h.window.f_stop.into())?;
    Ok(obj.into())
}

/// `interaction({model, setup, resolution?, error_run?})` (setup as
/// [`crate::wheel_rail::interaction::Setup`]; `error_run` from `interactionErrorRun`) → every
/// field of [`crate::wheel_rail::interaction::Interaction`] in camelCase (`{dt, t, x, force,
/// wheel, rail, roughness, spectra: {f, force, wheel, rail}, harmonics: [{n, f, amplitude,
/// phase}], minForce, maxForce, lossTime, lossTimeWindow, firstLoss, staticCompression,
/// contactStiffness, settle, bandError, tail, axles, axleRounding, bodies, pairKernels,
/// pairCut, peaks: [{wheel, impact, kind, enter, leave, p1, tP1, p2, tP2}]}`, see `to_page`)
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
/// as their text) → the `setup` that `interaction` takes (its defects checked against
/// `model`): the page's Wheel–rail form and the CLI assemble the request in one place.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = interactionSetup)]
pub fn interaction_setup(specs: JsValue, model: JsValue) -> Result<JsValue, JsValue> {
    let specs: crate::request::api::InteractionSpecs = from_js(specs, "specs")?;
    let setup = specs.setup().map_err(js_err)?;
    let v: serde_json::Value = from_js(model, "model")?;
    let p = crate::request::api::model(Some(&v)).map_err(js_err)?;
    crate::track::defects::check(&p, &setup.defects).map_err(js_err)?;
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
    let v: serde_json::Value = from_js(model, "model")?;
    let p = crate::request::api::model(Some(&v)).map_err(js_err)?;
    let defects = crate::request::specs::defects(&text).map_err(js_err)?;
    crate::track::defects::check(&p, &defects).map_err(js_err)?;
    to_js(&defects)
}

/// `parseRoughness(spec, text?)`: a roughness as the CLI's --roughness spec (with a CSV file's
/// text for samples and bands) → the JSON object `interaction` takes in `setup.roughness`.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = parseRoughness)]
pub fn parse_roughness(spec: String, text: Option<String>) -> Result<JsValue, JsValue> {
    to_js(&crate::request::specs::roughness(&spec, text.as_deref()).map_err(js_err)?)
}

/// `sweepValues({param, from, to, n, log})` → Float64Array of the values (checked).
#[wasm_bindgen(js_name = sweepValues)]
pub fn sweep_values(request: JsValue) -> Result<Float64Array, JsValue> {
    #[derive(serde::Deserialize)]
    struct R {
        param: String,
        from: f64,
        to: f64,
        n: usize,
        #[serde(default)]
        log: bool,
    }
    let r: R = from_js(request, "request")?;
    let v = crate::analysis::sweep::values(&r.param, r.from, r.to, r.n, r.log).map_err(js_err)?;
    Ok(Float64Array::from(v.as_slice()))
}

/// `sweep({model, param, values | from, to, n, log, fmin, fmax, df, x})` → `{values, f, re, im}`.
#[wasm_bindgen]
pub fn sweep(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::SweepRequest = from_js(request, "request")?;
    let r = req.run(1).map_err(js_err)?;
    let obj = Object::new();
    set(
        &obj,
        "values",
        &Float64Array::from(r.values.as_slice()).into(),
    )?;
    set(&obj, "f", &Float64Array::from(r.f.as_slice()).into())?;
    set(&obj, "re", &arrays(&r.re).into())?;
    set(&obj, "im", &arrays(&r.im).into())?;
    Ok(obj.into())
}

/// `models({model, fmin, fmax, df, x, models?})` → `{names, f, re, im}`; `modelList()` the
/// names and descriptions.
#[wasm_bindgen]
pub fn models(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::ModelsRequest = from_js(request, "request")?;
    let r = req.run().map_err(js_err)?;
    let obj = Object::new();
    set(&obj, "names", &to_js(&r.names)?)?;
    set(&obj, "f", &Float64Array::from(r.f.as_slice()).into())?;
    set(&obj, "re", &arrays(&r.re).into())?;
    set(&obj, "im", &arrays(&r.im).into())?;
    Ok(obj.into())
}

#[wasm_bindgen(js_name = modelList)]
pub fn model_list() -> Result<JsValue, JsValue> {
    to_js(&crate::analysis::models::MODELS)
}

/// `parseMeasured(text, quantity, db)` → `{f, mag, phase?}` as receptance (m/N, degrees).
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = parseMeasured)]
pub fn parse_measured(text: &str, quantity: &str, db: bool) -> Result<JsValue, JsValue> {
    let q = crate::request::specs::quantity(quantity).map_err(js_err)?;
    let m = crate::analysis::fit::parse_measured(text, q, db).map_err(js_err)?;
    let obj = Object::new();
    set(&obj, "f", &Float64Array::from(m.f.as_slice()).into())?;
    set(&obj, "mag", &Float64Array::from(m.mag.as_slice()).into())?;
    if let Some(p) = &m.phase {
        set(&obj, "phase", &Float64Array::from(p.as_slice()).into())?;
    }
    Ok(obj.into())
}

/// `fit({model, data: {f, mag} | {text, quantity, db}, x, free: [{name, lo, hi}]})` →
/// `{names, start, values, rms_start_db, rms_db, sensitivity_db, rel_std_error, evaluations,
/// termination, level_db}`.
#[cfg(feature = "full")]
#[wasm_bindgen]
pub fn fit(request: JsValue) -> Result<JsValue, JsValue> {
    let req: crate::request::api::FitRequest = from_js(request, "request")?;
    let (_, r) = req.run().map_err(js_err)?;
    to_js(&r)
}

/// CSVs the CLI prints for the same requests.
#[wasm_bindgen(js_name = dispersionCsv)]
pub fn dispersion_csv(request: JsValue) -> Result<String, JsValue> {
    let req: crate::request::api::DispersionRequest = from_js(request, "request")?;
    let (p, w) = req.run().map_err(js_err)?;
    Ok(crate::request::api::dispersion_csv(&p, &w))
}

#[wasm_bindgen(js_name = decayCsv)]
pub fn decay_csv(request: JsValue) -> Result<String, JsValue> {
    let req: crate::request::api::DecayRequest = from_js(request, "request")?;
    Ok(crate::request::api::decay_csv(&req.run().map_err(js_err)?))
}

#[wasm_bindgen(js_name = supportHistoryCsv)]
pub fn support_history_csv(request: JsValue) -> Result<String, JsValue> {
    let req: crate::request::api::SupportHistoryRequest = from_js(request, "request")?;
    Ok(crate::request::api::support_history_csv(
        &req.run().map_err(js_err)?,
    ))
}

#[wasm_bindgen(js_name = sweepCsv)]
pub fn sweep_csv(request: JsValue) -> Result<String, JsValue> {
    let req: crate::request::api::SweepRequest = from_js(request, "request")?;
    Ok(crate::request::api::sweep_csv(&req.run(1).map_err(js_err)?))
}

#[wasm_bindgen(js_name = modelsCsv)]
pub fn models_csv(request: JsValue) -> Result<String, JsValue> {
    let req: crate::request::api::ModelsRequest = from_js(request, "request")?;
    Ok(crate::request::api::models_csv(&req.run().map_err(js_err)?))
}

#[cfg(feature = "full")]
#[wasm_bindgen(js_name = fitCsv)]
pub fn fit_csv(request: JsValue) -> Result<String, JsValue> {
    let req: crate::request::api::FitRequest = from_js(request, "request")?;
    Ok(crate::request::api::fit_csv(&req.run().map_err(js_err)?.1))
}

/// The CSV the CLI prints for `receptance` / `moving` / `history` with the same request (one
/// formatter for both; numbers agree with native to round-off).
#[wasm_bindgen(js_name = receptanceCsv)]
pub fn receptance_csv(request: JsValue) -> Result<String, JsValue> {
    let req: ReceptanceRequest = from_js(request, "request")?;
    Ok(req.run().map_err(js_err)?.to_csv())
}

#[wasm_bindgen(js_name = movingCsv)]
pub fn moving_csv(request: JsValue) -> Result<String, JsValue> {
    let req: MovingRequest = from_js(request, "request")?;
    Ok(req.run().map_err(js_err)?.table.to_csv())
}

#[wasm_bindgen(js_name = historyCsv)]
pub fn history_csv(request: JsValue) -> Result<String, JsValue> {
    let req: HistoryRequest = from_js(request, "request")?;
    Ok(crate::request::api::history_csv(
        &req.run().map_err(js_err)?,
    ))
}

/// The parameter table: `[{name, unit, group, description, range}]`.
#[wasm_bindgen(js_name = paramTable)]
pub fn param_table() -> Result<JsValue, JsValue> {
    to_js(&PARAMS)
}

/// Preset names and descriptions: `[[name, description], ...]`.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsValue> {
    to_js(&PRESETS)
}

/// A preset as a model object `{name: value}` ("rigid" for rigid elements).
#[wasm_bindgen]
pub fn preset(name: &str) -> Result<JsValue, JsValue> {
    to_js(&Params::preset(name).map_err(js_err)?.to_json())
}

/// Checks a model object; returns it completed with every parameter, or throws naming the
/// first bad parameter.
#[wasm_bindgen(js_name = checkModel)]
pub fn check_model(model: JsValue) -> Result<JsValue, JsValue> {
    let v: serde_json::Value = from_js(model, "model")?;
    let p = crate::request::api::model(Some(&v)).map_err(js_err)?;
    to_js(&p.to_json())
}

/// `timeDomainNote(model, band)` → the note the CLI's time-domain commands print for a model
/// with loss factors (their causal form and how close it is, up to `band` Hz), or undefined.
#[wasm_bindgen(js_name = timeDomainNote)]
pub fn time_domain_note(model: JsValue, band: f64) -> Result<Option<String>, JsValue> {
    let v: serde_json::Value = from_js(model, "model")?;
    let p = crate::request::api::model(Some(&v)).map_err(js_err)?;
    Ok(crate::track::loss::time_domain_note(&p, band))
}

/// `inputLimits()` → `{modelBytes, dataBytes}`: the largest model JSON and measured-data or
/// roughness file the page reads (the CLI's limits), checked before a file is read.
#[wasm_bindgen(js_name = inputLimits)]
pub fn input_limits() -> Result<JsValue, JsValue> {
    let obj = Object::new();
    set(
        &obj,
        "modelBytes",
        &(crate::request::api::MAX_MODEL_BYTES as f64).into(),
    )?;
    set(
        &obj,
        "dataBytes",
        &(crate::request::api::MAX_DATA_BYTES as f64).into(),
    )?;
    Ok(obj.into())
}

#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// `parseWheelModes("400:150:0.02, 900:60:0.01")`: the CLI's --wheel-mode specs, separated by
/// commas → the array `interaction` takes in `setup.wheel.modes`.
#[cfg(feature = "full")]
#[wasm_bindgen(js_name = parseWheelModes)]
pub fn parse_wheel_modes(text: String) -> Result<JsValue, JsValue> {
    to_js(&crate::request::specs::wheel_modes(&text).map_err(js_err)?)
}
