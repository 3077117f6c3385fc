//! The small regime map the map tests share: 6 × 4 pixels over Ω ∈ [0.6, 2.1] and
//! b ∈ [0.5, 4] (the CLI tests' `MAP` flags name the same axes).

use hcrg::analysis::map::{Axis, MapSpec};
use hcrg::analysis::sweep::{Direction, SweepParam};

/// The 6 × 4 Ω × b map, its rows swept in `direction`.
pub fn spec(direction: Direction) -> MapSpec {
    MapSpec {
        x: Axis {
            param: SweepParam::Omega,
            from: 0.6,
            to: 2.1,
            count: 6,
        },
        y: Axis {
            param: SweepParam::B,
            from: 0.5,
            to: 4.0,
            count: 4,
        },
        direction,
    }
}
