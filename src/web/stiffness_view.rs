//! The mesh-stiffness panel's view: it owns the panel's elements (the source's radio buttons,
//! the geometry form's inputs with their labels and message lines, Apply and its message, the
//! read-out, the summary in the panel's header and the TVMS chart), shows what the page's
//! stiffness state and [`crate::ui::stiffness::check_form`] decide and forwards their events.
//!
//! Test contract: `#stiffness-panel[open]`, `#stiff-table2`, `#stiff-geometry`, the inputs of
//! [`crate::ui::stiffness::FIELDS`] (each with its `{id}-msg` and `aria-invalid`),
//! `#geo-apply[disabled]`, `#geo-apply-msg`, `#tvms-readout[data-source][data-contact-ratio]
//! [data-k0][aria-busy]`, `#stiff-summary`, canvas `#tvms`.

use web_sys::{Element, HtmlCanvasElement, HtmlInputElement};

use crate::gear::GearPairGeometry;
use crate::protocol::{StiffnessResult, StiffnessSource};
use crate::ui::stiffness::{geometry_texts, readout_text, FormCheck, FIELDS, N_FIELDS};

use super::app::{listen, with_app};
use super::charts::tvms;
use super::dom::{
    by_id, canvas, document, input, mark_invalid, put_attr, put_disabled, put_text, show_banner,
};

/// One input of the geometry form.
struct Field {
    input: HtmlInputElement,
    /// Its message line (`{id}-msg`).
    message: Element,
}

/// The panel's elements.
pub struct StiffnessView {
    /// The geometry form in [`FIELDS`] order.
    fields: Vec<Field>,
    apply: Element,
    apply_message: Element,
    table2: HtmlInputElement,
    geometry: HtmlInputElement,
    readout: Element,
    summary: Element,
    /// The `<details>` the panel is (its chart is drawn only while open).
    panel: Element,
    canvas: HtmlCanvasElement,
}

impl StiffnessView {
    /// Find the panel's elements, label the inputs from their one definition and forward
    /// their events (each input checked as it is typed); `None` when the page has no such
    /// panel.
    pub fn build() -> Option<Self> {
        let mut fields = Vec::with_capacity(N_FIELDS);
        for f in FIELDS {
            fields.push(Field {
                input: input(f.id)?,
                message: by_id(&format!("{}-msg", f.id))?,
            });
        }
        let view = Self {
            fields,
            apply: by_id("geo-apply")?,
            apply_message: by_id("geo-apply-msg")?,
            table2: input("stiff-table2")?,
            geometry: input("stiff-geometry")?,
            readout: by_id("tvms-readout")?,
            summary: by_id("stiff-summary")?,
            panel: by_id("stiffness-panel")?,
            canvas: canvas("tvms")?,
        };
        for (f, field) in FIELDS.iter().zip(&view.fields) {
            if let Ok(Some(l)) = document().query_selector(&format!("label[for=\"{}\"]", f.id)) {
                l.set_text_content(Some(f.label));
            }
            listen(&field.input, "input", |_| {
                with_app(|app| {
                    app.check_geometry_form();
                })
            });
        }
        listen(&view.apply, "click", |_| {
            with_app(|app| app.apply_geometry_form())
        });
        for (r, table2) in [(&view.table2, true), (&view.geometry, false)] {
            listen(r, "change", move |_| {
                with_app(move |app| {
                    if table2 {
                        app.set_stiffness(StiffnessSource::Table2);
                    } else {
                        app.apply_geometry_form();
                    }
                })
            });
        }
        listen(&view.panel, "toggle", |_| with_app(|app| app.draw_tvms()));
        Some(view)
    }

    /// The inputs' texts in [`FIELDS`] order.
    pub fn form_texts(&self) -> [String; N_FIELDS] {
        std::array::from_fn(|i| self.fields[i].input.value())
    }

    /// Whether the input `id` of the form is empty (an optional one: its value is derived).
    pub fn is_empty(&self, id: &str) -> bool {
        FIELDS
            .iter()
            .zip(&self.fields)
            .find(|(f, _)| f.id == id)
            .is_none_or(|(_, field)| field.input.value().trim().is_empty())
    }

    /// Put `text` into the input `id` of the form.
    pub fn set_field(&self, id: &str, text: &str) {
        if let Some((_, field)) = FIELDS.iter().zip(&self.fields).find(|(f, _)| f.id == id) {
            field.input.set_value(text);
        }
    }

    /// Put a geometry into the inputs.
    pub fn show_geometry(&self, geometry: &GearPairGeometry) {
        for (text, field) in geometry_texts(geometry).iter().zip(&self.fields) {
            field.input.set_value(text);
        }
    }

    /// Show a check of the form: each message beside its input (cleared once right), the
    /// pair's beside Apply (cleared unless a stiffness is `pending`, whose message stays), the
    /// derived values as placeholders, and Apply enabled only while nothing is wrong.
    pub fn show_check(&self, check: &FormCheck, pending: bool) {
        for (((f, field), m), p) in FIELDS
            .iter()
            .zip(&self.fields)
            .zip(&check.messages)
            .zip(&check.placeholders)
        {
            put_text(&field.message, m);
            mark_invalid(&field.input, !m.is_empty());
            if f.optional {
                put_attr(&field.input, "placeholder", p);
            }
        }
        if !check.pair_message.is_empty() {
            put_text(&self.apply_message, &check.pair_message);
        } else if !pending {
            put_text(&self.apply_message, "");
        }
        put_disabled(&self.apply, !check.ok());
    }

    /// The message beside input `id` (empty: the input is right).
    pub fn show_field_message(&self, id: &str, message: &str) {
        match FIELDS.iter().zip(&self.fields).find(|(f, _)| f.id == id) {
            Some((_, field)) => {
                put_text(&field.message, message);
                mark_invalid(&field.input, !message.is_empty());
            }
            // An input of another panel the worker named.
            None => {
                super::dom::set_text(&format!("{id}-msg"), message);
                if let Some(i) = input(id) {
                    mark_invalid(&i, !message.is_empty());
                }
            }
        }
    }

    /// Which source the radio buttons show (the geometry's or Table 2).
    pub fn show_source(&self, geometry: bool) {
        self.geometry.set_checked(geometry);
        self.table2.set_checked(!geometry);
    }

    /// The message beside Apply.
    pub fn apply_message(&self) -> String {
        self.apply_message.text_content().unwrap_or_default()
    }

    /// Write the message beside Apply.
    pub fn show_apply_message(&self, text: &str) {
        put_text(&self.apply_message, text);
    }

    /// Mark the read-out busy (a stiffness is being computed) or not.
    pub fn show_busy(&self, busy: bool) {
        if busy {
            put_attr(&self.readout, "aria-busy", "true");
        } else {
            let _ = self.readout.remove_attribute("aria-busy");
        }
    }

    /// Open the panel (a link's geometry was refused: its message is inside).
    pub fn open(&self) {
        let _ = self.panel.set_attribute("open", "");
    }

    /// Show the stiffness in use: the read-out, the header's summary and the chart.
    pub fn show(&self, r: &StiffnessResult) {
        put_text(&self.readout, &readout_text(r));
        put_attr(&self.readout, "data-source", r.source.label());
        put_attr(
            &self.readout,
            "data-contact-ratio",
            &r.contact_ratio.map(|e| e.to_string()).unwrap_or_default(),
        );
        put_attr(&self.readout, "data-k0", &r.k0_n_per_m.to_string());
        put_text(
            &self.summary,
            &match r.contact_ratio {
                Some(e) => format!("from geometry · ε = {e:.2}"),
                None => "Table 2 (paper)".to_string(),
            },
        );
        self.draw(Some(r));
    }

    /// Draw the curve of `r` (only while the panel is open: a closed canvas has no size).
    pub fn draw(&self, r: Option<&StiffnessResult>) {
        let open = self.panel.has_attribute("open");
        let (Some(r), true) = (r, open) else {
            return;
        };
        if let Err(e) = tvms::draw(
            &self.canvas,
            &r.pinion_angle_deg,
            &r.total_n_per_m,
            &r.fourier_n_per_m,
            &r.pairs_in_contact,
        ) {
            show_banner(&e, true);
        }
    }
}
