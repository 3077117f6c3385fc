//! Downloads from the page: a chart as PNG at print resolution (drawn again off screen at
//! [`PRINT_SCALE`] × its size), the data behind it as CSV (the CLI's files).

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Blob, BlobPropertyBag, HtmlAnchorElement, HtmlCanvasElement, Url};

use super::dom;

/// Pixels per CSS pixel of an exported PNG (a 600-px-wide chart becomes 1800 px: 300 dpi at
/// 15 cm).
pub const PRINT_SCALE: f64 = 3.0;

fn click_download(url: &str, name: &str) -> Result<(), String> {
    let a: HtmlAnchorElement = dom::document()
        .create_element("a")
        .map_err(|e| format!("{e:?}"))?
        .dyn_into()
        .map_err(|_| "not an anchor".to_string())?;
    a.set_href(url);
    a.set_download(name);
    let _ = a.set_attribute("class", "hidden");
    if let Some(body) = dom::document().body() {
        let _ = body.append_child(&a);
        a.click();
        let _ = body.remove_child(&a);
    }
    Ok(())
}

fn download_blob(blob: &Blob, name: &str) -> Result<(), String> {
    let url = Url::create_object_url_with_blob(blob).map_err(|e| format!("{e:?}"))?;
    click_download(&url, name)?;
    // Revoke once the download has started.
    let u = url.clone();
    dom::after_ms(10_000.0, move || {
        let _ = Url::revoke_object_url(&u);
    });
    Ok(())
}

/// Download `text` as a file.
pub fn download_text(name: &str, text: &str, mime: &str) -> Result<(), String> {
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let opts = BlobPropertyBag::new();
    opts.set_type(mime);
    let blob =
        Blob::new_with_str_sequence_and_options(&parts, &opts).map_err(|e| format!("{e:?}"))?;
    download_blob(&blob, name)
}

/// An off-screen canvas of `like`'s CSS size × [`PRINT_SCALE`], for a print-resolution
/// redraw.
pub fn print_canvas(like: &HtmlCanvasElement) -> Result<HtmlCanvasElement, String> {
    let c: HtmlCanvasElement = dom::document()
        .create_element("canvas")
        .map_err(|e| format!("{e:?}"))?
        .dyn_into()
        .map_err(|_| "not a canvas".to_string())?;
    let (w, h) = (like.client_width().max(300), like.client_height().max(150));
    c.set_width((w as f64 * PRINT_SCALE).round() as u32);
    c.set_height((h as f64 * PRINT_SCALE).round() as u32);
    let _ = c.set_attribute("data-scale", &PRINT_SCALE.to_string());
    Ok(c)
}

/// Download a canvas as PNG.
pub fn download_png(canvas: &HtmlCanvasElement, name: &str) -> Result<(), String> {
    let name = name.to_string();
    let cb = Closure::once_into_js(move |blob: JsValue| match blob.dyn_into::<Blob>() {
        Ok(b) => {
            if let Err(e) = download_blob(&b, &name) {
                dom::show_banner(&format!("PNG export failed: {e}"), true);
            }
        }
        Err(_) => dom::show_banner("PNG export failed: no image", true),
    });
    canvas
        .to_blob(cb.unchecked_ref())
        .map_err(|e| format!("PNG export failed: {e:?}"))
}
