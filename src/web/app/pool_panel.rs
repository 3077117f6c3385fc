//! What the DOM sides of the two pool panels (sweep, map) share: writing what changed of
//! their [`PanelStatus`].

use crate::ui::pool::PanelStatus;

use super::super::dom::{by_id, set_attr, set_disabled, set_text};

/// The elements a pool panel's [`PanelStatus`] is written to.
pub struct StatusIds {
    /// The status line: its text, `data-state` and `data-elapsed-ms`.
    pub status: &'static str,
    /// The Cancel button.
    pub cancel: &'static str,
    /// The buttons enabled while zoomed in (Back, Reset).
    pub back: &'static [&'static str],
    /// The message beside the form.
    pub message: &'static str,
    /// The note of the point set on the live panel.
    pub picked: &'static str,
    /// The form inputs that can be marked invalid, by the panel's name for them; the
    /// element's id is `input_prefix` + name.
    pub inputs: &'static [&'static str],
    /// See `inputs`.
    pub input_prefix: &'static str,
}

/// Write what changed from `old` (None: nothing written yet) to `now`.
pub fn render(ids: &StatusIds, old: Option<&PanelStatus>, now: &PanelStatus) {
    let changed = |f: &dyn Fn(&PanelStatus) -> bool| old.is_none_or(|o| !f(o));
    if changed(&|o| o.text == now.text) {
        set_text(ids.status, &now.text);
    }
    if changed(&|o| o.state == now.state) {
        set_attr(ids.status, "data-state", now.state);
    }
    if let Some(ms) = now
        .elapsed_ms
        .filter(|_| changed(&|o| o.elapsed_ms == now.elapsed_ms))
    {
        set_attr(ids.status, "data-elapsed-ms", &format!("{ms:.0}"));
    }
    if changed(&|o| o.can_cancel == now.can_cancel) {
        set_disabled(ids.cancel, !now.can_cancel);
    }
    if changed(&|o| o.zoom_depth == now.zoom_depth) {
        for b in ids.back {
            set_disabled(b, now.zoom_depth == 0);
        }
    }
    if changed(&|o| o.message == now.message) {
        set_text(ids.message, &now.message);
    }
    if changed(&|o| o.invalid == now.invalid) {
        for name in ids.inputs {
            if let Some(e) = by_id(&format!("{}{name}", ids.input_prefix)) {
                if now.invalid == Some(*name) {
                    let _ = e.set_attribute("aria-invalid", "true");
                } else {
                    let _ = e.remove_attribute("aria-invalid");
                }
            }
        }
    }
    if changed(&|o| o.picked == now.picked) {
        set_text(ids.picked, &now.picked);
    }
}
