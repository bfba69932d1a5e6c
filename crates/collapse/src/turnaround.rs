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
use crate::{CollapseError, TurnaroundEnergies, max_central_ratio};
use cosmo::Cosmology;
use profiles::InitialProfile;

/// The tanh-sinh rule of the energy integrals over x ∈ (0, 1): nodes to t = 6 (within 1e-275
/// of x = 0, for the integrable x^{4−2β/3} end-point powers of profiles at the no-crossing
/// limit, see `mapping_gen`), a relative change below 1e-12 of the largest energy, at most 9
/// halvings (step 1/1024). Not converging by then is an error, never a result.
const ENERGY_RULE: numerics::TanhSinh = numerics::TanhSinh {
    t_max: 6.0,
    tolerance: 1e-12,
    min_level: 1,
    max_level: 9,
};
/// Below this x the energy integrands are continued as the power law x^q they follow there
/// (q measured between TAIL_BELOW/2 and TAIL_BELOW). At the no-crossing limit q = 4 − 2β/3 for
/// a depth ∝ x^β (module docs of `mapping_gen`), and the depth itself would underflow below
/// x ~ 1e-44 for β = 7 although the integrand still matters there when β → 15/2; elsewhere
/// the integrands are regular (q = 4, 2β/3 + 4, …) and the part below 1e-20 is < 1e-100.
/// Corrections to the power law are of relative order Δ(x) ≲ x² < 1e-40 there.
const TAIL_BELOW: f64 = 1e-20;
/// An integrand exponent q within this of −1 counts as −1 (divergent): the exponent is
/// measured to ~1e-14, and ∫ x^q ∝ 1/(q + 1) means nothing closer.
const EXPONENT_MARGIN: f64 = 1e-6;

/// The analytic collapse of one profile: its mapping and the quantities derived from it.
#[derive(Debug)]
pub struct AnalyticCollapse<'a> {
    mapping: Solution<'a>,
    x_ta: f64,
    central_ratio: f64,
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
                central_ratio: profile.central_ratio(),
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
        Self::general_below(cosmo, profile, seed, max)
    }

    /// As [`AnalyticCollapse::new`] with the no-crossing limit `max` =
    /// [`max_central_ratio`]`(cosmo, seed)` already known (it is a root solve of its own), as
    /// a collapse context shared by many profiles has it.
    ///
    /// # Errors
    /// As [`AnalyticCollapse::new`].
    pub fn with_limit(
        cosmo: &Cosmology,
        profile: &'a dyn InitialProfile,
        seed: f64,
        max: f64,
    ) -> Result<Self, CollapseError> {
        if cosmo.omega_m() == 1.0 && cosmo.omega_lambda() == 0.0 {
            return Self::new(cosmo, profile, seed);
        }
        check_seed(seed)?;
        Self::general_below(cosmo, profile, seed, max)
    }

    /// The general mapping of a profile checked against the limit `max`.
    fn general_below(
        cosmo: &Cosmology,
        profile: &'a dyn InitialProfile,
        seed: f64,
        max: f64,
    ) -> Result<Self, CollapseError> {
        let mapping = GeneralMapping::new(cosmo, profile, seed, max)?;
        Ok(Self {
            x_ta: mapping.x_ta(),
            central_ratio: profile.central_ratio(),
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
        let integrands = |x: f64| -> Result<[f64; 3], CollapseError> {
            let s = mapping.shell(x)?;
            let x2 = x * x;
            Ok([x2 * x2 * x / s.y, x2 * s.velocity_squared, x2 * s.y * s.y])
        };
        // The power-law continuation below TAIL_BELOW: f(x) = f(x_t)(x/x_t)^q per component.
        let at_tail = integrands(TAIL_BELOW)?;
        let exponents = {
            let half = integrands(0.5 * TAIL_BELOW)?;
            let mut q = [0.0; 3];
            for i in 0..3 {
                q[i] = (at_tail[i] / half[i]).log2();
            }
            q
        };
        let steepest = exponents.iter().copied().fold(f64::INFINITY, f64::min);
        if steepest.is_nan() || steepest <= -1.0 + EXPONENT_MARGIN {
            return Err(CollapseError::DivergentAtLimit {
                exponent: steepest,
                central_ratio: self.central_ratio,
            });
        }
        // Over (0, 1), with the power law below TAIL_BELOW: the rule then sees the x^q end-point
        // behaviour at 0, where tanh-sinh converges fastest (on [TAIL_BELOW, 1] the branch
        // point 1e-20 outside the end would slow it down).
        let estimate = ENERGY_RULE.integrate(0.0, 1.0, |x| {
            if x >= TAIL_BELOW {
                return integrands(x);
            }
            let r = x / TAIL_BELOW;
            Ok([0, 1, 2].map(|i| at_tail[i] * r.powf(exponents[i])))
        })?;
        if !estimate.converged {
            return Err(CollapseError::NoConvergence {
                what: "turn-around energy",
                difference: estimate.change,
            });
        }
        let values = estimate.value;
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

/// The total energy at turn-around from the initial profile alone, the energy identity:
///
///   B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ = 𝔛_ta [(5/3) m₄ δ̄_i(R_i)/a_i − Ω_k/Ω_m],   m₄ = 5∫₀¹ x⁴ shape(x) dx.
///
/// Derivation: each shell's energy per unit mass at the initial time is
/// (H0²/2)(r_i/a_i)² [Ω_k − (5/3) d(x) Ω_m] by eq:eq_of_motion. Summing over the mass
/// dm = 3M x² dx and dividing by 3GM²/(5R_ta) = 3M H0² Ω_m R_ta²/(10𝔛_ta³) (eq:mass), with
/// r_i/a_i = x R_ta/𝔛_ta, gives 𝒦_ta − 𝒰_ta − ζ𝒰_ta^Λ = 5𝔛_ta∫x⁴[Ω_k/Ω_m − (5/3)d(x)]dx. In E-dS
/// (𝔛_ta = 3/(5 seed)) it reads 𝒰_ta − 𝒦_ta = m₄, and 1 for a top-hat.
///
/// Only the *total* energy enters, and the total is conserved through shell crossing and
/// reflection (the paper's eq:cubic_gen assumes only global conservation), so B holds for
/// every profile whose outer shell is not crossed before it turns around, past the
/// no-crossing limit too: eq:cubic_gen then gives R_vir/R_ta and Δ_c with no shell code.
///
/// # Errors
/// When the outer shell has no turn-around, or m₄ has no closed form and its quadrature does
/// not converge.
#[doc(alias = "B")]
pub fn energy_identity(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
) -> Result<f64, CollapseError> {
    let x_ta = cosmo::turnaround_radius(cosmo, seed)?;
    Ok(binding_energy(cosmo, x_ta, seed, quartic_moment(profile)?))
}

/// B = 𝔛_ta [(5/3) m₄ seed − Ω_k/Ω_m] for a known 𝔛_ta and m₄ (see [`energy_identity`]).
pub fn binding_energy(cosmo: &Cosmology, x_ta: f64, seed: f64, quartic_moment: f64) -> f64 {
    x_ta * (5.0 / 3.0 * quartic_moment * seed - cosmo.omega_k() / cosmo.omega_m())
}

/// m₄ = 5∫₀¹ x⁴ shape(x) dx: the profile's own exact form where it has one
/// ([`InitialProfile::quartic_moment`]), else a tanh-sinh quadrature of `shape` to 1e-12.
///
/// # Errors
/// [`CollapseError::NoConvergence`] when the quadrature does not converge.
#[doc(alias = "m4")]
pub fn quartic_moment(profile: &dyn InitialProfile) -> Result<f64, CollapseError> {
    if let Some(m4) = profile.quartic_moment() {
        return Ok(m4);
    }
    let estimate = ENERGY_RULE.integrate(0.0, 1.0, |x| {
        Ok::<_, CollapseError>(5.0 * x.powi(4) * profile.shape(x))
    })?;
    if !estimate.converged {
        return Err(CollapseError::NoConvergence {
            what: "quartic moment m₄ of the initial profile",
            difference: estimate.change,
        });
    }
    Ok(estimate.value)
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
