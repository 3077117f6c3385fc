//! The story panel's DOM side: renders [`crate::ui::stories::StoryPanel::view`], forwards
//! buttons and keys as its messages and carries out its effects (the live panel, hold axes, a
//! preset or a sweep, the pointer on a chart or read-out, the URL).
//!
//! Test contract: the header button #stories[aria-expanded]; the panel #story-panel[hidden]
//! [data-story][data-step][data-revealed][data-target] (the pointed element's id) with #story-title,
//! #story-progress, #story-min[aria-pressed] (fold to a strip, html.story-min), #story-text, #story-predict[hidden] (#story-question, #story-reveal,
//! #story-answer), #story-back, #story-next, #story-close and the list #story-list (one button
//! per story, data-story its id); the pointed element has the attribute `data-story-target`; the callout
//! #story-callout; on the diagram the marker #story-marker[data-x] (hidden until the diagram
//! is drawn over its x).

use wasm_bindgen::JsCast;
use web_sys::{Element, Event, KeyboardEvent};

use crate::analysis::Window;
use crate::ui::stories::{already_shown, Effect, Msg, Point, StoryPanel, Target, View, STORIES};
use crate::ui::url_state::{Extras, SweepLink};

use super::super::dom::{self, by_id, el, html, set_attr, set_disabled, set_text, show_banner};
use super::{
    after_ms, checkbox, listen, listen_capture, select_chart_tab, with_app, App, CHART_TABS,
};

/// How often the pointer follows its target while a story is open [ms]: the diagram is
/// redrawn as a sweep's columns stream in and the page scrolls; a layout read this often
/// costs nothing noticeable.
const FOLLOW_MS: f64 = 400.0;

/// Attribute of the pointed element (an outline, `assets/stories.css`). An attribute, not a
/// class: the read-out rewrites its elements' classes with every result.
const TARGET_ATTR: &str = "data-story-target";

/// Follow ticks after a step starts during which the pointed element is scrolled into view
/// again if the page's layout moved it (results, fonts and the diagram arrive after the step's
/// first scroll); a wheel or touch by the user ends them.
const SETTLE_TICKS: u32 = 4;

/// The story panel: its state machine and the pointer on the page.
#[derive(Default)]
pub struct StoriesUi {
    panel: StoryPanel,
    point: Option<Point>,
    /// The follow timer is running.
    following: bool,
    /// Follow ticks left that may scroll the pointed element into view ([`SETTLE_TICKS`]).
    settle: u32,
}

impl StoriesUi {
    /// The story and step for the URL.
    pub fn link(&self) -> Option<crate::ui::stories::StoryLink> {
        self.panel.link()
    }
}

/// Build the list of stories and wire the panel's buttons and keys.
pub fn build() {
    if let Some(list) = by_id("story-list") {
        for s in STORIES {
            let li = el("li", "", None);
            let b = el("button", "story-choice", Some(s.title));
            let _ = b.set_attribute("type", "button");
            let _ = b.set_attribute("data-story", s.id);
            let _ = b.set_attribute("title", &format!("{} steps", s.steps.len()));
            let id = s.id;
            listen(&b, "click", move |_| {
                with_app(move |app| app.story(Msg::Open(id.into())))
            });
            let _ = li.append_child(&b);
            let _ = list.append_child(&li);
        }
    }
    for (id, msg) in [
        ("stories", Msg::Menu),
        ("story-back", Msg::Back),
        ("story-next", Msg::Next),
        ("story-reveal", Msg::Reveal),
        ("story-close", Msg::Close),
        ("story-min", Msg::Minimise),
    ] {
        if let Some(b) = by_id(id) {
            listen(&b, "click", move |_| {
                let msg = msg.clone();
                with_app(move |app| app.story(msg))
            });
        }
    }
    if let Some(p) = by_id("story-panel") {
        listen(&p, "keydown", |e| {
            let Some(k) = e.dyn_ref::<KeyboardEvent>() else {
                return;
            };
            if k.alt_key() || k.ctrl_key() || k.meta_key() {
                return;
            }
            let msg = match k.key().as_str() {
                "ArrowRight" | "PageDown" => Msg::Next,
                "ArrowLeft" | "PageUp" => Msg::Back,
                _ => return,
            };
            e.prevent_default();
            with_app(move |app| app.story(msg));
        });
    }
}

/// Escape closes the story (unless a banner is showing: that Escape is the banner's). Wired
/// before the banner's own listener, so it sees the banner as it was before that Escape.
pub fn wire_escape() {
    listen_capture(&dom::document(), "keydown", |e: Event| {
        let escape = e
            .dyn_ref::<KeyboardEvent>()
            .is_some_and(|k| k.key() == "Escape");
        if escape && dom::banner_shown().is_none() {
            with_app(|app| {
                if app.stories.panel.is_open() {
                    app.story(Msg::Close);
                }
            });
        }
    });
    if let Some(w) = web_sys::window() {
        listen(&w, "resize", |_| with_app(|app| app.follow_point()));
        // The user scrolls: the page stops scrolling the pointed element back into view.
        for kind in ["wheel", "touchstart"] {
            listen(&w, kind, |_| with_app(|app| app.stories.settle = 0));
        }
    }
}

/// Call `el.scrollIntoView({block: "nearest"})` (no web-sys feature needed).
fn scroll_into_view(e: &Element) {
    let opts = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&opts, &"block".into(), &"nearest".into());
    if let Ok(f) = js_sys::Reflect::get(e, &"scrollIntoView".into()) {
        if let Some(f) = f.dyn_ref::<js_sys::Function>() {
            let _ = f.call1(e, &opts);
        }
    }
}

fn show(id: &str, on: bool) {
    if let Some(e) = by_id(id) {
        if on {
            let _ = e.remove_attribute("hidden");
        } else {
            let _ = e.set_attribute("hidden", "");
        }
    }
}

/// Whether `e` lies whole in the part of the screen the story panel leaves free (above a
/// bottom sheet, left of a side column).
fn in_free_view(e: &Element) -> bool {
    let Some(w) = web_sys::window() else {
        return true;
    };
    let r = e.get_bounding_client_rect();
    let (mut right, mut bottom) = (
        w.inner_width().ok().and_then(|v| v.as_f64()).unwrap_or(1e4),
        w.inner_height()
            .ok()
            .and_then(|v| v.as_f64())
            .unwrap_or(1e4),
    );
    if let Some(p) = by_id("story-panel").filter(|p| !p.has_attribute("hidden")) {
        let pr = p.get_bounding_client_rect();
        if pr.top() > 1.0 {
            bottom = bottom.min(pr.top());
        } else {
            right = right.min(pr.left());
        }
    }
    r.top() >= 0.0 && r.bottom() <= bottom + 1.0 && r.right() <= right + 1.0
}

/// A number attribute of an element.
fn num_attr(e: &Element, name: &str) -> Option<f64> {
    e.get_attribute(name)?.parse().ok()
}

impl App {
    /// Give the story panel a message and carry out its effects.
    pub(super) fn story(&mut self, msg: Msg) {
        for effect in self.stories.panel.update(msg) {
            match effect {
                Effect::Hold(on) => {
                    if let Some(c) = checkbox("hold") {
                        c.set_checked(on);
                    }
                    // The held ranges are taken from the next result drawn (the step's).
                    self.live_msg(crate::ui::live::Msg::HoldAxes(on));
                }
                Effect::SetLive {
                    controls,
                    from_rest,
                } => {
                    self.set_live(controls, from_rest);
                    self.write_hash();
                }
                Effect::RunPreset(id) => self.story_preset(id),
                Effect::RunSweep(spec) => {
                    if !already_shown(&self.sw.extras(), &spec) {
                        let w = Window::default();
                        self.start_from_link(Extras {
                            sweep: Some(SweepLink {
                                spec,
                                transient: w.transient_periods,
                                periods: w.sampled_periods,
                            }),
                            preset: None,
                        });
                    }
                }
                Effect::RunBranch(spec) => {
                    let shown = self.br.panel.link().is_some_and(|(p, from, to, _)| {
                        (p, from, to) == (spec.param, spec.from, spec.to)
                    });
                    if !shown {
                        let base = self.state().controls;
                        self.branch_msg(crate::ui::branch_panel::Msg::Run { spec, base });
                    }
                }
                Effect::Point(p) => self.point_at(p),
                Effect::Focus => {
                    if let Some(p) = html("story-panel") {
                        let _ = p.focus();
                    }
                }
                Effect::Render => self.render_story(),
                Effect::WriteHash => self.write_hash(),
                Effect::Notice(m) => show_banner(&m, false),
            }
        }
    }

    /// A preset of a story step: a sweep figure already on the diagram only sets the live
    /// panel (Next and Back over one figure keep its columns); otherwise the preset is applied.
    fn story_preset(&mut self, id: &str) {
        let Some(p) = crate::presets::preset(id) else {
            show_banner(&format!("unknown figure {id}"), true);
            return;
        };
        let shown = self.sw.extras();
        let on_diagram = p.sweep_spec().is_some_and(|spec| {
            already_shown(&shown, &spec) && shown.preset.as_deref() == Some(id)
        });
        if on_diagram {
            self.set_live(p.controls, true);
            self.write_hash();
        } else {
            self.apply_preset(id, false);
        }
    }

    /// Draw the panel.
    fn render_story(&mut self) {
        let view = self.stories.panel.view();
        let open = view != View::Closed;
        if let Some(root) = dom::document().document_element() {
            let _ = root.class_list().toggle_with_force("story-open", open);
        }
        show("story-panel", open);
        if !matches!(view, View::Step(_)) {
            if let Some(root) = dom::document().document_element() {
                let _ = root.class_list().remove_1("story-min");
            }
        }
        set_attr(
            "stories",
            "aria-expanded",
            if open { "true" } else { "false" },
        );
        let menu = view == View::Menu;
        show("story-menu", menu);
        show("story-step", matches!(view, View::Step(_)));
        // Only a step folds.
        show("story-min", matches!(view, View::Step(_)));
        match view {
            View::Closed => {
                set_attr("story-panel", "data-story", "");
                set_attr("story-panel", "data-step", "");
                // Back to where the tour was opened from.
                if let Some(b) = html("stories") {
                    if dom::document().active_element().is_none_or(|a| {
                        a.closest("#story-panel").ok().flatten().is_some() || a.tag_name() == "BODY"
                    }) {
                        let _ = b.focus();
                    }
                }
            }
            View::Menu => {
                set_text("story-title", "Stories");
                set_text("story-progress", "guided tours through the paper");
                set_attr("story-panel", "data-story", "");
                set_attr("story-panel", "data-step", "");
            }
            View::Step(v) => {
                if let Some(root) = dom::document().document_element() {
                    let _ = root
                        .class_list()
                        .toggle_with_force("story-min", v.minimised);
                }
                set_attr(
                    "story-min",
                    "aria-pressed",
                    if v.minimised { "true" } else { "false" },
                );
                set_text("story-mini", &v.short_progress());
                set_text("story-title", v.story.title);
                set_text("story-progress", &v.progress());
                set_text("story-text", v.step.text);
                set_attr("story-panel", "data-story", v.story.id);
                set_attr("story-panel", "data-step", &v.number.to_string());
                set_attr(
                    "story-panel",
                    "data-revealed",
                    if v.revealed { "true" } else { "false" },
                );
                show("story-predict", v.step.predict.is_some());
                if let Some(p) = &v.step.predict {
                    set_text("story-question", p.question);
                    set_text("story-answer", if v.revealed { p.reveal } else { "" });
                    show("story-answer", v.revealed);
                    show("story-reveal", !v.revealed);
                }
                set_disabled("story-back", !v.can_back());
                set_disabled("story-next", !v.can_next());
                // The focus stays where it was unless that button is now hidden or disabled.
                let lost = dom::document().active_element().is_none_or(|a| {
                    a.tag_name() == "BODY"
                        || a.has_attribute("disabled")
                        || a.closest("[hidden]").ok().flatten().is_some()
                });
                if lost {
                    if let Some(p) = html("story-panel") {
                        let _ = p.focus();
                    }
                }
            }
        }
    }

    /// Point at `p` (None: remove the pointer): outline its element, scroll it into view, and
    /// follow it with the callout (and the marker on the diagram) while the story is open.
    fn point_at(&mut self, p: Option<Point>) {
        let selector = format!("[{TARGET_ATTR}]");
        while let Ok(Some(e)) = dom::document().query_selector(&selector) {
            if e.remove_attribute(TARGET_ATTR).is_err() {
                break;
            }
        }
        self.stories.point = p;
        // The marker shows again once the diagram holds a diagram target's x.
        show("story-marker", false);
        set_attr(
            "story-panel",
            "data-target",
            p.map(|p| p.element_id()).unwrap_or_default(),
        );
        match p.and_then(|p| by_id(p.element_id()).map(|e| (p, e))) {
            Some((p, e)) => {
                let _ = e.set_attribute(TARGET_ATTR, "");
                set_text("story-callout", p.label);
                self.show_chart_tab_of(&e);
                scroll_into_view(&e);
                self.stories.settle = SETTLE_TICKS;
            }
            None => {
                show("story-callout", false);
                show("story-marker", false);
            }
        }
        self.follow_point();
        if self.stories.point.is_some() && !self.stories.following {
            self.stories.following = true;
            after_ms(FOLLOW_MS, || with_app(|app| app.follow_tick()));
        }
    }

    /// On a phone the live charts are tabs (one shown): a pointed element in a live chart
    /// selects that chart's tab first, so the pointer is never on a hidden chart.
    fn show_chart_tab_of(&mut self, e: &Element) {
        let fig = e.closest("#charts > .chart").ok().flatten();
        let id = fig.map(|f| f.id()).unwrap_or_default();
        let tab = id
            .strip_prefix("fig-")
            .and_then(|n| CHART_TABS.into_iter().find(|t| *t == n));
        if let Some(tab) = tab {
            select_chart_tab(tab);
            self.schedule_redraw();
        }
    }

    fn follow_tick(&mut self) {
        if self.stories.point.is_none() {
            self.stories.following = false;
            return;
        }
        if self.stories.settle > 0 {
            self.stories.settle -= 1;
            if let Some(e) = self.stories.point.and_then(|p| by_id(p.element_id())) {
                if !in_free_view(&e) {
                    scroll_into_view(&e);
                }
            }
        }
        self.follow_point();
        after_ms(FOLLOW_MS, || with_app(|app| app.follow_tick()));
    }

    /// Put the callout beside the pointed element and, on the diagram, the marker at its
    /// data coordinate (hidden while the diagram's range does not hold it).
    fn follow_point(&self) {
        let Some(p) = self.stories.point else {
            return;
        };
        let Some(e) = by_id(p.element_id()) else {
            return;
        };
        let mut anchor = e.get_bounding_client_rect();
        let (sx, sy) = web_sys::window()
            .map(|w| (w.scroll_x().unwrap_or(0.0), w.scroll_y().unwrap_or(0.0)))
            .unwrap_or((0.0, 0.0));
        let mut anchor_x = anchor.left();
        if let Target::Diagram { x, y } = p.target {
            let canvas = e.clone();
            let geom = (
                num_attr(&canvas, "data-left"),
                num_attr(&canvas, "data-top"),
                num_attr(&canvas, "data-width"),
                num_attr(&canvas, "data-height"),
                num_attr(&canvas, "data-x0"),
                num_attr(&canvas, "data-x1"),
                num_attr(&canvas, "data-y0"),
                num_attr(&canvas, "data-y1"),
            );
            let placed = match geom {
                (Some(l), Some(t), Some(w), Some(h), Some(x0), Some(x1), Some(y0), Some(y1))
                    if x1 > x0 && (x0..=x1).contains(&x) =>
                {
                    let px = l + (x - x0) / (x1 - x0) * w;
                    if let Some(m) = html("story-marker") {
                        let st = m.style();
                        let _ = st.set_property("left", &format!("{px:.1}px"));
                        let _ = st.set_property("top", &format!("{t:.1}px"));
                        let _ = st.set_property("height", &format!("{h:.1}px"));
                        let _ = m.set_attribute("data-x", &x.to_string());
                        let _ = m.set_attribute(
                            "data-end",
                            if px > l + 0.7 * w { "true" } else { "false" },
                        );
                        // A ring at (x, y) when the step names a u value too.
                        let dot = y.filter(|_| y1 > y0).map(|y| (y1 - y) / (y1 - y0) * h);
                        match dot {
                            Some(py) => {
                                let _ = st.set_property("--dot-top", &format!("{py:.1}px"));
                                let _ = m.set_attribute("data-dot", "");
                            }
                            None => {
                                let _ = m.remove_attribute("data-dot");
                            }
                        }
                        set_text("story-marker-label", p.label);
                    }
                    anchor_x = anchor.left() + px;
                    true
                }
                _ => false,
            };
            show("story-marker", placed);
            anchor = e.get_bounding_client_rect();
        }
        // The callout above the element's top edge (below it if there is no room above),
        // kept inside the page's width; on the diagram the marker's own label says it.
        let marked = by_id("story-marker").is_some_and(|m| !m.has_attribute("hidden"));
        if matches!(p.target, Target::Diagram { .. }) && marked {
            show("story-callout", false);
        } else if let Some(c) = html("story-callout") {
            show("story-callout", true);
            let ch = c.offset_height() as f64;
            let cw = c.offset_width() as f64;
            let above = anchor.top() - ch - 10.0;
            let top = if above > 0.0 {
                above
            } else {
                anchor.bottom() + 10.0
            };
            let page_w = dom::document()
                .document_element()
                .map(|d| d.client_width() as f64)
                .unwrap_or(1e4);
            let left = anchor_x.clamp(4.0, (page_w - cw - 4.0).max(4.0));
            let _ = c.set_attribute("data-below", if above > 0.0 { "false" } else { "true" });
            let st = c.style();
            let _ = st.set_property("left", &format!("{:.1}px", left + sx));
            let _ = st.set_property("top", &format!("{:.1}px", top + sy));
        }
    }
}
