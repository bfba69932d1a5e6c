//! The examples at the repository root run (the Python ones run in the Python suite): the
//! Rust library call gives 18π² for the E-dS top-hat and Δ_c that falls with the
//! concentration (a more concentrated halo is more bound, so it virializes at a larger
//! radius), and the sweep run file evaluates its 36 points.

#[path = "../examples/library_call.rs"]
#[allow(dead_code)]
mod library_call;

/// 18π² to the quadrature's rounding (the library's doctest holds it to 10⁻¹²).
const EDS_TOL: f64 = 1e-12;

#[test]
fn the_library_call_example_prints_what_it_says() {
    let (top_hat, halos) = library_call::run().unwrap();
    let want = 18.0 * std::f64::consts::PI.powi(2);
    assert!((top_hat / want - 1.0).abs() < EDS_TOL, "{top_hat}");
    assert_eq!(halos.len(), 3);
    for pair in halos.windows(2) {
        // eq:cubic_gen: a larger 𝒰_vir gives a larger R_vir/R_ta and so a smaller Δ_c
        assert!(pair[1].1 < pair[0].1 && pair[1].2 > pair[0].2, "{halos:?}");
    }
}

#[test]
fn the_sweep_example_is_a_run_file_of_36_points() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/sweep.toml");
    let loaded = deltac_runs::resolve::load(&file).unwrap();
    let plan = deltac_runs::run::plan(&loaded, Default::default()).unwrap();
    assert_eq!(plan.len(), 36);
    let eval = deltac::Evaluator::new();
    let records = deltac_runs::run::records(
        &loaded,
        &plan,
        &eval,
        &std::sync::atomic::AtomicBool::new(false),
    )
    .unwrap()
    .unwrap();
    assert_eq!(records.len(), 36);
    assert!(
        records
            .iter()
            .all(|r| r.num("delta_c").is_some_and(|d| d > 0.0))
    );
}
