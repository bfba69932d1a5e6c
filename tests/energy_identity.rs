//! The energy identity (issue 19) against two independent paths.
//!
//! B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ = 𝔛_ta[(5/3) m₄ δ̄_i(R_i)/a_i − Ω_k/Ω_m] (`collapse::energy_identity`)
//! needs only the initial profile's moment m₄ = 5∫₀¹ x⁴ shape(x) dx. It is checked here
//!
//! - against the analytic mapping's energies (no shell crossing, sec. mapping_gen), through
//!   the whole pipeline: Δ_c by `method = "energy"` against `method = "analytic"` in E-dS and
//!   in flat, open and closed ΛCDM;
//! - against the shell code past shell crossing (App. C): the shells' total energy at
//!   turn-around equals their total energy at the start to the run's own energy error, and
//!   that start energy, the identity's discrete sum over the code's own shells, tends to the
//!   continuum identity as 1/N.

use cosmo::Cosmology;
use deltac::{
    CentralRatio, Evaluator, FinalSpec, InitialSpec, Method, Request, SeedChoice, ShellConfig,
};
use profiles::{InitialProfile, PowerLaw};
use shellsim::{StepScheme, simulate};

/// Identity against mapping: the mapping's energies are integrated to 1e-12 relative to the
/// largest energy (`collapse` ENERGY_RULE), and m₄ of a power law is a closed form; the
/// issue's tolerance.
const MAPPING_TOL: f64 = 1e-12;

fn request(beta: f64, central_ratio: CentralRatio, method: Method) -> Request {
    Request {
        method,
        ..Request::new(
            InitialSpec::PowerLaw {
                beta,
                central_ratio,
            },
            FinalSpec::Nfw { concentration: 5.0 },
        )
    }
}

#[test]
fn the_identity_gives_the_mappings_delta_c_in_eds_and_flat_open_closed_lcdm() {
    let universes = [
        ("E-dS", Cosmology::eds()),
        (
            "flat ΛCDM (0.27, 0.73)",
            Cosmology::with_densities(0.27, 0.73).unwrap(),
        ),
        (
            "open (0.3, 0)",
            Cosmology::with_densities(0.3, 0.0).unwrap(),
        ),
        (
            "open ΛCDM (0.3, 0.5)",
            Cosmology::with_densities(0.3, 0.5).unwrap(),
        ),
        (
            "closed ΛCDM (0.5, 0.7)",
            Cosmology::with_densities(0.5, 0.7).unwrap(),
        ),
    ];
    let eval = Evaluator::new();
    let mut worst: f64 = 0.0;
    let mut cases = 0;
    for (name, cosmo) in universes {
        for z_c in [0.0, 1.0, 3.0] {
            let context = eval.context(&cosmo, z_c, SeedChoice::Exact).unwrap();
            let limit = context.max_central_ratio();
            for beta in [0.5, 1.0, 2.0, 4.0, 7.0] {
                for ratio in [1.0, 1.1, 1.3, limit * (1.0 - 1e-6)] {
                    let ratio = CentralRatio::Value(ratio);
                    let exact = eval
                        .collapse(&context, &request(beta, ratio, Method::Energy))
                        .unwrap();
                    let mapped = eval
                        .collapse(&context, &request(beta, ratio, Method::Analytic))
                        .unwrap();
                    assert!(exact.turnaround.is_none(), "energy alone splits nothing");
                    let (e, m) = (
                        exact.delta_c.unwrap().critical,
                        mapped.delta_c.unwrap().critical,
                    );
                    let binding = (exact.binding.unwrap() / mapped.binding.unwrap() - 1.0).abs();
                    let error = (e / m - 1.0).abs().max(binding);
                    assert!(
                        error < MAPPING_TOL,
                        "{name}, z_c {z_c}, β {beta}, {ratio:?}: Δ_c {e} against {m}, B off by {binding:e}"
                    );
                    // The analytic point reports the identity's Δ_c beside its own.
                    assert_eq!(mapped.delta_c_identity, Some(e));
                    worst = worst.max(error);
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 5 * 3 * 5 * 4);
    println!("identity against mapping: worst relative difference {worst:e} over {cases} cases");
}

/// B of the shell code's own starting shells, B₀ = −(10/3)(𝔛_ta 𝔛_0²/Ω_m) E₀, from the
/// code-unit energy E₀ (mass M₀, length R₀, time 1/H₀; `shellsim::run::turnaround_energies`
/// gives 𝒰_ta, 𝒦_ta and ζ𝒰_ta^Λ each as −(10/3)(𝔛_ta𝔛_0²/Ω_m) times its code-unit energy).
fn start_binding(run: &shellsim::ShellRun, omega_m: f64) -> f64 {
    let e0 = run.energy_history[0].energies.total();
    let (x0, xta) = (run.start.outer_radius, run.start.turnaround_radius);
    -10.0 / 3.0 * xta * x0 * x0 / omega_m * e0
}

/// Past shell crossing the total energy still holds: power laws of central ratio 3 and 10
/// (the no-crossing limit at z_c = 0 is 1.48) and a 10¹³ M_⊙/h BBKS peak (central ratio 8),
/// block steps at N = 500 and 1000, c = 10⁻³.
///
/// - 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ of the shells equals their start energy B₀ to the run's own
///   measured energy error, max |E − E₀|/|E₀| (times 1.01 for the rounding of the sums);
/// - B₀ against the continuum identity: a discretisation error of the mass bins, measured
///   0.32/N to 0.66/N here; asserted below 1.5/N, and halving (×1.7 to ×2.3) from N = 500
///   to 1000.
#[test]
fn shell_runs_conserve_the_identity_of_their_own_shells() {
    let cosmo = Cosmology::wmap7();
    let eval = Evaluator::new();
    let context = eval.context(&cosmo, 0.0, SeedChoice::Exact).unwrap();
    let peak = eval
        .profile(
            &context,
            &InitialSpec::Peak(deltac::PeakSpec {
                mass_msun_h: Some(1e13),
                smoothing: deltac::Smoothing::Mass(1e8),
                spectrum: deltac::SpectrumChoice::EisensteinHu,
                k_max_h_mpc: None,
                growth: deltac::GrowthChoice::Exact,
            }),
        )
        .unwrap();
    let profiles: [(&str, std::sync::Arc<dyn InitialProfile + Send + Sync>); 3] = [
        (
            "power law, ratio 3",
            std::sync::Arc::new(PowerLaw::new(1.0, 3.0).unwrap()),
        ),
        (
            "power law, ratio 10",
            std::sync::Arc::new(PowerLaw::new(1.0, 10.0).unwrap()),
        ),
        ("10^13 peak", peak),
    ];
    let seed = context.seed().value();
    for (name, profile) in profiles {
        assert!(
            !context.no_crossing(profile.central_ratio()),
            "{name} crosses"
        );
        let identity = context.binding(collapse::quartic_moment(profile.as_ref()).unwrap());
        let mut deviation = Vec::new();
        for count in [500, 1000] {
            let config = ShellConfig {
                steps: StepScheme::Block,
                ..ShellConfig::with_resolution(count, 1e-3)
            };
            let run = simulate(&cosmo, profile.as_ref(), seed, &config).unwrap();
            assert!(run.crossings > 0, "{name}: shells cross");
            let at_turnaround = run.energies.binding(context.zeta());
            let start = start_binding(&run, cosmo.omega_m());
            assert_eq!(run.start_binding(cosmo.omega_m()), start);
            assert!(
                (at_turnaround - start).abs() <= 1.01 * run.energy_error * start.abs(),
                "{name}, N = {count}: B at turn-around {at_turnaround}, at the start {start}, \
                 energy error {:e}",
                run.energy_error
            );
            let off = start / identity - 1.0;
            println!(
                "{name}, N = {count}: B₀/B − 1 = {off:e} = {:.3}/N",
                off * count as f64
            );
            assert!(
                off.abs() < 1.5 / count as f64,
                "{name}, N = {count}: {off:e}"
            );
            deviation.push(off);
        }
        let halving = deviation[0] / deviation[1];
        assert!(
            (1.7..2.3).contains(&halving),
            "{name}: ×{halving} from N = 500 to 1000"
        );
    }
}
