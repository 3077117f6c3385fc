//! Gear geometry -> time-varying mesh stiffness (TVMS) -> Fourier series.
//!
//! The paper's Sect. 2.2: the TVMS of the Table 1 pair by the improved potential-energy
//! method (Ma et al., Ref. \[39\]; root circle below the base circle, real trochoidal
//! transition curve), with Hertzian and Sainsot fillet-foundation terms (Eqs. 11-18),
//! fitted by an eighth-order Fourier series (Eq. 19, Table 2).
//!
//! - [`geometry`]: inputs ([`GearPairGeometry`]), validation, derived radii and angles;
//! - [`tooth`]: the cut tooth profile and its bending/shear/axial compliances (Eqs. 11-13);
//! - [`fillet`]: Sainsot's fillet-foundation term (Eq. 15);
//! - [`mesh`]: single-pair stiffness (Eqs. 14, 16-17) and the total over a period (Eq. 18);
//! - [`fourier`]: the Fourier fit of any order (Eq. 19);
//! - [`iso6336`]: ISO 6336-1's c' and c_γα as a sanity band;
//! - [`compute_tvms`]: all of the above in one call.

pub mod fillet;
pub mod fourier;
pub mod geometry;
pub mod iso6336;
pub mod mesh;
pub mod series;
pub mod tooth;
pub mod tvms;

pub use geometry::{GearPairGeometry, GeometryError, GeometryField, PairGeometry};
pub use series::MeshStiffnessSeries;
pub use tvms::{compute_tvms, TvmsCurve, TvmsReport};
