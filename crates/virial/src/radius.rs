//! R_vir/R_ta from energy conservation and the virial theorem (eq:rvir_rta, eq:cubic_gen).
//!
//! With E_ta = E_vir and, at virialization, 2K = −U + 2U_Λ (the virial theorem for U ∝ R⁻¹ and
//! U_Λ ∝ R²), the ratio ρ = R_vir/R_ta solves
//!
//!   4ζ𝒰_vir^Λ ρ³ − 2(𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ) ρ + 𝒰_vir = 0        (eq:cubic_gen)
//!
//! whose smallest positive real root is the physical one; with ζ = 0 it is eq:rvir_rta,
//! ρ = 𝒰_vir/[2(𝒰_ta − 𝒦_ta)].

use crate::{VirialEnergies, VirialError};
use cosmo::Cosmology;
use profiles::TurnaroundEnergies;

/// ζ = (Ω_Λ/Ω_m) 𝔛_ta³ for the outer seed δ̄_i(R_i)/a_i (eq:zeta_gen).
///
/// # Errors
/// When the seed gives no turn-around.
#[doc(alias = "ζ")]
pub fn zeta(cosmo: &Cosmology, seed: f64) -> Result<f64, VirialError> {
    let x_ta = cosmo::turnaround_radius(cosmo, seed)?;
    Ok(cosmo.omega_lambda() / cosmo.omega_m() * x_ta.powi(3))
}

/// R_vir/R_ta for the given turn-around and virial energies (eq:cubic_gen).
///
/// # Errors
/// [`VirialError::NoVirialRoot`] when the cubic has no positive real root.
#[doc(alias = "R_vir/R_ta")]
pub fn radius_ratio(
    cosmo: &Cosmology,
    seed: f64,
    turnaround: &TurnaroundEnergies,
    virial: &VirialEnergies,
) -> Result<f64, VirialError> {
    let zeta = zeta(cosmo, seed)?;
    radius_ratio_for_zeta(zeta, turnaround, virial)
}

/// R_vir/R_ta from eq:cubic_gen with a given ζ.
///
/// # Errors
/// As [`radius_ratio`].
pub fn radius_ratio_for_zeta(
    zeta: f64,
    turnaround: &TurnaroundEnergies,
    virial: &VirialEnergies,
) -> Result<f64, VirialError> {
    radius_ratio_for_binding(zeta, turnaround.binding(zeta), virial)
}

/// R_vir/R_ta from eq:cubic_gen with a given ζ and total turn-around energy
/// B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ, the only way the turn-around state enters (e.g. B from the
/// energy identity, `collapse::energy_identity`).
///
/// # Errors
/// As [`radius_ratio`].
#[doc(alias = "B")]
pub fn radius_ratio_for_binding(
    zeta: f64,
    binding: f64,
    virial: &VirialEnergies,
) -> Result<f64, VirialError> {
    let no_root = || VirialError::NoVirialRoot {
        binding,
        zeta,
        potential: virial.potential,
        lambda_potential: virial.lambda_potential,
    };
    let cubic = 4.0 * zeta * virial.lambda_potential;
    let root = if cubic == 0.0 {
        // eq:rvir_rta: the cubic degenerates to a linear equation.
        (binding > 0.0).then(|| virial.potential / (2.0 * binding))
    } else {
        numerics::smallest_positive_root(cubic, 0.0, -2.0 * binding, virial.potential)
    };
    root.filter(|r| r.is_finite()).ok_or_else(no_root)
}
