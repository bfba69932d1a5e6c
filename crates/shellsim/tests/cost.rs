//! The cost estimate (`shellsim::expected_cost`) against measured runs: its fit must hold
//! on runs it was fitted to and rank runs by their cost.

use cosmo::Cosmology;
use profiles::PowerLaw;
use shellsim::{
    CostProfile, ShellConfig, StartKind, StartRule, StepScheme, expected_cost, simulate,
};

/// The fits of the `cost` module hold to 15 % (steps from t₀), 25 % (steps from an early
/// start) and 15 % (crossings) on their calibration runs; 1.35× leaves room for the N and
/// r̃_in dependence they leave out.
const FIT_FACTOR: f64 = 1.35;

fn within(estimate: f64, measured: f64) -> bool {
    let ratio = estimate / measured;
    (1.0 / FIT_FACTOR..FIT_FACTOR).contains(&ratio)
}

#[test]
fn expected_cost_matches_measured_runs() {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let limit = collapse::max_central_ratio(&cosmo, seed).expect("no-crossing limit");
    for (ratio, start, kind) in [
        // Measured: 34 480, 3 601 and 275 004 steps (0.07 s, 0.009 s and 0.57 s on the
        // development machine).
        (3.0, StartRule::Paper, StartKind::Bounce),
        (1.3, StartRule::ScaleFactor(1e-3), StartKind::Early),
        (10.0, StartRule::Paper, StartKind::Bounce),
    ] {
        let config = ShellConfig {
            start,
            ..ShellConfig::with_resolution(1000, 1e-3)
        };
        let profile = PowerLaw::new(1.0, ratio).expect("profile");
        let run = simulate(&cosmo, &profile, seed, &config).expect("run");
        let cost = expected_cost(&config, &CostProfile::of(&profile, limit), kind);
        assert!(
            within(cost.steps, run.steps as f64),
            "ratio {ratio}: {cost:?} vs {} steps",
            run.steps
        );
        if run.crossings > 0 {
            assert!(
                within(cost.crossings, run.crossings as f64),
                "ratio {ratio}: {cost:?} vs {} crossings",
                run.crossings
            );
        } else {
            assert_eq!(cost.crossings, 0.0);
        }
        assert_eq!(cost.shell_steps, cost.steps * 1000.0);
    }
    // (Their seconds rank like the runs: `deltac::convergence`'s calibration test.)
}

/// The block-step fit holds to 0.81–1.15× (events) and 0.78–1.33× (crossings) on the power
/// laws it was fitted to (the `cost` module); two of them, ranked like their cost.
#[test]
fn block_step_fit_matches_measured_power_law_runs() {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let limit = collapse::max_central_ratio(&cosmo, seed).expect("no-crossing limit");
    let config = ShellConfig {
        start: StartRule::Paper,
        steps: StepScheme::Block,
        ..ShellConfig::with_resolution(1000, 1e-3)
    };
    let mut previous = 0.0;
    // Measured: 5.2·10⁴ and 4.2·10⁵ events, 0.04 s and 0.4 s on the development machine.
    for ratio in [3.0, 10.0] {
        let profile = PowerLaw::new(1.0, ratio).expect("profile");
        let run = simulate(&cosmo, &profile, seed, &config).expect("run");
        let cost = expected_cost(
            &config,
            &CostProfile::of(&profile, limit),
            StartKind::Bounce,
        );
        let events = cost.steps / run.steps as f64;
        assert!(
            (0.81..1.15).contains(&events),
            "ratio {ratio}: {cost:?} vs {run:?}"
        );
        let crossings = cost.crossings / run.crossings as f64;
        assert!((0.78..1.33).contains(&crossings), "ratio {ratio}: {cost:?}");
        assert!(cost.steps > previous, "ratio {ratio}: {cost:?}");
        previous = cost.steps;
    }
}
