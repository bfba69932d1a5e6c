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
//! The cost model of shell runs ([`expected_cost`]) lives here too: a caller prices a run
//! before it starts ([`crate::Evaluator::shell_cost`] for one request).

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
    fn the_exact_split_adds_up_to_the_error_and_extrapolates_to_the_identity() {
        let e = exact_delta_c_error(58.137, 58.01647, 58.09);
        assert!((e.shells_error + e.step_error - (58.137 - 58.01647)).abs() < 1e-12);
        assert!((e.extrapolated() - 58.01647).abs() < 1e-12);
    }
}
