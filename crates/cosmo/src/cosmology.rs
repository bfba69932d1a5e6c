//! The validated background cosmology [`Cosmology`], its presets, E(z) and the density
//! parameters Ω_m(z), Ω_Λ(z), Ω_k(z), and the turn-around condition of a shell in it: the
//! smallest positive root of the cubic eq:cubic_ta ([`turnaround_radius`]) and the critical
//! seed eq:di_ai_cr below which it has none ([`critical_seed`]).
//!
//! The cubic lives here, not with the orbit, because the background is itself its zero-seed
//! case: [`Cosmology::new`] rejects a bounce and [`Cosmology::recollapse_scale_factor`] finds
//! a_max through it, so every module above (orbit, seed, age, growth) depends on this one and
//! none of them back (the module graph is checked acyclic in tests/module_cycles.rs).
//!
//! ```
//! use cosmo::Cosmology;
//! let c = Cosmology::wmap7();
//! assert!((c.omega_m_at(0.0) - 0.27).abs() < 1e-15);
//! assert!(c.omega_k().abs() < 1e-12);
//! ```

use std::f64::consts::PI;

use crate::error::CosmoError;

/// |Ω_k| below which a cosmology counts as flat ([`Cosmology::is_flat`]): the round-off of
/// 1 − Ω_m − Ω_Λ for decimal inputs is ~1e-16, and no fit used here distinguishes curvature
/// this small.
pub const FLAT_TOLERANCE: f64 = 1e-12;
/// WMAP7 Hubble parameter h = H0/(100 km/s/Mpc), the paper's value.
const WMAP7_H: f64 = 0.7;
/// WMAP7 baryon density parameter, the paper's value.
const WMAP7_OMEGA_B: f64 = 0.046;
/// WMAP7 matter density parameter, the paper's value.
const WMAP7_OMEGA_M: f64 = 0.27;
/// WMAP7 σ8, the paper's value.
const WMAP7_SIGMA8: f64 = 0.81;
/// WMAP7 scalar spectral index, the paper's value.
const WMAP7_N_S: f64 = 0.97;
/// Newton iterations for the turn-around root (safeguarded; linear convergence only at a
/// double root, where 60 halvings reach round-off).
const MAX_ROOT_STEPS: usize = 200;

/// The six input parameters of a [`Cosmology`]; Ω_k = 1 − Ω_m − Ω_Λ is derived, never stored.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CosmologyParams {
    /// Present-day matter density parameter Ω_m (> 0).
    pub omega_m: f64,
    /// Present-day vacuum density parameter Ω_Λ (≥ 0).
    pub omega_lambda: f64,
    /// Dimensionless Hubble parameter h = H0/(100 km s⁻¹ Mpc⁻¹) (> 0).
    pub h: f64,
    /// Present-day baryon density parameter Ω_b (0 ≤ Ω_b < Ω_m).
    pub omega_b: f64,
    /// Amplitude σ8 of the linear power spectrum at 8 Mpc/h, z = 0 (> 0).
    pub sigma8: f64,
    /// Scalar spectral index n_s (finite).
    pub n_s: f64,
}

impl CosmologyParams {
    /// Largest Ω_m and Ω_Λ: ten times the critical density is far from any universe
    /// considered (the observed values are ≈ 0.3 and 0.7), and keeps Ω_k = 1 − Ω_m − Ω_Λ and
    /// the background's cubic Ω_Λa³ + Ω_k a + Ω_m far from overflow (Ω_m = 10³⁰⁸ made a
    /// "bouncing universe" of rounding).
    pub const MAX_DENSITY: f64 = 10.0;
    /// Allowed h: H₀ from 10 to 200 km/s/Mpc covers every value ever proposed.
    pub const H_RANGE: (f64, f64) = (0.1, 2.0);
    /// Largest σ8: 5 (observed ≈ 0.8); beyond, halos of every mass are ν ≪ 1 fluctuations
    /// of a field non-linear far above 8 Mpc/h, and peaks lose their meaning.
    pub const MAX_SIGMA8: f64 = 5.0;
    /// Allowed n_s: 0 to 2 (observed 0.965), every tilt considered for the primordial
    /// spectrum P ∝ k^{n_s}.
    pub const N_S_RANGE: (f64, f64) = (0.0, 2.0);

    /// Checks every parameter against its range: 0 < Ω_m ≤ [`Self::MAX_DENSITY`],
    /// 0 ≤ Ω_Λ ≤ [`Self::MAX_DENSITY`] (a negative Λ is not supported), h in
    /// [`Self::H_RANGE`], 0 ≤ Ω_b < Ω_m, 0 < σ8 ≤ [`Self::MAX_SIGMA8`], n_s in
    /// [`Self::N_S_RANGE`]; NaN and infinities are outside every range.
    ///
    /// # Errors
    /// [`CosmoError::InvalidParameter`] naming the first parameter outside its range.
    pub fn check(&self) -> Result<(), CosmoError> {
        let p = self;
        check(
            "omega_m",
            p.omega_m,
            p.omega_m > 0.0 && p.omega_m <= Self::MAX_DENSITY,
            "0 < Ω_m ≤ 10",
        )?;
        check(
            "omega_lambda",
            p.omega_lambda,
            (0.0..=Self::MAX_DENSITY).contains(&p.omega_lambda),
            "0 ≤ Ω_Λ ≤ 10 (a negative Λ is not supported)",
        )?;
        check(
            "h",
            p.h,
            (Self::H_RANGE.0..=Self::H_RANGE.1).contains(&p.h),
            "0.1 ≤ h ≤ 2",
        )?;
        check(
            "omega_b",
            p.omega_b,
            p.omega_b >= 0.0 && p.omega_b < p.omega_m,
            "0 ≤ Ω_b < Ω_m",
        )?;
        check(
            "sigma8",
            p.sigma8,
            p.sigma8 > 0.0 && p.sigma8 <= Self::MAX_SIGMA8,
            "0 < σ8 ≤ 5",
        )?;
        check(
            "n_s",
            p.n_s,
            (Self::N_S_RANGE.0..=Self::N_S_RANGE.1).contains(&p.n_s),
            "0 ≤ n_s ≤ 2",
        )
    }
}

/// A validated Friedmann–Lemaître background with matter, a cosmological constant and
/// curvature (eq:friedmann); Ω_k = 1 − Ω_m − Ω_Λ.
///
/// Validity: Ω_m > 0 and Ω_Λ ≥ 0 (a negative Λ is not supported), and the universe must have
/// a big bang (H² > 0 for all 0 < a ≤ 1; bouncing universes are rejected with
/// [`CosmoError::NoBigBang`]). Closed universes that recollapse in the future are accepted;
/// functions of a scale factor beyond the maximum a_max give [`CosmoError::NotExpanding`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cosmology {
    p: CosmologyParams,
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), CosmoError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(CosmoError::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}

impl Cosmology {
    /// Validates the parameters and builds the cosmology.
    ///
    /// # Errors
    /// [`CosmoError::InvalidParameter`] naming the first parameter outside its range
    /// ([`CosmologyParams::check`]); [`CosmoError::NoBigBang`] for a bouncing universe.
    pub fn new(p: CosmologyParams) -> Result<Cosmology, CosmoError> {
        p.check()?;
        let c = Cosmology { p };
        // H²(a)·a³/H0² = Ω_Λa³ + Ω_k a + Ω_m (eq:cubic_ta with zero seed): a root below 1 means
        // the background was contracting before it expanded (no big bang).
        if let Some(a_bounce) = c.max_scale_factor()
            && a_bounce <= 1.0
        {
            return Err(CosmoError::NoBigBang {
                omega_m: p.omega_m,
                omega_lambda: p.omega_lambda,
                a_bounce,
            });
        }
        Ok(c)
    }

    /// A cosmology with the given Ω_m and Ω_Λ and the paper's WMAP7 values of h, σ8 and n_s;
    /// Ω_b = (0.046/0.27)·Ω_m keeps the WMAP7 baryon fraction.
    ///
    /// # Errors
    /// As [`Cosmology::new`].
    pub fn with_densities(omega_m: f64, omega_lambda: f64) -> Result<Cosmology, CosmoError> {
        Cosmology::new(CosmologyParams {
            omega_m,
            omega_lambda,
            h: WMAP7_H,
            omega_b: WMAP7_OMEGA_B / WMAP7_OMEGA_M * omega_m,
            sigma8: WMAP7_SIGMA8,
            n_s: WMAP7_N_S,
        })
    }

    /// Einstein–de Sitter: Ω_m = 1, Ω_Λ = 0; h, σ8, n_s are the WMAP7 values and
    /// Ω_b = 0.046/0.27 ≈ 0.170 keeps the WMAP7 baryon fraction.
    #[doc(alias = "E-dS")]
    pub fn eds() -> Cosmology {
        Cosmology {
            p: CosmologyParams {
                omega_m: 1.0,
                omega_lambda: 0.0,
                h: WMAP7_H,
                omega_b: WMAP7_OMEGA_B / WMAP7_OMEGA_M,
                sigma8: WMAP7_SIGMA8,
                n_s: WMAP7_N_S,
            },
        }
    }

    /// The paper's cosmology (WMAP7): Ω_m 0.27, Ω_b 0.046, Ω_Λ 0.73, σ8 0.81, n_s 0.97, h 0.7.
    pub fn wmap7() -> Cosmology {
        Cosmology {
            p: CosmologyParams {
                omega_m: WMAP7_OMEGA_M,
                omega_lambda: 0.73,
                h: WMAP7_H,
                omega_b: WMAP7_OMEGA_B,
                sigma8: WMAP7_SIGMA8,
                n_s: WMAP7_N_S,
            },
        }
    }

    /// Planck 2018 (paper VI, Table 2, TT,TE,EE+lowE+lensing+BAO): Ω_m 0.3111, Ω_Λ 0.6889,
    /// h 0.6766, Ω_b = 0.02242/h² ≈ 0.04897, σ8 0.8102, n_s 0.9665.
    pub fn planck18() -> Cosmology {
        let h = 0.6766;
        Cosmology {
            p: CosmologyParams {
                omega_m: 0.3111,
                omega_lambda: 0.6889,
                h,
                omega_b: 0.02242 / (h * h),
                sigma8: 0.8102,
                n_s: 0.9665,
            },
        }
    }

    /// The input parameters.
    pub fn params(&self) -> CosmologyParams {
        self.p
    }
    /// Present-day matter density parameter Ω_m.
    #[doc(alias = "Omega_m")]
    pub fn omega_m(&self) -> f64 {
        self.p.omega_m
    }
    /// Present-day vacuum density parameter Ω_Λ.
    #[doc(alias = "Omega_Lambda")]
    pub fn omega_lambda(&self) -> f64 {
        self.p.omega_lambda
    }
    /// Present-day curvature parameter Ω_k = 1 − Ω_m − Ω_Λ (derived).
    #[doc(alias = "Omega_k")]
    pub fn omega_k(&self) -> f64 {
        1.0 - self.p.omega_m - self.p.omega_lambda
    }
    /// Whether |Ω_k| ≤ [`FLAT_TOLERANCE`]: the one test of flatness every crate uses (for the
    /// fits that hold only for flat cosmologies).
    pub fn is_flat(&self) -> bool {
        self.omega_k().abs() <= FLAT_TOLERANCE
    }
    /// Dimensionless Hubble parameter h.
    pub fn h(&self) -> f64 {
        self.p.h
    }
    /// Present-day baryon density parameter Ω_b.
    pub fn omega_b(&self) -> f64 {
        self.p.omega_b
    }
    /// σ8, the linear rms overdensity in 8 Mpc/h spheres at z = 0.
    pub fn sigma8(&self) -> f64 {
        self.p.sigma8
    }
    /// Scalar spectral index n_s.
    pub fn n_s(&self) -> f64 {
        self.p.n_s
    }

    /// a²·E²(a)·… the bracket of eq:friedmann, B(a) = Ω_m/a + Ω_Λa² + Ω_k = (a·H/H0)².
    #[inline]
    pub(crate) fn bracket(&self, a: f64) -> f64 {
        self.p.omega_m / a + self.p.omega_lambda * a * a + self.omega_k()
    }

    /// The largest scale factor reached by the expanding background: the smallest positive
    /// root of Ω_Λa³ + Ω_k a + Ω_m (None for a universe that expands for ever).
    pub(crate) fn max_scale_factor(&self) -> Option<f64> {
        // The background obeys eq:eq_of_motion with zero seed: a_max is its "turn-around".
        turnaround_radius(self, 0.0).ok()
    }

    /// The scale factor a_max at which a closed universe stops expanding, if it does.
    ///
    /// `None` for a universe that expands for ever. Always > 1 (bounces are rejected).
    pub fn recollapse_scale_factor(&self) -> Option<f64> {
        self.max_scale_factor()
    }

    /// E²(a) = Ω_m a⁻³ + Ω_k a⁻² + Ω_Λ, or `None` where it is not positive (past a_max) or a
    /// is not a scale factor.
    fn e2_of_a(&self, a: f64) -> Option<f64> {
        if a.is_nan() || a < 0.0 {
            return None;
        }
        if a == 0.0 {
            return Some(f64::INFINITY);
        }
        let e2 = self.bracket(a) / (a * a);
        (e2 > 0.0).then_some(e2)
    }

    /// Ω_m a⁻³ / E², Ω_Λ / E², Ω_k a⁻² / E² at scale factor a, written so that a → 0 is exact.
    fn fractions(&self, a: f64) -> Option<(f64, f64, f64)> {
        self.e2_of_a(a)?;
        // Multiply numerator and denominator by a³: all three terms stay finite as a → 0.
        let (om, ol, ok) = (self.p.omega_m, self.p.omega_lambda, self.omega_k());
        let den = om + ok * a + ol * a * a * a;
        Some((om / den, ol * a * a * a / den, ok * a / den))
    }

    /// The normalised expansion rate E(z) = H(z)/H0 = √(Ω_m(1+z)³ + Ω_k(1+z)² + Ω_Λ).
    ///
    /// Defined for z > −1 in the expanding era (always for z ≥ 0); `z = ∞` gives ∞. Outside
    /// that domain (z ≤ −1, NaN, or a = 1/(1+z) past the recollapse a_max) there is no
    /// expanding background and 0 is returned. Why not a `Result`: these four are total
    /// functions for plotting and for the fits, and every physics caller passes a collapse
    /// redshift that `seed_exact` (or `check_redshift`) has already validated — a z_c past
    /// the recollapse has no seed, so it errors there first.
    pub fn e_of_z(&self, z: f64) -> f64 {
        self.e2_of_a(scale_factor_of_z(z)).map_or(0.0, f64::sqrt)
    }

    /// Ω_m(z) = Ω_m(1+z)³/E²(z) (the paper's Ω_m(z) below eq:delta_c_gen).
    ///
    /// Domain as [`Cosmology::e_of_z`]; outside it 0 is returned. Ω_m(∞) = 1.
    pub fn omega_m_at(&self, z: f64) -> f64 {
        self.fractions(scale_factor_of_z(z)).map_or(0.0, |f| f.0)
    }

    /// Ω_Λ(z) = Ω_Λ/E²(z).
    ///
    /// Domain as [`Cosmology::e_of_z`]; outside it 0 is returned.
    pub fn omega_lambda_at(&self, z: f64) -> f64 {
        self.fractions(scale_factor_of_z(z)).map_or(0.0, |f| f.1)
    }

    /// Ω_k(z) = Ω_k(1+z)²/E²(z) = 1 − Ω_m(z) − Ω_Λ(z).
    ///
    /// Domain as [`Cosmology::e_of_z`]; outside it 0 is returned.
    pub fn omega_k_at(&self, z: f64) -> f64 {
        self.fractions(scale_factor_of_z(z)).map_or(0.0, |f| f.2)
    }
}

/// The critical seed (δ̄_i/a_i)_cr = (3/(10Ω_m))[2Ω_k + 3(2Ω_ΛΩ_m²)^{1/3}] (eq:di_ai_cr):
/// shells with a seed at or below it never turn around (eq:cubic_ta has no positive root).
///
/// E-dS: 0. Negative for closed universes without Λ (every shell, even an underdense one,
/// recollapses with the background).
#[doc(alias = "di_ai_cr")]
pub fn critical_seed(cosmo: &Cosmology) -> f64 {
    let (om, ol, ok) = (cosmo.omega_m(), cosmo.omega_lambda(), cosmo.omega_k());
    0.3 / om * (2.0 * ok + 3.0 * (2.0 * ol * om * om).cbrt())
}

/// 𝔵_TA(d): the smallest positive root of eq:cubic_ta,
/// Ω_Λ𝔵³ + (Ω_k − 5dΩ_m/3)𝔵 + Ω_m = 0, the turn-around radius of a shell with seed d.
///
/// Solved robustly: with c = Ω_k − 5dΩ_m/3 < 0 the cubic decreases on [0, λ_min],
/// λ_min = √(−c/3Ω_Λ), and has a root there iff P(λ_min) = Ω_m + (2/3)cλ_min < 0 (the same
/// condition as d > eq:di_ai_cr); the trigonometric closed form is then polished by
/// Newton steps kept inside that bracket. E-dS: 𝔵_TA = (5d/3)⁻¹ (eq:xta_eds). Existence is
/// decided by the same inequality as eq:di_ai_cr rather than by a discriminant, and no
/// allocation is needed; the general [`numerics::smallest_positive_root`] is the
/// independent path in the tests (agreement ~1e-14, ~1e-11 within 1e-10 of the critical seed,
/// where the root is ill-conditioned).
///
/// # Errors
/// [`CosmoError::InvalidParameter`] for a non-finite seed, [`CosmoError::NoTurnaround`] when
/// there is no positive root.
#[doc(alias = "x_ta")]
pub fn turnaround_radius(cosmo: &Cosmology, d: f64) -> Result<f64, CosmoError> {
    if !d.is_finite() {
        return Err(CosmoError::InvalidParameter {
            name: "seed",
            value: d,
            allowed: "finite",
        });
    }
    let (om, ol) = (cosmo.omega_m(), cosmo.omega_lambda());
    let c = cosmo.omega_k() - 5.0 / 3.0 * d * om;
    let none = || CosmoError::NoTurnaround {
        seed: d,
        critical: critical_seed(cosmo),
    };
    if c.is_nan() || c >= 0.0 {
        return Err(none());
    }
    if ol == 0.0 {
        return Ok(om / -c);
    }
    let lam_min = (-c / (3.0 * ol)).sqrt();
    if om + 2.0 / 3.0 * c * lam_min >= 0.0 {
        return Err(none());
    }
    // Trigonometric root of λ³ + pλ + q (p = c/Ω_Λ, q = Ω_m/Ω_Λ): the smallest positive one
    // is 2λ_min cos(θ/3 − 2π/3), cos θ = (3q/2p)√(−3/p).
    let (p, q) = (c / ol, om / ol);
    let arg = (1.5 * q / p * (-3.0 / p).sqrt()).clamp(-1.0, 1.0);
    let theta = arg.acos();
    let mut x = 2.0 * lam_min * (theta / 3.0 - 2.0 * PI / 3.0).cos();
    let (mut lo, mut hi) = (0.0, lam_min);
    if !(x > lo && x < hi) {
        x = om / -c;
    }
    for _ in 0..MAX_ROOT_STEPS {
        let f = (ol * x * x + c) * x + om;
        if f == 0.0 {
            return Ok(x);
        }
        if f > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let df = 3.0 * ol * x * x + c;
        let mut next = x - f / df;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - x).abs() <= 2.0 * f64::EPSILON * x {
            return Ok(next);
        }
        x = next;
    }
    // Every step is a Newton step inside the bracket or halves it; Newton converges
    // quadratically at this simple root, so this is reached only if the bracket had to be
    // halved ~MAX_ROOT_STEPS times: for a root below 2^{-200}·λ_min (a seed ≳ 1e60).
    Err(CosmoError::NoConvergence {
        what: "turn-around radius (eq:cubic_ta)",
        detail: format!("seed {d}: bracket [{lo:e}, {hi:e}] after {MAX_ROOT_STEPS} steps"),
    })
}

/// a = 1/(1+z); NaN for z ≤ −1 or NaN (rejected by the callers), 0 for z = ∞.
pub(crate) fn scale_factor_of_z(z: f64) -> f64 {
    if z > -1.0 { 1.0 / (1.0 + z) } else { f64::NAN }
}

/// Validates a scale factor argument: finite and > 0.
pub(crate) fn check_scale_factor(a: f64) -> Result<(), CosmoError> {
    check("a", a, a > 0.0, "finite and > 0")
}

/// Validates a redshift argument: finite and > −1.
pub(crate) fn check_redshift(name: &'static str, z: f64) -> Result<(), CosmoError> {
    check(name, z, z > -1.0, "finite and > -1")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off of a few operations on numbers of order one.
    const ROUNDOFF: f64 = 1e-14;

    #[test]
    fn density_parameters_sum_to_one_at_any_redshift() {
        // Ω_m(z) + Ω_Λ(z) + Ω_k(z) = 1 is the Friedmann equation divided by H².
        let c = Cosmology::with_densities(0.5, 0.7).unwrap();
        for z in [0.0, 0.3, 1.0, 10.0, 1e3] {
            let s = c.omega_m_at(z) + c.omega_lambda_at(z) + c.omega_k_at(z);
            assert!((s - 1.0).abs() < ROUNDOFF, "z = {z}: {s}");
        }
        assert_eq!(c.omega_m_at(f64::INFINITY), 1.0);
    }

    #[test]
    fn e_of_z_matches_the_direct_polynomial() {
        // Two ways of writing E²: via a = 1/(1+z) and via (1+z) powers.
        let c = Cosmology::with_densities(0.3, 0.6).unwrap();
        for z in [0.0f64, 0.5, 2.0, 30.0] {
            let zp = 1.0 + z;
            let direct = (0.3 * zp.powi(3) + 0.1 * zp * zp + 0.6).sqrt();
            assert!((c.e_of_z(z) / direct - 1.0).abs() < ROUNDOFF);
        }
        assert!((c.e_of_z(0.0) - 1.0).abs() < ROUNDOFF);
    }

    #[test]
    fn bad_parameters_name_the_parameter() {
        let mut p = Cosmology::wmap7().params();
        p.omega_m = -0.1;
        match Cosmology::new(p) {
            Err(CosmoError::InvalidParameter { name, value, .. }) => {
                assert_eq!(name, "omega_m");
                assert_eq!(value, -0.1);
            }
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
        let mut p = Cosmology::wmap7().params();
        p.h = f64::NAN;
        assert!(matches!(
            Cosmology::new(p),
            Err(CosmoError::InvalidParameter { name: "h", .. })
        ));
        let mut p = Cosmology::wmap7().params();
        p.omega_b = 0.5;
        assert!(matches!(
            Cosmology::new(p),
            Err(CosmoError::InvalidParameter {
                name: "omega_b",
                ..
            })
        ));
        type Spoil = fn(&mut CosmologyParams);
        let bad: [(&str, Spoil); 5] = [
            ("omega_lambda", |p| p.omega_lambda = -0.1),
            ("omega_m", |p| p.omega_m = f64::INFINITY),
            ("sigma8", |p| p.sigma8 = 0.0),
            ("n_s", |p| p.n_s = f64::NEG_INFINITY),
            ("omega_b", |p| p.omega_b = -1e-3),
        ];
        for (name, spoil) in bad {
            let mut p = Cosmology::wmap7().params();
            spoil(&mut p);
            match Cosmology::new(p) {
                Err(CosmoError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: expected InvalidParameter, got {other:?}"),
            }
        }
        assert!(matches!(
            Cosmology::with_densities(f64::NAN, 0.7),
            Err(CosmoError::InvalidParameter {
                name: "omega_m",
                ..
            })
        ));
    }

    #[test]
    fn bouncing_universe_is_rejected() {
        // Ω_m = 0.05, Ω_Λ = 2: Ω_Λa³ + Ω_k a + Ω_m = 2a³ − 1.05a + 0.05 vanishes at a ≈ 0.048.
        assert!(matches!(
            Cosmology::with_densities(0.05, 2.0),
            Err(CosmoError::NoBigBang { .. })
        ));
    }

    #[test]
    fn presets_are_valid() {
        for c in [Cosmology::eds(), Cosmology::wmap7(), Cosmology::planck18()] {
            assert_eq!(Cosmology::new(c.params()), Ok(c));
        }
        assert!((Cosmology::planck18().omega_b() - 0.04897).abs() < 1e-5);
    }
}
