//! The Watson et al. (2013) rescaling of the spherical-overdensity mass function.

use crate::{Overdensity, VirialError};
use cosmo::Cosmology;

/// The overdensities (relative to the mean matter density) that Watson et al. (2013) fitted
/// their Δ-dependence over (their sec. 4: 100 ≤ Δ ≤ 1600); outside, Γ is an extrapolation.
pub const WATSON_DELTA_RANGE: (f64, f64) = (100.0, 1600.0);

/// Γ(Δ, σ, z) = f_Δ/f_178, the ratio of the SO mass function with overdensity Δ to that with
/// Δ = 178, both relative to the *mean* matter density (Watson et al. 2013, MNRAS 433, 1230,
/// their eqs. 13–15):
///
///   Γ = C(Δ) (Δ/178)^{d(z)} exp[p (1 − Δ/178)/σ^q],
///   C(Δ) = exp[0.023 (Δ/178 − 1)],  d(z) = −0.456 Ω_m(z) − 0.139,  p = 0.072,  q = 2.130.
///
/// `delta` carries its reference density and is converted to mean-density units here; σ is
/// the top-hat rms fluctuation σ(M, z). Used for the paper's fig:mass_func.
///
/// # Errors
/// When σ is not positive or Δ is not positive.
pub fn watson_rescaling(
    cosmo: &Cosmology,
    delta: Overdensity,
    sigma: f64,
    z: f64,
) -> Result<f64, VirialError> {
    const P: f64 = 0.072;
    const Q: f64 = 2.130;
    let ratio = delta.mean(cosmo, z) / 178.0;
    if !(ratio > 0.0 && ratio.is_finite()) {
        return Err(VirialError::InvalidArgument {
            name: "delta",
            value: ratio * 178.0,
            allowed: "a finite positive overdensity",
        });
    }
    if !(sigma > 0.0 && sigma.is_finite()) {
        return Err(VirialError::InvalidArgument {
            name: "sigma",
            value: sigma,
            allowed: "a finite positive σ(M)",
        });
    }
    let c = (0.023 * (ratio - 1.0)).exp();
    let d = -0.456 * cosmo.omega_m_at(z) - 0.139;
    Ok(c * ratio.powf(d) * (P * (1.0 - ratio) / sigma.powf(Q)).exp())
}
