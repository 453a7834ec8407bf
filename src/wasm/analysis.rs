//! The analyses' calls: sweep, models, measured data, fit.

use super::*;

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
