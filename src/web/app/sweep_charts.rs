//! The sweep panel's charts: the bifurcation diagram with its events and coexistence ranges,
//! the LLE chart and the K_v chart, drawn from the panel's columns in the page's units, the
//! keyboard cursor over the diagram, its accessible summary, and the renderer's benchmark.

use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

use crate::analysis::events::Event;
use crate::analysis::sweep::{Direction, SweepParam};
use crate::model::units::PhysicalScales;
use crate::protocol::Column;
use crate::ui::export::Chart;
use crate::ui::kv;
use crate::ui::sweep::{coexistence_attr, event_text};
use crate::ui::units::SweepAxes;

use super::super::charts::bifurcation::{self, Geom, LabelBox, Marks, View};
use super::super::charts::kv as kv_chart;
use super::super::dom::{self, by_id, el, set_attr, set_text, show_banner};
use super::{later, listen, with_app, App};

/// The diagram as drawn: its plot area and the event labels' boxes.
pub(super) type Drawn = (Geom, Vec<LabelBox>);

/// Draw a sweep chart (the diagram or the LLE) on `canvas`: on screen and for export.
pub(super) fn draw_sweep_chart(
    chart: Chart,
    canvas: &HtmlCanvasElement,
    cols: &[&Column],
    axes: &SweepAxes,
    view: &View,
    marks: &Marks,
) -> Result<Option<Drawn>, String> {
    match chart {
        Chart::Bifurcation => bifurcation::draw(canvas, cols, axes, view, marks).map(Some),
        _ => bifurcation::draw_lle(canvas, cols, axes, view).map(|_| None),
    }
}

/// The events under the diagram (`#sweep-events`, one entry per event with `data-kind` its
/// kind's name, `data-direction`, `data-value`), the coexistence ranges as
/// `data-coexistence` on the diagram's container and the list, and one tap target per label
/// over the canvas (`#sweep-marks`: its title the value and multipliers; a tap shows it in
/// `#sweep-event-detail`).
pub(super) fn render_events(
    canvas: &HtmlCanvasElement,
    events: &[Event],
    boxes: &[LabelBox],
    coexistence: Option<&[[f64; 2]]>,
    param: SweepParam,
    complete: bool,
    scale: f64,
) {
    let attr = coexistence.map(coexistence_attr).unwrap_or_default();
    if let Some(wrap) = canvas.parent_element() {
        let _ = wrap.set_attribute("data-coexistence", &attr);
    }
    if let Some(list) = by_id("sweep-events") {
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
    }
    if let Some(marks) = by_id("sweep-marks") {
        marks.set_inner_html("");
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
            listen(&t, "click", move |_| set_text("sweep-event-detail", &text));
            let _ = marks.append_child(&t);
        }
    }
}

impl App {
    pub(super) fn view(&self) -> Option<View> {
        let (x, spacing) = self.sw.panel.x_range()?;
        Some(View {
            x,
            y: self.sw.panel.view_y(),
            spacing,
            selected: self.sw.panel.selected(),
        })
    }

    /// Draw `chart` (the diagram or the LLE) of the columns received so far on `canvas`.
    pub(super) fn draw_sweep_on(
        &self,
        chart: Chart,
        canvas: &HtmlCanvasElement,
    ) -> Result<(Option<Drawn>, usize), String> {
        let (Some(run), Some(view)) = (self.sw.panel.run(), self.view()) else {
            return Err("no sweep to export yet".into());
        };
        let cols: Vec<&Column> = run.columns().collect();
        let events = run.events();
        let marks = Marks {
            events: &events,
            coexistence: run.coexistence().unwrap_or(&[]),
        };
        if chart == Chart::Kv {
            return self.draw_kv_on(canvas).map(|n| (None, n));
        }
        let axes = SweepAxes::new(
            run.spec.param,
            self.state().units,
            &PhysicalScales::of(self.op_params()),
        );
        let g = draw_sweep_chart(chart, canvas, &cols, &axes, &view, &marks)?;
        let y = if chart == Chart::Lle {
            &axes.lle_title
        } else {
            &axes.u_title
        };
        super::units_ui::mark_titles(canvas, &axes.x_title, y, self.state().units);
        Ok((g, cols.len()))
    }

    /// Draw the diagram and the LLE chart from the columns received so far.
    pub(super) fn draw_sweep(&mut self) {
        if self.sw.panel.run().is_none() {
            return;
        }
        let mut drawn = 0;
        for chart in [Chart::Bifurcation, Chart::Lle] {
            let Some(c) = dom::canvas(chart.name()) else {
                continue;
            };
            match self.draw_sweep_on(chart, &c) {
                Ok((Some((g, boxes)), n)) => {
                    if let Some(run) = self.sw.panel.run() {
                        render_events(
                            &c,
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
                    self.sw.geom = Some(g);
                    self.draw_cursor(&c, &g);
                    self.describe_sweep();
                    drawn = n;
                }
                Ok((None, n)) => drawn = n,
                Err(e) => show_banner(&e, true),
            }
        }
        self.draw_kv();
        if drawn > 0 {
            self.sw.drawn_ms = Some(dom::now_ms());
        }
        if self.sw.first_ms.is_none() && drawn > 0 {
            let ms = dom::now_ms() - self.sw.panel.started_ms();
            self.sw.first_ms = Some(ms);
            set_attr("sweep-status", "data-first-ms", &format!("{ms:.0}"));
        }
    }

    /// The K_v chart (an Ω sweep only; hidden otherwise): the columns' K_v and the ISO
    /// 6336-1 curve of the same pair at the last valid grade, on the switch's x axis.
    pub(super) fn draw_kv(&self) {
        let Some(fig) = by_id("sweep-kv-figure") else {
            return;
        };
        let Some(run) = self.sw.panel.run() else {
            return;
        };
        if !kv::applies(run.spec.param) {
            let _ = fig.set_attribute("hidden", "");
            return;
        }
        let _ = fig.remove_attribute("hidden");
        let Some(c) = dom::canvas("sweep-kv") else {
            return;
        };
        if let Err(e) = self.draw_kv_on(&c) {
            show_banner(&e, true);
        }
    }

    /// The model K_v of the last sweep's columns against pinion rpm (both directions), when
    /// the sweep is over Ω; else none.
    pub(super) fn sweep_kv_rpm(&self) -> Vec<(f64, f64)> {
        let Some(run) = self.sw.panel.run().filter(|r| kv::applies(r.spec.param)) else {
            return Vec::new();
        };
        let scales = PhysicalScales::of(self.op_params());
        let cols: Vec<&Column> = run.columns().collect();
        let [a, b] = kv::model_series(&cols, kv::KvAxis::Rpm, &scales);
        a.into_iter().chain(b).collect()
    }

    /// Draw the K_v chart on `c` (on screen or for export); the number of model points.
    pub(super) fn draw_kv_on(&self, c: &HtmlCanvasElement) -> Result<usize, String> {
        let (Some(run), Some(view)) = (self.sw.panel.run(), self.view()) else {
            return Err("no sweep to export yet".into());
        };
        if !kv::applies(run.spec.param) {
            return Err("the dynamic factor chart needs a sweep of Ω".into());
        }
        let axis = self.state().kv_axis;
        // The pair the stiffness panel applied (Table 1's for Table 2): the same geometry
        // and parameters the sweep workers solve with.
        let applied = self.applied_pair();
        let params = applied.as_ref().map(|(p, _)| p.clone()).unwrap_or_default();
        let scales = PhysicalScales::of(&params);
        let cols: Vec<&Column> = run.columns().collect();
        let model = kv::model_series(&cols, axis, &scales);
        let grade = self.state().iso_grade;
        let iso_teeth = format!("{}/{}", params.teeth[0], params.teeth[1]);
        let iso = applied.and_then(|(params, pair)| {
            kv::iso_series(&params, &pair, view.x, kv::ISO_POINTS, grade, axis)
                .map_err(|e| e.to_string())
        });
        let iso = match iso {
            Ok(v) => v,
            Err(e) => {
                set_text("iso-grade-msg", &e);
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

    /// The keyboard cursor: a dashed vertical line over the plot at its column.
    pub(super) fn draw_cursor(&self, canvas: &HtmlCanvasElement, g: &Geom) {
        let Some(v) = self.sw.cursor else { return };
        if !(g.x.0..=g.x.1).contains(&v) {
            return;
        }
        let Some(ctx) = canvas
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
    pub(super) fn describe_sweep(&self) {
        let (Some(run), Some(view)) = (self.sw.panel.run(), self.view()) else {
            return;
        };
        let cols: Vec<(f64, crate::analysis::Motion)> =
            run.columns().map(|c| (c.value, c.motion)).collect();
        set_text(
            "bifurcation-desc",
            &crate::ui::summary::sweep(
                crate::ui::controls::plain(run.spec.param.symbol()).as_str(),
                view.x.0,
                view.x.1,
                &cols,
                run.events().len(),
            ),
        );
    }

    /// Benchmark: redraw a synthetic diagram of 5000 columns × 100 samples (500 000 points)
    /// ten times; the median goes to #sweep-status[data-bench-ms].
    pub(super) fn bench_redraw(&mut self) {
        let Some(c) = dom::canvas("bifurcation") else {
            return;
        };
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
            let t0 = dom::now_ms();
            let axes = SweepAxes::dimensionless(SweepParam::Omega);
            if let Err(e) = bifurcation::draw(&c, &refs, &axes, &view, &Marks::default()) {
                show_banner(&e, true);
                return;
            }
            times.push(dom::now_ms() - t0);
        }
        times.sort_by(f64::total_cmp);
        set_attr(
            "sweep-status",
            "data-bench-ms",
            &format!("{:.2}", times[times.len() / 2]),
        );
        set_attr(
            "sweep-status",
            "data-bench-points",
            &refs
                .iter()
                .map(|c| c.poincare_u.len())
                .sum::<usize>()
                .to_string(),
        );
        later(|| with_app(|app| app.schedule_sweep_redraw()));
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
