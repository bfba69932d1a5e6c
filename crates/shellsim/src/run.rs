//! One simulation from the initial profile to the outer turn-around: [`simulate`].

use std::sync::atomic::{AtomicBool, Ordering};

use cosmo::Cosmology;
use profiles::InitialProfile;
use profiles::TurnaroundEnergies;

use crate::block::BlockRun;
use crate::initial::StartState;
use crate::system::{CodeEnergies, Outcome, View, softened_sums};
use crate::vector_units::{Kernel, on_vector_units};
use crate::{ShellConfig, ShellError, ShellIntegrator, StepScheme};

/// One energy sample of the run (fig:example, bottom right panel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergySample {
    /// H₀t of the sample.
    pub time: f64,
    /// Steps taken until then.
    pub step: u64,
    /// The energies in code units (mass M₀, length R₀, time 1/H₀).
    pub energies: CodeEnergies,
    /// (E − E₀)/|E₀|, the fractional energy change since the start (|W₀|, the gravitational
    /// energy, replaces |E₀| in the measure-zero case E₀ = 0).
    pub relative_change: f64,
}

/// One recorded point of a chosen shell's history (fig:example).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// H₀t.
    pub time: f64,
    /// r̃ = r/R₀.
    pub radius: f64,
    /// ṽ = v/(R₀H₀Ω_m/2), the paper's code velocity.
    pub velocity: f64,
    /// m̃ = m/M₀, the mass at or inside the shell (its rank + 1 over N, App. C).
    pub enclosed_mass: f64,
}

/// The history of one chosen shell.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellTrack {
    /// Initial index of the shell (0 = innermost at the start).
    pub shell: usize,
    /// Its initial coordinate x = ((shell+1)/N)^{1/3}.
    pub x: f64,
    /// Samples at the start, every `energy_interval` steps and at the end.
    pub points: Vec<TrackPoint>,
}

/// The shells at the end of the run, in radius order.
#[derive(Debug, Clone, PartialEq)]
pub struct FinalShells {
    /// r̃ = r/R₀, ascending.
    pub radius: Vec<f64>,
    /// ṽ = v/(R₀H₀Ω_m/2).
    pub velocity: Vec<f64>,
    /// Initial index of the shell at each rank.
    pub shell: Vec<usize>,
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct ShellRun {
    /// 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ from the shells at the outer turn-around (eq:u_ta_sim …
    /// eq:u_ta_lam_sim).
    pub energies: TurnaroundEnergies,
    /// The start (t₀, 𝔛₀, t_ta, 𝔛_ta).
    pub start: StartState,
    /// Number of steps: global steps, plus events (steps of the finest occupied level) in
    /// the block-step phases of [`StepScheme::Block`].
    pub steps: u64,
    /// Shell steps (force evaluations): N per global step, plus the sum over shells of their
    /// own steps in the block-step phases.
    pub shell_steps: u64,
    /// max |E − E₀|/|E₀| over the energy samples, the end included.
    pub energy_error: f64,
    /// The tolerance the run was held to ([`ShellConfig::energy_tolerance`]).
    pub energy_tolerance: f64,
    /// Pairwise shell crossings (adjacent swaps restoring radius order).
    pub crossings: u64,
    /// Bounces off the inner sphere.
    pub reflections: u64,
    /// The final state.
    pub shells: FinalShells,
    /// Energy samples, start and end included.
    pub energy_history: Vec<EnergySample>,
    /// Histories of the shells in [`ShellConfig::record_shells`].
    pub tracks: Vec<ShellTrack>,
}

impl ShellRun {
    /// True when the energy drift stayed within the configured tolerance. A run that fails
    /// this still returns its numbers; the caller decides how to warn.
    pub fn energy_within_tolerance(&self) -> bool {
        self.energy_error <= self.energy_tolerance
    }

    /// B₀: the total energy of the shells at the start in the units of
    /// B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ (GM²/R_ta), i.e. the energy identity's discrete sum over this
    /// run's own mass bins. Each of 𝒰_ta, 𝒦_ta and ζ𝒰_ta^Λ is −(10/3)(𝔛_ta𝔛_0²/Ω_m) times its
    /// code-unit energy ([`turnaround_energies`]), so B₀ = −(10/3)(𝔛_ta𝔛_0²/Ω_m) E₀; the run
    /// keeps B to B₀ within its energy error, past every crossing.
    pub fn start_binding(&self, omega_m: f64) -> f64 {
        let e0 = self.energy_history[0].energies.total();
        let (x0, xta) = (self.start.outer_radius, self.start.turnaround_radius);
        -10.0 / 3.0 * xta * x0 * x0 / omega_m * e0
    }
}

/// 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ from the shells at the end (eq:u_ta_sim and the two after it).
///
/// `sums` = [Σ m̃_j/r̃_j (with the thick-shell overlap terms), Σ u_j², Σ r̃_j²] (u = dr̃/dt̃ = (Ω_m/2)ṽ). Derived from eq:zeta,
/// eq:kappa_def and eq:U_lam_non_dim with GM₀ = R₀³H₀²Ω_m/(2𝔛_0³) (eq:mo_code, eq:delta_0) and
/// R_ta/R₀ = 𝔛_ta/𝔛_0:
/// 𝒰_ta = (5/3)(𝔛_ta/𝔛_0) Δm̃ Σ m̃_j/r̃_j,
/// 𝒦_ta = (5/12) Ω_m 𝔛_ta 𝔛_0² Δm̃ Σ ṽ_j² = (5/3)(𝔛_ta𝔛_0²/Ω_m) Δm̃ Σ u_j²,
/// 𝒰_ta^Λ = (5/3)(𝔛_0/𝔛_ta)² Δm̃ Σ r̃_j².
/// The printed prefactors of App. C agree with this derivation.
pub(crate) fn turnaround_energies(
    sums: [f64; 3],
    count: usize,
    omega_m: f64,
    start: &StartState,
) -> TurnaroundEnergies {
    let (x0, xta) = (start.outer_radius, start.turnaround_radius);
    let dm = 1.0 / count as f64;
    let [m_over_r, u2, r2] = sums;
    TurnaroundEnergies {
        potential: 5.0 / 3.0 * (xta / x0) * dm * m_over_r,
        kinetic: 5.0 / 3.0 * xta * x0 * x0 / omega_m * dm * u2,
        lambda_potential: 5.0 / 3.0 * (x0 / xta).powi(2) * dm * r2,
    }
}

/// Runs the shell code of App. C from the start to the outer shell's turn-around.
///
/// `seed` is δ̄_i(R_i)/a_i of the outer shell (e.g. [`cosmo::seed_exact`] at the collapse
/// redshift); shell j has seed shape(x_j)·seed. The run ends exactly at t_ta =
/// [`cosmo::ShellOrbit::turnaround_time`] of the outer shell. Deterministic: the same inputs
/// give bit-identical results (the initial state may be built on several threads, each shell
/// independently; the integration is sequential).
///
/// # Errors
/// [`ShellError::InvalidConfig`] / [`ShellError::RecordedShellOutOfRange`] for bad settings;
/// [`ShellError::NoCrossingStart`], [`ShellError::InvalidStart`] or
/// [`ShellError::CrossedAtStart`] when there is no valid start time; [`ShellError::Cosmo`]
/// when a shell never turns around (seed below the critical one).
pub fn simulate(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
) -> Result<ShellRun, ShellError> {
    simulate_cancellable(cosmo, profile, seed, config, &AtomicBool::new(false))
}

/// [`simulate`], stopped with [`ShellError::Cancelled`] at the first step after `cancel` is
/// set (another thread's Ctrl-C): the step loop reads the flag once per step, a relaxed
/// load that costs nothing beside the step.
///
/// # Errors
/// As [`simulate`], and [`ShellError::Cancelled`].
pub fn simulate_cancellable(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
    cancel: &AtomicBool,
) -> Result<ShellRun, ShellError> {
    config.validate()?;
    if !seed.is_finite() {
        return Err(ShellError::InvalidConfig {
            name: "seed",
            value: seed,
            allowed: "finite",
        });
    }
    let integrator = ShellIntegrator::new(cosmo, profile, seed, config)?;
    let start = integrator.start();
    let n = config.count;
    let om = cosmo.omega_m();
    let mut recorder = Recorder::new(config, om);
    let outcome = on_vector_units(Integration {
        integrator,
        config,
        recorder: &mut recorder,
        cancel,
    })
    .ok_or(ShellError::Cancelled)?;
    let sums = softened_sums(&outcome.radius, &outcome.velocity, config.softening);
    let energies = turnaround_energies(sums, n, om, &start);
    let finite = [
        energies.potential,
        energies.kinetic,
        energies.lambda_potential,
    ];
    if !finite.iter().all(|e| e.is_finite()) {
        return Err(ShellError::NonFinite {
            steps: outcome.steps,
            potential: energies.potential,
            kinetic: energies.kinetic,
        });
    }
    Ok(ShellRun {
        energies,
        start,
        steps: outcome.steps,
        shell_steps: outcome.shell_steps,
        energy_error: recorder.max_change,
        energy_tolerance: config.energy_tolerance,
        crossings: outcome.crossings,
        reflections: outcome.reflections,
        shells: FinalShells {
            radius: outcome.radius,
            velocity: outcome.velocity.iter().map(|u| 2.0 * u / om).collect(),
            shell: outcome.id.iter().map(|&i| i as usize).collect(),
        },
        energy_history: recorder.history,
        tracks: recorder.tracks,
    })
}

/// The integration loop of [`simulate`]: global or block steps to the outer turn-around,
/// with the energy samples and shell tracks; `None` once `cancel` is set.
struct Integration<'a> {
    integrator: ShellIntegrator,
    config: &'a ShellConfig,
    recorder: &'a mut Recorder,
    cancel: &'a AtomicBool,
}

impl Kernel for Integration<'_> {
    type Output = Option<Outcome>;

    #[inline(always)]
    fn run(self) -> Option<Outcome> {
        let Integration {
            integrator,
            config,
            recorder,
            cancel,
        } = self;
        let cancelled = || cancel.load(Ordering::Relaxed);
        match config.steps {
            StepScheme::Global => {
                let mut sys = integrator.into_system();
                recorder.sample(&sys.view());
                while !sys.finished() {
                    if cancelled() {
                        return None;
                    }
                    sys.step();
                    if sys.steps.is_multiple_of(config.energy_interval) && !sys.finished() {
                        recorder.sample(&sys.view());
                    }
                }
                recorder.sample(&sys.view());
                Some(sys.outcome())
            }
            StepScheme::Block => {
                let mut run = BlockRun::new(integrator.into_system());
                recorder.sample(&run.view());
                while !run.finished() {
                    if cancelled() {
                        return None;
                    }
                    run = run.advance();
                    if run.units().is_multiple_of(config.energy_interval) && !run.finished() {
                        recorder.sample(&run.view());
                    }
                }
                recorder.sample(&run.view());
                Some(run.outcome())
            }
        }
    }
}

/// Collects energy samples and shell tracks.
struct Recorder {
    history: Vec<EnergySample>,
    tracks: Vec<ShellTrack>,
    /// E₀ and the scale |E₀| of the relative drift.
    initial: Option<(f64, f64)>,
    max_change: f64,
    omega_m: f64,
    count: usize,
}

impl Recorder {
    fn new(config: &ShellConfig, omega_m: f64) -> Recorder {
        Recorder {
            history: Vec::new(),
            tracks: config
                .record_shells
                .iter()
                .map(|&shell| ShellTrack {
                    shell,
                    x: crate::initial::shell_coordinate(shell, config.count),
                    points: Vec::new(),
                })
                .collect(),
            initial: None,
            max_change: 0.0,
            omega_m,
            count: config.count,
        }
    }

    fn sample(&mut self, v: &View<'_>) {
        let e = v.energies.total();
        // |E₀| is the scale of the drift; a sphere with E₀ = 0 exactly uses |W₀| instead.
        let scale = match v.energies.total().abs() {
            x if x > 0.0 => x,
            _ => v.energies.gravitational.abs(),
        };
        let (e0, scale0) = *self.initial.get_or_insert((e, scale));
        let change = (e - e0) / scale0;
        self.max_change = self.max_change.max(change.abs());
        self.history.push(EnergySample {
            time: v.time,
            step: v.steps,
            energies: v.energies,
            relative_change: change,
        });
        if self.tracks.is_empty() {
            return;
        }
        for (rank, &id) in v.id.iter().enumerate() {
            if let Some(track) = self.tracks.iter_mut().find(|t| t.shell == id as usize) {
                track.points.push(TrackPoint {
                    time: v.time,
                    radius: v.radius[rank],
                    velocity: 2.0 * v.velocity[rank] / self.omega_m,
                    enclosed_mass: (rank + 1) as f64 / self.count as f64,
                });
            }
        }
    }
}
