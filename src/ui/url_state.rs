//! The page's whole state in the URL hash, so a reload or a shared link restores it.
//!
//! Format: `#omega=1&b=4&zeta=0.04&fe=0.5&bearing1=1&bearing2=1&apart=0&log=1&marks=1` (the
//! controls by their keys, [`Control::key`]; then the keys written only when not their
//! defaults: `view=`, `units=`, `kw=`, …). A control's older alias (`b1=`, `b2=`,
//! [`Control::from_url_key`]) is read as its key, so published links keep working. Parsing never
//! fails: a missing key takes its default silently; a broken or hostile value (not a number,
//! out of range, unknown key, absurd length) takes its default and adds a notice.

use crate::analysis::sweep::{Direction, SweepParam, SweepSpec};
use crate::analysis::Window;
use crate::gear::GearPairGeometry;
use crate::model::limits::{self, PAGE_SWEEP_POINTS, POWER_KW};
use crate::model::units::power_kw_of;
use crate::model::GearPairParams;
use crate::model::Range;
use crate::model::{Control, Controls};
use crate::protocol::StiffnessSource;

use crate::model::units::Units;
use crate::ui::controls::{fmt_value, percent_decode, quoted, range_message};
use crate::ui::kv::KvAxis;
use crate::ui::stories::{self, StoryLink};
use crate::ui::units::WaveQuantity;

/// Everything the page shows, apart from results.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageState {
    /// The six controls of Eq. 8.
    pub controls: Controls,
    /// b̄₁ and b̄₂ set apart (otherwise b̄₂ follows b̄₁).
    pub apart: bool,
    /// Spectrum amplitude on a log scale.
    pub log_spectrum: bool,
    /// Mark the mesh-frequency multiples k Ω on the spectrum.
    pub mesh_marks: bool,
    /// Standard view or projector mode (`view=projector`, for a lecture hall's screen).
    pub view: View,
    /// The paper's dimensionless quantities or physical ones on every chart, the read-out
    /// and the CSV files (`units=physical`; the default is not written).
    pub units: Units,
    /// The waveform shows u(τ) or F_d(t) (`waveform=force`; the default is not written).
    pub wave: WaveQuantity,
    /// The K_v chart's x axis (`kvx=rpm`; not written when it is the units' own, Ω or rpm).
    pub kv_axis: KvAxis,
    /// The ISO accuracy grade of the K_v chart's curve (`grade=9`; the default is not written).
    pub iso_grade: u8,
    /// Input power P, kW (`kw=100`; the paper's 200 kW is not written), within
    /// [`crate::model::limits::POWER_KW`]. Under the paper's constant-power model it is the
    /// load's state: a changed Ω keeps it and changes the pinion torque.
    pub power_kw: f64,
}

/// The paper's input power, kW (Table 1's 200 kW, from [`GearPairParams::paper`]).
pub fn paper_power_kw() -> f64 {
    power_kw_of(&GearPairParams::paper())
}

/// How the page is drawn: for a screen at arm's length, or for a projector (high contrast,
/// large text, thick lines and dots). In the link as `view=projector`; the standard view is
/// not written, so links without it read the same as before.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum View {
    /// The standard view.
    #[default]
    Standard,
    /// Projector mode.
    Projector,
}

impl View {
    /// The link's word for the view.
    pub fn key(self) -> &'static str {
        match self {
            View::Standard => "standard",
            View::Projector => "projector",
        }
    }

    /// The view a link's word names.
    pub fn parse(s: &str) -> Option<Self> {
        [View::Standard, View::Projector]
            .into_iter()
            .find(|v| v.key() == s)
    }
}

impl Default for PageState {
    fn default() -> Self {
        Self {
            controls: Controls::default(),
            apart: false,
            log_spectrum: false,
            mesh_marks: true,
            view: View::Standard,
            units: Units::Dimensionless,
            wave: WaveQuantity::Deflection,
            kv_axis: KvAxis::Omega,
            iso_grade: crate::gear::iso6336::DEFAULT_GRADE,
            power_kw: paper_power_kw(),
        }
    }
}

/// Everything the link holds, parsed once: the live panel, the sweep and preset, the mesh
/// stiffness.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Link {
    /// Controls and display options.
    pub page: PageState,
    /// The sweep and the paper figure.
    pub extras: Extras,
    /// Table 2 or a gear geometry.
    pub stiffness: StiffnessSource,
    /// The guided tour's story and step (`story=jump&step=3`), if one is open.
    pub story: Option<StoryLink>,
}

impl Link {
    /// Parse a hash (with or without its `#`). Never fails: every value that fell back to
    /// its default adds a notice (see [`notice`]).
    pub fn parse(hash: &str) -> (Self, Vec<String>) {
        let (page, mut notices) = from_hash(hash);
        let (extras, more) = extras_from_hash(hash, &page.controls);
        notices.extend(more);
        let (stiffness, more) = stiffness_from_hash(hash);
        notices.extend(more);
        let (story, more) = story_from_hash(hash);
        notices.extend(more);
        (
            Self {
                page,
                extras,
                stiffness,
                story,
            },
            notices,
        )
    }

    /// The hash (with its `#`) that [`Link::parse`] reads back to this link.
    pub fn to_hash(&self) -> String {
        to_hash_with(&self.page, &self.extras)
            + &stiffness_to_hash(&self.stiffness)
            + &stories::to_hash(self.story.as_ref())
    }
}

/// Transient periods a link may ask for: at most a tenth of the library's bound
/// (`model::limits::TRANSIENT_PERIODS`), so a shared link cannot start hours of work in a
/// visitor's tab.
pub const LINK_TRANSIENT_PERIODS: Range =
    Range::counts(0, limits::TRANSIENT_PERIODS.high as usize / 10);

/// Sampled periods a link may ask for: from the CLI's floor
/// (`model::limits::CLI_MIN_SAMPLED_PERIODS`, enough repeats for the period-n detection) to the
/// library's ceiling (`model::limits::SAMPLED_PERIODS`).
pub const LINK_SAMPLED_PERIODS: Range = Range::counts(
    limits::CLI_MIN_SAMPLED_PERIODS,
    limits::SAMPLED_PERIODS.high as usize,
);

/// Longer hashes are not parsed at all.
pub const MAX_HASH_LEN: usize = 512;

/// The hash (with its leading `#`) of a state.
pub fn to_hash(s: &PageState) -> String {
    let mut parts: Vec<String> = Control::ALL
        .into_iter()
        .map(|c| {
            let text = link_value(s.controls.get(c), |x| c.check(x).is_ok());
            format!("{}={text}", c.key())
        })
        .collect();
    parts.push(format!("apart={}", u8::from(s.apart)));
    parts.push(format!("log={}", u8::from(s.log_spectrum)));
    parts.push(format!("marks={}", u8::from(s.mesh_marks)));
    if s.view != View::Standard {
        parts.push(format!("view={}", s.view.key()));
    }
    if s.units != Units::Dimensionless {
        parts.push(format!("units={}", s.units.key()));
    }
    if s.wave != WaveQuantity::Deflection {
        parts.push(format!("waveform={}", s.wave.key()));
    }
    if s.kv_axis != KvAxis::of_units(s.units) {
        parts.push(format!("kvx={}", s.kv_axis.key()));
    }
    if s.iso_grade != crate::gear::iso6336::DEFAULT_GRADE {
        parts.push(format!("grade={}", s.iso_grade));
    }
    if s.power_kw != paper_power_kw() && POWER_KW.contains(s.power_kw) {
        // Exact (Rust's shortest round trip): a power from a typed torque reads back the same.
        parts.push(format!("kw={}", s.power_kw));
    }
    format!("#{}", parts.join("&"))
}

/// A value as the link writes it: rounded ([`fmt_value`]) unless the rounded value would not
/// be `valid` (a tiny Ω rounds to the excluded 0), then exact (Rust's shortest round trip).
fn link_value(v: f64, valid: impl Fn(f64) -> bool) -> String {
    let rounded = fmt_value(v);
    match rounded.parse::<f64>() {
        Ok(x) if valid(x) => rounded,
        _ => format!("{v}"),
    }
}

/// What a notice quotes of a link's key or value: decoded and shortened
/// ([`crate::ui::controls::quoted`], at most `QUOTE_MAX_CHARS` characters).
pub(crate) fn shown(s: &str) -> String {
    quoted(s)
}

/// The `key=value` pairs of a hash (without its `#`), each side percent-decoded (a browser
/// escapes what a link's author typed: `%CE%A9` is Ω, `1%2E5` is 1.5). A pair without `=` has
/// an empty value.
fn pairs(h: &str) -> impl Iterator<Item = (String, String)> + '_ {
    h.split('&').filter(|p| !p.is_empty()).map(|pair| {
        let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
        (percent_decode(k), percent_decode(v))
    })
}

/// The value of the first `key=…` of a hash, decoded.
pub(crate) fn value_of(h: &str, key: &str) -> Option<String> {
    pairs(h).find(|(k, _)| k == key).map(|(_, v)| v)
}

fn parse_flag(v: &str) -> Option<bool> {
    match v {
        "1" | "true" | "on" => Some(true),
        "0" | "false" | "off" => Some(false),
        _ => None,
    }
}

/// Parse a hash (with or without the leading `#`). Returns the state and the notices for
/// every value that fell back to its default.
pub fn from_hash(hash: &str) -> (PageState, Vec<String>) {
    let mut state = PageState::default();
    let mut notices = Vec::new();
    let h = hash.strip_prefix('#').unwrap_or(hash);
    if h.is_empty() {
        return (state, notices);
    }
    if h.len() > MAX_HASH_LEN {
        notices.push(format!(
            "the link's settings are too long ({} characters) and were ignored",
            h.len()
        ));
        return (state, notices);
    }
    let mut b2_given = false;
    let mut kvx_given = false;
    for (k, v) in pairs(h) {
        let (k, v) = (k.as_str(), v.as_str());
        if let Some(c) = Control::from_url_key(k) {
            let parsed = v
                .parse::<f64>()
                .map_err(|_| format!("{k} = “{}” is not a number", shown(v)))
                .and_then(|x| c.check(x).map_err(|e| range_message(&e)));
            match parsed {
                Ok(x) => {
                    state.controls.set(c, x);
                    b2_given |= c == Control::Bearing2;
                }
                Err(m) => notices.push(m),
            }
        } else if let Some(slot) = match k {
            "apart" => Some(&mut state.apart),
            "log" => Some(&mut state.log_spectrum),
            "marks" => Some(&mut state.mesh_marks),
            _ => None,
        } {
            match parse_flag(v) {
                Some(f) => *slot = f,
                None => notices.push(format!("{k} = “{}” is not 0 or 1", shown(v))),
            }
        } else if k == "view" {
            match View::parse(v) {
                Some(view) => state.view = view,
                None => notices.push(format!(
                    "view = “{}” is not standard or projector",
                    shown(v)
                )),
            }
        } else if k == "units" {
            match Units::from_key(v) {
                Some(u) => state.units = u,
                None => notices.push(format!(
                    "units = “{}” is not dimensionless or physical",
                    shown(v)
                )),
            }
        } else if k == "waveform" {
            match WaveQuantity::from_key(v) {
                Some(w) => state.wave = w,
                None => notices.push(format!("waveform = “{}” is not u or force", shown(v))),
            }
        } else if k == "kvx" {
            match KvAxis::from_key(v) {
                Some(a) => {
                    state.kv_axis = a;
                    kvx_given = true;
                }
                None => notices.push(format!("kvx = “{}” is not omega or rpm", shown(v))),
            }
        } else if k == "grade" {
            match super::kv::parse_grade(v) {
                Ok(g) => state.iso_grade = g,
                Err(e) => notices.push(format!("grade = “{}”: {e}", shown(v))),
            }
        } else if k == "kw" {
            match super::oppoint::parse_power(v) {
                Ok(kw) => state.power_kw = kw,
                Err(e) => notices.push(format!("kw = “{}”: {e}", shown(v))),
            }
        } else if !EXTRA_KEYS.contains(&k)
            && !STIFF_KEYS.contains(&k)
            && !super::map_link::is_key(k)
            && !stories::KEYS.contains(&k)
            && !super::branch_panel::LINK_KEYS.contains(&k)
            && !super::basins_panel::LINK_KEYS.contains(&k)
        {
            notices.push(format!("unknown setting “{}”", shown(k)));
        }
    }
    if !kvx_given {
        state.kv_axis = KvAxis::of_units(state.units);
    }
    if !state.apart {
        if b2_given && state.controls.bearing2 != state.controls.bearing1 {
            state.apart = true;
        } else {
            let b1 = state.controls.bearing1;
            state.controls.set_linked(Control::Bearing1, b1, false);
        }
    }
    (state, notices)
}

/// The notice shown on the page for the fallbacks of [`from_hash`].
pub fn notice(notices: &[String]) -> String {
    if notices.is_empty() {
        String::new()
    } else {
        format!(
            "Some settings in the link were not valid and use their defaults: {}.",
            notices.join("; ")
        )
    }
}

/// Hash keys of the sweep and the preset ([`extras_from_hash`]); [`from_hash`] skips them.
pub const EXTRA_KEYS: [&str; 9] = ["sp", "sf", "st", "sn", "sd", "sr", "tr", "pe", "preset"];

/// A sweep in the link: `sp=omega&sf=0.2&st=3&sn=1400&sd=up` plus, when not the defaults,
/// the window `tr=300&pe=100` (transient and sampled mesh periods).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepLink {
    /// The sweep (its un-zoomed range).
    pub spec: SweepSpec,
    /// Transient mesh periods of every column.
    pub transient: u32,
    /// Sampled mesh periods of every column.
    pub periods: u32,
}

impl SweepLink {
    /// The integration window of this sweep (the page's defaults otherwise).
    pub fn window(&self) -> Window {
        Window {
            transient_periods: self.transient,
            sampled_periods: self.periods,
            ..Window::default()
        }
    }
}

/// What the link holds besides the controls.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Extras {
    /// The sweep, if the link has one.
    pub sweep: Option<SweepLink>,
    /// The paper figure the page shows (`preset=fig4`).
    pub preset: Option<String>,
}

/// The hash of a state plus its sweep and preset.
pub fn to_hash_with(s: &PageState, extras: &Extras) -> String {
    let mut h = to_hash(s);
    if let Some(l) = &extras.sweep {
        let d = Window::default();
        let valid = |spec: SweepSpec| spec.validate(&s.controls).is_ok();
        h += &format!(
            "&sp={}&sf={}&st={}&sn={}&sd={}",
            l.spec.param.name(),
            link_value(l.spec.from, |x| valid(SweepSpec {
                from: x,
                ..l.spec.clone()
            })),
            link_value(l.spec.to, |x| valid(SweepSpec {
                to: x,
                ..l.spec.clone()
            })),
            l.spec.points,
            crate::ui::sweep::directions_name(&l.spec.directions)
        );
        if l.spec.reset {
            h += "&sr=1";
        }
        if l.transient != d.transient_periods || l.periods != d.sampled_periods {
            h += &format!("&tr={}&pe={}", l.transient, l.periods);
        }
    }
    if let Some(p) = &extras.preset {
        h += &format!("&preset={p}");
    }
    h
}

/// The sweep and preset of a hash, checked against `base` (the controls of the same hash).
/// Broken values drop the sweep with a notice; parsing never fails.
pub fn extras_from_hash(hash: &str, base: &Controls) -> (Extras, Vec<String>) {
    let mut notices = Vec::new();
    let mut extras = Extras::default();
    let h = hash.strip_prefix('#').unwrap_or(hash);
    if h.len() > MAX_HASH_LEN {
        return (extras, notices);
    }
    let get = |key: &str| value_of(h, key);
    if let Some(p) = get("preset") {
        if crate::presets::preset(&p).is_some() {
            extras.preset = Some(p);
        } else {
            notices.push(format!("unknown figure “{}”", shown(&p)));
        }
    }
    let Some(sp) = get("sp") else {
        return (extras, notices);
    };
    let Some(param) = SweepParam::parse_control(&sp) else {
        notices.push(format!("sweep parameter “{}” is unknown", shown(&sp)));
        return (extras, notices);
    };
    let slider = crate::ui::controls::spec(param.controls()[0]);
    let spec_range = (slider.min, slider.max);
    let num = |key: &str, default: f64, notices: &mut Vec<String>| match get(key) {
        None => default,
        Some(v) => v.parse::<f64>().unwrap_or_else(|_| {
            notices.push(format!("{key} = “{}” is not a number", shown(&v)));
            f64::NAN
        }),
    };
    let from = num("sf", spec_range.0.max(0.01), &mut notices);
    let to = num("st", spec_range.1, &mut notices);
    let points = num("sn", 200.0, &mut notices);
    let transient = num(
        "tr",
        Window::default().transient_periods as f64,
        &mut notices,
    );
    let periods = num("pe", Window::default().sampled_periods as f64, &mut notices);
    let directions = match get("sd").map(|d| crate::ui::sweep::parse_directions(&d)) {
        None => vec![Direction::Up],
        Some(Some(d)) => d,
        Some(None) => {
            notices.push("sd must be up, down or both".into());
            return (extras, notices);
        }
    };
    let reset = match get("sr").as_deref() {
        None | Some("0") => false,
        Some("1") => true,
        Some(other) => {
            notices.push(format!(
                "sr (rest start at every value) must be 0 or 1, got “{}”",
                shown(other)
            ));
            return (extras, notices);
        }
    };
    let whole = |x: f64, r: Range| x.fract() == 0.0 && r.contains(x);
    if !whole(points, PAGE_SWEEP_POINTS) {
        notices.push(format!(
            "sn (sweep points) must be a whole number in {PAGE_SWEEP_POINTS}"
        ));
        return (extras, notices);
    }
    if !whole(transient, LINK_TRANSIENT_PERIODS) || !whole(periods, LINK_SAMPLED_PERIODS) {
        notices.push(format!(
            "tr must be in {LINK_TRANSIENT_PERIODS} and pe in {LINK_SAMPLED_PERIODS} periods"
        ));
        return (extras, notices);
    }
    let spec = match crate::ui::sweep::page_spec(param, (from, to), points, directions, reset, base)
    {
        Ok(spec) => spec,
        Err(e) => {
            notices.push(format!("sweep {}: {}", e.field, e.message));
            return (extras, notices);
        }
    };
    extras.sweep = Some(SweepLink {
        spec,
        transient: transient as u32,
        periods: periods as u32,
    });
    (extras, notices)
}

/// Hash keys of the mesh stiffness ([`stiffness_from_hash`]); [`from_hash`] skips them.
/// Defined with the geometry inputs in [`crate::ui::stiffness::FIELDS`].
pub use crate::ui::stiffness::STIFF_KEYS;

/// The geometry's fields as shown on the page and in the hash ([`crate::ui::stiffness`]).
pub use crate::ui::stiffness::geometry_fields;

/// The hash suffix of a stiffness choice (empty for Table 2).
pub fn stiffness_to_hash(source: &StiffnessSource) -> String {
    match source {
        StiffnessSource::Table2 => String::new(),
        StiffnessSource::Geometry { geometry } => {
            let mut s = String::from("&stiff=geometry");
            for (f, v) in crate::ui::stiffness::FIELDS
                .iter()
                .zip(geometry_fields(geometry))
            {
                if let Some(v) = v {
                    s += &format!("&{}={}", f.key, fmt_value(v));
                }
            }
            s
        }
    }
}

/// The stiffness choice of a hash: Table 2 unless `stiff=geometry`; a broken geometry
/// value takes its Table 1 default with a notice. Parsing never fails.
pub fn stiffness_from_hash(hash: &str) -> (StiffnessSource, Vec<String>) {
    let mut notices = Vec::new();
    let h = hash.strip_prefix('#').unwrap_or(hash);
    if h.len() > MAX_HASH_LEN {
        return (StiffnessSource::Table2, notices);
    }
    let get = |key: &str| value_of(h, key);
    match get("stiff").as_deref() {
        None | Some("table2") => return (StiffnessSource::Table2, notices),
        Some("geometry") => {}
        Some(other) => {
            notices.push(format!(
                "stiff = “{}” is not table2 or geometry",
                shown(other)
            ));
            return (StiffnessSource::Table2, notices);
        }
    }
    use crate::ui::stiffness::{parse_input, FIELDS, N_FIELDS};
    let defaults = geometry_fields(&GearPairGeometry::table1());
    let mut values = [None; N_FIELDS];
    for ((slot, f), default) in values.iter_mut().zip(FIELDS.iter()).zip(defaults) {
        *slot = match get(f.key) {
            None => default,
            Some(text) => parse_input(f, &text).unwrap_or_else(|m| {
                notices.push(m);
                default
            }),
        };
    }
    (
        StiffnessSource::Geometry {
            geometry: crate::ui::stiffness::geometry_from_fields(&values),
        },
        notices,
    )
}

/// The story and step of a hash (`story=jump&step=3`, [`stories::link_of`]): an unknown story
/// is dropped and a step out of range clamped, each with a notice. Parsing never fails.
pub fn story_from_hash(hash: &str) -> (Option<StoryLink>, Vec<String>) {
    let h = hash.strip_prefix('#').unwrap_or(hash);
    if h.len() > MAX_HASH_LEN {
        return (None, Vec::new());
    }
    stories::link_of(
        value_of(h, "story").as_deref(),
        value_of(h, "step").as_deref(),
    )
}

/// How long the page state must stay still before a stream of changes (a slider drag) is
/// written to the URL hash. `history.replaceState` cost 5–45 ms of the main thread per call in
/// a 4×-throttled drag (a slow laptop), so a drag writes nothing until it pauses.
pub const HASH_SETTLE_MS: f64 = 200.0;

/// The URL hash's trailing debounce ([`HASH_SETTLE_MS`]): one timer at a time, re-armed while
/// the state keeps changing; the hash is written once, when it has been still long enough.
#[derive(Debug, Default, Clone, Copy)]
pub struct HashSettle {
    last_change_ms: Option<f64>,
    armed: bool,
}

/// What the page does when the hash's timer fires ([`HashSettle::fire`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Settled {
    /// The state has been still: write the hash now.
    Write,
    /// It changed since: arm the timer again for this many ms.
    Wait(f64),
}

impl HashSettle {
    /// The state changed at `now_ms`: the delay to arm a timer with, or `None` if one is armed.
    pub fn change(&mut self, now_ms: f64) -> Option<f64> {
        self.last_change_ms = Some(now_ms);
        if self.armed {
            return None;
        }
        self.armed = true;
        Some(HASH_SETTLE_MS)
    }

    /// The timer fired at `now_ms`.
    pub fn fire(&mut self, now_ms: f64) -> Settled {
        let due = self.last_change_ms.map_or(now_ms, |t| t + HASH_SETTLE_MS);
        // A timer may run a fraction of a millisecond before the page clock's due time.
        if due - now_ms > 1.0 {
            Settled::Wait(due - now_ms)
        } else {
            self.armed = false;
            self.last_change_ms = None;
            Settled::Write
        }
    }
}
