//! The one-dimensional Lagrangian shell code of App. C (sec:simulation): equal-mass shells
//! started from the non-linear theory and followed past shell crossing with a kick–drift–kick
//! leapfrog up to the outer shell's turn-around, where they give the same
//! [`profiles::TurnaroundEnergies`] as the analytic mapping.
//!
//! [`simulate`] runs one configuration ([`ShellConfig`], paper defaults) and returns a
//! [`ShellRun`] with the energies, the diagnostics (energy drift, steps, crossings,
//! reflections) and chosen shell histories; [`simulate_many`] runs a sweep on all cores;
//! [`ShellIntegrator`] exposes the global-step integrator for stepping by hand;
//! [`ShellConfig::softening`] gives the shells a thickness that smooths crossings (App. C,
//! "soften"); [`simulate_with_estimate`] and [`refine`] add companion runs and a Richardson
//! estimate of the converged energies and of the run's error (the `convergence` module).
//!
//! ```
//! use shellsim::{ShellConfig, StartKind, StartRule, simulate};
//! let cosmo = cosmo::Cosmology::with_densities(0.27, 0.73).unwrap();
//! let seed = cosmo::seed_exact(&cosmo, 0.0).unwrap();
//! // Central ratio 3: the inner shells cross before the outer one turns around.
//! let profile = profiles::PowerLaw::new(1.0, 3.0).unwrap();
//! let config = ShellConfig { start: StartRule::Paper, ..ShellConfig::with_resolution(200, 1e-3) };
//! let run = simulate(&cosmo, &profile, seed, &config).unwrap();
//! assert_eq!(run.start.kind, StartKind::Bounce);
//! assert!(run.crossings > 0 && run.energy_within_tolerance());
//! assert!(run.energies.potential > 1.0 && run.energies.kinetic > 0.0);
//! ```

mod block;
mod config;
mod convergence;
mod cost;
mod dynamics;
mod error;
mod initial;
mod integrator;
mod order;
mod run;
mod soften;
mod stepper;
mod sweep;
mod system;
mod vector_units;

pub use config::{ShellConfig, StartRule, StepScheme};
pub use convergence::{
    ConvergenceEstimate, Estimate, EstimatedRun, Orders, RefineOptions, RefineStop, Refined,
    Refinement, Resolution, Sample, companion_configs, refine, refine_with, simulate_with_estimate,
};
pub use cost::{CostEstimate, CostProfile, SPHERE_EXPONENT, expected_cost};
pub use error::ShellError;
pub use initial::{StartKind, StartState, start_kind};
pub use profiles::TurnaroundEnergies;
pub use run::{
    EnergySample, FinalShells, ShellRun, ShellTrack, TrackPoint, simulate, simulate_cancellable,
};
pub use stepper::ShellIntegrator;
pub use sweep::{SweepPoint, simulate_many};
pub use system::CodeEnergies;
