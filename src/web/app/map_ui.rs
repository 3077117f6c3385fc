//! The regime-map panel on the page: [`MapPanel`]'s effects carried out (its rows on a pool
//! of workers of its own, started when the pointer or focus first enters the panel, stopped by
//! Cancel; the live panel set on a picked pixel; PNG / CSV export) and its view ([`MapView`])
//! kept current.

use std::rc::Rc;

use crate::analysis::engineering::IsoOptions;
use crate::analysis::map::{MapSpec, Ways};
use crate::gear::GearPairGeometry;
use crate::model::GearPairParams;
use crate::protocol::Response;
use crate::ui::map_link::{self, MapLink};
use crate::ui::map_panel::{Effect, MapPanel, Msg, Phase};

use super::super::dom::{self, show_banner};
use super::super::export::{download_png, download_text, print_canvas};
use super::super::map_view::{self, MapView};
use super::super::pool::{self, pool_size, Pool, PoolEvent};
use super::super::worker_client::{WorkerEvent, WORKER_URL};
use super::{with_app, App};

/// The map panel: its state machine, its view and what only the page has.
#[derive(Default)]
pub struct MapUi {
    pool: Option<Pool>,
    panel: MapPanel,
    view: Option<MapView>,
    /// The gear pair the current map is solved with and its geometry (for its CSV's settings
    /// and ISO K_v).
    params: Option<(GearPairParams, GearPairGeometry)>,
}

impl MapUi {
    /// The panel with its view (after the page's elements exist).
    pub fn build() -> Self {
        Self {
            view: MapView::build(),
            ..Self::default()
        }
    }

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
            if let Some(v) = self.mp.view.as_ref() {
                v.show_colour(l.colour);
                v.show_curves(l.curves);
                v.render_legend(l.colour, None, l.curves);
                v.fill_form(&l.spec, l.ways);
            }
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
            if let Some(v) = self.mp.view.as_ref() {
                v.show_colour(link.colour);
            }
            self.map(Msg::Colour(link.colour));
        }
        if link.curves != self.mp.panel.curves_on() {
            if let Some(v) = self.mp.view.as_ref() {
                v.show_curves(link.curves);
            }
            self.map(Msg::Curves(link.curves));
        }
    }

    pub(in crate::web) fn run_map_from_form(&mut self) {
        let Some(form) = self.mp.view.as_ref().map(|v| v.form()) else {
            return;
        };
        match form
            .spec(&self.state().controls)
            .and_then(|s| Ok((s, form.ways()?)))
        {
            Ok((spec, ways)) => self.run_map(spec, ways),
            Err((field, message)) => self.map(Msg::FormError { field, message }),
        }
    }

    /// A map preset: its spec into the form, run one way up.
    pub(in crate::web) fn map_preset(&mut self, spec: MapSpec) {
        if let Some(v) = self.mp.view.as_ref() {
            v.fill_form(&spec, Ways::Up);
        }
        self.run_map(spec, Ways::Up);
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
    pub(in crate::web) fn ensure_map_pool(&mut self) {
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
        if let Some(v) = self.mp.view.as_ref() {
            v.clear_timings();
        }
        self.map(Msg::Run {
            spec,
            ways,
            base: self.state().controls,
            window,
        });
    }

    /// Give the panel a message, carry out its effects and show its new status.
    pub(in crate::web) fn map(&mut self, msg: Msg) {
        let effects = self.mp.panel.update(msg, dom::now_ms());
        for effect in effects {
            match effect {
                Effect::StopWorkers => pool::stop_workers(self.mp.pool.as_mut(), "map workers"),
                Effect::Deal => self.map_deal(),
                Effect::FillForm(spec) => {
                    if let Some(v) = self.mp.view.as_ref() {
                        v.fill_form(&spec, self.mp.panel.ways());
                    }
                }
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
        let (_, coarse_ms, _) = self.mp.panel.timings();
        let curves = self.mp.panel.curves_status();
        if let Some(v) = self.mp.view.as_mut() {
            v.render(now, coarse_ms, &curves);
        }
    }

    fn draw_map(&mut self) {
        if let Some(v) = self.mp.view.as_mut() {
            v.draw(&self.mp.panel);
        }
    }

    /// The mouse went down on the map at CSS px `p`.
    pub(in crate::web) fn map_press(&mut self, p: (f64, f64)) {
        if let Some(v) = self.mp.view.as_mut() {
            v.press(p);
        }
    }

    /// The mouse moved over the map.
    pub(in crate::web) fn map_hover(&mut self, p: (f64, f64)) {
        if let Some(v) = self.mp.view.as_ref() {
            v.hover(p, &self.mp.panel);
        }
    }

    /// The mouse went up on the map: a pick or a zoom.
    pub(in crate::web) fn map_mouse_up(&mut self, p: (f64, f64)) {
        if let Some(msg) = self
            .mp
            .view
            .as_mut()
            .and_then(|v| v.release(p, &self.mp.panel))
        {
            self.map(msg);
        }
    }

    /// The mouse left the map.
    pub(in crate::web) fn map_leave(&mut self) {
        if let Some(v) = self.mp.view.as_mut() {
            v.leave();
        }
    }

    pub(in crate::web) fn export_map_png(&mut self) -> Result<(), String> {
        let canvas = self.mp.view.as_ref().ok_or("no map canvas")?.canvas();
        let print = print_canvas(canvas)?;
        map_view::draw_print(&print, &self.mp.panel)?;
        download_png(&print, &format!("{}.png", self.mp.panel.file_stem()))
    }

    pub(in crate::web) fn export_map_csv(&mut self) -> Result<(), String> {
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
