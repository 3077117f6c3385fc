//! The story panel's view: it owns the panel's elements (the header's Stories button, the
//! panel with its menu, step, prediction and navigation, the callout and the marker on the
//! diagram), renders [`crate::ui::stories::StoryPanel::view`], points at a step's target and
//! forwards buttons and keys to the panel as messages.
//!
//! Test contract: the header button `#stories[aria-expanded]`; the panel
//! `#story-panel[hidden][data-story][data-step][data-revealed][data-target]` (the pointed
//! element's id) with `#story-title`, `#story-progress`, `#story-min[aria-pressed]` (fold to a
//! strip, `html.story-min`), `#story-text`, `#story-predict[hidden]` (`#story-question`,
//! `#story-reveal`, `#story-answer`), `#story-back`, `#story-next`, `#story-close` and the list
//! `#story-list` (one button per story, `data-story` its id); the pointed element has the
//! attribute `data-story-target`; the callout `#story-callout`; on the diagram the marker
//! `#story-marker[data-x]` (hidden until the diagram is drawn over its x).

use wasm_bindgen::JsCast;
use web_sys::{Element, Event, HtmlElement, KeyboardEvent};

use crate::ui::stories::{Msg, Point, Target, View, STORIES};

use super::app::{listen, listen_capture, with_app};
use super::dom::{self, by_id, el, html, put_attr, put_disabled, put_text};

/// Attribute of the pointed element (an outline, `assets/stories.css`). An attribute, not a
/// class: the read-out rewrites its elements' classes with every result.
const TARGET_ATTR: &str = "data-story-target";

/// The panel's elements.
pub struct StoryView {
    /// The header's Stories button (the focus goes back to it when the panel closes).
    open_button: HtmlElement,
    panel: HtmlElement,
    menu: Element,
    step: Element,
    min: Element,
    mini: Element,
    title: Element,
    progress: Element,
    text: Element,
    predict: Element,
    question: Element,
    answer: Element,
    reveal: Element,
    back: Element,
    next: Element,
    callout: HtmlElement,
    marker: HtmlElement,
    marker_label: Element,
}

/// Show `e` (remove its `hidden`) or hide it.
fn show(e: &Element, on: bool) {
    if on {
        let _ = e.remove_attribute("hidden");
    } else {
        let _ = e.set_attribute("hidden", "");
    }
}

/// Call `el.scrollIntoView({block: "nearest"})` (no web-sys feature needed).
pub fn scroll_into_view(e: &Element) {
    let opts = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&opts, &"block".into(), &"nearest".into());
    if let Ok(f) = js_sys::Reflect::get(e, &"scrollIntoView".into()) {
        if let Some(f) = f.dyn_ref::<js_sys::Function>() {
            let _ = f.call1(e, &opts);
        }
    }
}

/// A number attribute of an element.
fn num_attr(e: &Element, name: &str) -> Option<f64> {
    e.get_attribute(name)?.parse().ok()
}

/// `"true"` or `"false"`, as ARIA and the test contract write a flag.
fn flag(on: bool) -> &'static str {
    if on {
        "true"
    } else {
        "false"
    }
}

impl StoryView {
    /// Find the panel's elements, build the list of stories and forward the panel's buttons
    /// and keys, Escape, resizes and the user's scrolling; `None` when the page has no such
    /// panel.
    ///
    /// Built before the banner's listeners are wired: Escape is seen here first, with the
    /// banner as it was before that Escape (an Escape that dismisses a banner does not also
    /// close the story).
    pub fn build() -> Option<Self> {
        let view = Self {
            open_button: html("stories")?,
            panel: html("story-panel")?,
            menu: by_id("story-menu")?,
            step: by_id("story-step")?,
            min: by_id("story-min")?,
            mini: by_id("story-mini")?,
            title: by_id("story-title")?,
            progress: by_id("story-progress")?,
            text: by_id("story-text")?,
            predict: by_id("story-predict")?,
            question: by_id("story-question")?,
            answer: by_id("story-answer")?,
            reveal: by_id("story-reveal")?,
            back: by_id("story-back")?,
            next: by_id("story-next")?,
            callout: html("story-callout")?,
            marker: html("story-marker")?,
            marker_label: by_id("story-marker-label")?,
        };
        let list = by_id("story-list")?;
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
        let close = by_id("story-close")?;
        for (b, msg) in [
            (view.open_button.as_ref(), Msg::Menu),
            (&view.back, Msg::Back),
            (&view.next, Msg::Next),
            (&view.reveal, Msg::Reveal),
            (&close, Msg::Close),
            (&view.min, Msg::Minimise),
        ] {
            listen(b, "click", move |_| {
                let msg = msg.clone();
                with_app(move |app| app.story(msg))
            });
        }
        listen(&view.panel, "keydown", |e| {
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
        // Escape closes the story (unless a banner is showing: that Escape is the banner's).
        listen_capture(&dom::document(), "keydown", |e: Event| {
            let escape = e
                .dyn_ref::<KeyboardEvent>()
                .is_some_and(|k| k.key() == "Escape");
            if escape && dom::banner_shown().is_none() {
                with_app(|app| app.story_escape());
            }
        });
        if let Some(w) = web_sys::window() {
            listen(&w, "resize", |_| with_app(|app| app.follow_point()));
            // The user scrolls: the page stops scrolling the pointed element back into view.
            for kind in ["wheel", "touchstart"] {
                listen(&w, kind, |_| with_app(|app| app.story_scrolled()));
            }
        }
        Some(view)
    }

    /// Draw the panel as `view` says.
    pub fn render(&self, view: View) {
        let open = view != View::Closed;
        if let Some(root) = dom::document().document_element() {
            let _ = root.class_list().toggle_with_force("story-open", open);
        }
        show(&self.panel, open);
        if !matches!(view, View::Step(_)) {
            if let Some(root) = dom::document().document_element() {
                let _ = root.class_list().remove_1("story-min");
            }
        }
        put_attr(&self.open_button, "aria-expanded", flag(open));
        let menu = view == View::Menu;
        show(&self.menu, menu);
        show(&self.step, matches!(view, View::Step(_)));
        // Only a step folds.
        show(&self.min, matches!(view, View::Step(_)));
        match view {
            View::Closed => {
                put_attr(&self.panel, "data-story", "");
                put_attr(&self.panel, "data-step", "");
                // Back to where the tour was opened from.
                if dom::document().active_element().is_none_or(|a| {
                    a.closest("#story-panel").ok().flatten().is_some() || a.tag_name() == "BODY"
                }) {
                    let _ = self.open_button.focus();
                }
            }
            View::Menu => {
                put_text(&self.title, "Stories");
                put_text(&self.progress, "guided tours through the paper");
                put_attr(&self.panel, "data-story", "");
                put_attr(&self.panel, "data-step", "");
            }
            View::Step(v) => {
                if let Some(root) = dom::document().document_element() {
                    let _ = root
                        .class_list()
                        .toggle_with_force("story-min", v.minimised);
                }
                put_attr(&self.min, "aria-pressed", flag(v.minimised));
                put_text(&self.mini, &v.short_progress());
                put_text(&self.title, v.story.title);
                put_text(&self.progress, &v.progress());
                put_text(&self.text, v.step.text);
                put_attr(&self.panel, "data-story", v.story.id);
                put_attr(&self.panel, "data-step", &v.number.to_string());
                put_attr(&self.panel, "data-revealed", flag(v.revealed));
                show(&self.predict, v.step.predict.is_some());
                if let Some(p) = &v.step.predict {
                    put_text(&self.question, p.question);
                    put_text(&self.answer, if v.revealed { p.reveal } else { "" });
                    show(&self.answer, v.revealed);
                    show(&self.reveal, !v.revealed);
                }
                put_disabled(&self.back, !v.can_back());
                put_disabled(&self.next, !v.can_next());
                // The focus stays where it was unless that button is now hidden or disabled.
                let lost = dom::document().active_element().is_none_or(|a| {
                    a.tag_name() == "BODY"
                        || a.has_attribute("disabled")
                        || a.closest("[hidden]").ok().flatten().is_some()
                });
                if lost {
                    let _ = self.panel.focus();
                }
            }
        }
    }

    /// Move the focus into the panel.
    pub fn focus(&self) {
        let _ = self.panel.focus();
    }

    /// Point at `p` (None: remove the pointer): the previous target loses its outline, the
    /// marker hides until the diagram holds a diagram target's x; the element pointed at, if
    /// the page has it, gets its outline and the callout its label. Returns that element.
    pub fn point_at(&self, p: Option<Point>) -> Option<Element> {
        let selector = format!("[{TARGET_ATTR}]");
        while let Ok(Some(e)) = dom::document().query_selector(&selector) {
            if e.remove_attribute(TARGET_ATTR).is_err() {
                break;
            }
        }
        // The marker shows again once the diagram holds a diagram target's x.
        show(&self.marker, false);
        put_attr(
            &self.panel,
            "data-target",
            p.map(|p| p.element_id()).unwrap_or_default(),
        );
        match p.and_then(|p| by_id(p.element_id()).map(|e| (p, e))) {
            Some((p, e)) => {
                let _ = e.set_attribute(TARGET_ATTR, "");
                put_text(&self.callout, p.label);
                Some(e)
            }
            None => {
                show(&self.callout, false);
                show(&self.marker, false);
                None
            }
        }
    }

    /// Whether `e` lies whole in the part of the screen the story panel leaves free (above a
    /// bottom sheet, left of a side column).
    pub fn in_free_view(&self, e: &Element) -> bool {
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
        let p = &self.panel;
        if !p.has_attribute("hidden") {
            let pr = p.get_bounding_client_rect();
            if pr.top() > 1.0 {
                bottom = bottom.min(pr.top());
            } else {
                right = right.min(pr.left());
            }
        }
        r.top() >= 0.0 && r.bottom() <= bottom + 1.0 && r.right() <= right + 1.0
    }

    /// Put the callout beside the element `p` points at and, on the diagram, the marker at
    /// its data coordinate (hidden while the diagram's range does not hold it).
    pub fn follow(&self, p: Point) {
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
                    let m = &self.marker;
                    let st = m.style();
                    let _ = st.set_property("left", &format!("{px:.1}px"));
                    let _ = st.set_property("top", &format!("{t:.1}px"));
                    let _ = st.set_property("height", &format!("{h:.1}px"));
                    let _ = m.set_attribute("data-x", &x.to_string());
                    let _ = m.set_attribute("data-end", flag(px > l + 0.7 * w));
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
                    put_text(&self.marker_label, p.label);
                    anchor_x = anchor.left() + px;
                    true
                }
                _ => false,
            };
            show(&self.marker, placed);
            anchor = e.get_bounding_client_rect();
        }
        // The callout above the element's top edge (below it if there is no room above),
        // kept inside the page's width; on the diagram the marker's own label says it.
        let marked = !self.marker.has_attribute("hidden");
        let c = &self.callout;
        if matches!(p.target, Target::Diagram { .. }) && marked {
            show(c, false);
        } else {
            show(c, true);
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
