//! Hysteresis maps: each row continued both ways (up from rest at the first x, down from rest
//! at the last), and where the two continuations end on different attractors — where two
//! attractors coexist, as inside the fold interval of an S-shaped resonance curve.
//!
//! Each way is the one-direction map of [`solve_rows`] bit for bit; a pixel coexists when its
//! up and down pixels are two attractors by the rule the basins use
//! ([`same_attractor`](crate::analysis::basins::same_attractor)).

use serde::{Deserialize, Serialize};

use crate::analysis::basins::same_attractor;
use crate::analysis::classify::Motion;
use crate::analysis::sweep::Direction;
use crate::analysis::Window;
use crate::model::{Controls, GearPairParams};

use super::{solve_rows, MapSpec, Pixel};

/// Which continuations a map holds along its rows (`hcrg map --direction`, `#map-dir`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Ways {
    /// Increasing x only.
    #[default]
    Up,
    /// Decreasing x only.
    Down,
    /// Both: every row up and down.
    Both,
}

impl Ways {
    /// Every choice, in the select's order.
    pub const ALL: [Ways; 3] = [Ways::Up, Ways::Down, Ways::Both];

    /// The name on the CLI, in the URL, the select's value and the CSV's `# direction:` line.
    pub fn name(self) -> &'static str {
        match self {
            Ways::Up => "up",
            Ways::Down => "down",
            Ways::Both => "both",
        }
    }

    /// The select's text.
    pub fn label(self) -> &'static str {
        match self {
            Ways::Up => "up in x",
            Ways::Down => "down in x",
            Ways::Both => "both ways",
        }
    }

    /// The way named `name` ([`Self::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|w| w.name() == name)
    }

    /// The one direction of a one-way map.
    pub fn of(direction: Direction) -> Self {
        match direction {
            Direction::Up => Ways::Up,
            Direction::Down => Ways::Down,
        }
    }

    /// The directions solved, in the order they are written (up first).
    pub fn directions(self) -> &'static [Direction] {
        match self {
            Ways::Up => &[Direction::Up],
            Ways::Down => &[Direction::Down],
            Ways::Both => &[Direction::Up, Direction::Down],
        }
    }
}

/// `spec` continued in `direction` (its axes unchanged).
pub fn in_direction(spec: &MapSpec, direction: Direction) -> MapSpec {
    MapSpec { direction, ..*spec }
}

/// Whether pixel (x, y) holds two attractors: its up and down continuations end on different
/// ones by [`same_attractor`] (motion, period and u range). A pixel that gives no pair to
/// solve ([`Motion::Invalid`]) in either way holds none.
pub fn coexists(up: &Pixel, down: &Pixel) -> bool {
    if up.motion == Motion::Invalid || down.motion == Motion::Invalid {
        return false;
    }
    !same_attractor(
        (up.motion, up.u_min, up.u_max),
        (down.motion, down.u_min, down.u_max),
    )
}

/// The rows `rows` of a map solved both ways: ([`solve_rows`] up, [`solve_rows`] down), each
/// pixel exactly its one-direction map's. `progress(row)` is called as each way of a row
/// finishes.
pub fn solve_rows_both(
    params: &GearPairParams,
    base: &Controls,
    spec: &MapSpec,
    window: &Window,
    rows: &[usize],
    progress: impl Fn(usize) + Sync,
) -> Result<[Vec<Vec<Pixel>>; 2], String> {
    let up = solve_rows(
        params,
        base,
        &in_direction(spec, Direction::Up),
        window,
        rows,
        &progress,
    )?;
    let down = solve_rows(
        params,
        base,
        &in_direction(spec, Direction::Down),
        window,
        rows,
        &progress,
    )?;
    Ok([up, down])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::impact::ImpactRegime;

    fn pixel(motion: Motion, u: [f64; 2]) -> Pixel {
        Pixel {
            x: 1.0,
            y: 0.04,
            motion,
            lle: -0.1,
            impact: ImpactRegime::NoImpact,
            u_min: u[0],
            u_max: u[1],
            dynamic_factor: 1.2,
        }
    }

    #[test]
    fn two_period_1_orbits_of_different_amplitude_coexist() {
        let low = pixel(Motion::Periodic(1), [0.6, 1.4]);
        let high = pixel(Motion::Periodic(1), [-0.9, 3.1]);
        assert!(coexists(&low, &high));
        assert!(coexists(&high, &low));
    }

    #[test]
    fn one_attractor_reached_both_ways_does_not_coexist() {
        let a = pixel(Motion::Periodic(1), [0.6, 1.4]);
        let b = pixel(Motion::Periodic(1), [0.6 + 1e-5, 1.4 - 1e-5]);
        assert!(!coexists(&a, &b));
        let c = pixel(Motion::Chaotic, [-1.0, 3.0]);
        let q = pixel(Motion::QuasiPeriodic, [-1.02, 3.01]);
        assert!(!coexists(&c, &q), "chaos and quasi-periodicity as one kind");
        let d = pixel(Motion::Diverged, [f64::NAN; 2]);
        assert!(!coexists(&d, &d));
    }

    #[test]
    fn different_periods_coexist_and_invalid_pixels_never_do() {
        let p1 = pixel(Motion::Periodic(1), [0.6, 1.4]);
        let p2 = pixel(Motion::Periodic(2), [0.6, 1.4]);
        assert!(coexists(&p1, &p2));
        assert!(coexists(&p1, &pixel(Motion::Diverged, [f64::NAN; 2])));
        let bad = pixel(Motion::Invalid, [f64::NAN; 2]);
        assert!(!coexists(&bad, &bad));
        assert!(!coexists(&bad, &p1) && !coexists(&p1, &bad));
    }

    #[test]
    fn ways_name_parse_and_directions() {
        for w in Ways::ALL {
            assert_eq!(Ways::parse(w.name()), Some(w));
        }
        assert_eq!(Ways::parse("sideways"), None);
        assert_eq!(Ways::Both.directions(), [Direction::Up, Direction::Down]);
        assert_eq!(Ways::of(Direction::Down), Ways::Down);
        assert_eq!(Ways::Both.label(), "both ways");
    }
}
