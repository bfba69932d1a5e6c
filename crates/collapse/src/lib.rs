//! The analytic spherical-collapse mapping from initial to turn-around positions.
//!
//! Given a cosmology, the outer seed δ̄_i(R_i)/a_i (from the collapse redshift) and an initial
//! profile δ̄_i(x)/δ̄_i(R_i) whose shells do not cross before the outer shell turns around, this
//! crate maps each shell's initial coordinate x to its turn-around coordinate y (sec.
//! mapping_eds, sec. mapping_gen) and integrates the state at turn-around into
//! [`TurnaroundEnergies`]. Profiles steeper than the no-crossing limit (eq:t_ta_max) are
//! refused: the shell simulation (`shellsim`) handles them.
//!
//! ```
//! use collapse::turnaround_energies;
//! use profiles::PowerLaw;
//! let cosmo = cosmo::Cosmology::wmap7();
//! let seed = cosmo::seed_exact(&cosmo, 0.0).unwrap();
//! let profile = PowerLaw::new(1.0, 1.479).unwrap();
//! let e = turnaround_energies(&cosmo, &profile, seed).unwrap();
//! assert!(e.kinetic > 0.0 && e.potential > 1.0);
//! ```

mod error;
mod limit;
mod mapping;
pub mod mapping_eds;
mod mapping_gen;
mod turnaround;

pub use error::CollapseError;
pub use limit::{
    LIMIT_MARGIN, at_limit, crosses_before_turnaround, max_central_ratio, max_central_ratio_at,
};
pub use mapping::{Mapping, ShellAtTurnaround};
pub use mapping_eds::{EDS_MAX_CENTRAL_RATIO, EdsMapping};
pub use mapping_gen::GeneralMapping;
/// Re-exported from `profiles`, its home (kept so that callers of `collapse` keep compiling).
pub use profiles::TurnaroundEnergies;
pub use turnaround::{
    AnalyticCollapse, TurnaroundSample, binding_energy, energy_identity, quartic_moment,
    turnaround_energies,
};
