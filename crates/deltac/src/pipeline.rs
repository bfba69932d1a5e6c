//! The pipeline: seed → 𝔛_ta, ζ, no-crossing limit → analytic mapping or shell code →
//! R_vir/R_ta → Δ_c, with every intermediate that several evaluations share computed once.
//!
//! An [`Evaluator`] remembers the collapse context of each (cosmology, z_c, seed choice), the
//! peak solver of each (cosmology, spectrum, cut, growth, seed choice), the initial profile
//! of each (context, initial request) and the turn-around energies of each (context, initial
//! request, solver, shell settings). The final profile enters only at the last, cheap step,
//! so a β × c grid at one z_c runs one mapping per β. Sharing never changes a number: every
//! value is the one a fresh evaluation would give, bit for bit.

use std::any::Any;
use std::hash::{Hash, Hasher};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use collapse::{AnalyticCollapse, TurnaroundEnergies};
use cosmo::Cosmology;
use peaks::{PeakSolver, SeedChoice};
use profiles::{FinalProfile, InitialProfile};
use shellsim::ShellConfig;
use virial::VirialEnergies;

use crate::config::{
    CentralRatio, Concentration, FinalSpec, InitialSpec, MAX_SHELL_CENTRAL_RATIO, Method, PeakSpec,
    RELATION_NEEDS_PEAK, Smoothing, Solver, SpectrumChoice, Stage, shell_central_ratio_error,
};
use crate::context::CollapseContext;
use crate::error::{Error, Field, PhysicsError, Step};
use crate::halo::{self, HaloRequest, RealisticHalo};
use crate::memo::Memo;
use crate::outcome::{
    ContextValues, DeltaC, Outcome, PeakQuantities, ShellDiagnostics, Virialized,
};
use numerics::Shortest;

/// What to evaluate at one collapse context: the profiles, the solver, how far to go and
/// the shell code's settings (used only where the shell code runs).
#[derive(Debug, Clone)]
pub struct Request {
    /// The initial profile.
    pub initial: InitialSpec,
    /// The virialized profile (needed at [`Stage::Virial`] only).
    pub final_profile: Option<FinalSpec>,
    /// Analytic, shells, or auto.
    pub method: Method,
    /// How far to go.
    pub stage: Stage,
    /// The shell code's settings.
    pub shells: ShellConfig,
    /// A flag another thread may set to stop a shell simulation of this request at its next
    /// step ([`Error::Cancelled`]); nothing else is interrupted.
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Request {
    /// A request for Δ_c of `initial` virializing into `final_profile`, method `auto`, the
    /// paper's shell settings.
    pub fn new(initial: InitialSpec, final_profile: FinalSpec) -> Request {
        Request {
            initial,
            final_profile: Some(final_profile),
            method: Method::Auto,
            stage: Stage::Virial,
            shells: ShellConfig::default(),
            cancel: None,
        }
    }
}

/// An initial profile ready for the mapping or the shell code.
#[derive(Debug, Clone)]
struct ResolvedInitial {
    profile: Arc<dyn InitialProfile + Send + Sync>,
    peak: Option<(PeakQuantities, peaks::SmoothedMoments)>,
}

/// Turn-around energies and, from the shell code, its diagnostics.
#[derive(Debug, Clone)]
struct Turnaround {
    energies: TurnaroundEnergies,
    shells: Option<ShellDiagnostics>,
}

/// Evaluates requests, sharing contexts, solvers, profiles and turn-around energies between
/// them. Safe to share between threads (`&Evaluator` is `Sync`).
#[derive(Debug, Default)]
pub struct Evaluator {
    contexts: Memo<ContextKey, Arc<CollapseContext>>,
    solvers: Memo<SolverKey, Arc<PeakSolver>>,
    initials: Memo<InitialKey, ResolvedInitial>,
    turnarounds: Memo<TurnaroundKey, Turnaround>,
    quartic_moments: Memo<InitialKey, f64>,
}

impl Evaluator {
    /// A new evaluator with nothing remembered and no bound on what it remembers (a run's
    /// points are bounded by the run).
    pub fn new() -> Evaluator {
        Evaluator::default()
    }

    /// A new evaluator that remembers at most `bound` values of each kind (contexts, peak
    /// solvers, initial profiles, turn-around energies, m₄): past it, a kind starts afresh.
    /// A context is a few hundred bytes and turn-around energies of a shell run carry its
    /// energy history, so 10⁴ keeps a session's memory to tens of MB while loops of calls at
    /// one z_c still share everything.
    pub fn bounded(bound: usize) -> Evaluator {
        Evaluator {
            contexts: Memo::bounded(bound),
            solvers: Memo::bounded(bound),
            initials: Memo::bounded(bound),
            turnarounds: Memo::bounded(bound),
            quartic_moments: Memo::bounded(bound),
        }
    }

    /// Forgets everything remembered (the numbers of later evaluations do not change).
    pub fn clear(&self) {
        self.contexts.clear();
        self.solvers.clear();
        self.initials.clear();
        self.turnarounds.clear();
        self.quartic_moments.clear();
    }

    /// The collapse context of (cosmology, z_c, seed choice), computed once.
    ///
    /// # Errors
    /// As [`CollapseContext::new`].
    pub fn context(
        &self,
        cosmology: &Cosmology,
        z_c: f64,
        seed: SeedChoice,
    ) -> Result<Arc<CollapseContext>, Error> {
        self.contexts
            .get_or_try(ContextKey::new(cosmology, z_c, seed), || {
                CollapseContext::new(*cosmology, z_c, seed).map(Arc::new)
            })
    }

    /// Evaluates `request` for a collapse at z_c in `cosmology` with the seed found by
    /// `seed` (at stage `spectrum` only the peak's spectral quantities, no context).
    ///
    /// # Errors
    /// The first step that fails, naming its inputs.
    pub fn evaluate(
        &self,
        cosmology: &Cosmology,
        z_c: f64,
        seed: SeedChoice,
        request: &Request,
    ) -> Result<Outcome, Error> {
        if request.stage == Stage::Spectrum {
            return match &request.initial {
                InitialSpec::Peak(peak) => self.spectrum_stage(cosmology, z_c, seed, peak),
                other => Err(Error::invalid(
                    Field::Stage,
                    "\"spectrum\"",
                    &format!(
                        "needs a peak profile (the spectral moments are a peak's), not \"{}\"",
                        other.kind_name()
                    ),
                )),
            };
        }
        let context = self.context(cosmology, z_c, seed)?;
        self.collapse(&context, request)
    }

    /// Evaluates `request` (stage `profile` or later) at `context`.
    ///
    /// # Errors
    /// The first step that fails, naming its inputs.
    pub fn collapse(&self, context: &CollapseContext, request: &Request) -> Result<Outcome, Error> {
        request.initial.validate(request.method, request.stage)?;
        if request.stage == Stage::Virial
            && let Some(final_spec) = &request.final_profile
        {
            final_spec.validate()?;
        }
        let top_hat = context.top_hat();
        let mut out = Outcome {
            context: Some(ContextValues {
                seed: context.seed(),
                x_ta: context.x_ta(),
                max_central_ratio: context.max_central_ratio(),
                zeta: context.zeta(),
                top_hat,
            }),
            ..Outcome::default()
        };
        let initial_key = InitialKey::new(context, &request.initial);
        let initial = self.initials.get_or_try(initial_key.clone(), || {
            self.initial_profile(context, &request.initial)
        })?;
        let central = initial.profile.central_ratio();
        out.central_ratio = Some(central);
        if let Some((peak, moments)) = initial.peak {
            out.peak = Some(peak);
            out.moments = Some(moments);
        }
        if request.stage == Stage::Profile {
            return Ok(out);
        }
        let crosses = !context.no_crossing(central);
        let solver = request.method.turnaround_solver(request.stage, crosses);
        if solver == Some(Solver::Shells) {
            if let Err(shellsim::ShellError::InvalidConfig {
                name,
                value,
                allowed,
            }) = request.shells.validate()
            {
                return Err(Error::invalid(
                    Field::Shells(name),
                    Shortest(value),
                    &format!("allowed {allowed}"),
                ));
            }
            if central > MAX_SHELL_CENTRAL_RATIO {
                return Err(central_ratio_too_high(&request.initial, central));
            }
        }
        let ta = match solver {
            Some(solver) => {
                let key = TurnaroundKey {
                    initial: initial_key.clone(),
                    solver,
                    shells: (solver == Solver::Shells).then(|| shell_key(&request.shells)),
                };
                Some(self.turnarounds.get_or_try(key, || {
                    turnaround(context, initial.profile.as_ref(), solver, request)
                })?)
            }
            None => None,
        };
        let quartic_moment = self.quartic_moments.get_or_try(initial_key, || {
            collapse::quartic_moment(initial.profile.as_ref()).map_err(Step::at(format!(
                "energy identity (m₄ of initial.profile = \"{}\")",
                request.initial.kind_name()
            )))
        })?;
        let identity = context.binding(quartic_moment);
        out.solver = Some(solver.unwrap_or(Solver::Energy));
        let binding = match &ta {
            Some(ta) if !request.method.binding_from_identity() => {
                ta.energies.binding(context.zeta())
            }
            _ => identity,
        };
        out.binding = Some(binding);
        if let Some(ta) = ta {
            out.turnaround = Some(ta.energies);
            out.shells = ta.shells;
        }
        if request.stage == Stage::Turnaround {
            return Ok(out);
        }
        let Some(final_spec) = &request.final_profile else {
            return Ok(out);
        };
        let peak_mass = match &request.initial {
            InitialSpec::Peak(peak) => peak.mass_msun_h,
            _ => None,
        };
        let solved;
        let final_spec = match (final_spec, &request.initial, peak_mass) {
            (FinalSpec::NfwRelation { model }, InitialSpec::Peak(peak), Some(mass)) => {
                let solver = self.solver(context.cosmology(), context.seed().choice(), peak)?;
                let concentration =
                    halo::self_consistent(context, solver.spectrum(), *model, mass, binding)?;
                solved = FinalSpec::Nfw { concentration };
                &solved
            }
            (FinalSpec::NfwRelation { model }, ..) => {
                return Err(Error::invalid(
                    Field::Concentration,
                    format!("\"{}\"", model.name()),
                    RELATION_NEEDS_PEAK,
                ));
            }
            (other, ..) => other,
        };
        let virial_energies = virial_energies(final_spec)?;
        out.virial = Some(virial_energies);
        let at_z = format!("collapse.z_c = {}", Shortest(context.z_c()));
        let what = format!(
            "virial radius (final.profile = \"{}\", {at_z})",
            final_spec.kind_name()
        );
        let ratio = context
            .radius_ratio_for_binding(binding, &virial_energies)
            .map_err(Step::at(what.clone()))?;
        let dc = context.delta_c(ratio).map_err(Step::at(what))?;
        out.radius_ratio = Some(ratio);
        out.delta_c = Some(DeltaC {
            critical: dc.critical(context.cosmology(), context.z_c()),
            mean: context.mean(dc),
        });
        if let (FinalSpec::Nfw { concentration }, Some(mass)) = (final_spec, peak_mass) {
            out.halo = Some(halo::halo_values(
                context,
                mass,
                *concentration,
                dc.critical(context.cosmology(), context.z_c()),
                ratio,
            )?);
        }
        let delta_c_of = |b: f64| {
            context
                .radius_ratio_for_binding(b, &virial_energies)
                .and_then(|r| context.delta_c(r))
                .ok()
                .map(|d| d.critical(context.cosmology(), context.z_c()))
        };
        // a halo beyond its turn-around radius is outside the model: no mass function
        if let InitialSpec::Peak(peak) = &request.initial
            && let Some(mass) = peak_mass
            && out.halo.is_none_or(|h| h.inside_turnaround)
        {
            let solver = self.solver(context.cosmology(), context.seed().choice(), peak)?;
            out.mass_function = Some(halo::mass_function_ratio(
                context,
                solver.spectrum(),
                mass,
                dc,
            )?);
        }
        if !request.method.binding_from_identity() {
            out.delta_c_identity = delta_c_of(identity);
        }
        out.delta_c_start = out
            .shells
            .as_ref()
            .and_then(|s| delta_c_of(s.start_binding));
        Ok(out)
    }

    /// Δ_c of `initial` virializing into `final_profile` at `context` by `method`: the stage
    /// entry point of a caller that holds its contexts ([`Self::context`]), with every
    /// quantity of the stage present. The paper's shell settings apply where the shell code
    /// runs ([`Self::collapse`] takes others).
    ///
    /// # Errors
    /// As [`Self::collapse`].
    pub fn virialize(
        &self,
        context: &CollapseContext,
        initial: &InitialSpec,
        final_profile: &FinalSpec,
        method: Method,
    ) -> Result<Virialized, Error> {
        let request = Request {
            method,
            ..Request::new(initial.clone(), final_profile.clone())
        };
        let out = self.collapse(context, &request)?;
        Ok(out
            .virialized()
            .unwrap_or_else(|| unreachable!("stage virial with a final profile reports it")))
    }

    /// The expected cost of the shell run `request` makes at `context`
    /// (`shellsim::expected_cost`: steps, crossings and CPU seconds of one core of the
    /// development machine, for the order of magnitude), from the start the run will take
    /// (`shellsim::start_kind`), `None` where it runs none. The
    /// initial profile is resolved (for a peak: the ν solve) and remembered.
    ///
    /// # Errors
    /// As [`Self::collapse`] at stage `profile`.
    pub fn shell_cost(
        &self,
        context: &CollapseContext,
        request: &Request,
    ) -> Result<Option<shellsim::CostEstimate>, Error> {
        request.initial.validate(request.method, request.stage)?;
        let profile = self.profile(context, &request.initial)?;
        let crosses = !context.no_crossing(profile.central_ratio());
        if request.method.turnaround_solver(request.stage, crosses) != Some(Solver::Shells) {
            return Ok(None);
        }
        let cost_profile = shellsim::CostProfile::of(profile.as_ref(), context.max_central_ratio());
        // the start the run will take (`auto` falls back to the costly early start where the
        // paper's t₀ does not exist for this N and inner sphere); a start that fails fails
        // the run too, and is priced as the early one
        let start = shellsim::start_kind(
            context.cosmology(),
            profile.as_ref(),
            context.seed().value(),
            &request.shells,
        )
        .unwrap_or(shellsim::StartKind::Early);
        Ok(Some(shellsim::expected_cost(
            &request.shells,
            &cost_profile,
            start,
        )))
    }

    /// The initial profile δ̄_i(x)/δ̄_i(R_i) of `spec` at `context` (for `central_ratio =
    /// "max"` the limit at z_c; for a peak the solved profile), shared with [`Self::collapse`].
    ///
    /// # Errors
    /// As [`Self::collapse`] at stage `profile`.
    pub fn profile(
        &self,
        context: &CollapseContext,
        spec: &InitialSpec,
    ) -> Result<Arc<dyn InitialProfile + Send + Sync>, Error> {
        self.initials
            .get_or_try(InitialKey::new(context, spec), || {
                self.initial_profile(context, spec)
            })
            .map(|r| r.profile)
    }

    /// σ_0, γ, r_*, R_f of the smoothing scale and the peak-number averages above ν_th(z_c).
    fn spectrum_stage(
        &self,
        cosmology: &Cosmology,
        z_c: f64,
        seed: SeedChoice,
        peak: &PeakSpec,
    ) -> Result<Outcome, Error> {
        let solver = self.solver(cosmology, seed, peak)?;
        let Some(mf) = peak.smoothing_mass() else {
            return Err(Error::invalid(
                Field::SmoothingMass,
                "(missing)",
                "a smoothing mass (or a halo mass with initial.smoothing_mass_ratio)",
            ));
        };
        let moments = solver
            .moments()
            .smoothed_mass(cosmology, mf)
            .map_err(Step::at(format!(
                "spectral moments (smoothing mass {mf:e} M_⊙/h)"
            )))?;
        let nu_th = peaks::threshold_height(cosmology, z_c, &moments, peak.growth)
            .map_err(Step::at(format!("ν_th (collapse.z_c = {})", Shortest(z_c))))?;
        let averages = peaks::peak_averages(&moments, nu_th).map_err(Step::at(format!(
            "peak averages (ν_th = {nu_th}, collapse.z_c = {})",
            Shortest(z_c)
        )))?;
        Ok(Outcome {
            moments: Some(moments),
            averages: Some(averages),
            ..Outcome::default()
        })
    }

    /// The ν solver of a peak's spectrum, computed once per (cosmology, spectrum, cut, growth,
    /// seed choice).
    pub(crate) fn solver(
        &self,
        cosmology: &Cosmology,
        seed: SeedChoice,
        peak: &PeakSpec,
    ) -> Result<Arc<PeakSolver>, Error> {
        let key = SolverKey {
            cosmology: params_bits(cosmology),
            spectrum: SpectrumKey::new(&peak.spectrum),
            k_max: peak.k_max_h_mpc.map(f64::to_bits),
            growth: peak.growth,
            seed,
        };
        self.solvers.get_or_try(key, || {
            let spectrum = spectrum(cosmology, peak)?;
            let options = peaks::SolveOptions {
                seed,
                growth: peak.growth,
                ..peaks::SolveOptions::default()
            };
            Ok(Arc::new(PeakSolver::new(*cosmology, spectrum, options)))
        })
    }

    /// The initial profile of `spec` at `context` (for a peak: the ν solve).
    fn initial_profile(
        &self,
        context: &CollapseContext,
        spec: &InitialSpec,
    ) -> Result<ResolvedInitial, Error> {
        let plain = |profile: Arc<dyn InitialProfile + Send + Sync>| ResolvedInitial {
            profile,
            peak: None,
        };
        Ok(match spec {
            InitialSpec::PowerLaw {
                beta,
                central_ratio,
            } => {
                let ratio = match central_ratio {
                    CentralRatio::Value(v) => *v,
                    CentralRatio::Max => context.max_central_ratio(),
                };
                let profile = profiles::PowerLaw::new(*beta, ratio).map_err(Step::at(format!(
                    "initial profile (initial.beta = {}, initial.central_ratio = {})",
                    Shortest(*beta),
                    Shortest(ratio)
                )))?;
                plain(Arc::new(profile))
            }
            InitialSpec::TopHat => plain(Arc::new(profiles::TopHat)),
            InitialSpec::Table(table) => plain(table.clone()),
            InitialSpec::Custom(profile) => plain(profile.clone()),
            InitialSpec::Peak(peak) => {
                let (Some(m), Some(mf)) = (peak.mass_msun_h, peak.smoothing_mass()) else {
                    return Err(Error::invalid(
                        Field::Mass,
                        "(missing)",
                        "a peak profile needs the halo mass",
                    ));
                };
                let solver = self.solver(context.cosmology(), context.seed().choice(), peak)?;
                let z_c = context.z_c();
                let solution = solver
                    .solve(&peaks::PeakRequest {
                        z_c,
                        mass_msun_h: m,
                        smoothing_mass_msun_h: mf,
                    })
                    .map_err(Step::at(format!(
                        "peak profile (initial.mass_msun_h = {m:e}, smoothing mass {mf:e}, collapse.z_c = {})",
                        Shortest(z_c)
                    )))?;
                let quantities = PeakQuantities {
                    nu: solution.nu,
                    theta: solution.theta,
                    lagrangian_radius_mpc_h: solution.lagrangian_radius,
                };
                let moments = *solution.moments();
                ResolvedInitial {
                    profile: Arc::new(solution.profile),
                    peak: Some((quantities, moments)),
                }
            }
        })
    }
}

/// The error for an initial profile whose central ratio is too high for the shell code,
/// blamed on the input that set it: the power law's central ratio, the peak's smoothing scale
/// (a smaller M_f/M gives a more peaked profile) or the table.
fn central_ratio_too_high(spec: &InitialSpec, central: f64) -> Error {
    let (field, value, derived) = match spec {
        InitialSpec::Peak(peak) => match peak.smoothing {
            Smoothing::Mass(m) => (Field::SmoothingMass, Shortest(m), true),
            Smoothing::Ratio(r) => (Field::SmoothingRatio, Shortest(r), true),
        },
        InitialSpec::Table(_) | InitialSpec::Custom(_) => {
            return shell_central_ratio_error(
                Field::InitialTable,
                "(the table)".into(),
                central,
                true,
            );
        }
        InitialSpec::PowerLaw { .. } | InitialSpec::TopHat => {
            (Field::CentralRatio, Shortest(central), false)
        }
    };
    shell_central_ratio_error(field, value.to_string(), central, derived)
}

/// The linear power spectrum of a peak (normalised to the cosmology's σ8, cut at k_max).
fn spectrum(
    cosmology: &Cosmology,
    peak: &PeakSpec,
) -> Result<Arc<dyn peaks::PowerSpectrum>, Error> {
    let name = match &peak.spectrum {
        SpectrumChoice::Table(t) => t.source().to_string(),
        other => other.embedded_name().unwrap_or_default().to_string(),
    };
    let cut = peak
        .k_max_h_mpc
        .map(|k| format!(", initial.k_max_h_mpc = {}", Shortest(k)))
        .unwrap_or_default();
    let what = format!("power spectrum (initial.power_spectrum = \"{name}\"{cut})");
    let k_max = peak.k_max_h_mpc;
    let built = || -> Result<Arc<dyn peaks::PowerSpectrum>, peaks::PeaksError> {
        Ok(match &peak.spectrum {
            SpectrumChoice::EisensteinHu | SpectrumChoice::EisensteinHuNoWiggle => {
                let form = if matches!(peak.spectrum, SpectrumChoice::EisensteinHu) {
                    peaks::EhForm::Wiggles
                } else {
                    peaks::EhForm::NoWiggle
                };
                let s = peaks::EisensteinHu::new(cosmology, form)?;
                Arc::new(match k_max {
                    Some(k) => s.with_k_max(k)?,
                    None => s,
                }) as Arc<dyn peaks::PowerSpectrum>
            }
            SpectrumChoice::Bbks => {
                let s = peaks::Bbks::new(cosmology)?;
                Arc::new(match k_max {
                    Some(k) => s.with_k_max(k)?,
                    None => s,
                }) as Arc<dyn peaks::PowerSpectrum>
            }
            SpectrumChoice::Table(t) => {
                let s = t.as_ref().clone().normalised_to(cosmology.sigma8())?;
                Arc::new(match k_max {
                    Some(k) => s.with_k_max(k)?,
                    None => s,
                }) as Arc<dyn peaks::PowerSpectrum>
            }
        })
    };
    built().map_err(Step::at(what))
}

/// 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ of `profile` at `context` by `solver`.
fn turnaround(
    context: &CollapseContext,
    profile: &dyn InitialProfile,
    solver: Solver,
    request: &Request,
) -> Result<Turnaround, Error> {
    let shells = &request.shells;
    let cosmology = context.cosmology();
    let seed = context.seed().value();
    let central = profile.central_ratio();
    match solver {
        Solver::Energy => unreachable!("Method::turnaround_solver never asks for the identity"),
        Solver::Analytic => {
            let energies = AnalyticCollapse::with_limit(
                cosmology,
                profile,
                seed,
                context.max_central_ratio(),
            )
            .and_then(|a| a.energies())
            .map_err(Step::at(format!(
                "analytic collapse (initial.central_ratio = {}, limit {}, collapse.z_c = {})",
                Shortest(central),
                context.max_central_ratio(),
                Shortest(context.z_c())
            )))?;
            Ok(Turnaround {
                energies,
                shells: None,
            })
        }
        Solver::Shells => {
            let never = AtomicBool::new(false);
            let cancel = request.cancel.as_deref().unwrap_or(&never);
            let run = shellsim::simulate_cancellable(cosmology, profile, seed, shells, cancel)
                .map_err(|e| match e {
                shellsim::ShellError::Cancelled => Error::Cancelled,
                e => Error::Physics {
                    step: format!(
                        "shell simulation (shells.count = {}, shells.safety = {}, shells.inner_radius = {}{}, central ratio {})",
                        shells.count,
                        Shortest(shells.safety_dyn),
                        Shortest(shells.inner_radius),
                        match shells.start {
                            shellsim::StartRule::Paper => ", shells.start = \"t0\"",
                            shellsim::StartRule::ScaleFactor(_) | shellsim::StartRule::Time(_) => {
                                ", shells.start = \"early\""
                            }
                            shellsim::StartRule::Auto { .. } => "",
                        },
                        Shortest(central)
                    ),
                    source: PhysicsError::Shells(e),
                },
            })?;
            Ok(Turnaround {
                energies: run.energies,
                shells: Some(ShellDiagnostics {
                    shells: shells.count,
                    steps: run.steps,
                    energy_error: run.energy_error,
                    energy_tolerance: run.energy_tolerance,
                    crossings: run.crossings,
                    reflections: run.reflections,
                    start: run.start.kind,
                    start_binding: run.start_binding(cosmology.omega_m()),
                    energy_history: Arc::new(run.energy_history),
                    tracks: Arc::new(run.tracks),
                }),
            })
        }
    }
}

/// 𝒰_vir, 𝒰_vir^Λ of a virialized profile.
fn virial_energies(spec: &FinalSpec) -> Result<VirialEnergies, Error> {
    let what = match spec {
        FinalSpec::Nfw { concentration } | FinalSpec::Hernquist { concentration } => format!(
            "final profile (final.profile = \"{}\", final.concentration = {})",
            spec.kind_name(),
            Shortest(*concentration)
        ),
        FinalSpec::Einasto {
            alpha,
            concentration,
        } => format!(
            "final profile (final.profile = \"einasto\", final.alpha = {}, final.concentration = {})",
            Shortest(*alpha),
            Shortest(*concentration)
        ),
        FinalSpec::TopHat => return Ok(VirialEnergies::TOP_HAT),
        FinalSpec::NfwRelation { .. } => unreachable!("solved to a concentration before"),
        FinalSpec::Table(t) => return Ok(VirialEnergies::of(t.as_ref())),
        FinalSpec::Custom(p) => return Ok(VirialEnergies::of(p.as_ref())),
    };
    let profile: Box<dyn FinalProfile> = match spec {
        FinalSpec::Nfw { concentration } => {
            Box::new(profiles::Nfw::new(*concentration).map_err(Step::at(what))?)
        }
        FinalSpec::Hernquist { concentration } => {
            Box::new(profiles::Hernquist::new(*concentration).map_err(Step::at(what))?)
        }
        FinalSpec::Einasto {
            alpha,
            concentration,
        } => Box::new(profiles::Einasto::new(*alpha, *concentration).map_err(Step::at(what))?),
        FinalSpec::TopHat
        | FinalSpec::Table(_)
        | FinalSpec::Custom(_)
        | FinalSpec::NfwRelation { .. } => {
            unreachable!("returned above")
        }
    };
    Ok(VirialEnergies::of(profile.as_ref()))
}

/// The bits of a cosmology's six parameters.
fn params_bits(c: &Cosmology) -> [u64; 6] {
    let p = c.params();
    [p.omega_m, p.omega_lambda, p.h, p.omega_b, p.sigma8, p.n_s].map(f64::to_bits)
}

/// (cosmology, z_c, seed choice), by bits.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct ContextKey {
    cosmology: [u64; 6],
    z_c: u64,
    seed: SeedChoice,
}

impl ContextKey {
    fn new(cosmology: &Cosmology, z_c: f64, seed: SeedChoice) -> ContextKey {
        ContextKey {
            cosmology: params_bits(cosmology),
            z_c: z_c.to_bits(),
            seed,
        }
    }

    fn of(context: &CollapseContext) -> ContextKey {
        ContextKey::new(context.cosmology(), context.z_c(), context.seed().choice())
    }
}

/// A shared table or profile, identified by its allocation (the key holds it, so the
/// address cannot be reused by another value while the key lives).
#[derive(Debug, Clone)]
enum ByAddress {
    /// A table of a concrete type.
    Table(Arc<dyn Any + Send + Sync>),
    /// A custom initial profile.
    Initial(Arc<dyn InitialProfile>),
}

impl ByAddress {
    fn of<T: Any + Send + Sync>(table: &Arc<T>) -> ByAddress {
        ByAddress::Table(table.clone())
    }
    fn address(&self) -> *const () {
        match self {
            ByAddress::Table(t) => Arc::as_ptr(t).cast(),
            ByAddress::Initial(p) => Arc::as_ptr(p).cast(),
        }
    }
}

impl PartialEq for ByAddress {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.address(), other.address())
    }
}
impl Eq for ByAddress {}
impl Hash for ByAddress {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.address().hash(state);
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum SpectrumKey {
    Embedded(&'static str),
    Table(ByAddress),
}

impl SpectrumKey {
    fn new(s: &SpectrumChoice) -> SpectrumKey {
        match s {
            SpectrumChoice::Table(t) => SpectrumKey::Table(ByAddress::of(t)),
            other => SpectrumKey::Embedded(other.embedded_name().unwrap_or_default()),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct SolverKey {
    cosmology: [u64; 6],
    spectrum: SpectrumKey,
    k_max: Option<u64>,
    growth: peaks::GrowthChoice,
    seed: SeedChoice,
}

/// An initial request at a context, by bits.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum InitialSpecKey {
    PowerLaw {
        beta: u64,
        central_ratio: Option<u64>,
    },
    TopHat,
    Peak {
        mass: Option<u64>,
        smoothing: (bool, u64),
        spectrum: SpectrumKey,
        k_max: Option<u64>,
        growth: peaks::GrowthChoice,
    },
    Table(ByAddress),
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct InitialKey {
    context: ContextKey,
    spec: InitialSpecKey,
}

impl InitialKey {
    fn new(context: &CollapseContext, spec: &InitialSpec) -> InitialKey {
        let spec = match spec {
            InitialSpec::PowerLaw {
                beta,
                central_ratio,
            } => InitialSpecKey::PowerLaw {
                beta: beta.to_bits(),
                central_ratio: match central_ratio {
                    CentralRatio::Value(v) => Some(v.to_bits()),
                    CentralRatio::Max => None,
                },
            },
            InitialSpec::TopHat => InitialSpecKey::TopHat,
            InitialSpec::Table(t) => InitialSpecKey::Table(ByAddress::of(t)),
            InitialSpec::Custom(p) => InitialSpecKey::Table(ByAddress::Initial(p.clone())),
            InitialSpec::Peak(p) => InitialSpecKey::Peak {
                mass: p.mass_msun_h.map(f64::to_bits),
                smoothing: match p.smoothing {
                    Smoothing::Mass(m) => (true, m.to_bits()),
                    Smoothing::Ratio(r) => (false, r.to_bits()),
                },
                spectrum: SpectrumKey::new(&p.spectrum),
                k_max: p.k_max_h_mpc.map(f64::to_bits),
                growth: p.growth,
            },
        };
        InitialKey {
            context: ContextKey::of(context),
            spec,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct TurnaroundKey {
    initial: InitialKey,
    solver: Solver,
    /// The shell settings, by bits ([`shell_key`]).
    shells: Option<Vec<u64>>,
}

/// Every shell setting as bits. The destructuring names every field, so a field added to
/// `ShellConfig` does not compile here until the key holds it.
fn shell_key(c: &ShellConfig) -> Vec<u64> {
    let ShellConfig {
        count,
        safety_dyn,
        safety_v,
        safety_a,
        epsilon,
        inner_radius,
        steps,
        energy_tolerance,
        energy_interval,
        start,
        stop_time,
        record_shells,
        softening,
        crossing_steps,
    } = c;
    let (start_kind, start_value) = match *start {
        shellsim::StartRule::Auto { early_scale_factor } => (0, early_scale_factor.to_bits()),
        shellsim::StartRule::Paper => (1, 0),
        shellsim::StartRule::ScaleFactor(a) => (2, a.to_bits()),
        shellsim::StartRule::Time(t) => (3, t.to_bits()),
    };
    let mut key = vec![
        *count as u64,
        safety_dyn.to_bits(),
        safety_v.to_bits(),
        safety_a.to_bits(),
        epsilon.to_bits(),
        inner_radius.to_bits(),
        u64::from(*steps == shellsim::StepScheme::Block),
        energy_tolerance.to_bits(),
        *energy_interval,
        start_kind,
        start_value,
        stop_time.map_or(u64::MAX, f64::to_bits),
        u64::from(stop_time.is_some()),
        softening.to_bits(),
        crossing_steps.to_bits(),
        record_shells.len() as u64,
    ];
    key.extend(record_shells.iter().map(|&i| i as u64));
    key
}

/// Realistic halos (the `halo` module): the library's front door to them.
impl Evaluator {
    /// Solves a realistic halo (the `halo` module's docs): the peak of M with M_f/M at z on the
    /// Eisenstein & Hu spectrum (exact growth), B from the energy identity, then the NFW
    /// concentration, given or self-consistent. The same evaluation as a run-file point with
    /// `method = "energy"`, `profile = "peak"` and `[final] profile = "nfw"`.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `mass_msun_h`, `final.concentration` or the smoothing;
    /// [`Error::Halo`] where no concentration is self-consistent; [`Error::Physics`] for a
    /// failing peak solve, relation or conversion.
    pub fn realistic_halo(
        &self,
        cosmology: &Cosmology,
        request: &HaloRequest,
    ) -> Result<RealisticHalo, Error> {
        let m = request.mass_msun_h;
        if !(m.is_finite() && m > 0.0) {
            return Err(Error::invalid(Field::Mass, Shortest(m), "allowed M > 0"));
        }
        let context = self.context(cosmology, request.z, request.seed)?;
        let peak = PeakSpec {
            mass_msun_h: Some(m),
            smoothing: Smoothing::Ratio(request.smoothing_ratio),
            spectrum: SpectrumChoice::EisensteinHu,
            k_max_h_mpc: None,
            growth: peaks::GrowthChoice::Exact,
        };
        let final_profile = match request.concentration {
            Concentration::Fixed(concentration) => FinalSpec::Nfw { concentration },
            Concentration::Model(model) => FinalSpec::NfwRelation { model },
        };
        let out = self.collapse(
            &context,
            &Request {
                method: Method::Energy,
                ..Request::new(InitialSpec::Peak(peak), final_profile)
            },
        )?;
        let (Some(delta_c), Some(radius_ratio), Some(halo), Some(peak), Some(binding)) = (
            out.delta_c,
            out.radius_ratio,
            out.halo,
            out.peak,
            out.binding,
        ) else {
            unreachable!("a peak's NFW halo at stage virial reports all of these")
        };
        Ok(RealisticHalo {
            delta_c,
            radius_ratio,
            concentration: halo.concentration,
            concentration_200c: halo.concentration_200c,
            mass_200c_msun_h: halo.mass_200c_msun_h,
            nu: peak.nu,
            binding,
            inside_turnaround: halo.inside_turnaround,
        })
    }
}
