//! The regime map's settings in the URL hash: `mx=omega&mx0=0.2&mx1=3&mnx=200&my=b&my0=0.2`
//! `&my1=6&mny=100` plus, when not the defaults, `md=down` (or `md=both`), `mtr=300&mpe=100`
//! (window), `mc=lle` (colouring) and `mcv=1` (the curves drawn over the map). [`parse`] never
//! fails: a broken map drops with a notice.

use crate::analysis::map::{Axis, MapSpec, Ways};
use crate::analysis::sweep::SweepParam;
use crate::analysis::Window;
use crate::model::Controls;

use super::map_panel::Colour;
use super::url_state::{LINK_SAMPLED_PERIODS, LINK_TRANSIENT_PERIODS};

/// The hash keys of the map; `url_state::from_hash` skips them.
pub const KEYS: [&str; 13] = [
    "mx", "mx0", "mx1", "mnx", "my", "my0", "my1", "mny", "md", "mtr", "mpe", "mc", "mcv",
];

/// Whether `key` is one of the map's.
pub fn is_key(key: &str) -> bool {
    KEYS.contains(&key)
}

/// A map in the link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapLink {
    /// The map.
    pub spec: MapSpec,
    /// Its rows continued up, down or both ways (`spec.direction` is the first).
    pub ways: Ways,
    /// The bifurcation curves drawn over it.
    pub curves: bool,
    /// Its integration window.
    pub window: Window,
    /// The colouring.
    pub colour: Colour,
}

/// The window of `transient` + `sampled` mesh periods as `hcrg map --transient --periods`
/// builds it (waveform periods at most 20, at most the sampled ones), so the page's CSV
/// settings equal the CLI's.
pub fn window(transient: u32, sampled: u32) -> Window {
    Window {
        transient_periods: transient,
        sampled_periods: sampled,
        waveform_periods: Window::default().waveform_periods.min(sampled),
        ..Window::default()
    }
}

/// The hash part (each pair starting with `&`) of a map.
pub fn to_hash(link: &MapLink) -> String {
    let s = &link.spec;
    let mut h = format!(
        "&mx={}&mx0={}&mx1={}&mnx={}&my={}&my0={}&my1={}&mny={}",
        s.x.param.name(),
        s.x.from,
        s.x.to,
        s.x.count,
        s.y.param.name(),
        s.y.from,
        s.y.to,
        s.y.count
    );
    if link.ways != Ways::Up {
        h.push_str(&format!("&md={}", link.ways.name()));
    }
    let d = Window::default();
    if (link.window.transient_periods, link.window.sampled_periods)
        != (d.transient_periods, d.sampled_periods)
    {
        h.push_str(&format!(
            "&mtr={}&mpe={}",
            link.window.transient_periods, link.window.sampled_periods
        ));
    }
    if link.colour != Colour::default() {
        h.push_str(&format!("&mc={}", link.colour.name()));
    }
    if link.curves {
        h.push_str("&mcv=1");
    }
    h
}

/// The map of a hash (with or without `#`), checked against `base`; None without `mx`.
/// Every broken value drops the map (or the colouring) with a notice.
pub fn parse(hash: &str, base: &Controls) -> (Option<MapLink>, Vec<String>) {
    let h = hash.strip_prefix('#').unwrap_or(hash);
    let get = |key: &str| {
        h.split('&')
            .filter_map(|p| p.split_once('='))
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v)
    };
    let mut notices = Vec::new();
    if get("mx").is_none() {
        return (None, notices);
    }
    let link = (|| {
        let param = |k: &str| {
            let v = get(k).unwrap_or("");
            SweepParam::parse_control(v).ok_or(format!("map {k} = “{v}” is not a map parameter"))
        };
        let num = |k: &str| {
            let v = get(k).unwrap_or("");
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or(format!("map {k} = “{v}” is not a number"))
        };
        let count = |k: &str| {
            let v = get(k).unwrap_or("");
            v.parse::<usize>()
                .map_err(|_| format!("map {k} = “{v}” is not a whole number"))
        };
        let window_count = |k: &str, default: u32, range: &crate::model::Range| {
            let Some(v) = get(k) else {
                return Ok(default);
            };
            v.parse::<u32>()
                .ok()
                .filter(|n| range.check_count(*n as usize).is_ok())
                .ok_or(format!("map {k} = “{v}” is outside {range}"))
        };
        let d = Window::default();
        let ways = match get("md") {
            None => Ways::Up,
            Some(v) => Ways::parse(v).ok_or(format!("map md = “{v}” is not up, down or both"))?,
        };
        let spec = MapSpec {
            x: Axis {
                param: param("mx")?,
                from: num("mx0")?,
                to: num("mx1")?,
                count: count("mnx")?,
            },
            y: Axis {
                param: param("my")?,
                from: num("my0")?,
                to: num("my1")?,
                count: count("mny")?,
            },
            direction: ways.directions()[0],
        };
        spec.validate(base).map_err(|e| format!("map {e}"))?;
        let window = window(
            window_count("mtr", d.transient_periods, &LINK_TRANSIENT_PERIODS)?,
            window_count("mpe", d.sampled_periods, &LINK_SAMPLED_PERIODS)?,
        );
        Ok::<_, String>(MapLink {
            spec,
            ways,
            curves: false,
            window,
            colour: Colour::default(),
        })
    })();
    match link {
        Ok(mut l) => {
            if let Some(c) = get("mc") {
                match Colour::parse(c) {
                    Some(c) => l.colour = c,
                    None => {
                        let names: Vec<&str> = Colour::ALL.iter().map(|c| c.name()).collect();
                        notices.push(format!("map mc = “{c}” is not {}", names.join(", ")))
                    }
                }
            }
            match get("mcv") {
                None | Some("0") => {}
                Some("1") => l.curves = true,
                Some(v) => notices.push(format!("map mcv = “{v}” is not 0 or 1")),
            }
            (Some(l), notices)
        }
        Err(m) => {
            notices.push(m);
            (None, notices)
        }
    }
}
