//! The library's one call: known values, the auto decision at the no-crossing limit, and
//! that sharing intermediates between evaluations never changes a bit.

use std::f64::consts::PI;

use cosmo::Cosmology;
use deltac::{
    CentralRatio, Evaluator, FinalSpec, InitialSpec, Method, PeakSpec, Request, SeedChoice,
    ShellConfig, Smoothing, Solver, SpectrumChoice, Stage,
};

/// Exact identities hold to accumulated rounding.
const EXACT_TOL: f64 = 1e-12;

fn power_law(beta: f64, ratio: CentralRatio) -> InitialSpec {
    InitialSpec::PowerLaw {
        beta,
        central_ratio: ratio,
    }
}

/// Every number of an outcome that a run-file point reports, as bits.
fn bits(o: &deltac::Outcome) -> Vec<u64> {
    let mut v = Vec::new();
    if let Some(c) = &o.context {
        v.extend([
            c.seed.value(),
            c.x_ta,
            c.max_central_ratio,
            c.zeta,
            c.top_hat.delta_c,
            c.top_hat.radius_ratio,
        ]);
    }
    v.extend(o.central_ratio);
    if let Some(e) = &o.turnaround {
        v.extend([e.potential, e.kinetic, e.lambda_potential]);
    }
    v.extend(o.radius_ratio);
    if let Some(d) = o.delta_c {
        v.extend([d.critical, d.mean]);
    }
    if let Some(p) = &o.peak {
        v.extend([p.nu, p.theta, p.lagrangian_radius_mpc_h]);
    }
    v.into_iter().map(f64::to_bits).collect()
}

#[test]
fn eds_top_hat_is_18_pi_squared_against_both_densities() {
    // sec. eds_formulas: R_vir/R_ta = 1/2, Δ_c = 18π²; in E-dS Ω_m(z) = 1, so the mean and
    // the critical density coincide.
    let out = Evaluator::new()
        .evaluate(
            &Cosmology::eds(),
            2.0,
            SeedChoice::Exact,
            &Request::new(InitialSpec::TopHat, FinalSpec::TopHat),
        )
        .unwrap();
    let d = out.delta_c.unwrap();
    assert!(
        (d.critical / (18.0 * PI * PI) - 1.0).abs() < EXACT_TOL,
        "{d:?}"
    );
    assert!((d.mean / d.critical - 1.0).abs() < EXACT_TOL);
    assert!((out.radius_ratio.unwrap() - 0.5).abs() < EXACT_TOL);
    let c = out.context.unwrap();
    assert_eq!(c.seed.z_c(), 2.0);
    // The context's top-hat value takes the energies as exactly (1, 0, 1); the pipeline
    // integrates them over the top-hat's mapping, equal to rounding.
    assert!((c.top_hat.delta_c / d.critical - 1.0).abs() < EXACT_TOL);
}

#[test]
fn lcdm_mean_reference_is_critical_over_omega_m_at_z() {
    // Δ_mean = Δ_c ρ_c/ρ̄_m = Δ_c/Ω_m(z_c), Ω_m(z) = Ω_m(1+z)³/E²(z) (eq:friedmann).
    let cosmo = Cosmology::wmap7();
    let z = 1.0;
    let out = Evaluator::new()
        .evaluate(
            &cosmo,
            z,
            SeedChoice::Exact,
            &Request::new(
                power_law(1.0, CentralRatio::Max),
                FinalSpec::Nfw { concentration: 5.0 },
            ),
        )
        .unwrap();
    let d = out.delta_c.unwrap();
    let e2 = 0.27 * 8.0 + 0.73;
    let omega_m_z = 0.27 * 8.0 / e2;
    assert!((d.mean * omega_m_z / d.critical - 1.0).abs() < EXACT_TOL);
}

#[test]
fn auto_takes_the_analytic_path_up_to_the_limit_margin_and_shells_beyond() {
    // One margin decides both (collapse::LIMIT_MARGIN = 1e-12): a central ratio 8e-13 above
    // the limit counts as at the limit, and the analytic mapping accepts it (issue 12).
    let eval = Evaluator::new();
    let cosmo = Cosmology::wmap7();
    let context = eval.context(&cosmo, 0.0, SeedChoice::Exact).unwrap();
    let max = context.max_central_ratio();
    let at = |ratio: f64, stage: Stage| Request {
        stage,
        shells: ShellConfig::with_resolution(64, 1e-2),
        ..Request::new(
            power_law(1.0, CentralRatio::Value(ratio)),
            FinalSpec::Nfw { concentration: 5.0 },
        )
    };
    let just_above = eval.collapse(&context, &at(max, Stage::Virial)).unwrap();
    assert_eq!(just_above.solver, Some(Solver::Analytic));
    let beyond = eval
        .collapse(&context, &at(max * (1.0 + 1e-9), Stage::Turnaround))
        .unwrap();
    assert_eq!(beyond.solver, Some(Solver::Shells));
    assert!(beyond.shells.is_some());
    // `analytic` refuses a profile whose shells cross, naming the limit.
    let refused = eval.collapse(
        &context,
        &Request {
            method: Method::Analytic,
            ..at(3.0, Stage::Virial)
        },
    );
    let msg = refused.unwrap_err().to_string();
    assert!(msg.contains("initial.central_ratio = 3"), "{msg}");
}

#[test]
fn the_shared_context_is_the_fresh_one() {
    let eval = Evaluator::new();
    let cosmo = Cosmology::wmap7();
    let a = eval.context(&cosmo, 3.0, SeedChoice::Exact).unwrap();
    let b = eval.context(&cosmo, 3.0, SeedChoice::Exact).unwrap();
    assert!(std::sync::Arc::ptr_eq(&a, &b), "computed once");
    let fresh = deltac::CollapseContext::new(cosmo, 3.0, SeedChoice::Exact).unwrap();
    assert_eq!(a.seed(), fresh.seed());
    assert_eq!(a.x_ta().to_bits(), fresh.x_ta().to_bits());
    // A seed fitted for flat cosmologies differs from the exact one (eq:fitting_di_ai is a fit).
    let fit = eval.context(&cosmo, 3.0, SeedChoice::Fit).unwrap();
    assert_ne!(fit.seed().value().to_bits(), a.seed().value().to_bits());
    assert!((fit.seed().value() / a.seed().value() - 1.0).abs() < 3e-3);
}

#[test]
fn bad_redshift_names_the_key() {
    let e = Evaluator::new()
        .context(&Cosmology::wmap7(), -1.0, SeedChoice::Exact)
        .unwrap_err();
    assert_eq!(e.to_string(), "collapse.z_c = -1: allowed z_c ≥ 0");
}

#[test]
fn sharing_never_changes_a_bit_on_a_mixed_grid() {
    // Analytic power laws, a shell-code power law and a BBKS peak, each evaluated by one
    // shared evaluator (in an interleaved order) and by a fresh evaluator per request.
    let cosmo = Cosmology::wmap7();
    let shells = ShellConfig::with_resolution(200, 5e-3);
    let peak = InitialSpec::Peak(PeakSpec {
        mass_msun_h: Some(1e12),
        smoothing: Smoothing::Ratio(1e-3),
        spectrum: SpectrumChoice::EisensteinHu,
        k_max_h_mpc: None,
        growth: deltac::GrowthChoice::CarrollPressTurner,
    });
    let mut requests = Vec::new();
    for z_c in [0.0, 1.0] {
        for initial in [
            power_law(0.5, CentralRatio::Max),
            power_law(3.0, CentralRatio::Value(1.2)),
            power_law(1.0, CentralRatio::Value(2.5)),
            peak.clone(),
        ] {
            for c in [1.0, 10.0] {
                let mut r = Request::new(initial.clone(), FinalSpec::Nfw { concentration: c });
                r.shells = shells.clone();
                requests.push((z_c, r));
            }
        }
    }
    let shared = Evaluator::new();
    let order: Vec<usize> = (0..requests.len()).rev().collect();
    let mut via_shared = vec![Vec::new(); requests.len()];
    for &i in &order {
        let (z, r) = &requests[i];
        via_shared[i] = bits(&shared.evaluate(&cosmo, *z, SeedChoice::Exact, r).unwrap());
    }
    for (i, (z, r)) in requests.iter().enumerate() {
        let fresh = Evaluator::new()
            .evaluate(&cosmo, *z, SeedChoice::Exact, r)
            .unwrap();
        assert_eq!(via_shared[i], bits(&fresh), "request {i}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    /// The final profile enters only through 𝒰_vir, 𝒰_vir^Λ: at fixed (z_c, β) two
    /// final profiles share one turn-around state, so 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ agree bit for bit.
    #[test]
    fn final_profiles_share_the_turnaround_state(
        beta in 0.05f64..7.0,
        z_c in 0.0f64..5.0,
        c1 in 1.0f64..20.0,
        c2 in 1.0f64..20.0,
    ) {
        let eval = Evaluator::new();
        let cosmo = Cosmology::wmap7();
        let run = |c: f64| eval
            .evaluate(&cosmo, z_c, SeedChoice::Exact, &Request::new(
                power_law(beta, CentralRatio::Max),
                FinalSpec::Nfw { concentration: c },
            ))
            .unwrap();
        let (a, b) = (run(c1), run(c2));
        proptest::prop_assert_eq!(a.turnaround, b.turnaround);
        let fresh = Evaluator::new()
            .evaluate(&cosmo, z_c, SeedChoice::Exact, &Request::new(
                power_law(beta, CentralRatio::Max),
                FinalSpec::Nfw { concentration: c2 },
            ))
            .unwrap();
        proptest::prop_assert_eq!(bits(&b), bits(&fresh));
    }
}

#[test]
fn the_cost_estimate_prices_the_start_the_run_takes() {
    // `auto` starts at the paper's t₀ where it exists for the run's N and inner sphere, and
    // falls back to the early start (a = 10⁻³) elsewhere (issue 22: at N = 10⁵ with the
    // default inner sphere it falls back for crossing profiles too). The estimate must price
    // the start the run takes: the prediction is the run's own start decision
    // (shellsim::start_kind), checked here against runs, and at N = 10⁵ against the explicit
    // early start.
    use deltac::StartRule;
    use deltac::convergence::{CostProfile, StartKind, expected_cost};
    let eval = Evaluator::new();
    let cosmo = Cosmology::wmap7();
    let context = eval.context(&cosmo, 0.0, SeedChoice::Exact).unwrap();
    let request = |ratio: f64, count: usize, start: StartRule| Request {
        method: Method::Shells,
        stage: Stage::Turnaround,
        shells: ShellConfig {
            start,
            ..ShellConfig::with_resolution(count, 1e-2)
        },
        ..Request::new(
            power_law(1.0, CentralRatio::Value(ratio)),
            FinalSpec::Nfw { concentration: 5.0 },
        )
    };
    let cost = |r: &Request| eval.shell_cost(&context, r).unwrap().expect("a shell run");
    let early = StartRule::ScaleFactor(1e-3);
    // 1.2 does not cross before turn-around (below the limit 1.4795): early; 3 crosses: t₀
    for (ratio, want, explicit) in [(1.2, "early", early), (3.0, "bounce", StartRule::Paper)] {
        let r = request(ratio, 200, StartRule::default());
        let run = eval.collapse(&context, &r).unwrap();
        assert_eq!(
            run.shells.expect("a shell run").start_name(),
            want,
            "ratio {ratio}"
        );
        assert_eq!(
            cost(&r),
            cost(&request(ratio, 200, explicit)),
            "ratio {ratio}"
        );
    }
    // N = 10⁵, ratio 3: the innermost shell (x = 10⁻⁵ of the mass) turns around inside the
    // default inner sphere, so there is no t₀: `auto` is priced as the early start, which
    // adds the expansion from a = 10⁻³ to what the t₀ start would cost
    let auto = request(3.0, 100_000, StartRule::default());
    assert_eq!(cost(&auto), cost(&request(3.0, 100_000, early)));
    let profile = eval.profile(&context, &auto.initial).unwrap();
    let from_t0 = expected_cost(
        &auto.shells,
        &CostProfile::of(profile.as_ref(), context.max_central_ratio()),
        StartKind::Bounce,
    );
    assert!(
        cost(&auto).steps > from_t0.steps,
        "{:?} against {from_t0:?}",
        cost(&auto)
    );
}
