//! Errors of the virialization step.

use cosmo::CosmoError;
use numerics::BrentError;
use peaks::PeaksError;

/// Why R_vir/R_ta or Δ_c could not be computed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VirialError {
    /// A background-cosmology computation failed.
    #[error(transparent)]
    Cosmo(#[from] CosmoError),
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
    /// σ(R) or another power-spectrum integral failed (for instance a mass outside the
    /// spectrum's valid range).
    #[error(transparent)]
    Peaks(#[from] PeaksError),
    /// A mass-definition string that is not one of Colossus's spellings.
    #[error(
        "unknown mass definition {text:?}: allowed are \"<Δ>c\" (Δ × critical density, e.g. \
         \"200c\"), \"<Δ>m\" (Δ × mean matter density, e.g. \"200m\"), with Δ a finite number \
         > 0, and \"vir\" (Bryan & Norman 1998)"
    )]
    UnknownMassDefinition {
        /// The text that was given.
        text: String,
    },
    /// A concentration-model name that is not known.
    #[error("unknown concentration model {name:?}: allowed are \"diemer19\" and \"duffy08\"")]
    UnknownConcentrationModel {
        /// The name that was given.
        name: String,
    },
    /// Diemer & Joyce (2019): the right-hand side A(n)/ν·(1 + ν²/B(n)) lies below the minimum
    /// of G(x) = x/μ(x)^{(5+n)/6}, so no concentration solves their equation (Colossus returns
    /// its invalid value −1 there).
    #[error(
        "Diemer & Joyce (2019) has no concentration for M200c = {} M_⊙/h at z = {}: \
         A(n)/ν·(1 + ν²/B(n)) = {} is below the minimum {} of G(x) = x/μ(x)^((5+n)/6) \
         (ν = {}, n_eff = {})",
        numerics::Shortest(*.mass), numerics::Shortest(*.z), numerics::Shortest(*.target),
        numerics::Shortest(*.minimum), numerics::Shortest(*.nu), numerics::Shortest(*.n_eff)
    )]
    NoDiemer19Solution {
        /// M200c (M_⊙/h).
        mass: f64,
        /// Redshift.
        z: f64,
        /// The right-hand side A(n)/ν·(1 + ν²/B(n)).
        target: f64,
        /// The smallest value G(x) takes on its ascending branch.
        minimum: f64,
        /// Peak height ν.
        nu: f64,
        /// Effective slope n_eff.
        n_eff: f64,
    },
    /// No mass in the model's own definition converts (with the NFW profile and the model's
    /// concentration) to the requested mass in the requested definition.
    #[error(
        "{model}: no {native} mass converts to M = {} M_⊙/h in {mdef} at z = {} with the NFW \
         profile (searched {} to {} M_⊙/h)",
        numerics::Shortest(*.mass), numerics::Shortest(*.z), numerics::Shortest(*.searched_min),
        numerics::Shortest(*.searched_max)
    )]
    NoMassMatch {
        /// The concentration model.
        model: &'static str,
        /// The model's own mass definition (Colossus spelling).
        native: String,
        /// The requested mass definition (Colossus spelling).
        mdef: String,
        /// The requested mass (M_⊙/h).
        mass: f64,
        /// Redshift.
        z: f64,
        /// Smallest native mass tried (M_⊙/h).
        searched_min: f64,
        /// Largest native mass tried (M_⊙/h).
        searched_max: f64,
    },
    /// A bracketed root solve of the crate failed.
    #[error("root solve for {what} failed: {source}")]
    RootFinding {
        /// What was being solved for.
        what: &'static str,
        /// Brent's reason.
        #[source]
        source: BrentError,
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
