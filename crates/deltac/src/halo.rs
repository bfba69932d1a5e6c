//! Realistic halos: a BBKS peak of mass M collapsing at z into an NFW halo whose
//! concentration is the one a concentration–mass relation gives, at the halo's own mass
//! definition (issue 19).
//!
//! A relation such as Diemer & Joyce's gives c_200c(M_200c, z), defined at 200 × ρ_c. The
//! halo virializes at its own overdensity Δ_c(c) (mean density Δ_c ρ_c(z) inside R_vir, with
//! the peak's mass M inside), which itself depends on c through 𝒰_vir(c), 𝒰_vir^Λ(c)
//! (eq:cubic_gen). The self-consistent c solves
//!
//!   g(c) = c_200c[(M, c) at Δ_c(c) converted to 200c] − relation(M_200c, z) = 0,
//!
//! a root problem in c (Brent, bracketed in 0 < c ≤ [`MAX_CONCENTRATION`]): iterating
//! "c from the relation, Δ_c from c" instead runs away. The total turn-around energy B of the
//! peak is computed once (the energy identity), so each trial c costs only the NFW energies,
//! the cubic and one NFW conversion.
//!
//! The model has a domain: the root may put R_vir beyond the turn-around radius (where the
//! peak's energy cannot hold a halo of that concentration out to its whole mass within R_ta,
//! R_vir/R_ta above 1), which [`RealisticHalo::inside_turnaround`] says, and where no c ≤ 100
//! solves it the error says so ([`HaloError::NoConcentration`]).

use std::cell::RefCell;

use numerics::{Brent, Shortest};
use peaks::SeedChoice;
use virial::{ConcentrationModel, MassDefinition, VirialEnergies};

use crate::config::Concentration;
use crate::config::MAX_CONCENTRATION;
use crate::context::CollapseContext;
use crate::error::{Error, HaloError, Step};
use crate::outcome::{DeltaC, HaloValues, MassFunctionRatio};

/// The smallest concentration the self-consistent solve tries: below it an NFW halo is
/// flatter than a uniform sphere's energy allows to matter (𝒰_vir within 10 % of the
/// top-hat's), and no relation of simulated halos goes there.
pub const MIN_CONCENTRATION: f64 = 0.5;

/// The default smoothing mass ratio M_f/M of a realistic halo's peak: Δ_c converges as
/// M_f/M → 0, and at 10⁻⁵ it is within 0.4 % (NFW c = 4, WMAP7) and 0.3 % (self-consistent
/// diemer19 halos inside R_ta, Planck 2018) of its value at 10⁻⁷ for M = 10⁹–10¹⁵ M_⊙/h and
/// z = 0–6, against up to 1.6 % at 10⁻⁴ and 10 % at 10⁻³ (docs/library.md, "Realistic halos"). It is
/// the middle of the paper's range (10⁻⁴–10⁻⁶), and smaller ratios make the ν solve slower.
pub const DEFAULT_SMOOTHING_RATIO: f64 = 1e-5;

/// A realistic halo to solve for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HaloRequest {
    /// The halo's mass M (the peak's, inside R_vir), M_⊙/h.
    pub mass_msun_h: f64,
    /// The collapse redshift z.
    pub z: f64,
    /// The concentration, given or from a relation.
    pub concentration: Concentration,
    /// The peak's smoothing mass ratio M_f/M.
    pub smoothing_ratio: f64,
    /// The seed δ̄_i(R_i)/a_i: exact or the fit eq:fitting_di_ai.
    pub seed: SeedChoice,
}

impl HaloRequest {
    /// A halo of mass `mass_msun_h` at z with the Diemer & Joyce (2019) concentration, M_f/M
    /// = [`DEFAULT_SMOOTHING_RATIO`] and the exact seed.
    pub fn new(mass_msun_h: f64, z: f64) -> HaloRequest {
        HaloRequest {
            mass_msun_h,
            z,
            concentration: Concentration::Model(ConcentrationModel::Diemer19),
            smoothing_ratio: DEFAULT_SMOOTHING_RATIO,
            seed: SeedChoice::Exact,
        }
    }
}

/// A realistic halo: the peak's Δ_c with the concentration it ends up with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealisticHalo {
    /// Δ_c over ρ_c(z) and over the mean matter density.
    pub delta_c: DeltaC,
    /// R_vir/R_ta (eq:cubic_gen).
    pub radius_ratio: f64,
    /// The NFW c = R_vir/r_s at the halo's own definition.
    pub concentration: f64,
    /// c_200c of the same NFW profile.
    pub concentration_200c: f64,
    /// M_200c of the same NFW profile, M_⊙/h.
    pub mass_200c_msun_h: f64,
    /// The peak height ν.
    pub nu: f64,
    /// The total turn-around energy B of the peak (energy identity).
    pub binding: f64,
    /// Whether the halo virializes inside its turn-around radius (R_vir/R_ta ≤ 1); a halo
    /// that does not is outside the model's domain and should not be plotted, fitted or fed
    /// to a mass function as if it were.
    pub inside_turnaround: bool,
}

impl RealisticHalo {
    /// The halo, or [`HaloError::OutsideTurnaround`] (as [`Error::Halo`]) where it virializes
    /// beyond its turn-around radius.
    ///
    /// # Errors
    /// As above.
    pub fn require_inside_turnaround(self, request: &HaloRequest) -> Result<Self, Error> {
        if self.inside_turnaround {
            Ok(self)
        } else {
            Err(Error::Halo(HaloError::OutsideTurnaround {
                mass_msun_h: request.mass_msun_h,
                z: request.z,
                concentration: self.concentration,
                radius_ratio: self.radius_ratio,
            }))
        }
    }
}

/// One trial concentration of the solve: the halo's 200c profile.
struct Trial {
    mass_200c: f64,
    concentration_200c: f64,
}

/// The 200c profile and the domain of a peak's NFW halo (mass M, concentration c at its own
/// Δ_c, R_vir/R_ta).
pub(crate) fn halo_values(
    context: &CollapseContext,
    mass: f64,
    concentration: f64,
    delta_c: f64,
    radius_ratio: f64,
) -> Result<HaloValues, Error> {
    let (mass_200c_msun_h, concentration_200c) = to_200c(context, mass, concentration, delta_c)
        .map_err(Step::at(at(context, mass, concentration)))?;
    Ok(HaloValues {
        concentration,
        concentration_200c,
        mass_200c_msun_h,
        inside_turnaround: radius_ratio <= 1.0,
    })
}

/// Watson et al.'s f_Δ/f_178 at a peak's mass M with its Δ_c (see [`MassFunctionRatio`]).
pub(crate) fn mass_function_ratio(
    context: &CollapseContext,
    spectrum: &dyn peaks::PowerSpectrum,
    mass: f64,
    delta_c: virial::Overdensity,
) -> Result<MassFunctionRatio, Error> {
    let (cosmology, z) = (context.cosmology(), context.z_c());
    let step = format!(
        "mass-function ratio (initial.mass_msun_h = {}, collapse.z_c = {})",
        Shortest(mass),
        Shortest(z)
    );
    let growth = cosmology
        .growth(1.0 / (1.0 + z))
        .and_then(|d| Ok(d / cosmology.growth(1.0)?))
        .map_err(Step::at(step.clone()))?;
    let sigma = peaks::sigma_top_hat_mass(spectrum, cosmology, mass)
        .map_err(Step::at(step.clone()))?
        * growth;
    let ratio = virial::watson_rescaling(cosmology, delta_c, sigma, z).map_err(Step::at(step))?;
    let mean = delta_c.mean(cosmology, z);
    let (lo, hi) = virial::WATSON_DELTA_RANGE;
    Ok(MassFunctionRatio {
        ratio,
        in_calibrated_range: (lo..=hi).contains(&mean),
    })
}

/// (M_200c, c_200c) of an NFW halo of mass M and concentration c at Δ_c (critical).
fn to_200c(
    context: &CollapseContext,
    mass: f64,
    c: f64,
    delta_c: f64,
) -> Result<(f64, f64), virial::VirialError> {
    virial::convert_nfw(
        context.cosmology(),
        context.z_c(),
        mass,
        c,
        MassDefinition::Critical(delta_c),
        MassDefinition::Critical(200.0),
    )
}

/// The step name of a halo evaluation at (M, z, c).
fn at(context: &CollapseContext, mass: f64, c: f64) -> String {
    format!(
        "realistic halo (initial.mass_msun_h = {}, collapse.z_c = {}, c = {})",
        Shortest(mass),
        Shortest(context.z_c()),
        Shortest(c)
    )
}

/// The 200c profile of an NFW halo of concentration c holding mass M at its own Δ_c(c), for
/// a peak of total turn-around energy B.
fn trial(context: &CollapseContext, binding: f64, mass: f64, c: f64) -> Result<Trial, Error> {
    let step = || at(context, mass, c);
    let nfw = profiles::Nfw::new(c).map_err(Step::at(step()))?;
    let energies = VirialEnergies::of(&nfw);
    let radius_ratio = context
        .radius_ratio_for_binding(binding, &energies)
        .map_err(Step::at(step()))?;
    let delta_c = context
        .delta_c(radius_ratio)
        .map_err(Step::at(step()))?
        .critical(context.cosmology(), context.z_c());
    let (mass_200c, concentration_200c) =
        to_200c(context, mass, c, delta_c).map_err(Step::at(step()))?;
    Ok(Trial {
        mass_200c,
        concentration_200c,
    })
}

/// The c in [`MIN_CONCENTRATION`, `MAX_CONCENTRATION`] at which the halo's c_200c equals the
/// relation's at its M_200c (module docs), to the last bits of c.
pub(crate) fn self_consistent(
    context: &CollapseContext,
    spectrum: &dyn peaks::PowerSpectrum,
    model: ConcentrationModel,
    mass: f64,
    binding: f64,
) -> Result<f64, Error> {
    let trial = |c: f64| trial(context, binding, mass, c);
    let (cosmology, z) = (context.cosmology(), context.z_c());
    let relation = |m200: f64| {
        virial::concentration(
            model,
            cosmology,
            spectrum,
            m200,
            z,
            MassDefinition::Critical(200.0),
        )
        .map_err(Step::at(format!(
            "{} concentration (M_200c = {} M_⊙/h, z = {})",
            model.name(),
            Shortest(m200),
            Shortest(z)
        )))
    };
    // g(c) = c_200c(c) − relation(M_200c(c)), increasing in c.
    let g = |c: f64| -> Result<f64, Error> {
        let t = trial(c)?;
        Ok(t.concentration_200c - relation(t.mass_200c)?)
    };
    let (lo, hi) = (MIN_CONCENTRATION, MAX_CONCENTRATION);
    for (end, outside) in [(hi, g(hi)? < 0.0), (lo, g(lo)? > 0.0)] {
        if outside {
            let t = trial(end)?;
            return Err(Error::Halo(HaloError::NoConcentration {
                mass_msun_h: mass,
                z,
                model: model.name(),
                low: lo,
                high: hi,
                tried: end,
                reached: t.concentration_200c,
                wanted: relation(t.mass_200c)?,
            }));
        }
    }
    // Inside Brent's iteration the first error met ends the solve and is reported.
    let failure = RefCell::new(None);
    let root = numerics::brent(
        |c| {
            g(c).unwrap_or_else(|e| {
                failure.borrow_mut().get_or_insert(e);
                f64::NAN
            })
        },
        lo,
        hi,
        Brent::default(),
    );
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    root.map_err(|source| virial::VirialError::RootFinding {
        what: "self-consistent concentration",
        source,
    })
    .map_err(Step::at(format!(
        "realistic halo (mass_msun_h = {}, z = {}, concentration = \"{}\")",
        Shortest(mass),
        Shortest(z),
        model.name()
    )))
}
