//! The design-study panel's view: it owns the panel's elements (the input selector and the
//! range boxes, run and cancel, the status and message, the study chart, the list of
//! impossible values, the Campbell diagram and its crossings, the export buttons), renders what
//! [`crate::ui::study_panel::StudyPanel`] decides and forwards their events to it.

use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlCanvasElement, HtmlInputElement, HtmlSelectElement, MouseEvent};

use crate::analysis::campbell::Campbell;
use crate::analysis::design::{StudyField, VARIABLE_FIELDS};
use crate::ui::study_panel::{field_input, points, Form, Msg, Status, StudyPanel};

use super::app::{listen, with_app};
use super::charts::bifurcation::Geom;
use super::charts::study::{self, StudyPlot};
use super::dom::{by_id, canvas, el, mark_invalid, put_attr, put_disabled, put_text};

/// The panel's elements.
pub struct StudyView {
    field: HtmlSelectElement,
    range: [HtmlInputElement; 3],
    cancel: Element,
    canvas: HtmlCanvasElement,
    status: Element,
    message: Element,
    exports: [Element; 3],
    impossible: Element,
    campbell: HtmlCanvasElement,
    crossings: Element,
    /// The study chart's top plot as last drawn (for picking).
    geom: Option<Geom>,
    /// What was last written.
    shown: Option<Status>,
    /// The lists as last written.
    listed: (Vec<String>, Vec<String>),
}

/// The label of a variable geometry input (the geometry form's, one definition).
pub fn field_label(field: crate::gear::GeometryField) -> &'static str {
    crate::ui::stiffness::FIELDS
        .iter()
        .find(|f| f.field == field)
        .map_or(field.key(), |f| f.label)
}

impl StudyView {
    /// Find the panel's elements, fill the selector and forward their events; `None` when the
    /// page has no such panel.
    pub fn build() -> Option<Self> {
        let select = |id: &str| by_id(id).and_then(|e| e.dyn_into::<HtmlSelectElement>().ok());
        let input = |id: &str| super::dom::input(id);
        let view = Self {
            field: select("study-field")?,
            range: [
                input(field_input(StudyField::From))?,
                input(field_input(StudyField::To))?,
                input(field_input(StudyField::Points))?,
            ],
            cancel: by_id("study-cancel")?,
            canvas: canvas("study")?,
            status: by_id("study-status")?,
            message: by_id("study-msg")?,
            exports: [
                by_id("study-csv")?,
                by_id("study-png")?,
                by_id("campbell-csv")?,
            ],
            impossible: by_id("study-invalid")?,
            campbell: canvas("campbell")?,
            crossings: by_id("campbell-crossings")?,
            geom: None,
            shown: None,
            listed: Default::default(),
        };
        let chosen = view.field.value();
        view.field.set_inner_html("");
        for f in VARIABLE_FIELDS {
            let o = el("option", "", Some(field_label(f)));
            let _ = o.set_attribute("value", f.key());
            let _ = view.field.append_child(&o);
        }
        if !chosen.is_empty() {
            view.field.set_value(&chosen);
        }
        let run = by_id("study-run")?;
        listen(&run, "click", |_| with_app(|app| app.run_study()));
        listen(&view.cancel, "click", |_| {
            with_app(|app| app.study_msg(Msg::Cancel))
        });
        for (i, b) in view.exports.iter().enumerate() {
            listen(b, "click", move |_| {
                with_app(move |app| app.export_study(i))
            });
        }
        // The Campbell diagram is asked for (and the charts drawn at their size) when the
        // panel opens.
        if let Some(d) = by_id("study-panel") {
            listen(&d, "toggle", |_| {
                with_app(|app| {
                    app.ask_campbell();
                    app.draw_study();
                })
            });
        }
        listen(&view.canvas, "click", |e| {
            let Some(m) = e.dyn_ref::<MouseEvent>() else {
                return;
            };
            let (x, y) = (f64::from(m.offset_x()), f64::from(m.offset_y()));
            with_app(move |app| app.study_click(x, y));
        });
        Some(view)
    }

    /// The form's texts.
    pub fn form(&self) -> Form {
        Form {
            field: self.field.value(),
            from: self.range[0].value(),
            to: self.range[1].value(),
            points: self.range[2].value(),
        }
    }

    /// Put a link's form into the inputs.
    pub fn set_form(&self, form: &Form) {
        self.field.set_value(&form.field);
        for (i, t) in self.range.iter().zip([&form.from, &form.to, &form.points]) {
            i.set_value(t);
        }
    }

    /// Write what changed of the panel's status.
    pub fn render(&mut self, now: Status) {
        let old = self.shown.take();
        let changed = |f: &dyn Fn(&Status) -> bool| old.as_ref().is_none_or(|o| !f(o));
        if changed(&|o| o.text == now.text) {
            put_text(&self.status, &now.text);
        }
        put_attr(&self.status, "data-state", now.state);
        put_attr(&self.status, "data-values", &now.values.to_string());
        put_attr(&self.status, "data-invalid", &now.impossible.to_string());
        if let Some(ms) = now.elapsed_ms {
            put_attr(&self.status, "data-elapsed-ms", &format!("{ms:.0}"));
        }
        for b in &self.exports[..2] {
            put_disabled(b, now.values == 0);
        }
        put_disabled(&self.cancel, !now.can_cancel);
        if changed(&|o| o.message == now.message) {
            put_text(&self.message, &now.message);
        }
        if changed(&|o| o.invalid == now.invalid) {
            for (input, field) in
                self.range
                    .iter()
                    .zip([StudyField::From, StudyField::To, StudyField::Points])
            {
                mark_invalid(input, now.invalid == Some(field));
            }
        }
        self.shown = Some(now);
    }

    /// The lists: one `li[data-value]` per impossible value with its reason, one
    /// `li[data-rpm][data-order][data-mode]` per Campbell crossing.
    pub fn render_lists(&mut self, panel: &StudyPanel) {
        let impossible = panel.impossible();
        let texts: Vec<String> = impossible
            .iter()
            .map(|(v, why)| format!("{v}: {why}"))
            .collect();
        if texts != self.listed.0 {
            self.impossible.set_inner_html("");
            for ((v, _), t) in impossible.iter().zip(&texts) {
                let li = el("li", "", Some(t));
                let _ = li.set_attribute("data-value", &v.to_string());
                let _ = self.impossible.append_child(&li);
            }
            put_attr(&self.impossible, "data-count", &texts.len().to_string());
            self.listed.0 = texts;
        }
        let crossings = panel.campbell().map_or(Vec::new(), crossing_texts);
        let texts: Vec<String> = crossings.iter().map(|c| c.3.clone()).collect();
        if texts != self.listed.1 {
            self.crossings.set_inner_html("");
            for (rpm, order, mode, t) in &crossings {
                let li = el("li", "", Some(t));
                let _ = li.set_attribute("data-rpm", &rpm.to_string());
                let _ = li.set_attribute("data-order", &order.to_string());
                let _ = li.set_attribute("data-mode", &mode.to_string());
                let _ = self.crossings.append_child(&li);
            }
            put_attr(&self.crossings, "data-count", &texts.len().to_string());
            put_disabled(&self.exports[2], panel.campbell().is_none());
            self.listed.1 = texts;
        }
    }

    /// Draw the study chart and the Campbell diagram (with `kv`, the last Ω sweep's K_v
    /// against rpm).
    pub fn draw(&mut self, panel: &StudyPanel, kv: &[(f64, f64)]) {
        let shown = panel.shown();
        let pts = shown.map_or(Vec::new(), |s| points(&s.study.rows));
        let impossible: Vec<f64> = panel.impossible().iter().map(|i| i.0).collect();
        let picked = shown.and_then(|s| s.study.rows.get(panel.picked()?).map(|r| r.value));
        let title = shown.map_or("", |s| field_label(s.study.field));
        let plot = StudyPlot {
            points: &pts,
            impossible: &impossible,
            picked,
            x_title: title,
        };
        match study::draw(&self.canvas, &plot) {
            Ok(g) => {
                if let Some(g) = &g {
                    g.write_attrs(&self.canvas);
                }
                self.geom = g;
            }
            Err(e) => put_text(&self.message, &format!("the chart could not be drawn: {e}")),
        }
        if let Err(e) = study::draw_campbell(&self.campbell, panel.campbell(), kv) {
            put_text(
                &self.message,
                &format!("the Campbell diagram could not be drawn: {e}"),
            );
        }
    }

    /// The study chart's canvas (PNG export).
    pub fn canvas(&self) -> &HtmlCanvasElement {
        &self.canvas
    }

    /// The row under a click at CSS px (x, y) of the chart, if a value is near.
    pub fn pick(&self, panel: &StudyPanel, x: f64, _y: f64) -> Option<usize> {
        let g = self.geom.as_ref()?;
        let px = x * g.scale;
        if px < g.left as f64 || px > (g.left + g.width) as f64 {
            return None;
        }
        let (v, _) = g.from_px(px, g.top as f64);
        panel.nearest(v)
    }
}

/// The crossings of a Campbell diagram as the list shows them: (rpm, order, mode, text).
fn crossing_texts(c: &Campbell) -> Vec<(f64, u32, usize, String)> {
    c.crossings
        .iter()
        .map(|x| {
            (
                x.pinion_rpm,
                x.order,
                x.mode,
                format!(
                    "{:.0} rpm: {}× mesh frequency meets f{} = {:.0} Hz",
                    x.pinion_rpm,
                    x.order,
                    x.mode,
                    c.natural_frequencies_hz[x.mode - 1]
                ),
            )
        })
        .collect()
}
