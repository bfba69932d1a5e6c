//! One error type for the pipeline: an input out of range, or a physics step that failed,
//! each naming the inputs (in run-file terms, `initial.beta = -1`) that made it so.

use std::fmt::Display;

/// An error of the physics crates, as it came.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PhysicsError {
    /// Background cosmology, orbits, seeds.
    #[error(transparent)]
    Cosmo(#[from] cosmo::CosmoError),
    /// Profiles and their energies.
    #[error(transparent)]
    Profile(#[from] profiles::ProfileError),
    /// Spectra, moments and the ν solve.
    #[error(transparent)]
    Peaks(#[from] peaks::PeaksError),
    /// The analytic mapping.
    #[error(transparent)]
    Collapse(#[from] collapse::CollapseError),
    /// The shell code.
    #[error(transparent)]
    Shells(#[from] shellsim::ShellError),
    /// R_vir/R_ta and Δ_c.
    #[error(transparent)]
    Virial(#[from] virial::VirialError),
}

/// Why an evaluation failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input outside its allowed range: `name = value: allowed …`.
    #[error("{name} = {value}: {allowed}")]
    Invalid {
        /// The input, as a dotted run-file key (`initial.beta`).
        name: String,
        /// Its value as given.
        value: String,
        /// What is allowed, in words (`allowed β > 0`).
        allowed: String,
    },
    /// A step of the pipeline failed: `step (inputs): reason`.
    #[error("{step}: {source}")]
    Physics {
        /// The step and the inputs it used, e.g. `ζ (collapse.z_c = 3)`.
        step: String,
        /// The physics crate's error.
        source: PhysicsError,
    },
    /// A realistic halo outside the model's domain or without a self-consistent
    /// concentration.
    #[error(transparent)]
    Halo(#[from] crate::halo::HaloError),
}

impl Error {
    /// An [`Error::Invalid`].
    pub fn invalid(name: &str, value: impl Display, allowed: &str) -> Error {
        Error::Invalid {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// The message without its step (the physics crate's own words), one line.
    pub fn reason(&self) -> String {
        match self {
            Error::Physics { source, .. } => source.to_string().replace('\n', " "),
            other => other.to_string(),
        }
    }
}

/// Wraps a physics error with the step it happened in.
pub(crate) struct Step;

impl Step {
    /// `map_err` adapter: the error of `step`.
    pub(crate) fn at<E: Into<PhysicsError>>(step: impl Into<String>) -> impl FnOnce(E) -> Error {
        let step = step.into();
        move |e| Error::Physics {
            step,
            source: e.into(),
        }
    }
}
