//! A cheap estimate of what a run will cost ([`expected_cost`]), so that a sweep can start
//! its costliest points first and refuse runs above a cost cap.
//!
//! # Global steps ([`StepScheme::Global`])
//!
//! A fit to measured runs with global steps (ΛCDM 0.27/0.73, z_c = 0, β = 1 power laws of
//! central ratio 1.1–20 and WMAP7 BBKS peaks of 10⁹–10¹⁵ M_⊙/h, N = 10³–10⁴, c = 10⁻⁴–10⁻³):
//!
//! - steps ∝ 1/c (exactly: the criteria scale with c), nearly independent of N (−10 % from
//!   N = 10³ to 10⁴); from the paper's t₀, c·steps = 10.7 (ratio − 1)^{1.5} for power laws
//!   (within 15 % for ratios 2–20; BBKS peaks of the same ratio take 0.3–0.45× as many, so
//!   the estimate ranks peaks among themselves but overestimates them); from an early start
//!   (a = 10⁻³), c·steps = 3.6 for the expansion from a = 10⁻³, plus the t₀ fit where the
//!   profile crosses (its crossing fraction is above 0): within 0.92–1.02× for ratios
//!   1.1–1.45, 0.87–1.24× for 2–20 at N = 10³ and 4·10³, c = 10⁻³ (the step criteria's
//!   length is 𝔛_c whatever the start, so after the core has formed both starts step
//!   alike);
//! - the steps scale as (r̃_in/0.01)^{−s} with the inner sphere, where the bouncing shells
//!   set the step after the core has formed (s = [`SPHERE_EXPONENT`] = 1, measured);
//! - crossings ≈ κ N² with κ = 0.133 (ratio − 1.479)^{1.31} for power laws above the
//!   z_c = 0 no-crossing limit 1.479 (within 15 % for ratios 3–20; independent of c);
//! - work: shell-steps and crossings (the paper's run: 3.35·10⁹ shell-steps and 2.3·10⁷
//!   crossings; 4.6 s on the development machine, see `deltac::convergence::Calibration`).
//!
//! # Block steps ([`StepScheme::Block`]) from the paper's t₀
//!
//! The central ratio alone does not tell a peak from a power law: at the same ratio a BBKS
//! peak crosses 20–30× less often and takes 2–3× fewer events, because only its core
//! collapses before turn-around. The fit therefore also uses the *crossing fraction* f
//! ([`CostProfile::crossing_fraction`]): the fraction of the (equal-mass) shells whose
//! δ̄_i(x)/δ̄_i(R_i) exceeds the no-crossing limit, i.e. that fall through the centre before
//! the outer turn-around (x_f³ with δ̄_i(x_f)/δ̄_i(R_i) = the limit; 0.06–0.45 for the
//! peaks below, 0.14–0.93 for power laws of ratio 2–20). Fitted to 180 runs of
//! fig_results_realistic's grid (WMAP7 BBKS peaks (M, M_f) = (10¹⁵, 10¹⁰) … (10⁹, 10³) M_⊙/h,
//! z_c = 0–10, central ratio 3.2–27.5, N ∈ {5·10³, 10⁴}, c ∈ {10⁻⁴, 2·10⁻⁴}, measured on the
//! idle 2-core machine, two runs at a time) and 16 power-law runs (ΛCDM 0.27/0.73, z_c = 0,
//! β = 1, ratio 2–20, N = 10³–4·10³, c = 10⁻³–10⁻⁴, one thread, user seconds):
//!
//! - events (the steps of the finest occupied level): c·steps = 34 (ratio − 1)^{0.95}
//!   f^{0.46} (1 − f)^{−0.28}, within 0.86–1.15× on the peaks and 0.81–1.15× on the power
//!   laws (−10 % from N = 10³ to 4·10³ on power laws, from 5·10³ to 10⁴ on peaks, left out);
//!   (r̃_in/0.01)^{−s} as above (measured
//!   for block steps: s = 1.05 at ratio 3, 1.21 at ratio 10, r̃_in 0.01 → 0.003);
//! - crossings = κ N² with κ = 1.08 f² (1 − f)^{−0.62}, within 0.94–1.09× on the peaks,
//!   0.78–1.33× on the power laws (independent of c);
//! - work: events, shell-events and crossings; an event steps only the fast shells (power
//!   laws: 8.4–9.4 % of N), so its cost grows more slowly than N. What they cost in seconds
//!   is a machine's calibration (`deltac::convergence::Calibration`), not physics.
//!
//! A sweep's total is within 15 %. At the paper's resolution, with the step companion at
//! (⌊N/2⌋, 2c) and the scaled coefficients, on the idle machine: fig_results_realistic
//! 399 s estimated against 354 s (the runs' seconds; 392 s of CPU for the whole
//! `reproduce --paper-resolution`); its 30 points of z_c ∈ {0, 0.5, 1, 2, 3, 5} 204 s against
//! 191 s (190 s of CPU); at its own resolution (N = 2000, c = 10⁻³, outside the fitted range)
//! 16 s against 15.5 s. Its 12 runs of 10¹⁵ M_⊙/h peaks at (N, c), the largest central
//! ratio and crossing fraction, are estimated costliest (the fit grows with both) and
//! measured so: 7.1–12.0 s against at most 5.5 s for any other run.
//!
//! Block steps from an early start without crossings never leave the global step (the kicks
//! never fall below the switch threshold: c·steps 3.5–3.9 for ratios 1.1–1.45 at N = 10³,
//! c = 10⁻³, as the global steps), so they get the global estimate; with crossings from an
//! early start the events are 1.3–1.6× the global fit's steps (ratios 2–20), not fitted.

use profiles::InitialProfile;

use crate::{ShellConfig, StartKind, StepScheme};

/// The exponent s of the steps' dependence (r̃_in/0.01)^{−s} on the inner sphere: measured
/// on the paper's run (central ratio 3, N = 10⁴, c = 10⁻⁴), 3.30·10⁵, 1.07·10⁶ and 3.53·10⁶
/// steps at r̃_in = 0.01, 0.003 and 0.001 (×3.25 and ×3.29 per factor 3.33).
pub const SPHERE_EXPONENT: f64 = 1.0;

/// c·steps of the expansion from an early start (a = 10⁻³) to turn-around without crossings,
/// where the dynamical criterion sets the step: 3.5–3.9 for β = 1 power laws of central
/// ratio 1.1–1.45 at N = 10³ and 4·10³, c = 10⁻³ (ΛCDM 0.27/0.73, z_c = 0).
const EARLY_EXPANSION: f64 = 3.6;

/// What the estimate needs to know of the initial profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostProfile {
    /// Central ratio δ̄_i(0)/δ̄_i(R_i).
    pub central_ratio: f64,
    /// Crossing fraction f = x_f³ ∈ [0, 1], x_f where δ̄_i(x_f)/δ̄_i(R_i) equals the
    /// no-crossing limit of the central ratio (0 below it): the fraction of the equal-mass
    /// shells that fall through the centre before the outer turn-around.
    pub crossing_fraction: f64,
}

impl CostProfile {
    /// The central ratio and crossing fraction of `profile` against the no-crossing limit
    /// `limit` of the central ratio (`collapse::max_central_ratio` at z_c).
    pub fn of(profile: &dyn InitialProfile, limit: f64) -> CostProfile {
        let central_ratio = profile.central_ratio();
        // the shape falls from the central ratio at x = 0 to 1 at the edge: x_f by the
        // project's root finder where it meets the limit inside; a profile it cannot follow
        // (a non-finite shape) counts as crossing throughout, the costliest guess
        let x_f = if central_ratio <= limit {
            0.0
        } else if profile.shape(1.0) > limit {
            1.0
        } else {
            let meets = |x: f64| profile.shape(x) - limit;
            numerics::brent(meets, 0.0, 1.0, numerics::Brent::default()).unwrap_or(1.0)
        };
        CostProfile {
            central_ratio,
            crossing_fraction: x_f.powi(3),
        }
    }
}

/// The expected work of one run ([`expected_cost`]): counts, not seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostEstimate {
    /// The step scheme the counts are of.
    pub scheme: StepScheme,
    /// Steps: global steps, or block-step events.
    pub steps: f64,
    /// Shell-steps, N per step (with block steps N per event, an upper bound of the shells
    /// an event steps).
    pub shell_steps: f64,
    /// Pairwise shell crossings.
    pub crossings: f64,
}

/// The expected cost of a run with `config` (its [`ShellConfig::steps`] scheme) of a
/// profile described by `profile`, started by `start` (the paper's t₀ when the profile
/// crosses before turn-around, an early start otherwise): see the module documentation for
/// the fits and their accuracy. Meant for the order of magnitude and the ranking.
pub fn expected_cost(
    config: &ShellConfig,
    profile: &CostProfile,
    start: StartKind,
) -> CostEstimate {
    let sphere = (config.inner_radius / 0.01).powf(-SPHERE_EXPONENT);
    let n = config.count as f64;
    let ratio = profile.central_ratio;
    if config.steps == StepScheme::Block && start == StartKind::Bounce {
        let f = profile.crossing_fraction.clamp(0.0, 1.0 - 1e-9);
        let per_safety =
            34.0 * (ratio - 1.0).max(0.0).powf(0.95) * f.powf(0.46) / (1.0 - f).powf(0.28);
        let steps = per_safety * sphere / config.safety_dyn;
        let crossings = 1.08 * f * f / (1.0 - f).powf(0.62) * n * n;
        return CostEstimate {
            scheme: StepScheme::Block,
            steps,
            shell_steps: steps * n,
            crossings,
        };
    }
    let excess = (ratio - 1.0).max(0.0);
    let after_t0 = 10.7 * excess.powf(1.5) * sphere;
    let per_safety = match start {
        StartKind::Bounce => after_t0,
        StartKind::Early if profile.crossing_fraction > 0.0 => EARLY_EXPANSION + after_t0,
        StartKind::Early => EARLY_EXPANSION,
    };
    let steps = per_safety / config.safety_dyn;
    let shell_steps = steps * n;
    let crossings = 0.133 * (ratio - 1.479).max(0.0).powf(1.31) * n * n;
    CostEstimate {
        scheme: StepScheme::Global,
        steps,
        shell_steps,
        crossings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// fig_results_realistic's 10¹⁵ M_⊙/h peak (M_f = 10¹⁰ M_⊙/h, WMAP7, CAMB spectrum) at
    /// z_c = 0 and the paper's resolution with block steps: central ratio 27.532 and crossing
    /// fraction 0.4484 (x_f = 0.7654 against the limit 1.4803), measured on the idle
    /// development machine at 6 664 548 events, 32 028 498 crossings and 11.2–12.0 s (the
    /// point run alone with one thread, and beside another run; 6 539 140 events and
    /// 12.6–15.8 s before the block-step changes of issue 13 moved the chaotic part).
    #[test]
    fn block_fit_matches_the_paper_resolution_run_of_a_massive_peak() {
        let config = ShellConfig {
            steps: StepScheme::Block,
            ..ShellConfig::with_resolution(10_000, 1e-4)
        };
        let profile = CostProfile {
            central_ratio: 27.532,
            crossing_fraction: 0.4484,
        };
        let cost = expected_cost(&config, &profile, StartKind::Bounce);
        // the stated accuracies on the peaks: events 0.86–1.15×, crossings 0.94–1.09×
        let events = cost.steps / 6_664_548.0;
        assert!((0.86..1.15).contains(&events), "{cost:?}");
        let crossings = cost.crossings / 32_028_498.0;
        assert!((0.94..1.09).contains(&crossings), "{cost:?}");
        // the global fit for the same run: c·steps 10.7 (ratio − 1)^1.5 = 1462 per 10⁻⁴
        let global = expected_cost(
            &ShellConfig::with_resolution(10_000, 1e-4),
            &profile,
            StartKind::Bounce,
        );
        assert!((global.steps / 1.462e7 - 1.0).abs() < 1e-3, "{global:?}");
    }

    #[test]
    fn crossing_fraction_of_a_power_law_is_where_its_shape_meets_the_limit() {
        // β = 1: δ̄_i(x)/δ̄_i(R_i) = C − (C − 1) x, so x_f = (C − limit)/(C − 1)
        let profile = profiles::PowerLaw::new(1.0, 3.0).unwrap();
        let f = CostProfile::of(&profile, 1.5).crossing_fraction;
        assert!((f - 0.75_f64.powi(3)).abs() < 1e-9, "{f}");
        // below the limit nothing crosses
        let below = profiles::PowerLaw::new(1.0, 1.3).unwrap();
        assert_eq!(CostProfile::of(&below, 1.5).crossing_fraction, 0.0);
    }
}
