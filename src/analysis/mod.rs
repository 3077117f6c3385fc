//! Analyses over the integrated system, each a small function over plain data: steady state,
//! Poincaré section, spectrum, Lyapunov exponents, classification, shooting, sweeps, orbit
//! branches by pseudo-arclength continuation, two-parameter bifurcation curves.

pub mod basins;
pub mod branch;
pub mod campbell;
pub mod classify;
pub mod continuation;
pub mod curve;
pub mod design;
pub mod engineering;
pub mod events;
pub mod gear_branch;
pub mod gear_curve;
pub mod impact;
pub mod live;
pub mod lyapunov;
pub mod map;
pub mod point;
pub mod shooting;
pub mod spectrum;
pub mod steady;
pub mod sweep;
pub mod window;

pub use classify::Motion;
pub use window::Window;
