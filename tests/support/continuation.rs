//! One Ω continuation of the paper's pair at the default controls and window, for the tests
//! that check the branches it finds (the Sect. 3.1 jump, the stories' claims).

use hcrg::analysis::sweep::{run_continuation, Direction, SweepParam, SweepPoint, SweepSpec};
use hcrg::analysis::Window;
use hcrg::model::{Controls, GearPairParams};

/// The continuation over Ω ∈ [from, to] at `points` values in `direction` (the state carried,
/// no rest start).
pub fn omega_branch(from: f64, to: f64, points: usize, direction: Direction) -> Vec<SweepPoint> {
    let spec = SweepSpec {
        param: SweepParam::Omega,
        from,
        to,
        points,
        directions: vec![direction],
        reset: false,
    };
    run_continuation(
        &GearPairParams::paper(),
        &Controls::default(),
        &Window::default(),
        &spec.plan(),
        |_| {},
    )
    .unwrap()
}
