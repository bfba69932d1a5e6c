//! The power-law initial profile of the paper's E-dS and ΛCDM examples.

use crate::error::check;
use crate::{InitialProfile, ProfileError};

/// Power-law initial profile (eq:initial_density_profile):
/// δ̄_i(x)/δ̄_i(R_i) = C (1 − A x^β), with C = δ̄_i(0)/δ̄_i(R_i) and A = 1 − 1/C so shape(1) = 1.
///
/// The local profile is the same with A → A(β+3)/3; the depth is C·A·x^β = (C − 1) x^β exactly
/// (the paper's Δ = x^β (2^{2/3} − 1) below eq:def_of_delta). C = 1 is the top-hat; β → 0
/// tends to the top-hat at every x > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    beta: f64,
    central_ratio: f64,
    /// C·A = C − 1, formed once from the user's C (exact for C ∈ [1, 2] by Sterbenz).
    excess: f64,
}

impl PowerLaw {
    /// A power law with slope `beta` = β and `central_ratio` = C.
    ///
    /// # Errors
    /// [`ProfileError::InvalidParameter`] unless β is finite and > 0 and C is finite and ≥ 1.
    pub fn new(beta: f64, central_ratio: f64) -> Result<Self, ProfileError> {
        let beta = check("beta", beta, "finite beta > 0", |b| b > 0.0)?;
        let central_ratio = check(
            "central_ratio",
            central_ratio,
            "finite central_ratio >= 1",
            |c| c >= 1.0,
        )?;
        Ok(Self {
            beta,
            central_ratio,
            excess: central_ratio - 1.0,
        })
    }

    /// Slope β of eq:initial_density_profile.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Amplitude A = 1 − 1/C of eq:initial_density_profile.
    pub fn amplitude(&self) -> f64 {
        self.excess / self.central_ratio
    }
}

impl InitialProfile for PowerLaw {
    fn shape(&self, x: f64) -> f64 {
        self.central_ratio - self.depth(x)
    }

    /// C(1 − A (β+3)/3 x^β) = C − (C−1)(β+3)/3 x^β.
    fn local_shape(&self, x: f64) -> f64 {
        self.central_ratio - self.depth(x) * (self.beta + 3.0) / 3.0
    }

    fn central_ratio(&self) -> f64 {
        self.central_ratio
    }

    /// 5∫₀¹ x⁴ [C − (C − 1)x^β] dx = 1 + (C − 1) β/(β + 5), formed from C − 1 without
    /// cancellation.
    fn quartic_moment(&self) -> Option<f64> {
        Some(1.0 + self.excess * self.beta / (self.beta + 5.0))
    }

    /// (C − 1) x^β, with no cancellation.
    fn depth(&self, x: f64) -> f64 {
        self.excess * x.clamp(0.0, 1.0).powf(self.beta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed-form expressions evaluated two ways agree to rounding.
    const ROUNDING: f64 = 1e-15;

    #[test]
    fn shape_is_one_at_the_edge_and_central_ratio_at_the_centre() {
        // eq:initial_density_profile with A = 1 − 1/C.
        let p = PowerLaw::new(3.0, 2f64.powf(2.0 / 3.0)).unwrap();
        assert_eq!(p.shape(1.0), 1.0);
        assert_eq!(p.shape(0.0), p.central_ratio());
    }

    #[test]
    fn local_shape_matches_the_derivative_rule() {
        // δ = (x/3) dδ̄/dx + δ̄ with dδ̄/dx = −C A β x^{β−1} (derivative of eq:initial_density_profile).
        let p = PowerLaw::new(1.7, 1.5).unwrap();
        for x in [0.1_f64, 0.4, 0.9] {
            let c = p.central_ratio();
            let slope = -c * p.amplitude() * 1.7 * x.powf(0.7);
            let expected = x / 3.0 * slope + p.shape(x);
            assert!((p.local_shape(x) - expected).abs() < ROUNDING);
        }
    }

    #[test]
    fn depth_keeps_relative_precision_at_tiny_x() {
        // Δ = (C − 1) x^β below eq:def_of_delta; C − shape would lose all digits here.
        let p = PowerLaw::new(7.0, 2f64.powf(2.0 / 3.0)).unwrap();
        let x: f64 = 1e-4;
        let expected = (2f64.powf(2.0 / 3.0) - 1.0) * 1e-28;
        assert!((p.depth(x) / expected - 1.0).abs() < ROUNDING);
    }

    #[test]
    fn rejects_out_of_range_parameters() {
        for (beta, c) in [
            (0.0, 1.5),
            (-1.0, 1.5),
            (f64::NAN, 1.5),
            (1.0, 0.99),
            (1.0, f64::INFINITY),
        ] {
            assert!(matches!(
                PowerLaw::new(beta, c),
                Err(ProfileError::InvalidParameter { .. })
            ));
        }
    }
}
