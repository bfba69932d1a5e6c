//! Reference values of the analytic pipeline (profiles → collapse → virial) from the paper,
//! through the `deltac` library's one call.
//!
//! Each test cites the equation, figure or statement it reproduces.

use collapse::{EDS_MAX_CENTRAL_RATIO, max_central_ratio_at};
use cosmo::Cosmology;
use deltac::{CentralRatio, Evaluator, FinalSpec, InitialSpec, Method, Request, SeedChoice};
use std::f64::consts::PI;
use virial::delta_c_top_hat;

/// Exact E-dS identities hold to accumulated rounding.
const EXACT_TOL: f64 = 1e-12;

/// (R_vir/R_ta, Δ_c) of `initial` virializing into `fin` at z_c, by the analytic mapping.
fn pipeline(cosmo: &Cosmology, z_c: f64, initial: InitialSpec, fin: FinalSpec) -> (f64, f64) {
    let request = Request {
        method: Method::Analytic,
        ..Request::new(initial, fin)
    };
    let out = Evaluator::new()
        .evaluate(cosmo, z_c, SeedChoice::Exact, &request)
        .unwrap();
    (out.radius_ratio.unwrap(), out.delta_c.unwrap().critical)
}

/// A power law of slope β at central ratio `ratio`.
fn power_law(beta: f64, ratio: f64) -> InitialSpec {
    InitialSpec::PowerLaw {
        beta,
        central_ratio: CentralRatio::Value(ratio),
    }
}

/// NFW with concentration c.
fn nfw(concentration: f64) -> FinalSpec {
    FinalSpec::Nfw { concentration }
}

#[test]
fn eds_top_hat_through_the_whole_pipeline() {
    // Gunn & Gott: R_vir/R_ta = 1/2, Δ_c = 18π² (sec. eds_formulas).
    let (r, d) = pipeline(
        &Cosmology::eds(),
        0.0,
        InitialSpec::TopHat,
        FinalSpec::TopHat,
    );
    assert!((r - 0.5).abs() < EXACT_TOL);
    assert!((d / (18.0 * PI * PI) - 1.0).abs() < EXACT_TOL);
}

#[test]
fn eds_nfw_and_steep_profiles_lower_delta_c_by_up_to_ten() {
    // sec. eds_results / fig:delta_c_v_beta: with NFW final profiles Δ_c is smaller than 18π²
    // by "a factor of a few to more than a factor of 10" for the highest concentrations, and
    // for the highest c the virial radius can exceed the turn-around radius.
    let eds = Cosmology::eds();
    let shallow = power_law(0.1, EDS_MAX_CENTRAL_RATIO);
    let (r_shallow, d_shallow) = pipeline(&eds, 0.0, shallow, nfw(20.0));
    assert!(18.0 * PI * PI / d_shallow > 10.0, "Δ_c = {d_shallow}");
    assert!(r_shallow > 1.0, "R_vir/R_ta = {r_shallow}");
    // Steeper initial profiles bind more at turn-around (𝒰_ta − 𝒦_ta = 5∫x⁴ shape dx grows
    // with β), so Δ_c rises with β at fixed c, staying below 18π².
    let steep = power_law(7.0, EDS_MAX_CENTRAL_RATIO);
    let (_, d_steep) = pipeline(&eds, 0.0, steep, nfw(20.0));
    assert!(
        d_steep > d_shallow && d_steep < 18.0 * PI * PI,
        "Δ_c = {d_steep}"
    );
}

#[test]
fn eds_beta_to_zero_with_uniform_virial_profile_is_the_standard_result() {
    // fig:delta_c_v_beta, blue dotted line: 𝒰_vir = 1 and β → 0 reduce to 18π².
    let p = power_law(1e-5, EDS_MAX_CENTRAL_RATIO);
    let (_, d) = pipeline(&Cosmology::eds(), 0.0, p, FinalSpec::TopHat);
    assert!((d / (18.0 * PI * PI) - 1.0).abs() < 1e-3, "{d}");
}

#[test]
fn lcdm_power_law_delta_c_is_below_the_top_hat() {
    // sec. power_law_gen / fig:results_gen: central ratio 1.479 (just below the z_c = 0 limit
    // ≈ 1.479450), NFW c ∈ {1, 5, 10}: Δ_c below the top-hat value at every z_c, and the
    // central ratio is admissible at every z_c because the limit rises with z_c.
    let lcdm = Cosmology::wmap7();
    for z_c in [0.0, 0.5, 1.0, 3.0] {
        assert!(max_central_ratio_at(&lcdm, z_c).unwrap() > 1.479);
        let top = delta_c_top_hat(&lcdm, z_c).unwrap();
        for c in [1.0, 5.0, 10.0] {
            let (_, d) = pipeline(&lcdm, z_c, power_law(1.0, 1.479), nfw(c));
            assert!(d < top, "z_c {z_c}, c {c}: {d} vs top-hat {top}");
        }
    }
}
