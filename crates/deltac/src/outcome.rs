//! What one evaluation returns: every quantity of the pipeline that applies at the stage
//! reached, typed.

use std::sync::Arc;

use collapse::TurnaroundEnergies;
use virial::VirialEnergies;

use crate::config::Solver;
use crate::context::{Seed, TopHatValues};

/// Δ_c with both reference densities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaC {
    /// Δ_c relative to the critical density ρ_c(z_c) (eq:delta_c_gen), the paper's.
    pub critical: f64,
    /// Δ relative to the mean matter density, Δ_c/Ω_m(z_c) (halo finders, Watson et al.).
    pub mean: f64,
}

/// The context's values, as reported with each outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContextValues {
    /// The seed δ̄_i(R_i)/a_i and its z_c.
    pub seed: Seed,
    /// 𝔛_ta (eq:cubic_ta).
    pub x_ta: f64,
    /// (δ̄_i(0)/δ̄_i(R_i))_max (eq:t_ta_max).
    pub max_central_ratio: f64,
    /// ζ (eq:zeta_gen).
    pub zeta: f64,
    /// The top-hat values at z_c.
    pub top_hat: TopHatValues,
}

/// The solved peak (App. B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakQuantities {
    /// Peak height ν.
    pub nu: f64,
    /// θ(γν, γ).
    pub theta: f64,
    /// R_i,co, the comoving Lagrangian radius of M, Mpc/h.
    pub lagrangian_radius_mpc_h: f64,
}

/// The NFW halo of a peak (initial mass M) in the 200c definition, and its domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HaloValues {
    /// The NFW c = R_vir/r_s at the halo's own definition (given, or solved from a relation).
    pub concentration: f64,
    /// c_200c of the same NFW profile.
    pub concentration_200c: f64,
    /// M_200c of the same NFW profile, M_⊙/h.
    pub mass_200c_msun_h: f64,
    /// Whether the halo virializes inside its turn-around radius (R_vir/R_ta ≤ 1); a halo
    /// that does not is outside the model's domain.
    pub inside_turnaround: bool,
}

/// Watson et al.'s (2013) f_Δ/f_178 at a peak's own mass and Δ_c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassFunctionRatio {
    /// Γ = f_Δ/f_178 at M with Δ = Δ_c/Ω_m(z) (`virial::watson_rescaling`), σ(M, z) the
    /// top-hat rms of the peak's spectrum at M, grown to z_c with the exact growth.
    pub ratio: f64,
    /// Whether Δ_c/Ω_m(z) lies in the range Watson et al. fitted ([`virial::WATSON_DELTA_RANGE`]).
    pub in_calibrated_range: bool,
}

/// How a shell-code run went.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellDiagnostics {
    /// N_shells.
    pub shells: usize,
    /// Steps (global steps plus block-step events).
    pub steps: u64,
    /// max |E − E₀|/|E₀|.
    pub energy_error: f64,
    /// The tolerance it was held to.
    pub energy_tolerance: f64,
    /// Pairwise shell crossings.
    pub crossings: u64,
    /// Bounces off the inner sphere.
    pub reflections: u64,
    /// The start rule that applied.
    pub start: shellsim::StartKind,
    /// B₀, the shells' total energy at the start (`shellsim::ShellRun::start_binding`).
    pub start_binding: f64,
    /// Energy samples (start and end included).
    pub energy_history: Arc<Vec<shellsim::EnergySample>>,
    /// Tracks of the shells asked for in [`shellsim::ShellConfig::record_shells`].
    pub tracks: Arc<Vec<shellsim::ShellTrack>>,
}

impl ShellDiagnostics {
    /// Whether the energy drift stayed within its tolerance.
    pub fn energy_ok(&self) -> bool {
        self.energy_error <= self.energy_tolerance
    }

    /// `bounce` (the paper's t₀) or `early`.
    pub fn start_name(&self) -> &'static str {
        match self.start {
            shellsim::StartKind::Bounce => "bounce",
            shellsim::StartKind::Early => "early",
        }
    }
}

/// The outcome of one evaluation; each field is `None` where it does not apply (the stage
/// was not reached, or the profile is not a peak, or no shell code ran).
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// The collapse context (absent at stage `spectrum`).
    pub context: Option<ContextValues>,
    /// δ̄_i(0)/δ̄_i(R_i) of the profile used (the limit for `central_ratio = "max"`).
    pub central_ratio: Option<f64>,
    /// σ_0, γ, r_*, R_f of the smoothing scale (peaks).
    pub moments: Option<peaks::SmoothedMoments>,
    /// ν, θ, R_i,co (peaks, from stage `profile`).
    pub peak: Option<PeakQuantities>,
    /// ν_th and the peak-number averages above it (peaks, stage `spectrum`).
    pub averages: Option<peaks::PeakAverages>,
    /// The solver used.
    pub solver: Option<Solver>,
    /// The shell code's diagnostics, where it ran.
    pub shells: Option<ShellDiagnostics>,
    /// 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ.
    pub turnaround: Option<TurnaroundEnergies>,
    /// 𝒰_vir, 𝒰_vir^Λ.
    pub virial: Option<VirialEnergies>,
    /// The total turn-around energy B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ that R_vir/R_ta and Δ_c use:
    /// from the energy identity under `auto` and `energy`, from the solver's energies under
    /// `analytic` and `shells` (from stage `turnaround`).
    pub binding: Option<f64>,
    /// R_vir/R_ta (eq:cubic_gen).
    pub radius_ratio: Option<f64>,
    /// Δ_c (eq:delta_c_gen).
    pub delta_c: Option<DeltaC>,
    /// Δ_c (critical) from the energy identity, where Δ_c itself came from a solver's
    /// energies (`analytic`, `shells`): the exact value the solver is checked against.
    pub delta_c_identity: Option<f64>,
    /// Δ_c (critical) of the shells' own starting energy B₀ (shell runs): Δ_c − this is the
    /// time integration's error, this − `delta_c_identity` the mass bins' error.
    pub delta_c_start: Option<f64>,
    /// A peak's NFW halo in 200c (final profile NFW, given or from a relation).
    pub halo: Option<HaloValues>,
    /// Watson et al.'s f_Δ/f_178 at a peak's own mass and Δ_c (peaks at stage virial; not
    /// for an NFW halo beyond its turn-around radius, outside the model's domain).
    pub mass_function: Option<MassFunctionRatio>,
}

/// A collapse taken to virialization ([`crate::Evaluator::virialize`]): every quantity of the
/// stage, none of them optional.
#[derive(Debug, Clone, PartialEq)]
pub struct Virialized {
    /// The solver of the turn-around energies ([`Solver::Energy`]: the identity alone).
    pub solver: Solver,
    /// B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ, the total turn-around energy Δ_c uses.
    pub binding: f64,
    /// 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ where a solver split B (`None` for [`Solver::Energy`]).
    pub turnaround: Option<TurnaroundEnergies>,
    /// 𝒰_vir, 𝒰_vir^Λ.
    pub virial: VirialEnergies,
    /// R_vir/R_ta (eq:cubic_gen).
    pub radius_ratio: f64,
    /// Δ_c (eq:delta_c_gen) over both reference densities.
    pub delta_c: DeltaC,
}

impl Outcome {
    /// The virialization stage of an outcome that reached it (`None` before stage virial).
    pub fn virialized(&self) -> Option<Virialized> {
        Some(Virialized {
            solver: self.solver?,
            binding: self.binding?,
            turnaround: self.turnaround,
            virial: self.virial?,
            radius_ratio: self.radius_ratio?,
            delta_c: self.delta_c?,
        })
    }
}
