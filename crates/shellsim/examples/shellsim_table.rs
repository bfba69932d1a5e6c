//! Convergence table and benchmark runs of the shell code (issue 5).
//!
//! `cargo run --release -p shellsim --example shellsim_table -- <what>` with `<what>` one of
//! `convergence` (N ∈ {10³,10⁴,10⁵} × c ∈ {10⁻²,10⁻³,10⁻⁴} against the analytic mapping),
//! `crossing` (central ratio 3 from t₀), `early` (central ratio 1.479 from a = 10⁻³),
//! `block` (both runs with global and block steps), `one N c ratio scheme start [stop]`,
//! `soft w [N c]` (the crossing case with thick shells of width w) or `peak N c scheme`
//! (a BBKS peak, M = 10⁹ M_⊙/h, M_f = 10⁵ M_⊙/h, z_c = 0, Eisenstein–Hu spectrum, WMAP7).

use std::time::Instant;

use cosmo::Cosmology;
use profiles::{InitialProfile, PowerLaw};
use shellsim::{ShellConfig, StartRule, StepScheme, simulate};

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
            let cosmo = Cosmology::wmap7();
            let spectrum =
                peaks::EisensteinHu::new(&cosmo, peaks::EhForm::Wiggles).expect("spectrum");
            let solver = peaks::PeakSolver::new(
                cosmo,
                std::sync::Arc::new(spectrum),
                peaks::SolveOptions::paper(),
            );
            let peak = solver
                .solve(&peaks::PeakRequest::with_ratio(0.0, 1e9, 1e-4))
                .expect("peak");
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
            let ratio = peak.profile.central_ratio();
            run_config(&cosmo, &peak.profile, peak.seed, &config, ratio);
        }
        _ => eprintln!(
            "usage: shellsim_table convergence|crossing|early|block|one N c ratio global|block paper|a|soft w [N c]|peak N c global|block"
        ),
    }
}
