//! The state of the sphere at turn-around and its energies 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ.
//!
//! Without shell crossing the mass inside a shell is conserved, 𝓜_ta(y(x)) = x³, and
//! ϱ_ta y² dy = x² dx (eq:varrho_ta). The energy integrals eq:u_int, eq:k_int_gen and eq:u_lam
//! therefore become integrals over the *initial* coordinate, which need no derivative dy/dx:
//!
//!   𝒰_ta = 5∫₀¹ x⁵/y dx,   𝒦_ta = 5∫₀¹ x² 𝓋_ta² dx,   𝒰_ta^Λ = 5∫₀¹ x² y² dx.
//!
//! Shell-by-shell energy conservation then gives an identity that involves the initial
//! profile alone (derived in the crate docs of [`energy_identity`]).

use crate::mapping::{Mapping, ShellAtTurnaround};
use crate::mapping_eds::EdsMapping;
use crate::mapping_gen::GeneralMapping;
use crate::{CollapseError, TurnaroundEnergies, max_central_ratio, tanh_sinh};
use cosmo::Cosmology;
use profiles::InitialProfile;

/// Relative tolerance of the tanh-sinh energy integrals.
const ENERGY_TOL: f64 = 1e-12;
/// Central ratios within this relative margin of the no-crossing limit count as at the limit
/// (the rounding of the limit's root solve). Every caller that decides between the analytic
/// mapping and the shell code uses [`within_no_crossing_limit`], so the decision and the
/// mapping's own check can never disagree.
pub const LIMIT_MARGIN: f64 = 1e-12;

/// Whether `central_ratio` is at or below the no-crossing limit `max` (eq:t_ta_max), up to
/// [`LIMIT_MARGIN`].
pub fn within_no_crossing_limit(central_ratio: f64, max: f64) -> bool {
    central_ratio <= max * (1.0 + LIMIT_MARGIN)
}

/// The analytic collapse of one profile: its mapping and the quantities derived from it.
#[derive(Debug)]
pub struct AnalyticCollapse<'a> {
    mapping: Solution<'a>,
    x_ta: f64,
}

#[derive(Debug)]
enum Solution<'a> {
    Eds(EdsMapping<'a>),
    General(Box<GeneralMapping<'a>>),
}

impl<'a> AnalyticCollapse<'a> {
    /// The collapse of `profile` with outer seed `seed` = δ̄_i(R_i)/a_i in `cosmo`, using the
    /// parametric E-dS solution when `cosmo` is exactly E-dS and the general mapping otherwise.
    ///
    /// # Errors
    /// [`CollapseError::ShellCrossingBeforeTurnaround`] when the central ratio exceeds the
    /// no-crossing limit; cosmology errors when the outer shell does not turn around.
    pub fn new(
        cosmo: &Cosmology,
        profile: &'a dyn InitialProfile,
        seed: f64,
    ) -> Result<Self, CollapseError> {
        if cosmo.omega_m() == 1.0 && cosmo.omega_lambda() == 0.0 {
            let x_ta = cosmo::turnaround_radius(cosmo, seed)?;
            return Ok(Self {
                mapping: Solution::Eds(EdsMapping::new(profile)?),
                x_ta,
            });
        }
        Self::general(cosmo, profile, seed)
    }

    /// As [`AnalyticCollapse::new`] but always through the general mapping (sec. mapping_gen),
    /// also in E-dS — the independent path against which the parametric solution is tested.
    ///
    /// # Errors
    /// As [`AnalyticCollapse::new`].
    pub fn general(
        cosmo: &Cosmology,
        profile: &'a dyn InitialProfile,
        seed: f64,
    ) -> Result<Self, CollapseError> {
        check_seed(seed)?;
        let max = max_central_ratio(cosmo, seed)?;
        let central = profile.central_ratio();
        if !within_no_crossing_limit(central, max) {
            return Err(CollapseError::ShellCrossingBeforeTurnaround {
                central_ratio: central,
                max,
                z_c: None,
            });
        }
        let mapping = GeneralMapping::new(cosmo, profile, seed)?;
        Ok(Self {
            x_ta: mapping.x_ta(),
            mapping: Solution::General(Box::new(mapping)),
        })
    }

    /// 𝔛_ta = R_ta a_i/R_i, the outer shell's non-dimensional turn-around radius (eq:x_ta_def).
    #[doc(alias = "X_ta")]
    pub fn x_ta(&self) -> f64 {
        self.x_ta
    }

    /// The shell that started at x, at turn-around: y(x), 𝓋_ta²(x) and its orbital angle.
    ///
    /// # Errors
    /// When x is outside (0, 1] or the shell's orbit cannot be followed.
    pub fn shell(&self, x: f64) -> Result<ShellAtTurnaround, CollapseError> {
        if !(x > 0.0 && x <= 1.0) {
            return Err(CollapseError::InvalidArgument {
                name: "x",
                value: x,
                allowed: "0 < x ≤ 1",
            });
        }
        self.solution().shell(x)
    }

    /// ζ = (Ω_Λ/Ω_m) 𝔛_ta³ (eq:zeta_gen).
    pub fn zeta(&self) -> f64 {
        self.solution().zeta()
    }

    /// 𝒰_ta, 𝒦_ta and 𝒰_ta^Λ integrated over the initial coordinate (module docs).
    ///
    /// # Errors
    /// When a shell cannot be followed or the integrals do not converge.
    pub fn energies(&self) -> Result<TurnaroundEnergies, CollapseError> {
        let mapping = self.solution();
        let (values, difference) = tanh_sinh::integrate::<3, CollapseError>(
            |x| {
                let s = mapping.shell(x)?;
                if s.y == 0.0 {
                    // The shell sits at the centre to double precision: its depth x^β
                    // underflowed, x < 1e-44 for β = 7. Its share of the integrals, bounded by
                    // ∫₀^x t^{4−2β/3} dt < 1e-14 for β < 7.5, is dropped.
                    return Ok([0.0; 3]);
                }
                let x2 = x * x;
                Ok([x2 * x2 * x / s.y, x2 * s.velocity_squared, x2 * s.y * s.y])
            },
            ENERGY_TOL,
        )?;
        if difference.is_nan()
            || difference >= 1e3 * ENERGY_TOL
            || values.iter().any(|v| !v.is_finite())
        {
            return Err(CollapseError::NoConvergence {
                what: "turn-around energy",
                difference,
            });
        }
        Ok(TurnaroundEnergies {
            potential: 5.0 * values[0],
            kinetic: 5.0 * values[1],
            lambda_potential: 5.0 * values[2],
        })
    }

    /// The turn-around profiles sampled at `n` initial coordinates spaced evenly in x³ (mass):
    /// y, ϱ_ta(y) (eq:varrho_ta), 𝓜_ta(y) = x³ (eq:m_int) and 𝓋_ta² (eq:v_def), for figures.
    ///
    /// ϱ_ta = d𝓜/d(y³) is taken by centred differences of the sampled mapping, so it is a
    /// plotting aid with O(1/n²) error, not an input to the energies.
    ///
    /// # Errors
    /// As [`AnalyticCollapse::shell`]; `n` must be at least 3.
    pub fn sample(&self, n: usize) -> Result<Vec<TurnaroundSample>, CollapseError> {
        if n < 3 {
            return Err(CollapseError::InvalidArgument {
                name: "n",
                value: n as f64,
                allowed: "at least 3 samples",
            });
        }
        let mass: Vec<f64> = (1..=n).map(|i| i as f64 / n as f64).collect();
        let shells = mass
            .iter()
            .map(|m| self.shell(m.cbrt()))
            .collect::<Result<Vec<_>, _>>()?;
        let volume: Vec<f64> = shells.iter().map(|s| s.y.powi(3)).collect();
        Ok((0..n)
            .map(|i| {
                let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
                TurnaroundSample {
                    x: mass[i].cbrt(),
                    y: shells[i].y,
                    density: (mass[hi] - mass[lo]) / (volume[hi] - volume[lo]),
                    mass: mass[i],
                    velocity_squared: shells[i].velocity_squared,
                }
            })
            .collect())
    }

    fn solution(&self) -> &dyn Mapping {
        match &self.mapping {
            Solution::Eds(m) => m,
            Solution::General(m) => m.as_ref(),
        }
    }
}

/// One sample of the turn-around state (see [`AnalyticCollapse::sample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnaroundSample {
    /// Initial coordinate x = r_i/R_i.
    pub x: f64,
    /// Turn-around coordinate y = r_ta/R_ta.
    pub y: f64,
    /// ϱ_ta(y), the density in units of the sphere's mean (eq:varrho_ta).
    pub density: f64,
    /// 𝓜_ta(y), the enclosed mass fraction (eq:m_int).
    pub mass: f64,
    /// 𝓋_ta²(y), the normalised squared velocity (eq:v_def).
    pub velocity_squared: f64,
}

/// 𝒰_ta, 𝒦_ta and 𝒰_ta^Λ of `profile` collapsing with outer seed `seed` (no shell crossing).
///
/// # Errors
/// As [`AnalyticCollapse::new`] and [`AnalyticCollapse::energies`].
pub fn turnaround_energies(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
) -> Result<TurnaroundEnergies, CollapseError> {
    AnalyticCollapse::new(cosmo, profile, seed)?.energies()
}

/// The right-hand side of the energy identity, from the initial profile alone:
///
///   𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ = 5𝔛_ta ∫₀¹ x⁴ [(5/3) shape(x) δ̄_i(R_i)/a_i − Ω_k/Ω_m] dx.
///
/// Derivation: each shell conserves its energy per unit mass, which at the initial time is
/// (H0²/2)(r_i/a_i)² [Ω_k − (5/3) d(x) Ω_m] by eq:eq_of_motion. Summing over the mass
/// dm = 3M x² dx and dividing by 3GM²/(5R_ta) = 3M H0² Ω_m R_ta²/(10𝔛_ta³) (eq:mass), with
/// r_i/a_i = x R_ta/𝔛_ta, gives 𝒦_ta − 𝒰_ta − ζ𝒰_ta^Λ = 5𝔛_ta∫x⁴[Ω_k/Ω_m − (5/3)d(x)]dx. In E-dS
/// (𝔛_ta = 3/(5 seed)) it reads 𝒰_ta − 𝒦_ta = 5∫₀¹ x⁴ shape(x) dx, and 1 for a top-hat.
///
/// # Errors
/// When the outer shell has no turn-around.
pub fn energy_identity(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
) -> Result<f64, CollapseError> {
    let x_ta = cosmo::turnaround_radius(cosmo, seed)?;
    let curvature = cosmo.omega_k() / cosmo.omega_m();
    let (values, _) = tanh_sinh::integrate::<1, CollapseError>(
        |x| Ok([x.powi(4) * (5.0 / 3.0 * profile.shape(x) * seed - curvature)]),
        ENERGY_TOL,
    )?;
    Ok(5.0 * x_ta * values[0])
}

fn check_seed(seed: f64) -> Result<(), CollapseError> {
    if seed.is_finite() && seed > 0.0 {
        Ok(())
    } else {
        Err(CollapseError::InvalidArgument {
            name: "seed",
            value: seed,
            allowed: "a finite positive δ̄_i(R_i)/a_i",
        })
    }
}
