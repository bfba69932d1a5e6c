//! `deltac`: the virialization overdensity Δ_c of a halo under spherical collapse, for any
//! initial peak profile and any virialized profile (Rubin & Loeb).
//!
//! The library owns the pipeline from a cosmology and two profiles to Δ_c; the physics lives
//! in the crates below it (`cosmo`, `profiles`, `peaks`, `collapse`, `shellsim`, `virial`).
//! A [`CollapseContext`] holds what a collapse at z_c needs whatever the profiles (the seed
//! δ̄_i(R_i)/a_i with its z_c, 𝔛_ta, ζ, the no-crossing limit, the top-hat values); an
//! [`Evaluator`] takes a [`Request`] to an [`Outcome`] and shares every intermediate between
//! requests.
//!
//! Stage by stage: a context at (cosmology, z_c, seed), then Δ_c for (initial, final); the
//! result has every quantity of the stage.
//!
//! ```
//! use deltac::{CentralRatio, Cosmology, Evaluator, FinalSpec, InitialSpec, Method, SeedChoice};
//! let eval = Evaluator::new();
//! // 18π² for top-hats in Einstein–de Sitter (eq:delta_c).
//! let eds = eval.context(&Cosmology::eds(), 0.0, SeedChoice::Exact)?;
//! let top_hat = eval.virialize(&eds, &InitialSpec::TopHat, &FinalSpec::TopHat, Method::Auto)?;
//! assert!((top_hat.delta_c.critical / (18.0 * std::f64::consts::PI.powi(2)) - 1.0).abs() < 1e-12);
//! // A power law at the no-crossing limit into an NFW halo, in the paper's ΛCDM.
//! let context = eval.context(&Cosmology::wmap7(), 0.0, SeedChoice::Exact)?;
//! let peak = InitialSpec::PowerLaw { beta: 1.0, central_ratio: CentralRatio::Max };
//! let halo = FinalSpec::Nfw { concentration: 5.0 };
//! let v = eval.virialize(&context, &peak, &halo, Method::Auto)?;
//! assert!(v.delta_c.critical < top_hat.delta_c.critical && v.radius_ratio < 1.0);
//! # Ok::<(), deltac::Error>(())
//! ```
//!
//! [`Evaluator::evaluate`] takes a [`Request`] (method, stage, shell settings, a cancel flag)
//! to an [`Outcome`] with whatever the stage reached; [`InitialSpec::Custom`] and
//! [`FinalSpec::Custom`] take any profile written in Rust.

/// The README's Rust quick start, compiled and run as a doctest so it cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

mod config;
mod context;
pub mod convergence;
mod error;
mod fit;
mod halo;
mod memo;
mod outcome;
mod pipeline;

pub use config::{
    CentralRatio, Concentration, CosmologyOverrides, EINASTO_ALPHA_RANGE, EMBEDDED_SPECTRA,
    FinalSpec, GROWTH_CHOICES, InitialSpec, MAX_CONCENTRATION, MAX_SHELL_CENTRAL_RATIO, Method,
    PeakSpec, Preset, RELATION_NEEDS_PEAK, Smoothing, Solver, SpectrumChoice, Stage, growth_choice,
};
pub use context::{CollapseContext, Seed, TopHatValues};
pub use convergence::{ConvergenceMode, ConvergencePolicy};
pub use error::HaloError;
pub use error::{Error, Field, PhysicsError};
pub use fit::{
    FIT_COEFFICIENTS, FIT_DEGREE, FIT_RANGES, FIT_TERMS, FitRanges, FittedDeltaC, fit_terms,
    fitted_delta_c, peak_height, realistic_delta_c_fit, sigma_slope,
};
pub use halo::{DEFAULT_SMOOTHING_RATIO, HaloRequest, MIN_CONCENTRATION, RealisticHalo};
pub use outcome::{
    ContextValues, DeltaC, HaloValues, MassFunctionRatio, Outcome, PeakQuantities,
    ShellDiagnostics, Virialized,
};
pub use pipeline::{Evaluator, Request};

pub use cosmo::{Cosmology, CosmologyParams};
pub use numerics::Shortest;
pub use peaks::{GrowthChoice, SeedChoice};
pub use shellsim::{CostEstimate, ShellConfig, ShellError, StartRule, StepScheme};

/// 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ: the energies at turn-around in units of the top-hat's.
pub use collapse::TurnaroundEnergies;
/// The analytic x → y mapping of a profile whose shells do not cross (sec. mapping_gen), for
/// callers that draw it.
pub use collapse::{AnalyticCollapse, CollapseError};
pub use virial::{ConcentrationModel, MassDefinition};
