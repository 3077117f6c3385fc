//! Small DOM helpers.

use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlCanvasElement, HtmlElement, HtmlInputElement};

/// The page's document (the page always has one).
pub fn document() -> Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a page with a document")
}

/// The element with this id.
pub fn by_id(id: &str) -> Option<Element> {
    document().get_element_by_id(id)
}

/// The `<input>` with this id.
pub fn input(id: &str) -> Option<HtmlInputElement> {
    by_id(id).and_then(|e| e.dyn_into().ok())
}

/// The `<canvas>` with this id.
pub fn canvas(id: &str) -> Option<HtmlCanvasElement> {
    by_id(id).and_then(|e| e.dyn_into().ok())
}

/// The HTML element with this id.
pub fn html(id: &str) -> Option<HtmlElement> {
    by_id(id).and_then(|e| e.dyn_into().ok())
}

/// Set the text of the element with this id (nothing if there is none).
pub fn set_text(id: &str, text: &str) {
    if let Some(e) = by_id(id) {
        put_text(&e, text);
    }
}

/// Set an attribute of the element with this id (nothing if there is none).
pub fn set_attr(id: &str, name: &str, value: &str) {
    if let Some(e) = by_id(id) {
        put_attr(&e, name, value);
    }
}

/// Set `e`'s text, unless it is that already: a text written again is a new text node, which
/// lays out the page in the next frame (reading the text costs no layout). A live read-out
/// rewrites many unchanged texts at each refresh during a drag.
pub fn put_text(e: &Element, text: &str) {
    if e.text_content().as_deref() == Some(text) {
        return;
    }
    // A lone text child is changed in place: replacing it (textContent) removes and inserts a
    // node, with a style recalc and a layout of its own; its data changed is only new text.
    match e.first_child() {
        Some(t) if t.next_sibling().is_none() && t.node_type() == web_sys::Node::TEXT_NODE => {
            t.set_node_value(Some(text));
        }
        _ => e.set_text_content(Some(text)),
    }
}

/// Set a text box's value, unless it holds that text already (a new value is a new text node
/// in the box's editor, as [`put_text`] says of text).
pub fn put_value(i: &HtmlInputElement, text: &str) {
    if i.value() != text {
        i.set_value(text);
    }
}

/// Mark a form field invalid (`aria-invalid="true"`, its message shown beside it) or valid
/// again.
pub fn mark_invalid(e: &Element, invalid: bool) {
    if invalid {
        let _ = e.set_attribute("aria-invalid", "true");
    } else {
        let _ = e.remove_attribute("aria-invalid");
    }
}

/// Set `e`'s attribute `name`, unless it has that value already.
pub fn put_attr(e: &Element, name: &str, value: &str) {
    if e.get_attribute(name).as_deref() != Some(value) {
        let _ = e.set_attribute(name, value);
    }
}

/// Fill the `<select>` with this id with `(value, text)` options, replacing what it held.
pub fn fill_options(id: &str, options: &[(&str, String)]) {
    let Some(select) = by_id(id) else { return };
    select.set_text_content(None);
    for (value, text) in options {
        let o = el("option", "", Some(text));
        let _ = o.set_attribute("value", value);
        let _ = select.append_child(&o);
    }
}

/// Create an element with a class and optional text.
pub fn el(tag: &str, class: &str, text: Option<&str>) -> Element {
    let e = document()
        .create_element(tag)
        .expect("create_element of a valid tag");
    if !class.is_empty() {
        e.set_class_name(class);
    }
    if let Some(t) = text {
        e.set_text_content(Some(t));
    }
    e
}

/// Run `f` once after `ms` milliseconds (0: on the next macrotask).
pub fn after_ms(ms: f64, f: impl FnOnce() + 'static) {
    let cb = wasm_bindgen::closure::Closure::once_into_js(f);
    if let Some(w) = web_sys::window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
            cb.unchecked_ref(),
            ms.ceil() as i32,
        );
    }
}

/// Run `f` once at the next animation frame (`requestAnimationFrame`).
pub fn next_frame(f: impl FnOnce() + 'static) {
    let cb = wasm_bindgen::closure::Closure::once_into_js(f);
    if let Some(w) = web_sys::window() {
        let _ = w.request_animation_frame(cb.unchecked_ref());
    }
}

/// Run `f` once when the main thread is next idle (`requestIdleCallback`), at most
/// `timeout_ms` later; where the browser has no idle callbacks (Safari), on the next task.
pub fn when_idle(timeout_ms: u32, f: impl FnOnce() + 'static) {
    let cb = wasm_bindgen::closure::Closure::once_into_js(f);
    let Some(w) = web_sys::window() else { return };
    let options = web_sys::IdleRequestOptions::new();
    options.set_timeout(timeout_ms);
    if w.request_idle_callback_with_options(cb.unchecked_ref(), &options)
        .is_err()
    {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(cb.unchecked_ref(), 0);
    }
}

/// Lay the page out now, in this task (a layout read, `getBoundingClientRect` of `<body>`).
///
/// Texts written outside an animation frame (a read-out refresh) are otherwise laid out at the
/// next pointer move, whose hit test forces the layout inside the frame that also lays out
/// the moved slider: one frame doing both is what makes a slow laptop's drag frames long
/// (BENCHMARKS.md "Slow laptop"). Laid out here, the frame only has the
/// slider's own change.
pub fn lay_out_now() {
    if let Some(b) = document().body() {
        let _ = b.get_bounding_client_rect();
    }
}

/// `performance.now()` in milliseconds (0 without a window).
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// Show (or, with an empty message, hide) the notice banner under the header. The text is
/// set as text, never as HTML (it may quote a hostile URL hash). The banner sits in the page's
/// flow (it covers no control); a notice leaves after the next user action, an error stays
/// until dismissed (Escape or its close button, see [`dismiss_banner`]).
pub fn show_banner(message: &str, error: bool) {
    if let Some(b) = by_id("banner") {
        b.set_text_content(Some(message));
        let _ = b.set_attribute(
            "class",
            match (message.is_empty(), error) {
                (true, _) => "banner hidden",
                (false, true) => "banner error",
                (false, false) => "banner",
            },
        );
    }
}

/// Whether the banner is showing, and whether it shows an error.
pub fn banner_shown() -> Option<bool> {
    let b = by_id("banner")?;
    let class = b.get_attribute("class").unwrap_or_default();
    (!class.contains("hidden")).then(|| class.contains("error"))
}

/// Hide the banner (Escape, its close button, or — for a notice — the next user action).
pub fn dismiss_banner() {
    show_banner("", false);
}

/// The `<select>` with this id.
pub fn select(id: &str) -> Option<web_sys::HtmlSelectElement> {
    by_id(id).and_then(|e| e.dyn_into().ok())
}

/// The value of the `<select>` or `<input>` with this id ("" if there is none).
pub fn value_of(id: &str) -> String {
    by_id(id).map(|e| element_value(&e)).unwrap_or_default()
}

/// Set the value of the `<select>` or `<input>` with this id.
pub fn set_value(id: &str, v: &str) {
    if let Some(e) = by_id(id) {
        set_element_value(&e, v);
    }
}

/// The value of `e`, a `<select>` or an `<input>` ("" if it is neither).
pub fn element_value(e: &Element) -> String {
    if let Some(s) = e.dyn_ref::<web_sys::HtmlSelectElement>() {
        return s.value();
    }
    e.dyn_ref::<HtmlInputElement>()
        .map(|i| i.value())
        .unwrap_or_default()
}

/// Set the value of `e`, a `<select>` or an `<input>`.
pub fn set_element_value(e: &Element, v: &str) {
    if let Some(s) = e.dyn_ref::<web_sys::HtmlSelectElement>() {
        s.set_value(v);
    } else if let Some(i) = e.dyn_ref::<HtmlInputElement>() {
        i.set_value(v);
    }
}

/// Disable or enable the element with this id.
pub fn set_disabled(id: &str, disabled: bool) {
    if let Some(b) = by_id(id) {
        put_disabled(&b, disabled);
    }
}

/// Disable or enable `e` (its `disabled` attribute), touching the DOM only on a change.
pub fn put_disabled(e: &Element, disabled: bool) {
    if disabled {
        put_attr(e, "disabled", "");
    } else if e.has_attribute("disabled") {
        let _ = e.remove_attribute("disabled");
    }
}

/// The elements a pool panel's (sweep, map) [`crate::ui::pool::PanelStatus`] is written to.
pub struct PanelStatusView {
    /// The status line: its text, `data-state` and `data-elapsed-ms`.
    pub status: Element,
    /// The Cancel button.
    pub cancel: Element,
    /// The buttons enabled while zoomed in (Back, Reset).
    pub back: Vec<Element>,
    /// The message beside the form.
    pub message: Element,
    /// The note of the point set on the live panel.
    pub picked: Element,
    /// The form inputs that can be marked invalid, by the panel's name for them.
    pub inputs: Vec<(&'static str, Element)>,
}

impl PanelStatusView {
    /// Write what changed from `old` (None: nothing written yet) to `now`.
    pub fn render(
        &self,
        old: Option<&crate::ui::pool::PanelStatus>,
        now: &crate::ui::pool::PanelStatus,
    ) {
        let changed = |f: &dyn Fn(&crate::ui::pool::PanelStatus) -> bool| old.is_none_or(|o| !f(o));
        if changed(&|o| o.text == now.text) {
            put_text(&self.status, &now.text);
        }
        if changed(&|o| o.state == now.state) {
            put_attr(&self.status, "data-state", now.state);
        }
        if let Some(ms) = now
            .elapsed_ms
            .filter(|_| changed(&|o| o.elapsed_ms == now.elapsed_ms))
        {
            put_attr(&self.status, "data-elapsed-ms", &format!("{ms:.0}"));
        }
        if changed(&|o| o.can_cancel == now.can_cancel) {
            put_disabled(&self.cancel, !now.can_cancel);
        }
        if changed(&|o| o.zoom_depth == now.zoom_depth) {
            for b in &self.back {
                put_disabled(b, now.zoom_depth == 0);
            }
        }
        if changed(&|o| o.message == now.message) {
            put_text(&self.message, &now.message);
        }
        if changed(&|o| o.invalid == now.invalid) {
            for (name, e) in &self.inputs {
                mark_invalid(e, now.invalid == Some(*name));
            }
        }
        if changed(&|o| o.picked == now.picked) {
            put_text(&self.picked, &now.picked);
        }
    }
}

/// Record the titles a chart was drawn with on its canvas (`data-x-title`, `data-y-title`,
/// `data-units`: every chart canvas carries them, the tests read them).
pub fn mark_titles(
    canvas: &HtmlCanvasElement,
    x: &str,
    y: &str,
    units: crate::model::units::Units,
) {
    put_attr(canvas, "data-x-title", x);
    put_attr(canvas, "data-y-title", y);
    put_attr(canvas, "data-units", units.key());
}
