//! Tests of `shellsim::simulate` against independent paths: the E-dS parametric solution
//! (eq:eq_of_motion_param1, eq:eq_of_motion_param2) for every shell where none cross, the
//! uniform-sphere limit (1, 0, 1), energy conservation, determinism and the typed errors.

use cosmo::{Cosmology, ShellOrbit};
use profiles::{InitialProfile, PowerLaw, TopHat};
use shellsim::{
    ShellConfig, ShellError, ShellIntegrator, ShellRun, StartKind, StartRule, StepScheme,
    SweepPoint, simulate, simulate_many,
};

/// Leapfrog radius error at the outer turn-around with c = [`ORBIT_SAFETY`] from a = 0.1
/// (3.3·10³ steps, set by the dynamical time): second order, 5.4·10⁻⁶ seen in E-dS (2.1·10⁻⁵
/// at c = 10⁻³); 10⁻⁵ leaves a factor 1.9.
const ORBIT_TOL: f64 = 1e-5;
/// The safety factor of the no-crossing orbit checks.
const ORBIT_SAFETY: f64 = 5e-4;
/// Energies from the shells vs the same sums over the exact orbits: sums of smooth functions
/// of radii that agree to ORBIT_TOL.
const ENERGY_SUM_TOL: f64 = 1e-5;
/// 𝒦_ta is small (≈ 0.02) and made of velocities that vanish at the outer shell, so its
/// relative error is ~10× that of the radii.
const KINETIC_SUM_TOL: f64 = 1e-4;
/// Start of the cheap no-crossing runs: the errors above scale with the steps taken.
const EARLY: StartRule = StartRule::ScaleFactor(0.1);
/// A discrete sum over N right-end mass bins differs from its integral by ~(5/6)/N (the
/// right-endpoint rule on (5/3)∫ 𝓜^{2/3} d𝓜); 1/N bounds it.
fn riemann_tol(n: usize) -> f64 {
    1.0 / n as f64
}

fn eds_seed() -> f64 {
    cosmo::seed_exact(&Cosmology::eds(), 0.0).expect("E-dS seed at z_c = 0")
}

fn lcdm() -> Cosmology {
    Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)")
}

/// E-dS parametric solution (eq:eq_of_motion_param1, eq:eq_of_motion_param2) at H₀t:
/// solves Θ − sin Θ = 2t(5d/3)^{3/2} on Θ ∈ [0, 2π] by bisection; returns (𝔵, d𝔵/dt̃).
fn eds_orbit(d: f64, t: f64) -> (f64, f64) {
    let k = 5.0 * d / 3.0;
    let target = 2.0 * t * k.powf(1.5);
    let (mut lo, mut hi) = (0.0f64, 2.0 * std::f64::consts::PI);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid - mid.sin() < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let theta = 0.5 * (lo + hi);
    // 𝔵 = (1 − cos Θ)/(2k), t = (Θ − sin Θ)/(2k^{3/2}) → d𝔵/dt = sin Θ · k^{1/2}/(1 − cos Θ).
    let x = (1.0 - theta.cos()) / (2.0 * k);
    let v = theta.sin() * k.sqrt() / (1.0 - theta.cos());
    (x, v)
}

/// The continuum-definition sums (eq:zeta, eq:k_non_dim with eq:v_def, eq:U_lam_non_dim) over
/// the N exact orbits at the outer turn-around: 𝒰 = (5/3)Δm̃Σ m̃_j/y_j, 𝒦 = (5/3)Δm̃Σ 𝓋_j²,
/// 𝒰^Λ = (5/3)Δm̃Σ y_j², with y = 𝔵x/𝔛_ta and 𝓋² = (d𝔵/dt̃)² x² 𝔛_ta/Ω_m.
fn exact_orbit_sums(
    n: usize,
    x_ta: f64,
    omega_m: f64,
    orbit: impl Fn(f64) -> (f64, f64),
) -> [f64; 3] {
    let mut sums = [0.0; 3];
    for j in 0..n {
        let m = (j + 1) as f64 / n as f64;
        let x = m.cbrt();
        let (xr, v) = orbit(x);
        let y = xr * x / x_ta;
        sums[0] += m / y;
        sums[1] += v * v * x * x * x_ta / omega_m;
        sums[2] += y * y;
    }
    sums.map(|s| 5.0 / 3.0 * s / n as f64)
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn eds_power_law_follows_the_parametric_orbits() {
    // β = 1, central ratio 1.5 < 2^{2/3}: no shell crosses before turn-around in E-dS
    // (sec:mapping_eds), so every shell must follow its own eq:eq_of_motion_param1/2.
    let cosmo = Cosmology::eds();
    let seed = eds_seed();
    let profile = PowerLaw::new(1.0, 1.5).expect("profile");
    let n = 400;
    let run_at = |c: f64| {
        let config = ShellConfig {
            start: EARLY,
            ..ShellConfig::with_resolution(n, c)
        };
        simulate(&cosmo, &profile, seed, &config).expect("run")
    };
    let run = run_at(ORBIT_SAFETY);
    assert_eq!(run.start.kind, StartKind::Early);
    assert_eq!(run.crossings, 0);
    assert_eq!(run.reflections, 0);
    let t_ta = run.start.turnaround_time;
    let worst_error = |run: &ShellRun| {
        let x0 = run.start.outer_radius;
        let mut worst: f64 = 0.0;
        for (rank, (&r, &shell)) in run.shells.radius.iter().zip(&run.shells.shell).enumerate() {
            assert_eq!(rank, shell, "no crossing: rank order is the initial order");
            let x = ((shell + 1) as f64 / n as f64).cbrt();
            let (xr, _) = eds_orbit(profile.shape(x) * seed, t_ta);
            worst = worst.max(rel(r, xr * x / x0));
        }
        worst
    };
    let worst = worst_error(&run);
    assert!(worst < ORBIT_TOL, "worst shell radius error {worst:e}");
    // Second order: doubling c quadruples the error (3.5 … 4.5 allows the step-size rounding).
    let ratio = worst_error(&run_at(2.0 * ORBIT_SAFETY)) / worst;
    assert!(
        (3.5..4.5).contains(&ratio),
        "error ratio {ratio} for c → 2c"
    );
    let x_ta = run.start.turnaround_radius;
    assert!(rel(x_ta, 3.0 / (5.0 * seed)) < 1e-14, "eq:xta_eds");
    let exact = exact_orbit_sums(n, x_ta, 1.0, |x| eds_orbit(profile.shape(x) * seed, t_ta));
    let e = run.energies;
    assert!(
        rel(e.potential, exact[0]) < ENERGY_SUM_TOL,
        "U {e:?} vs {exact:?}"
    );
    assert!(
        rel(e.kinetic, exact[1]) < KINETIC_SUM_TOL,
        "K {e:?} vs {exact:?}"
    );
    assert!(
        rel(e.lambda_potential, exact[2]) < ENERGY_SUM_TOL,
        "UΛ {e:?} vs {exact:?}"
    );
}

#[test]
fn lcdm_power_law_matches_exact_orbit_sums() {
    // The same check in ΛCDM, with cosmo::ShellOrbit as the exact orbit: tests the
    // eq:u_ta_sim prefactors (𝔛_0, 𝔛_ta, Ω_m) where Ω_Λ ≠ 0.
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 1.4).expect("profile");
    let n = 400;
    let config = ShellConfig {
        start: EARLY,
        ..ShellConfig::with_resolution(n, ORBIT_SAFETY)
    };
    let run = simulate(&cosmo, &profile, seed, &config).expect("run");
    let t_ta = run.start.turnaround_time;
    let exact = exact_orbit_sums(n, run.start.turnaround_radius, cosmo.omega_m(), |x| {
        let orbit = ShellOrbit::new(&cosmo, profile.shape(x) * seed).expect("orbit");
        let psi = orbit.angle_at_time(t_ta).expect("angle");
        let r = orbit.radius_at_angle(psi);
        (r, orbit.velocity_squared(r).sqrt())
    });
    let e = run.energies;
    assert!(
        rel(e.potential, exact[0]) < ENERGY_SUM_TOL,
        "U {e:?} vs {exact:?}"
    );
    assert!(
        rel(e.kinetic, exact[1]) < KINETIC_SUM_TOL,
        "K {e:?} vs {exact:?}"
    );
    assert!(
        rel(e.lambda_potential, exact[2]) < ENERGY_SUM_TOL,
        "UΛ {e:?} vs {exact:?}"
    );
}

#[test]
fn top_hat_gives_the_uniform_sphere() {
    // A top-hat stays uniform and is at rest at turn-around: (𝒰, 𝒦, 𝒰^Λ) → (1, 0, 1)
    // (TurnaroundEnergies::TOP_HAT), up to the O(1/N) right-end mass bins.
    for cosmo in [Cosmology::eds(), lcdm()] {
        let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
        let n = 1000;
        let config = ShellConfig {
            start: EARLY,
            ..ShellConfig::with_resolution(n, ORBIT_SAFETY)
        };
        let run = simulate(&cosmo, &TopHat, seed, &config).expect("run");
        let e = run.energies;
        // The discrete uniform sphere: y_j = x_j, so 𝒰 = 𝒰^Λ = (5/3)Δm̃ Σ m̃_j^{2/3}.
        let discrete: f64 = (1..=n)
            .map(|j| (j as f64 / n as f64).powf(2.0 / 3.0))
            .sum::<f64>()
            * 5.0
            / (3.0 * n as f64);
        assert!(
            rel(e.potential, discrete) < ENERGY_SUM_TOL,
            "{e:?} vs {discrete}"
        );
        assert!(rel(e.lambda_potential, discrete) < ENERGY_SUM_TOL, "{e:?}");
        assert!((e.potential - 1.0).abs() < riemann_tol(n), "{e:?}");
        assert!((e.lambda_potential - 1.0).abs() < riemann_tol(n), "{e:?}");
        // 𝒦 ∝ Σ ṽ²: the velocities vanish at t_ta up to the leapfrog error, so 𝒦 is of
        // order ORBIT_TOL² (seen 2–3·10⁻¹²; 𝒰^Λ 2.4–3.1·10⁻⁶ off, ~3·10³ steps).
        assert!(e.kinetic.abs() < ORBIT_TOL * ORBIT_TOL, "{e:?}");
    }
}

/// Central ratio 3, β = 1, ΛCDM, z_c = 0 from the paper's t₀: shells cross.
fn crossing_run(n: usize, c: f64, steps: StepScheme) -> ShellRun {
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let config = ShellConfig {
        start: StartRule::Paper,
        steps,
        record_shells: vec![0, n / 2, n - 1],
        ..ShellConfig::with_resolution(n, c)
    };
    simulate(&cosmo, &profile, seed, &config).expect("crossing run")
}

#[test]
fn the_inner_sphere_is_fixed_whatever_the_start() {
    // R_in = f·𝔛_c with 𝔛_c the outer radius when the centre collapses (ShellConfig::
    // inner_radius): in E-dS the centre of a β = 1, central-ratio-3 power law collapses at
    // Θ = 2π of eq:eq_of_motion_param2 with seed 3d, and the outer radius then follows from
    // eq:eq_of_motion_param1 (the bisection `eds_orbit`, an independent path). The paper's
    // t₀, an early start and another N must all put the sphere there (r̃_in 𝔛_0 = R_in).
    // Bisection to 2⁻²⁰⁰ and Brent to 4ε: 1e-12 is rounding.
    const SAME_SPHERE: f64 = 1e-12;
    let cosmo = Cosmology::eds();
    let seed = eds_seed();
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let k = 5.0 * 3.0 * seed / 3.0;
    let t_c = std::f64::consts::PI / k.powf(1.5);
    let sphere = 0.01 * eds_orbit(seed, t_c).0;
    for (n, start) in [
        (1000, StartRule::Paper),
        (4000, StartRule::Paper),
        (1000, StartRule::ScaleFactor(1e-3)),
    ] {
        let config = ShellConfig {
            start,
            ..ShellConfig::with_resolution(n, 1e-3)
        };
        let s = ShellIntegrator::new(&cosmo, &profile, seed, &config)
            .expect("start")
            .start();
        let r_in = s.inner_radius * s.outer_radius;
        assert!(
            rel(r_in, sphere) < SAME_SPHERE,
            "{start:?}: {r_in} vs {sphere}"
        );
    }
    // A top-hat never collapses before t_ta: the unit is then 𝔛_ta (eq:xta_eds).
    let config = ShellConfig {
        start: EARLY,
        ..ShellConfig::with_resolution(100, 1e-3)
    };
    let s = ShellIntegrator::new(&cosmo, &TopHat, seed, &config)
        .expect("start")
        .start();
    assert!(rel(s.inner_radius * s.outer_radius, 0.01 * 3.0 / (5.0 * seed)) < SAME_SPHERE);
}

#[test]
fn crossing_case_starts_at_the_bounce_and_conserves_energy() {
    let n = 1000;
    let run = crossing_run(n, 1e-3, StepScheme::Global);
    assert_eq!(run.start.kind, StartKind::Bounce);
    assert!(run.crossings > 0 && run.reflections > 0, "{run:?}");
    // The paper's default tolerance 10⁻³; seen: 6e-5 at N = 10³, c = 10⁻³.
    assert!(run.energy_within_tolerance(), "dE = {:e}", run.energy_error);
    // Centrally concentrated and moving at turn-around (shells have crossed and re-expanded).
    let e = run.energies;
    assert!(
        e.potential > 1.0 && e.kinetic > 0.0 && e.lambda_potential < 1.0,
        "{e:?}"
    );
    // The outer shell defines R₀ and starts with the whole mass inside it (eq:mo_code).
    let outer = &run.tracks[2];
    assert_eq!(outer.shell, n - 1);
    assert!((outer.points[0].radius - 1.0).abs() < 1e-12);
    assert_eq!(outer.points[0].enclosed_mass, 1.0);
    // eq:t0_in: the innermost shell starts on the inner sphere, moving out.
    let inner = &run.tracks[0].points[0];
    assert!(
        (inner.radius - run.start.inner_radius).abs() < 1e-9 && inner.velocity > 0.0,
        "{inner:?}"
    );
}

#[test]
fn no_crossing_energy_drift_is_second_order() {
    // |ΔE/E| ≤ 10⁻⁵ at c = 10⁻⁴ (issue 5) scales as c² for a second-order leapfrog: at
    // c = 10⁻³ the bound is 10⁻³ (9.1·10⁻⁴ seen, 4·10³ steps from a = 10⁻³), and halving c
    // quarters the drift.
    const DRIFT_AT_1E3: f64 = 1e-3;
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 1.479).expect("profile");
    let run_at = |c: f64| {
        let config = ShellConfig {
            start: StartRule::ScaleFactor(1e-3),
            ..ShellConfig::with_resolution(1000, c)
        };
        simulate(&cosmo, &profile, seed, &config).expect("run")
    };
    let run = run_at(1e-3);
    assert!(
        run.energy_error < DRIFT_AT_1E3,
        "dE = {:e}",
        run.energy_error
    );
    let ratio = run.energy_error / run_at(5e-4).energy_error;
    assert!(
        (3.5..4.5).contains(&ratio),
        "drift ratio {ratio} for c → c/2"
    );
    assert_eq!(run.crossings, 0);
    let last = run.energy_history.last().expect("samples");
    assert_eq!(
        last.time, run.start.turnaround_time,
        "the last step lands on t_ta"
    );
}

#[test]
fn runs_are_bit_identical_and_thread_count_independent() {
    let a = crossing_run(300, 1e-3, StepScheme::Global);
    let b = crossing_run(300, 1e-3, StepScheme::Global);
    assert_eq!(a, b);
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profiles = [
        PowerLaw::new(1.0, 2.0).expect("profile"),
        PowerLaw::new(1.0, 3.0).expect("profile"),
    ];
    let config = ShellConfig {
        start: StartRule::Paper,
        ..ShellConfig::with_resolution(200, 1e-3)
    };
    let points: Vec<SweepPoint<'_>> = profiles
        .iter()
        .map(|p| SweepPoint {
            cosmo: &cosmo,
            profile: p,
            seed,
            config: &config,
        })
        .collect();
    let run_with = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| simulate_many(&points))
    };
    assert_eq!(run_with(1), run_with(2));
}

/// 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ, the binding energy at turn-around that alone sets R_vir/R_ta and
/// Δ_c (eq:cubic_gen), with ζ of eq:zeta_gen.
fn binding(cosmo: &Cosmology, seed: f64, run: &ShellRun) -> f64 {
    let zeta = virial::zeta(cosmo, seed).expect("ζ");
    let e = run.energies;
    e.potential - e.kinetic + zeta * e.lambda_potential
}

#[test]
fn block_steps_match_global_steps() {
    // Two runs where block steps are really taken (most kicks skipped), each against the
    // global step: the paper's crossing run and issue 5's WMAP7 peak (M = 10⁹, M_f = 10⁵
    // M_⊙/h), N = 10³, c = 10⁻³. After crossings 𝒰_ta and 𝒦_ta each carry the chaotic phase
    // of the multistream core (the global run itself moves by 1.5 % in 𝒰_ta as c goes from
    // 4·10⁻³ to 2.5·10⁻⁴), but their difference, the binding energy that Δ_c depends on, is
    // the conserved energy up to the Λ term and moves by only 4e-5 there: block and global
    // must agree on it to 2·10⁻⁴ (seen 3e-5 and 1e-5) and on 𝒰^Λ to 10⁻³ (seen 1.5e-4).
    const BINDING_AGREE: f64 = 2e-4;
    const LAMBDA_AGREE: f64 = 1e-3;
    // 𝒰_ta and 𝒦_ta alone only within their chaotic spread: global runs at c from 0.98e-3
    // to 1.02e-3 (a 4 % change of the step error) span 3.3 % in 𝒦_ta on the crossing run
    // and 8.5 % on the peak (5.5 % between c = 1e-3 and 1.01e-3 alone), their binding
    // 𝒰_ta − 𝒦_ta 1.1e-4 and 4e-5 (issue 13). Block steps with one lazy tier differed from
    // global by 1.9 % and 0.7 % in 𝒦_ta, with two by 2.6 % and 6.1 % (𝒰_ta − 𝒦_ta by 6e-5
    // and 3e-5); so the band is about twice the chaotic spread and catches only gross
    // errors (a wrong rank), the binding energy above is the real check.
    const AGREE_CROSSING: f64 = 0.15;
    let check = |cosmo: &Cosmology, seed: f64, g: ShellRun, b: ShellRun| {
        // After crossings most shells are over-resolved by the global step: block phases
        // skip most kicks (seen: 4.6·10³ and 2.8·10³ shell-steps per shell against 3.4·10⁴
        // and 5.2·10⁴ global steps).
        assert!(
            b.shell_steps * 4 < g.shell_steps,
            "{} vs {}",
            b.shell_steps,
            g.shell_steps
        );
        assert!(b.energy_within_tolerance(), "dE = {:e}", b.energy_error);
        let (bb, bg) = (binding(cosmo, seed, &b), binding(cosmo, seed, &g));
        assert!(rel(bb, bg) < BINDING_AGREE, "binding {bb} vs {bg}");
        let (e, f) = (b.energies, g.energies);
        assert!(rel(e.lambda_potential, f.lambda_potential) < LAMBDA_AGREE);
        assert!(rel(e.potential, f.potential) < AGREE_CROSSING);
        assert!(rel(e.kinetic, f.kinetic) < AGREE_CROSSING);
    };
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    check(
        &cosmo,
        seed,
        crossing_run(1000, 1e-3, StepScheme::Global),
        crossing_run(1000, 1e-3, StepScheme::Block),
    );
    let wmap7 = Cosmology::wmap7();
    let spectrum = peaks::EisensteinHu::new(&wmap7, peaks::EhForm::Wiggles).expect("spectrum");
    let solver = peaks::PeakSolver::new(
        wmap7,
        std::sync::Arc::new(spectrum),
        peaks::SolveOptions::paper(),
    );
    let peak = solver
        .solve(&peaks::PeakRequest::with_ratio(0.0, 1e9, 1e-4))
        .expect("peak");
    let run = |steps| {
        let config = ShellConfig {
            steps,
            ..ShellConfig::with_resolution(1000, 1e-3)
        };
        simulate(&wmap7, &peak.profile, peak.seed, &config).expect("peak run")
    };
    check(
        &wmap7,
        peak.seed,
        run(StepScheme::Global),
        run(StepScheme::Block),
    );
}

#[test]
fn the_hybrid_keeps_the_global_step_without_crossings() {
    // No crossing: all shells need about the same step, block steps would skip few kicks
    // (Σ τ_min/τ_i / N stays above the switch, see the block module), so the block scheme
    // takes the global step throughout: N shell-steps per step.
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 1.479).expect("profile");
    let config = ShellConfig {
        start: StartRule::ScaleFactor(5e-2),
        steps: StepScheme::Block,
        ..ShellConfig::with_resolution(1000, 1e-3)
    };
    let b = simulate(&cosmo, &profile, seed, &config).expect("run");
    assert_eq!(b.shell_steps, b.steps * 1000);
}

#[test]
fn bad_settings_are_typed_errors() {
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let try_config = |config: ShellConfig| simulate(&cosmo, &profile, seed, &config);
    let base = ShellConfig::with_resolution(100, 1e-2);
    let name_of = |r: Result<ShellRun, ShellError>| match r {
        Err(ShellError::InvalidConfig { name, .. }) => name,
        other => panic!("expected InvalidConfig, got {other:?}"),
    };
    assert_eq!(
        name_of(try_config(ShellConfig {
            count: 1,
            ..base.clone()
        })),
        "count"
    );
    assert_eq!(
        name_of(try_config(ShellConfig {
            safety_v: 0.0,
            ..base.clone()
        })),
        "safety_v"
    );
    assert_eq!(
        name_of(try_config(ShellConfig {
            safety_dyn: -1.0,
            ..base.clone()
        })),
        "safety_dyn"
    );
    assert_eq!(
        name_of(try_config(ShellConfig {
            inner_radius: 1.0,
            ..base.clone()
        })),
        "inner_radius"
    );
    assert!(matches!(
        try_config(ShellConfig {
            record_shells: vec![100],
            ..base.clone()
        }),
        Err(ShellError::RecordedShellOutOfRange {
            index: 100,
            count: 100
        })
    ));
    // No t₀ in the no-crossing regime (central ratio 1.479 < the z_c = 0 limit ≈ 1.48).
    let mild = PowerLaw::new(1.0, 1.479).expect("profile");
    let paper = ShellConfig {
        start: StartRule::Paper,
        ..base.clone()
    };
    match simulate(&cosmo, &mild, seed, &paper) {
        Err(ShellError::NoCrossingStart {
            radius_at_turnaround,
            sphere_radius,
            ..
        }) => {
            assert!(radius_at_turnaround > sphere_radius)
        }
        other => panic!("expected NoCrossingStart, got {other:?}"),
    }
    // A start after the outer turn-around.
    let t_ta = ShellOrbit::new(&cosmo, seed)
        .expect("orbit")
        .turnaround_time();
    let late = ShellConfig {
        start: StartRule::Time(1.01 * t_ta),
        ..base.clone()
    };
    assert!(matches!(
        simulate(&cosmo, &mild, seed, &late),
        Err(ShellError::InvalidStart { .. })
    ));
    // An early start after the innermost shell of the steep profile reached the inner sphere.
    let mid = ShellConfig {
        start: StartRule::Time(0.9 * t_ta),
        ..base
    };
    assert!(matches!(
        simulate(&cosmo, &profile, seed, &mid),
        Err(ShellError::InvalidStart { .. })
    ));
}

#[test]
fn the_step_does_not_depend_on_the_start() {
    // The velocity and acceleration criteria take their length from 𝔛_c, as the inner sphere
    // does (ShellConfig::safety_v): an early start adds the steps of its expansion and then
    // steps as the run from t₀. With App. C's R₀, 213× smaller at a = 10⁻³ than at t₀, the
    // early start took 22× the steps (760 167 against 34 480 at N = 10³, c = 10⁻³).
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let run = |start: StartRule| {
        let config = ShellConfig {
            start,
            ..ShellConfig::with_resolution(1000, 1e-3)
        };
        simulate(&cosmo, &profile, seed, &config).expect("run")
    };
    let t0 = run(StartRule::Paper);
    let early = run(StartRule::ScaleFactor(1e-3));
    let later = run(StartRule::ScaleFactor(1e-2));
    assert_eq!(early.start.kind, StartKind::Early);
    // each earlier start adds steps, and the three differ by less than their expansions:
    // seen 34 480, 37 488 and 39 103
    assert!(t0.steps < later.steps && later.steps < early.steps);
    assert!(
        (early.steps as f64) < 1.25 * t0.steps as f64,
        "{} from a = 10⁻³ against {} from t₀",
        early.steps,
        t0.steps
    );
    // and the three runs agree on 𝒰 − 𝒦, the part of B the shells set, to their step error
    // at c = 10⁻³ (seen 7·10⁻⁵ from a = 10⁻³ and 8.8·10⁻⁴ from a = 10⁻²; 𝒰 and 𝒦 alone
    // differ by 1 %, in the chaotic phases of the crossings)
    let bound = |e: shellsim::TurnaroundEnergies| e.potential - e.kinetic;
    for other in [&early, &later] {
        let r = rel(bound(other.energies), bound(t0.energies));
        assert!(r < 2e-3, "{:?} against {:?}", other.energies, t0.energies);
    }
}

#[test]
fn a_shell_that_turns_around_inside_the_sphere_stays_at_its_turnaround_radius() {
    // From a = 10⁻³ every shell starts inside a sphere of a tenth of 𝔛_c; in a profile
    // below the no-crossing limit the innermost shells turn around inside it. Each then
    // bounces where it turns (Dynamics::reflect) and stays at its orbit's turn-around
    // radius (cosmo::ShellOrbit, an independent path); only shells falling onto the sphere
    // from outside count as reflections (820 at c = 10⁻³ when inner turns were counted).
    let cosmo = lcdm();
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, 1.3).expect("profile");
    let n = 1000;
    let config = ShellConfig {
        start: StartRule::ScaleFactor(1e-3),
        inner_radius: 0.1,
        record_shells: vec![0, 1, 2],
        ..ShellConfig::with_resolution(n, 1e-4)
    };
    let run = simulate(&cosmo, &profile, seed, &config).expect("run");
    let (x0, r_in) = (run.start.outer_radius, run.start.inner_radius);
    let mut inside = 0;
    for (&radius, &shell) in run.shells.radius.iter().zip(&run.shells.shell) {
        let x = ((shell + 1) as f64 / n as f64).cbrt();
        let orbit = ShellOrbit::new(&cosmo, profile.shape(x) * seed).expect("orbit");
        let turnaround = orbit.turnaround_radius() * x / x0;
        if turnaround < r_in {
            inside += 1;
            // the leapfrog's second-order radius error: 8.5·10⁻⁶ seen (8.5·10⁻⁴ at c = 10⁻³);
            // mirrored about its radius at every turn, as before, a shell crept outward to
            // 3.4·10⁻⁵ beyond its turn-around (a first-order error, 4·10⁻⁴ at c = 10⁻³)
            assert!(
                rel(radius, turnaround) < 2e-5,
                "shell {shell} at {radius}, turned around at {turnaround}"
            );
        }
    }
    assert!(inside >= 2, "{inside} shells turn around inside the sphere");
    for track in &run.tracks[..inside] {
        // held: its radius never exceeds where it stays
        let last = track.points.last().expect("points").radius;
        assert!(track.points.iter().all(|p| p.radius <= last), "{track:?}");
    }
    // shell 2 turns around outside the sphere and falls back onto it: the one reflection
    assert_eq!(run.reflections, 1, "{:?}", run.tracks[2].points.last());
}
