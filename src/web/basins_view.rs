//! The basins panel's view: it owns the panel's elements (the plane's and the fractions'
//! forms, Run, Cancel, the two canvases, the status lines, the message, the legend, the hover
//! read-out, the picked note and the export buttons), renders what
//! [`crate::ui::basins_panel::BasinsPanel`] decides and forwards their events to it.
//!
//! Test contract: `#basins-u-from`, `#basins-u-to`, `#basins-nu`, `#basins-du-from`,
//! `#basins-du-to`, `#basins-ndu`, `#basins-run`, `#basins-cancel`, canvas `#basins`
//! (`data-left/-top/-width/-height`: the image in CSS px; `data-nu`, `data-ndu`, `data-drawn`),
//! `#basins-status[data-state = idle | running | done | cancelled][data-pixels]
//! [data-coarse-ms][data-elapsed-ms]`, `#basins-msg`,
//! `#basins-legend li[data-attractor][data-fraction]`, `#basins-hover`, `#basins-picked`,
//! `#basins-csv`, `#basins-png`; `#basins-fr-from`, `#basins-fr-to`, `#basins-fr-points`,
//! `#basins-fr-samples`, `#basins-fr-run`, canvas `#basins-fractions`,
//! `#basins-fr-status[data-state][data-rest-change]`, `#basins-fr-legend`, `#basins-fr-csv`.

use web_sys::{Element, HtmlCanvasElement};

use crate::analysis::basins::Plane;
use crate::ui::basins_panel::{
    field_input, rgb, BasinsPanel, Form, FractionsForm, LegendItem, Msg, Status, FIELDS,
};

use super::app::{listen, listen_at, with_app, App};
use super::charts::basins::{self as chart, PlanePlot};
use super::charts::map::Geom;
use super::dom::{
    by_id, canvas, el, mark_invalid, put_attr, put_disabled, put_text, set_value, value_of,
};

/// The panel's elements.
pub struct BasinsView {
    cancel: Element,
    canvas: HtmlCanvasElement,
    fractions: HtmlCanvasElement,
    status: Element,
    fr_status: Element,
    message: Element,
    legend: Element,
    fr_legend: Element,
    hover: Element,
    picked: Element,
    exports: [Element; 3],
    /// The plane's image as last drawn (for hover and click).
    geom: Option<Geom>,
    /// What was last written.
    shown: Option<Status>,
    /// The legend as last written.
    listed: Vec<LegendItem>,
}

impl BasinsView {
    /// Find the panel's elements and forward their events; `None` when the page has no such
    /// panel.
    pub fn build() -> Option<Self> {
        let view = Self {
            cancel: by_id("basins-cancel")?,
            canvas: canvas("basins")?,
            fractions: canvas("basins-fractions")?,
            status: by_id("basins-status")?,
            fr_status: by_id("basins-fr-status")?,
            message: by_id("basins-msg")?,
            legend: by_id("basins-legend")?,
            fr_legend: by_id("basins-fr-legend")?,
            hover: by_id("basins-hover")?,
            picked: by_id("basins-picked")?,
            exports: [
                by_id("basins-csv")?,
                by_id("basins-png")?,
                by_id("basins-fr-csv")?,
            ],
            geom: None,
            shown: None,
            listed: Vec::new(),
        };
        // The forms start at the panel's defaults (the page holds no copy of them).
        Self::fill_form(&crate::ui::basins_panel::DEFAULT_PLANE);
        Self::fill_fractions_form(&FractionsForm::default());
        let run = by_id("basins-run")?;
        let fr_run = by_id("basins-fr-run")?;
        listen(&run, "click", |_| with_app(|app| app.run_basins()));
        listen(&fr_run, "click", |_| {
            with_app(|app| app.run_basin_fractions())
        });
        listen(&view.cancel, "click", |_| {
            with_app(|app| app.basins_msg(Msg::Cancel))
        });
        for (i, b) in view.exports.iter().enumerate() {
            listen(b, "click", move |_| {
                with_app(move |app| app.export_basins(i))
            });
        }
        if let Some(section) = by_id("basins-section") {
            for kind in ["pointerover", "focusin"] {
                listen(&section, kind, |_| with_app(|app| app.ensure_basins_pool()));
            }
        }
        listen_at(&view.canvas, "mousemove", App::basins_hover);
        listen(&view.canvas, "mouseleave", |_| {
            with_app(|app| app.basins_hover((-1.0, -1.0)))
        });
        listen_at(&view.canvas, "click", App::basins_click);
        Some(view)
    }

    /// The plane form's text.
    pub fn read_form() -> Form {
        let v = |i: usize| value_of(FIELDS[i].1);
        Form {
            u_from: v(0),
            u_to: v(1),
            nu: v(2),
            du_from: v(3),
            du_to: v(4),
            ndu: v(5),
        }
    }

    /// The fractions form's text.
    pub fn read_fractions_form() -> FractionsForm {
        let v = |i: usize| value_of(FIELDS[i].1);
        FractionsForm {
            from: v(6),
            to: v(7),
            points: v(8),
            samples: v(9),
        }
    }

    /// Show `plane` in the plane form.
    pub fn fill_form(plane: &Plane) {
        let f = Form::of(plane);
        for (i, t) in [&f.u_from, &f.u_to, &f.nu, &f.du_from, &f.du_to, &f.ndu]
            .iter()
            .enumerate()
        {
            set_value(FIELDS[i].1, t);
        }
    }

    /// Show a fractions run in its form.
    pub fn fill_fractions_form(f: &FractionsForm) {
        for (i, t) in [&f.from, &f.to, &f.points, &f.samples].iter().enumerate() {
            set_value(FIELDS[6 + i].1, t);
        }
    }

    /// Write what changed of the panel's status.
    pub fn render(&mut self, now: Status, timings: (Option<f64>, Option<f64>)) {
        let old = self.shown.take();
        let changed = |f: &dyn Fn(&Status) -> bool| old.as_ref().is_none_or(|o| !f(o));
        if changed(&|o| o.text == now.text) {
            put_text(&self.status, &now.text);
        }
        put_attr(&self.status, "data-state", now.state);
        put_attr(&self.status, "data-pixels", &now.pixels.to_string());
        let ms = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.0}"));
        put_attr(&self.status, "data-elapsed-ms", &ms(timings.0));
        put_attr(&self.status, "data-coarse-ms", &ms(timings.1));
        put_disabled(&self.cancel, !now.can_cancel);
        put_disabled(&self.exports[0], !now.can_export);
        put_disabled(&self.exports[1], now.pixels == 0);
        put_disabled(&self.exports[2], now.fractions_state != "done");
        if changed(&|o| o.message == now.message) {
            put_text(&self.message, &now.message);
        }
        if changed(&|o| o.invalid == now.invalid) {
            for (field, _) in FIELDS {
                if let Some(e) = by_id(field_input(field)) {
                    mark_invalid(&e, now.invalid == Some(field));
                }
            }
        }
        if changed(&|o| o.picked == now.picked) {
            put_text(&self.picked, &now.picked);
        }
        if changed(&|o| o.fractions_text == now.fractions_text) {
            put_text(&self.fr_status, &now.fractions_text);
        }
        put_attr(&self.fr_status, "data-state", now.fractions_state);
        self.shown = Some(now);
    }

    /// The legend: one `li[data-attractor][data-fraction]` per numbered attractor.
    pub fn render_legend(&mut self, items: Vec<LegendItem>) {
        if items == self.listed {
            return;
        }
        self.legend.set_inner_html("");
        for item in &items {
            let li = el("li", "", None);
            let c = rgb(item.number);
            let sw = el("span", "sw", None);
            let _ = sw.set_attribute(
                "style",
                &format!("background: rgb({}, {}, {})", c[0], c[1], c[2]),
            );
            let _ = li.append_child(&sw);
            let _ = li.append_child(&el("span", "label", Some(&item.text)));
            let _ = li.set_attribute("data-attractor", &item.number.to_string());
            let _ = li.set_attribute("data-fraction", &item.fraction.to_string());
            let _ = self.legend.append_child(&li);
        }
        put_attr(&self.legend, "data-count", &items.len().to_string());
        self.listed = items;
    }

    /// Draw the plane of `panel`.
    pub fn draw(&mut self, panel: &BasinsPanel) -> Result<(), String> {
        let g = draw_plane_of(&self.canvas, panel)?;
        for (k, v) in [
            ("data-left", g.left),
            ("data-top", g.top),
            ("data-width", g.width),
            ("data-height", g.height),
        ] {
            put_attr(&self.canvas, k, &format!("{v}"));
        }
        let (own, nu, ndu) = panel.run().map_or((0, 0, 0), |r| {
            (r.image().1, r.plane.u.count, r.plane.du.count)
        });
        put_attr(&self.canvas, "data-nu", &nu.to_string());
        put_attr(&self.canvas, "data-ndu", &ndu.to_string());
        put_attr(&self.canvas, "data-drawn", &own.to_string());
        self.geom = Some(g);
        Ok(())
    }

    /// Draw the fractions chart of `panel` and its legend.
    pub fn draw_fractions(&mut self, panel: &BasinsPanel) -> Result<(), String> {
        let (lines, changes) = panel
            .fractions()
            .map_or((Vec::new(), Vec::new()), |f| (f.lines(), f.rest_changes()));
        self.fr_legend.set_inner_html("");
        for l in &lines {
            let li = el("li", "", None);
            let c = rgb(l.id);
            let sw = el("span", "sw", None);
            let _ = sw.set_attribute(
                "style",
                &format!("background: rgb({}, {}, {})", c[0], c[1], c[2]),
            );
            let _ = li.append_child(&sw);
            let text = format!("{} ({})", l.id, l.motion);
            let _ = li.append_child(&el("span", "label", Some(&text)));
            let _ = self.fr_legend.append_child(&li);
        }
        let change = changes
            .first()
            .map_or(String::new(), |(a, b, _, _)| format!("{a},{b}"));
        put_attr(&self.fr_status, "data-rest-change", &change);
        chart::draw_fractions(&self.fractions, &lines, &changes)
    }

    /// The plane's canvas (its PNG is drawn again on a print-sized one).
    pub fn canvas(&self) -> &HtmlCanvasElement {
        &self.canvas
    }

    /// The pixel (col, row) under CSS px `p` of the plane's canvas.
    pub fn pixel_at(&self, p: (f64, f64)) -> Option<(usize, usize)> {
        self.geom.as_ref()?.pixel_at(p.0, p.1)
    }

    /// Write the hover read-out.
    pub fn show_hover(&self, text: &str) {
        put_text(&self.hover, text);
    }
}

/// Draw the plane of `panel` on `canvas` (the page's, or a print-sized one for the PNG).
pub fn draw_plane_of(canvas: &HtmlCanvasElement, panel: &BasinsPanel) -> Result<Geom, String> {
    let Some(run) = panel.run() else {
        return chart::draw_plane(canvas, None);
    };
    let (image, _) = run.image();
    let attractors: Vec<(usize, f64, f64)> = run
        .catalogue()
        .iter()
        .enumerate()
        .flat_map(|(i, a)| a.section.iter().map(move |p| (i + 1, p[2], p[5])))
        .collect();
    let picked = panel
        .picked()
        .and_then(|(c, r)| run.start_of(c, r))
        .filter(|_| panel.run().is_some());
    let plot = PlanePlot {
        counts: (run.plane.u.count, run.plane.du.count),
        image: &image,
        u: (run.plane.u.from, run.plane.u.to),
        du: (run.plane.du.from, run.plane.du.to),
        attractors: &attractors,
        saddle: run.saddle().map(|s| (s.state[2], s.state[5])),
        picked,
    };
    chart::draw_plane(canvas, Some(&plot))
}
