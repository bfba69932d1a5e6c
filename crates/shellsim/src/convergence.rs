//! Convergence estimates of a shell run (issue 13): from two companion runs at half the
//! shells, one at the run's safety factor and one at twice it, a Richardson estimate of the
//! converged turn-around energies 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ and of the run's own error, per
//! resolution parameter.
//!
//! A run at N shells and safety factor c (all three of c_dyn, c_v, c_a) has errors that go as
//! a_N/N^p (the equal-mass binning of eq:m0_initial, p = 1: the right-end sums of eq:u_ta_sim)
//! and a_c·c^q (the KDK leapfrog, q = 2), additive to leading order:
//! Q(N, c) ≈ Q∞ + a_N/N^p + a_c·c^q + O(c^q/N^p). The binning error is measured by N → N' < N
//! at c, the step error by c → c' > c at N' (the cheaper pair: half the shells, a quarter of
//! the crossings), and a_c measured at N' applies at N up to the cross term:
//!
//! ```text
//! E_N = (Q(N', c) − Q(N, c)) / ((N/N')^p − 1),   E_c = (Q(N', c') − Q(N', c)) / ((c'/c)^q − 1),
//! Q∞ ≈ Q − E_N − E_c,   |Q − Q∞| ≲ |E_N| + |E_c|.
//! ```
//!
//! Against the step error measured at N itself, (Q(N, c') − Q(N, c))/((c'/c)^q − 1): the
//! same within 0.1 % for each energy on the tests' no-crossing case (central ratio 1.479 from
//! a = 10⁻³; N = 10³, 10⁴, 10⁵ at c = 10⁻², N = 10³, 10⁴ at 10⁻³, N = 10³ at 10⁻⁴). After crossings E_c of Δ_c is mostly the chaotic
//! part (next paragraph): on the 30 peak points of fig:results_realistic at the paper's (10⁴, 10⁻⁴) it
//! is ≤ 0.1 |E_N| at either count but of opposite sign at N/2 and N for 10 of them, so
//! |E_N| + |E_c| moved by −0.6 % … +7 % (median +0.1 %), while the step companions' cost fell
//! from 75 to 37 CPU s (the same steps, a quarter of the crossings).
//!
//! [`ConvergenceEstimate::combine`] is the pure combination of three results ([`Sample`]s),
//! so the runs may be made anywhere (separate keyed points of a sweep);
//! [`simulate_with_estimate`] makes the two companions itself (on the rayon pool) and
//! [`refine`] doubles the resolution that dominates the error until a tolerance or a cap.
//! Any function of the energies (R_vir/R_ta, Δ_c) gets its estimate from
//! [`ConvergenceEstimate::quantity`], which applies the same combination to its values on the
//! three runs.
//!
//! Where no shell crosses, the orders are measured (p = 1.0, q = 2.0) and the estimate
//! brackets the error against the analytic mapping (the crate's and the workspace's tests).
//! After crossings 𝒰_ta and 𝒦_ta each carry a chaotic part, the phase of the multistream
//! core's oscillation at t_ta (1–3 % on the central-ratio-3 power law for N ≤ 1.6·10⁴, not
//! monotone in N or c), which no Richardson step captures; their difference, the binding
//! energy 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ that alone fixes R_vir/R_ta and Δ_c (eq:cubic_gen), is the
//! conserved energy and converges at the orders above. So judge a crossing run by the
//! estimate of Δ_c or of [`ConvergenceEstimate::binding`], not of 𝒰_ta alone.
//!
//! ```
//! use shellsim::{ConvergenceEstimate, Sample, TurnaroundEnergies};
//! let e = |u: f64| TurnaroundEnergies { potential: u, kinetic: 0.1, lambda_potential: 0.9 };
//! // 𝒰 = 2 + 1/N + 10c²: runs at (1000, 0.01), (500, 0.01) and (500, 0.02).
//! let q = |n: f64, c: f64| 2.0 + 1.0 / n + 10.0 * c * c;
//! let est = ConvergenceEstimate::combine(
//!     Sample { energies: e(q(1000.0, 0.01)), count: 1000, safety: 0.01 },
//!     Sample { energies: e(q(500.0, 0.01)), count: 500, safety: 0.01 },
//!     Sample { energies: e(q(500.0, 0.02)), count: 500, safety: 0.02 },
//!     Default::default(),
//! )
//! .unwrap();
//! let u = est.potential();
//! assert!((u.extrapolated() - 2.0).abs() < 1e-12);
//! assert!((u.shells_error - 1e-3).abs() < 1e-12 && (u.step_error - 1e-3).abs() < 1e-12);
//! ```

use cosmo::Cosmology;
use profiles::InitialProfile;
use rayon::prelude::*;

use crate::{ShellConfig, ShellError, ShellRun, TurnaroundEnergies, simulate};

/// The resolution parameters whose error is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// N_shells, the mass binning.
    Shells,
    /// The safety factors c_dyn = c_v = c_a, the time step.
    Step,
}

/// Orders of the error in each resolution parameter: error ∝ N^{−shells} and ∝ c^{step}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orders {
    /// p: the mass binning is first order in 1/N (the right-end sums over equal-mass shells;
    /// measured 1.0 in the no-crossing regime, see the crate's tests).
    pub shells: f64,
    /// q: the KDK leapfrog is second order in the safety factor (measured 2.0 without
    /// crossings).
    pub step: f64,
}

impl Default for Orders {
    fn default() -> Self {
        Orders {
            shells: 1.0,
            step: 2.0,
        }
    }
}

/// The result of one run as the estimate needs it: its energies and its resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ of the run.
    pub energies: TurnaroundEnergies,
    /// N_shells of the run.
    pub count: usize,
    /// Its safety factor c (c_dyn = c_v = c_a).
    pub safety: f64,
}

impl Sample {
    /// The sample of a finished run made with `config` (its c_dyn stands for all three
    /// safety factors, which the companions scale together).
    pub fn of(run: &ShellRun, config: &ShellConfig) -> Sample {
        Sample {
            energies: run.energies,
            count: config.count,
            safety: config.safety_dyn,
        }
    }
}

/// The estimate for one quantity Q of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Q of the run itself.
    pub value: f64,
    /// E_N, the signed error of Q from the mass binning (Q − Q(N → ∞)).
    pub shells_error: f64,
    /// E_c, the signed error of Q from the time step (Q − Q(c → 0)).
    pub step_error: f64,
}

impl Estimate {
    /// Q∞ = Q − E_N − E_c, the Richardson estimate of the converged value.
    pub fn extrapolated(&self) -> f64 {
        self.value - self.shells_error - self.step_error
    }

    /// |E_N| + |E_c|, the estimated error of the run (a bound when the two have opposite
    /// signs).
    pub fn error(&self) -> f64 {
        self.shells_error.abs() + self.step_error.abs()
    }

    /// [`Estimate::error`] over |Q∞| (infinite where Q∞ = 0).
    pub fn relative_error(&self) -> f64 {
        self.error() / self.extrapolated().abs()
    }

    /// The parameter with the larger error (the step on a tie).
    pub fn dominant(&self) -> Resolution {
        if self.shells_error.abs() > self.step_error.abs() {
            Resolution::Shells
        } else {
            Resolution::Step
        }
    }
}

/// The convergence estimate of a run: its result and its two companions'.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergenceEstimate {
    /// The run at (N, c).
    pub run: Sample,
    /// The companion with fewer shells, (N' < N, c).
    pub fewer_shells: Sample,
    /// The companion with fewer shells and a larger safety factor, (N', c' > c).
    pub larger_step: Sample,
    /// The orders assumed.
    pub orders: Orders,
}

impl ConvergenceEstimate {
    /// Combines a run with its two companions (see the module documentation).
    ///
    /// # Errors
    /// [`ShellError::InvalidConfig`] naming the companion when `fewer_shells` does not have
    /// fewer shells at the same safety factor, `larger_step` not the shells of `fewer_shells`
    /// at a larger safety factor, an order is not finite and positive, or an energy is not
    /// finite.
    pub fn combine(
        run: Sample,
        fewer_shells: Sample,
        larger_step: Sample,
        orders: Orders,
    ) -> Result<ConvergenceEstimate, ShellError> {
        let bad = |name: &'static str, value: f64, allowed: &'static str| {
            Err(ShellError::InvalidConfig {
                name,
                value,
                allowed,
            })
        };
        if !(fewer_shells.count >= 2 && fewer_shells.count < run.count) {
            return bad(
                "fewer_shells.count",
                fewer_shells.count as f64,
                "in [2, count of the run)",
            );
        }
        if fewer_shells.safety != run.safety {
            return bad(
                "fewer_shells.safety",
                fewer_shells.safety,
                "the safety factor of the run",
            );
        }
        if larger_step.count != fewer_shells.count {
            return bad(
                "larger_step.count",
                larger_step.count as f64,
                "the shell count of the fewer-shells companion",
            );
        }
        if !(run.safety > 0.0 && larger_step.safety > run.safety) {
            return bad(
                "larger_step.safety",
                larger_step.safety,
                "above the (positive) safety factor of the run",
            );
        }
        for (name, value) in [
            ("orders.shells", orders.shells),
            ("orders.step", orders.step),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return bad(name, value, "finite and > 0");
            }
        }
        for (name, s) in [
            ("run.energies", run),
            ("fewer_shells.energies", fewer_shells),
            ("larger_step.energies", larger_step),
        ] {
            let e = s.energies;
            if let Some(v) = [e.potential, e.kinetic, e.lambda_potential]
                .into_iter()
                .find(|v| !v.is_finite())
            {
                return bad(name, v, "finite");
            }
        }
        Ok(ConvergenceEstimate {
            run,
            fewer_shells,
            larger_step,
            orders,
        })
    }

    /// The estimate of Q = `f`(energies) from its values on the three runs (first order in
    /// the errors, like the Richardson step itself): R_vir/R_ta or Δ_c through `virial`.
    ///
    /// # Errors
    /// Whatever `f` returns on one of the three runs.
    pub fn quantity<E>(
        &self,
        f: impl Fn(&TurnaroundEnergies) -> Result<f64, E>,
    ) -> Result<Estimate, E> {
        Ok(self.estimate(
            f(&self.run.energies)?,
            f(&self.fewer_shells.energies)?,
            f(&self.larger_step.energies)?,
        ))
    }

    /// The estimate of a quantity Q from its values on the run (`q`), on the fewer-shells
    /// companion (`q_shells`) and on the larger-step companion (`q_step`), however they were
    /// computed (e.g. Δ_c of each run as a pipeline reports it): the formulas of the module
    /// documentation (E_N from `q_shells` − `q`, E_c from `q_step` − `q_shells`).
    pub fn estimate(&self, q: f64, q_shells: f64, q_step: f64) -> Estimate {
        let shells_ratio = self.run.count as f64 / self.fewer_shells.count as f64;
        let step_ratio = self.larger_step.safety / self.run.safety;
        Estimate {
            value: q,
            shells_error: (q_shells - q) / (shells_ratio.powf(self.orders.shells) - 1.0),
            step_error: (q_step - q_shells) / (step_ratio.powf(self.orders.step) - 1.0),
        }
    }

    /// [`ConvergenceEstimate::quantity`] of a function that cannot fail.
    fn exact(&self, f: impl Fn(&TurnaroundEnergies) -> f64) -> Estimate {
        match self.quantity(|e| Ok::<f64, std::convert::Infallible>(f(e))) {
            Ok(e) => e,
            Err(never) => match never {},
        }
    }

    /// The estimate of 𝒰_ta.
    pub fn potential(&self) -> Estimate {
        self.exact(|e| e.potential)
    }

    /// The estimate of 𝒦_ta.
    pub fn kinetic(&self) -> Estimate {
        self.exact(|e| e.kinetic)
    }

    /// The estimate of 𝒰_ta^Λ.
    pub fn lambda_potential(&self) -> Estimate {
        self.exact(|e| e.lambda_potential)
    }

    /// The estimate of the binding energy 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ (eq:cubic_gen) for
    /// ζ = (Ω_Λ/Ω_m)𝔛_ta³ (eq:zeta_gen): the combination Δ_c depends on.
    pub fn binding(&self, zeta: f64) -> Estimate {
        self.exact(|e| e.potential - e.kinetic + zeta * e.lambda_potential)
    }

    /// The extrapolated energies (𝒰∞, 𝒦∞, 𝒰^Λ∞).
    pub fn extrapolated(&self) -> TurnaroundEnergies {
        TurnaroundEnergies {
            potential: self.potential().extrapolated(),
            kinetic: self.kinetic().extrapolated(),
            lambda_potential: self.lambda_potential().extrapolated(),
        }
    }
}

/// The companions of a run made with `config`: (⌊N/2⌋ shells, c) and (⌊N/2⌋ shells, 2c),
/// each safety factor doubled.
///
/// # Errors
/// [`ShellError::InvalidConfig`] for a run with fewer than 4 shells (the companion needs 2).
pub fn companion_configs(config: &ShellConfig) -> Result<[ShellConfig; 2], ShellError> {
    if config.count < 4 {
        return Err(ShellError::InvalidConfig {
            name: "count",
            value: config.count as f64,
            allowed: ">= 4 for a convergence estimate (the companion has half the shells)",
        });
    }
    let fewer = ShellConfig {
        count: config.count / 2,
        ..config.clone()
    };
    let larger = coarser_step(&fewer);
    Ok([fewer, larger])
}

fn coarser_step(config: &ShellConfig) -> ShellConfig {
    ShellConfig {
        safety_dyn: 2.0 * config.safety_dyn,
        safety_v: 2.0 * config.safety_v,
        safety_a: 2.0 * config.safety_a,
        ..config.clone()
    }
}

/// A run with its companions and their estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimatedRun {
    /// The run itself.
    pub run: ShellRun,
    /// The configuration of the run.
    pub config: ShellConfig,
    /// The companion with half the shells.
    pub fewer_shells: ShellRun,
    /// The companion with half the shells and twice the safety factors.
    pub larger_step: ShellRun,
    /// The estimate from the three.
    pub estimate: ConvergenceEstimate,
}

/// Runs `configs` with [`simulate`] on the rayon pool, results in order.
fn simulate_all<const K: usize>(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    configs: [&ShellConfig; K],
) -> Result<[ShellRun; K], ShellError> {
    let runs: Vec<ShellRun> = configs
        .par_iter()
        .map(|c| simulate(cosmo, profile, seed, c))
        .collect::<Result<_, _>>()?;
    Ok(runs
        .try_into()
        .unwrap_or_else(|_| unreachable!("one run per configuration")))
}

fn assemble(
    config: &ShellConfig,
    run: ShellRun,
    fewer_shells: (ShellRun, &ShellConfig),
    larger_step: (ShellRun, &ShellConfig),
    orders: Orders,
) -> Result<EstimatedRun, ShellError> {
    let estimate = ConvergenceEstimate::combine(
        Sample::of(&run, config),
        Sample::of(&fewer_shells.0, fewer_shells.1),
        Sample::of(&larger_step.0, larger_step.1),
        orders,
    )?;
    Ok(EstimatedRun {
        run,
        config: config.clone(),
        fewer_shells: fewer_shells.0,
        larger_step: larger_step.0,
        estimate,
    })
}

/// [`simulate`] with its two companions ([`companion_configs`], run in parallel on the
/// rayon pool) and their [`ConvergenceEstimate`]. Deterministic: each run is sequential, so
/// the results are bit-identical whatever the number of threads.
///
/// # Errors
/// As [`simulate`] for any of the three runs; [`companion_configs`].
pub fn simulate_with_estimate(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
    orders: Orders,
) -> Result<EstimatedRun, ShellError> {
    let [shells, step] = companion_configs(config)?;
    let [run, a, b] = simulate_all(cosmo, profile, seed, [config, &shells, &step])?;
    assemble(config, run, (a, &shells), (b, &step), orders)
}

/// Settings of [`refine`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// Relative error of the target quantity to reach (issue 13: 10⁻³ in Δ_c).
    pub tolerance: f64,
    /// The largest shell count a refinement may use.
    pub max_shells: usize,
    /// The smallest safety factor a refinement may use.
    pub min_safety: f64,
    /// The orders of the estimate.
    pub orders: Orders,
}

impl Default for RefineOptions {
    /// Tolerance 10⁻³, at most 10⁵ shells, safety factors down to 10⁻⁵.
    fn default() -> Self {
        RefineOptions {
            tolerance: 1e-3,
            max_shells: 100_000,
            min_safety: 1e-5,
            orders: Orders::default(),
        }
    }
}

/// Why [`refine`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefineStop {
    /// The target's estimated relative error is within the tolerance.
    Converged,
    /// The shells dominate the error and doubling them would pass `max_shells`.
    ShellCap,
    /// The step dominates the error and halving it would pass `min_safety`.
    SafetyCap,
    /// The next round's runs would pass the caller's budget (`refine_with`'s `affordable`).
    CostCap,
}

/// The outcome of [`refine`].
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// The last run, its companions and their estimate.
    pub estimated: EstimatedRun,
    /// The estimate of the target quantity for that run.
    pub target: Estimate,
    /// Why the refinement stopped.
    pub stop: RefineStop,
    /// The resolutions doubled on the way, in order.
    pub refinements: Vec<Resolution>,
}

/// The outcome of [`refine_with`]: the last run `R`, its companions, their estimate and why
/// the refinement stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement<R> {
    /// The configuration of the last run.
    pub config: ShellConfig,
    /// The last run.
    pub run: R,
    /// Its companion with half the shells.
    pub fewer_shells: R,
    /// Its companion with half the shells and twice the safety factors.
    pub larger_step: R,
    /// The estimate from the three.
    pub estimate: ConvergenceEstimate,
    /// The estimate of the target quantity for the last run.
    pub target: Estimate,
    /// Why the refinement stopped.
    pub stop: RefineStop,
    /// The resolutions doubled on the way, in order.
    pub refinements: Vec<Resolution>,
}

/// Checks the settings of a refinement starting at `config`.
fn check_refine(config: &ShellConfig, options: &RefineOptions) -> Result<(), ShellError> {
    for (name, value) in [
        ("tolerance", options.tolerance),
        ("min_safety", options.min_safety),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ShellError::InvalidConfig {
                name,
                value,
                allowed: "finite and > 0",
            });
        }
    }
    if options.max_shells < config.count {
        return Err(ShellError::InvalidConfig {
            name: "max_shells",
            value: options.max_shells as f64,
            allowed: ">= the starting shell count",
        });
    }
    Ok(())
}

/// Why a refinement stops at `target` for a run made with `config`, if it does.
fn stop_reason(
    target: &Estimate,
    config: &ShellConfig,
    options: &RefineOptions,
) -> Option<RefineStop> {
    if target.relative_error() <= options.tolerance {
        return Some(RefineStop::Converged);
    }
    match target.dominant() {
        Resolution::Shells if 2 * config.count > options.max_shells => Some(RefineStop::ShellCap),
        Resolution::Step if 0.5 * config.safety_dyn < options.min_safety => {
            Some(RefineStop::SafetyCap)
        }
        _ => None,
    }
}

/// `config` with the resolution `which` doubled: N → 2N, or every safety factor halved.
fn finer(config: &ShellConfig, which: Resolution) -> ShellConfig {
    match which {
        Resolution::Shells => ShellConfig {
            count: 2 * config.count,
            ..config.clone()
        },
        Resolution::Step => ShellConfig {
            safety_dyn: 0.5 * config.safety_dyn,
            safety_v: 0.5 * config.safety_v,
            safety_a: 0.5 * config.safety_a,
            ..config.clone()
        },
    }
}

/// [`refine`] over any way of making runs: `run` makes the runs of a list of configurations
/// (in parallel if it likes, results in order), `energies` reads a run's turn-around energies
/// and `target` the quantity to converge (e.g. Δ_c as a pipeline computes it from the run).
/// Before each round `affordable` is asked whether the round's new runs fit the caller's
/// budget; where they do not, the refinement stops there ([`RefineStop::CostCap`]), so no
/// tolerance, however small, refines without bound.
/// A caller that remembers runs (a memo keyed by the configuration) shares them with other
/// work; [`refine`] is this with [`simulate`] on the rayon pool.
///
/// # Errors
/// As [`refine`]; whatever `run` and `target` return.
pub fn refine_with<R, E: From<ShellError>>(
    config: &ShellConfig,
    options: &RefineOptions,
    run: impl Fn(&[&ShellConfig]) -> Result<Vec<R>, E>,
    energies: impl Fn(&R) -> TurnaroundEnergies,
    target: impl Fn(&R) -> Result<f64, E>,
    affordable: impl Fn(&[&ShellConfig]) -> bool,
) -> Result<Refinement<R>, E> {
    check_refine(config, options)?;
    let sample = |r: &R, c: &ShellConfig| Sample {
        energies: energies(r),
        count: c.count,
        safety: c.safety_dyn,
    };
    let three = |runs: Vec<R>| -> [R; 3] {
        runs.try_into()
            .unwrap_or_else(|_| unreachable!("one run per configuration"))
    };
    let mut config = config.clone();
    let [shells, step] = companion_configs(&config)?;
    let [mut run_, mut fewer, mut larger] = three(run(&[&config, &shells, &step])?);
    let mut companions = (shells, step);
    let mut refinements = Vec::new();
    loop {
        let estimate = ConvergenceEstimate::combine(
            sample(&run_, &config),
            sample(&fewer, &companions.0),
            sample(&larger, &companions.1),
            options.orders,
        )?;
        let value = estimate.estimate(target(&run_)?, target(&fewer)?, target(&larger)?);
        let which = value.dominant();
        let next = finer(&config, which);
        let [shells, step] = companion_configs(&next)?;
        let new = match which {
            Resolution::Shells => &step,
            Resolution::Step => &shells,
        };
        let stop = stop_reason(&value, &config, options)
            .or_else(|| (!affordable(&[&next, new])).then_some(RefineStop::CostCap));
        if let Some(stop) = stop {
            return Ok(Refinement {
                config,
                run: run_,
                fewer_shells: fewer,
                larger_step: larger,
                estimate,
                target: value,
                stop,
                refinements,
            });
        }
        // One old run is a companion of the refined one: the run (N, c) is the fewer-shells
        // companion of (2N, c), and the fewer-shells companion (N/2, c) the larger-step one
        // of (N, c/2). Two new runs a round.
        refinements.push(which);
        let [a, b]: [R; 2] = run(&[&next, new])?
            .try_into()
            .unwrap_or_else(|_| unreachable!("one run per configuration"));
        let old = std::mem::replace(&mut run_, a);
        match which {
            Resolution::Shells => (fewer, larger) = (old, b),
            Resolution::Step => larger = std::mem::replace(&mut fewer, b),
        }
        config = next;
        companions = (shells, step);
    }
}

/// Refines a run until the target quantity (e.g. Δ_c from the energies) has an estimated
/// relative error within `options.tolerance`: at each round the resolution that dominates
/// the target's error is doubled (N → 2N or c → c/2), until the tolerance is met or the
/// dominant resolution's cap is reached. A refined run reuses one previous run as one of its
/// companions ((N, c) is the fewer-shells companion of (2N, c), (N/2, c) the larger-step one
/// of (N, c/2)), so a round costs two new runs.
///
/// # Errors
/// [`ShellError::InvalidConfig`] for a tolerance, `min_safety` that is not finite and
/// positive or a `max_shells` below the starting count; as [`simulate_with_estimate`]; and
/// whatever `target` returns.
pub fn refine<E: From<ShellError>>(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
    options: &RefineOptions,
    target: impl Fn(&TurnaroundEnergies) -> Result<f64, E>,
) -> Result<Refined, E> {
    let r = refine_with(
        config,
        options,
        |configs| {
            configs
                .par_iter()
                .map(|c| simulate(cosmo, profile, seed, c))
                .collect::<Result<Vec<_>, _>>()
                .map_err(E::from)
        },
        |run: &ShellRun| run.energies,
        |run| target(&run.energies),
        |_| true,
    )?;
    Ok(Refined {
        estimated: EstimatedRun {
            run: r.run,
            config: r.config,
            fewer_shells: r.fewer_shells,
            larger_step: r.larger_step,
            estimate: r.estimate,
        },
        target: r.target,
        stop: r.stop,
        refinements: r.refinements,
    })
}
