//! The orbit-continuation panel's view: it owns the panel's elements (run and cancel buttons,
//! the quantity selector, the S-curve canvas, the status, message, picked note and event
//! list), renders what [`crate::ui::branch_panel::BranchPanel`] decides and forwards their
//! events to it as messages.

use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlCanvasElement, HtmlSelectElement, MouseEvent};

use crate::ui::branch_panel::{BranchPanel, BranchQuantity, Msg, Status};
use crate::ui::units::SweepAxes;

use super::app::{listen, with_app};
use super::charts::bifurcation::Geom;
use super::charts::branch::{self, BranchPlot};
use super::dom::{by_id, canvas, el, put_attr, put_disabled, put_text};

/// Picks farther than this from every point (CSS px) pick nothing.
const PICK_RADIUS_CSS_PX: f64 = 24.0;

/// The panel's elements.
pub struct BranchView {
    run: Element,
    cancel: Element,
    quantity: HtmlSelectElement,
    canvas: HtmlCanvasElement,
    status: Element,
    message: Element,
    exports: [Element; 2],
    picked: Element,
    events: Element,
    /// The chart's plot area as last drawn (for picking).
    geom: Option<Geom>,
    /// What was last written.
    shown: Option<Status>,
    /// The events list as last written (its texts).
    listed: Vec<String>,
}

impl BranchView {
    /// Find the panel's elements, fill the quantity selector and forward their events; `None`
    /// when the page has no such panel.
    pub fn build() -> Option<Self> {
        let select = |id: &str| by_id(id).and_then(|e| e.dyn_into::<HtmlSelectElement>().ok());
        let view = Self {
            run: by_id("branch-run")?,
            cancel: by_id("branch-cancel")?,
            quantity: select("branch-quantity")?,
            canvas: canvas("branch")?,
            status: by_id("branch-status")?,
            message: by_id("branch-msg")?,
            exports: [by_id("branch-csv")?, by_id("branch-png")?],
            picked: by_id("branch-picked")?,
            events: by_id("branch-events")?,
            geom: None,
            shown: None,
            listed: Vec::new(),
        };
        view.quantity.set_inner_html("");
        for q in BranchQuantity::ALL {
            let o = el("option", "", Some(q.label()));
            let _ = o.set_attribute("value", q.key());
            let _ = view.quantity.append_child(&o);
        }
        listen(&view.run, "click", |_| with_app(|app| app.run_branch()));
        listen(&view.cancel, "click", |_| {
            with_app(|app| app.branch_msg(Msg::Cancel))
        });
        listen(&view.quantity, "change", |e| {
            let key = e
                .target()
                .and_then(|t| t.dyn_into::<HtmlSelectElement>().ok())
                .map(|s| s.value())
                .unwrap_or_default();
            if let Some(q) = BranchQuantity::from_key(&key) {
                with_app(move |app| app.branch_msg(Msg::Quantity(q)));
            }
        });
        listen(&view.exports[0], "click", |_| {
            with_app(|app| app.export_branch(false))
        });
        listen(&view.exports[1], "click", |_| {
            with_app(|app| app.export_branch(true))
        });
        listen(&view.canvas, "click", |e| {
            let Some(m) = e.dyn_ref::<MouseEvent>() else {
                return;
            };
            let (x, y) = (f64::from(m.offset_x()), f64::from(m.offset_y()));
            with_app(move |app| app.branch_click(x, y));
        });
        Some(view)
    }

    /// Write what changed of the panel's status.
    pub fn render(&mut self, now: Status) {
        let old = self.shown.take();
        let changed = |f: &dyn Fn(&Status) -> bool| old.as_ref().is_none_or(|o| !f(o));
        if changed(&|o| o.text == now.text) {
            put_text(&self.status, &now.text);
        }
        put_attr(&self.status, "data-state", now.state);
        if let Some(ms) = now.elapsed_ms {
            put_attr(&self.status, "data-elapsed-ms", &format!("{ms:.0}"));
        }
        put_attr(&self.canvas, "data-points", &now.points.to_string());
        put_attr(&self.canvas, "data-unstable", &now.unstable.to_string());
        for b in &self.exports {
            put_disabled(b, now.points == 0);
        }
        put_disabled(&self.cancel, !now.can_cancel);
        if changed(&|o| o.message == now.message) {
            put_text(&self.message, &now.message);
        }
        if changed(&|o| o.invalid == now.invalid) {
            for field in [
                crate::analysis::gear_branch::BranchField::From,
                crate::analysis::gear_branch::BranchField::To,
            ] {
                if let Some(e) = crate::ui::branch_panel::field_input(field).and_then(by_id) {
                    super::dom::mark_invalid(&e, now.invalid == Some(field));
                }
            }
        }
        if changed(&|o| o.picked == now.picked) {
            put_text(&self.picked, &now.picked);
        }
        self.shown = Some(now);
    }

    /// Show the quantity the panel draws.
    pub fn show_quantity(&self, q: BranchQuantity) {
        if self.quantity.value() != q.key() {
            self.quantity.set_value(q.key());
        }
    }

    /// The event list: one `li[data-kind][data-value]` per bifurcation.
    pub fn render_events(&mut self, panel: &BranchPanel) {
        let events = panel.events();
        let texts: Vec<String> = events.iter().map(|e| e.2.clone()).collect();
        if texts == self.listed {
            return;
        }
        self.events.set_inner_html("");
        for (kind, value, text) in &events {
            let li = el("li", "", Some(text));
            let _ = li.set_attribute("data-kind", kind.name());
            let _ = li.set_attribute("data-value", &value.to_string());
            let _ = self.events.append_child(&li);
        }
        put_attr(&self.events, "data-count", &events.len().to_string());
        self.listed = texts;
    }

    /// Draw the S-curve of `panel` on the axes `axes` (the sweep's, for the run's parameter).
    pub fn draw(&mut self, panel: &BranchPanel, axes: &SweepAxes, physical: bool) {
        let stretches = panel.stretches();
        let events = panel.event_marks();
        let q = panel.quantity();
        let y_scale = if q.physical().is_some() {
            axes.u_scale
        } else {
            1.0
        };
        let plot = BranchPlot {
            stretches: &stretches,
            events: &events,
            picked: panel.picked_mark(),
            x: (&axes.x_title, axes.x_scale),
            y: (q.title(physical), y_scale),
        };
        match branch::draw(&self.canvas, &plot) {
            Ok(g) => {
                if let Some(g) = &g {
                    g.write_attrs(&self.canvas);
                }
                self.geom = g
            }
            Err(e) => put_text(&self.message, &format!("the chart could not be drawn: {e}")),
        }
    }

    /// The S-curve's canvas (the PNG export).
    pub fn canvas(&self) -> &HtmlCanvasElement {
        &self.canvas
    }

    /// The row under a click at CSS px (x, y) of the canvas, if one is near.
    pub fn pick(&self, panel: &BranchPanel, x: f64, y: f64) -> Option<usize> {
        let g = self.geom.as_ref()?;
        let (px, py) = (x * g.scale, y * g.scale);
        if !g.contains(px, py) {
            return None;
        }
        let (vx, vy) = g.from_px(px, py);
        let per_px = (
            (g.x.1 - g.x.0) / g.width as f64,
            (g.y.1 - g.y.0) / g.height as f64,
        );
        panel.nearest(vx, vy, per_px, PICK_RADIUS_CSS_PX * g.scale)
    }
}
