//! The regime-map panel's view: it owns the panel's elements (the form, the colouring and
//! curves switches, Run, Cancel, Back, the presets, the progress bar, the status line, message
//! and picked note, the canvas with its zoom box, hover read-out and legend), renders what
//! [`crate::ui::map_panel::MapPanel`] decides and forwards their events to it (hover, click to
//! set the live panel, drag a box to zoom).
//!
//! Test contract: `#map-x`, `#map-y` (omega b zeta fe bearing), `#map-x-from`, `#map-x-to`,
//! `#map-nx`, `#map-y-from`, `#map-y-to`, `#map-ny`, `#map-dir` (up | down | both),
//! `#map-colour`, `#map-curves` (checkbox: the bifurcation curves over the map;
//! `#map-curves-status` says how far they are), `#map-run`, `#map-cancel`, `#map-back`, canvas
//! `#map` (`data-left/-top/-width/-height`: the image in CSS px; `data-nx`, `data-ny`,
//! `data-drawn`: pixels drawn, own or coarse; `data-curves`: curves drawn over it),
//! `#map-status[data-state = idle | running | done | cancelled | error][data-pixels (over both
//! ways of a both-ways map)][data-coarse][data-coarse-ms][data-elapsed-ms]`, `#map-hover`,
//! `#map-picked`, `#map-msg`, `#map-export-png`, `#map-export-csv`, presets
//! `[data-preset="map-omega-b" | "map-omega-fe" | "map-omega-zeta" | "map-omega-bearing"]`.

use web_sys::{Element, HtmlCanvasElement, HtmlInputElement};

use crate::analysis::map::{MapSpec, Ways};
use crate::analysis::sweep::SweepParam;
use crate::ui::controls::fmt_value;
use crate::ui::map_panel::curves::curve_legend;
use crate::ui::map_panel::{
    legend_of, presets, Colour, Form, MapPanel, MapRun, Msg, Status, FIELDS,
};
use crate::ui::sweep_panel::default_range;

use super::app::{listen, listen_drag, with_app, App};
use super::charts::map::{self as chart, Geom};
use super::charts::map_curves;
use super::dom::{
    by_id, canvas, el, element_value, put_attr, put_text, set_element_value, show_banner,
    PanelStatusView,
};

/// The panel's elements.
pub struct MapView {
    /// The form's inputs in [`FIELDS`] order.
    fields: [Element; 9],
    colour: Element,
    curves: HtmlInputElement,
    curves_status: Element,
    status: PanelStatusView,
    progress: Element,
    canvas: HtmlCanvasElement,
    legend: Element,
    zoom_box: Element,
    hover: Element,
    /// The map's image as last drawn (for hover, click and zoom).
    geom: Option<Geom>,
    /// Drag start (CSS px relative to the canvas) while the mouse is down on the map.
    drag: Option<(f64, f64)>,
    /// The status as last written (only changes are written).
    shown: Option<Status>,
}

impl MapView {
    /// Find the panel's elements, build the x and y parameter options and forward their
    /// events; `None` when the page has no such panel.
    pub fn build() -> Option<Self> {
        let mut fields = Vec::new();
        for id in FIELDS {
            fields.push(by_id(id)?);
        }
        let fields: [Element; 9] = fields.try_into().ok()?;
        let status = PanelStatusView {
            status: by_id("map-status")?,
            cancel: by_id("map-cancel")?,
            back: vec![by_id("map-back")?],
            message: by_id("map-msg")?,
            picked: by_id("map-picked")?,
            inputs: FIELDS.iter().copied().zip(fields.iter().cloned()).collect(),
        };
        let view = Self {
            fields,
            colour: by_id("map-colour")?,
            curves: super::dom::input("map-curves")?,
            curves_status: by_id("map-curves-status")?,
            status,
            progress: by_id("map-progress")?,
            canvas: canvas("map")?,
            legend: by_id("map-legend")?,
            zoom_box: by_id("map-box")?,
            hover: by_id("map-hover")?,
            geom: None,
            drag: None,
            shown: None,
        };
        let options = crate::ui::sweep::param_options();
        super::dom::fill_options("map-x", &options);
        super::dom::fill_options("map-y", &options);
        if let Some(section) = by_id("map-section") {
            for kind in ["pointerover", "focusin"] {
                listen(&section, kind, |_| with_app(|app| app.ensure_map_pool()));
            }
        }
        let run = by_id("map-run")?;
        listen(&run, "click", |_| with_app(|app| app.run_map_from_form()));
        listen(&view.status.cancel, "click", |_| {
            with_app(|app| app.map(Msg::Cancel))
        });
        listen(&view.status.back[0], "click", |_| {
            with_app(|app| app.map(Msg::Back))
        });
        for p in presets() {
            let sel = format!("[data-preset=\"{}\"]", p.id);
            if let Ok(Some(b)) = super::dom::document().query_selector(&sel) {
                let _ = b.set_attribute("title", &format!("{} map, 200 × 100 pixels", p.label));
                let spec = p.spec;
                listen(&b, "click", move |_| {
                    with_app(move |app| app.map_preset(spec))
                });
            }
        }
        // The form's axes (FIELDS 0 and 4) and their ranges (1, 2 and 5, 6).
        for (axis, from, to) in [(0, 1, 2), (4, 5, 6)] {
            let (a, f, t) = (
                view.fields[axis].clone(),
                view.fields[from].clone(),
                view.fields[to].clone(),
            );
            listen(&view.fields[axis], "change", move |_| {
                if let Some(p) = SweepParam::parse_control(&element_value(&a)) {
                    let (lo, hi) = default_range(p);
                    set_element_value(&f, &fmt_value(lo));
                    set_element_value(&t, &fmt_value(hi));
                }
            });
        }
        let colour = view.colour.clone();
        listen(&view.colour, "change", move |_| {
            if let Some(c) = Colour::parse(&element_value(&colour)) {
                with_app(move |app| app.map(Msg::Colour(c)));
            }
        });
        let curves = view.curves.clone();
        listen(&view.curves, "change", move |_| {
            let on = curves.checked();
            with_app(move |app| app.map(Msg::Curves(on)));
        });
        if let Some(b) = by_id("map-export-png") {
            listen(&b, "click", |_| {
                with_app(|app| {
                    if let Err(e) = app.export_map_png() {
                        show_banner(&e, true);
                    }
                })
            });
        }
        if let Some(b) = by_id("map-export-csv") {
            listen(&b, "click", |_| {
                with_app(|app| {
                    if let Err(e) = app.export_map_csv() {
                        show_banner(&e, true);
                    }
                })
            });
        }
        let c = &view.canvas;
        listen_drag(c, App::map_press, App::map_hover, App::map_mouse_up);
        listen(c, "mouseleave", |_| with_app(|app| app.map_leave()));
        view.render_legend(Colour::default(), None, false);
        Some(view)
    }

    /// The form's texts.
    pub fn form(&self) -> Form {
        let v = |i: usize| element_value(&self.fields[i]);
        Form {
            x: v(0),
            x_from: v(1),
            x_to: v(2),
            nx: v(3),
            y: v(4),
            y_from: v(5),
            y_to: v(6),
            ny: v(7),
            dir: v(8),
        }
    }

    /// Show `spec` run `ways` in the form.
    pub fn fill_form(&self, spec: &MapSpec, ways: Ways) {
        let f = Form::of_ways(spec, ways);
        for (e, v) in self.fields.iter().zip([
            &f.x, &f.x_from, &f.x_to, &f.nx, &f.y, &f.y_from, &f.y_to, &f.ny, &f.dir,
        ]) {
            set_element_value(e, v);
        }
    }

    /// Show a colouring in its switch.
    pub fn show_colour(&self, colour: Colour) {
        set_element_value(&self.colour, colour.name());
    }

    /// Show whether the curves are drawn in their checkbox.
    pub fn show_curves(&self, on: bool) {
        self.curves.set_checked(on);
    }

    /// A map started: its timings are not known yet.
    pub fn clear_timings(&self) {
        put_attr(&self.status.status, "data-coarse-ms", "");
        put_attr(&self.status.status, "data-elapsed-ms", "");
    }

    /// Write what changed of the panel's status (with the coarse pass's time, when known, and
    /// how far the curves are).
    pub fn render(&mut self, now: Status, coarse_ms: Option<f64>, curves_status: &str) {
        let old = self.shown.take();
        self.status
            .render(old.as_ref().map(|o| &o.panel), &now.panel);
        let changed = |f: &dyn Fn(&Status) -> bool| old.as_ref().is_none_or(|o| !f(o));
        let status = &self.status.status;
        if changed(&|o| o.pixels == now.pixels) {
            put_attr(status, "data-pixels", &now.pixels.to_string());
        }
        if changed(&|o| o.coarse_rows == now.coarse_rows) {
            put_attr(status, "data-coarse", &now.coarse_rows.to_string());
        }
        if changed(&|o| o.percent == now.percent) {
            put_attr(&self.progress, "value", &format!("{:.1}", now.percent));
        }
        if let Some(ms) = coarse_ms {
            put_attr(status, "data-coarse-ms", &format!("{ms:.0}"));
        }
        put_text(&self.curves_status, curves_status);
        self.shown = Some(now);
    }

    /// The legend of the colouring `colour` (of `run`, and of the curves when drawn).
    pub fn render_legend(&self, colour: Colour, run: Option<&MapRun>, curves: bool) {
        let box_ = &self.legend;
        box_.set_inner_html("");
        let mut entries = legend_of(colour, run);
        if curves {
            entries.extend(curve_legend());
        }
        for (label, c) in entries {
            let item = el("span", "item", None);
            let sw = el("span", "sw", None);
            let _ = sw.set_attribute(
                "style",
                &format!("background: rgb({}, {}, {})", c[0], c[1], c[2]),
            );
            let _ = item.append_child(&sw);
            let _ = item.append_child(&el("span", "label", Some(&label)));
            let _ = box_.append_child(&item);
        }
        if colour == Colour::Lle {
            let _ = box_.append_child(&el(
                "span",
                "hint",
                Some("diverging scale centred on λ = 0, ± the largest |λ| shown"),
            ));
        }
        if colour == Colour::DynamicFactor {
            let _ = box_.append_child(&el(
                "span",
                "hint",
                Some("dynamic factor K_v = max F_d / F_m, sequential from the smallest to the largest shown"),
            ));
        }
    }

    /// Draw the map of `panel`, its curves and its legend.
    pub fn draw(&mut self, panel: &MapPanel) {
        let canvas = &self.canvas;
        let colour = panel.colour();
        let overlay = panel.overlay();
        self.render_legend(colour, panel.run(), panel.curves_on());
        match chart::draw(canvas, panel.run(), colour) {
            Ok((g, drawn)) => {
                let lines = match (&overlay, panel.run()) {
                    (Some(o), Some(run)) => map_curves::draw(canvas, &g, &run.spec, o),
                    _ => Ok(0),
                };
                match lines {
                    Ok(n) => put_attr(canvas, "data-curves", &n.to_string()),
                    Err(e) => show_banner(&format!("map curves: {e}"), true),
                }
                for (k, v) in [
                    ("data-left", g.left),
                    ("data-top", g.top),
                    ("data-width", g.width),
                    ("data-height", g.height),
                ] {
                    let _ = canvas.set_attribute(k, &format!("{v}"));
                }
                let _ = canvas.set_attribute("data-nx", &g.nx.to_string());
                let _ = canvas.set_attribute("data-ny", &g.ny.to_string());
                let _ = canvas.set_attribute("data-drawn", &drawn.to_string());
                self.geom = Some(g);
            }
            Err(e) => show_banner(&format!("map: {e}"), true),
        }
    }

    /// The map's canvas (its PNG is drawn again on a print-sized one).
    pub fn canvas(&self) -> &HtmlCanvasElement {
        &self.canvas
    }

    /// The mouse went down on the map at CSS px `p`.
    pub fn press(&mut self, p: (f64, f64)) {
        self.drag = Some(p);
    }

    /// The mouse moved over the map: the zoom box follows a drag, the hover read-out
    /// describes the pixel under it.
    pub fn hover(&self, p: (f64, f64), panel: &MapPanel) {
        let Some(g) = self.geom else {
            return;
        };
        if let Some(start) = self.drag {
            let (x0, y0) = (start.0.min(p.0), start.1.min(p.1));
            let (w, h) = ((start.0 - p.0).abs(), (start.1 - p.1).abs());
            put_attr(&self.zoom_box, "class", "zoom-box");
            put_attr(
                &self.zoom_box,
                "style",
                &format!("left:{x0}px;top:{y0}px;width:{w}px;height:{h}px"),
            );
        }
        let text = g
            .pixel_at(p.0, p.1)
            .and_then(|(c, r)| panel.describe(c, r))
            .unwrap_or_default();
        put_text(&self.hover, &text);
    }

    /// The mouse went up on the map: a click picks a pixel, a drag zooms to its box.
    pub fn release(&mut self, p: (f64, f64), panel: &MapPanel) -> Option<Msg> {
        put_attr(&self.zoom_box, "class", "zoom-box hidden");
        let (Some(start), Some(g)) = (self.drag.take(), self.geom) else {
            return None;
        };
        let moved = (start.0 - p.0).abs().max((start.1 - p.1).abs());
        if moved < 6.0 {
            let (col, row) = g.pixel_at(p.0, p.1)?;
            return Some(Msg::Pick { col, row });
        }
        let run = panel.run()?;
        let (xs, ys) = (run.spec.x.values(), run.spec.y.values());
        let (c0, r0) = g.pixel_clamped(start.0, start.1);
        let (c1, r1) = g.pixel_clamped(p.0, p.1);
        let x = (xs[c0.min(c1)], xs[c0.max(c1)]);
        let y = (ys[r0.min(r1)], ys[r0.max(r1)]);
        Some(Msg::Zoom { x, y })
    }

    /// The mouse left the map: a drag ends without zooming, the hover read-out empties.
    pub fn leave(&mut self) {
        self.drag = None;
        put_attr(&self.zoom_box, "class", "zoom-box hidden");
        put_text(&self.hover, "");
    }
}

/// Draw the map of `panel` and its curves on `canvas` (a print-sized one for the PNG).
pub fn draw_print(canvas: &HtmlCanvasElement, panel: &MapPanel) -> Result<(), String> {
    let (g, _) = chart::draw(canvas, panel.run(), panel.colour())?;
    if let (Some(o), Some(run)) = (panel.overlay(), panel.run()) {
        map_curves::draw(canvas, &g, &run.spec, &o)?;
    }
    Ok(())
}
