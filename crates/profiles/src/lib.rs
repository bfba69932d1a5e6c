//! Initial and final density profiles of spherical-collapse halos.
//!
//! An [`InitialProfile`] gives the linear overdensity δ̄_i(x)/δ̄_i(R_i) of the peak that
//! collapses; a [`FinalProfile`] gives the virialized density ϱ(w), mass 𝓜(w) and the
//! energies 𝒰_vir (eq:zeta) and 𝒰^Λ_vir (eq:U_lam_non_dim), by closed form where one exists
//! and by quadrature otherwise.
//!
//! ```
//! use profiles::{FinalProfile, InitialProfile, Nfw, PowerLaw};
//!
//! let initial = PowerLaw::new(3.0, 2f64.powf(2.0 / 3.0))?; // eq:initial_density_profile
//! assert_eq!(initial.shape(1.0), 1.0);
//! let halo = Nfw::new(10.0)?; // eq:varrho_NFW
//! assert!((halo.potential_energy() - 2.0894237990134701).abs() < 1e-14); // eq:u_vir
//! # Ok::<(), profiles::ProfileError>(())
//! ```

// The two interfaces.
mod final_profile;
mod initial;

// Initial profiles δ̄_i(x)/δ̄_i(R_i).
mod power_law;
mod top_hat;

// Final (virialized) profiles ϱ(w).
mod einasto;
mod hernquist;
mod nfw;

// Tables: CSV reading and validation (interpolated with `numerics::MonotoneCubic`).
mod table;
mod tabulated;

// Energies (turn-around and virial), by quadrature, and errors.
mod energies;
mod error;
pub mod quadrature;

pub use einasto::Einasto;
pub use energies::{TurnaroundEnergies, VirialEnergies};
pub use error::ProfileError;
pub use final_profile::FinalProfile;
pub use hernquist::Hernquist;
pub use initial::InitialProfile;
pub use nfw::Nfw;
pub use power_law::PowerLaw;
pub use tabulated::{END_TOLERANCE, MIN_POINTS, TabulatedFinal, TabulatedInitial};
pub use top_hat::{TopHat, TopHatFinal};
