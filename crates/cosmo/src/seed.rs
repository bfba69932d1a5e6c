//! The seed δ̄_i(R_i)/a_i of a perturbation collapsing at z_c: exact (eq:collapse_time =
//! eq:friedmann), the fit eq:fitting_di_ai (corrected), the critical seed eq:di_ai_cr and the
//! linear collapse threshold δ_c(z_c).
//!
//! ```
//! use cosmo::{Cosmology, seed_exact};
//! // E-dS: seed = (3/5)(3π/2)^{2/3}(1 + z_c).
//! let s = seed_exact(&Cosmology::eds(), 1.0).unwrap();
//! let exact = 0.6 * (1.5 * std::f64::consts::PI).powf(2.0 / 3.0) * 2.0;
//! assert!((s / exact - 1.0).abs() < 1e-12);
//! ```

// eq:di_ai_cr lives in `cosmology` beside eq:cubic_ta, whose errors report it; re-exported so
// `cosmo::seed::critical_seed` stays a path.
pub use crate::cosmology::critical_seed;
use crate::cosmology::{Cosmology, check_redshift};
use crate::error::CosmoError;
use crate::growth::cpt_braces;
use crate::orbit::ShellOrbit;

/// Steps of the bracket search in [`seed_exact`] (each doubles or halves the distance to the
/// critical seed: 200 steps span any representable range).
const MAX_BRACKET_STEPS: usize = 200;
/// Brent iterations in [`seed_exact`].
const MAX_BRENT_STEPS: usize = 200;

/// The exact seed δ̄_i(R_i)/a_i of a perturbation collapsing at redshift z_c: the root of
/// 2𝓘(0, 𝔵_ta(d), d) = H0·t(a_c) (eq:collapse_time = eq:friedmann), a_c = 1/(1 + z_c).
///
/// The turn-around time decreases monotonically with d (sec. spherical_collapse), so the root
/// is bracketed above the critical seed and found by Brent's method to ~1e-15 relative.
/// E-dS: (3/5)(3π/2)^{2/3}(1 + z_c).
///
/// # Errors
/// [`CosmoError::InvalidParameter`] naming `z_c` unless finite and > −1;
/// [`CosmoError::NotExpanding`] if the background never reaches a_c;
/// [`CosmoError::NoConvergence`] if no bracket or root is found.
#[doc(alias = "delta_i/a_i")]
pub fn seed_exact(cosmo: &Cosmology, z_c: f64) -> Result<f64, CosmoError> {
    check_redshift("z_c", z_c)?;
    let a_c = 1.0 / (1.0 + z_c);
    let t_c = cosmo.age(a_c)?;
    let d_cr = critical_seed(cosmo);
    // ln(collapse time / t_c): decreasing in d, +∞ at d_cr.
    let mismatch = |d: f64| -> Option<f64> {
        let orbit = ShellOrbit::new(cosmo, d).ok()?;
        Some((orbit.collapse_time() / t_c).ln())
    };
    let no_bracket = |detail: String| CosmoError::NoConvergence {
        what: "seed_exact bracket",
        detail,
    };
    // E-dS relation t_c = π(5d/3)^{-3/2} applied to the actual t_c as a first guess.
    let guess = 0.6 * (std::f64::consts::PI / t_c).powf(2.0 / 3.0);
    let base = if guess > d_cr {
        guess
    } else {
        d_cr + d_cr.abs().max(1.0)
    };
    let mut hi = base;
    let mut steps = 0;
    while mismatch(hi).is_none_or(|m| m > 0.0) {
        hi = d_cr + 2.0 * (hi - d_cr);
        steps += 1;
        if steps > MAX_BRACKET_STEPS || !hi.is_finite() {
            return Err(no_bracket(format!(
                "no upper seed for z_c = {z_c}, t_c = {t_c}"
            )));
        }
    }
    let mut lo = base;
    steps = 0;
    loop {
        match mismatch(lo) {
            Some(m) if m >= 0.0 => break,
            Some(_) => lo = d_cr + 0.5 * (lo - d_cr),
            None => {
                return Err(no_bracket(format!(
                    "seed {lo} too close to the critical {d_cr} for z_c = {z_c}, t_c = {t_c}"
                )));
            }
        }
        steps += 1;
        if steps > MAX_BRACKET_STEPS {
            return Err(no_bracket(format!(
                "no lower seed for z_c = {z_c}, t_c = {t_c}"
            )));
        }
    }
    // Every point of [lo, hi] lies above lo, which has an orbit, so `mismatch` is Some there;
    // the fallback only keeps the closure total.
    let f = |d: f64| mismatch(d).unwrap_or(f64::INFINITY);
    let options = numerics::Brent {
        max_iterations: MAX_BRENT_STEPS,
        ..numerics::Brent::default()
    };
    numerics::brent(f, lo, hi, options).map_err(|e| CosmoError::NoConvergence {
        what: "seed_exact Brent solve",
        detail: format!("{e} in [{lo}, {hi}] for z_c = {z_c}"),
    })
}

/// The amplitude of eq:fitting_di_ai: 0.674588 = 1.68647/(5/2), Mo, van den Bosch & White's
/// δ_c ≈ 1.686 Ω_m(z_c)^0.0055 over the 5/2 of the CPT growth.
const FIT_AMPLITUDE: f64 = 0.674588;

/// The fitted seed eq:fitting_di_ai, **with its printed sign corrected**:
/// δ̄_i/a_i = 0.674588(1+z_c)/Ω_m(z_c)^{0.9945} · {Ω_m(z_c)^{4/7} − Ω_Λ(z_c) +
/// [1 + Ω_m(z_c)/2][1 + Ω_Λ(z_c)/70]}.
///
/// The fit is δ_c(z_c)/D_CPT(z_c) with δ_c = 1.68647 Ω_m(z_c)^{0.0055} (Mo et al.) and the
/// Carroll–Press–Turner growth of App. B, whose braces read Ω_m^{4/7} **−** Ω_Λ + …; the
/// printed eq:fitting_di_ai has **+** Ω_Λ(z_c) (the commented-out draft in the source has
/// the same misprint). For WMAP7 (Ω_m 0.27, Ω_Λ 0.73), against [`seed_exact`]:
///
/// | z_c | exact | corrected fit | printed form |
/// |---|---|---|---|
/// | 0 | 2.203296 | 2.207831 (+0.21%) | 5.829429 (+164.6%) |
/// | 1 | 3.557544 | 3.555491 (−0.058%) | 4.465975 (+25.5%) |
/// | 10 | 18.557830 | 18.557742 (−0.0005%) | 18.587889 (+0.16%) |
///
/// The corrected form reproduces the draft's claim (~0.25% at z_c ≈ 0, orders of magnitude
/// better at high z_c); the printed one does not. Validity: flat cosmologies.
///
/// # Errors
/// [`CosmoError::FitNeedsFlat`] unless [`Cosmology::is_flat`];
/// [`CosmoError::InvalidParameter`] naming `z_c` unless finite and > −1.
pub fn seed_fit(cosmo: &Cosmology, z_c: f64) -> Result<f64, CosmoError> {
    if !cosmo.is_flat() {
        return Err(CosmoError::FitNeedsFlat {
            omega_k: cosmo.omega_k(),
        });
    }
    check_redshift("z_c", z_c)?;
    let (om, ol) = (cosmo.omega_m_at(z_c), cosmo.omega_lambda_at(z_c));
    Ok(FIT_AMPLITUDE * (1.0 + z_c) / om.powf(0.9945) * cpt_braces(om, ol))
}

/// The linear collapse threshold δ_c(z_c) = seed·D(a_c): the linearly extrapolated
/// overdensity at collapse (1.68647 in E-dS; weakly dependent on z_c otherwise).
///
/// # Errors
/// As [`seed_exact`] and [`Cosmology::growth`].
#[doc(alias = "delta_c_lin")]
pub fn linear_collapse_threshold(cosmo: &Cosmology, z_c: f64) -> Result<f64, CosmoError> {
    let seed = seed_exact(cosmo, z_c)?;
    Ok(seed * cosmo.growth(1.0 / (1.0 + z_c))?)
}
