//! The regime-map panel's DOM side: the form, Run / Cancel / Back, the presets, the canvas
//! (hover, click to set the live panel, drag a box to zoom), PNG / CSV export, on its own
//! pool of workers (started at the first map). The logic is
//! [`crate::ui::map_panel::MapPanel`]; events become its messages, its effects are carried
//! out here, and [`App::render_map`] writes what changed of its status.
//!
//! Test contract: #map-x, #map-y (omega b zeta fe bearing), #map-x-from, #map-x-to, #map-nx,
//! #map-y-from, #map-y-to, #map-ny, #map-dir (up | down | both), #map-colour, #map-curves
//! (checkbox: the bifurcation curves over the map; #map-curves-status says how far they are),
//! #map-run, #map-cancel, #map-back, canvas #map (data-left/-top/-width/-height: the image in
//! CSS px; data-nx, data-ny, data-drawn: pixels drawn, own or coarse; data-curves: curves
//! drawn over it), #map-status[data-state = idle | running | done | cancelled |
//! error][data-pixels (over both ways of a both-ways map)][data-coarse][data-coarse-ms]
//! [data-elapsed-ms],
//! #map-hover, #map-picked, #map-msg, #map-export-png, #map-export-csv, presets
//! [data-preset="map-omega-b" | "map-omega-fe" | "map-omega-zeta" | "map-omega-bearing"].

use std::rc::Rc;

use wasm_bindgen::JsCast;
use web_sys::MouseEvent;

use crate::analysis::engineering::IsoOptions;
use crate::analysis::map::{MapSpec, Ways};
use crate::analysis::sweep::SweepParam;
use crate::gear::GearPairGeometry;
use crate::model::GearPairParams;
use crate::protocol::Response;
use crate::ui::controls::fmt_value;
use crate::ui::map_link::{self, MapLink};
use crate::ui::map_panel::curves::curve_legend;
use crate::ui::map_panel::{
    legend_of, presets, Colour, Effect, Form, MapPanel, MapRun, Msg, Phase, Status, FIELDS,
};
use crate::ui::sweep_panel::default_range;

use super::super::charts::map::{self as chart, Geom};
use super::super::charts::map_curves;
use super::super::dom::{self, by_id, el, set_attr, set_text, set_value, show_banner, value_of};
use super::super::export::{download_png, download_text, print_canvas};
use super::super::pool::{self, pool_size, Pool, PoolEvent};
use super::super::worker_client::{WorkerEvent, WORKER_URL};
use super::pool_panel::{self, StatusIds};
use super::{listen, on_click, with_app, App};

/// Where the map's [`Status`] is written.
const STATUS_IDS: StatusIds = StatusIds {
    status: "map-status",
    cancel: "map-cancel",
    back: &["map-back"],
    message: "map-msg",
    picked: "map-picked",
    inputs: &FIELDS,
    input_prefix: "",
};

/// The map panel: its state machine and what only the page has.
#[derive(Default)]
pub struct MapUi {
    pool: Option<Pool>,
    panel: MapPanel,
    /// The gear pair the current map is solved with and its geometry (for its CSV's settings
    /// and ISO K_v).
    params: Option<(GearPairParams, GearPairGeometry)>,
    geom: Option<Geom>,
    drag: Option<(f64, f64)>,
    shown: Option<Status>,
}

impl MapUi {
    /// The map's part of the URL hash (empty without a map).
    pub fn hash(&self) -> String {
        self.panel
            .run()
            .map(|r| {
                map_link::to_hash(&MapLink {
                    spec: r.spec,
                    ways: r.ways,
                    curves: self.panel.curves_on(),
                    window: r.window,
                    colour: self.panel.colour(),
                })
            })
            .unwrap_or_default()
    }
}

fn read_form() -> Form {
    Form {
        x: value_of("map-x"),
        x_from: value_of("map-x-from"),
        x_to: value_of("map-x-to"),
        nx: value_of("map-nx"),
        y: value_of("map-y"),
        y_from: value_of("map-y-from"),
        y_to: value_of("map-y-to"),
        ny: value_of("map-ny"),
        dir: value_of("map-dir"),
    }
}

fn fill_form(spec: &MapSpec, ways: Ways) {
    let f = Form::of_ways(spec, ways);
    for (id, v) in FIELDS.iter().zip([
        &f.x, &f.x_from, &f.x_to, &f.nx, &f.y, &f.y_from, &f.y_to, &f.ny, &f.dir,
    ]) {
        set_value(id, v);
    }
}

fn set_checked(id: &str, on: bool) {
    if let Some(i) = dom::input(id) {
        i.set_checked(on);
    }
}

fn offset(e: &web_sys::Event) -> Option<(f64, f64)> {
    e.dyn_ref::<MouseEvent>()
        .map(|m| (m.offset_x() as f64, m.offset_y() as f64))
}

fn render_legend(colour: Colour, run: Option<&MapRun>, curves: bool) {
    let Some(box_) = by_id("map-legend") else {
        return;
    };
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

/// Build the x and y parameter options and wire the panel's events (once, at start).
pub fn build() {
    let options = crate::ui::sweep::param_options();
    dom::fill_options("map-x", &options);
    dom::fill_options("map-y", &options);
    if let Some(section) = by_id("map-section") {
        for kind in ["pointerover", "focusin"] {
            listen(&section, kind, |_| with_app(|app| app.ensure_map_pool()));
        }
    }
    on_click("map-run", |_| with_app(|app| app.run_map_from_form()));
    on_click("map-cancel", |_| with_app(|app| app.map(Msg::Cancel)));
    on_click("map-back", |_| with_app(|app| app.map(Msg::Back)));
    for p in presets() {
        let sel = format!("[data-preset=\"{}\"]", p.id);
        if let Ok(Some(b)) = dom::document().query_selector(&sel) {
            let _ = b.set_attribute("title", &format!("{} map, 200 × 100 pixels", p.label));
            let spec = p.spec;
            listen(&b, "click", move |_| {
                with_app(move |app| {
                    fill_form(&spec, Ways::Up);
                    app.run_map(spec, Ways::Up);
                })
            });
        }
    }
    for (axis, from, to) in [
        ("map-x", "map-x-from", "map-x-to"),
        ("map-y", "map-y-from", "map-y-to"),
    ] {
        if let Some(s) = by_id(axis) {
            listen(&s, "change", move |_| {
                if let Some(p) = SweepParam::parse_control(&value_of(axis)) {
                    let (a, b) = default_range(p);
                    set_value(from, &fmt_value(a));
                    set_value(to, &fmt_value(b));
                }
            });
        }
    }
    if let Some(s) = by_id("map-colour") {
        listen(&s, "change", |_| {
            if let Some(c) = Colour::parse(&value_of("map-colour")) {
                with_app(move |app| app.map(Msg::Colour(c)));
            }
        });
    }
    if let Some(c) = by_id("map-curves") {
        listen(&c, "change", |_| {
            let on = dom::input("map-curves").is_some_and(|i| i.checked());
            with_app(move |app| app.map(Msg::Curves(on)));
        });
    }
    on_click("map-export-png", |_| {
        with_app(|app| {
            if let Err(e) = app.export_map_png() {
                show_banner(&e, true);
            }
        })
    });
    on_click("map-export-csv", |_| {
        with_app(|app| {
            if let Err(e) = app.export_map_csv() {
                show_banner(&e, true);
            }
        })
    });
    if let Some(c) = by_id("map") {
        listen(&c, "mousedown", |e| {
            if let Some(p) = offset(&e) {
                e.prevent_default();
                with_app(move |app| app.mp.drag = Some(p));
            }
        });
        listen(&c, "mousemove", |e| {
            if let Some(p) = offset(&e) {
                with_app(move |app| app.map_hover(p));
            }
        });
        listen(&c, "mouseup", |e| {
            if let Some(p) = offset(&e) {
                with_app(move |app| app.map_mouse_up(p));
            }
        });
        listen(&c, "mouseleave", |_| {
            with_app(|app| {
                app.mp.drag = None;
                set_attr("map-box", "class", "zoom-box hidden");
                set_text("map-hover", "");
            })
        });
    }
    render_legend(Colour::default(), None, false);
}

impl App {
    /// The link's map (after the live panel was set from the same link).
    pub(super) fn start_map_from_link(&mut self, hash: &str) {
        let (link, notices) = map_link::parse(hash, &self.state().controls);
        if !notices.is_empty() {
            show_banner(&crate::ui::url_state::notice(&notices), false);
        }
        if let Some(l) = link {
            self.mp.panel.set_colour(l.colour);
            self.mp.panel.set_curves(l.curves);
            set_value("map-colour", l.colour.name());
            set_checked("map-curves", l.curves);
            render_legend(l.colour, None, l.curves);
            fill_form(&l.spec, l.ways);
            self.map_start(l.spec, l.ways, l.window);
        } else {
            self.draw_map();
        }
    }

    /// A hash edited by hand or reached by history (`hashchange`): a map in it that is not
    /// the map shown (its axes, window or fixed controls differ) is started as a fresh load
    /// starts it ([`Self::start_map_from_link`]); only a different colouring redraws.
    pub(super) fn map_from_hashchange(&mut self, hash: &str) {
        let (Some(link), _) = map_link::parse(hash, &self.state().controls) else {
            return;
        };
        let same = self.mp.panel.run().is_some_and(|r| {
            (r.spec, r.ways, r.window, r.base)
                == (link.spec, link.ways, link.window, self.state().controls)
        }) && self.mp.panel.phase() != Phase::Cancelled;
        if !same {
            self.start_map_from_link(hash);
            return;
        }
        if link.colour != self.mp.panel.colour() {
            set_value("map-colour", link.colour.name());
            self.map(Msg::Colour(link.colour));
        }
        if link.curves != self.mp.panel.curves_on() {
            set_checked("map-curves", link.curves);
            self.map(Msg::Curves(link.curves));
        }
    }

    fn run_map_from_form(&mut self) {
        let form = read_form();
        match form
            .spec(&self.state().controls)
            .and_then(|s| Ok((s, form.ways()?)))
        {
            Ok((spec, ways)) => self.run_map(spec, ways),
            Err((field, message)) => self.map(Msg::FormError { field, message }),
        }
    }

    /// Run `spec` over the live sliders' values with the current map window (the link's, or
    /// the default).
    fn run_map(&mut self, spec: MapSpec, ways: Ways) {
        let window = self
            .mp
            .panel
            .run()
            .map(|r| r.window)
            .unwrap_or_else(|| map_link::window(300, 100));
        self.map_start(spec, ways, window);
    }

    /// Start the map's workers if they are not running: at the first map, or earlier when
    /// the pointer or focus enters the panel, so their wasm has loaded by the time of Run.
    pub(super) fn ensure_map_pool(&mut self) {
        if self.mp.pool.is_none() {
            let sink = |i: usize| -> Rc<dyn Fn(WorkerEvent)> {
                Rc::new(move |ev| with_app(move |a| a.on_map_pool(i, ev)))
            };
            match Pool::start(WORKER_URL, pool_size(), sink) {
                Ok(p) => self.mp.pool = Some(p),
                Err(e) => show_banner(&format!("map workers: {e}"), true),
            }
        }
    }

    fn map_start(&mut self, spec: MapSpec, ways: Ways, window: crate::analysis::Window) {
        self.ensure_map_pool();
        // The map's workers use the pair in use now (stiffness and load); its CSV records it.
        self.mp.params = Some((
            self.pair_params(),
            crate::ui::stiffness::applied_geometry(&self.st.applied),
        ));
        let preamble = self.pool_preamble();
        if let Some(p) = self.mp.pool.as_mut() {
            p.set_preamble(preamble);
        }
        set_attr("map-status", "data-coarse-ms", "");
        set_attr("map-status", "data-elapsed-ms", "");
        self.map(Msg::Run {
            spec,
            ways,
            base: self.state().controls,
            window,
        });
    }

    /// Give the panel a message, carry out its effects and show its new status.
    pub(super) fn map(&mut self, msg: Msg) {
        let effects = self.mp.panel.update(msg, dom::now_ms());
        for effect in effects {
            match effect {
                Effect::StopWorkers => pool::stop_workers(self.mp.pool.as_mut(), "map workers"),
                Effect::Deal => self.map_deal(),
                Effect::FillForm(spec) => fill_form(&spec, self.mp.panel.ways()),
                Effect::SetLive(controls) => {
                    self.set_live(controls, true);
                    self.write_hash();
                }
                Effect::WriteHash => self.write_hash(),
                Effect::Redraw => self.draw_map(),
            }
        }
        self.render_map();
    }

    fn map_deal(&mut self) {
        pool::deal(self.mp.pool.as_mut(), |idle| self.mp.panel.deal(idle));
    }

    fn on_map_pool(&mut self, i: usize, event: WorkerEvent) {
        match pool::take(self.mp.pool.as_mut(), i, event, "map workers") {
            PoolEvent::Ready => self.map_deal(),
            PoolEvent::Answer { response, held } => match response {
                Response::MapRows { id, rows } => {
                    let rows = rows
                        .into_iter()
                        .map(|(r, px)| (r, px.iter().map(|p| p.pixel()).collect()))
                        .collect();
                    self.map(Msg::Rows { id, held, rows });
                }
                Response::MapCurves { id, curves } => self.map(Msg::CurvesAnswer { id, curves }),
                // id 0 answers the stiffness preamble (its errors are the stiffness panel's).
                Response::Error { id, field, message } if id != 0 => {
                    self.map(Msg::Failed {
                        id,
                        held: held.is_some(),
                        field,
                        message,
                    });
                }
                _ => {}
            },
            PoolEvent::Crashed { requeue, message } => self.map(Msg::Crashed { requeue, message }),
        }
    }

    /// Write what changed of the panel's status.
    fn render_map(&mut self) {
        let now = self.mp.panel.status(dom::now_ms());
        let old = self.mp.shown.take();
        pool_panel::render(&STATUS_IDS, old.as_ref().map(|o| &o.panel), &now.panel);
        let changed = |f: &dyn Fn(&Status) -> bool| old.as_ref().is_none_or(|o| !f(o));
        if changed(&|o| o.pixels == now.pixels) {
            set_attr("map-status", "data-pixels", &now.pixels.to_string());
        }
        if changed(&|o| o.coarse_rows == now.coarse_rows) {
            set_attr("map-status", "data-coarse", &now.coarse_rows.to_string());
        }
        if changed(&|o| o.percent == now.percent) {
            set_attr("map-progress", "value", &format!("{:.1}", now.percent));
        }
        let (_, coarse_ms, _) = self.mp.panel.timings();
        if let Some(ms) = coarse_ms {
            set_attr("map-status", "data-coarse-ms", &format!("{ms:.0}"));
        }
        set_text("map-curves-status", &self.mp.panel.curves_status());
        self.mp.shown = Some(now);
    }

    fn draw_map(&mut self) {
        let Some(canvas) = dom::canvas("map") else {
            return;
        };
        let colour = self.mp.panel.colour();
        let overlay = self.mp.panel.overlay();
        render_legend(colour, self.mp.panel.run(), self.mp.panel.curves_on());
        match chart::draw(&canvas, self.mp.panel.run(), colour) {
            Ok((g, drawn)) => {
                let lines = match (&overlay, self.mp.panel.run()) {
                    (Some(o), Some(run)) => map_curves::draw(&canvas, &g, &run.spec, o),
                    _ => Ok(0),
                };
                match lines {
                    Ok(n) => set_attr("map", "data-curves", &n.to_string()),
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
                self.mp.geom = Some(g);
            }
            Err(e) => show_banner(&format!("map: {e}"), true),
        }
    }

    fn map_hover(&mut self, p: (f64, f64)) {
        let Some(g) = self.mp.geom else {
            return;
        };
        if let Some(start) = self.mp.drag {
            let (x0, y0) = (start.0.min(p.0), start.1.min(p.1));
            let (w, h) = ((start.0 - p.0).abs(), (start.1 - p.1).abs());
            set_attr("map-box", "class", "zoom-box");
            set_attr(
                "map-box",
                "style",
                &format!("left:{x0}px;top:{y0}px;width:{w}px;height:{h}px"),
            );
        }
        let text = g
            .pixel_at(p.0, p.1)
            .and_then(|(c, r)| self.mp.panel.describe(c, r))
            .unwrap_or_default();
        set_text("map-hover", &text);
    }

    fn map_mouse_up(&mut self, p: (f64, f64)) {
        set_attr("map-box", "class", "zoom-box hidden");
        let (Some(start), Some(g)) = (self.mp.drag.take(), self.mp.geom) else {
            return;
        };
        let moved = (start.0 - p.0).abs().max((start.1 - p.1).abs());
        if moved < 6.0 {
            if let Some((col, row)) = g.pixel_at(p.0, p.1) {
                self.map(Msg::Pick { col, row });
            }
            return;
        }
        let Some(run) = self.mp.panel.run() else {
            return;
        };
        let (xs, ys) = (run.spec.x.values(), run.spec.y.values());
        let (c0, r0) = g.pixel_clamped(start.0, start.1);
        let (c1, r1) = g.pixel_clamped(p.0, p.1);
        let x = (xs[c0.min(c1)], xs[c0.max(c1)]);
        let y = (ys[r0.min(r1)], ys[r0.max(r1)]);
        self.map(Msg::Zoom { x, y });
    }

    fn export_map_png(&mut self) -> Result<(), String> {
        let canvas = dom::canvas("map").ok_or("no map canvas")?;
        let print = print_canvas(&canvas)?;
        let (g, _) = chart::draw(&print, self.mp.panel.run(), self.mp.panel.colour())?;
        if let (Some(o), Some(run)) = (self.mp.panel.overlay(), self.mp.panel.run()) {
            map_curves::draw(&print, &g, &run.spec, &o)?;
        }
        download_png(&print, &format!("{}.png", self.mp.panel.file_stem()))
    }

    fn export_map_csv(&mut self) -> Result<(), String> {
        let (params, geometry) = self
            .mp
            .params
            .clone()
            .unwrap_or_else(|| (GearPairParams::paper(), GearPairGeometry::table1()));
        let iso = IsoOptions::at_grade(self.state().iso_grade);
        let text = self
            .mp
            .panel
            .csv(&params, &geometry, &iso)
            .ok_or("the map is not finished: run it to the end to export its CSV")?;
        download_text(
            &format!("{}.csv", self.mp.panel.file_stem()),
            &text,
            "text/csv",
        )
    }
}
