//! What the regime map's pixels look like: the colourings ([`Colour`]), the motion classes of
//! the legend, the colour maps of λ and K_v with their scales, the legends, and the RGBA bytes
//! of a map as shown ([`rgba`]).

use crate::analysis::map::{coexists, Pixel, Ways};

use super::MapRun;

/// What the pixels' colours show (`#map-colour`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colour {
    /// Motion type: period-1, period-2, higher periods, quasi-periodic, chaotic, diverged.
    #[default]
    Motion,
    /// The largest Lyapunov exponent, a diverging map centred on 0.
    Lle,
    /// Impact regime: no impact, single-sided, double-sided.
    Impact,
    /// The dynamic factor K_v, a sequential map over the shown pixels' range.
    DynamicFactor,
    /// Where the up and down continuations of a map solved both ways end on two attractors
    /// ([`coexists`]); elsewhere the one attractor's motion.
    Coexistence,
}

impl Colour {
    /// All colourings, in the select's order.
    pub const ALL: [Colour; 5] = [
        Colour::Motion,
        Colour::Lle,
        Colour::Impact,
        Colour::DynamicFactor,
        Colour::Coexistence,
    ];

    /// The select's value and the URL's.
    pub fn name(self) -> &'static str {
        match self {
            Colour::Motion => "motion",
            Colour::Lle => "lle",
            Colour::Impact => "impact",
            Colour::DynamicFactor => "kv",
            Colour::Coexistence => "coexistence",
        }
    }

    /// Whether it needs a map solved both ways ([`Ways::Both`]).
    pub fn needs_both_ways(self) -> bool {
        self == Colour::Coexistence
    }

    /// Parse a [`name`](Colour::name).
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }
}

/// The motion classes the map colours (the legend's entries).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionClass {
    /// Period-1.
    Period1,
    /// Period-2.
    Period2,
    /// Period 3 or more.
    Higher,
    /// Quasi-periodic.
    Quasi,
    /// Chaotic.
    Chaotic,
    /// Diverged.
    Diverged,
}

impl MotionClass {
    /// The legend's order.
    pub const ALL: [MotionClass; 6] = [
        MotionClass::Period1,
        MotionClass::Period2,
        MotionClass::Higher,
        MotionClass::Quasi,
        MotionClass::Chaotic,
        MotionClass::Diverged,
    ];

    /// The class of a motion.
    pub fn of(m: crate::analysis::classify::Motion) -> Self {
        use crate::analysis::classify::Motion;
        match m {
            Motion::Periodic(1) => MotionClass::Period1,
            Motion::Periodic(2) => MotionClass::Period2,
            Motion::Periodic(_) => MotionClass::Higher,
            Motion::QuasiPeriodic => MotionClass::Quasi,
            Motion::Chaotic => MotionClass::Chaotic,
            Motion::Diverged | Motion::Invalid => MotionClass::Diverged,
        }
    }

    /// The legend's label.
    pub fn label(self) -> &'static str {
        match self {
            MotionClass::Period1 => "period-1",
            MotionClass::Period2 => "period-2",
            MotionClass::Higher => "period ≥ 3",
            MotionClass::Quasi => "quasi-periodic",
            MotionClass::Chaotic => "chaotic",
            MotionClass::Diverged => "diverged",
        }
    }
}

/// Colour of each motion class (Okabe–Ito, readable by colour-blind viewers; the legend
/// names every class, so colour is never the only cue).
pub fn motion_rgb(c: MotionClass) -> [u8; 3] {
    match c {
        MotionClass::Period1 => [0, 114, 178],
        MotionClass::Period2 => [86, 180, 233],
        MotionClass::Higher => [0, 158, 115],
        MotionClass::Quasi => [240, 228, 66],
        MotionClass::Chaotic => [213, 94, 0],
        MotionClass::Diverged => [40, 40, 40],
    }
}

/// Colour of each impact regime.
pub fn impact_rgb(i: crate::analysis::impact::ImpactRegime) -> [u8; 3] {
    use crate::analysis::impact::ImpactRegime;
    match i {
        ImpactRegime::NoImpact => [0, 114, 178],
        ImpactRegime::SingleSided => [230, 159, 0],
        ImpactRegime::DoubleSided => [204, 121, 167],
    }
}

/// Negative end of the LLE colour map (stable), the centre (λ = 0) and the positive end.
pub const LLE_NEGATIVE: [u8; 3] = [33, 102, 172];
/// λ = 0.
pub const LLE_ZERO: [u8; 3] = [247, 247, 247];
/// Positive end (chaos).
pub const LLE_POSITIVE: [u8; 3] = [178, 24, 43];
/// λ not finite (a diverged pixel).
pub const LLE_NONE: [u8; 3] = [140, 140, 140];

/// The diverging LLE colour at `lle` for a scale of ±`span` (white at 0, clamped at ±span).
pub fn lle_rgb(lle: f64, span: f64) -> [u8; 3] {
    if !lle.is_finite() {
        return LLE_NONE;
    }
    let t = if span > 0.0 {
        (lle / span).clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let end = if t < 0.0 { LLE_NEGATIVE } else { LLE_POSITIVE };
    let a = t.abs();
    let mix =
        |i: usize| (LLE_ZERO[i] as f64 + (end[i] as f64 - LLE_ZERO[i] as f64) * a).round() as u8;
    [mix(0), mix(1), mix(2)]
}

/// The symmetric LLE scale of some pixels: the largest finite |λ| (at least 1e-3).
pub fn lle_span<'a>(pixels: impl IntoIterator<Item = &'a Pixel>) -> f64 {
    pixels
        .into_iter()
        .map(|p| p.lle.abs())
        .filter(|v| v.is_finite())
        .fold(1e-3, f64::max)
}

/// The sequential K_v colour map (viridis), low to high, interpolated linearly.
pub const KV_STOPS: [[u8; 3]; 5] = [
    [68, 1, 84],
    [59, 82, 139],
    [33, 145, 140],
    [94, 201, 98],
    [253, 231, 37],
];
/// A pixel without a dynamic factor (diverged: no settled window).
pub const KV_NONE: [u8; 3] = LLE_NONE;

/// Whether a pixel has a dynamic factor to colour (K_v is 0 for a diverged pixel).
fn has_kv(p: &Pixel) -> bool {
    p.dynamic_factor.is_finite() && p.dynamic_factor > 0.0
}

/// The K_v scale of some pixels: [smallest, largest] K_v (a range of at least 1e-6; [1, 1 + 1e-6]
/// with none).
pub fn kv_scale<'a>(pixels: impl IntoIterator<Item = &'a Pixel>) -> [f64; 2] {
    let [lo, hi] = pixels
        .into_iter()
        .filter(|p| has_kv(p))
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], p| {
            [lo.min(p.dynamic_factor), hi.max(p.dynamic_factor)]
        });
    if lo.is_finite() {
        [lo, hi.max(lo + 1e-6)]
    } else {
        [1.0, 1.0 + 1e-6]
    }
}

/// The sequential colour of K_v `kv` on the scale `[lo, hi]` (clamped; grey without K_v).
pub fn kv_rgb(kv: f64, [lo, hi]: [f64; 2]) -> [u8; 3] {
    if !(kv.is_finite() && kv > 0.0) {
        return KV_NONE;
    }
    let t = ((kv - lo) / (hi - lo)).clamp(0.0, 1.0) * (KV_STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(KV_STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (KV_STOPS[i], KV_STOPS[i + 1]);
    std::array::from_fn(|c| (a[c] as f64 + (b[c] as f64 - a[c] as f64) * f).round() as u8)
}

/// The K_v legend for the scale `[lo, hi]`: each stop of [`KV_STOPS`] with its value, then
/// the no-K_v grey.
pub fn kv_legend([lo, hi]: [f64; 2]) -> Vec<(String, [u8; 3])> {
    let n = KV_STOPS.len() - 1;
    let mut out: Vec<(String, [u8; 3])> = (0..=n)
        .map(|i| {
            let v = lo + (hi - lo) * i as f64 / n as f64;
            (format!("K_v = {v:.3}"), KV_STOPS[i])
        })
        .collect();
    out.push(("no K_v (diverged)".into(), KV_NONE));
    out
}

/// The colour scales of the pixels shown: ±span of λ and the K_v range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// [`lle_span`].
    pub lle: f64,
    /// [`kv_scale`].
    pub kv: [f64; 2],
}

impl Scales {
    /// The scales of `pixels`.
    pub fn of<'a>(pixels: impl IntoIterator<Item = &'a Pixel> + Clone) -> Self {
        Self {
            lle: lle_span(pixels.clone()),
            kv: kv_scale(pixels),
        }
    }
}

/// A pixel where two attractors coexist ([`Colour::Coexistence`]): Okabe–Ito's vermilion
/// and blue are taken by the motion classes, its reddish purple is not.
pub const COEXISTENCE_RGB: [u8; 3] = [204, 121, 167];

/// The legend's label of [`COEXISTENCE_RGB`].
pub const COEXISTENCE_LABEL: &str = "two attractors (up ≠ down)";

/// A pixel's colour under `colour` on the scales `scales` (a one-way pixel: under
/// [`Colour::Coexistence`] its motion's; [`pair_rgb`] for a pixel solved both ways).
pub fn pixel_rgb(p: &Pixel, colour: Colour, scales: &Scales) -> [u8; 3] {
    match colour {
        Colour::Motion | Colour::Coexistence => motion_rgb(MotionClass::of(p.motion)),
        Colour::Lle => lle_rgb(p.lle, scales.lle),
        Colour::Impact => impact_rgb(p.impact),
        Colour::DynamicFactor => {
            if has_kv(p) {
                kv_rgb(p.dynamic_factor, scales.kv)
            } else {
                KV_NONE
            }
        }
    }
}

/// The colour of pixel `up` of a map, `down` the same pixel continued down when the map was
/// solved both ways: under [`Colour::Coexistence`] [`COEXISTENCE_RGB`] where the two are
/// different attractors ([`coexists`]), else `up`'s [`pixel_rgb`].
pub fn pair_rgb(up: &Pixel, down: Option<&Pixel>, colour: Colour, scales: &Scales) -> [u8; 3] {
    match down {
        Some(d) if colour == Colour::Coexistence && coexists(up, d) => COEXISTENCE_RGB,
        _ => pixel_rgb(up, colour, scales),
    }
}

/// Why `colour` cannot show a map over `ways` (None: it can).
pub fn colour_refusal(colour: Colour, ways: Ways) -> Option<String> {
    (colour.needs_both_ways() && ways != Ways::Both).then(|| {
        format!(
            "the {} colouring compares the up and down continuations: solve the map {}",
            colour.name(),
            Ways::Both.label()
        )
    })
}

/// The legend of the discrete colourings: (label, colour).
pub fn legend(colour: Colour) -> Vec<(&'static str, [u8; 3])> {
    use crate::analysis::impact::ImpactRegime;
    match colour {
        Colour::Motion => MotionClass::ALL
            .iter()
            .map(|c| (c.label(), motion_rgb(*c)))
            .collect(),
        Colour::Impact => [
            ImpactRegime::NoImpact,
            ImpactRegime::SingleSided,
            ImpactRegime::DoubleSided,
        ]
        .iter()
        .map(|i| (i.label(), impact_rgb(*i)))
        .collect(),
        Colour::Lle => vec![
            ("λ < 0 (stable)", LLE_NEGATIVE),
            ("λ = 0", LLE_ZERO),
            ("λ > 0 (chaotic)", LLE_POSITIVE),
            ("no λ (diverged)", LLE_NONE),
        ],
        Colour::Coexistence => std::iter::once((COEXISTENCE_LABEL, COEXISTENCE_RGB))
            .chain(legend(Colour::Motion))
            .collect(),
        Colour::DynamicFactor => vec![
            ("lowest K_v", KV_STOPS[0]),
            ("highest K_v", KV_STOPS[KV_STOPS.len() - 1]),
            ("no K_v (diverged)", KV_NONE),
        ],
    }
}

/// The legend of `colour` for the map `run` as shown: [`legend`], with the K_v stops
/// labelled by their values ([`kv_legend`]) on the shown pixels' scale.
pub fn legend_of(colour: Colour, run: Option<&MapRun>) -> Vec<(String, [u8; 3])> {
    match (colour, run) {
        (Colour::DynamicFactor, Some(run)) => kv_legend(run.scales().kv),
        _ => legend(colour)
            .into_iter()
            .map(|(l, c)| (l.to_string(), c))
            .collect(),
    }
}

/// The RGBA bytes of the map as shown (`nx * ny * 4`, top row = largest y, as drawn):
/// each pixel's own colour, a coarse block's, or white where nothing is solved yet (of a map
/// solved both ways: the up pixels', compared with the down ones' by [`pair_rgb`]).
/// Returns the bytes and the pixels drawn.
pub fn rgba(run: &MapRun, colour: Colour) -> (Vec<u8>, usize) {
    let (nx, ny) = (run.spec.x.count, run.spec.y.count);
    let mut shown = Vec::with_capacity(nx * ny);
    let mut down = Vec::with_capacity(nx * ny);
    for row in (0..ny).rev() {
        for col in 0..nx {
            shown.push(run.shown(col, row).map(|(p, _)| p));
            down.push(run.shown_down(col, row));
        }
    }
    let scales = Scales::of(shown.iter().flatten());
    let mut out = Vec::with_capacity(nx * ny * 4);
    let mut drawn = 0;
    for (p, d) in shown.iter().zip(&down) {
        let c = match p {
            Some(p) => {
                drawn += 1;
                pair_rgb(p, d.as_ref(), colour, &scales)
            }
            None => [255, 255, 255],
        };
        out.extend_from_slice(&[c[0], c[1], c[2], 255]);
    }
    (out, drawn)
}
