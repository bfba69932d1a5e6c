//! The Einasto profile, with its mass from the incomplete gamma function.
//!
//! ρ ∝ exp(−(2/α)[(cw)^α − 1]) with c = R_vir/r₋₂ (r₋₂: where d ln ρ/d ln r = −2). With
//! a = 3/α and x(w) = (2/α)(cw)^α, t² dt ∝ x^{a−1} dx, so (eq:def_m, eq:def_rho)
//! 𝓜(w) = P(a, x(w))/P(a, x(1)) and ϱ(w) = 𝓜′/(3w²) = (α/3) x(1)^a e^{−x(w)}/(Γ(a) P(a, x(1))).
//! No closed form exists for the energies; they come from the default quadrature.

use crate::error::check;
use crate::{FinalProfile, ProfileError};
use numerics::regularized_lower_gamma;

/// Einasto virialized profile with shape index α and concentration c = R_vir/r₋₂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Einasto {
    alpha: f64,
    concentration: f64,
    /// a = 3/α.
    a: f64,
    /// P(a, x(1)), the unnormalised mass inside R_vir.
    total: f64,
    /// ln[(α/3) x(1)^a/(Γ(a) P(a, x(1)))], so that ϱ(w) = exp(this − x(w)).
    log_density_scale: f64,
}

impl Einasto {
    /// An Einasto profile with index α and concentration c.
    ///
    /// # Errors
    /// [`ProfileError::InvalidParameter`] unless 0.05 ≤ α ≤ 5 (the incomplete gamma function
    /// keeps ~1e-14 relative accuracy for a = 3/α ≤ 60) and 1e-9 ≤ c ≤ 1000 (over that box
    /// P(a, x(1)) ≥ 1e-28: no underflow in the normalisation).
    pub fn new(alpha: f64, concentration: f64) -> Result<Self, ProfileError> {
        let alpha = check("alpha", alpha, "0.05 <= alpha <= 5", |a| {
            (0.05..=5.0).contains(&a)
        })?;
        let concentration = check(
            "concentration",
            concentration,
            "1e-9 <= concentration <= 1000",
            |c| (1e-9..=1000.0).contains(&c),
        )?;
        let a = 3.0 / alpha;
        let x_edge = 2.0 / alpha * concentration.powf(alpha);
        let total = regularized_lower_gamma(a, x_edge);
        let log_density_scale = (alpha / 3.0).ln() + a * x_edge.ln() - libm::lgamma(a) - total.ln();
        Ok(Self {
            alpha,
            concentration,
            a,
            total,
            log_density_scale,
        })
    }

    /// Shape index α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Concentration c = R_vir/r₋₂.
    pub fn concentration(&self) -> f64 {
        self.concentration
    }

    /// x(w) = (2/α)(cw)^α.
    fn scaled_radius(&self, w: f64) -> f64 {
        2.0 / self.alpha * (self.concentration * w).powf(self.alpha)
    }
}

impl FinalProfile for Einasto {
    /// ϱ(w) = exp(ln scale − x(w)); finite at w = 0.
    fn density(&self, w: f64) -> f64 {
        let w = w.clamp(0.0, 1.0);
        (self.log_density_scale - self.scaled_radius(w)).exp()
    }

    /// P(a, x(w))/P(a, x(1)); exactly 1 at w = 1.
    fn enclosed_mass(&self, w: f64) -> f64 {
        let w = w.clamp(0.0, 1.0);
        regularized_lower_gamma(self.a, self.scaled_radius(w)) / self.total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_out_of_range_parameters() {
        for (alpha, c) in [
            (0.0, 5.0),
            (0.01, 5.0),
            (6.0, 5.0),
            (0.17, 0.0),
            (0.17, 1e-10),
            (0.17, f64::NAN),
            (0.17, 2e3),
        ] {
            assert!(Einasto::new(alpha, c).is_err(), "alpha = {alpha}, c = {c}");
        }
    }
}
