//! The protocol on the wire: [`Request`]s and [`Response`]s as JS values.
//!
//! Small fields go through serde (`serde-wasm-bindgen`); the bulk `Vec<f64>` fields of a
//! [`LiveResult`] travel as `Float64Array`s copied out of wasm memory, whose buffers are
//! transferred (never a view into wasm memory, which the next allocation may move).

use js_sys::{Array, Float64Array, Object, Reflect};
use serde::Serialize;
use wasm_bindgen::{JsCast, JsValue};

use crate::protocol::{LiveResult, Request, Response};
use crate::ui::units::LiveView;

/// The bulk fields of a [`LiveResult`], in wire order.
pub const BULK_FIELDS: [&str; 10] = [
    "waveform_tau",
    "waveform_u",
    "waveform_du",
    "poincare_u",
    "poincare_du",
    "spectrum_freq",
    "spectrum_amp",
    "orbit_u",
    "orbit_du",
    "waveform_force_n",
];

/// The `kind` of a test-only message that makes the worker panic (exercises the crash path).
pub const DEBUG_PANIC: &str = "debug_panic";

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, String> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| e.to_string())
}

fn set(obj: &Object, key: &str, value: &JsValue) {
    // Setting a property on a plain object cannot fail.
    let _ = Reflect::set(obj, &JsValue::from_str(key), value);
}

fn get(obj: &JsValue, key: &str) -> JsValue {
    Reflect::get(obj, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

/// A fresh `Float64Array` holding a copy of `data` (its own buffer, safe to transfer).
pub fn f64_array(data: &[f64]) -> Float64Array {
    let array = Float64Array::new_with_length(data.len() as u32);
    array.copy_from(data);
    array
}

/// A request as a JS value (plain objects, serde field names, `kind` tag).
pub fn encode_request(request: &Request) -> Result<JsValue, String> {
    to_js(request)
}

/// Whether a message is the test-only panic trigger.
pub fn is_debug_panic(message: &JsValue) -> bool {
    get(message, "kind").as_string().as_deref() == Some(DEBUG_PANIC)
}

/// A request from a JS value; the error says what was wrong.
pub fn decode_request(message: &JsValue) -> Result<Request, String> {
    serde_wasm_bindgen::from_value(message.clone()).map_err(|e| format!("bad request: {e}"))
}

fn live_fields(result: &LiveResult) -> [&[f64]; 10] {
    [
        &result.waveform_tau,
        &result.waveform_u,
        &result.waveform_du,
        &result.poincare_u,
        &result.poincare_du,
        &result.spectrum_freq,
        &result.spectrum_amp,
        &result.orbit_u,
        &result.orbit_du,
        &result.waveform_force_n,
    ]
}

/// A response as a JS value plus the list of buffers to transfer with it.
pub fn encode_response(response: &Response) -> Result<(JsValue, Array), String> {
    let transfer = Array::new();
    let Response::Live(result) = response else {
        return Ok((to_js(response)?, transfer));
    };
    let obj = Object::new();
    set(&obj, "kind", &JsValue::from_str("live"));
    set(&obj, "id", &JsValue::from_f64(result.id as f64));
    set(&obj, "controls", &to_js(&result.controls)?);
    set(&obj, "summary", &to_js(&result.summary)?);
    set(&obj, "scales", &to_js(&result.scales)?);
    for (name, data) in BULK_FIELDS.iter().zip(live_fields(result)) {
        let array = f64_array(data);
        transfer.push(&array.buffer());
        set(&obj, name, &array);
    }
    Ok((obj.into(), transfer))
}

fn bulk(message: &JsValue, name: &str) -> Result<Vec<f64>, String> {
    get(message, name)
        .dyn_into::<Float64Array>()
        .map(|a| a.to_vec())
        .map_err(|_| format!("bad response: {name} is not a Float64Array"))
}

/// A response from a JS value (as made by [`encode_response`]).
pub fn decode_response(message: &JsValue) -> Result<Response, String> {
    if get(message, "kind").as_string().as_deref() != Some("live") {
        return serde_wasm_bindgen::from_value(message.clone())
            .map_err(|e| format!("bad response: {e}"));
    }
    let id = get(message, "id")
        .as_f64()
        .ok_or("bad response: live without id")? as u64;
    let controls = serde_wasm_bindgen::from_value(get(message, "controls"))
        .map_err(|e| format!("bad response controls: {e}"))?;
    let summary = serde_wasm_bindgen::from_value(get(message, "summary"))
        .map_err(|e| format!("bad response summary: {e}"))?;
    Ok(Response::Live(LiveResult {
        id,
        controls,
        snapshot: crate::analysis::live::Snapshot {
            summary,
            waveform_tau: bulk(message, BULK_FIELDS[0])?,
            waveform_u: bulk(message, BULK_FIELDS[1])?,
            waveform_du: bulk(message, BULK_FIELDS[2])?,
            poincare_u: bulk(message, BULK_FIELDS[3])?,
            poincare_du: bulk(message, BULK_FIELDS[4])?,
            spectrum_freq: bulk(message, BULK_FIELDS[5])?,
            spectrum_amp: bulk(message, BULK_FIELDS[6])?,
            orbit_u: bulk(message, BULK_FIELDS[7])?,
            orbit_du: bulk(message, BULK_FIELDS[8])?,
            waveform_force_n: bulk(message, BULK_FIELDS[9])?,
            scales: serde_wasm_bindgen::from_value(get(message, "scales"))
                .map_err(|e| format!("bad response scales: {e}"))?,
        },
    }))
}

/// A live view ([`crate::ui::units::LiveView`]) as a JS value plus the buffers to transfer:
/// its bulk fields as `Float64Array`s ([`crate::ui::units::LiveView::bulk_mut`]), the rest
/// through serde.
pub fn encode_live_view(mut view: LiveView) -> Result<(JsValue, Array), String> {
    let transfer = Array::new();
    let obj = Object::new();
    for (name, data) in view.bulk_mut() {
        let array = f64_array(data);
        transfer.push(&array.buffer());
        set(&obj, name, &array);
        *data = Vec::new();
    }
    set(&obj, "small", &to_js(&view)?);
    Ok((obj.into(), transfer))
}

/// A live view from a JS value (as made by [`encode_live_view`]).
pub fn decode_live_view(message: &JsValue) -> Result<LiveView, String> {
    let mut view: LiveView = serde_wasm_bindgen::from_value(get(message, "small"))
        .map_err(|e| format!("bad live view: {e}"))?;
    for (name, data) in view.bulk_mut() {
        *data = bulk(message, name)?;
    }
    Ok(view)
}

/// A message of `kind` carrying `value` (serde) under "body" and `extra` fields as they are.
pub fn tagged<T: Serialize>(
    kind: &str,
    value: &T,
    extra: &[(&str, &JsValue)],
) -> Result<JsValue, String> {
    let obj = Object::new();
    set(&obj, "kind", &JsValue::from_str(kind));
    set(&obj, "body", &to_js(value)?);
    for (k, v) in extra {
        set(&obj, k, v);
    }
    Ok(obj.into())
}

/// The `kind` of a [`tagged`] message.
pub fn kind_of(message: &JsValue) -> Option<String> {
    get(message, "kind").as_string()
}

/// The serde body of a [`tagged`] message.
pub fn body_of<T: serde::de::DeserializeOwned>(message: &JsValue) -> Result<T, String> {
    serde_wasm_bindgen::from_value(get(message, "body")).map_err(|e| format!("bad message: {e}"))
}

/// Field `key` of a message as it is.
pub fn field(message: &JsValue, key: &str) -> JsValue {
    get(message, key)
}
