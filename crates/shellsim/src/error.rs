//! The crate's error type, [`ShellError`].

use thiserror::Error;

/// Everything that can go wrong in `shellsim`; each variant names the situation and carries
/// the numbers that caused it.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ShellError {
    /// The caller's cancel flag was set ([`crate::simulate_cancellable`]).
    #[error("cancelled")]
    Cancelled,
    /// A configuration value is outside its allowed range.
    #[error("invalid shell-code setting `{name}` = {value}: allowed {allowed}")]
    InvalidConfig {
        /// Name of the [`crate::ShellConfig`] field.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A recorded shell index is not one of the N shells.
    #[error("recorded shell index {index} is not below the shell count {count}")]
    RecordedShellOutOfRange {
        /// The requested shell index.
        index: usize,
        /// The number of shells N.
        count: usize,
    },
    /// The paper's start time t₀ (eq:t0_in with eq:t0_out) does not exist: the innermost shell
    /// is still outside the inner sphere when the outer shell turns around.
    #[error(
        "no start time t0: the innermost shell (x = {x_inner}) is at X = {radius_at_turnaround} > R_in = {sphere_radius} when the outer shell turns around (no crossing before turn-around; use an early start)"
    )]
    NoCrossingStart {
        /// Initial coordinate x of the innermost shell, N^{-1/3} (eq:initial_z).
        x_inner: f64,
        /// Its radius at the outer turn-around (or at its own collapse), units of 𝔛.
        radius_at_turnaround: f64,
        /// R_in, the inner sphere in units of 𝔛.
        sphere_radius: f64,
    },
    /// The paper's start time t₀ does not exist because the innermost shell turns around
    /// inside the inner sphere (its turn-around radius x_0·𝔵_TA ≤ R_in): more shells or a
    /// smaller [`crate::ShellConfig::inner_radius`] give one, an early start runs anyway.
    #[error(
        "no start time t0: the innermost shell (x = {x_inner}) turns around at X = {turnaround_radius}, inside the inner sphere R_in = {sphere_radius} (use a smaller inner_radius or an early start)"
    )]
    TurnsAroundInsideSphere {
        /// Initial coordinate x of the innermost shell, N^{-1/3} (eq:initial_z).
        x_inner: f64,
        /// Its turn-around radius, units of 𝔛.
        turnaround_radius: f64,
        /// R_in, the inner sphere in units of 𝔛.
        sphere_radius: f64,
    },
    /// The requested start time lies outside the window where the non-linear theory holds.
    #[error(
        "no valid start at H0·t = {h0_t}: {reason} (valid: before the outer turn-around H0·t_ta = {turnaround_time} and before the innermost shell reaches the inner sphere)"
    )]
    InvalidStart {
        /// The start time H0·t that was asked for.
        h0_t: f64,
        /// The outer shell's turn-around time H0·t_ta.
        turnaround_time: f64,
        /// What is wrong there, in words.
        reason: String,
    },
    /// The initial profile gives shells that already crossed at the start (non-monotone
    /// mapping), so the non-linear theory cannot set the initial state.
    #[error(
        "shells {inner} and {outer} are out of radius order at the start ({r_inner} > {r_outer}): the profile's shells crossed before the start time"
    )]
    CrossedAtStart {
        /// Index of the inner shell.
        inner: usize,
        /// Index of the outer shell.
        outer: usize,
        /// Radius r̃ of the inner shell.
        r_inner: f64,
        /// Radius r̃ of the outer shell.
        r_outer: f64,
    },
    /// The profile's shape is not a finite number ≥ 1 somewhere (the seed of a shell must
    /// exceed the outer one's for a collapsing, inside-out profile).
    #[error("initial profile shape({x}) = {shape} is not finite and positive")]
    BadProfile {
        /// Initial coordinate x.
        x: f64,
        /// The profile's value there.
        shape: f64,
    },
    /// The integration produced non-finite turn-around energies (a step criterion that
    /// became NaN, say, which also ends the run rather than a loop that never reaches the
    /// end time): reported instead of returned.
    #[error(
        "the shell integration became non-finite after {steps} steps (U_ta = {potential}, K_ta = {kinetic})"
    )]
    NonFinite {
        /// Steps taken.
        steps: u64,
        /// 𝒰_ta computed from the final state.
        potential: f64,
        /// 𝒦_ta computed from the final state.
        kinetic: f64,
    },
    /// An error of the cosmology crate (a shell that never turns around, a failed root).
    #[error(transparent)]
    Cosmo(#[from] cosmo::CosmoError),
}
