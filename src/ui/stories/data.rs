//! The stories' text and settings as data: `stories.json`, included in the build and parsed
//! once into the `'static` tables the panel and the tests read ([`super::STORIES`]).

use serde::de::{Deserializer, MapAccess, Visitor};
use serde::Deserialize;

use super::{Set, Story};
use crate::model::Control;

/// The stories, as the build includes them.
const JSON: &str = include_str!("stories.json");

/// Every story, parsed from [`JSON`] on first use.
///
/// # Panics
///
/// If the included file does not parse (the tests parse it).
pub(super) fn all() -> &'static [Story] {
    static ALL: std::sync::OnceLock<&'static [Story]> = std::sync::OnceLock::new();
    ALL.get_or_init(|| match parse(JSON) {
        Ok(stories) => stories.leak(),
        Err(e) => panic!("src/ui/stories/stories.json: {e}"),
    })
}

/// Stories from their JSON text (the format of `stories.json`): unknown fields and unknown
/// control keys are errors, not silently dropped. (The derived readers take `'static` text,
/// as the tables they build are kept.)
#[cfg(not(target_arch = "wasm32"))]
fn parse(json: &'static str) -> Result<Vec<Story>, String> {
    serde_json::from_str(json).map_err(|e| e.to_string())
}

/// [`parse`] on the page: the browser's own JSON parser, then the same derived readers through
/// serde-wasm-bindgen (which the page links for its worker messages anyway), so the page
/// carries no JSON parser of its own.
#[cfg(target_arch = "wasm32")]
fn parse(json: &'static str) -> Result<Vec<Story>, String> {
    let value = js_sys::JSON::parse(json).map_err(|e| format!("{e:?}"))?;
    Vec::<Story>::deserialize(serde_wasm_bindgen::Deserializer::from(value))
        .map_err(|e| e.to_string())
}

/// A string of the data, kept for the program's life (the tables are parsed once).
pub(super) fn leak_str<'de, D: Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
    String::deserialize(d).map(|s| &*s.leak())
}

/// A list of the data, kept for the program's life.
pub(super) fn leak_slice<'de, D, T>(d: D) -> Result<&'static [T], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Vec::<T>::deserialize(d).map(|v| &*v.leak())
}

/// A [`Set`] from an object of control keys and values, in order: `{"omega": 1.283, "b": 0.6}`.
pub(super) fn set<'de, D: Deserializer<'de>>(d: D) -> Result<Set, D::Error> {
    struct Pairs;
    impl<'de> Visitor<'de> for Pairs {
        type Value = Vec<(Control, f64)>;

        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an object of control keys and values")
        }

        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut out = Vec::new();
            while let Some((key, v)) = map.next_entry::<String, f64>()? {
                let c = Control::parse(&key).ok_or_else(|| {
                    serde::de::Error::custom(format!("unknown control \"{key}\""))
                })?;
                out.push((c, v));
            }
            Ok(out)
        }
    }
    d.deserialize_map(Pairs).map(|v| &*v.leak())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ui::stories::{Action, Target};

    const STEP: &str = r#"{"text": "t", "action": ACTION, "point_at": {"target": {"element": "urange"}, "label": "l"}, "claims": []}"#;

    fn story(action: &str) -> &'static str {
        format!(
            r#"[{{"id": "x", "title": "X", "steps": [{}]}}]"#,
            STEP.replace("ACTION", action)
        )
        .leak()
    }

    #[test]
    fn a_step_reads_its_settings_in_order() {
        // The file's order, not the keys' (b before omega).
        let s = parse(story(
            r#"{"live": {"set": {"omega": 1.04, "b": 0.6}, "from_rest": false}}"#,
        ))
        .unwrap();
        let step = &s[0].steps[0];
        let set: &[(Control, f64)] = &[(Control::Omega, 1.04), (Control::B, 0.6)];
        assert_eq!(
            step.action,
            Action::Live {
                set,
                from_rest: false,
                hold: None,
            }
        );
        assert_eq!(step.point_at.target, Target::Element("urange"));
        assert_eq!(step.predict, None);
    }

    #[test]
    fn unknown_fields_and_controls_are_refused() {
        let e = parse(story(
            r#"{"live": {"set": {"bearing": 1}, "from_rest": true}}"#,
        ))
        .unwrap_err();
        assert!(e.to_string().contains("unknown control \"bearing\""), "{e}");
        let e = parse(story(
            r#"{"live": {"set": {}, "from_rest": true, "hld": true}}"#,
        ))
        .unwrap_err();
        assert!(e.to_string().contains("unknown field `hld`"), "{e}");
        assert!(parse(story(r#""keep""#)).is_ok());
        assert!(parse(story(r#""jump""#)).is_err());
    }
}
