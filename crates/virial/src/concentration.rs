//! Concentration–mass relations c(M, z) of NFW halos: Duffy et al. (2008) and Diemer & Joyce
//! (2019), as Colossus 1.4 (Diemer 2018, ApJS 239, 35) evaluates them.
//!
//! Masses in M_⊙/h, c = R_Δ/r_s. A model gives c in its own mass definitions (200c, vir and
//! 200m for Duffy et al.; 200c for Diemer & Joyce); for any other definition the mass M_Δ is
//! matched as Colossus does it: the native mass M_n whose NFW profile with c_n(M_n) has mass
//! M_Δ in the requested definition is found by a root solve, and that profile's c_Δ is
//! returned ([`convert_nfw`]).
//!
//! ```
//! use virial::{ConcentrationModel, MassDefinition, concentration};
//! let cosmo = cosmo::Cosmology::planck18();
//! let spectrum = peaks::EisensteinHu::new(&cosmo, peaks::EhForm::Wiggles)?;
//! let model: ConcentrationModel = "diemer19".parse()?;
//! let c = concentration(model, &cosmo, &spectrum, 1e12, 0.0, MassDefinition::Critical(200.0))?;
//! assert!((c / 7.97582 - 1.0).abs() < 1e-4); // Colossus 1.4: 7.9758197716
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::mass_definition::{check_redshift, expand_bracket};
use crate::{MassDefinition, VirialError, convert_nfw, nfw_mu};
use cosmo::Cosmology;
use numerics::Brent;
use peaks::{PowerSpectrum, sigma_top_hat, top_hat_radius};
use std::fmt;
use std::str::FromStr;

/// The linear collapse threshold δ_c used for the peak height ν = δ_c/σ(M, z): Colossus's
/// `DELTA_COLLAPSE` = 1.68647, the Einstein–de Sitter value 3(12π)^{2/3}/20 rounded.
pub const DELTA_COLLAPSE: f64 = 1.68647;

/// Step in ln R of the central difference for dlnσ/dlnR: its truncation error h²/6 × the
/// third derivative, measured against a five-point stencil for R = 0.004–40 Mpc/h (EH98,
/// Planck 2018), is ≤ 1e-8, and the quadrature noise of σ(R) (~1e-13 relative) is amplified
/// only to ~1e-10; n_eff is then good to ~2e-8, three orders below what moves c by 1e-5.
const LN_R_STEP: f64 = 5e-4;

/// Absolute tolerance in ln M of the native-mass solve: c varies as M^(−0.1) or slower, so
/// this moves c by ~1e-12 relative, far below any reference, while saving Brent iterations
/// (each is a full evaluation of the model).
const LN_MASS_TOL: f64 = 1e-11;

/// A concentration–mass relation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ConcentrationModel {
    /// Diemer & Joyce (2019, ApJ 871, 168), median relation, native definition 200c
    /// ([`diemer19_c200c`]).
    Diemer19,
    /// Duffy et al. (2008, MNRAS 390, L64), full sample, native definitions 200c, vir and
    /// 200m ([`duffy08`]).
    Duffy08,
}

impl ConcentrationModel {
    /// The model's name as Colossus spells it ("diemer19", "duffy08").
    pub fn name(self) -> &'static str {
        match self {
            Self::Diemer19 => "diemer19",
            Self::Duffy08 => "duffy08",
        }
    }

    /// The mass definitions the model is fitted in; the first is the one others are
    /// converted from (as in Colossus).
    pub fn native_definitions(self) -> &'static [MassDefinition] {
        match self {
            Self::Diemer19 => &[MassDefinition::Critical(200.0)],
            Self::Duffy08 => &[
                MassDefinition::Critical(200.0),
                MassDefinition::Virial,
                MassDefinition::Mean(200.0),
            ],
        }
    }
}

impl fmt::Display for ConcentrationModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ConcentrationModel {
    type Err = VirialError;

    /// "diemer19" or "duffy08" (Colossus's names).
    fn from_str(name: &str) -> Result<Self, VirialError> {
        match name {
            "diemer19" => Ok(Self::Diemer19),
            "duffy08" => Ok(Self::Duffy08),
            _ => Err(VirialError::UnknownConcentrationModel {
                name: name.to_owned(),
            }),
        }
    }
}

/// The concentration c_Δ of a halo of mass M_Δ (M_⊙/h) in definition `mdef` at redshift z,
/// from `model`.
///
/// `spectrum` is the z = 0 linear power spectrum normalised to σ8 (k in h/Mpc), used by
/// Diemer & Joyce (σ(M), n_eff); Duffy et al. ignore it. In a native definition of the model
/// the fit is evaluated directly; otherwise the native mass is solved for (see the module
/// docs), as in Colossus's `concentration.concentration` with the NFW conversion profile.
///
/// # Errors
/// [`VirialError::InvalidArgument`] for M not finite and > 0 or z not finite and > −1;
/// [`VirialError::NoDiemer19Solution`] where Diemer & Joyce's equation has no root;
/// [`VirialError::NoMassMatch`] when no native mass converts to M;
/// [`VirialError::Peaks`] for masses outside the spectrum's range.
pub fn concentration(
    model: ConcentrationModel,
    cosmo: &Cosmology,
    spectrum: &dyn PowerSpectrum,
    mass_msun_h: f64,
    z: f64,
    mdef: MassDefinition,
) -> Result<f64, VirialError> {
    check_mass(mass_msun_h)?;
    check_redshift(z)?;
    let mdef = mdef.checked()?;
    let native = |m: f64, def: MassDefinition| match model {
        ConcentrationModel::Diemer19 => diemer19_c200c(cosmo, spectrum, m, z),
        ConcentrationModel::Duffy08 => duffy08(m, z, def),
    };
    if model.native_definitions().contains(&mdef) {
        return native(mass_msun_h, mdef);
    }
    let from = model.native_definitions()[0];
    // Every (ln M_n, c_Δ) the solve evaluates, so that the root's c_Δ is not computed twice.
    let evaluated = std::cell::RefCell::new(Vec::new());
    // F(ln M_n) = ln M_Δ(M_n) − ln M: zero where the native halo has the requested mass.
    let mass_in_mdef = |ln_m: f64| -> Result<f64, VirialError> {
        let m = ln_m.exp();
        let (m_out, c_out) = convert_nfw(cosmo, z, m, native(m, from)?, from, mdef)?;
        evaluated.borrow_mut().push((ln_m, c_out));
        Ok(m_out.ln() - mass_msun_h.ln())
    };
    // Guess: the native mass with the ratio M_n/M_Δ that the halo of native mass M has.
    let offset = mass_in_mdef(mass_msun_h.ln())?;
    let guess = mass_msun_h.ln() - offset;
    let failure = std::cell::Cell::new(None);
    let f = |ln_m: f64| match mass_in_mdef(ln_m) {
        Ok(v) => v,
        Err(e) => {
            failure.set(Some(e));
            f64::NAN
        }
    };
    // F increases with M_n, so −F is the decreasing function the bracket search wants.
    let (lo, hi) = expand_bracket(&|u| -f(u), guess, 0.05, "native mass M_n").map_err(|e| {
        failure.take().unwrap_or(match e {
            VirialError::RootFinding {
                source: numerics::BrentError::NotBracketed { lo, hi, .. },
                ..
            } => VirialError::NoMassMatch {
                model: model.name(),
                native: from.to_string(),
                mdef: mdef.to_string(),
                mass: mass_msun_h,
                z,
                searched_min: lo.exp(),
                searched_max: hi.exp(),
            },
            other => other,
        })
    })?;
    let ln_native = numerics::brent(
        f,
        lo,
        hi,
        Brent {
            x_relative: 0.0,
            x_absolute: LN_MASS_TOL,
            ..Brent::default()
        },
    )
    .map_err(|source| {
        failure.take().unwrap_or(VirialError::RootFinding {
            what: "native mass M_n",
            source,
        })
    })?;
    if let Some(&(_, c)) = evaluated.borrow().iter().find(|(u, _)| *u == ln_native) {
        return Ok(c);
    }
    let m_native = ln_native.exp();
    let (_, c) = convert_nfw(cosmo, z, m_native, native(m_native, from)?, from, mdef)?;
    Ok(c)
}

/// Duffy et al. (2008, MNRAS 390, L64) eq. 4 with their Table 1 "full" sample (z = 0–2)
/// parameters for NFW fits: c = A (M/M_pivot)^B (1 + z)^C with M_pivot = 2×10¹² M_⊙/h and
/// (A, B, C) = (5.71, −0.084, −0.47) for 200c, (7.85, −0.081, −0.71) for vir and
/// (10.14, −0.081, −1.01) for 200m (Colossus's `modelDuffy08`). Calibrated for
/// 10¹¹ ≤ M ≤ 10¹⁵ M_⊙/h and z ≤ 2 in a WMAP5 cosmology; evaluated anywhere, as Colossus does.
///
/// # Errors
/// [`VirialError::InvalidArgument`] for M or z out of range, or naming the Δ of a definition
/// other than 200c, vir and 200m (use [`concentration`], which converts from 200c as
/// Colossus does, for those).
pub fn duffy08(mass_msun_h: f64, z: f64, mdef: MassDefinition) -> Result<f64, VirialError> {
    check_mass(mass_msun_h)?;
    check_redshift(z)?;
    let (a, b, c) = match mdef {
        MassDefinition::Critical(200.0) => (5.71, -0.084, -0.47),
        MassDefinition::Virial => (7.85, -0.081, -0.71),
        MassDefinition::Mean(200.0) => (10.14, -0.081, -1.01),
        MassDefinition::Critical(d) | MassDefinition::Mean(d) => {
            return Err(VirialError::InvalidArgument {
                name: "Δ of the mass definition for duffy08's direct fit",
                value: d,
                allowed: "200 (200c or 200m) or \"vir\"; other definitions go through \
                          `concentration`, which converts from 200c",
            });
        }
    };
    Ok(a * (mass_msun_h / 2e12).powf(b) * (1.0 + z).powf(c))
}

/// The parameters of the Diemer & Joyce (2019) c–M model: κ (where n_eff is measured),
/// a₀, a₁ (A(n)), b₀, b₁ (B(n)) and c_α (C(α_eff)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diemer19Params {
    /// n_eff is measured at R = κ R_L.
    pub kappa: f64,
    /// A(n) = a₀ [1 + a₁ (n + 3)].
    pub a_0: f64,
    /// See [`Self::a_0`].
    pub a_1: f64,
    /// B(n) = b₀ [1 + b₁ (n + 3)].
    pub b_0: f64,
    /// See [`Self::b_0`].
    pub b_1: f64,
    /// C(α) = 1 − c_α (1 − α).
    pub c_alpha: f64,
}

impl Diemer19Params {
    /// Diemer & Joyce's best fit to the median concentration (Colossus's default statistic).
    pub const MEDIAN: Self = Self {
        kappa: 0.41,
        a_0: 2.45,
        a_1: 1.82,
        b_0: 3.20,
        b_1: 2.30,
        c_alpha: 0.21,
    };
    /// Diemer & Joyce's best fit to the mean concentration.
    pub const MEAN: Self = Self {
        kappa: 0.42,
        a_0: 2.37,
        a_1: 1.74,
        b_0: 3.39,
        b_1: 1.82,
        c_alpha: 0.20,
    };
}

/// The inputs of the Diemer & Joyce model for one halo: peak height, effective slope and
/// effective growth exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diemer19Inputs {
    /// ν = δ_c/σ(R_L, z), with the top-hat σ, R_L = (3M/4πρ̄_m)^{1/3} (comoving Mpc/h) and
    /// δ_c = [`DELTA_COLLAPSE`].
    pub nu: f64,
    /// n_eff = −2 dlnσ/dlnR − 3 at R = κ R_L (Diemer & Joyce's definition through σ(R),
    /// which Colossus evaluates as `powerSpectrumSlopeFromM(..., slope_type = 'sigma')` from
    /// the derivative of its σ(R) spline; here a central difference in ln R, step
    /// 5×10⁻⁴).
    pub n_eff: f64,
    /// α_eff = dlnD/dlna, the growth rate f(z) ([`Cosmology::growth_rate`]).
    pub alpha_eff: f64,
}

impl Diemer19Inputs {
    /// ν, n_eff and α_eff of a halo of mass M200c (M_⊙/h) at redshift z; `kappa` as in
    /// [`Diemer19Params::kappa`].
    ///
    /// # Errors
    /// [`VirialError::InvalidArgument`] for bad M, z or κ; [`VirialError::Peaks`] when R_L or
    /// κR_L is outside the spectrum's range; [`VirialError::Cosmo`] if the growth fails.
    pub fn new(
        cosmo: &Cosmology,
        spectrum: &dyn PowerSpectrum,
        mass_msun_h: f64,
        z: f64,
        kappa: f64,
    ) -> Result<Self, VirialError> {
        check_mass(mass_msun_h)?;
        check_redshift(z)?;
        if !(kappa.is_finite() && kappa > 0.0) {
            return Err(VirialError::InvalidArgument {
                name: "Diemer & Joyce κ",
                value: kappa,
                allowed: "finite and > 0 (0.41 for the median fit)",
            });
        }
        let a = 1.0 / (1.0 + z);
        let growth = cosmo.growth(a)? / cosmo.growth(1.0)?;
        let r_l = top_hat_radius(cosmo, mass_msun_h)?;
        let nu = DELTA_COLLAPSE / (sigma_top_hat(spectrum, r_l)? * growth);
        let ln_r = (kappa * r_l).ln();
        let ln_sigma = |k: f64| -> Result<f64, VirialError> {
            Ok(sigma_top_hat(spectrum, (ln_r + k * LN_R_STEP).exp())?.ln())
        };
        let slope = (ln_sigma(1.0)? - ln_sigma(-1.0)?) / (2.0 * LN_R_STEP);
        Ok(Self {
            nu,
            n_eff: -2.0 * slope - 3.0,
            alpha_eff: cosmo.growth_rate(a)?,
        })
    }
}

/// G(x) = x/μ(x)^{(5+n)/6}, the function of the concentration x that Diemer & Joyce's
/// pseudo-evolution argument yields, with μ the NFW mass function ([`nfw_mu`]).
pub fn diemer19_g(x: f64, n: f64) -> f64 {
    x / nfw_mu(x).powf((5.0 + n) / 6.0)
}

/// Diemer & Joyce's c200c for given (ν, n_eff, α_eff) and parameters:
/// c = C(α_eff) · G⁻¹[A(n_eff)/ν · (1 + ν²/B(n_eff))], with A(n) = a₀[1 + a₁(n + 3)],
/// B(n) = b₀[1 + b₁(n + 3)], C(α) = 1 − c_α(1 − α) and G⁻¹ taken on the ascending branch of
/// G (x above G's minimum), solved by the project's Brent root finder. (Colossus tabulates
/// G⁻¹ on an 80 × 40 grid in (log G, n) over 0.1 ≤ x ≤ 1000 and interpolates.)
///
/// `mass_msun_h` and `z` only label an error.
///
/// # Errors
/// [`VirialError::NoDiemer19Solution`] when the right-hand side is below G's minimum;
/// [`VirialError::RootFinding`] if a solve fails.
pub fn diemer19_from_inputs(
    inputs: Diemer19Inputs,
    params: &Diemer19Params,
    mass_msun_h: f64,
    z: f64,
) -> Result<f64, VirialError> {
    let Diemer19Inputs {
        nu,
        n_eff: n,
        alpha_eff,
    } = inputs;
    let a_n = params.a_0 * (1.0 + params.a_1 * (n + 3.0));
    let b_n = params.b_0 * (1.0 + params.b_1 * (n + 3.0));
    let c_alpha = 1.0 - params.c_alpha * (1.0 - alpha_eff);
    let target = a_n / nu * (1.0 + nu * nu / b_n);
    let p = (5.0 + n) / 6.0;
    // d ln G/d ln x = 1 − p h(x), h(x) = x²/[(1 + x)² μ(x)] falling from 2 (x → 0) to 0:
    // for p > 1/2 G has one minimum, where h = 1/p; for p ≤ 1/2 G rises from x = 0.
    let ln_x_min = if p > 0.5 {
        let slope = |u: f64| {
            let x = u.exp();
            1.0 - p * x * x / ((1.0 + x) * (1.0 + x) * nfw_mu(x))
        };
        // slope rises with u (h falls): −slope is the decreasing function wanted.
        let (lo, hi) = expand_bracket(&|u| -slope(u), 0.0, 2.0, "minimum of G(x)")?;
        numerics::brent(slope, lo, hi, Brent::default()).map_err(|source| {
            VirialError::RootFinding {
                what: "minimum of G(x)",
                source,
            }
        })?
    } else {
        f64::NEG_INFINITY
    };
    let f = |u: f64| diemer19_g(u.exp(), n).ln() - target.ln();
    let minimum = if ln_x_min.is_finite() {
        diemer19_g(ln_x_min.exp(), n)
    } else if p == 0.5 {
        // G → √2 as x → 0 (μ ≈ x²/2) when (5 + n)/6 = 1/2.
        std::f64::consts::SQRT_2
    } else {
        0.0
    };
    let no_solution = || VirialError::NoDiemer19Solution {
        mass: mass_msun_h,
        z,
        target,
        minimum,
        nu,
        n_eff: n,
    };
    if !target.is_finite() || target <= minimum {
        return Err(no_solution());
    }
    // On the ascending branch f rises with u; −f is the decreasing function for the bracket,
    // which must not reach below the minimum.
    let guess = if ln_x_min.is_finite() {
        ln_x_min + 1.0
    } else {
        0.0
    };
    let lo_limit = if ln_x_min.is_finite() {
        ln_x_min
    } else {
        f64::NEG_INFINITY
    };
    let (lo, hi) = expand_bracket(
        &|u| -f(u.max(lo_limit)),
        guess,
        1.0,
        "G⁻¹ in Diemer & Joyce",
    )?;
    let x = numerics::brent(f, lo.max(lo_limit), hi, Brent::default())
        .map(f64::exp)
        .map_err(|source| VirialError::RootFinding {
            what: "G⁻¹ in Diemer & Joyce",
            source,
        })?;
    Ok(c_alpha * x)
}

/// The Diemer & Joyce (2019, ApJ 871, 168) concentration c200c of a halo of mass M200c
/// (M_⊙/h) at redshift z, median relation ([`Diemer19Params::MEDIAN`]), from the peak height,
/// n_eff and α_eff of [`Diemer19Inputs::new`] and the inversion [`diemer19_from_inputs`]:
/// Colossus's `modelDiemer19(M, z, statistic = 'median')`. `spectrum` is the z = 0 linear
/// spectrum normalised to σ8.
///
/// # Errors
/// As [`Diemer19Inputs::new`] and [`diemer19_from_inputs`].
pub fn diemer19_c200c(
    cosmo: &Cosmology,
    spectrum: &dyn PowerSpectrum,
    mass_msun_h: f64,
    z: f64,
) -> Result<f64, VirialError> {
    let params = Diemer19Params::MEDIAN;
    let inputs = Diemer19Inputs::new(cosmo, spectrum, mass_msun_h, z, params.kappa)?;
    diemer19_from_inputs(inputs, &params, mass_msun_h, z)
}

fn check_mass(m: f64) -> Result<f64, VirialError> {
    if m.is_finite() && m > 0.0 {
        Ok(m)
    } else {
        Err(VirialError::InvalidArgument {
            name: "halo mass M (M_⊙/h)",
            value: m,
            allowed: "finite and > 0",
        })
    }
}
