//! The sweep panel's DOM side: bifurcation diagram + LLE chart over one parameter, run on the
//! worker pool in continuation chunks, streamed, cancellable; click a column to set the live
//! panel, drag a box to zoom (a new sweep over the box's range), the paper's figures as
//! presets, PNG / CSV export of every chart. The panel's logic is
//! [`crate::ui::sweep_panel::SweepPanel`]: events become its messages, its effects are carried
//! out here, and [`App::render_sweep`] writes what changed of its status.
//!
//! Test contract: #sweep-param (omega, b, zeta, fe, bearing), #sweep-from, #sweep-to,
//! #sweep-points, #sweep-dir (up, down, both), #sweep-run, #sweep-cancel, #sweep-progress
//! (0-100), #sweep-status[data-state = idle | running | done | cancelled][data-columns]
//! [data-first-ms][data-elapsed-ms]; canvases #bifurcation (with the plot area in CSS px as
//! data-left/-top/-width/-height and its range as data-x0/-x1/-y0/-y1) and #lle; presets are
//! the elements with data-preset; export buttons #export-{chart}-{png|csv}. The K_v chart
//! (Ω sweeps only): #sweep-kv-figure[hidden], canvas #sweep-kv[data-axis = omega | rpm]
//! [data-x-title][data-model-points][data-iso-points][data-grade], switch #sweep-kv-x,
//! grade input #iso-grade with its message #iso-grade-msg; the axis and the grade are in the
//! link (`kvx=rpm`, `grade=9`). The diagram and the LLE chart are labelled in the page's
//! units (`ui::units::SweepAxes`; `data-x-title`, `data-y-title`, `data-units`).

use std::rc::Rc;

use wasm_bindgen::JsCast;
use web_sys::MouseEvent;

use crate::analysis::sweep::{SweepParam, SweepSpec};
use crate::gear::iso6336::DEFAULT_GRADE;
use crate::model::units::PhysicalScales;
use crate::presets::{presets, Preset, PresetKind};
use crate::protocol::Response;
use crate::ui::controls::fmt_value;
use crate::ui::export::{kv_csv, live_csv_in, sweep_csv, Chart, Format, LiveUnits};
use crate::ui::kv::{self, KvAxis};
use crate::ui::sweep::param_options;
use crate::ui::sweep_panel::{
    default_range, figure_number, redraw_delay_ms, Effect, Form, Msg, Phase, Status, SweepPanel,
};
use crate::ui::url_state::Extras;

use super::super::charts::bifurcation::Geom;
use super::super::dom::{
    self, by_id, el, input, set_attr, set_text, set_value, show_banner, value_of,
};
use super::super::export::{download_png, download_text, print_canvas};
use super::super::pool::{self, pool_size, Pool, PoolEvent};
use super::super::worker_client::{WorkerEvent, WORKER_URL};
use super::live_ui::draw_live;
use super::pool_panel::{self, StatusIds};
pub use super::sweep_charts::synthetic_columns;
use super::{listen, on_click, with_app, App};

/// Where the sweep's [`Status`] is written.
const STATUS_IDS: StatusIds = StatusIds {
    status: "sweep-status",
    cancel: "sweep-cancel",
    back: &["zoom-back", "zoom-reset"],
    message: "sweep-msg",
    picked: "sweep-picked",
    inputs: &["from", "to", "points"],
    input_prefix: "sweep-",
};

/// The sweep panel: its state machine and what only the page has (workers, clock, canvas
/// geometry, the status last written).
#[derive(Default)]
pub struct SweepUi {
    pub(super) pool: Option<Pool>,
    pub(super) panel: SweepPanel,
    pub(super) first_ms: Option<f64>,
    pub(super) geom: Option<Geom>,
    pub(super) redraw_pending: bool,
    /// A progress redraw is waiting for its turn (`ui::sweep_panel::redraw_delay_ms`).
    pub(super) redraw_timer: bool,
    /// When the charts last drew columns (ms, `dom::now_ms`), during the current sweep.
    pub(super) drawn_ms: Option<f64>,
    /// Drag start (CSS px relative to the canvas) while the mouse is down on the diagram.
    pub(super) drag: Option<(f64, f64)>,
    /// The status as last written to the DOM (only changes are written).
    pub(super) shown: Option<Status>,
    /// The keyboard's column cursor on the diagram (a column value; [`crate::ui::sweep_keys`]).
    pub(super) cursor: Option<f64>,
}

impl SweepUi {
    /// The sweep and preset as the URL records them.
    pub fn extras(&self) -> Extras {
        self.panel.extras()
    }
}

/// The form's texts.
pub(super) fn read_form() -> Form {
    Form {
        param: value_of("sweep-param"),
        from: value_of("sweep-from"),
        to: value_of("sweep-to"),
        points: value_of("sweep-points"),
        dir: value_of("sweep-dir"),
        reset: dom::input("sweep-reset").is_some_and(|i| i.checked()),
    }
}

fn fill_form(spec: &SweepSpec) {
    let f = Form::of(spec);
    set_value("sweep-param", &f.param);
    set_value("sweep-from", &f.from);
    set_value("sweep-to", &f.to);
    set_value("sweep-points", &f.points);
    set_value("sweep-dir", &f.dir);
    if let Some(i) = dom::input("sweep-reset") {
        i.set_checked(f.reset);
    }
}

/// Build the parameter options, the preset list and the export buttons, wire the panel's
/// events.
pub fn build() {
    dom::fill_options("sweep-param", &param_options());
    if let Some(list) = by_id("presets") {
        let mut last = 0;
        let mut group: Option<web_sys::Element> = None;
        for p in presets() {
            let n = figure_number(&p.id);
            if n != last || group.is_none() {
                let g = el("div", "preset-group", None);
                let _ = list.append_child(&g);
                group = Some(g);
                last = n;
            }
            let Some(g) = group.as_ref() else { continue };
            let (fig, what) = p.caption.split_once(": ").unwrap_or(("", &p.caption));
            let b = el("button", "preset", None);
            let _ = b.set_attribute("type", "button");
            let _ = b.set_attribute("data-preset", &p.id);
            let _ = b.set_attribute("title", &p.caption);
            let kind = match p.kind {
                PresetKind::Sweep { .. } => "sweep",
                PresetKind::Response => "response",
            };
            let _ = b.set_attribute("data-kind", kind);
            b.append_child(&el("span", "fig", Some(fig.trim_start_matches("Fig. "))))
                .ok();
            b.append_child(&el("span", "what", Some(what))).ok();
            let _ = g.append_child(&b);
            let id = p.id.clone();
            listen(&b, "click", move |_| {
                let id = id.clone();
                with_app(move |app| app.apply_preset(&id, true));
            });
        }
    }
    for chart in Chart::ALL {
        let Some(canvas) = by_id(chart.name()) else {
            continue;
        };
        let Some(caption) = canvas
            .closest("figure")
            .ok()
            .flatten()
            .and_then(|f| f.query_selector("figcaption").ok().flatten())
        else {
            continue;
        };
        let span = el("span", "exports", None);
        for format in Format::ALL {
            let (name, ext) = (chart.name(), format.name());
            let b = el("button", "export", Some(&ext.to_uppercase()));
            b.set_id(&format!("export-{name}-{ext}"));
            let _ = b.set_attribute("type", "button");
            let _ = b.set_attribute(
                "title",
                &match format {
                    Format::Png => {
                        format!("Download the {name} chart as PNG at print resolution (3×)")
                    }
                    Format::Csv => format!("Download the data behind the {name} chart as CSV"),
                },
            );
            listen(&b, "click", move |_| {
                with_app(move |app| {
                    if let Err(e) = app.export(chart, format) {
                        show_banner(&e, true);
                    }
                })
            });
            let _ = span.append_child(&b);
        }
        let _ = caption.append_child(&span);
    }
    on_click("sweep-run", |_| with_app(|app| app.run_from_form()));
    on_click("sweep-cancel", |_| with_app(|app| app.sweep(Msg::Cancel)));
    on_click("zoom-back", |_| {
        with_app(|app| app.sweep(Msg::Back { reset: false }))
    });
    on_click("zoom-reset", |_| {
        with_app(|app| app.sweep(Msg::Back { reset: true }))
    });
    if let Some(s) = by_id("sweep-param") {
        listen(&s, "change", |_| {
            if let Some(p) = SweepParam::parse_control(&value_of("sweep-param")) {
                let (a, b) = default_range(p);
                set_value("sweep-from", &fmt_value(a));
                set_value("sweep-to", &fmt_value(b));
            }
        });
    }
    set_value("iso-grade", &DEFAULT_GRADE.to_string());
    if let Some(s) = by_id("sweep-kv-x") {
        listen(&s, "change", |_| {
            with_app(|app| {
                let axis = KvAxis::from_key(&value_of("sweep-kv-x")).unwrap_or_default();
                app.live.settings(|s| s.kv_axis = axis);
                app.write_hash();
                app.draw_kv();
            })
        });
    }
    if let Some(i) = by_id("iso-grade") {
        listen(&i, "input", |_| {
            with_app(|app| match kv::parse_grade(&value_of("iso-grade")) {
                Ok(g) => {
                    app.live.settings(|s| s.iso_grade = g);
                    app.write_hash();
                    set_text("iso-grade-msg", "");
                    if let Some(i) = input("iso-grade") {
                        let _ = i.remove_attribute("aria-invalid");
                    }
                    app.draw_kv();
                }
                // The message beside the field; the chart keeps the last valid grade.
                Err(e) => {
                    set_text("iso-grade-msg", &e);
                    set_attr("iso-grade", "aria-invalid", "true");
                }
            })
        });
    }
    if let Some(c) = dom::canvas("bifurcation") {
        // The diagram reads its pixels back at every redraw: keep the canvas in CPU memory.
        let opts = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&opts, &"willReadFrequently".into(), &true.into());
        let _ = c.get_context_with_context_options("2d", &opts);
    }
    if let Some(c) = by_id("bifurcation") {
        listen(&c, "mousedown", |e| {
            if let Some(m) = e.dyn_ref::<MouseEvent>() {
                let p = (m.offset_x() as f64, m.offset_y() as f64);
                m.prevent_default();
                with_app(move |app| app.sw.drag = Some(p));
            }
        });
        listen(&c, "mousemove", |e| {
            if let Some(m) = e.dyn_ref::<MouseEvent>() {
                let p = (m.offset_x() as f64, m.offset_y() as f64);
                with_app(move |app| app.drag_box(p));
            }
        });
        listen(&c, "mouseup", |e| {
            if let Some(m) = e.dyn_ref::<MouseEvent>() {
                let p = (m.offset_x() as f64, m.offset_y() as f64);
                with_app(move |app| app.drag_end(p));
            }
        });
        // Keyboard: the key → message mapping is ui::sweep_keys; here keys are only forwarded.
        listen(&c, "keydown", |e| {
            if let Some(k) = e.dyn_ref::<web_sys::KeyboardEvent>() {
                let key = k.key();
                if crate::ui::sweep_keys::handles(&key) && !k.ctrl_key() && !k.meta_key() {
                    k.prevent_default();
                    let shift = k.shift_key();
                    with_app(move |app| app.sweep_key(&key, shift));
                }
            }
        });
        listen(&c, "blur", |_| {
            with_app(|app| {
                if app.sw.cursor.take().is_some() {
                    app.schedule_sweep_redraw();
                }
            })
        });
        listen(&c, "mouseleave", |_| {
            with_app(|app| {
                app.sw.drag = None;
                set_attr("zoom-box", "class", "zoom-box hidden");
            })
        });
    }
    // Benchmark hook: draw a synthetic 500 000-point diagram and time the redraw.
    listen(&dom::document(), "hcrg-bench-redraw", |_| {
        with_app(|app| app.bench_redraw())
    });
}

impl App {
    /// Start the pool (called once the page is up).
    pub(super) fn start_pool(&mut self) {
        let sink = |i: usize| -> Rc<dyn Fn(WorkerEvent)> {
            Rc::new(move |ev| with_app(move |a| a.on_pool(i, ev)))
        };
        match Pool::start(WORKER_URL, pool_size(), sink) {
            Ok(p) => self.sw.pool = Some(p),
            Err(e) => show_banner(&format!("sweep workers: {e}"), true),
        }
        self.render_sweep();
    }

    /// Give the panel a message, carry out its effects and show its new status.
    pub(super) fn sweep(&mut self, msg: Msg) {
        let effects = self.sw.panel.update(msg, dom::now_ms());
        for effect in effects {
            match effect {
                Effect::StopWorkers => pool::stop_workers(self.sw.pool.as_mut(), "sweep workers"),
                Effect::Deal => self.deal(),
                Effect::Started => {
                    self.sw.first_ms = None;
                    self.sw.drawn_ms = None;
                    set_attr("sweep-status", "data-first-ms", "");
                    set_attr("sweep-status", "data-elapsed-ms", "");
                }
                Effect::FillForm(spec) => fill_form(&spec),
                Effect::SetLive(controls) => self.set_live(controls, true),
                Effect::WriteHash => self.write_hash(),
                Effect::Redraw => self.schedule_sweep_redraw(),
            }
        }
        self.render_sweep();
    }

    /// Post chunks to every idle worker.
    fn deal(&mut self) {
        pool::deal(self.sw.pool.as_mut(), |idle| self.sw.panel.deal(idle));
    }

    /// Write what changed of the panel's status: status line, progress, buttons, messages.
    fn render_sweep(&mut self) {
        let workers = self.sw.pool.as_ref().map(|p| p.len()).unwrap_or(0);
        let now = self.sw.panel.status(dom::now_ms(), workers);
        let old = self.sw.shown.take();
        pool_panel::render(&STATUS_IDS, old.as_ref().map(|o| &o.panel), &now.panel);
        let changed = |f: &dyn Fn(&Status) -> bool| old.as_ref().is_none_or(|o| !f(o));
        if let Some(pct) = now
            .percent
            .filter(|_| changed(&|o| o.percent == now.percent))
        {
            set_attr("sweep-progress", "value", &format!("{:.1}", pct));
        }
        if let Some(n) = now
            .columns
            .filter(|_| changed(&|o| o.columns == now.columns))
        {
            set_attr("sweep-status", "data-columns", &n.to_string());
        }
        let depth = now.panel.zoom_depth;
        if changed(&|o| o.panel.zoom_depth == depth) {
            set_attr("zoom-back", "data-depth", &depth.to_string());
        }
        if let Some(v) = now
            .selected
            .filter(|_| changed(&|o| o.selected == now.selected))
        {
            set_attr("bifurcation", "data-selected", &v.to_string());
        }
        self.sw.shown = Some(now);
    }

    /// The link's sweep / preset, after the live panel has been set from the same link.
    pub(super) fn start_from_link(&mut self, extras: Extras) {
        if let Some(l) = extras.sweep {
            fill_form(&l.spec);
            self.sweep(Msg::Run {
                window: Some(l.window()),
                spec: l.spec,
                base: self.state().controls,
                preset: extras.preset,
            });
            self.show_caption();
        } else if let Some(p) = extras.preset {
            self.apply_preset(&p, false);
        }
    }

    fn show_caption(&self) {
        let preset = self.sw.panel.preset();
        let text = preset
            .and_then(crate::presets::preset)
            .map(|p| p.caption)
            .unwrap_or_default();
        set_text("sweep-caption", &text);
        for p in presets() {
            let sel = format!("[data-preset=\"{}\"]", p.id);
            if let Ok(Some(e)) = dom::document().query_selector(&sel) {
                let on = preset == Some(p.id.as_str());
                let _ = e.set_attribute("aria-pressed", if on { "true" } else { "false" });
            }
        }
    }

    /// Apply a paper figure: a response preset sets the live sliders; a sweep preset sets
    /// the fixed values and runs the sweep.
    pub(super) fn apply_preset(&mut self, id: &str, scroll: bool) {
        let Some(p): Option<Preset> = crate::presets::preset(id) else {
            show_banner(&format!("unknown figure {id}"), true);
            return;
        };
        self.set_live(p.controls, true);
        match p.sweep_spec() {
            None => {
                self.sweep(Msg::ResponsePreset {
                    preset: p.id.clone(),
                });
                show_banner(&p.caption, false);
                if scroll {
                    if let Some(w) = web_sys::window() {
                        w.scroll_to_with_x_and_y(0.0, 0.0);
                    }
                }
            }
            Some(spec) => {
                fill_form(&spec);
                if scroll {
                    if let Some(s) = by_id("sweep-section") {
                        s.scroll_into_view();
                    }
                }
                self.sweep(Msg::Run {
                    spec,
                    base: p.controls,
                    window: None,
                    preset: Some(p.id.clone()),
                });
            }
        }
        self.show_caption();
    }

    fn run_from_form(&mut self) {
        let msg = match read_form().spec(&self.state().controls) {
            Ok(spec) => Msg::Run {
                spec,
                base: self.state().controls,
                window: self.sw.panel.window_setting(),
                preset: None,
            },
            Err((field, message)) => Msg::FormError { field, message },
        };
        self.sweep(msg);
        self.show_caption();
    }

    /// Every sweep worker (and every respawned one) takes the pair's preamble (the stiffness
    /// and the load, [`App::pool_preamble`]) before its next chunk; a running sweep is
    /// cancelled by `changed` (its columns used the old pair).
    pub(super) fn set_pool_preamble(&mut self, changed: Msg) {
        let preamble = self.pool_preamble();
        let load = matches!(changed, Msg::LoadChanged);
        self.sweep(changed);
        if let Some(p) = self.sw.pool.as_mut() {
            p.set_preamble(preamble);
        }
        self.set_branch_preamble();
        self.set_study_preamble(load);
        self.set_basins_preamble();
    }

    fn on_pool(&mut self, i: usize, event: WorkerEvent) {
        match pool::take(self.sw.pool.as_mut(), i, event, "sweep workers") {
            PoolEvent::Ready => self.deal(),
            PoolEvent::Answer {
                response: Response::Error { id, message, .. },
                held,
            } => self.sweep(Msg::Failed {
                id,
                held: held.is_some(),
                message,
            }),
            PoolEvent::Answer { response, held } => {
                if let Some(msg) = Msg::of_response(response, held) {
                    self.sweep(msg);
                }
            }
            PoolEvent::Crashed { requeue, message } => {
                self.sweep(Msg::Crashed { requeue, message })
            }
        }
    }

    pub(super) fn schedule_sweep_redraw(&mut self) {
        let running = self.sw.panel.phase() == Phase::Running;
        let delay = redraw_delay_ms(running, self.sw.drawn_ms, dom::now_ms());
        if delay > 0.0 {
            if !self.sw.redraw_timer && !self.sw.redraw_pending {
                self.sw.redraw_timer = true;
                dom::after_ms(delay, || {
                    with_app(|app| {
                        app.sw.redraw_timer = false;
                        app.schedule_sweep_redraw();
                    })
                });
            }
            return;
        }
        if self.sw.redraw_pending {
            return;
        }
        self.sw.redraw_pending = true;
        dom::next_frame(|| {
            with_app(|app| {
                app.sw.redraw_pending = false;
                app.draw_sweep();
            })
        });
    }

    /// The sweep's distinct column values, sorted (the keyboard cursor's stops).
    fn column_values(&self) -> Vec<f64> {
        let Some(run) = self.sw.panel.run() else {
            return Vec::new();
        };
        let mut v: Vec<f64> = run.columns().map(|c| c.value).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// A key on the focused diagram ([`crate::ui::sweep_keys::on_key`]).
    fn sweep_key(&mut self, key: &str, shift: bool) {
        let (Some(run), Some(view)) = (self.sw.panel.run(), self.view()) else {
            return;
        };
        let param = run.spec.param;
        let values = self.column_values();
        let r = crate::ui::sweep_keys::on_key(key, shift, &values, self.sw.cursor, view.x, param);
        let moved = r.cursor != self.sw.cursor;
        self.sw.cursor = r.cursor;
        match r.msg {
            Some(msg) => self.sweep(msg),
            None if moved => self.schedule_sweep_redraw(),
            None => {}
        }
        self.announce_cursor();
    }

    /// The cursor's column in words (`#bifurcation-cursor`, a polite live region) and as
    /// `data-cursor` on the canvas.
    fn announce_cursor(&self) {
        let Some(run) = self.sw.panel.run() else {
            return;
        };
        let Some(v) = self.sw.cursor else {
            set_attr("bifurcation", "data-cursor", "");
            return;
        };
        set_attr("bifurcation", "data-cursor", &v.to_string());
        // As a pick writes it: relative to the sweep's step (1.719, not 1.718644068).
        let step = self.sw.panel.x_range().map(|(_, s)| s).unwrap_or(0.0);
        let shown = crate::ui::controls::round_to_step(v, step);
        let motions: Vec<String> = run
            .columns()
            .filter(|c| c.value == v)
            .map(|c| format!("{} ({} sweep)", c.motion.label(), c.direction.name()))
            .collect();
        set_text(
            "bifurcation-cursor",
            &format!(
                "cursor at {} = {}: {}; Enter sets the live panel there",
                crate::ui::controls::plain(run.spec.param.symbol()),
                fmt_value(shown),
                motions.join(", ")
            ),
        );
    }

    /// CSS px on the canvas → canvas px.
    fn to_canvas(&self, p: (f64, f64)) -> (f64, f64) {
        let s = self.sw.geom.map(|g| g.scale).unwrap_or(1.0);
        (p.0 * s, p.1 * s)
    }

    fn drag_box(&mut self, p: (f64, f64)) {
        let Some(start) = self.sw.drag else { return };
        if (p.0 - start.0).abs() < 5.0 {
            set_attr("zoom-box", "class", "zoom-box hidden");
            return;
        }
        if let Some(b) = dom::html("zoom-box") {
            let st = b.style();
            let _ = st.set_property("left", &format!("{}px", start.0.min(p.0)));
            let _ = st.set_property("top", &format!("{}px", start.1.min(p.1)));
            let _ = st.set_property("width", &format!("{}px", (p.0 - start.0).abs()));
            let _ = st.set_property("height", &format!("{}px", (p.1 - start.1).abs()));
            b.set_class_name("zoom-box");
        }
    }

    fn drag_end(&mut self, p: (f64, f64)) {
        let Some(start) = self.sw.drag.take() else {
            return;
        };
        set_attr("zoom-box", "class", "zoom-box hidden");
        let Some(g) = self.sw.geom else { return };
        let (a, b) = (self.to_canvas(start), self.to_canvas(p));
        if (p.0 - start.0).abs() < 5.0 {
            if g.contains(b.0, b.1) {
                let (value, _) = g.from_px(b.0, b.1);
                self.sweep(Msg::Pick { value });
            }
            return;
        }
        let (va, ua) = g.from_px(a.0.clamp(g.left as f64, (g.left + g.width) as f64), a.1);
        let (vb, ub) = g.from_px(b.0.clamp(g.left as f64, (g.left + g.width) as f64), b.1);
        let y = if (p.1 - start.1).abs() >= 5.0 {
            Some((ua.min(ub), ua.max(ub)))
        } else {
            None
        };
        self.sweep(Msg::Zoom {
            lo: va.min(vb),
            hi: va.max(vb),
            y,
        });
    }

    /// Download a chart as PNG (drawn again at print resolution by the same code as on
    /// screen) or its data as CSV.
    fn export(&mut self, chart: Chart, format: Format) -> Result<(), String> {
        let name = format!(
            "{}-{}.{}",
            self.sw.panel.file_stem(),
            chart.name(),
            format.name()
        );
        let stiffness = &self.st.applied;
        if format == Format::Csv {
            let text = if chart == Chart::Kv {
                let run = self.sw.panel.run().ok_or("no sweep to export yet")?;
                // The same pair as the chart's ISO curve: the one the stiffness panel applied.
                let (params, pair) = self.applied_pair()?;
                let grade = self.state().iso_grade;
                kv_csv(run, self.state().kv_axis, &params, &pair, grade, stiffness)
            } else if chart.is_sweep() {
                let run = self.sw.panel.run().ok_or("no sweep to export yet")?;
                let units = crate::export::CsvUnits {
                    units: self.state().units,
                    scales: PhysicalScales::of(self.op_params()),
                };
                sweep_csv(chart, run, &units, stiffness)?
            } else {
                let r = self.last.as_ref().ok_or("no live result to export yet")?;
                let units = LiveUnits {
                    units: self.state().units,
                    scales: crate::ui::units::scales_of(r, self.op_params()),
                    wave: self.state().wave,
                };
                live_csv_in(chart, r, &self.window, stiffness, &units).ok_or("no data")?
            };
            return download_text(&name, &text, "text/csv");
        }
        let like = dom::canvas(chart.name()).ok_or("no canvas")?;
        let c = print_canvas(&like)?;
        if chart.is_sweep() {
            self.draw_sweep_on(chart, &c)?;
        } else {
            let r = self.last.as_ref().ok_or("no live result to export yet")?;
            draw_live(chart, &c, &self.live_view(r), self.spectrum_options())?;
        }
        download_png(&c, &name)
    }
}
