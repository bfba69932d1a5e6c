//! Convergence table and benchmark runs of the shell code (issues 5 and 13).
//!
//! `cargo run --release -p shellsim --example shellsim_table -- <what>` with `<what>` one of
//! `convergence` (N ∈ {10³,10⁴,10⁵} × c ∈ {10⁻²,10⁻³,10⁻⁴} against the analytic mapping),
//! `crossing` (central ratio 3 from t₀), `early` (central ratio 1.479 from a = 10⁻³),
//! `block` (both runs with global and block steps), `one N c ratio scheme start [stop]`,
//! `soft w [N c]` (the crossing case with thick shells of width w), `peak N c scheme [M M_f]`
//! (a BBKS peak, default M = 10⁹ M_⊙/h, M_f = 10⁵ M_⊙/h, z_c = 0, Eisenstein–Hu spectrum,
//! WMAP7), `rin PROFILE N c scheme` (energies and Δ_c against the inner sphere), `estimate N c [r_in]`
//! (the convergence estimate against the analytic mapping without crossings; r_in 10⁻³,
//! where no shell reaches the sphere), `starts
//! PROFILE N c` (the paper's start against an early one, with estimates) or `check PROFILE N c`
//! (the estimate of a crossing run against a run at 4× the resolution). PROFILE is `pl:RATIO`
//! (β = 1 power law, ΛCDM 0.27/0.73) or `peak:M:M_f` (WMAP7 BBKS peak); Δ_c is for an NFW
//! halo of concentration 4 (fig:example).

use std::time::Instant;

use cosmo::Cosmology;
use profiles::{InitialProfile, PowerLaw};
use shellsim::{
    Estimate, EstimatedRun, Orders, ShellConfig, StartRule, StepScheme, TurnaroundEnergies,
    simulate, simulate_with_estimate,
};

fn run(n: usize, c: f64, ratio: f64, scheme: StepScheme, start: StartRule) {
    run_until(n, c, ratio, scheme, start, None);
}

fn run_until(
    n: usize,
    c: f64,
    ratio: f64,
    scheme: StepScheme,
    start: StartRule,
    stop_time: Option<f64>,
) {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
    let profile = PowerLaw::new(1.0, ratio).expect("profile");
    let config = ShellConfig {
        steps: scheme,
        start,
        stop_time,
        ..ShellConfig::with_resolution(n, c)
    };
    run_config(&cosmo, &profile, seed, &config, ratio);
}

fn run_config(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
    ratio: f64,
) {
    let (n, c, scheme) = (config.count, config.safety_dyn, config.steps);
    let t = Instant::now();
    let r = simulate(cosmo, profile, seed, config).expect("run");
    let wall = t.elapsed().as_secs_f64();
    let e = r.energies;
    let rel = match collapse::turnaround_energies(cosmo, profile, seed) {
        Ok(a) => format!(
            "dU {:+.3e} dUL {:+.3e} dK {:+.3e}",
            e.potential / a.potential - 1.0,
            e.lambda_potential / a.lambda_potential - 1.0,
            e.kinetic / a.kinetic - 1.0
        ),
        Err(_) => "no analytic".into(),
    };
    println!(
        "N={n:>7} c={c:.0e} ratio={ratio:.4} {scheme:?} w={:.0e} start={:?} t0={:.5} | U={:.6} K={:.6} UL={:.6} | {rel} | steps={} kicks/N={:.3e} dE={:.2e} cross={} refl={} wall={wall:.2}s ns/shell-step={:.3}",
        config.softening,
        r.start.kind,
        r.start.time,
        e.potential,
        e.kinetic,
        e.lambda_potential,
        r.steps,
        r.shell_steps as f64 / n as f64,
        r.energy_error,
        r.crossings,
        r.reflections,
        wall * 1e9 / r.shell_steps as f64,
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let early = StartRule::ScaleFactor(1e-3);
    match args.first().map(String::as_str) {
        Some("convergence") => {
            for &n in &[1_000usize, 10_000, 100_000] {
                for &c in &[1e-2, 1e-3, 1e-4] {
                    run(n, c, 1.479, StepScheme::Global, early);
                }
            }
        }
        Some("crossing") => run(10_000, 1e-4, 3.0, StepScheme::Global, StartRule::Paper),
        Some("early") => run(10_000, 1e-4, 1.479, StepScheme::Global, early),
        Some("block") => {
            for scheme in [StepScheme::Global, StepScheme::Block] {
                run(10_000, 1e-4, 3.0, scheme, StartRule::Paper);
                run(10_000, 1e-4, 1.479, scheme, early);
            }
        }
        Some("one") if args.len() >= 6 => {
            let n = args[1].parse().expect("N");
            let c = args[2].parse().expect("c");
            let ratio = args[3].parse().expect("ratio");
            let scheme = if args[4] == "block" {
                StepScheme::Block
            } else {
                StepScheme::Global
            };
            let start = match args[5].as_str() {
                "paper" => StartRule::Paper,
                a => StartRule::ScaleFactor(a.parse().expect("a_start")),
            };
            let stop = args.get(6).map(|t| t.parse().expect("stop time H0 t"));
            run_until(n, c, ratio, scheme, start, stop);
        }
        Some("soft") if args.len() >= 2 => {
            let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM");
            let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
            let profile = PowerLaw::new(1.0, 3.0).expect("profile");
            let n = args.get(2).map_or(10_000, |a| a.parse().expect("N"));
            let c = args.get(3).map_or(1e-4, |a| a.parse().expect("c"));
            let config = ShellConfig {
                start: StartRule::Paper,
                softening: args[1].parse().expect("w"),
                ..ShellConfig::with_resolution(n, c)
            };
            run_config(&cosmo, &profile, seed, &config, 3.0);
        }
        Some("peak") if args.len() >= 4 => {
            let mass = args.get(4).map_or(1e9, |a| a.parse().expect("M"));
            let smoothing = args.get(5).map_or(1e5, |a| a.parse().expect("M_f"));
            let case = peak_case(mass, smoothing);
            let (cosmo, seed) = (&case.cosmo, case.seed);
            let config = ShellConfig {
                steps: if args[3] == "block" {
                    StepScheme::Block
                } else {
                    StepScheme::Global
                },
                ..ShellConfig::with_resolution(
                    args[1].parse().expect("N"),
                    args[2].parse().expect("c"),
                )
            };
            let ratio = case.profile.central_ratio();
            run_config(cosmo, &*case.profile, seed, &config, ratio);
        }
        Some("rin") if args.len() >= 5 => {
            let case = named_case(&args[1]);
            let base = resolution(&args[2], &args[3], &args[4]);
            for f in [0.03, 0.01, 0.003, 0.001] {
                // The paper's t₀ where it exists, else (innermost shell turning around
                // inside the sphere) the early start.
                let config = ShellConfig {
                    inner_radius: f,
                    ..base.clone()
                };
                let t = Instant::now();
                let r = simulate(&case.cosmo, &*case.profile, case.seed, &config).expect("run");
                let e = r.energies;
                println!(
                    "{} r_in={f:.0e} N={} c={:.0e} {:?} | U={:.6} K={:.6} UL={:.6} Delta_c={:.4} | {:?} t0={:.5} X0={:.5} r_in/R0={:.3e} steps={} cross={} refl={} dE={:.1e} wall={:.1}s",
                    args[1],
                    config.count,
                    config.safety_dyn,
                    config.steps,
                    e.potential,
                    e.kinetic,
                    e.lambda_potential,
                    case.delta_c(&e).expect("Delta_c"),
                    r.start.kind,
                    r.start.time,
                    r.start.outer_radius,
                    r.start.inner_radius,
                    r.steps,
                    r.crossings,
                    r.reflections,
                    r.energy_error,
                    t.elapsed().as_secs_f64()
                );
            }
        }
        Some("estimate") if args.len() >= 3 => {
            let case = named_case("pl:1.479");
            let config = ShellConfig {
                start: StartRule::ScaleFactor(1e-3),
                inner_radius: args.get(3).map_or(1e-3, |a| a.parse().expect("r_in")),
                ..resolution(&args[1], &args[2], "global")
            };
            let t = Instant::now();
            let est = estimated(&case, &config);
            let analytic = collapse::turnaround_energies(&case.cosmo, &*case.profile, case.seed)
                .expect("analytic");
            let truth = [
                analytic.potential,
                analytic.kinetic,
                analytic.lambda_potential,
            ];
            let e = est.estimate;
            for ((name, q), a) in ["U", "K", "UL"]
                .into_iter()
                .zip([e.potential(), e.kinetic(), e.lambda_potential()])
                .zip(truth)
            {
                let true_error = q.value - a;
                println!(
                    "N={:>6} c={:.0e} {name:<2} true={:+.3e} est={:+.3e} (N {:+.3e} c {:+.3e}) ratio={:.3} |Qinf-A|/err={:.3} bracket={}",
                    config.count,
                    config.safety_dyn,
                    true_error / a,
                    (q.shells_error + q.step_error) / a,
                    q.shells_error / a,
                    q.step_error / a,
                    true_error / (q.shells_error + q.step_error),
                    (q.extrapolated() - a).abs() / q.error(),
                    (q.extrapolated() - a).abs() <= q.error()
                );
            }
            eprintln!("wall {:.1}s", t.elapsed().as_secs_f64());
        }
        Some("starts") if args.len() >= 4 => {
            let case = named_case(&args[1]);
            let base = resolution(&args[2], &args[3], "global");
            for start in [StartRule::Paper, StartRule::ScaleFactor(1e-3)] {
                let config = ShellConfig {
                    start,
                    ..base.clone()
                };
                let t = Instant::now();
                let est = estimated(&case, &config);
                print_estimate(&format!("{} {start:?}", args[1]), &case, &est);
                println!(
                    "  steps={} cross={} refl={} dE={:.1e} wall(3 runs)={:.1}s",
                    est.run.steps,
                    est.run.crossings,
                    est.run.reflections,
                    est.run.energy_error,
                    t.elapsed().as_secs_f64()
                );
            }
        }
        Some("check") if args.len() >= 4 => {
            let case = named_case(&args[1]);
            let base = ShellConfig {
                start: StartRule::Paper,
                ..resolution(&args[2], &args[3], "global")
            };
            let est = estimated(&case, &base);
            print_estimate(&args[1], &case, &est);
            let fine = ShellConfig {
                count: 4 * base.count,
                safety_dyn: base.safety_dyn / 4.0,
                safety_v: base.safety_v / 4.0,
                safety_a: base.safety_a / 4.0,
                ..base.clone()
            };
            let t = Instant::now();
            let r = simulate(&case.cosmo, &*case.profile, case.seed, &fine).expect("fine run");
            let e = r.energies;
            println!(
                "4x run N={} c={:.1e}: U={:.6} K={:.6} UL={:.6} Delta_c={:.4} steps={} wall={:.1}s",
                fine.count,
                fine.safety_dyn,
                e.potential,
                e.kinetic,
                e.lambda_potential,
                case.delta_c(&e).expect("Delta_c"),
                r.steps,
                t.elapsed().as_secs_f64()
            );
            let fine_q = [
                e.potential,
                e.kinetic,
                e.lambda_potential,
                case.delta_c(&e).expect("Delta_c"),
            ];
            for (name, (q, f)) in ["U", "K", "UL", "Dc"]
                .into_iter()
                .zip(estimates(&case, &est).into_iter().zip(fine_q))
            {
                println!(
                    "  {name:<2} run-4x={:+.3e} est={:+.3e} (N {:+.3e} c {:+.3e}) Qinf-4x={:+.3e}",
                    (q.value - f) / f,
                    (q.shells_error + q.step_error) / f,
                    q.shells_error / f,
                    q.step_error / f,
                    (q.extrapolated() - f) / f
                );
            }
        }
        _ => eprintln!(
            "usage: shellsim_table convergence|crossing|early|block|one N c ratio global|block paper|a|soft w [N c]|peak N c global|block [M M_f]|rin PROFILE N c global|block|estimate N c [r_in]|starts PROFILE N c|check PROFILE N c"
        ),
    }
}

/// A cosmology, a profile and the outer seed at z_c = 0, with Δ_c for an NFW halo (c = 4).
struct Case {
    cosmo: Cosmology,
    profile: Box<dyn InitialProfile + Send + Sync>,
    seed: f64,
    virial: virial::VirialEnergies,
}

impl Case {
    fn delta_c(&self, e: &TurnaroundEnergies) -> Result<f64, virial::VirialError> {
        let ratio = virial::radius_ratio(&self.cosmo, self.seed, e, &self.virial)?;
        virial::delta_c(&self.cosmo, 0.0, self.seed, ratio)
    }
}

fn nfw() -> virial::VirialEnergies {
    virial::VirialEnergies::of(&profiles::Nfw::new(4.0).expect("NFW"))
}

fn peak_case(mass: f64, smoothing: f64) -> Case {
    let cosmo = Cosmology::wmap7();
    let spectrum = peaks::EisensteinHu::new(&cosmo, peaks::EhForm::Wiggles).expect("spectrum");
    let solver = peaks::PeakSolver::new(
        cosmo,
        std::sync::Arc::new(spectrum),
        peaks::SolveOptions::paper(),
    );
    let peak = solver
        .solve(&peaks::PeakRequest::with_ratio(0.0, mass, smoothing / mass))
        .expect("peak");
    Case {
        cosmo,
        profile: Box::new(peak.profile),
        seed: peak.seed,
        virial: nfw(),
    }
}

/// `pl:RATIO` or `peak:M:M_f`.
fn named_case(name: &str) -> Case {
    let parts: Vec<&str> = name.split(':').collect();
    match parts.as_slice() {
        ["pl", ratio] => {
            let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM");
            let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
            let profile = PowerLaw::new(1.0, ratio.parse().expect("ratio")).expect("profile");
            Case {
                cosmo,
                profile: Box::new(profile),
                seed,
                virial: nfw(),
            }
        }
        ["peak", m, mf] => peak_case(m.parse().expect("M"), mf.parse().expect("M_f")),
        _ => panic!("profile {name}: pl:RATIO or peak:M:M_f"),
    }
}

fn resolution(n: &str, c: &str, scheme: &str) -> ShellConfig {
    ShellConfig {
        steps: if scheme == "block" {
            StepScheme::Block
        } else {
            StepScheme::Global
        },
        ..ShellConfig::with_resolution(n.parse().expect("N"), c.parse().expect("c"))
    }
}

fn estimated(case: &Case, config: &ShellConfig) -> EstimatedRun {
    simulate_with_estimate(
        &case.cosmo,
        &*case.profile,
        case.seed,
        config,
        Orders::default(),
    )
    .expect("estimated run")
}

/// The estimates of 𝒰, 𝒦, 𝒰^Λ and Δ_c.
fn estimates(case: &Case, est: &EstimatedRun) -> [Estimate; 4] {
    let e = est.estimate;
    [
        e.potential(),
        e.kinetic(),
        e.lambda_potential(),
        e.quantity(|x| case.delta_c(x)).expect("Delta_c"),
    ]
}

fn print_estimate(label: &str, case: &Case, est: &EstimatedRun) {
    println!(
        "{label} N={} c={:.0e} t0={:.5}",
        est.config.count, est.config.safety_dyn, est.run.start.time
    );
    for (name, q) in ["U", "K", "UL", "Dc"].into_iter().zip(estimates(case, est)) {
        println!(
            "  {name:<2} value={:.6} inf={:.6} err={:.2e} rel={:.2e} (N {:+.2e} c {:+.2e})",
            q.value,
            q.extrapolated(),
            q.error(),
            q.relative_error(),
            q.shells_error,
            q.step_error
        );
    }
}
