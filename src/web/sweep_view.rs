//! The sweep panel's view: it owns the panel's elements (the form, Run, Cancel, Back and
//! Reset, the progress bar, the status line, message and picked note, the figure presets and
//! their caption, the bifurcation diagram with its zoom box, events, tap targets, keyboard
//! cursor and summary, the LLE chart, the K_v chart with its axis switch and grade), renders
//! what [`crate::ui::sweep_panel::SweepPanel`] decides and forwards their events to it. It
//! also builds every chart's PNG / CSV export buttons.
//!
//! Test contract: `#sweep-param` (omega, b, zeta, fe, bearing), `#sweep-from`, `#sweep-to`,
//! `#sweep-points`, `#sweep-dir` (up, down, both), `#sweep-run`, `#sweep-cancel`,
//! `#sweep-progress` (0-100), `#sweep-status[data-state = idle | running | done |
//! cancelled][data-columns][data-first-ms][data-elapsed-ms]`; canvases `#bifurcation` (with the
//! plot area in CSS px as `data-left/-top/-width/-height` and its range as
//! `data-x0/-x1/-y0/-y1`) and `#lle`; presets are the elements with `data-preset`; export
//! buttons `#export-{chart}-{png|csv}`. The K_v chart (Ω sweeps only):
//! `#sweep-kv-figure[hidden]`, canvas `#sweep-kv[data-axis = omega | rpm][data-x-title]
//! [data-model-points][data-iso-points][data-grade]`, switch `#sweep-kv-x`, grade input
//! `#iso-grade` with its message `#iso-grade-msg`; the axis and the grade are in the link
//! (`kvx=rpm`, `grade=9`). The diagram and the LLE chart are labelled in the page's units
//! (`ui::units::SweepAxes`; `data-x-title`, `data-y-title`, `data-units`).

use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlCanvasElement, HtmlInputElement, HtmlSelectElement};

use crate::analysis::events::Event;
use crate::analysis::sweep::{Direction, SweepParam, SweepSpec};
use crate::gear::iso6336::DEFAULT_GRADE;
use crate::gear::PairGeometry;
use crate::model::units::{PhysicalScales, Units};
use crate::model::GearPairParams;
use crate::presets::{presets, PresetKind};
use crate::protocol::Column;
use crate::ui::controls::fmt_value;
use crate::ui::export::{Chart, Format};
use crate::ui::kv::{self, KvAxis};
use crate::ui::sweep::{coexistence_attr, event_text, param_options};
use crate::ui::sweep_panel::{default_range, figure_number, Form, Msg, Status, SweepPanel};
use crate::ui::units::SweepAxes;

use super::app::{listen, listen_drag, with_app, App};
use super::charts::bifurcation::{self, Geom, LabelBox, Marks, View};
use super::charts::kv as kv_chart;
use super::dom::{
    by_id, canvas, el, mark_titles, put_attr, put_text, show_banner, PanelStatusView,
};

/// The diagram as drawn: its plot area and the event labels' boxes.
pub type Drawn = (Geom, Vec<LabelBox>);

/// What the K_v chart is drawn with besides the sweep: its x axis, the ISO grade and the pair
/// the stiffness panel applied (Table 1's for Table 2), the one the sweep workers solve with.
/// Asked for only when the chart is drawn (the pair may be computed then).
pub struct KvInputs {
    /// The chart's x axis (Ω or pinion rpm).
    pub axis: KvAxis,
    /// The ISO 6336-1 accuracy grade of the ISO curve.
    pub grade: u8,
    /// The applied pair's parameters and geometry, or why there is none.
    pub applied: Result<(GearPairParams, PairGeometry), String>,
}

/// The panel's elements.
pub struct SweepView {
    param: HtmlSelectElement,
    range: [HtmlInputElement; 3],
    dir: HtmlSelectElement,
    reset: HtmlInputElement,
    section: Element,
    status: PanelStatusView,
    progress: Element,
    caption: Element,
    presets: Vec<(String, Element)>,
    diagram: HtmlCanvasElement,
    lle: HtmlCanvasElement,
    zoom_box: web_sys::HtmlElement,
    events: Element,
    marks: Element,
    detail: Element,
    cursor_text: Element,
    description: Element,
    kv_figure: Element,
    kv: HtmlCanvasElement,
    kv_x: HtmlSelectElement,
    grade: HtmlInputElement,
    grade_message: Element,
    /// The diagram's plot area as last drawn (for picking and zooming).
    geom: Option<Geom>,
    /// Drag start (CSS px relative to the canvas) while the mouse is down on the diagram.
    drag: Option<(f64, f64)>,
    /// The status as last written (only changes are written).
    shown: Option<Status>,
}

/// The diagram's x range, y zoom, column spacing and selection, when a sweep is shown.
pub fn chart_view(panel: &SweepPanel) -> Option<View> {
    let (x, spacing) = panel.x_range()?;
    Some(View {
        x,
        y: panel.view_y(),
        spacing,
        selected: panel.selected(),
    })
}

impl SweepView {
    /// Find the panel's elements, build the parameter options, the preset list and every
    /// chart's export buttons and forward their events; `None` when the page has no such
    /// panel.
    pub fn build() -> Option<Self> {
        let select = |id: &str| by_id(id).and_then(|e| e.dyn_into::<HtmlSelectElement>().ok());
        let input = |id: &str| super::dom::input(id);
        let status = PanelStatusView {
            status: by_id("sweep-status")?,
            cancel: by_id("sweep-cancel")?,
            back: vec![by_id("zoom-back")?, by_id("zoom-reset")?],
            message: by_id("sweep-msg")?,
            picked: by_id("sweep-picked")?,
            inputs: vec![
                ("from", by_id("sweep-from")?),
                ("to", by_id("sweep-to")?),
                ("points", by_id("sweep-points")?),
            ],
        };
        let mut view = Self {
            param: select("sweep-param")?,
            range: [
                input("sweep-from")?,
                input("sweep-to")?,
                input("sweep-points")?,
            ],
            dir: select("sweep-dir")?,
            reset: input("sweep-reset")?,
            section: by_id("sweep-section")?,
            status,
            progress: by_id("sweep-progress")?,
            caption: by_id("sweep-caption")?,
            presets: Vec::new(),
            diagram: canvas("bifurcation")?,
            lle: canvas("lle")?,
            zoom_box: super::dom::html("zoom-box")?,
            events: by_id("sweep-events")?,
            marks: by_id("sweep-marks")?,
            detail: by_id("sweep-event-detail")?,
            cursor_text: by_id("bifurcation-cursor")?,
            description: by_id("bifurcation-desc")?,
            kv_figure: by_id("sweep-kv-figure")?,
            kv: canvas("sweep-kv")?,
            kv_x: select("sweep-kv-x")?,
            grade: input("iso-grade")?,
            grade_message: by_id("iso-grade-msg")?,
            geom: None,
            drag: None,
            shown: None,
        };
        super::dom::fill_options("sweep-param", &param_options());
        view.presets = build_presets(&by_id("presets")?);
        build_exports();
        let run = by_id("sweep-run")?;
        listen(&run, "click", |_| with_app(|app| app.run_from_form()));
        listen(&view.status.cancel, "click", |_| {
            with_app(|app| app.sweep(Msg::Cancel))
        });
        listen(&view.status.back[0], "click", |_| {
            with_app(|app| app.sweep(Msg::Back { reset: false }))
        });
        listen(&view.status.back[1], "click", |_| {
            with_app(|app| app.sweep(Msg::Back { reset: true }))
        });
        let (param, from, to) = (
            view.param.clone(),
            view.range[0].clone(),
            view.range[1].clone(),
        );
        listen(&view.param, "change", move |_| {
            if let Some(p) = SweepParam::parse_control(&param.value()) {
                let (a, b) = default_range(p);
                from.set_value(&fmt_value(a));
                to.set_value(&fmt_value(b));
            }
        });
        view.grade.set_value(&DEFAULT_GRADE.to_string());
        listen(&view.kv_x, "change", |_| with_app(|app| app.on_kv_axis()));
        listen(&view.grade, "input", |_| with_app(|app| app.on_iso_grade()));
        // The diagram reads its pixels back at every redraw: keep the canvas in CPU memory.
        let opts = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&opts, &"willReadFrequently".into(), &true.into());
        let _ = view.diagram.get_context_with_context_options("2d", &opts);
        let c = &view.diagram;
        listen_drag(c, App::sweep_press, App::sweep_drag, App::sweep_release);
        // Keyboard: the key → message mapping is ui::sweep_keys; here keys are only forwarded.
        listen(c, "keydown", |e| {
            if let Some(k) = e.dyn_ref::<web_sys::KeyboardEvent>() {
                let key = k.key();
                if crate::ui::sweep_keys::handles(&key) && !k.ctrl_key() && !k.meta_key() {
                    k.prevent_default();
                    let shift = k.shift_key();
                    with_app(move |app| app.sweep_key(&key, shift));
                }
            }
        });
        listen(c, "blur", |_| with_app(|app| app.sweep_blur()));
        listen(c, "mouseleave", |_| with_app(|app| app.sweep_leave()));
        // Benchmark hook: draw a synthetic 500 000-point diagram and time the redraw.
        listen(&super::dom::document(), "hcrg-bench-redraw", |_| {
            with_app(|app| app.bench_redraw())
        });
        Some(view)
    }

    /// The form's texts.
    pub fn form(&self) -> Form {
        Form {
            param: self.param.value(),
            from: self.range[0].value(),
            to: self.range[1].value(),
            points: self.range[2].value(),
            dir: self.dir.value(),
            reset: self.reset.checked(),
        }
    }

    /// Show `spec` in the form.
    pub fn fill_form(&self, spec: &SweepSpec) {
        let f = Form::of(spec);
        self.param.set_value(&f.param);
        self.range[0].set_value(&f.from);
        self.range[1].set_value(&f.to);
        self.range[2].set_value(&f.points);
        self.dir.set_value(&f.dir);
        self.reset.set_checked(f.reset);
    }

    /// Write what changed of the panel's status: status line, progress, buttons, messages.
    pub fn render(&mut self, now: Status) {
        let old = self.shown.take();
        self.status
            .render(old.as_ref().map(|o| &o.panel), &now.panel);
        let changed = |f: &dyn Fn(&Status) -> bool| old.as_ref().is_none_or(|o| !f(o));
        if let Some(pct) = now
            .percent
            .filter(|_| changed(&|o| o.percent == now.percent))
        {
            put_attr(&self.progress, "value", &format!("{:.1}", pct));
        }
        if let Some(n) = now
            .columns
            .filter(|_| changed(&|o| o.columns == now.columns))
        {
            put_attr(&self.status.status, "data-columns", &n.to_string());
        }
        let depth = now.panel.zoom_depth;
        if changed(&|o| o.panel.zoom_depth == depth) {
            put_attr(&self.status.back[0], "data-depth", &depth.to_string());
        }
        if let Some(v) = now
            .selected
            .filter(|_| changed(&|o| o.selected == now.selected))
        {
            put_attr(&self.diagram, "data-selected", &v.to_string());
        }
        self.shown = Some(now);
    }

    /// A sweep started: its timings are not known yet.
    pub fn clear_timings(&self) {
        put_attr(&self.status.status, "data-first-ms", "");
        put_attr(&self.status.status, "data-elapsed-ms", "");
    }

    /// The time from Run to the first columns drawn.
    pub fn show_first_ms(&self, ms: f64) {
        put_attr(&self.status.status, "data-first-ms", &format!("{ms:.0}"));
    }

    /// The figure's caption and which preset button is pressed.
    pub fn show_caption(&self, preset: Option<&str>) {
        let text = preset
            .and_then(crate::presets::preset)
            .map(|p| p.caption)
            .unwrap_or_default();
        put_text(&self.caption, &text);
        for (id, e) in &self.presets {
            let on = preset == Some(id.as_str());
            let _ = e.set_attribute("aria-pressed", if on { "true" } else { "false" });
        }
    }

    /// Scroll the panel into view (a sweep preset chosen above it).
    pub fn scroll_into_view(&self) {
        self.section.scroll_into_view();
    }

    /// Show the K_v chart's x axis in its switch.
    pub fn show_kv_axis(&self, axis: KvAxis) {
        self.kv_x.set_value(axis.key());
    }

    /// Show an ISO grade in its input.
    pub fn show_grade(&self, grade: u8) {
        self.grade.set_value(&grade.to_string());
    }

    /// The K_v switch's choice.
    pub fn kv_axis(&self) -> KvAxis {
        KvAxis::from_key(&self.kv_x.value()).unwrap_or_default()
    }

    /// The grade input's text.
    pub fn grade_text(&self) -> String {
        self.grade.value()
    }

    /// The grade's message beside its input (None: the grade is valid).
    pub fn show_grade_message(&self, error: Option<&str>) {
        match error {
            None => {
                put_text(&self.grade_message, "");
                let _ = self.grade.remove_attribute("aria-invalid");
            }
            Some(e) => {
                put_text(&self.grade_message, e);
                put_attr(&self.grade, "aria-invalid", "true");
            }
        }
    }

    /// The mouse went down on the diagram at CSS px `p`.
    pub fn press(&mut self, p: (f64, f64)) {
        self.drag = Some(p);
    }

    /// The mouse moved over the diagram: the zoom box follows a drag.
    pub fn drag_to(&self, p: (f64, f64)) {
        let Some(start) = self.drag else { return };
        if (p.0 - start.0).abs() < 5.0 {
            put_attr(&self.zoom_box, "class", "zoom-box hidden");
            return;
        }
        let st = self.zoom_box.style();
        let _ = st.set_property("left", &format!("{}px", start.0.min(p.0)));
        let _ = st.set_property("top", &format!("{}px", start.1.min(p.1)));
        let _ = st.set_property("width", &format!("{}px", (p.0 - start.0).abs()));
        let _ = st.set_property("height", &format!("{}px", (p.1 - start.1).abs()));
        self.zoom_box.set_class_name("zoom-box");
    }

    /// The mouse went up on the diagram: a click picks a column, a drag zooms to its box.
    pub fn release(&mut self, p: (f64, f64)) -> Option<Msg> {
        let start = self.drag.take()?;
        put_attr(&self.zoom_box, "class", "zoom-box hidden");
        let g = self.geom?;
        let (a, b) = (self.to_canvas(start), self.to_canvas(p));
        if (p.0 - start.0).abs() < 5.0 {
            if g.contains(b.0, b.1) {
                let (value, _) = g.from_px(b.0, b.1);
                return Some(Msg::Pick { value });
            }
            return None;
        }
        let (va, ua) = g.from_px(a.0.clamp(g.left as f64, (g.left + g.width) as f64), a.1);
        let (vb, ub) = g.from_px(b.0.clamp(g.left as f64, (g.left + g.width) as f64), b.1);
        let y = if (p.1 - start.1).abs() >= 5.0 {
            Some((ua.min(ub), ua.max(ub)))
        } else {
            None
        };
        Some(Msg::Zoom {
            lo: va.min(vb),
            hi: va.max(vb),
            y,
        })
    }

    /// The mouse left the diagram: a drag ends without zooming.
    pub fn leave(&mut self) {
        self.drag = None;
        put_attr(&self.zoom_box, "class", "zoom-box hidden");
    }

    /// CSS px on the canvas → canvas px.
    fn to_canvas(&self, p: (f64, f64)) -> (f64, f64) {
        let s = self.geom.map(|g| g.scale).unwrap_or(1.0);
        (p.0 * s, p.1 * s)
    }

    /// Draw the diagram and the LLE chart of `panel` from the columns received so far, with
    /// the keyboard cursor at `cursor`; the number of columns drawn.
    pub fn draw(
        &mut self,
        panel: &SweepPanel,
        axes: &SweepAxes,
        units: Units,
        cursor: Option<f64>,
    ) -> usize {
        let mut drawn = 0;
        for chart in [Chart::Bifurcation, Chart::Lle] {
            let c = if chart == Chart::Bifurcation {
                self.diagram.clone()
            } else {
                self.lle.clone()
            };
            match draw_chart_on(chart, &c, panel, axes, units) {
                Ok((Some((g, boxes)), n)) => {
                    if let Some(run) = panel.run() {
                        self.render_events(
                            &run.events(),
                            &boxes,
                            run.coexistence(),
                            run.spec.param,
                            run.events_complete(),
                            g.scale,
                        );
                    }
                    g.write_attrs(&c);
                    let _ = c.set_attribute("data-drawn-columns", &n.to_string());
                    self.geom = Some(g);
                    self.draw_cursor(&g, cursor);
                    self.describe(panel);
                    drawn = n;
                }
                Ok((None, n)) => drawn = n,
                Err(e) => show_banner(&e, true),
            }
        }
        drawn
    }

    /// The events under the diagram (`#sweep-events`, one entry per event with `data-kind`
    /// its kind's name, `data-direction`, `data-value`), the coexistence ranges as
    /// `data-coexistence` on the diagram's container and the list, and one tap target per
    /// label over the canvas (`#sweep-marks`: its title the value and multipliers; a tap
    /// shows it in `#sweep-event-detail`).
    fn render_events(
        &self,
        events: &[Event],
        boxes: &[LabelBox],
        coexistence: Option<&[[f64; 2]]>,
        param: SweepParam,
        complete: bool,
        scale: f64,
    ) {
        let attr = coexistence.map(coexistence_attr).unwrap_or_default();
        if let Some(wrap) = self.diagram.parent_element() {
            let _ = wrap.set_attribute("data-coexistence", &attr);
        }
        let list = &self.events;
        let _ = list.set_attribute("data-coexistence", &attr);
        let _ = list.set_attribute("data-state", if complete { "done" } else { "pending" });
        let _ = list.set_attribute("data-count", &events.len().to_string());
        list.set_inner_html("");
        for e in events {
            let li = el("li", "event", Some(&event_text(e, param)));
            let _ = li.set_attribute("data-kind", e.kind.name());
            let _ = li.set_attribute("data-direction", e.direction.name());
            let _ = li.set_attribute("data-value", &e.value.to_string());
            let _ = list.append_child(&li);
        }
        if let Some(ranges) = coexistence.filter(|r| !r.is_empty()) {
            for [lo, hi] in ranges {
                let li = el(
                    "li",
                    "coexist",
                    Some(&format!(
                        "up and down branches differ (coexistence) on [{lo:.4}, {hi:.4}]"
                    )),
                );
                let _ = list.append_child(&li);
            }
        }
        self.marks.set_inner_html("");
        for b in boxes {
            let Some(e) = b.events.first().map(|&i| &events[i]) else {
                continue;
            };
            let t = el("button", "event-mark", None);
            let _ = t.set_attribute("type", "button");
            let _ = t.set_attribute("data-kind", e.kind.name());
            let _ = t.set_attribute("data-count", &b.events.len().to_string());
            let text = b
                .events
                .iter()
                .map(|&i| event_text(&events[i], param))
                .collect::<Vec<_>>()
                .join("; ");
            let _ = t.set_attribute("title", &text);
            let _ = t.set_attribute("aria-label", &text);
            let _ = t.set_attribute(
                "style",
                &format!(
                    "left:{:.1}px;top:{:.1}px;width:{:.1}px;height:{:.1}px",
                    b.x / scale,
                    b.y / scale,
                    b.w / scale,
                    b.h / scale
                ),
            );
            let detail = self.detail.clone();
            listen(&t, "click", move |_| put_text(&detail, &text));
            let _ = self.marks.append_child(&t);
        }
    }

    /// The keyboard cursor at `cursor`: a dashed vertical line over the plot at its column.
    fn draw_cursor(&self, g: &Geom, cursor: Option<f64>) {
        let Some(v) = cursor else { return };
        if !(g.x.0..=g.x.1).contains(&v) {
            return;
        }
        let Some(ctx) = self
            .diagram
            .get_context("2d")
            .ok()
            .flatten()
            .and_then(|c| c.dyn_into::<web_sys::CanvasRenderingContext2d>().ok())
        else {
            return;
        };
        let x = g.left as f64 + (v - g.x.0) / (g.x.1 - g.x.0) * g.width as f64;
        let s = g.scale;
        ctx.save();
        ctx.set_stroke_style_str("#000");
        ctx.set_line_width(3.0 * s);
        let dash = js_sys::Array::of2(&(6.0 * s).into(), &(4.0 * s).into());
        let _ = ctx.set_line_dash(&dash);
        ctx.begin_path();
        ctx.move_to(x, g.top as f64);
        ctx.line_to(x, (g.top + g.height) as f64);
        ctx.stroke();
        // A white halo, so the cursor reads on dark bands and dense points too.
        ctx.set_stroke_style_str("#fff");
        ctx.set_line_width(1.0 * s);
        ctx.set_line_dash_offset(5.0 * s);
        ctx.stroke();
        ctx.restore();
    }

    /// The diagram's accessible summary (`#bifurcation-desc`, [`crate::ui::summary::sweep`]).
    fn describe(&self, panel: &SweepPanel) {
        let (Some(run), Some(view)) = (panel.run(), chart_view(panel)) else {
            return;
        };
        let cols: Vec<(f64, crate::analysis::Motion)> =
            run.columns().map(|c| (c.value, c.motion)).collect();
        put_text(
            &self.description,
            &crate::ui::summary::sweep(
                crate::ui::controls::plain(run.spec.param.symbol()).as_str(),
                view.x.0,
                view.x.1,
                &cols,
                run.events().len(),
            ),
        );
    }

    /// The cursor's column in words (`#bifurcation-cursor`, a polite live region) and as
    /// `data-cursor` on the canvas.
    pub fn announce_cursor(&self, panel: &SweepPanel, cursor: Option<f64>) {
        let Some(run) = panel.run() else {
            return;
        };
        let Some(v) = cursor else {
            put_attr(&self.diagram, "data-cursor", "");
            return;
        };
        put_attr(&self.diagram, "data-cursor", &v.to_string());
        // As a pick writes it: relative to the sweep's step (1.719, not 1.718644068).
        let step = panel.x_range().map(|(_, s)| s).unwrap_or(0.0);
        let shown = crate::ui::controls::round_to_step(v, step);
        let motions: Vec<String> = run
            .columns()
            .filter(|c| c.value == v)
            .map(|c| format!("{} ({} sweep)", c.motion.label(), c.direction.name()))
            .collect();
        put_text(
            &self.cursor_text,
            &format!(
                "cursor at {} = {}: {}; Enter sets the live panel there",
                crate::ui::controls::plain(run.spec.param.symbol()),
                fmt_value(shown),
                motions.join(", ")
            ),
        );
    }

    /// The K_v chart (an Ω sweep only; hidden otherwise): the columns' K_v and the ISO
    /// 6336-1 curve of the same pair at the last valid grade, on the switch's x axis.
    pub fn draw_kv(&self, panel: &SweepPanel, inputs: impl FnOnce() -> KvInputs) {
        let Some(run) = panel.run() else {
            return;
        };
        if !kv::applies(run.spec.param) {
            let _ = self.kv_figure.set_attribute("hidden", "");
            return;
        }
        let _ = self.kv_figure.remove_attribute("hidden");
        if let Err(e) = self.draw_kv_on(&self.kv, panel, inputs) {
            show_banner(&e, true);
        }
    }

    /// Draw the K_v chart on `c` (on screen or for export); the number of model points.
    pub fn draw_kv_on(
        &self,
        c: &HtmlCanvasElement,
        panel: &SweepPanel,
        inputs: impl FnOnce() -> KvInputs,
    ) -> Result<usize, String> {
        let (Some(run), Some(view)) = (panel.run(), chart_view(panel)) else {
            return Err("no sweep to export yet".into());
        };
        if !kv::applies(run.spec.param) {
            return Err("the dynamic factor chart needs a sweep of Ω".into());
        }
        let KvInputs {
            axis,
            grade,
            applied,
        } = inputs();
        let params = applied.as_ref().map(|(p, _)| p.clone()).unwrap_or_default();
        let scales = PhysicalScales::of(&params);
        let cols: Vec<&Column> = run.columns().collect();
        let model = kv::model_series(&cols, axis, &scales);
        let iso_teeth = format!("{}/{}", params.teeth[0], params.teeth[1]);
        let iso = applied.and_then(|(params, pair)| {
            kv::iso_series(&params, &pair, view.x, kv::ISO_POINTS, grade, axis)
                .map_err(|e| e.to_string())
        });
        let iso = match iso {
            Ok(v) => v,
            Err(e) => {
                put_text(&self.grade_message, &e);
                Vec::new()
            }
        };
        let x = (axis.x(&scales, view.x.0), axis.x(&scales, view.x.1));
        kv_chart::draw(c, x, axis.title(), &model, &iso)?;
        let n = model[0].len() + model[1].len();
        for (k, v) in [
            ("data-axis", axis.key().to_string()),
            ("data-x-title", axis.title().to_string()),
            ("data-model-points", n.to_string()),
            ("data-iso-points", iso.len().to_string()),
            ("data-grade", grade.to_string()),
            // The pair of the ISO curve (the applied stiffness's) and its peak K_v.
            ("data-iso-teeth", iso_teeth.clone()),
            (
                "data-iso-kv-max",
                iso.iter().map(|p| p.1).fold(0.0, f64::max).to_string(),
            ),
        ] {
            let _ = c.set_attribute(k, &v);
        }
        Ok(n)
    }

    /// Benchmark: redraw a synthetic diagram of 5000 columns × 100 samples (500 000 points)
    /// ten times; the median goes to #sweep-status[data-bench-ms]. False when it could not
    /// be drawn (the banner says why).
    pub fn bench_redraw(&self) -> bool {
        let c = &self.diagram;
        let cols = synthetic_columns(5000, 100);
        let refs: Vec<&Column> = cols.iter().collect();
        let view = View {
            x: (0.2, 3.0),
            y: None,
            spacing: 2.8 / 4999.0,
            selected: None,
        };
        let mut times = Vec::new();
        for _ in 0..10 {
            let t0 = super::dom::now_ms();
            let axes = SweepAxes::dimensionless(SweepParam::Omega);
            if let Err(e) = bifurcation::draw(c, &refs, &axes, &view, &Marks::default()) {
                show_banner(&e, true);
                return false;
            }
            times.push(super::dom::now_ms() - t0);
        }
        times.sort_by(f64::total_cmp);
        let status = &self.status.status;
        put_attr(
            status,
            "data-bench-ms",
            &format!("{:.2}", times[times.len() / 2]),
        );
        put_attr(
            status,
            "data-bench-points",
            &refs
                .iter()
                .map(|c| c.poincare_u.len())
                .sum::<usize>()
                .to_string(),
        );
        true
    }
}

/// Draw `chart` (the diagram or the LLE) of the columns of `panel` received so far on
/// `canvas` in the axes `axes`: on screen and, at print resolution, for export.
pub fn draw_chart_on(
    chart: Chart,
    canvas: &HtmlCanvasElement,
    panel: &SweepPanel,
    axes: &SweepAxes,
    units: Units,
) -> Result<(Option<Drawn>, usize), String> {
    let (Some(run), Some(view)) = (panel.run(), chart_view(panel)) else {
        return Err("no sweep to export yet".into());
    };
    let cols: Vec<&Column> = run.columns().collect();
    let events = run.events();
    let marks = Marks {
        events: &events,
        coexistence: run.coexistence().unwrap_or(&[]),
    };
    let g = match chart {
        Chart::Bifurcation => bifurcation::draw(canvas, &cols, axes, &view, &marks).map(Some),
        _ => bifurcation::draw_lle(canvas, &cols, axes, &view).map(|_| None),
    }?;
    let y = if chart == Chart::Lle {
        &axes.lle_title
    } else {
        &axes.u_title
    };
    mark_titles(canvas, &axes.x_title, y, units);
    Ok((g, cols.len()))
}

/// The paper's figures as buttons in `list` (one group per figure number), each applying its
/// preset; the buttons by preset id.
fn build_presets(list: &Element) -> Vec<(String, Element)> {
    let mut buttons = Vec::new();
    let mut last = 0;
    let mut group: Option<Element> = None;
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
        buttons.push((p.id.clone(), b));
    }
    buttons
}

/// A PNG and a CSV button in the caption of every chart's figure (`#export-{chart}-{png|csv}`),
/// each downloading its chart.
fn build_exports() {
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
}

/// A synthetic sweep (a logistic-map-like cascade) for the renderer's benchmark and tests.
pub fn synthetic_columns(n: usize, samples: usize) -> Vec<Column> {
    (0..n)
        .map(|i| {
            let v = 0.2 + 2.8 * i as f64 / (n.max(2) - 1) as f64;
            let r = 2.8 + 1.2 * i as f64 / n as f64;
            let mut x = 0.5;
            let mut u = Vec::with_capacity(samples);
            for k in 0..samples + 100 {
                x = r * x * (1.0 - x);
                if k >= 100 {
                    u.push(8.0 * x - 2.0);
                }
            }
            Column {
                direction: if i % 2 == 0 {
                    Direction::Up
                } else {
                    Direction::Down
                },
                value: v,
                poincare_du: u.clone(),
                poincare_u: u,
                motion: if r < 3.45 {
                    crate::analysis::Motion::Periodic(1)
                } else {
                    crate::analysis::Motion::Chaotic
                },
                period: None,
                lle: r - 3.57,
                dynamic_factor: 0.0,
            }
        })
        .collect()
}
