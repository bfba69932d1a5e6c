//! The crate's error type, [`CosmoError`].

use thiserror::Error;

/// Everything that can go wrong in `cosmo`; each variant names the physical situation and
/// carries the numbers that caused it.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CosmoError {
    /// A parameter is non-finite or outside its physical range.
    #[error("invalid parameter `{name}` = {}: allowed {allowed}", numerics::Shortest(*.value))]
    InvalidParameter {
        /// Name of the parameter (as in the API).
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The seed δ̄_i/a_i is at or below the critical seed (eq:di_ai_cr): eq:cubic_ta has no
    /// positive root and the shell never turns around.
    #[error(
        "no turn-around: seed δ̄_i/a_i = {seed} is not above the critical seed {critical} (eq:di_ai_cr)"
    )]
    NoTurnaround {
        /// The seed δ̄_i/a_i that was given.
        seed: f64,
        /// The critical seed of the cosmology.
        critical: f64,
    },
    /// The background never reaches scale factor `a`: a closed universe recollapses at `a_max`.
    #[error("the background does not expand to a = {a}: it recollapses at a_max = {a_max}")]
    NotExpanding {
        /// The requested scale factor.
        a: f64,
        /// The maximum scale factor of the recollapsing background.
        a_max: f64,
    },
    /// The density parameters describe a bouncing universe without a big bang: the expansion
    /// rate vanishes at a scale factor below today's.
    #[error(
        "no big bang for Ω_m = {omega_m}, Ω_Λ = {omega_lambda}: H² = 0 at a = {a_bounce} < 1 (a bouncing universe)"
    )]
    NoBigBang {
        /// Present-day matter density parameter.
        omega_m: f64,
        /// Present-day vacuum density parameter.
        omega_lambda: f64,
        /// The scale factor where H² vanishes.
        a_bounce: f64,
    },
    /// The fit eq:fitting_di_ai holds for flat cosmologies only.
    #[error("eq:fitting_di_ai is for flat cosmologies only, but Ω_k = {omega_k}")]
    FitNeedsFlat {
        /// The curvature parameter Ω_k of the cosmology.
        omega_k: f64,
    },
    /// A time outside the shell's orbit [0, collapse time] was asked for.
    #[error(
        "time H0·t = {h0_t} is outside the orbit [0, {collapse_time}] (collapse at the upper end)"
    )]
    TimeOutsideOrbit {
        /// The requested time H0·t.
        h0_t: f64,
        /// The shell's collapse time H0·t_c.
        collapse_time: f64,
    },
    /// A time past the age the background can reach: the maximum expansion of a recollapsing
    /// universe, or the age at the largest scale factor searched (10³⁰⁰).
    #[error("time H0·t = {h0_t} is outside the expanding era (0, {h0_t_max})")]
    TimeOutsideExpansion {
        /// The requested time H0·t.
        h0_t: f64,
        /// The largest time H0·t that can be inverted.
        h0_t_max: f64,
    },
    /// A root solve or quadrature failed.
    #[error("no convergence in {what}: {detail}")]
    NoConvergence {
        /// Which computation failed.
        what: &'static str,
        /// The numbers of the failure.
        detail: String,
    },
}
