//! The virialized halo: R_vir/R_ta and the overdensity Δ_c.
//!
//! Energy conservation from turn-around to virialization and the virial theorem with the Λ
//! term turn [`profiles::TurnaroundEnergies`] and the energies of a virialized profile into
//! R_vir/R_ta (eq:cubic_gen) and Δ_c (eq:delta_c_gen). The crate also gives the standard
//! top-hat Δ_c(z_c) exactly, Bryan & Norman's fit for comparison, overdensities typed by
//! their reference density, and Watson et al.'s mass-function rescaling.
//!
//! ```
//! use profiles::TurnaroundEnergies;
//! use virial::{VirialEnergies, delta_c, radius_ratio};
//! let eds = cosmo::Cosmology::eds();
//! let seed = cosmo::seed_exact(&eds, 0.0).unwrap();
//! let r = radius_ratio(&eds, seed, &TurnaroundEnergies::TOP_HAT, &VirialEnergies::TOP_HAT).unwrap();
//! let d = delta_c(&eds, 0.0, seed, r).unwrap();
//! assert!((d - 18.0 * std::f64::consts::PI.powi(2)).abs() < 1e-8);
//! ```

mod concentration;
mod error;
mod mass_definition;
mod mass_function;
mod overdensity;
mod radius;

pub use concentration::{
    ConcentrationModel, DELTA_COLLAPSE, Diemer19Inputs, Diemer19Params, concentration,
    diemer19_c200c, diemer19_from_inputs, diemer19_g, duffy08,
};
pub use error::VirialError;
pub use mass_definition::{MassDefinition, convert_nfw, nfw_mu};
pub use mass_function::{WATSON_DELTA_RANGE, watson_rescaling};
pub use overdensity::{
    Overdensity, delta_c, delta_c_bryan_norman, delta_c_for_x_ta, delta_c_top_hat,
};
/// Re-exported from `profiles`, its home (kept so that callers of `virial` keep compiling).
pub use profiles::VirialEnergies;
pub use radius::{radius_ratio, radius_ratio_for_binding, radius_ratio_for_zeta, zeta};
