//! The page: wiring of controls, URL state, the live worker, charts and read-out.
//!
//! Live updates: every control change posts a request with a new id at once; the worker
//! coalesces queued requests and solves the newest. The page draws a result only if it is
//! newer than the one on screen and was not issued before a reset or worker restart, so a
//! late answer never overwrites a newer one. The UI thread only validates and draws.

use std::cell::RefCell;
use std::collections::{BTreeMap, VecDeque};
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Event, HtmlInputElement};

use crate::analysis::Window;
use crate::model::GearPairParams;
use crate::protocol::{ErrorField, LiveResult, Request, Response};

use super::charts::spectrum::SpectrumOptions;
use super::charts::{self, phase, poincare, spectrum, waveform};
use super::dom::{self, by_id, el, input, show_banner};
use super::readout;
use super::worker_client::{WorkerClient, WorkerEvent, WORKER_URL};
use crate::model::Control;
use crate::ui::classroom::{Jump, URange};
use crate::ui::controls::{self, plain, ControlSpec, SPECS};
use crate::ui::export::Chart;
use crate::ui::inputs::{Tick, TypedDraft, TYPING_PAUSE_MS};
use crate::ui::url_state::{self, Link, PageState, View};

mod map_ui;
mod stiffness_ui;
mod sweep_ui;
pub use sweep_ui::synthetic_columns;

/// Crash restarts allowed within [`RESTART_WINDOW_MS`] before the page gives up.
const MAX_RESTARTS: usize = 3;
const RESTART_WINDOW_MS: f64 = 10_000.0;

/// The page's state.
pub struct App {
    params: GearPairParams,
    state: PageState,
    window: Window,
    client: Option<WorkerClient>,
    next_id: u64,
    /// Results with a smaller id were issued before a reset or restart: stale.
    drop_below: u64,
    last_drawn: u64,
    updates: u64,
    last: Option<LiveResult>,
    /// Send times of recent requests (id, ms).
    sent: VecDeque<(u64, f64)>,
    written_hash: String,
    crashes: Vec<f64>,
    /// A restart is scheduled: further crash reports of the dying worker are ignored.
    restarting: bool,
    redraw_pending: bool,
    /// A hash write is scheduled (slider drags write it at most every [`HASH_DELAY_MS`]).
    hash_pending: bool,
    /// The sweep panel (bifurcation + LLE on the worker pool).
    sw: sweep_ui::SweepUi,
    /// The mesh-stiffness panel (Table 2 or a gear geometry's TVMS).
    st: stiffness_ui::StiffUi,
    /// Text typed in a number box, applied on Enter, blur or a pause (never per keystroke).
    drafts: BTreeMap<Control, TypedDraft>,
    /// Id and u range of the last result drawn, for the read-out's jump line.
    last_range: Option<(u64, URange)>,
    /// Jumps named so far (`#jump`'s `data-jumps`).
    jumps: u64,
    /// The regime-map panel (its own worker pool, started at the first map).
    mp: map_ui::MapUi,
}

/// Trailing delay of URL-hash writes during a drag: Chromium throttles (and warns about)
/// more than a few hundred history updates in ten seconds.
const HASH_DELAY_MS: i32 = 200;

thread_local! {
    static APP: RefCell<Option<App>> = const { RefCell::new(None) };
}

/// Run `f` on the app; if the app is busy (a re-entrant event), run it on the next task.
fn with_app(f: impl FnOnce(&mut App) + 'static) {
    let mut f = Some(f);
    let done = APP.with(|slot| match slot.try_borrow_mut() {
        Ok(mut guard) => {
            if let (Some(app), Some(f)) = (guard.as_mut(), f.take()) {
                f(app);
            }
            true
        }
        Err(_) => false,
    });
    if !done {
        if let Some(f) = f {
            later(move || with_app(f));
        }
    }
}

/// Run `f` on the next macrotask.
fn later(f: impl FnOnce() + 'static) {
    let cb = Closure::once_into_js(f);
    if let Some(w) = web_sys::window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(cb.unchecked_ref(), 0);
    }
}

fn listen(target: &web_sys::EventTarget, kind: &str, f: impl FnMut(Event) + 'static) {
    let cb = Closure::<dyn FnMut(Event)>::new(f);
    let _ = target.add_event_listener_with_callback(kind, cb.as_ref().unchecked_ref());
    cb.forget();
}

fn checkbox(id: &str) -> Option<HtmlInputElement> {
    input(id)
}

/// Label markup: `x_y` becomes x<sub>y</sub> (constant strings only).
fn sub_html(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find('_') {
        out.push_str(&rest[..i]);
        let tail = &rest[i + 1..];
        let end = tail
            .char_indices()
            .find(|(_, c)| !c.is_alphanumeric())
            .map(|(j, _)| j)
            .unwrap_or(tail.len());
        out.push_str(&format!("<sub>{}</sub>", &tail[..end]));
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Build one control row into `list`.
fn build_row(list: &web_sys::Element, s: &ControlSpec) {
    let row = el("div", "control", None);
    row.set_id(&format!("{}-row", s.id));
    let label = el("label", "control-head", None);
    let _ = label.set_attribute("for", s.id);
    label.set_inner_html(&format!(
        "<span class=\"sym\">{}</span> <span class=\"meaning\">{}</span> <span class=\"unit\">[{}]</span>",
        sub_html(s.symbol()),
        s.meaning(),
        sub_html(s.unit())
    ));
    let inputs = el("div", "control-inputs", None);
    let range = el("input", "range", None);
    let num = el("input", "num", None);
    for (k, v) in [
        ("type", "range".to_string()),
        ("id", s.id.to_string()),
        ("min", s.min.to_string()),
        ("max", s.max.to_string()),
        ("step", s.step.to_string()),
        ("aria-describedby", format!("{0}-phys {0}-msg", s.id)),
    ] {
        let _ = range.set_attribute(k, &v);
    }
    for (k, v) in [
        ("type", "text".to_string()),
        ("id", format!("{}-num", s.id)),
        ("inputmode", "decimal".to_string()),
        ("autocomplete", "off".to_string()),
        ("spellcheck", "false".to_string()),
        (
            "aria-label",
            format!("{} {} (number)", plain(s.symbol()), s.meaning()),
        ),
        ("aria-describedby", format!("{0}-msg", s.id)),
    ] {
        let _ = num.set_attribute(k, &v);
    }
    let _ = inputs.append_child(&range);
    let _ = inputs.append_child(&num);
    let phys = el("div", "phys", None);
    phys.set_id(&format!("{}-phys", s.id));
    let msg = el("div", "msg", None);
    msg.set_id(&format!("{}-msg", s.id));
    let _ = msg.set_attribute("role", "alert");
    let _ = msg.set_attribute("aria-live", "polite");
    for child in [&label, &inputs, &phys, &msg] {
        let _ = row.append_child(child);
    }
    let _ = list.append_child(&row);

    let key = s.control;
    listen(&range, "input", move |e| {
        if let Some(t) = e
            .target()
            .and_then(|t| t.dyn_into::<HtmlInputElement>().ok())
        {
            let v = t.value_as_number();
            with_app(move |app| app.on_slider(key, v));
        }
    });
    listen(&num, "input", move |e| {
        if let Some(t) = e
            .target()
            .and_then(|t| t.dyn_into::<HtmlInputElement>().ok())
        {
            let text = t.value();
            with_app(move |app| app.on_keystroke(key, &text));
        }
    });
    listen(&num, "keydown", move |e| {
        let enter = e
            .dyn_ref::<web_sys::KeyboardEvent>()
            .is_some_and(|k| k.key() == "Enter");
        if enter {
            with_app(move |app| app.on_typed_done(key, false));
        }
    });
    listen(&num, "blur", move |_| {
        with_app(move |app| app.on_typed_done(key, true))
    });
}

/// Call `f` after `ms` milliseconds.
fn after_ms(ms: f64, f: impl FnOnce() + 'static) {
    let cb = Closure::once_into_js(f);
    if let Some(w) = web_sys::window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
            cb.unchecked_ref(),
            ms.ceil() as i32,
        );
    }
}

/// Draw a live chart of `r` on `canvas`: on screen and, at print resolution, for export.
fn draw_live(
    chart: Chart,
    canvas: &web_sys::HtmlCanvasElement,
    r: &LiveResult,
    spectrum_options: SpectrumOptions,
) -> Result<(), String> {
    let c = &r.controls;
    match chart {
        Chart::Waveform => {
            waveform::draw(canvas, &r.waveform_tau, &r.waveform_u, c.b, c.omega).map(|_| ())
        }
        Chart::Phase => phase::draw(
            canvas,
            &r.waveform_u,
            &r.waveform_du,
            &r.poincare_u,
            &r.poincare_du,
            (&r.orbit_u, &r.orbit_du),
            c.b,
        )
        .map(|_| ()),
        Chart::Poincare => {
            let (u0, u1) = charts::extent(&r.waveform_u, 0.0);
            let (v0, v1) = charts::extent(&r.waveform_du, 0.0);
            poincare::draw(
                canvas,
                &r.poincare_u,
                &r.poincare_du,
                (&r.orbit_u, &r.orbit_du),
                (0.05 * (u1 - u0), 0.05 * (v1 - v0)),
            )
            .map(|_| ())
        }
        Chart::Spectrum => spectrum::draw(
            canvas,
            &r.spectrum_freq,
            &r.spectrum_amp,
            c.omega,
            spectrum_options,
        )
        .map(|_| ()),
        Chart::Bifurcation | Chart::Lle => Err(format!("{} is not a live chart", chart.name())),
    }
}

/// Start the page (the UI binary's `main`).
pub fn start() {
    super::panic::install_page_hook();
    let (link, notices) = Link::parse(&location_hash());
    let Link {
        page: state,
        extras,
        stiffness,
    } = link;
    let app = App {
        params: GearPairParams::paper(),
        state,
        window: Window::default(),
        client: None,
        next_id: 0,
        drop_below: 0,
        last_drawn: 0,
        updates: 0,
        last: None,
        sent: VecDeque::new(),
        written_hash: String::new(),
        crashes: Vec::new(),
        restarting: false,
        redraw_pending: false,
        hash_pending: false,
        sw: sweep_ui::SweepUi::default(),
        st: stiffness_ui::StiffUi::default(),
        drafts: BTreeMap::new(),
        last_range: None,
        jumps: 0,
        mp: map_ui::MapUi::default(),
    };
    if let Some(list) = by_id("controls-list") {
        for s in &SPECS {
            build_row(&list, s);
        }
    }
    sweep_ui::build();
    map_ui::build();
    APP.with(|slot| *slot.borrow_mut() = Some(app));
    with_app(move |app| {
        app.sync_all_inputs();
        show_banner(&url_state::notice(&notices), false);
        let sink: Rc<dyn Fn(WorkerEvent)> = Rc::new(|ev| with_app(move |a| a.on_worker(ev)));
        match WorkerClient::start(WORKER_URL, sink) {
            Ok(c) => app.client = Some(c),
            Err(e) => show_banner(&e, true),
        }
        app.start_stiffness(stiffness);
        app.request(false);
        app.start_pool();
        app.start_from_link(extras);
        app.start_map_from_link(&location_hash());
        app.write_hash();
    });
    wire_page_events();
}

fn location_hash() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default()
}

/// Keys that move focus or modify others: not an action that makes a notice leave.
const NAVIGATION_KEYS: [&str; 6] = ["Tab", "Shift", "Control", "Alt", "Meta", "CapsLock"];

/// The banner leaves on Escape, on its close button, and — a notice, not an error — after the
/// next user action (a press, a key, an input anywhere but on the banner). The listeners
/// capture, so they run before the action's own handler: a notice that action shows stays.
fn wire_banner() {
    if let Some(b) = by_id("banner-close") {
        listen(&b, "click", |_| dom::dismiss_banner());
    }
    let on_banner = |e: &Event| {
        e.target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
            .and_then(|t| t.closest(".banner-strip").ok().flatten())
            .is_some()
    };
    let notice_leaves = move |e: &Event| {
        if dom::banner_shown() == Some(false) && !on_banner(e) {
            dom::dismiss_banner();
        }
    };
    let doc = dom::document();
    for kind in ["pointerdown", "input"] {
        listen_capture(&doc, kind, move |e| notice_leaves(&e));
    }
    listen_capture(&doc, "keydown", move |e| {
        let key = e
            .dyn_ref::<web_sys::KeyboardEvent>()
            .map(|k| k.key())
            .unwrap_or_default();
        if key == "Escape" {
            dom::dismiss_banner();
        } else if !NAVIGATION_KEYS.contains(&key.as_str()) {
            notice_leaves(&e);
        }
    });
}

fn listen_capture(target: &web_sys::EventTarget, kind: &str, f: impl FnMut(Event) + 'static) {
    let cb = Closure::<dyn FnMut(Event)>::new(f);
    let _ =
        target.add_event_listener_with_callback_and_bool(kind, cb.as_ref().unchecked_ref(), true);
    cb.forget();
}

fn wire_page_events() {
    wire_banner();
    stiffness_ui::wire();
    if let Some(c) = checkbox("hold") {
        listen(&c, "change", move |e| {
            if let Some(t) = e
                .target()
                .and_then(|t| t.dyn_into::<HtmlInputElement>().ok())
            {
                let on = t.checked();
                charts::set_hold(on);
                with_app(|app| app.schedule_redraw());
            }
        });
    }
    for id in ["apart", "log", "marks"] {
        if let Some(c) = checkbox(id) {
            listen(&c, "change", move |e| {
                if let Some(t) = e
                    .target()
                    .and_then(|t| t.dyn_into::<HtmlInputElement>().ok())
                {
                    let on = t.checked();
                    with_app(move |app| app.on_option(id, on));
                }
            });
        }
    }
    if let Some(b) = by_id("projector") {
        listen(&b, "click", |_| with_app(|app| app.toggle_projector()));
    }
    if let Some(b) = by_id("reset") {
        listen(&b, "click", |_| with_app(|app| app.request(true)));
    }
    if let Some(b) = by_id("defaults") {
        listen(&b, "click", |_| {
            with_app(|app| {
                // The view is how the lecturer shows the page, not a setting of the model.
                app.state = PageState {
                    view: app.state.view,
                    ..PageState::default()
                };
                app.sync_all_inputs();
                app.write_hash();
                app.request(true);
            })
        });
    }
    if let Some(w) = web_sys::window() {
        listen(&w, "hashchange", |_| with_app(|app| app.on_hashchange()));
        listen(&w, "resize", |_| {
            with_app(|app| {
                app.schedule_redraw();
                app.draw_sweep();
                app.draw_tvms();
            })
        });
    }
    // Test hook: make the worker panic, to exercise the crash path end to end.
    listen(&dom::document(), "hcrg-debug-panic", |_| {
        with_app(|app| {
            if let Some(c) = app.client.as_ref() {
                let msg = js_sys::Object::new();
                let _ =
                    js_sys::Reflect::set(&msg, &"kind".into(), &super::wire::DEBUG_PANIC.into());
                c.send_raw(&msg);
            }
        })
    });
}

impl App {
    fn set_message(&self, id: &str, message: &str) {
        if let Some(m) = by_id(&format!("{id}-msg")) {
            m.set_text_content(Some(message));
            let _ = m.set_attribute("title", message);
        }
        if let Some(n) = input(&format!("{id}-num")) {
            if message.is_empty() {
                let _ = n.remove_attribute("aria-invalid");
            } else {
                let _ = n.set_attribute("aria-invalid", "true");
            }
        }
    }

    /// Put a control's value into its slider, number box and physical equivalent.
    fn sync_input(&self, s: &ControlSpec, number_too: bool) {
        let v = self.state.controls.get(s.control);
        if let Some(r) = input(s.id) {
            r.set_value_as_number(v);
        }
        if number_too {
            if let Some(n) = input(&format!("{}-num", s.id)) {
                n.set_value(&controls::fmt_value(v));
            }
        }
        dom::set_text(
            &format!("{}-phys", s.id),
            &controls::physical(s.control, v, &self.state.controls, &self.params),
        );
        self.set_message(s.id, "");
    }

    /// Put the whole state into the inputs; what was being typed is dropped (the state was
    /// replaced by defaults, a link or a preset).
    fn sync_all_inputs(&mut self) {
        self.drafts.clear();
        for s in &SPECS {
            self.sync_input(s, true);
        }
        for (id, on) in [
            ("apart", self.state.apart),
            ("log", self.state.log_spectrum),
            ("marks", self.state.mesh_marks),
        ] {
            if let Some(c) = checkbox(id) {
                c.set_checked(on);
            }
        }
        self.sync_apart();
        self.apply_view();
    }

    /// Projector mode on or off: the page's class (CSS: palette, text sizes), the toggle's
    /// state and the charts' [`charts::Style`].
    fn apply_view(&self) {
        let on = self.state.view == View::Projector;
        if let Some(root) = dom::document().document_element() {
            let _ = root.class_list().toggle_with_force("projector", on);
        }
        dom::set_attr(
            "projector",
            "aria-pressed",
            if on { "true" } else { "false" },
        );
        charts::set_style(charts::Style::of(self.state.view));
    }

    fn toggle_projector(&mut self) {
        self.state.view = match self.state.view {
            View::Standard => View::Projector,
            View::Projector => View::Standard,
        };
        self.apply_view();
        self.write_hash();
        self.schedule_redraw();
        self.draw_sweep();
        self.draw_tvms();
    }

    /// b̄₂ follows b̄₁ unless set apart; its row keeps its place (no layout jump).
    fn sync_apart(&self) {
        let linked = !self.state.apart;
        for id in ["bearing2", "bearing2-num"] {
            if let Some(i) = input(id) {
                i.set_disabled(linked);
            }
        }
        if let Some(row) = by_id("bearing2-row") {
            let _ = row.set_attribute("class", if linked { "control linked" } else { "control" });
        }
        let (b1, b2) = (
            plain(Control::Bearing1.symbol()),
            plain(Control::Bearing2.symbol()),
        );
        dom::set_text(
            "bearing-linked",
            &if linked {
                format!("{b2} = {b1}")
            } else {
                format!("{b1}, {b2} apart")
            },
        );
    }

    fn write_hash(&mut self) {
        let hash = Link {
            page: self.state,
            extras: self.sw.extras(),
            stiffness: self.st.applied.clone(),
        }
        .to_hash()
            + &self.mp.hash();
        if hash != self.written_hash {
            if let Some(w) = web_sys::window() {
                if let Ok(h) = w.history() {
                    let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&hash));
                }
            }
            self.written_hash = hash;
        }
    }

    /// Write the hash after [`HASH_DELAY_MS`], with the state as it is then.
    fn write_hash_soon(&mut self) {
        if self.hash_pending {
            return;
        }
        self.hash_pending = true;
        let cb = Closure::once_into_js(|| {
            with_app(|app| {
                app.hash_pending = false;
                app.write_hash();
            })
        });
        if let Some(w) = web_sys::window() {
            let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
                cb.unchecked_ref(),
                HASH_DELAY_MS,
            );
        }
    }

    fn apply(&mut self, key: Control, v: f64, number_too: bool) {
        self.state.controls.set(key, v);
        self.sync_input(controls::spec(key), number_too);
        if key == Control::Bearing1 && !self.state.apart {
            self.state.controls.bearing2 = v;
            self.sync_input(controls::spec(Control::Bearing2), true);
        }
        self.write_hash_soon();
        self.request(false);
    }

    fn on_slider(&mut self, key: Control, v: f64) {
        self.drafts.remove(&key);
        match key.check(v) {
            Ok(v) => self.apply(key, v, true),
            Err(e) => self.set_message(controls::spec(key).id, &e.message()),
        }
    }

    /// A keystroke in a number box: the text is checked (its message shown at once) but not
    /// applied; it is applied on Enter, on blur or after [`TYPING_PAUSE_MS`].
    fn on_keystroke(&mut self, key: Control, text: &str) {
        let s = controls::spec(key);
        match controls::parse_value(key, text) {
            Ok(_) => self.set_message(s.id, ""),
            Err(m) => self.set_message(s.id, &m),
        }
        self.drafts
            .entry(key)
            .or_default()
            .keystroke(text, dom::now_ms());
        after_ms(TYPING_PAUSE_MS, move || {
            with_app(move |app| app.on_typing_tick(key))
        });
    }

    /// The pause timer of a number box: apply its text if the person stopped typing.
    fn on_typing_tick(&mut self, key: Control) {
        let Some(d) = self.drafts.get_mut(&key) else {
            return;
        };
        match d.tick(dom::now_ms()) {
            Tick::Commit(text) => self.on_number(key, &text),
            Tick::Wait(ms) => after_ms(ms, move || with_app(move |app| app.on_typing_tick(key))),
            Tick::Idle => {}
        }
    }

    /// Enter (or, with `blur`, leaving the box): apply what was typed now.
    fn on_typed_done(&mut self, key: Control, blur: bool) {
        let Some(d) = self.drafts.get_mut(&key) else {
            return;
        };
        if let Some(text) = if blur { d.blur() } else { d.enter() } {
            self.on_number(key, &text);
        }
    }

    /// Apply a typed value (a commit of [`TypedDraft`]).
    fn on_number(&mut self, key: Control, text: &str) {
        let s = controls::spec(key);
        match controls::parse_value(key, text) {
            Ok(v) => self.apply(key, v, false),
            Err(m) => {
                self.set_message(s.id, &m);
                readout::status(&format!(
                    "{}: not applied; the last good result stays",
                    plain(s.symbol())
                ));
            }
        }
    }

    fn on_option(&mut self, id: &str, on: bool) {
        match id {
            "apart" => {
                self.state.apart = on;
                if !on && self.state.controls.bearing2 != self.state.controls.bearing1 {
                    self.state.controls.bearing2 = self.state.controls.bearing1;
                    self.sync_input(controls::spec(Control::Bearing2), true);
                    self.write_hash();
                    self.sync_apart();
                    self.request(false);
                    return;
                }
                self.sync_apart();
            }
            "log" => {
                self.state.log_spectrum = on;
                self.draw_spectrum();
            }
            "marks" => {
                self.state.mesh_marks = on;
                self.draw_spectrum();
            }
            _ => {}
        }
        self.write_hash();
    }

    fn on_hashchange(&mut self) {
        let hash = location_hash();
        if hash == self.written_hash {
            return;
        }
        let (
            Link {
                page: state,
                extras,
                stiffness,
            },
            notices,
        ) = Link::parse(&hash);
        if stiffness != self.st.applied {
            self.sync_geo_inputs(&stiffness);
            self.set_stiffness_from_link(stiffness);
        }
        self.state = state;
        self.sync_all_inputs();
        show_banner(&url_state::notice(&notices), false);
        self.request(false);
        if extras != self.sw.extras() {
            self.start_from_link(extras);
        }
        self.map_from_hashchange(&hash);
        self.written_hash.clear();
        self.write_hash();
    }

    /// Post a live request for the current controls (from rest when `reset`).
    fn request(&mut self, reset: bool) {
        self.next_id += 1;
        let id = self.next_id;
        if reset {
            self.drop_below = id;
            dom::set_text("jump", "");
        }
        self.sent.push_back((id, dom::now_ms()));
        while self.sent.len() > 64 {
            self.sent.pop_front();
        }
        readout::status(if reset {
            "restarting from rest…"
        } else {
            "solving…"
        });
        let request = Request::Live {
            id,
            controls: self.state.controls,
            window: self.window,
            reset,
        };
        if let Some(c) = self.client.as_mut() {
            c.send(request);
        }
    }

    fn on_worker(&mut self, event: WorkerEvent) {
        let event = match event {
            WorkerEvent::Response(r) => Ok(*r),
            WorkerEvent::Crashed(m) => Err(m),
        };
        match event {
            Ok(Response::Ready) => {
                if let Some(c) = self.client.as_mut() {
                    c.mark_ready();
                }
            }
            Ok(Response::Live(result)) => self.on_result(result),
            Ok(Response::Error { id, field, message }) => {
                if self.on_stiffness_error(id, field.as_ref(), &message) {
                    return;
                }
                let spec = match field {
                    Some(ErrorField::Control(c)) => Some(controls::spec(c)),
                    _ => None,
                };
                match spec {
                    Some(s) => self.set_message(s.id, &message),
                    None => {
                        show_banner(&format!("The solver refused request {id}: {message}"), true)
                    }
                }
                readout::status("last request refused; the last good result stays");
            }
            Ok(Response::Panic { message }) => {
                self.recover(&format!("The solver crashed ({message})"));
            }
            Ok(Response::Stiffness(result)) => self.on_stiffness(result),
            Ok(
                Response::SweepChunk { .. }
                | Response::SweepEvents { .. }
                | Response::MapRows { .. },
            ) => {}
            Err(message) => {
                self.recover(&format!("The solver stopped ({message})"));
            }
        }
    }

    /// Restart the worker after a crash (on the next task: we may be inside its handler).
    fn recover(&mut self, what: &str) {
        if self.restarting {
            return; // the trap that follows a reported panic: already being restarted
        }
        let now = dom::now_ms();
        self.crashes.retain(|t| now - t < RESTART_WINDOW_MS);
        self.crashes.push(now);
        if self.crashes.len() > MAX_RESTARTS {
            show_banner(
                &format!("{what} repeatedly; not restarting it. Reload the page to try again."),
                true,
            );
            readout::status("solver stopped");
            return;
        }
        show_banner(
            &format!("{what}. It was restarted from rest; the charts show the last good result."),
            true,
        );
        self.restarting = true;
        later(|| {
            with_app(|app| {
                app.restarting = false;
                let restarted = app.client.as_mut().map(|c| c.restart());
                if let Some(Err(e)) = restarted {
                    show_banner(&e, true);
                }
                app.request(true);
            })
        });
    }

    fn on_result(&mut self, result: LiveResult) {
        if result.id < self.drop_below || result.id <= self.last_drawn {
            return; // stale: a newer result is on screen, or it predates a reset
        }
        self.last_drawn = result.id;
        let diverged = result.summary.motion == crate::analysis::Motion::Diverged;
        let t_draw = dom::now_ms();
        if !diverged {
            if let Err(e) = self.draw_all(&result) {
                show_banner(&e, true);
            }
        }
        self.updates += 1;
        readout::show(&result.summary, self.updates, result.controls.omega);
        if !diverged {
            self.name_jump(&result);
        }
        super::design::show(&result.summary);
        let now = dom::now_ms();
        let sent = self
            .sent
            .iter()
            .find(|(id, _)| *id == result.id)
            .map(|(_, t)| now - t);
        let pending = self.next_id > result.id;
        readout::status(&match (diverged, sent) {
            (true, _) => "diverged: the charts keep the last good result".to_string(),
            (false, Some(ms)) => format!(
                "{ms:.0} ms (draw {:.0} ms){}",
                now - t_draw,
                if pending { " · solving…" } else { "" }
            ),
            (false, None) => "up to date".to_string(),
        });
        if !diverged {
            self.last = Some(result);
        }
    }

    /// Name a branch change in the read-out (`#jump`) when the u range jumped since the last
    /// result drawn (not across a restart from rest). The line stays until the next jump or
    /// restart: it names the Ω it happened at.
    fn name_jump(&mut self, r: &LiveResult) {
        let range = (r.summary.u_min, r.summary.u_max);
        if let Some((id, prev)) = self.last_range {
            if id >= self.drop_below {
                if let Some(j) = Jump::between(prev, range) {
                    self.jumps += 1;
                    dom::set_text("jump", &j.text(r.controls.omega));
                    dom::set_attr("jump", "data-jumps", &self.jumps.to_string());
                }
            }
        }
        self.last_range = Some((r.id, range));
    }

    fn spectrum_options(&self) -> SpectrumOptions {
        SpectrumOptions {
            log: self.state.log_spectrum,
            mesh_marks: self.state.mesh_marks,
        }
    }

    fn draw_all(&self, r: &LiveResult) -> Result<(), String> {
        for chart in Chart::ALL.into_iter().filter(|c| !c.is_sweep()) {
            if let Some(cv) = dom::canvas(chart.name()) {
                draw_live(chart, &cv, r, self.spectrum_options())?;
            }
        }
        Ok(())
    }

    fn draw_spectrum_of(&self, r: &LiveResult) -> Result<(), String> {
        match dom::canvas(Chart::Spectrum.name()) {
            Some(cv) => draw_live(Chart::Spectrum, &cv, r, self.spectrum_options()),
            None => Ok(()),
        }
    }

    fn draw_spectrum(&self) {
        if let Some(r) = self.last.as_ref() {
            if let Err(e) = self.draw_spectrum_of(r) {
                show_banner(&e, true);
            }
        }
    }

    /// Redraw on the next animation frame (window resizes come in bursts).
    fn schedule_redraw(&mut self) {
        if self.redraw_pending {
            return;
        }
        self.redraw_pending = true;
        let cb = Closure::once_into_js(|| {
            with_app(|app| {
                app.redraw_pending = false;
                if let Some(r) = app.last.take() {
                    if let Err(e) = app.draw_all(&r) {
                        show_banner(&e, true);
                    }
                    app.last = Some(r);
                }
            })
        });
        if let Some(w) = web_sys::window() {
            let _ = w.request_animation_frame(cb.unchecked_ref());
        }
    }
}
