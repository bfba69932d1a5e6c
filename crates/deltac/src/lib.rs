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
//! ```
//! use deltac::{Evaluator, FinalSpec, InitialSpec, CentralRatio, Request};
//! let eval = Evaluator::new();
//! let request = Request::new(
//!     InitialSpec::PowerLaw { beta: 1.0, central_ratio: CentralRatio::Max },
//!     FinalSpec::Nfw { concentration: 5.0 },
//! );
//! let cosmology = cosmo::Cosmology::wmap7();
//! let out = eval.evaluate(&cosmology, 0.0, peaks::SeedChoice::Exact, &request).unwrap();
//! let delta_c = out.delta_c.unwrap();
//! assert!(delta_c.critical > 0.0 && delta_c.mean > delta_c.critical);
//! ```

mod config;
mod context;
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
pub use error::{Error, Field, PhysicsError};
pub use fit::{
    FIT_COEFFICIENTS, FIT_DEGREE, FIT_RANGES, FIT_TERMS, FitRanges, FittedDeltaC, fit_terms,
    fitted_delta_c, peak_height, realistic_delta_c_fit, sigma_slope,
};
pub use halo::{DEFAULT_SMOOTHING_RATIO, HaloError, HaloRequest, MIN_CONCENTRATION, RealisticHalo};
pub use outcome::{
    ContextValues, DeltaC, HaloValues, MassFunctionRatio, Outcome, PeakQuantities, ShellDiagnostics,
};
pub use pipeline::{Evaluator, Request};

pub use cosmo::{Cosmology, CosmologyParams};
pub use numerics::Shortest;
pub use peaks::{GrowthChoice, SeedChoice};
pub use shellsim::{ShellConfig, ShellError, StepScheme};
pub use virial::{ConcentrationModel, MassDefinition};
