//! Quadrature on the unit interval, made for the integrable end-point cusps of halo profiles.
//!
//! The default energies of [`FinalProfile`] use
//! [`potential_energy_by_quadrature`] (eq:zeta) and [`lambda_potential_energy_by_quadrature`]
//! (eq:U_lam_non_dim): tanh-sinh (double-exponential) quadrature on geometrically shrinking
//! panels toward w = 0. Tanh-sinh is insensitive to algebraic end-point singularities (the 1/w
//! density cusp of NFW and Hernquist, the w^α kink of Einasto) and the panels resolve a scale
//! radius down to w ≈ 1e-3.
//!
//! The rule is `numerics::TanhSinh` with the settings below; its nodes keep their distance
//! to an end at 0 (the `quadrature` crate's `c·t + d` nodes give ∫₀¹ w^{−1/2} dw = 2 − 8e-9,
//! and its stopping heuristic left 4.5e-14 on ∫₀¹ c/(1+cw)² dw at c = 500).

use numerics::TanhSinh;

use crate::FinalProfile;

/// The rule for halo profiles: nodes to t = 4, where the weight is ~1e-37 (nothing is
/// truncated); a change below 1e-12 between halvings, trusted from level 3 (step 1/16), to
/// level 10 (step 1/2048); the error after a converged level is about the change squared.
const PROFILE_RULE: TanhSinh = TanhSinh {
    t_max: 4.0,
    tolerance: 1e-12,
    min_level: 3,
    max_level: 10,
};

/// Break points of the unit interval: a factor 4 apart down to 4⁻⁵ ≈ 1e-3, so a profile's
/// scale radius 1/c lies well inside one panel for concentrations up to ~1000.
const BREAKS: [f64; 7] = [
    0.0,
    1.0 / 1024.0,
    1.0 / 256.0,
    1.0 / 64.0,
    1.0 / 16.0,
    1.0 / 4.0,
    1.0,
];

/// ∫_a^b f by tanh-sinh quadrature (one panel), to ~1e-15 relative for integrands analytic
/// inside (a, b); integrable algebraic singularities at a or b are allowed.
///
/// The nodes never reach a or b; a non-finite integrand value (an overflow of a density's
/// cusp at a node within ~1e-37 of w = 0, whose share of the integral is below that) counts
/// as zero.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let Ok(estimate) = PROFILE_RULE.integrate(a, b, |x| {
        let v = f(x);
        Ok::<_, std::convert::Infallible>(if v.is_finite() { v } else { 0.0 })
    });
    estimate.value
}

/// ∫_0^w f over the panels of the unit interval that lie below `w` (0 ≤ w ≤ 1).
pub fn integrate_from_zero(f: impl Fn(f64) -> f64, w: f64) -> f64 {
    let mut sum = 0.0;
    for pair in BREAKS.windows(2) {
        let (lo, hi) = (pair[0], pair[1]);
        if lo >= w {
            break;
        }
        sum += integrate(&f, lo, hi.min(w));
    }
    sum
}

/// 𝒰 = 5∫₀¹ 𝓜(w) ϱ(w) w dw by quadrature (eq:zeta); the default of
/// [`FinalProfile::potential_energy`], public so closed forms can be checked against it.
#[doc(alias = "U_vir")]
pub fn potential_energy_by_quadrature<P: FinalProfile + ?Sized>(profile: &P) -> f64 {
    5.0 * integrate_from_zero(|w| profile.enclosed_mass(w) * profile.density(w) * w, 1.0)
}

/// 𝒰^Λ = 5∫₀¹ ϱ(w) w⁴ dw by quadrature (eq:U_lam_non_dim); the default of
/// [`FinalProfile::lambda_potential_energy`].
#[doc(alias = "U_vir_Lambda")]
pub fn lambda_potential_energy_by_quadrature<P: FinalProfile + ?Sized>(profile: &P) -> f64 {
    5.0 * integrate_from_zero(|w| profile.density(w) * w.powi(4), 1.0)
}

/// 𝓜(w) = 3∫₀^w ϱ(t) t² dt by quadrature (eq:def_m with eq:def_rho): the mass a density
/// implies, for checking closed-form masses.
pub fn enclosed_mass_by_quadrature<P: FinalProfile + ?Sized>(profile: &P, w: f64) -> f64 {
    3.0 * integrate_from_zero(|t| profile.density(t) * t * t, w.clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tanh-sinh reaches machine precision on these; allow a few ulps of O(1) results.
    const QUAD_TOL: f64 = 2e-15;

    #[test]
    fn integrates_inverse_sqrt_cusp() {
        // ∫₀¹ w^{-1/2} dw = 2 exactly.
        let v = integrate_from_zero(|w| 1.0 / w.sqrt(), 1.0);
        assert!((v - 2.0).abs() < QUAD_TOL, "{v}");
    }

    #[test]
    fn integrates_log_cusp() {
        // ∫₀¹ ln w dw = −1 exactly.
        let v = integrate_from_zero(f64::ln, 1.0);
        assert!((v + 1.0).abs() < QUAD_TOL, "{v}");
    }

    #[test]
    fn integrates_scale_radius_structure() {
        // ∫₀¹ c/(1+cw)² dw = c/(1+c), c = 500: a feature at w = 1/500.
        let c = 500.0;
        let v = integrate_from_zero(|w| c / (1.0 + c * w).powi(2), 1.0);
        assert!((v - c / (1.0 + c)).abs() < QUAD_TOL, "{v}");
    }

    #[test]
    fn partial_interval_matches_antiderivative() {
        // ∫₀^0.3 3t² dt = 0.027, crossing several panels.
        let v = integrate_from_zero(|t| 3.0 * t * t, 0.3);
        assert!((v - 0.027).abs() < QUAD_TOL, "{v}");
    }
}
