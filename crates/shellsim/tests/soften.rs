//! Thick-shell softening (App. C, "soften"): the thin-shell limit, energy conservation on the
//! crossing case, and the typed errors.

use cosmo::Cosmology;
use profiles::PowerLaw;
use shellsim::{
    ShellConfig, ShellError, ShellIntegrator, ShellRun, StartRule, StepScheme, simulate,
};

fn crossing_run(n: usize, c: f64, softening: f64, crossing_steps: f64) -> ShellRun {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let config = ShellConfig {
        start: StartRule::Paper,
        softening,
        crossing_steps,
        ..ShellConfig::with_resolution(n, c)
    };
    simulate(&cosmo, &profile, seed, &config).expect("crossing run")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn vanishing_width_reproduces_the_thin_shell_steps() {
    // w = 10⁻¹⁴ ≪ every shell spacing, and n_cross = 10⁻³⁰ so that the crossing step never
    // binds: from the same state, the softened path (separate passes, force after the sort)
    // must take the thin-shell step up to rounding. Checked one step at a time from each of
    // the first 3000 states of a thin run from t₀ (36 crossings, 7 bounces), because the two
    // paths choose later steps from differently reduced maxima (the thin path keeps the
    // larger of a re-ranked shell's values before and after its re-sort), and rounding
    // differences grow exponentially through the crossings (the shell system is chaotic).
    const THIN_LIMIT: f64 = 1e-12;
    const STEPS: u64 = 3000;
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let config = |softening, crossing_steps| ShellConfig {
        start: StartRule::Paper,
        softening,
        crossing_steps,
        ..ShellConfig::with_resolution(300, 1e-3)
    };
    let (thin_config, soft_config) = (config(0.0, 16.0), config(1e-14, 1e-30));
    let mut thin = ShellIntegrator::new(&cosmo, &profile, seed, &thin_config).expect("start");
    let mut worst = 0.0f64;
    for _ in 0..STEPS {
        let state = shellsim::StartState {
            time: thin.time(),
            ..thin.start()
        };
        let from = |config: &ShellConfig| {
            let radius = thin.radius().to_vec();
            ShellIntegrator::from_state(&cosmo, state, radius, thin.velocity(), config)
                .expect("same state")
        };
        let (mut fresh, mut soft) = (from(&thin_config), from(&soft_config));
        fresh.step();
        soft.step();
        assert_eq!(soft.crossings(), fresh.crossings());
        assert_eq!(soft.reflections(), fresh.reflections());
        assert!(rel(soft.time(), fresh.time()) < THIN_LIMIT);
        for (a, b) in soft.radius().iter().zip(fresh.radius()) {
            worst = worst.max(rel(*a, *b));
        }
        let (a, b) = (soft.energies().total(), fresh.energies().total());
        assert!(rel(a, b) < THIN_LIMIT, "{a} vs {b}");
        thin.step();
    }
    assert!(
        thin.crossings() > 0 && thin.reflections() > 0,
        "{} {}",
        thin.crossings(),
        thin.reflections()
    );
    assert!(worst < THIN_LIMIT, "{worst:e}");
}

#[test]
fn softened_crossing_run_conserves_energy_near_the_thin_run() {
    // Central ratio 3 from t₀ (N = 10³, c = 10⁻³), w = 10⁻³ and 10⁻⁴ (1/10 and 1/100 of
    // r̃_in). Seen: |ΔE/E| = 3.5e-5 thin (33,997 steps), 1.6e-5 at w = 10⁻³ (40,026 steps),
    // 3.0e-6 at w = 10⁻⁴ (385,688 steps: the crossing step binds); most of the gain is the
    // finer step (a thin run at equal steps gains ~c²). Bound: the default tolerance 10⁻³.
    // 𝒰_ta: the thin run at c = 10⁻³ is itself 3e-3 from the finer runs, so 10⁻² bounds
    // the softening's own change plus the thin run's step error.
    const ENERGY_U_TOL: f64 = 1e-2;
    let thin = crossing_run(1000, 1e-3, 0.0, 16.0);
    for w in [1e-3, 1e-4] {
        let soft = crossing_run(1000, 1e-3, w, 16.0);
        assert!(
            soft.energy_within_tolerance(),
            "w = {w}: dE = {:e}",
            soft.energy_error
        );
        assert!(soft.crossings > 0 && soft.steps > thin.steps);
        let off = rel(soft.energies.potential, thin.energies.potential);
        assert!(off < ENERGY_U_TOL, "w = {w}: U off by {off:e}");
    }
}

#[test]
fn bad_softening_is_a_typed_error() {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let bad = [
        ShellConfig {
            softening: -1e-3,
            ..ShellConfig::with_resolution(100, 1e-2)
        },
        ShellConfig {
            softening: 0.02,
            ..ShellConfig::with_resolution(100, 1e-2)
        },
        ShellConfig {
            softening: 1e-3,
            steps: StepScheme::Block,
            ..ShellConfig::with_resolution(100, 1e-2)
        },
        ShellConfig {
            softening: 1e-3,
            crossing_steps: f64::NAN,
            ..ShellConfig::with_resolution(100, 1e-2)
        },
    ];
    for config in bad {
        let err = simulate(&cosmo, &profile, seed, &config).expect_err("rejected");
        assert!(
            matches!(err, ShellError::InvalidConfig { name, .. } if name == "softening" || name == "crossing_steps"),
            "{err}"
        );
    }
}
