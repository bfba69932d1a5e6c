//! A cheap estimate of what a run will cost ([`expected_cost`]), so that a sweep can start
//! its costliest points first.
//!
//! A fit to measured runs with global steps (ΛCDM 0.27/0.73, z_c = 0, β = 1 power laws of
//! central ratio 1.1–20 and WMAP7 BBKS peaks of 10⁹–10¹⁵ M_⊙/h, N = 10³–10⁴, c = 10⁻⁴–10⁻³):
//!
//! - steps ∝ 1/c (exactly: the criteria scale with c), nearly independent of N (−10 % from
//!   N = 10³ to 10⁴); from the paper's t₀, c·steps = 10.7 (ratio − 1)^{1.5} for power laws
//!   (within 15 % for ratios 2–20; BBKS peaks of the same ratio take 0.3–0.45× as many, so
//!   the estimate ranks peaks among themselves but overestimates them); from an early start
//!   (a = 10⁻³), c·steps = 299 max(1, ratio/1.479)^{0.93} (within 25 %);
//! - the steps scale as (r̃_in/0.01)^{−s} with the inner sphere, where the bouncing shells
//!   set the step after the core has formed (s = [`SPHERE_EXPONENT`] = 1, measured);
//! - crossings ≈ κ N² with κ = 0.133 (ratio − 1.479)^{1.31} for power laws above the
//!   z_c = 0 no-crossing limit 1.479 (within 15 % for ratios 3–20; independent of c);
//! - seconds ≈ 1.1 ns per shell-step + 40 ns per crossing on the 2-core development machine
//!   (the paper's run: 3.35·10⁹ shell-steps and 2.3·10⁷ crossings in 4.6 s).

use crate::{ShellConfig, StartKind};

/// The exponent s of the steps' dependence (r̃_in/0.01)^{−s} on the inner sphere: measured
/// on the paper's run (central ratio 3, N = 10⁴, c = 10⁻⁴), 3.30·10⁵, 1.07·10⁶ and 3.53·10⁶
/// steps at r̃_in = 0.01, 0.003 and 0.001 (×3.25 and ×3.29 per factor 3.33).
pub const SPHERE_EXPONENT: f64 = 1.0;

/// The expected cost of one run ([`expected_cost`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostEstimate {
    /// Global steps.
    pub steps: f64,
    /// Shell-steps, N per step.
    pub shell_steps: f64,
    /// Pairwise shell crossings.
    pub crossings: f64,
    /// Wall seconds of one core, from the two counts.
    pub seconds: f64,
}

/// The expected cost of a run with `config` of a profile of central ratio δ̄_i(0)/δ̄_i(R_i)
/// started by `start` (the paper's t₀ when the profile crosses before turn-around, an early
/// start otherwise): see the module documentation for the fit and its accuracy. Only the
/// order of magnitude and the ranking are meant.
pub fn expected_cost(config: &ShellConfig, central_ratio: f64, start: StartKind) -> CostEstimate {
    let excess = (central_ratio - 1.0).max(0.0);
    let per_safety = match start {
        StartKind::Bounce => 10.7 * excess.powf(1.5),
        StartKind::Early => 299.0 * (central_ratio / 1.479).max(1.0).powf(0.93),
    };
    let sphere = (config.inner_radius / 0.01).powf(-SPHERE_EXPONENT);
    let steps = per_safety * sphere / config.safety_dyn;
    let n = config.count as f64;
    let shell_steps = steps * n;
    let crossings = 0.133 * (central_ratio - 1.479).max(0.0).powf(1.31) * n * n;
    CostEstimate {
        steps,
        shell_steps,
        crossings,
        seconds: 1.1e-9 * shell_steps + 4e-8 * crossings,
    }
}
