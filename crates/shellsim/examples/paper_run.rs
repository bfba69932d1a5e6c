//! The paper's shell run, for comparing builds (issue 10: portable against native).
//!
//! `cargo run --release -p shellsim --example paper_run -- [N] [c] [global|block]` runs the
//! central-ratio-3 power law (β = 1) in ΛCDM (Ω_m, Ω_Λ) = (0.27, 0.73), z_c = 0, from the
//! paper's t₀ (App. C; defaults N = 10⁴, c = 10⁻⁴, global steps) and prints 𝒰_ta, 𝒦_ta,
//! 𝒰_ta^Λ in round-trip precision (so that two builds can be compared bit for bit), the
//! counters and the wall time of `simulate`.

use std::time::Instant;

use cosmo::Cosmology;
use profiles::PowerLaw;
use shellsim::{ShellConfig, StartRule, StepScheme, simulate};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n = args
        .first()
        .map_or(10_000, |a| a.parse().expect("N: a shell count"));
    let c = args
        .get(1)
        .map_or(1e-4, |a| a.parse().expect("c: a safety factor"));
    let steps = match args.get(2).map(String::as_str) {
        None | Some("global") => StepScheme::Global,
        Some("block") => StepScheme::Block,
        Some(other) => panic!("scheme: global or block, not {other}"),
    };
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed at z_c = 0");
    let profile = PowerLaw::new(1.0, 3.0).expect("central ratio 3");
    let config = ShellConfig {
        start: StartRule::Paper,
        steps,
        ..ShellConfig::with_resolution(n, c)
    };
    let t = Instant::now();
    let run = simulate(&cosmo, &profile, seed, &config).expect("paper run");
    let wall = t.elapsed().as_secs_f64();
    let e = run.energies;
    println!(
        "u_ta={:?} k_ta={:?} u_ta_lambda={:?} steps={} crossings={} reflections={} energy_error={:?}",
        e.potential,
        e.kinetic,
        e.lambda_potential,
        run.steps,
        run.crossings,
        run.reflections,
        run.energy_error,
    );
    println!(
        "wall={wall:.3}s ns/shell-step={:.3}",
        wall * 1e9 / run.shell_steps as f64
    );
}
