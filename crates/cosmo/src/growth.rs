//! Linear growth: the exact growing mode D(a) (Heath integral), its logarithmic rate
//! f = dlnD/dlna, and the Carroll–Press–Turner fit quoted in App. B.
//!
//! The Heath (1977) integral D(a) = (5Ω_m/2) E(a) ∫_0^a da'/(a'E(a'))³ is the exact growing
//! mode for pressureless matter with a cosmological constant and curvature, normalised so
//! that D → a as a → 0. With B(a) = (aE)² = Ω_m/a + Ω_Λa² + Ω_k the integrand is B^{-3/2};
//! a = s² makes it 2s⁴/(Ω_m + Ω_k s² + Ω_Λs⁶)^{3/2}, smooth at the big bang.
//!
//! ```
//! use cosmo::Cosmology;
//! let c = Cosmology::eds();
//! assert!((c.growth(0.5).unwrap() - 0.5).abs() < 1e-14); // D = a in E-dS
//! ```

use crate::cosmology::{Cosmology, check_scale_factor};
use crate::error::CosmoError;
use numerics::adaptive;

/// Target relative accuracy of the adaptive growth quadrature.
const GROWTH_REL_TOL: f64 = 1e-14;

impl Cosmology {
    /// J(a) = ∫_0^a B(a')^{-3/2} da' with B = Ω_m/a + Ω_Λa² + Ω_k.
    fn heath_integral(&self, a: f64) -> Result<f64, CosmoError> {
        check_scale_factor(a)?;
        if let Some(a_max) = self.max_scale_factor()
            && a >= a_max
        {
            return Err(CosmoError::NotExpanding { a, a_max });
        }
        let (om, ol, ok) = (self.omega_m(), self.omega_lambda(), self.omega_k());
        let inner = |s: f64| {
            let s2 = s * s;
            let q = om + ok * s2 + ol * s2 * s2 * s2;
            2.0 * s2 * s2 / (q * q.sqrt())
        };
        let fail = || CosmoError::NoConvergence {
            what: "growth integral (Heath)",
            detail: format!("a = {a}, Ω_m = {om}, Ω_Λ = {ol}"),
        };
        let early = adaptive(&inner, 0.0, a.min(1.0).sqrt(), GROWTH_REL_TOL).ok_or_else(fail)?;
        if a <= 1.0 {
            return Ok(early);
        }
        let outer = |u: f64| {
            let x = u.exp();
            let b = self.bracket(x);
            x / (b * b.sqrt())
        };
        let late = adaptive(&outer, 0.0, a.ln(), GROWTH_REL_TOL).ok_or_else(fail)?;
        Ok(early + late)
    }

    /// The exact linear growth factor D(a) = (5Ω_m/2) E(a) ∫_0^a da'/(a'E(a'))³ (Heath 1977),
    /// normalised D → a as a → 0 (so D = a in E-dS). Valid with curvature, for 0 < a < a_max;
    /// accuracy ~1e-14 relative (tests: E-dS, an independent benchmark, an ODE integration),
    /// degrading close to the a_max of a recollapsing universe, where the integrand grows as
    /// (a_max − a)^{-3/2} while E → 0.
    ///
    /// # Errors
    /// [`CosmoError::InvalidParameter`] for a non-finite or non-positive a;
    /// [`CosmoError::NotExpanding`] past the recollapse of a closed universe;
    /// [`CosmoError::NoConvergence`] if the quadrature fails: observed only in a recollapsing
    /// universe within (a_max − a)/a_max ≲ 1e-4, where B(a) loses its digits to cancellation.
    #[doc(alias = "D")]
    pub fn growth(&self, a: f64) -> Result<f64, CosmoError> {
        let j = self.heath_integral(a)?;
        let e = self.bracket(a).sqrt() / a;
        Ok(2.5 * self.omega_m() * e * j)
    }

    /// The growth rate f = dlnD/dlna, from differentiating the Heath integral:
    /// f = −(3Ω_m/a + 2Ω_k)/(2B) + 5Ω_m/(2 D B), B = Ω_m/a + Ω_Λa² + Ω_k (f = 1 in E-dS).
    ///
    /// # Errors
    /// As [`Cosmology::growth`].
    pub fn growth_rate(&self, a: f64) -> Result<f64, CosmoError> {
        let d = self.growth(a)?;
        let (om, ok) = (self.omega_m(), self.omega_k());
        let b = self.bracket(a);
        Ok((-(3.0 * om / a + 2.0 * ok) + 5.0 * om / d) / (2.0 * b))
    }

    /// The Carroll, Press & Turner (1992) fit quoted in App. B at scale factor `a` (the same
    /// argument as [`Cosmology::growth`]), normalised D → a:
    /// D = (5/2) a Ω_m(a) · {Ω_m(a)^{4/7} − Ω_Λ(a) + [1 + Ω_m(a)/2][1 + Ω_Λ(a)/70]}⁻¹.
    ///
    /// Validity: within ~2% of [`Cosmology::growth`] for flat cosmologies with Ω_m > 0.1 (the
    /// paper's claim, tested); also applied with curvature (Ω_m(a), Ω_Λ(a) include it).
    ///
    /// # Errors
    /// As [`Cosmology::growth`]: [`CosmoError::InvalidParameter`] for a non-finite or
    /// non-positive a, [`CosmoError::NotExpanding`] past the recollapse.
    #[doc(alias = "D_CPT")]
    pub fn growth_cpt(&self, a: f64) -> Result<f64, CosmoError> {
        check_scale_factor(a)?;
        if let Some(a_max) = self.max_scale_factor()
            && a >= a_max
        {
            return Err(CosmoError::NotExpanding { a, a_max });
        }
        let z = 1.0 / a - 1.0;
        let (om, ol) = (self.omega_m_at(z), self.omega_lambda_at(z));
        Ok(2.5 * om * a / cpt_braces(om, ol))
    }
}

/// The braces of the CPT fit, Ω_m^{4/7} − Ω_Λ + (1 + Ω_m/2)(1 + Ω_Λ/70), at one epoch.
pub(crate) fn cpt_braces(om: f64, ol: f64) -> f64 {
    om.powf(4.0 / 7.0) - ol + (1.0 + 0.5 * om) * (1.0 + ol / 70.0)
}
