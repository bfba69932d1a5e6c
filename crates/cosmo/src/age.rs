//! The age of the background, H0·t(a) (eq:friedmann), and its inverse a(H0·t).
//!
//! For a universe that expands for ever the integrand of eq:friedmann is made smooth by
//! a = s² (a ≤ 1) and a = eᵘ (a > 1) and integrated adaptively with Gauss–Legendre panels.
//! A closed universe that recollapses at a_max obeys eq:eq_of_motion with zero seed, so its
//! age is the zero-seed [`ShellOrbit`] — the inverse-square-root singularity at a_max is then
//! removed by the same angle substitution as for eq:def_I.
//!
//! ```
//! use cosmo::Cosmology;
//! // E-dS: H0·t = (2/3)a^{3/2}.
//! let t = Cosmology::eds().age(0.25).unwrap();
//! assert!((t - 2.0 / 3.0 * 0.125).abs() < 1e-15);
//! ```

use crate::cosmology::{Cosmology, check_scale_factor};
use crate::error::CosmoError;
use crate::orbit::ShellOrbit;
use numerics::adaptive;

/// Target relative accuracy of the adaptive age quadrature.
const AGE_REL_TOL: f64 = 1e-15;
/// Safeguarded Newton iterations for the inverse (bisection alone needs ~60 for round-off).
const MAX_INVERSE_STEPS: usize = 200;
/// The largest scale factor searched by the inverse; a later time is reported as outside the
/// range (with Λ > 0 the age there is only ~ln(10³⁰⁰)/√Ω_Λ, but no physics lives beyond).
const MAX_SEARCH_A: f64 = 1e300;

impl Cosmology {
    /// For a recollapsing background, a_max and the background as a zero-seed orbit; `None`
    /// for a universe that expands for ever. A double root (the static Einstein limit, a_max
    /// approached only as t → ∞) has no closed orbit and also gives `None`: the general
    /// quadrature holds below a_max.
    fn recollapse_orbit(&self) -> Option<(f64, ShellOrbit)> {
        let a_max = self.max_scale_factor()?;
        ShellOrbit::new(self, 0.0).ok().map(|orbit| (a_max, orbit))
    }

    /// ∫_0^a da'/√B(a') for an ever-expanding background (no root of B below a).
    fn age_quadrature(&self, a: f64) -> Result<f64, CosmoError> {
        let (om, ol, ok) = (self.omega_m(), self.omega_lambda(), self.omega_k());
        // a' = s²: da'/√B = 2s² ds/√(Ω_m + Ω_k s² + Ω_Λ s⁶), smooth at s = 0.
        let inner = |s: f64| {
            let s2 = s * s;
            2.0 * s2 / (om + ok * s2 + ol * s2 * s2 * s2).sqrt()
        };
        let fail = || CosmoError::NoConvergence {
            what: "age quadrature eq:friedmann",
            detail: format!("a = {a}, Ω_m = {om}, Ω_Λ = {ol}"),
        };
        let early = adaptive(&inner, 0.0, a.min(1.0).sqrt(), AGE_REL_TOL).ok_or_else(fail)?;
        if a <= 1.0 {
            return Ok(early);
        }
        // a' = eᵘ: da'/√B = du/E(eᵘ).
        let outer = |u: f64| {
            let x = u.exp();
            x / self.bracket(x).sqrt()
        };
        let late = adaptive(&outer, 0.0, a.ln(), AGE_REL_TOL).ok_or_else(fail)?;
        Ok(early + late)
    }

    /// The age H0·t(a) = ∫_0^a da'/√(Ω_m/a' + Ω_Λa'² + Ω_k) (eq:friedmann), dimensionless.
    ///
    /// Accuracy ~1e-15 relative (flat ΛCDM closed form in the tests). Validity: 0 < a < a_max.
    ///
    /// # Errors
    /// [`CosmoError::InvalidParameter`] for a non-finite or non-positive a;
    /// [`CosmoError::NotExpanding`] if a closed universe recollapses before reaching a.
    #[doc(alias = "t")]
    pub fn age(&self, a: f64) -> Result<f64, CosmoError> {
        check_scale_factor(a)?;
        if let Some(a_max) = self.max_scale_factor()
            && a >= a_max
        {
            return Err(CosmoError::NotExpanding { a, a_max });
        }
        match self.recollapse_orbit() {
            Some((_, orbit)) => Ok(orbit.time_to_radius(a)),
            None => self.age_quadrature(a),
        }
    }

    /// The scale factor a at age H0·t in the expanding era: the inverse of
    /// [`Cosmology::age`] (a = 0 at t = 0).
    ///
    /// # Errors
    /// [`CosmoError::InvalidParameter`] for a non-finite or negative time;
    /// [`CosmoError::TimeOutsideExpansion`] past the maximum expansion of a recollapsing
    /// universe; [`CosmoError::NoConvergence`] if the inversion fails.
    pub fn scale_factor(&self, h0_t: f64) -> Result<f64, CosmoError> {
        if !(h0_t.is_finite() && h0_t >= 0.0) {
            return Err(CosmoError::InvalidParameter {
                name: "h0_t",
                value: h0_t,
                allowed: "finite and >= 0",
            });
        }
        if h0_t == 0.0 {
            return Ok(0.0);
        }
        match self.recollapse_orbit() {
            Some((a_max, orbit)) => {
                let t_max = orbit.turnaround_time();
                if h0_t >= t_max {
                    return Err(CosmoError::TimeOutsideExpansion {
                        h0_t,
                        h0_t_max: t_max,
                    });
                }
                let psi = orbit.angle_at_time(h0_t)?;
                Ok(orbit.radius_at_angle(psi).min(a_max))
            }
            None => self.invert_age(h0_t),
        }
    }

    /// Safeguarded Newton on a for an ever-expanding background; dt/da = 1/√B(a).
    fn invert_age(&self, t: f64) -> Result<f64, CosmoError> {
        let limit = self.max_scale_factor().unwrap_or(f64::INFINITY);
        let mut hi = 1.0f64.min(0.5 * limit);
        let mut t_hi = self.age_quadrature(hi)?;
        let mut lo = 0.0;
        while t_hi < t {
            lo = hi;
            hi = (2.0 * hi).min(0.5 * (hi + limit));
            if hi > MAX_SEARCH_A {
                return Err(CosmoError::TimeOutsideExpansion {
                    h0_t: t,
                    h0_t_max: t_hi,
                });
            }
            t_hi = self.age_quadrature(hi)?;
        }
        // E-dS-like start (t ≈ (2/3)a^{3/2}/√Ω_m), kept inside the bracket.
        let mut a = (1.5 * t * self.omega_m().sqrt()).powf(2.0 / 3.0);
        if !(a > lo && a < hi) {
            a = 0.5 * (lo + hi);
        }
        for _ in 0..MAX_INVERSE_STEPS {
            let r = self.age_quadrature(a)? - t;
            if r == 0.0 {
                return Ok(a);
            }
            if r > 0.0 {
                hi = a;
            } else {
                lo = a;
            }
            let mut next = a - r * self.bracket(a).sqrt();
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - a).abs() <= 2.0 * f64::EPSILON * a {
                return Ok(next);
            }
            a = next;
        }
        Err(CosmoError::NoConvergence {
            what: "Cosmology::scale_factor",
            detail: format!("H0·t = {t}, bracket [{lo}, {hi}]"),
        })
    }
}
