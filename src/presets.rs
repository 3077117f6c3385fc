//! The paper's figures as parameter sets ("presets"), shared by the CLI's `figures` command and
//! the page. Ranges the paper does not state are our reading of its plots, marked "assumed".

use serde::{Deserialize, Serialize};

use crate::analysis::sweep::{Direction, SweepParam};
use crate::model::Controls;

/// How a sweep preset starts each value: the two protocols of a sweep (`SweepSpec::reset`).
///
/// The paper integrates every value "from given initial conditions": a rest start at every
/// value, which is [`Protocol::Reset`]. Where that start lands on one of two coexisting
/// attractors, the diagram jumps at the value where the rest start changes its basin: the
/// paper's "frequency hopping at Ω = 0.906" (Fig. 4; Fig. 5 enlarges it; Fig. 17c is Fig. 4 and
/// 17b, d report the same "jump discontinuity"). A continuation instead follows each branch to
/// its fold (0.903 going down, 1.000 going up), so those figures use `Reset` to be the paper's.
/// The other sweeps (b, ζ_m, F_e, b̄ at fixed Ω) report no jump; they use
/// [`Protocol::Continuation`], what a slow change on a test rig follows, which needs no long
/// transient on stable periodic stretches (its orbits are continued by Newton).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Protocol {
    /// Each value starts from the previous value's final state (periodic orbits by Newton).
    Continuation,
    /// Each value starts from rest, as the paper's integrations do.
    Reset,
}

impl Protocol {
    /// `SweepSpec::reset` for this protocol.
    pub fn reset(&self) -> bool {
        *self == Protocol::Reset
    }

    /// How a caption says it.
    pub fn label(&self) -> &'static str {
        match self {
            Protocol::Continuation => "continuation",
            Protocol::Reset => "rest start at every value, as the paper",
        }
    }
}

/// What a preset shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PresetKind {
    /// A bifurcation diagram + LLE chart over `param` in [from, to].
    Sweep {
        /// The swept parameter.
        param: SweepParam,
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Values per direction.
        points: usize,
        /// Sweep directions drawn.
        directions: Vec<Direction>,
        /// Rest start at every value (the paper's, where its figure shows the jump) or
        /// continuation ([`Protocol`]).
        protocol: Protocol,
    },
    /// Response panels (waveform, phase portrait + Poincaré map, spectrum) at one point.
    Response,
}

/// One figure of the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Preset {
    /// Lower-case figure name: "fig4", "fig7b", "fig10", …
    pub id: String,
    /// One line of what it shows.
    pub caption: String,
    /// Fixed values of the controls (the swept one is overwritten along the sweep).
    pub controls: Controls,
    /// Sweep or response.
    pub kind: PresetKind,
}

/// What a sweep preset sweeps: `param` over [`from`, `to`] at `points` values, going up, by
/// `protocol`.
#[derive(Debug, Clone, Copy)]
struct Swept {
    param: SweepParam,
    from: f64,
    to: f64,
    points: usize,
    protocol: Protocol,
}

/// A sweep preset; its caption ends with its protocol in brackets.
fn sweep(id: &str, caption: &str, controls: Controls, s: Swept) -> Preset {
    Preset {
        id: id.into(),
        caption: format!("{caption} [{}]", s.protocol.label()),
        controls,
        kind: PresetKind::Sweep {
            param: s.param,
            from: s.from,
            to: s.to,
            points: s.points,
            directions: vec![Direction::Up],
            protocol: s.protocol,
        },
    }
}

fn response(id: &str, caption: &str, controls: Controls) -> Preset {
    Preset {
        id: id.into(),
        caption: caption.into(),
        controls,
        kind: PresetKind::Response,
    }
}

fn at(omega: f64) -> Controls {
    Controls {
        omega,
        ..Controls::default()
    }
}

/// A continued sweep of `param` over [`from`, `to`] at `points` values.
fn continued(param: SweepParam, from: f64, to: f64, points: usize) -> Swept {
    Swept {
        param,
        from,
        to,
        points,
        protocol: Protocol::Continuation,
    }
}

/// An Ω sweep over [`from`, `to`] at `points` values from rest at each (the paper's jumps).
fn omega_from_rest(from: f64, to: f64, points: usize) -> Swept {
    Swept {
        param: SweepParam::Omega,
        from,
        to,
        points,
        protocol: Protocol::Reset,
    }
}

/// Every preset, in figure order.
pub fn presets() -> Vec<Preset> {
    let d = Controls::default();
    let mut v = vec![
        sweep(
            "fig4",
            "Fig. 4: Ω sweep, period-doubling, quasi-periodic and crisis routes to chaos",
            d,
            omega_from_rest(0.2, 3.0, 1400),
        ),
        sweep(
            "fig5",
            "Fig. 5: Ω ∈ [1.0, 1.3] enlarged, Hopf bifurcation, quasi-periodic and chaotic windows",
            d,
            omega_from_rest(1.0, 1.3, 600),
        ),
    ];
    for (i, om) in [1.04, 1.055, 1.2, 1.25, 1.27, 1.29].iter().enumerate() {
        let letter = ["a", "b", "j", "k", "l", "o"][i];
        let what = [
            "period-1",
            "quasi-periodic after the Hopf bifurcation",
            "chaotic",
            "chaotic",
            "quasi-periodic",
            "period-1 after the crisis",
        ][i];
        v.push(response(
            &format!("fig6{letter}"),
            &format!("Fig. 6{letter}: Ω = {om} (assumed value), {what}"),
            at(*om),
        ));
    }
    for (letter, om) in [("a", 1.08), ("b", 1.283), ("c", 1.685), ("d", 1.70)] {
        v.push(sweep(
            &format!("fig7{letter}"),
            &format!("Fig. 7{letter}: backlash sweep b ∈ [0, 1.5] (range assumed) at Ω = {om}"),
            at(om),
            continued(SweepParam::B, 0.0, 1.5, 500),
        ));
    }
    for (fig, b, what) in [
        (8, 0.3, "period-1"),
        (9, 0.6, "quasi-periodic"),
        (10, 0.75, "period-8"),
        (11, 0.82, "period-4"),
        (12, 0.87, "transient quasi-periodic"),
        (13, 4.0, "period-1"),
    ] {
        v.push(response(
            &format!("fig{fig}"),
            &format!("Fig. {fig}: response at Ω = 1.283, b = {b}: {what} in the paper"),
            Controls { b, ..at(1.283) },
        ));
    }
    for (letter, om) in [("a", 1.08), ("b", 1.283), ("c", 1.685), ("d", 1.70)] {
        v.push(sweep(
            &format!("fig14{letter}"),
            &format!("Fig. 14{letter}: mesh damping sweep ζ_m ∈ [0.03, 0.17] at Ω = {om}"),
            at(om),
            continued(SweepParam::Zeta, 0.03, 0.17, 400),
        ));
    }
    for (letter, zeta) in [("a", 0.05), ("b", 0.04), ("c", 0.035)] {
        v.push(response(
            &format!("fig15{letter}"),
            &format!("Fig. 15{letter}: response at Ω = 1.08, ζ_m = {zeta} (assumed value)"),
            Controls { zeta, ..at(1.08) },
        ));
    }
    for (letter, om) in [("a", 1.5), ("b", 1.6), ("c", 1.7), ("d", 2.0)] {
        v.push(sweep(
            &format!("fig16{letter}"),
            &format!(
                "Fig. 16{letter}: error fluctuation sweep F_e ∈ [0, 1] (range assumed) at Ω = {om}"
            ),
            at(om),
            continued(SweepParam::Fe, 0.0, 1.0, 400),
        ));
    }
    for (letter, fe) in [("a", 0.0), ("b", 0.2), ("c", 0.5), ("d", 0.8)] {
        let assumed = if letter == "b" {
            " (value assumed)"
        } else {
            ""
        };
        v.push(sweep(
            &format!("fig17{letter}"),
            &format!("Fig. 17{letter}: Ω sweep at F_e = {fe}{assumed}"),
            Controls { fe, ..d },
            omega_from_rest(0.2, 3.0, 700),
        ));
    }
    for (letter, fe) in [("a", 0.0), ("b", 0.2), ("c", 0.5), ("d", 0.8)] {
        v.push(response(
            &format!("fig18{letter}"),
            &format!("Fig. 18{letter}: spectrum at Ω = 0.5, F_e = {fe}"),
            Controls { fe, ..at(0.5) },
        ));
    }
    for (letter, om) in [("a", 0.906), ("b", 1.08), ("c", 1.283), ("d", 1.685)] {
        v.push(sweep(
            &format!("fig19{letter}"),
            &format!("Fig. 19{letter}: bearing clearance sweep b̄ ∈ [0, 3] at Ω = {om}"),
            at(om),
            continued(SweepParam::Bearing, 0.0, 3.0, 300),
        ));
    }
    v
}

/// The preset with this id.
pub fn preset(id: &str) -> Option<Preset> {
    presets().into_iter().find(|p| p.id == id)
}

impl Preset {
    /// The sweep this preset shows (None for a response preset).
    pub fn sweep_spec(&self) -> Option<crate::analysis::sweep::SweepSpec> {
        match &self.kind {
            PresetKind::Sweep {
                param,
                from,
                to,
                points,
                directions,
                protocol,
            } => Some(crate::analysis::sweep::SweepSpec {
                param: *param,
                from: *from,
                to: *to,
                points: *points,
                directions: directions.clone(),
                reset: protocol.reset(),
            }),
            PresetKind::Response => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every sweep preset names its protocol in its caption, and its sweep runs it: the rest
    /// start for the figures showing the paper's jump (4, 5, 17), continuation for the rest.
    #[test]
    fn sweep_presets_run_and_say_their_protocol() {
        let mut sweeps = 0;
        for p in presets() {
            let PresetKind::Sweep { protocol, .. } = &p.kind else {
                assert!(p.sweep_spec().is_none());
                continue;
            };
            sweeps += 1;
            let jump_figure =
                ["fig4", "fig5"].contains(&p.id.as_str()) || p.id.starts_with("fig17");
            let want = if jump_figure {
                Protocol::Reset
            } else {
                Protocol::Continuation
            };
            assert_eq!(*protocol, want, "{}", p.id);
            assert_eq!(
                p.sweep_spec().map(|s| s.reset),
                Some(want.reset()),
                "{}",
                p.id
            );
            assert!(
                p.caption.ends_with(&format!("[{}]", want.label())),
                "{}",
                p.caption
            );
        }
        assert_eq!(sweeps, 2 + 4 + 4 + 4 + 4 + 4);
    }
}
