//! Spherical-overdensity mass definitions and the conversion of an NFW halo between them.
//!
//! A halo of mass M_Δ has radius R_Δ inside which its mean density is ρ_Δ(z) = Δ·ρ_ref(z),
//! with ρ_ref the critical density ρ_c(z) = ρ_c,0 E²(z) or the mean matter density
//! ρ_m(z) = Ω_m(z) ρ_c(z) = Ω_m ρ_c,0 (1 + z)³. The spellings are Colossus's ("200c", "200m",
//! "vir"; Diemer 2018, ApJS 239, 35).
//!
//! Units: masses in M_⊙/h; densities ρ_Δ physical, in M_⊙ h² Mpc⁻³ (= (M_⊙/h)(Mpc/h)⁻³);
//! radii R_Δ physical, in Mpc/h. Colossus gives radii in physical kpc/h and densities in
//! M_⊙ h² kpc⁻³: its R is 1000 × ours and its ρ is 10⁻⁹ × ours.
//!
//! ```
//! use virial::{MassDefinition, convert_nfw};
//! let cosmo = cosmo::Cosmology::wmap7();
//! let vir: MassDefinition = "vir".parse()?;
//! let (m_vir, c_vir) = convert_nfw(&cosmo, 0.0, 1e12, 8.0, MassDefinition::Critical(200.0), vir)?;
//! assert!(m_vir > 1e12 && c_vir > 8.0); // R_vir > R_200c today
//! let (m, c) = convert_nfw(&cosmo, 0.0, m_vir, c_vir, vir, "200c".parse()?)?;
//! assert!((m / 1e12 - 1.0).abs() < 1e-12 && (c / 8.0 - 1.0).abs() < 1e-12);
//! # Ok::<(), virial::VirialError>(())
//! ```

use crate::{Overdensity, VirialError, delta_c_bryan_norman};
use cosmo::Cosmology;
use numerics::{Brent, Shortest};
use peaks::RHO_CRIT_MSUN_H_MPC_H3;
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// A spherical-overdensity mass definition: the density contrast Δ and the density it is
/// measured against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassDefinition {
    /// Δ × the critical density ρ_c(z), e.g. `Critical(200.0)` ("200c"). Any finite Δ > 0 is
    /// allowed, so deltac's own Δ_c (relative to critical) is `Critical(delta_c)`.
    Critical(f64),
    /// Δ × the mean matter density ρ_m(z) = Ω_m(z) ρ_c(z), e.g. `Mean(200.0)` ("200m").
    Mean(f64),
    /// The virial overdensity relative to critical from the fit of Bryan & Norman (1998,
    /// ApJ 495, 80, eq. 6), Δ_vir(z) = 18π² + 82x − 39x², x = Ω_m(z) − 1 ("vir", as in
    /// Colossus; [`delta_c_bryan_norman`]).
    Virial,
}

impl MassDefinition {
    /// The definition with its Δ checked.
    ///
    /// # Errors
    /// [`VirialError::InvalidArgument`] when Δ is not finite and > 0.
    pub fn checked(self) -> Result<Self, VirialError> {
        match self {
            Self::Critical(d) | Self::Mean(d) if !(d.is_finite() && d > 0.0) => {
                Err(VirialError::InvalidArgument {
                    name: "mass-definition overdensity Δ",
                    value: d,
                    allowed: "a finite Δ > 0",
                })
            }
            _ => Ok(self),
        }
    }

    /// Δ relative to the critical density ρ_c(z): Δ for [`Self::Critical`], Δ·Ω_m(z) for
    /// [`Self::Mean`], Bryan & Norman's Δ_vir(z) for [`Self::Virial`].
    ///
    /// # Errors
    /// [`VirialError::InvalidArgument`] for a bad Δ or z (finite, > −1);
    /// [`VirialError::FitNotApplicable`] for "vir" in a curved cosmology with Λ.
    pub fn delta_critical(self, cosmo: &Cosmology, z: f64) -> Result<f64, VirialError> {
        check_redshift(z)?;
        Ok(match self.checked()? {
            Self::Critical(d) => d,
            Self::Mean(d) => Overdensity::Mean(d).critical(cosmo, z),
            Self::Virial => delta_c_bryan_norman(cosmo, z)?,
        })
    }

    /// The threshold density ρ_Δ(z) = Δ_crit(z) ρ_c,0 E²(z), physical, in M_⊙ h² Mpc⁻³
    /// (ρ_c,0 = [`RHO_CRIT_MSUN_H_MPC_H3`]).
    ///
    /// # Errors
    /// As [`Self::delta_critical`].
    pub fn density_msun_h_mpc_h3(self, cosmo: &Cosmology, z: f64) -> Result<f64, VirialError> {
        let e = cosmo.e_of_z(z);
        Ok(self.delta_critical(cosmo, z)? * RHO_CRIT_MSUN_H_MPC_H3 * e * e)
    }

    /// The radius R_Δ (physical Mpc/h) of a mass M_Δ (M_⊙/h): M_Δ = (4π/3) ρ_Δ(z) R_Δ³.
    ///
    /// # Errors
    /// As [`Self::delta_critical`]; M must be finite and > 0.
    pub fn radius_mpc_h(
        self,
        cosmo: &Cosmology,
        z: f64,
        mass_msun_h: f64,
    ) -> Result<f64, VirialError> {
        check_positive("mass M", mass_msun_h)?;
        let rho = self.density_msun_h_mpc_h3(cosmo, z)?;
        Ok((3.0 * mass_msun_h / (4.0 * PI * rho)).cbrt())
    }

    /// The mass M_Δ (M_⊙/h) inside a radius R_Δ (physical Mpc/h).
    ///
    /// # Errors
    /// As [`Self::delta_critical`]; R must be finite and > 0.
    pub fn mass_msun_h(
        self,
        cosmo: &Cosmology,
        z: f64,
        radius_mpc_h: f64,
    ) -> Result<f64, VirialError> {
        check_positive("radius R", radius_mpc_h)?;
        let rho = self.density_msun_h_mpc_h3(cosmo, z)?;
        Ok(4.0 * PI / 3.0 * rho * radius_mpc_h.powi(3))
    }
}

impl From<Overdensity> for MassDefinition {
    fn from(o: Overdensity) -> Self {
        match o {
            Overdensity::Critical(d) => Self::Critical(d),
            Overdensity::Mean(d) => Self::Mean(d),
        }
    }
}

impl fmt::Display for MassDefinition {
    /// Colossus's spelling: "200c", "200m", "vir"; a Δ that is not an integer keeps its
    /// shortest round-trip digits ("97.5c").
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Critical(d) => write!(f, "{}c", Shortest(*d)),
            Self::Mean(d) => write!(f, "{}m", Shortest(*d)),
            Self::Virial => f.write_str("vir"),
        }
    }
}

impl FromStr for MassDefinition {
    type Err = VirialError;

    /// Parses Colossus's spellings: "vir", or a number Δ > 0 followed by "c" or "m"
    /// ("200c", "500c", "200m"; non-integer Δ such as "97.5c" are accepted too).
    fn from_str(text: &str) -> Result<Self, VirialError> {
        let unknown = || VirialError::UnknownMassDefinition {
            text: text.to_owned(),
        };
        if text == "vir" {
            return Ok(Self::Virial);
        }
        let (number, kind): (&str, fn(f64) -> Self) = if let Some(n) = text.strip_suffix('c') {
            (n, Self::Critical)
        } else if let Some(n) = text.strip_suffix('m') {
            (n, Self::Mean)
        } else {
            return Err(unknown());
        };
        match number.parse::<f64>() {
            Ok(d) if d.is_finite() && d > 0.0 => Ok(kind(d)),
            _ => Err(unknown()),
        }
    }
}

/// The NFW mass function μ(x) = ln(1 + x) − x/(1 + x) (Navarro, Frenk & White 1997): the mass
/// inside r = x r_s is 4π ρ_s r_s³ μ(x). A series for x < 10⁻³ keeps full precision where the
/// two terms cancel.
pub fn nfw_mu(x: f64) -> f64 {
    if x < 1e-3 {
        // Σ_{n≥2} (−1)ⁿ (n − 1)/n xⁿ, to x⁷ (the next term is < 1e-18 of the sum).
        let terms = [
            1.0 / 2.0,
            -2.0 / 3.0,
            3.0 / 4.0,
            -4.0 / 5.0,
            5.0 / 6.0,
            -6.0 / 7.0,
        ];
        x * x * terms.iter().rev().fold(0.0, |acc, t| acc * x + t)
    } else {
        x.ln_1p() - x / (1.0 + x)
    }
}

/// Converts an NFW halo of mass M (M_⊙/h) and concentration c = R_Δ/r_s in the definition
/// `from` at redshift z to the definition `to`: returns (M', c').
///
/// The profile is kept fixed: its mean density inside x = r/r_s is ρ̄(x) = 3ρ_s μ(x)/x³, so
/// c' solves μ(c')/c'³ = (ρ_to/ρ_from)·μ(c)/c³ (a Brent solve in ln x of the project's root
/// finder; the left side falls monotonically from +∞ to 0) and M' = M μ(c')/μ(c). This is
/// what Colossus's `mass_defs.changeMassDefinition` with the NFW profile computes.
///
/// # Errors
/// [`VirialError::InvalidArgument`] for M or c not finite and > 0, a bad z or Δ;
/// [`VirialError::FitNotApplicable`] for "vir" in a curved cosmology with Λ;
/// [`VirialError::RootFinding`] if the solve fails.
pub fn convert_nfw(
    cosmo: &Cosmology,
    z: f64,
    mass_msun_h: f64,
    concentration: f64,
    from: MassDefinition,
    to: MassDefinition,
) -> Result<(f64, f64), VirialError> {
    check_positive("mass M", mass_msun_h)?;
    check_positive("concentration c", concentration)?;
    let ratio = to.delta_critical(cosmo, z)? / from.delta_critical(cosmo, z)?;
    let c_new = nfw_x_at_mean_density(concentration, ratio)?;
    Ok((mass_msun_h * nfw_mu(c_new) / nfw_mu(concentration), c_new))
}

/// The x' at which an NFW profile's mean enclosed density is `ratio` times its mean density
/// inside x = c: μ(x')/x'³ = ratio·μ(c)/c³.
fn nfw_x_at_mean_density(c: f64, ratio: f64) -> Result<f64, VirialError> {
    if ratio == 1.0 {
        return Ok(c);
    }
    let target = (ratio * nfw_mu(c)).ln() - 3.0 * c.ln();
    let f = |u: f64| nfw_mu(u.exp()).ln() - 3.0 * u - target;
    // Start from x' = c·ratio^(−1/3) (exact if μ were constant), then widen the bracket: f
    // falls monotonically in u = ln x.
    let guess = c.ln() - ratio.ln() / 3.0;
    let (lo, hi) = expand_bracket(&f, guess, 0.5, "NFW radius x' = r/r_s")?;
    numerics::brent(
        f,
        lo,
        hi,
        Brent {
            x_absolute: 1e-15,
            ..Brent::default()
        },
    )
    .map(f64::exp)
    .map_err(|source| VirialError::RootFinding {
        what: "NFW radius x' = r/r_s",
        source,
    })
}

/// A bracket [lo, hi] around `guess` on which the decreasing `f` changes sign, doubling the
/// half-width from `width` up to 60 times.
pub(crate) fn expand_bracket(
    f: &impl Fn(f64) -> f64,
    guess: f64,
    width: f64,
    what: &'static str,
) -> Result<(f64, f64), VirialError> {
    let (mut lo, mut hi) = (guess - width, guess + width);
    let (mut f_lo, mut f_hi) = (f(lo), f(hi));
    for _ in 0..60 {
        if f_lo >= 0.0 && f_hi <= 0.0 {
            return Ok((lo, hi));
        }
        if f_lo < 0.0 {
            lo -= hi - lo;
            f_lo = f(lo);
        }
        if f_hi > 0.0 {
            hi += hi - lo;
            f_hi = f(hi);
        }
    }
    Err(VirialError::RootFinding {
        what,
        source: numerics::BrentError::NotBracketed { lo, hi, f_lo, f_hi },
    })
}

fn check_positive(name: &'static str, value: f64) -> Result<f64, VirialError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(VirialError::InvalidArgument {
            name,
            value,
            allowed: "finite and > 0",
        })
    }
}

pub(crate) fn check_redshift(z: f64) -> Result<f64, VirialError> {
    if z.is_finite() && z > -1.0 {
        Ok(z)
    } else {
        Err(VirialError::InvalidArgument {
            name: "redshift z",
            value: z,
            allowed: "a finite redshift > −1",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series and the closed form of μ(x) agree at the switch to round-off of the closed
    /// form there (its two terms cancel to x²/2 ≈ 5e-7, leaving ~1e-16/5e-7 ≈ 2e-10 of noise).
    const MU_SWITCH_TOL: f64 = 1e-9;

    #[test]
    fn mu_series_matches_closed_form_at_the_switch() {
        let x: f64 = 1e-3;
        let closed = x.ln_1p() - x / (1.0 + x);
        assert!((nfw_mu(x * (1.0 - 1e-12)) / closed - 1.0).abs() < MU_SWITCH_TOL);
    }

    #[test]
    fn spellings_round_trip() {
        for (text, mdef) in [
            ("200c", MassDefinition::Critical(200.0)),
            ("500c", MassDefinition::Critical(500.0)),
            ("200m", MassDefinition::Mean(200.0)),
            ("vir", MassDefinition::Virial),
            ("97.5c", MassDefinition::Critical(97.5)),
        ] {
            assert_eq!(text.parse::<MassDefinition>().unwrap(), mdef);
            assert_eq!(mdef.to_string(), text);
        }
        for bad in [
            "", "c", "200", "200x", "-200c", "0m", "infc", "NaNc", "VIR", "200C",
        ] {
            assert!(
                matches!(
                    bad.parse::<MassDefinition>(),
                    Err(VirialError::UnknownMassDefinition { .. })
                ),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn mean_definition_is_omega_m_times_critical() {
        let cosmo = Cosmology::wmap7();
        let z = 0.7;
        let m = MassDefinition::Mean(200.0)
            .density_msun_h_mpc_h3(&cosmo, z)
            .unwrap();
        let direct = 200.0 * cosmo.omega_m() * RHO_CRIT_MSUN_H_MPC_H3 * (1.0 + z).powi(3);
        assert!((m / direct - 1.0).abs() < 1e-14);
    }
}
