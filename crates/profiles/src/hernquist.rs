//! The Hernquist (1990) profile, with closed-form mass and energies.
//!
//! ρ ∝ 1/(cw (1+cw)³) with c = R_vir/a. Normalised on w ∈ [0, 1] (eq:def_rho, eq:def_m):
//! 𝓜(w) = w²(1+c)²/(1+cw)², ϱ(w) = 2(1+c)²/(3 w (1+cw)³).
//! Energies (derived here; checked against quadrature in the tests):
//! * eq:zeta: 𝒰_vir = (10/3)(1+c)⁴ ∫₀¹ w²/(1+cw)⁵ dw = 5(4+c)/18, exactly linear in c;
//! * eq:U_lam_non_dim: 𝒰^Λ_vir = (10/3)(1+c)² ∫₀¹ w³/(1+cw)³ dw = (10/3)(1+c)² Q(c)/c⁴ with
//!   Q(c) = c − 3 ln(1+c) + 3c/(1+c) − c(2+c)/(2(1+c)²).
//!
//! Q(c) = O(c⁴) cancels catastrophically at small c, so Q/c⁴ is summed as its series
//! Σ_k (−1)^k (k+1)(k+2) c^k / (2(k+4)) below [`SERIES_BELOW`]. As c → 0 the profile tends to
//! ϱ = 2/(3w), 𝓜 = w² (as NFW does): 𝒰_vir → 10/9, 𝒰^Λ_vir → 5/6.

use crate::error::check_cusped_concentration;
use crate::{FinalProfile, ProfileError};

/// Below this c the series for Q/c⁴ (≤ 90 terms to 1e-17) replaces the closed form, whose
/// cancellation costs ~4ε/c³ relative (≈ 7e-15 at c = 0.5).
const SERIES_BELOW: f64 = 0.5;

/// ∫₀¹ w³/(1+cw)³ dw = Q(c)/c⁴.
fn cubic_moment(c: f64) -> f64 {
    if c < SERIES_BELOW {
        let mut sum = 0.0;
        let mut power = 1.0;
        for k in 0..120_u32 {
            let k_f = f64::from(k);
            let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
            let term = sign * (k_f + 1.0) * (k_f + 2.0) / (2.0 * (k_f + 4.0)) * power;
            sum += term;
            if term.abs() < 1e-17 * sum.abs() {
                break;
            }
            power *= c;
        }
        sum
    } else {
        let q =
            c - 3.0 * c.ln_1p() + 3.0 * c / (1.0 + c) - c * (2.0 + c) / (2.0 * (1.0 + c).powi(2));
        q / c.powi(4)
    }
}

/// Hernquist virialized profile with concentration c = R_vir/a.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hernquist {
    concentration: f64,
}

impl Hernquist {
    /// A Hernquist profile of concentration c.
    ///
    /// # Errors
    /// [`ProfileError::InvalidParameter`] unless 0 < c ≤ 1e6.
    pub fn new(concentration: f64) -> Result<Self, ProfileError> {
        let concentration = check_cusped_concentration(concentration)?;
        Ok(Self { concentration })
    }

    /// Concentration c = R_vir/a.
    pub fn concentration(&self) -> f64 {
        self.concentration
    }
}

impl FinalProfile for Hernquist {
    /// 2(1+c)²/(3 w (1+cw)³); +∞ at w = 0.
    fn density(&self, w: f64) -> f64 {
        let w = w.clamp(0.0, 1.0);
        let c = self.concentration;
        2.0 * (1.0 + c).powi(2) / (3.0 * w * (1.0 + c * w).powi(3))
    }

    /// w²(1+c)²/(1+cw)²; exactly 1 at w = 1.
    fn enclosed_mass(&self, w: f64) -> f64 {
        let w = w.clamp(0.0, 1.0);
        let c = self.concentration;
        (w * (1.0 + c) / (1.0 + c * w)).powi(2)
    }

    /// 5(4+c)/18 (eq:zeta integrated in closed form).
    fn potential_energy(&self) -> f64 {
        5.0 * (4.0 + self.concentration) / 18.0
    }

    /// (10/3)(1+c)² Q(c)/c⁴ (eq:U_lam_non_dim integrated in closed form).
    fn lambda_potential_energy(&self) -> f64 {
        let c = self.concentration;
        10.0 / 3.0 * (1.0 + c).powi(2) * cubic_moment(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Series and closed form of Q/c⁴ meet at the switch to well under the 1e-12 budget.
    const SWITCH_TOL: f64 = 1e-14;

    #[test]
    fn series_and_closed_form_agree_at_the_switch() {
        let below = cubic_moment(SERIES_BELOW.next_down());
        let above = cubic_moment(SERIES_BELOW);
        assert!((below / above - 1.0).abs() < SWITCH_TOL, "{below} {above}");
    }

    #[test]
    fn cubic_moment_tends_to_one_quarter() {
        // ∫₀¹ w³ dw = 1/4 at c = 0; first correction −(3/5)c (series coefficient k = 1).
        let c = 1e-6;
        assert!((cubic_moment(c) - (0.25 - 0.6 * c)).abs() < 1e-11);
    }
}
