//! The convergence policy of shell-code results (issues 13 and 19), one for every front end.
//!
//! - [`ConvergenceMode::Estimate`] (the default): each shell point has two companions, both
//!   at ⌊N/2⌋ shells, one at the point's safety factors and one at twice every safety factor
//!   ([`companion_configs`]); a Richardson step over the three ([`ConvergenceEstimate`]:
//!   first order in 1/N, second in the safety factor) estimates each quantity's error. Where
//!   the point has the energy identity's Δ_c and the Δ_c of its starting energy B₀, Δ_c's
//!   error is split exactly instead ([`exact_delta_c_error`]).
//! - [`ConvergenceMode::Refine`]: the point doubles its dominant resolution
//!   ([`refine_with`]) until the tolerance or a cap ([`ConvergencePolicy::refine_options`]).
//! - [`ConvergenceMode::Off`]: no companions, no estimate.
//!
//! The cost model of shell runs lives here too: the shell code predicts a run's work
//! ([`expected_cost`]: steps, shell-steps, crossings), and a [`Calibration`] of the machine
//! turns work into CPU seconds, so a caller prices a run before it starts
//! ([`crate::Evaluator::shell_cost`] for one request).

pub use shellsim::{
    ConvergenceEstimate, CostEstimate, CostProfile, Estimate, Orders, RefineOptions, RefineStop,
    Refinement, Sample, StartKind, companion_configs, expected_cost, refine_with,
};

/// What a run does about the convergence of its shell points (`shells.convergence`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum ConvergenceMode {
    /// Companion runs at ⌊N/2⌋ shells, at the point's and at 2× its safety factors, and a
    /// Richardson estimate of each shell point's error (the default).
    #[default]
    Estimate,
    /// As `estimate`, doubling the dominant resolution until the tolerance or a cap.
    Refine,
    /// No companion runs, no estimate.
    Off,
}

impl ConvergenceMode {
    /// The name as a run file spells it.
    pub fn name(self) -> &'static str {
        match self {
            ConvergenceMode::Estimate => "estimate",
            ConvergenceMode::Refine => "refine",
            ConvergenceMode::Off => "off",
        }
    }
}

/// The policy's defaults.
pub mod defaults {
    /// The relative error of Δ_c a point is held to: 10⁻³ (issue 13).
    pub const TOLERANCE: f64 = 1e-3;
    /// `refine`'s cap on N_shells: 10⁵.
    pub const MAX_SHELLS: u64 = 100_000;
    /// `refine`'s floor on the safety factor: 10⁻⁵.
    pub const MIN_SAFETY: f64 = 1e-5;
}

/// The convergence policy of a point's shell runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergencePolicy {
    /// `estimate`, `refine` or `off`.
    pub mode: ConvergenceMode,
    /// Relative error of Δ_c to reach.
    pub tolerance: f64,
    /// `refine`'s cap on N_shells.
    pub max_shells: usize,
    /// `refine`'s floor on the safety factor.
    pub min_safety: f64,
}

impl ConvergencePolicy {
    /// The settings of [`refine_with`] for this policy.
    pub fn refine_options(&self) -> RefineOptions {
        RefineOptions {
            tolerance: self.tolerance,
            max_shells: self.max_shells,
            min_safety: self.min_safety,
            orders: Orders::default(),
        }
    }
}

/// What work costs on a machine: its CPU seconds over the development machine's for the same
/// work. The development machine's seconds per unit of work were fitted to measured runs
/// (the `shellsim` cost module's fits; a 2-core AMD EPYC Zen 4 with AVX-512): global steps
/// 1.1 ns per shell-step and 40 ns per crossing (the paper's run: 3.35·10⁹ shell-steps and
/// 2.3·10⁷ crossings in 4.6 s); block steps 0.36 µs per event, 0.15 ns per shell and event
/// and 42 ns per crossing (fig_results_realistic at the paper's resolution: 399 s estimated,
/// 354 s measured).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// This machine's CPU seconds over the development machine's, for the same work.
    pub factor: f64,
}

impl Calibration {
    /// The development machine itself.
    pub const REFERENCE: Calibration = Calibration { factor: 1.0 };

    /// The environment variable that fixes the factor (tests pin it to 1, so that what a cap
    /// refuses does not depend on the machine).
    pub const ENV: &'static str = "DELTAC_CALIBRATION";

    /// CPU seconds of `cost` on this machine.
    pub fn seconds(&self, cost: &CostEstimate) -> f64 {
        let reference = match cost.scheme {
            shellsim::StepScheme::Global => 1.1e-9 * cost.shell_steps + 4e-8 * cost.crossings,
            shellsim::StepScheme::Block => {
                3.6e-7 * cost.steps + 1.5e-10 * cost.shell_steps + 4.2e-8 * cost.crossings
            }
        };
        self.factor * reference
    }

    /// Measures this machine: a probe run (a power law of central ratio 3 in the paper's ΛCDM,
    /// 300 shells, safety 3·10⁻³, global steps: steps and crossings both; tens of
    /// milliseconds), its own counts priced at the development machine's rates against its
    /// measured time, the fastest of three.
    pub fn probe() -> Calibration {
        let cosmology = cosmo::Cosmology::wmap7();
        let config = shellsim::ShellConfig::with_resolution(300, 3e-3);
        let measured = || -> Option<f64> {
            let profile = profiles::PowerLaw::new(1.0, 3.0).ok()?;
            let seed = cosmo::seed_exact(&cosmology, 0.0).ok()?;
            let started = std::time::Instant::now();
            let run = shellsim::simulate(&cosmology, &profile, seed, &config).ok()?;
            let seconds = started.elapsed().as_secs_f64();
            let work = CostEstimate {
                scheme: config.steps,
                steps: run.steps as f64,
                shell_steps: run.shell_steps as f64,
                crossings: run.crossings as f64,
            };
            Some(seconds / Calibration::REFERENCE.seconds(&work))
        };
        let factor = (0..3)
            .filter_map(|_| measured())
            .fold(f64::INFINITY, f64::min);
        if factor.is_finite() && factor > 0.0 {
            Calibration { factor }
        } else {
            Calibration::REFERENCE
        }
    }

    /// This machine's calibration: [`Calibration::ENV`] if set to a positive number, else
    /// [`Calibration::probe`], measured once per process.
    pub fn this_machine() -> Calibration {
        static MEASURED: std::sync::OnceLock<Calibration> = std::sync::OnceLock::new();
        *MEASURED.get_or_init(|| {
            std::env::var(Calibration::ENV)
                .ok()
                .and_then(|v| v.parse::<f64>().ok())
                .filter(|f| f.is_finite() && *f > 0.0)
                .map_or_else(Calibration::probe, |factor| Calibration { factor })
        })
    }
}

/// The name of why a refinement stopped (the cap it reached, or `tolerance`).
pub fn stop_name(stop: RefineStop) -> &'static str {
    match stop {
        RefineStop::Converged => "tolerance",
        RefineStop::ShellCap => "max_shells",
        RefineStop::SafetyCap => "min_safety",
        RefineStop::CostCap => "max_cost",
    }
}

/// Δ_c's error split exactly (issue 19): Δ_c depends on the turn-around state only through
/// B, so Δ_c − Δ_c(identity) = [Δ_c(B₀) − Δ_c(identity)] + [Δ_c − Δ_c(B₀)], the mass bins'
/// error (the shells part) plus the time integration's (the step part, from the run's
/// measured energy drift), and the extrapolated value is the identity's.
pub fn exact_delta_c_error(delta_c: f64, identity: f64, start: f64) -> Estimate {
    Estimate {
        value: delta_c,
        shells_error: start - identity,
        step_error: delta_c - start,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_calibration_prices_the_measured_runs() {
        // The paper's run (global steps): 3.35·10⁹ shell-steps and 2.3·10⁷ crossings in 4.6 s.
        let paper = CostEstimate {
            scheme: shellsim::StepScheme::Global,
            steps: 3.35e5,
            shell_steps: 3.35e9,
            crossings: 2.3e7,
        };
        let s = Calibration::REFERENCE.seconds(&paper);
        assert!((s / 4.6 - 1.0).abs() < 0.01, "{s}");
        // fig_results_realistic's 10¹⁵ M_⊙/h peak at the paper's resolution with block
        // steps (central ratio 27.532, crossing fraction 0.4484): 11.2–12.0 s measured; a
        // single peak run is priced within 0.52–1.63× (the shellsim cost module).
        let config = shellsim::ShellConfig {
            steps: shellsim::StepScheme::Block,
            ..shellsim::ShellConfig::with_resolution(10_000, 1e-4)
        };
        let profile = CostProfile {
            central_ratio: 27.532,
            crossing_fraction: 0.4484,
        };
        let cost = expected_cost(&config, &profile, StartKind::Bounce);
        let s = Calibration::REFERENCE.seconds(&cost);
        assert!((0.52 * 11.2..1.63 * 12.0).contains(&s), "{s}");
        // a machine twice as slow takes twice the seconds for the same work
        assert_eq!(Calibration { factor: 2.0 }.seconds(&cost), 2.0 * s);
        // the probe measures a positive factor (whatever the machine)
        assert!(Calibration::probe().factor > 0.0);
        // Priced, the estimates rank like their runs: power laws at (N, c) = (10³, 10⁻³),
        // measured 0.009 s (ratio 1.3, early start), 0.07 s (ratio 3, t₀) and 0.57 s (ratio
        // 10, t₀) on the development machine (shellsim's cost tests check the counts).
        let cosmology = cosmo::Cosmology::wmap7();
        let seed = cosmo::seed_exact(&cosmology, 0.0).unwrap();
        let limit = collapse::max_central_ratio(&cosmology, seed).unwrap();
        let config = shellsim::ShellConfig::with_resolution(1000, 1e-3);
        let priced: Vec<f64> = [
            (1.3, StartKind::Early),
            (3.0, StartKind::Bounce),
            (10.0, StartKind::Bounce),
        ]
        .into_iter()
        .map(|(ratio, start)| {
            let profile = profiles::PowerLaw::new(1.0, ratio).unwrap();
            let cost = expected_cost(&config, &CostProfile::of(&profile, limit), start);
            Calibration::REFERENCE.seconds(&cost)
        })
        .collect();
        assert!(priced[0] < priced[1] && priced[1] < priced[2], "{priced:?}");
    }

    #[test]
    fn the_exact_split_adds_up_to_the_error_and_extrapolates_to_the_identity() {
        let e = exact_delta_c_error(58.137, 58.01647, 58.09);
        assert!((e.shells_error + e.step_error - (58.137 - 58.01647)).abs() < 1e-12);
        assert!((e.extrapolated() - 58.01647).abs() < 1e-12);
    }
}
