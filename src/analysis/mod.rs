//! Analyses over the integrated system, each a small function over plain data: steady state,
//! Poincaré section, spectrum, Lyapunov exponents, classification, shooting, sweeps.

pub mod classify;
#[allow(missing_docs)] // being edited on other branches; documented after the merge
pub mod continuation;
#[allow(missing_docs)] // being edited on other branches; documented after the merge
pub mod engineering;
#[allow(missing_docs)] // being edited on other branches; documented after the merge
pub mod events;
pub mod impact;
#[allow(missing_docs)] // being edited on other branches; documented after the merge
pub mod live;
pub mod lyapunov;
#[allow(missing_docs)] // being edited on other branches; documented after the merge
pub mod map;
pub mod point;
pub mod shooting;
pub mod spectrum;
pub mod steady;
#[allow(missing_docs)] // being edited on other branches; documented after the merge
pub mod sweep;
pub mod window;

pub use classify::Motion;
pub use window::Window;
