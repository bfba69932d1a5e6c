//! The Navarro–Frenk–White profile and its closed-form energies.
//!
//! With m(c) = ln(1+c) − c/(1+c), eq:varrho_NFW and eq:M_NFW read
//! ϱ(w) = c²/(3 w (1+cw)² m(c)) and 𝓜(w) = m(cw)/m(c). The energies eq:u_vir and eq:u_vir_nfw
//! are rewritten through the scaled logarithm tails
//! S_k(c) = c^{−k} Σ_{n≥k} (−1)ⁿ cⁿ/(n(n−1)), where (1+c) ln(1+c) = c + Σ_{n≥2} (−1)ⁿ cⁿ/(n(n−1)):
//!
//! * m(c) = c² S₂(c)/(1+c);
//! * the bracket of eq:u_vir, c(2+c) − 2(1+c) ln(1+c) = −2c³ S₃(c), so 𝒰_vir = −(5/3) S₃/S₂²;
//! * the bracket of eq:u_vir_nfw, c[c(c−3)−6] + 6(1+c) ln(1+c) = 6c⁴ S₄(c), so
//!   𝒰^Λ_vir = 5 S₄/S₂.
//!
//! Both printed closed forms check out (derivation in the crate's tests and report). The
//! brackets cancel catastrophically as c → 0 (they are O(c³), O(c⁴) differences of O(c)
//! terms), so S_k is summed as a series below [`SERIES_BELOW`]. The c → 0 limit is the
//! singular isothermal-like ϱ = 2/(3w), 𝓜 = w²: 𝒰_vir → 10/9, 𝒰^Λ_vir → 5/6.

use crate::error::check_cusped_concentration;
use crate::{FinalProfile, ProfileError};

/// Below this argument S_k is summed as its power series (≤ 60 terms to 1e-17) instead of the
/// closed form, whose cancellation costs ~12ε/c³ relative (≈ 2e-14 at c = 0.5).
const SERIES_BELOW: f64 = 0.5;

/// Scaled logarithm tail S_k(c) = c^{−k} Σ_{n≥k} (−1)ⁿ cⁿ/(n(n−1)), k ∈ {2, 3, 4}, c ≥ 0.
pub(crate) fn log_tail(c: f64, k: u32) -> f64 {
    let coeff = |n: u32| {
        let n = f64::from(n);
        1.0 / (n * (n - 1.0))
    };
    let sign = |n: u32| if n.is_multiple_of(2) { 1.0 } else { -1.0 };
    if c < SERIES_BELOW {
        let mut sum = 0.0;
        let mut power = 1.0;
        for n in k..k + 80 {
            let term = sign(n) * coeff(n) * power;
            sum += term;
            if term.abs() < 1e-17 * sum.abs() {
                break;
            }
            power *= c;
        }
        sum
    } else {
        // (1+c) ln(1+c) − c − Σ_{n=2}^{k−1} (−1)ⁿ cⁿ/(n(n−1)), then divide by c^k.
        let mut head = c;
        for n in 2..k {
            head += sign(n) * coeff(n) * c.powi(n as i32);
        }
        ((1.0 + c) * c.ln_1p() - head) / c.powi(k as i32)
    }
}

/// NFW virialized profile with concentration c = R_vir/r_s (eq:varrho_NFW, eq:M_NFW).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nfw {
    concentration: f64,
    /// S₂(c) = m(c)(1+c)/c².
    s2: f64,
}

impl Nfw {
    /// An NFW profile of concentration c.
    ///
    /// # Errors
    /// [`ProfileError::InvalidParameter`] unless 0 < c ≤ 1e6.
    pub fn new(concentration: f64) -> Result<Self, ProfileError> {
        let c = check_cusped_concentration(concentration)?;
        Ok(Self {
            concentration: c,
            s2: log_tail(c, 2),
        })
    }

    /// Concentration c = R_vir/r_s.
    pub fn concentration(&self) -> f64 {
        self.concentration
    }
}

impl FinalProfile for Nfw {
    /// eq:varrho_NFW as (1+c)/(3 w (1+cw)² S₂(c)); +∞ at w = 0.
    fn density(&self, w: f64) -> f64 {
        let w = w.clamp(0.0, 1.0);
        let c = self.concentration;
        (1.0 + c) / (3.0 * w * (1.0 + c * w).powi(2) * self.s2)
    }

    /// eq:M_NFW as w² S₂(cw)(1+c)/((1+cw) S₂(c)); exactly 1 at w = 1.
    fn enclosed_mass(&self, w: f64) -> f64 {
        let w = w.clamp(0.0, 1.0);
        let c = self.concentration;
        (log_tail(c * w, 2) / self.s2) * ((1.0 + c) / (1.0 + c * w)) * w * w
    }

    /// eq:u_vir, as −(5/3) S₃(c)/S₂(c)²; → 10/9 as c → 0.
    fn potential_energy(&self) -> f64 {
        -5.0 / 3.0 * log_tail(self.concentration, 3) / (self.s2 * self.s2)
    }

    /// eq:u_vir_nfw, as 5 S₄(c)/S₂(c); → 5/6 as c → 0.
    fn lambda_potential_energy(&self) -> f64 {
        5.0 * log_tail(self.concentration, 4) / self.s2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Series and closed form of S_k must meet at the switch to well under the 1e-12 budget.
    const SWITCH_TOL: f64 = 1e-13;

    #[test]
    fn series_and_closed_form_agree_at_the_switch() {
        // Independent paths: the power series vs (1+c)ln(1+c) minus its first terms.
        for k in 2..=4 {
            let below = log_tail(SERIES_BELOW.next_down(), k);
            let above = log_tail(SERIES_BELOW, k);
            assert!((below / above - 1.0).abs() < SWITCH_TOL, "k = {k}");
        }
    }

    #[test]
    fn rejects_bad_concentration() {
        for c in [0.0, -1.0, f64::NAN, f64::INFINITY, 2e6] {
            assert!(Nfw::new(c).is_err(), "c = {c}");
        }
    }
}
