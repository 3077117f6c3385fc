//! The mesh-stiffness panel on the page: Table 2 or the TVMS of a gear geometry, applied to
//! the live worker and (once the live worker accepted it) to every sweep worker, also
//! respawned ones; its view ([`StiffnessView`]) kept current.

use crate::protocol::{Request, StiffnessResult, StiffnessSource};

use super::super::dom;
use super::super::stiffness_view::StiffnessView;
use super::App;
use crate::gear::PairGeometry;
use crate::model::GearPairParams;
use crate::ui::stiffness::{check_form, error_message};

/// The panel's state and view.
#[derive(Default)]
pub struct StiffUi {
    /// The panel's elements.
    pub view: Option<StiffnessView>,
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
    /// The panel's state with its view (after the page's elements exist).
    pub fn build() -> Self {
        Self {
            view: StiffnessView::build(),
            ..Self::default()
        }
    }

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
            if let Some(v) = self.st.view.as_ref() {
                v.show_geometry(geometry);
            }
        }
        self.check_geometry_form();
        self.sync_radio();
    }

    /// Check every input as typed ([`check_form`]): each message beside its input (cleared
    /// once right), the pair's beside Apply, the derived values as placeholders, and Apply
    /// enabled only while nothing is wrong. Returns the geometry when right.
    pub(in crate::web) fn check_geometry_form(&self) -> Option<crate::gear::GearPairGeometry> {
        let v = self.st.view.as_ref()?;
        let check = check_form(&v.form_texts());
        v.show_check(&check, self.st.pending.is_some());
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
        if let Some(v) = self.st.view.as_ref() {
            v.show_source(geometry);
        }
    }

    /// Read the geometry inputs; a bad one gets its message and nothing is sent.
    pub(in crate::web) fn apply_geometry_form(&mut self) {
        let Some(geometry) = self.check_geometry_form() else {
            self.sync_radio();
            if let Some(v) = self.st.view.as_ref() {
                if v.apply_message().is_empty() {
                    v.show_apply_message("not applied; the previous stiffness stays");
                }
            }
            return;
        };
        self.set_stiffness(StiffnessSource::Geometry { geometry });
    }

    /// Send a stiffness choice to the live worker; the sweep workers get it once accepted.
    pub(in crate::web) fn set_stiffness(&mut self, source: StiffnessSource) {
        let id = self.live.issue_id();
        self.st.pending = Some((id, source.clone()));
        self.st.from_link = false;
        self.sync_radio();
        if let Some(v) = self.st.view.as_ref() {
            v.show_apply_message("computing the mesh stiffness…");
            v.show_busy(true);
        }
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
                if let Some(v) = self.st.view.as_ref() {
                    v.show_apply_message("");
                }
                self.check_geometry_form();
                if let Some(v) = self.st.view.as_ref() {
                    v.show_busy(false);
                }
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
        let view = self.st.view.as_ref();
        if let Some(v) = view {
            v.show_busy(false);
            v.show_apply_message("");
        }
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
        if let Some(v) = view {
            if target == "geo-apply" {
                v.show_apply_message(&format!(
                    "{message} — not applied; the previous stiffness stays"
                ));
            } else {
                v.show_field_message(target, message);
                v.show_apply_message("not applied; the previous stiffness stays");
            }
        }
        if std::mem::take(&mut self.st.from_link) {
            if let Some(v) = self.st.view.as_ref() {
                v.open();
            }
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
        let (Some(r), Some(v)) = (self.st.last.as_ref(), self.st.view.as_ref()) else {
            return;
        };
        v.show(r);
    }

    /// Draw the curve (only while the panel is open: a closed canvas has no size).
    pub(in crate::web) fn draw_tvms(&self) {
        if let Some(v) = self.st.view.as_ref() {
            v.draw(self.st.last.as_ref());
        }
    }
}
