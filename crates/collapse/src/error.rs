//! Errors of the analytic collapse path.

use cosmo::CosmoError;
use profiles::ProfileError;

/// Why the analytic mapping could not produce a turn-around state.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CollapseError {
    /// A background-cosmology computation failed (no turn-around, bad parameters, ...).
    #[error(transparent)]
    Cosmo(#[from] CosmoError),
    /// The profile itself is invalid.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The innermost shell reaches the centre before the outer shell turns around
    /// (eq:t_ta_max), so the no-crossing mapping does not apply.
    #[error(
        "central ratio {central_ratio} exceeds the no-crossing limit {max}{}: shells cross before \
         turn-around; use the shell simulation (method = \"shells\" or \"auto\")",
        at_redshift(*z_c)
    )]
    ShellCrossingBeforeTurnaround {
        /// δ̄_i(0)/δ̄_i(R_i) of the profile.
        central_ratio: f64,
        /// (δ̄_i(0)/δ̄_i(R_i))_max at this collapse redshift.
        max: f64,
        /// The collapse redshift, where the caller knows it.
        z_c: Option<f64>,
    },
    /// A shell collapses through the centre before the outer shell turns around although the
    /// central ratio is below the limit (a profile that is not non-increasing).
    #[error(
        "the shell at x = {x} has collapsed (t_c = {collapse_time}) before the outer turn-around at t_ta = {turnaround_time}; the profile must be non-increasing"
    )]
    ShellCollapsed {
        /// Initial coordinate of the shell.
        x: f64,
        /// H0·t at which that shell reaches the centre.
        collapse_time: f64,
        /// H0·t at which the outer shell turns around.
        turnaround_time: f64,
    },
    /// 𝒰_ta and 𝒦_ta are infinite: at the no-crossing limit the integrands behave as x^q near
    /// the centre with q ≤ −1 (q = 4 − 2β/3 for a depth Δ ∝ x^β, so β ≥ 15/2; see
    /// `mapping_gen`). Their combination 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ stays finite
    /// ([`crate::energy_identity`]), but the energies themselves do not exist.
    #[error(
        "the turn-around energies diverge at the no-crossing limit: near the centre the \
         integrands fall off as x^{exponent:.4} (≤ −1), as for a power law with β ≥ 7.5, so \
         𝒰_ta and 𝒦_ta are infinite (their difference, and Δ_c, stay finite and continuous); \
         use a central ratio just below the limit ({central_ratio} is at it): Δ_c at \
         limit·(1 − 1e-9) is within ~1e-9 of its value at the limit"
    )]
    DivergentAtLimit {
        /// The measured power q of the energy integrands at small x.
        exponent: f64,
        /// δ̄_i(0)/δ̄_i(R_i) of the profile.
        central_ratio: f64,
    },
    /// An energy integral did not converge to the requested tolerance.
    #[error("the {what} integral did not converge (last estimates differ by {difference:e})")]
    NoConvergence {
        /// Which integral.
        what: &'static str,
        /// The difference between the last two refinements.
        difference: f64,
    },
    /// A bracketed root solve failed to converge.
    #[error("the root solve for the {what} did not converge")]
    RootNotFound {
        /// Which root.
        what: &'static str,
    },
    /// A non-finite or out-of-range argument.
    #[error("{name} = {} is out of range: {allowed}", numerics::Shortest(*.value))]
    InvalidArgument {
        /// The argument's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
}

fn at_redshift(z_c: Option<f64>) -> String {
    z_c.map(|z| format!(" at z_c = {z}")).unwrap_or_default()
}
