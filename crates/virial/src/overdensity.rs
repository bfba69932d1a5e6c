//! Δ_c and overdensities with an explicit reference density.

use crate::{VirialEnergies, VirialError, radius_ratio};
use cosmo::Cosmology;
use profiles::TurnaroundEnergies;
use std::f64::consts::PI;

/// Δ_c(z_c) relative to the critical density at collapse (eq:delta_c_gen):
/// Δ_c = (R_vir/R_ta)⁻³ a_c³ Ω_m(z_c)/𝔛_ta³.
///
/// In E-dS this is eq:delta_c, (3π/2)² (R_ta/R_vir)³ = 18π² for a top-hat.
///
/// # Errors
/// When the seed gives no turn-around or the arguments are out of range;
/// [`VirialError::NotOverdense`] when Δ_c ≤ Ω_m(z_c) (no denser than the mean background: not
/// a halo).
#[doc(alias = "Delta_c")]
pub fn delta_c(
    cosmo: &Cosmology,
    z_c: f64,
    seed: f64,
    radius_ratio: f64,
) -> Result<f64, VirialError> {
    let x_ta = cosmo::turnaround_radius(cosmo, seed)?;
    delta_c_for_x_ta(cosmo, z_c, x_ta, radius_ratio)
}

/// [`delta_c`] with 𝔛_ta (eq:cubic_ta) already known, as a collapse context has it.
///
/// # Errors
/// As [`delta_c`] for z_c and R_vir/R_ta; 𝔛_ta must be finite and positive.
pub fn delta_c_for_x_ta(
    cosmo: &Cosmology,
    z_c: f64,
    x_ta: f64,
    radius_ratio: f64,
) -> Result<f64, VirialError> {
    for (name, value, ok, allowed) in [
        ("z_c", z_c, z_c > -1.0, "a finite redshift > −1"),
        (
            "radius_ratio",
            radius_ratio,
            radius_ratio > 0.0,
            "a finite positive R_vir/R_ta",
        ),
        ("x_ta", x_ta, x_ta > 0.0, "a finite positive 𝔛_ta"),
    ] {
        if !(ok && value.is_finite()) {
            return Err(VirialError::InvalidArgument {
                name,
                value,
                allowed,
            });
        }
    }
    let a_c = 1.0 / (1.0 + z_c);
    let omega_m_at_collapse = cosmo.omega_m_at(z_c);
    let delta_c = (a_c / (x_ta * radius_ratio)).powi(3) * omega_m_at_collapse;
    if delta_c <= omega_m_at_collapse {
        return Err(VirialError::NotOverdense {
            radius_ratio,
            delta_c,
            omega_m_at_collapse,
        });
    }
    Ok(delta_c)
}

/// The standard top-hat Δ_c(z_c), relative to critical, for any (Ω_m, Ω_Λ, Ω_k): the exact
/// seed, (𝒰_ta, 𝒦_ta, 𝒰_ta^Λ) = (1, 0, 1) and (𝒰_vir, 𝒰_vir^Λ) = (1, 1) in eq:cubic_gen and
/// eq:delta_c_gen. No fit is involved.
///
/// # Errors
/// When no seed collapses at z_c or the cubic has no root.
pub fn delta_c_top_hat(cosmo: &Cosmology, z_c: f64) -> Result<f64, VirialError> {
    let seed = cosmo::seed_exact(cosmo, z_c)?;
    let ratio = radius_ratio(
        cosmo,
        seed,
        &TurnaroundEnergies::TOP_HAT,
        &VirialEnergies::TOP_HAT,
    )?;
    delta_c(cosmo, z_c, seed, ratio)
}

/// Bryan & Norman (1998) fit to the top-hat Δ_c relative to critical: 18π² + 82x − 39x² for
/// flat cosmologies with Λ and 18π² + 60x − 32x² for Ω_Λ = 0, with x = Ω_m(z_c) − 1. A labelled
/// fit, good to about 1%, kept for comparison with [`delta_c_top_hat`].
///
/// # Errors
/// [`VirialError::FitNotApplicable`] for curved cosmologies with Λ ≠ 0.
pub fn delta_c_bryan_norman(cosmo: &Cosmology, z_c: f64) -> Result<f64, VirialError> {
    let x = cosmo.omega_m_at(z_c) - 1.0;
    let base = 18.0 * PI * PI;
    if cosmo.is_flat() {
        Ok(base + 82.0 * x - 39.0 * x * x)
    } else if cosmo.omega_lambda() == 0.0 {
        Ok(base + 60.0 * x - 32.0 * x * x)
    } else {
        Err(VirialError::FitNotApplicable {
            fit: "Bryan & Norman (1998)",
            valid: "flat cosmologies or Ω_Λ = 0",
            omega_k: cosmo.omega_k(),
            omega_lambda: cosmo.omega_lambda(),
        })
    }
}

/// An overdensity Δ together with the density it is measured against.
///
/// The paper's Δ_c is relative to the critical density ρ_c(z); halo finders and Watson et al.
/// (2013) often use the mean matter density ρ̄_m(z) = Ω_m(z) ρ_c(z). Converting needs Ω_m(z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Overdensity {
    /// Δ relative to the critical density.
    Critical(f64),
    /// Δ relative to the mean matter density.
    Mean(f64),
}

impl Overdensity {
    /// The value relative to the critical density at redshift z.
    pub fn critical(self, cosmo: &Cosmology, z: f64) -> f64 {
        match self {
            Self::Critical(d) => d,
            Self::Mean(d) => d * cosmo.omega_m_at(z),
        }
    }

    /// The value relative to the mean matter density at redshift z.
    pub fn mean(self, cosmo: &Cosmology, z: f64) -> f64 {
        match self {
            Self::Critical(d) => d / cosmo.omega_m_at(z),
            Self::Mean(d) => d,
        }
    }
}
