//! High-contact-ratio spur gear dynamics: TVMS, backlash and bearing clearances (3-DOF,
//! Eq. 8 of the paper), integrated and analysed. Compiles natively and to wasm32.
//!
//! Layers, each using only those before it: [`gear`] -> [`model`] -> [`integrate`] ->
//! [`analysis`] -> [`protocol`] / [`export`] / [`presets`] -> the page (`web`) and the CLI.
//!
//! # Paper -> code
//!
//! | paper | what | code |
//! |---|---|---|
//! | Eq. 1 | 4-DOF equations of motion | reduced to Eq. 6 in [`model::params`] (no separate code) |
//! | Eq. 2 | relative displacement δ along the LOA | the state's `u = δ / b_c` ([`model::State`]) |
//! | Eq. 3 | STE e(t) = e_0 + e_a sin(ω_m t + φ) | [`model::DimensionlessSystem::error_excitation`] |
//! | Eqs. 4-5 | backlash and bearing dead zones | [`model::clearance`] |
//! | Eq. 6 | 3-DOF equations, m_e, F_m, c_m | [`model::GearPairParams`] (`equivalent_mass_kg`, `mean_mesh_force_n`) |
//! | Eq. 7 | dimensionless scales b_c, τ = ω_n t | [`model::Scales`] |
//! | Eq. 8 | the dimensionless system | [`model::DimensionlessSystem`], [`model::GearSystem`]; its controls [`model::Control`] |
//! | Eqs. 9-10 | dimensionless dead zones f̄_m, f̄_bi | [`model::clearance`] |
//! | Eqs. 11-13 | bending, shear, axial compliances of the tooth | [`gear::tooth`] |
//! | Eq. 14 | Hertzian contact stiffness | [`gear::mesh`] |
//! | Eq. 15 | fillet-foundation stiffness (Sainsot) | [`gear::fillet`] |
//! | Eqs. 16-17 | single-pair mesh stiffness | [`gear::mesh`] |
//! | Eq. 18 | total mesh stiffness over a period | [`gear::mesh`], [`gear::tvms`] |
//! | Eq. 19 | eighth-order Fourier series of the TVMS | [`gear::fourier`], [`gear::MeshStiffnessSeries`] |
//! | Eq. 20 | the series in the dimensionless time | [`model::DimensionlessSystem::relative_stiffness`] |
//! | Table 1 | gear pair parameters | [`model::GearPairParams::paper`] |
//! | Table 2 | Fourier coefficients of the TVMS | [`gear::MeshStiffnessSeries::table2`] |
//! | Fig. 1 | the model | [`model`] |
//! | Figs. 2-3 | tooth profile, TVMS fit | [`gear`], `hcrg tvms` |
//! | Figs. 4-5 | Ω sweeps | presets `fig4`, `fig5` ([`presets::presets`]) |
//! | Fig. 6 | responses at Ω after the Hopf bifurcation | presets `fig6a` … `fig6o` |
//! | Fig. 7 | backlash sweeps | presets `fig7a` … `fig7d` |
//! | Figs. 8-13 | responses at Ω = 1.283 over b | presets `fig8` … `fig13` |
//! | Fig. 14 | mesh damping sweeps | presets `fig14a` … `fig14d` |
//! | Fig. 15 | responses over ζ_m | presets `fig15a` … `fig15c` |
//! | Fig. 16 | error fluctuation sweeps | presets `fig16a` … `fig16d` |
//! | Fig. 17 | Ω sweeps over F_e | presets `fig17a` … `fig17d` |
//! | Fig. 18 | spectra at Ω = 0.5 | presets `fig18a` … `fig18d` |
//! | Fig. 19 | bearing clearance sweeps | presets `fig19a` … `fig19d` |
//!
//! Citations read "Eq. 8" / "Eqs. 11-13" throughout.
#![warn(missing_docs)]

pub mod analysis;
pub mod basins_csv;
pub mod export;
pub mod gear;
pub mod integrate;
pub mod map_csv;
pub mod model;
pub mod presets;
pub mod protocol;
pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod web;
