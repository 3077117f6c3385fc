//! The mesh-stiffness panel: Table 2 or the TVMS of a gear geometry, applied to the live
//! worker and (once the live worker accepted it) to every sweep worker, also respawned ones.

use wasm_bindgen::JsCast;
use web_sys::HtmlInputElement;

use crate::protocol::{Request, StiffnessResult, StiffnessSource};

use super::super::charts::tvms;
use super::super::dom::{self, by_id, input, set_attr, set_disabled, set_text, show_banner};
use super::{listen, with_app, App};
use crate::gear::PairGeometry;
use crate::model::GearPairParams;
use crate::ui::stiffness::{check_form, error_message, geometry_texts, readout_text, FIELDS};

/// The panel's state.
#[derive(Default)]
pub struct StiffUi {
    /// The stiffness the workers use.
    pub applied: StiffnessSource,
    /// The id of the request that applied it (a restarted live worker answers it again).
    pub applied_id: Option<u64>,
    /// Sent, not answered yet: (id, source, the previous preamble).
    pending: Option<(u64, StiffnessSource)>,
    /// What the panel shows.
    last: Option<StiffnessResult>,
    /// The pending request came from a link (not the form): a refusal is told in the banner
    /// as well, since the panel that shows it may be closed.
    from_link: bool,
    /// The applied pair's parameters and geometry (for the ISO 6336 K_v curve), computed
    /// once per applied stiffness.
    pair: Option<(GearPairParams, PairGeometry)>,
}

impl StiffUi {
    /// The pair the applied stiffness describes ([`crate::ui::stiffness::applied_pair`]):
    /// Table 1's for Table 2, else the applied geometry.
    pub fn applied_pair(&self) -> Result<(GearPairParams, PairGeometry), String> {
        match &self.pair {
            Some(p) => Ok(p.clone()),
            None => crate::ui::stiffness::applied_pair(&self.applied).map_err(|e| e.to_string()),
        }
    }

    /// The applied pair's parameters once computed (no work here: the operating-point row
    /// asks at every Ω change).
    pub fn pair_params(&self) -> Option<&GearPairParams> {
        self.pair.as_ref().map(|(p, _)| p)
    }
}

/// Wire the panel's buttons.
pub fn wire() {
    // The labels from their one definition; each input checked as it is typed.
    for f in FIELDS {
        if let Ok(Some(l)) = dom::document().query_selector(&format!("label[for=\"{}\"]", f.id)) {
            l.set_text_content(Some(f.label));
        }
        if let Some(i) = input(f.id) {
            listen(&i, "input", |_| {
                with_app(|app| {
                    app.check_geometry_form();
                })
            });
        }
    }
    if let Some(b) = by_id("geo-apply") {
        listen(&b, "click", |_| with_app(|app| app.apply_geometry_form()));
    }
    for (id, table2) in [("stiff-table2", true), ("stiff-geometry", false)] {
        if let Some(r) = input(id) {
            listen(&r, "change", move |_| {
                with_app(move |app| {
                    if table2 {
                        app.set_stiffness(StiffnessSource::Table2);
                    } else {
                        app.apply_geometry_form();
                    }
                })
            });
        }
    }
    if let Some(d) = by_id("study-panel") {
        listen(&d, "toggle", |_| {
            with_app(|app| {
                app.ask_campbell();
                app.draw_study();
            })
        });
    }
    if let Some(d) = by_id("stiffness-panel") {
        listen(&d, "toggle", |_| with_app(|app| app.draw_tvms()));
    }
}

fn set_field_message(id: &str, message: &str) {
    set_text(&format!("{id}-msg"), message);
    if let Some(i) = by_id(id).and_then(|e| e.dyn_into::<HtmlInputElement>().ok()) {
        super::super::dom::mark_invalid(&i, !message.is_empty());
    }
}

/// The inputs' texts in [`FIELDS`] order.
fn form_texts() -> [String; crate::ui::stiffness::N_FIELDS] {
    FIELDS.map(|f| input(f.id).map(|i| i.value()).unwrap_or_default())
}

impl App {
    /// At start: show the stiffness of the link (Table 2 is drawn at once, a geometry is
    /// sent to the live worker before its first request).
    pub(super) fn start_stiffness(&mut self, source: StiffnessSource) {
        self.sync_geo_inputs(&source);
        self.st.last = StiffnessResult::apply(0, &StiffnessSource::Table2)
            .ok()
            .map(|(_, r)| r);
        self.show_stiffness();
        if source != StiffnessSource::Table2 {
            self.set_stiffness_from_link(source);
        }
    }

    /// [`Self::set_stiffness`] for a choice a link made.
    pub(super) fn set_stiffness_from_link(&mut self, source: StiffnessSource) {
        self.set_stiffness(source);
        self.st.from_link = true;
    }

    /// Put a geometry into the inputs and the radio buttons to `source`.
    pub(super) fn sync_geo_inputs(&self, source: &StiffnessSource) {
        if let StiffnessSource::Geometry { geometry } = source {
            for (text, f) in geometry_texts(geometry).iter().zip(FIELDS) {
                if let Some(i) = input(f.id) {
                    i.set_value(text);
                }
            }
        }
        self.check_geometry_form();
        self.sync_radio();
    }

    /// Check every input as typed ([`check_form`]): each message beside its input (cleared
    /// once right), the pair's beside Apply, the derived values as placeholders, and Apply
    /// enabled only while nothing is wrong. Returns the geometry when right.
    pub(super) fn check_geometry_form(&self) -> Option<crate::gear::GearPairGeometry> {
        let check = check_form(&form_texts());
        for ((f, m), p) in FIELDS.iter().zip(&check.messages).zip(&check.placeholders) {
            set_field_message(f.id, m);
            if f.optional {
                set_attr(f.id, "placeholder", p);
            }
        }
        if !check.pair_message.is_empty() {
            set_text("geo-apply-msg", &check.pair_message);
        } else if self.st.pending.is_none() {
            set_text("geo-apply-msg", "");
        }
        set_disabled("geo-apply", !check.ok());
        check.geometry
    }

    fn sync_radio(&self) {
        // The choice being computed, else the one in use.
        let shown = self
            .st
            .pending
            .as_ref()
            .map(|(_, s)| s)
            .unwrap_or(&self.st.applied);
        let geometry = matches!(shown, StiffnessSource::Geometry { .. });
        if let Some(r) = input("stiff-geometry") {
            r.set_checked(geometry);
        }
        if let Some(r) = input("stiff-table2") {
            r.set_checked(!geometry);
        }
    }

    /// Read the geometry inputs; a bad one gets its message and nothing is sent.
    pub(super) fn apply_geometry_form(&mut self) {
        let Some(geometry) = self.check_geometry_form() else {
            self.sync_radio();
            if dom::by_id("geo-apply-msg")
                .and_then(|e| e.text_content())
                .unwrap_or_default()
                .is_empty()
            {
                set_text("geo-apply-msg", "not applied; the previous stiffness stays");
            }
            return;
        };
        self.set_stiffness(StiffnessSource::Geometry { geometry });
    }

    /// Send a stiffness choice to the live worker; the sweep workers get it once accepted.
    pub(super) fn set_stiffness(&mut self, source: StiffnessSource) {
        let id = self.live.issue_id();
        self.st.pending = Some((id, source.clone()));
        self.st.from_link = false;
        self.sync_radio();
        set_text("geo-apply-msg", "computing the mesh stiffness…");
        set_attr("tvms-readout", "aria-busy", "true");
        let request = Request::SetStiffness { id, source };
        let preamble = self.live_preamble();
        if let Some(c) = self.client.as_mut() {
            // Sent now (or first when the worker becomes ready), and again after a restart.
            c.set_preamble(preamble, false);
            if c.is_ready() {
                c.send(request);
            }
        }
    }

    fn applied_request(&self) -> Option<Request> {
        self.st.applied_id.map(|id| Request::SetStiffness {
            id,
            source: self.st.applied.clone(),
        })
    }

    /// The live worker's stiffness request: the one being computed, else the applied one.
    pub(super) fn stiffness_request(&self) -> Option<Request> {
        match &self.st.pending {
            Some((id, source)) => Some(Request::SetStiffness {
                id: *id,
                source: source.clone(),
            }),
            None => self.applied_request(),
        }
    }

    /// The live worker answered a stiffness request.
    pub(super) fn on_stiffness(&mut self, result: StiffnessResult) {
        match self.st.pending.take() {
            Some((id, source)) if id == result.id => {
                let changed = source != self.st.applied;
                self.st.pair = crate::ui::stiffness::applied_pair(&source).ok();
                self.st.applied = source;
                self.st.applied_id = Some(id);
                self.sync_pair_texts();
                set_text("geo-apply-msg", "");
                self.check_geometry_form();
                let _ = dom::by_id("tvms-readout").map(|e| e.remove_attribute("aria-busy"));
                self.st.last = Some(result);
                self.show_stiffness();
                self.sync_radio();
                self.set_pool_preamble(crate::ui::sweep_panel::Msg::StiffnessChanged);
                self.write_hash();
                if changed {
                    self.request(true);
                }
            }
            other => {
                self.st.pending = other;
                if self.st.pending.is_none() && Some(result.id) == self.st.applied_id {
                    // A restarted live worker took the stiffness again: solve from rest.
                    self.request(true);
                }
            }
        }
    }

    /// The live worker refused a request: a stiffness one gets its message beside the input.
    /// Returns whether it was one.
    pub(super) fn on_stiffness_error(
        &mut self,
        id: u64,
        field: Option<&crate::protocol::ErrorField>,
        message: &str,
    ) -> bool {
        if !matches!(self.st.pending, Some((p, _)) if p == id) {
            return false;
        }
        let refused = self.st.pending.take().map(|(_, s)| s);
        let _ = dom::by_id("tvms-readout").map(|e| e.remove_attribute("aria-busy"));
        set_text("geo-apply-msg", "");
        // The message in the panel's words: the library's error of the refused geometry
        // again (the worker's text names the library's fields).
        let local = match &refused {
            Some(StiffnessSource::Geometry { geometry }) => {
                geometry.errors().first().map(error_message)
            }
            _ => None,
        };
        let message = local.as_deref().unwrap_or(message);
        let target = field.and_then(crate::ui::input_id).unwrap_or("geo-apply");
        if target == "geo-apply" {
            set_text(
                "geo-apply-msg",
                &format!("{message} — not applied; the previous stiffness stays"),
            );
        } else {
            set_field_message(target, message);
            set_text("geo-apply-msg", "not applied; the previous stiffness stays");
        }
        if std::mem::take(&mut self.st.from_link) {
            let _ = dom::by_id("stiffness-panel").map(|d| d.set_attribute("open", ""));
            dom::show_banner(
                &format!("The link's gear geometry was not applied: {message}. The previous stiffness stays."),
                false,
            );
        }
        let preamble = self.live_preamble();
        if let Some(c) = self.client.as_mut() {
            c.set_preamble(preamble, false);
        }
        self.sync_radio();
        true
    }

    fn show_stiffness(&self) {
        let Some(r) = self.st.last.as_ref() else {
            return;
        };
        let text = readout_text(r);
        set_text("tvms-readout", &text);
        set_attr("tvms-readout", "data-source", r.source.label());
        set_attr(
            "tvms-readout",
            "data-contact-ratio",
            &r.contact_ratio.map(|e| e.to_string()).unwrap_or_default(),
        );
        set_attr("tvms-readout", "data-k0", &r.k0_n_per_m.to_string());
        set_text(
            "stiff-summary",
            &match r.contact_ratio {
                Some(e) => format!("from geometry · ε = {e:.2}"),
                None => "Table 2 (paper)".to_string(),
            },
        );
        self.draw_tvms();
    }

    /// Draw the curve (only while the panel is open: a closed canvas has no size).
    pub(super) fn draw_tvms(&self) {
        let open = by_id("stiffness-panel")
            .map(|d| d.has_attribute("open"))
            .unwrap_or(false);
        let (Some(r), true) = (self.st.last.as_ref(), open) else {
            return;
        };
        if let Some(cv) = dom::canvas("tvms") {
            if let Err(e) = tvms::draw(
                &cv,
                &r.pinion_angle_deg,
                &r.total_n_per_m,
                &r.fourier_n_per_m,
                &r.pairs_in_contact,
            ) {
                show_banner(&e, true);
            }
        }
    }
}
