//! The classroom's view: the projector toggle (`#projector[aria-pressed]`, the page's
//! `html.projector` class: palette, text sizes) and the phone's chart tabs (`.chart-tabs`,
//! shown at ≤ 640 px only: `#tab-{name}[aria-selected]` and `#charts[data-tab]`, CSS hides the
//! other charts). It owns those elements and forwards their presses.

use web_sys::Element;

use super::app::{listen, with_app};
use super::dom::{self, by_id, put_attr};

/// The live charts' tabs on a phone (`#tab-{name}`, in page order).
pub const CHART_TABS: [&str; 4] = ["waveform", "phase", "poincare", "spectrum"];

/// The classroom's elements.
pub struct ClassroomView {
    projector: Element,
    charts: Element,
    /// The tabs in [`CHART_TABS`] order.
    tabs: Vec<Element>,
}

impl ClassroomView {
    /// Find the elements and forward their presses: a tab shows its chart and redraws it at
    /// its size; `None` when the page has no such elements.
    pub fn build() -> Option<Self> {
        let mut tabs = Vec::with_capacity(CHART_TABS.len());
        for name in CHART_TABS {
            tabs.push(by_id(&format!("tab-{name}"))?);
        }
        let view = Self {
            projector: by_id("projector")?,
            charts: by_id("charts")?,
            tabs,
        };
        for (t, name) in view.tabs.iter().zip(CHART_TABS) {
            listen(t, "click", move |_| {
                with_app(move |app| app.select_chart_tab(name));
            });
        }
        listen(&view.projector, "click", |_| {
            with_app(|app| app.toggle_projector())
        });
        Some(view)
    }

    /// Show chart tab `tab` (a live chart's name).
    pub fn select_tab(&self, tab: &str) {
        put_attr(&self.charts, "data-tab", tab);
        for (t, name) in self.tabs.iter().zip(CHART_TABS) {
            let on = name == tab;
            put_attr(t, "aria-selected", if on { "true" } else { "false" });
        }
    }

    /// The tab of the live chart that holds `e`, if `e` is in one (on a phone only that
    /// chart shows).
    pub fn tab_of(&self, e: &Element) -> Option<&'static str> {
        let fig = e.closest("#charts > .chart").ok().flatten();
        let id = fig.map(|f| f.id()).unwrap_or_default();
        id.strip_prefix("fig-")
            .and_then(|n| CHART_TABS.into_iter().find(|t| *t == n))
    }

    /// Projector mode on or off: the page's class and the toggle's state.
    pub fn show_projector(&self, on: bool) {
        if let Some(root) = dom::document().document_element() {
            let _ = root.class_list().toggle_with_force("projector", on);
        }
        put_attr(
            &self.projector,
            "aria-pressed",
            if on { "true" } else { "false" },
        );
    }
}
