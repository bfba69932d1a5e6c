//! One error type for the pipeline: an input out of range, or a physics step that failed,
//! each naming the inputs that made it so. An input is a [`Field`], which each front end
//! names in its caller's words: the CLI by its run-file key (`initial.beta`), the Python
//! package by its argument (`beta`).

use std::fmt::{self, Display};

use numerics::Shortest;

/// An input of an evaluation, whatever front end it came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Field {
    /// A cosmological parameter, by its `cosmo` name (`omega_m`, `omega_lambda`, `h`,
    /// `omega_b`, `sigma8`, `n_s`).
    Cosmology(&'static str),
    /// The collapse redshift z_c.
    CollapseRedshift,
    /// The stage asked for.
    Stage,
    /// A power law's slope β.
    Beta,
    /// A power law's central ratio δ̄_i(0)/δ̄_i(R_i).
    CentralRatio,
    /// A tabulated initial profile.
    InitialTable,
    /// A peak's (or halo's) mass M, M_⊙/h.
    Mass,
    /// A peak's smoothing mass M_f, M_⊙/h.
    SmoothingMass,
    /// A peak's smoothing mass ratio M_f/M.
    SmoothingRatio,
    /// The upper end of the k integrals, h/Mpc.
    KMax,
    /// A halo's concentration c (a number or a relation).
    Concentration,
    /// An Einasto halo's shape α.
    Alpha,
    /// A setting of the shell code, by its `shellsim` name (`count`, `safety_dyn`, …).
    Shells(&'static str),
}

impl Field {
    /// The run-file key of the field (`initial.beta`, `cosmology.omega_m`).
    pub fn run_file_key(self) -> String {
        let key = match self {
            Field::Cosmology(name) => return format!("cosmology.{name}"),
            Field::Shells(name) => return format!("shells.{}", shell_key(name)),
            Field::CollapseRedshift => "collapse.z_c",
            Field::Stage => "collapse.stage",
            Field::Beta => "initial.beta",
            Field::CentralRatio => "initial.central_ratio",
            Field::InitialTable => "initial.file",
            Field::Mass => "initial.mass_msun_h",
            Field::SmoothingMass => "initial.smoothing_mass_msun_h",
            Field::SmoothingRatio => "initial.smoothing_mass_ratio",
            Field::KMax => "initial.k_max_h_mpc",
            Field::Concentration => "final.concentration",
            Field::Alpha => "final.alpha",
        };
        key.to_string()
    }
}

/// The run-file key of a `shellsim::ShellConfig` field (`safety_dyn` is written `safety`).
fn shell_key(name: &str) -> &str {
    match name {
        "safety_dyn" => "safety",
        other => other,
    }
}

impl Display for Field {
    /// The run-file key.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.run_file_key())
    }
}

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
    /// An input outside its allowed range: `field = value: allowed …` (the field by its
    /// run-file key).
    #[error("{field} = {value}: {allowed}")]
    Invalid {
        /// The input.
        field: Field,
        /// Its value as given, numbers in their shortest round-trip form.
        value: String,
        /// What is allowed, in words (`allowed β > 0`).
        allowed: String,
    },
    /// A step of the pipeline failed: `step (inputs): reason` (numbers in their shortest
    /// form, `numerics::shorten_numbers`).
    #[error("{step}: {}", numerics::shorten_numbers(&source.to_string()))]
    Physics {
        /// The step and the inputs it used, e.g. `ζ (collapse.z_c = 3)`.
        step: String,
        /// The physics crate's error.
        source: PhysicsError,
    },
    /// A realistic halo outside the model's domain or without a self-consistent
    /// concentration.
    #[error(transparent)]
    Halo(#[from] HaloError),
    /// The caller's cancel flag ([`crate::Request::cancel`]) was set while a shell
    /// simulation ran.
    #[error("cancelled")]
    Cancelled,
}

impl Error {
    /// An [`Error::Invalid`].
    pub fn invalid(field: Field, value: impl Display, allowed: &str) -> Error {
        Error::Invalid {
            field,
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// The message without its step (the physics crate's own words), one line.
    pub fn reason(&self) -> String {
        match self {
            Error::Physics { source, .. } => {
                numerics::shorten_numbers(&source.to_string()).replace('\n', " ")
            }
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

/// Why a realistic halo has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HaloError {
    /// No concentration in the solve's range ([`crate::MIN_CONCENTRATION`],
    /// [`crate::MAX_CONCENTRATION`]) makes the halo's c_200c the relation's: at the end of
    /// the range the halo's c_200c is still on one side of the relation's (at c = 100 below
    /// it: the peak's energy cannot hold a halo as concentrated as the relation's out to its
    /// whole mass).
    #[error(
        "no self-consistent concentration for M = {} M_⊙/h at z = {} with {} ≤ c ≤ {}: at c = {} the halo's c_200c is {} against the {model} relation's {}",
        Shortest(*mass_msun_h), Shortest(*z), Shortest(*low), Shortest(*high), Shortest(*tried), Shortest(*reached), Shortest(*wanted)
    )]
    NoConcentration {
        /// M, M_⊙/h.
        mass_msun_h: f64,
        /// z.
        z: f64,
        /// The relation.
        model: &'static str,
        /// The solve's range of c.
        low: f64,
        /// Its upper end.
        high: f64,
        /// The end of the range where the sign was checked.
        tried: f64,
        /// The halo's c_200c at that c.
        reached: f64,
        /// The relation's c_200c there.
        wanted: f64,
    },
    /// The halo virializes beyond its turn-around radius.
    #[error(
        "M = {} M_⊙/h at z = {} virializes beyond its turn-around radius (c = {}, R_vir/R_ta = {}): outside the model's domain",
        Shortest(*mass_msun_h), Shortest(*z), Shortest(*concentration), Shortest(*radius_ratio)
    )]
    OutsideTurnaround {
        /// M, M_⊙/h.
        mass_msun_h: f64,
        /// z.
        z: f64,
        /// The self-consistent c.
        concentration: f64,
        /// R_vir/R_ta.
        radius_ratio: f64,
    },
}
