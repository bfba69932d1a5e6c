//! Tests of the convergence estimates (issue 13): the Richardson combination against a known
//! error model, the orders it assumes measured on runs, the two starts agreeing within the
//! estimate, `refine` stopping at its tolerance or its cap, and determinism with companions.

use cosmo::Cosmology;
use profiles::{InitialProfile, PowerLaw};
use shellsim::{
    ConvergenceEstimate, Orders, RefineOptions, RefineStop, Resolution, Sample, ShellConfig,
    ShellError, StartRule, TurnaroundEnergies, companion_configs, refine, simulate,
    simulate_with_estimate,
};

/// Exact arithmetic on the synthetic model up to rounding of O(1) numbers.
const ROUNDING: f64 = 1e-12;
/// Observed orders within ±0.3 of the assumed ones: the next terms (N^{−5/3} of the m^{2/3}
/// end point in the mass sums, c³ of the step rounding) shift a log₂ ratio by ≲ 0.1 here.
const ORDER_TOL: f64 = 0.3;

fn lcdm() -> (Cosmology, f64) {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed at z_c = 0");
    (cosmo, seed)
}

fn energies(potential: f64, kinetic: f64, lambda_potential: f64) -> TurnaroundEnergies {
    TurnaroundEnergies {
        potential,
        kinetic,
        lambda_potential,
    }
}

#[test]
fn combine_recovers_a_known_error_model() {
    // Q(N, c) = Q∞ + a/N + b c² for each energy (the model of the module doc): the
    // combination must return Q∞ and the two terms exactly, also for an odd N (N' = ⌊N/2⌋),
    // the step term measured at N' (the companions of `companion_configs`).
    let truth = [2.5, 1.1, 0.43];
    let a = [3.0, -2.0, 1.0];
    let b = [40.0, 15.0, -7.0];
    let at = |n: usize, c: f64| {
        let q = |k: usize| truth[k] + a[k] / n as f64 + b[k] * c * c;
        energies(q(0), q(1), q(2))
    };
    let (n, c) = (1001usize, 0.01);
    let sample = |n: usize, c: f64| Sample {
        energies: at(n, c),
        count: n,
        safety: c,
    };
    let est = ConvergenceEstimate::combine(
        sample(n, c),
        sample(n / 2, c),
        sample(n / 2, 2.0 * c),
        Orders::default(),
    )
    .expect("estimate");
    let parts = [est.potential(), est.kinetic(), est.lambda_potential()];
    for (k, q) in parts.iter().enumerate() {
        assert!((q.extrapolated() - truth[k]).abs() < ROUNDING, "{k}: {q:?}");
        assert!(
            (q.shells_error - a[k] / n as f64).abs() < ROUNDING,
            "{k}: {q:?}"
        );
        assert!((q.step_error - b[k] * c * c).abs() < ROUNDING, "{k}: {q:?}");
    }
    assert_eq!(est.potential().dominant(), Resolution::Step);
    // A function of the energies by `quantity`: linear, so its estimate is the same linear
    // combination of the components' (the independent path).
    let binding = est
        .quantity(|e| Ok::<f64, ShellError>(e.potential - e.kinetic))
        .expect("binding");
    let (u, k) = (est.potential(), est.kinetic());
    assert!((binding.shells_error - (u.shells_error - k.shells_error)).abs() < ROUNDING);
    assert!((binding.step_error - (u.step_error - k.step_error)).abs() < ROUNDING);
    let back = est.extrapolated();
    assert!((back.lambda_potential - truth[2]).abs() < ROUNDING);
}

#[test]
fn mismatched_companions_are_named_errors() {
    let s = |count: usize, safety: f64| Sample {
        energies: energies(2.0, 1.0, 0.5),
        count,
        safety,
    };
    let name_of = |r: Result<ConvergenceEstimate, ShellError>| match r {
        Err(ShellError::InvalidConfig { name, .. }) => name,
        other => panic!("expected InvalidConfig, got {other:?}"),
    };
    let o = Orders::default();
    let combine = ConvergenceEstimate::combine;
    assert_eq!(
        name_of(combine(s(100, 0.01), s(100, 0.01), s(50, 0.02), o)),
        "fewer_shells.count"
    );
    assert_eq!(
        name_of(combine(s(100, 0.01), s(50, 0.02), s(50, 0.02), o)),
        "fewer_shells.safety"
    );
    // the step companion has the fewer-shells companion's count, not the run's
    assert_eq!(
        name_of(combine(s(100, 0.01), s(50, 0.01), s(100, 0.02), o)),
        "larger_step.count"
    );
    assert_eq!(
        name_of(combine(s(100, 0.01), s(50, 0.01), s(50, 0.01), o)),
        "larger_step.safety"
    );
    let mut nan = s(50, 0.01);
    nan.energies.kinetic = f64::NAN;
    assert_eq!(
        name_of(combine(s(100, 0.01), nan, s(50, 0.02), o)),
        "fewer_shells.energies"
    );
    let config = ShellConfig::with_resolution(3, 1e-2);
    assert!(matches!(
        companion_configs(&config),
        Err(ShellError::InvalidConfig { name: "count", .. })
    ));
    // and `companion_configs` makes what `combine` accepts, for an odd N too
    let [shells, step] = companion_configs(&ShellConfig::with_resolution(101, 1e-2)).unwrap();
    assert_eq!((shells.count, shells.safety_dyn), (50, 1e-2));
    assert_eq!(
        (step.count, step.safety_dyn, step.safety_a),
        (50, 2e-2, 2e-2)
    );
}

/// Central ratio 1.479 (β = 1, below the no-crossing limit 1.4795 at z_c = 0) from
/// a = 10⁻³: no shell crosses, so only the binning and the step make errors.
fn no_crossing(n: usize, c: f64) -> TurnaroundEnergies {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 1.479).expect("profile");
    let config = ShellConfig {
        start: StartRule::ScaleFactor(1e-3),
        ..ShellConfig::with_resolution(n, c)
    };
    let run = simulate(&cosmo, &profile, seed, &config).expect("run");
    assert_eq!(run.crossings, 0);
    run.energies
}

/// log₂ of the ratio of successive differences of three runs refined by 2 each time.
fn observed_order(coarse: f64, middle: f64, fine: f64) -> f64 {
    ((coarse - middle) / (middle - fine)).log2()
}

#[test]
fn orders_are_first_in_the_shells_and_second_in_the_step() {
    // The orders the estimate assumes (Orders::default), measured on the no-crossing run:
    // three shell counts at one safety factor, three safety factors at one shell count.
    let orders = Orders::default();
    let by_n = [1000, 2000, 4000].map(|n| no_crossing(n, 1e-3));
    let by_c = [4e-3, 2e-3, 1e-3].map(|c| no_crossing(1000, c));
    let parts: [fn(&TurnaroundEnergies) -> f64; 2] = [|e| e.potential, |e| e.lambda_potential];
    for part in parts {
        let p = observed_order(part(&by_n[0]), part(&by_n[1]), part(&by_n[2]));
        assert!((p - orders.shells).abs() < ORDER_TOL, "shell order {p}");
        let q = observed_order(part(&by_c[0]), part(&by_c[1]), part(&by_c[2]));
        assert!((q - orders.step).abs() < ORDER_TOL, "step order {q}");
    }
}

/// The estimated run of `profile` at (N, c) from `start` in ΛCDM or the given cosmology.
fn estimated(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    start: StartRule,
) -> shellsim::EstimatedRun {
    let config = ShellConfig {
        start,
        ..ShellConfig::with_resolution(1000, 1e-3)
    };
    simulate_with_estimate(cosmo, profile, seed, &config, Orders::default()).expect("estimate")
}

/// The paper's t₀ and an early start (a = 10⁻³) of one profile agree on every energy and on
/// Δ_c (NFW, c = 4) within the sum of their estimated errors.
fn starts_agree(cosmo: &Cosmology, profile: &dyn InitialProfile, seed: f64) {
    let paper = estimated(cosmo, profile, seed, StartRule::Paper);
    let early = estimated(cosmo, profile, seed, StartRule::ScaleFactor(1e-3));
    assert!(paper.run.crossings > 0 && early.run.crossings > 0);
    let nfw = virial::VirialEnergies::of(&profiles::Nfw::new(4.0).expect("NFW"));
    let delta_c = |e: &TurnaroundEnergies| {
        let ratio = virial::radius_ratio(cosmo, seed, e, &nfw)?;
        virial::delta_c(cosmo, 0.0, seed, ratio)
    };
    let pick = |r: &shellsim::EstimatedRun| {
        let e = r.estimate;
        [
            e.potential(),
            e.kinetic(),
            e.lambda_potential(),
            e.quantity(delta_c).expect("Δ_c"),
        ]
    };
    for (k, (p, e)) in pick(&paper).iter().zip(pick(&early)).enumerate() {
        let gap = (p.value - e.value).abs();
        assert!(
            gap <= p.error() + e.error(),
            "quantity {k}: paper {p:?} vs early {e:?}"
        );
    }
}

#[test]
fn paper_and_early_starts_agree_on_the_power_law() {
    // Central ratio 3 (β = 1), ΛCDM (0.27, 0.73), z_c = 0: the paper's crossing run.
    let (cosmo, seed) = lcdm();
    starts_agree(&cosmo, &PowerLaw::new(1.0, 3.0).expect("profile"), seed);
}

#[test]
fn paper_and_early_starts_agree_on_a_peak() {
    // BBKS peak, M = 10⁹, M_f = 10⁵ M_⊙/h, z_c = 0, Eisenstein–Hu, WMAP7 (issue 5's peak).
    let cosmo = Cosmology::wmap7();
    let spectrum = peaks::EisensteinHu::new(&cosmo, peaks::EhForm::Wiggles).expect("spectrum");
    let solver = peaks::PeakSolver::new(
        cosmo,
        std::sync::Arc::new(spectrum),
        peaks::SolveOptions::paper(),
    );
    let peak = solver
        .solve(&peaks::PeakRequest::with_ratio(0.0, 1e9, 1e-4))
        .expect("peak");
    starts_agree(&cosmo, &peak.profile, peak.seed);
}

#[test]
fn estimates_are_bit_identical_whatever_the_thread_count() {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let config = ShellConfig {
        start: StartRule::Paper,
        ..ShellConfig::with_resolution(300, 1e-3)
    };
    let run_with = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| {
                simulate_with_estimate(&cosmo, &profile, seed, &config, Orders::default())
                    .expect("estimate")
            })
    };
    let one = run_with(1);
    assert_eq!(one, run_with(2));
    assert_eq!(one, run_with(3));
}

#[test]
fn refine_stops_at_its_tolerance_or_its_cap() {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 1.479).expect("profile");
    let config = ShellConfig {
        start: StartRule::ScaleFactor(1e-3),
        ..ShellConfig::with_resolution(500, 4e-3)
    };
    let potential = |e: &TurnaroundEnergies| Ok::<f64, ShellError>(e.potential);
    // At (500, 4·10⁻³) the step error of 𝒰 (3.0·10⁻², relative) dominates its binning error
    // (1.4·10⁻³): a tolerance of 10⁻³ needs the step refined, then the shells.
    const TOLERANCE: f64 = 1e-3;
    let options = RefineOptions {
        tolerance: TOLERANCE,
        ..RefineOptions::default()
    };
    let done = refine(&cosmo, &profile, seed, &config, &options, potential).expect("refine");
    assert_eq!(done.stop, RefineStop::Converged);
    assert!(
        done.target.relative_error() <= TOLERANCE,
        "{:?}",
        done.target
    );
    assert_eq!(done.refinements.first(), Some(&Resolution::Step));
    assert!(done.refinements.contains(&Resolution::Shells), "{done:?}");
    // The refined run is the configuration the refinements say, and its estimate is that of
    // a fresh estimated run there (the reused companion changes nothing).
    let c = done.estimated.config.clone();
    let halvings = done
        .refinements
        .iter()
        .filter(|&&r| r == Resolution::Step)
        .count();
    assert_eq!(c.safety_dyn, 4e-3 / f64::from(1u32 << halvings));
    assert_eq!(c.count, 500 << (done.refinements.len() - halvings));
    let fresh =
        simulate_with_estimate(&cosmo, &profile, seed, &c, Orders::default()).expect("fresh");
    assert_eq!(fresh.estimate, done.estimated.estimate);
    // The caps: with no room for the step or the shells, the stop says which.
    let capped = |options: RefineOptions| {
        refine(&cosmo, &profile, seed, &config, &options, potential)
            .expect("refine")
            .stop
    };
    assert_eq!(
        capped(RefineOptions {
            min_safety: 2.4e-3,
            ..options
        }),
        RefineStop::SafetyCap
    );
    assert_eq!(
        capped(RefineOptions {
            max_shells: 500,
            min_safety: 4e-4,
            ..options
        }),
        RefineStop::ShellCap
    );
}
