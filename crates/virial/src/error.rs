//! Errors of the virialization step.

use collapse::CollapseError;
use cosmo::CosmoError;

/// Why R_vir/R_ta or Δ_c could not be computed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VirialError {
    /// A background-cosmology computation failed.
    #[error(transparent)]
    Cosmo(#[from] CosmoError),
    /// The turn-around state could not be computed.
    #[error(transparent)]
    Collapse(#[from] CollapseError),
    /// eq:cubic_gen (or eq:rvir_rta) has no positive real root: the sphere's energy at
    /// turn-around cannot be matched by any virialized configuration of the given profile.
    #[error(
        "no virial radius: eq:cubic_gen has no positive real root for 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ = \
         {binding}, ζ = {zeta}, 𝒰_vir = {potential}, 𝒰_vir^Λ = {lambda_potential}: the final \
         profile is more bound than this turn-around sphere can become (with the Λ term no \
         radius balances the energies); a less concentrated final profile gives one"
    )]
    NoVirialRoot {
        /// 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ.
        binding: f64,
        /// ζ (eq:zeta_gen).
        zeta: f64,
        /// 𝒰_vir.
        potential: f64,
        /// 𝒰_vir^Λ.
        lambda_potential: f64,
    },
    /// The virialized sphere would be no denser than the mean background at collapse
    /// (Δ_c ≤ Ω_m(z_c), i.e. Δ relative to the mean ≤ 1): the energies balance only at a
    /// radius R_vir/R_ta so large (an extremely concentrated final profile, such as Einasto
    /// α = 1 at c = 1000 with R_vir/R_ta ≈ 245) that there is no collapsed halo. R_vir/R_ta > 1
    /// itself is allowed: concentrated halos virialize beyond R_ta and stay overdense.
    #[error(
        "not a halo: the virial balance gives R_vir/R_ta = {radius_ratio:.4} and Δ_c = \
         {delta_c:e}, no denser than the mean background (Ω_m(z_c) = {omega_m_at_collapse}); \
         the final profile is too concentrated for this initial profile"
    )]
    NotOverdense {
        /// R_vir/R_ta from eq:cubic_gen.
        radius_ratio: f64,
        /// Δ_c relative to critical (eq:delta_c_gen).
        delta_c: f64,
        /// Ω_m(z_c): Δ_c below it is below the mean density.
        omega_m_at_collapse: f64,
    },
    /// A fit used outside the cosmologies it was made for.
    #[error(
        "{fit} applies only to {valid}; this cosmology has Ω_k = {omega_k}, Ω_Λ = {omega_lambda}"
    )]
    FitNotApplicable {
        /// The fit's name.
        fit: &'static str,
        /// Where it is valid.
        valid: &'static str,
        /// Ω_k of the cosmology.
        omega_k: f64,
        /// Ω_Λ of the cosmology.
        omega_lambda: f64,
    },
    /// An argument outside its range.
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
