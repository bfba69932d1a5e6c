//! The collapse context: everything about a collapse at z_c that does not depend on the
//! profiles, computed once and shared by every profile evaluated there.

use collapse::TurnaroundEnergies;
use cosmo::Cosmology;
use peaks::SeedChoice;
use virial::{Overdensity, VirialEnergies};

use crate::error::{Error, Field, Step};

/// The seed δ̄_i(R_i)/a_i of the outer shell together with the collapse redshift it belongs
/// to: it can only be made by [`CollapseContext::new`], so a seed of one z_c can never be
/// used with another.
#[doc(alias = "δ̄_i(R_i)/a_i")]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed {
    value: f64,
    z_c: f64,
    choice: SeedChoice,
}

impl Seed {
    /// δ̄_i(R_i)/a_i.
    pub fn value(&self) -> f64 {
        self.value
    }
    /// The collapse redshift z_c the seed collapses at.
    pub fn z_c(&self) -> f64 {
        self.z_c
    }
    /// How it was found: 2𝓘(0, 𝔛_ta, d) = H₀t(a_c) exactly, or eq:fitting_di_ai.
    pub fn choice(&self) -> SeedChoice {
        self.choice
    }
}

/// The standard top-hat values at the context's z_c, for comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopHatValues {
    /// R_vir/R_ta of a uniform sphere virializing into a uniform sphere (eq:cubic_gen with
    /// 𝒰 = 𝒰^Λ = 1, 𝒦 = 0); 1/2 in E-dS.
    pub radius_ratio: f64,
    /// Δ_c of the top-hat with the exact seed, relative to critical; 18π² in E-dS.
    pub delta_c: f64,
    /// Bryan & Norman's (1998) fit, where it applies (flat, or Ω_Λ = 0).
    pub bryan_norman: Option<f64>,
}

/// One (cosmology, z_c, seed choice): the seed, 𝔛_ta, ζ, the no-crossing limit and the
/// top-hat values.
#[derive(Debug, Clone)]
pub struct CollapseContext {
    cosmology: Cosmology,
    seed: Seed,
    x_ta: f64,
    zeta: f64,
    max_central_ratio: f64,
    top_hat: TopHatValues,
}

impl CollapseContext {
    /// The context of a collapse at z_c in `cosmology` with the seed found by `choice`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a z_c that is negative or not finite; [`Error::Physics`] when no
    /// seed collapses at z_c (e.g. the fit in a curved universe) or the outer shell never
    /// turns around.
    pub fn new(cosmology: Cosmology, z_c: f64, choice: SeedChoice) -> Result<Self, Error> {
        if !(z_c.is_finite() && z_c >= 0.0) {
            return Err(Error::invalid(
                Field::CollapseRedshift,
                numerics::Shortest(z_c),
                "allowed z_c ≥ 0",
            ));
        }
        let at_z = format!("collapse.z_c = {}", numerics::Shortest(z_c));
        let name = match choice {
            SeedChoice::Exact => "exact",
            SeedChoice::Fit => "fit",
        };
        let seed = choice.seed(&cosmology, z_c).map_err(Step::at(format!(
            "seed (collapse.seed = \"{name}\", {at_z})"
        )))?;
        let x_ta = cosmo::turnaround_radius(&cosmology, seed)
            .map_err(Step::at(format!("turn-around radius ({at_z})")))?;
        let max_central_ratio = collapse::max_central_ratio(&cosmology, seed)
            .map_err(Step::at(format!("no-crossing limit ({at_z})")))?;
        let zeta = virial::zeta(&cosmology, seed).map_err(Step::at(format!("ζ ({at_z})")))?;
        let delta_c = virial::delta_c_top_hat(&cosmology, z_c)
            .map_err(Step::at(format!("top-hat Δ_c ({at_z})")))?;
        let radius_ratio = virial::radius_ratio_for_zeta(
            zeta,
            &TurnaroundEnergies::TOP_HAT,
            &VirialEnergies::TOP_HAT,
        )
        .map_err(Step::at(format!("top-hat R_vir/R_ta ({at_z})")))?;
        Ok(CollapseContext {
            cosmology,
            seed: Seed {
                value: seed,
                z_c,
                choice,
            },
            x_ta,
            zeta,
            max_central_ratio,
            top_hat: TopHatValues {
                radius_ratio,
                delta_c,
                bryan_norman: virial::delta_c_bryan_norman(&cosmology, z_c).ok(),
            },
        })
    }

    /// The background.
    pub fn cosmology(&self) -> &Cosmology {
        &self.cosmology
    }
    /// The seed and its z_c.
    pub fn seed(&self) -> Seed {
        self.seed
    }
    /// The collapse redshift z_c.
    pub fn z_c(&self) -> f64 {
        self.seed.z_c
    }
    /// 𝔛_ta = R_ta a_i/R_i of the outer shell (eq:cubic_ta).
    #[doc(alias = "X_ta")]
    pub fn x_ta(&self) -> f64 {
        self.x_ta
    }
    /// ζ = (Ω_Λ/Ω_m) 𝔛_ta³ (eq:zeta_gen).
    #[doc(alias = "ζ")]
    pub fn zeta(&self) -> f64 {
        self.zeta
    }
    /// (δ̄_i(0)/δ̄_i(R_i))_max, the largest central ratio whose shells do not cross before
    /// the outer turn-around (eq:t_ta_max).
    pub fn max_central_ratio(&self) -> f64 {
        self.max_central_ratio
    }
    /// The top-hat values at z_c.
    pub fn top_hat(&self) -> TopHatValues {
        self.top_hat
    }

    /// Whether a profile of this central ratio collapses without shell crossing before
    /// turn-around, so that the analytic mapping applies. The comparison allows the limit's
    /// own rounding, [`collapse::LIMIT_MARGIN`], exactly as the analytic mapping does.
    pub fn no_crossing(&self, central_ratio: f64) -> bool {
        !collapse::crosses_before_turnaround(central_ratio, self.max_central_ratio)
    }

    /// R_vir/R_ta for the given energies (eq:cubic_gen with this context's ζ).
    ///
    /// # Errors
    /// [`virial::VirialError::NoVirialRoot`] (as [`Error::Physics`]) when the cubic has no
    /// positive root.
    pub fn radius_ratio(
        &self,
        turnaround: &TurnaroundEnergies,
        virial: &VirialEnergies,
    ) -> Result<f64, virial::VirialError> {
        virial::radius_ratio_for_zeta(self.zeta, turnaround, virial)
    }

    /// The total turn-around energy B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ of a profile of moment
    /// m₄ = 5∫₀¹ x⁴ shape(x) dx, from the energy identity (`collapse::energy_identity`).
    #[doc(alias = "B")]
    pub fn binding(&self, quartic_moment: f64) -> f64 {
        collapse::binding_energy(&self.cosmology, self.x_ta, self.seed.value, quartic_moment)
    }

    /// R_vir/R_ta for a total turn-around energy B (eq:cubic_gen with this context's ζ).
    ///
    /// # Errors
    /// As [`Self::radius_ratio`].
    pub fn radius_ratio_for_binding(
        &self,
        binding: f64,
        virial: &VirialEnergies,
    ) -> Result<f64, virial::VirialError> {
        virial::radius_ratio_for_binding(self.zeta, binding, virial)
    }

    /// Δ_c for the given R_vir/R_ta (eq:delta_c_gen), relative to the critical density at z_c.
    ///
    /// # Errors
    /// When R_vir/R_ta is not finite and positive.
    pub fn delta_c(&self, radius_ratio: f64) -> Result<Overdensity, virial::VirialError> {
        virial::delta_c(
            &self.cosmology,
            self.seed.z_c,
            self.seed.value,
            radius_ratio,
        )
        .map(Overdensity::Critical)
    }

    /// Δ relative to the mean matter density at z_c, Δ_c/Ω_m(z_c).
    pub fn mean(&self, delta: Overdensity) -> f64 {
        delta.mean(&self.cosmology, self.seed.z_c)
    }
}
