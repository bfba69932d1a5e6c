//! Reference values from the paper for `cosmo`, each citing its equation (labels of
//! the paper, Rubin & Loeb, "The virialization density of peaks with general density profiles
//! under spherical collapse") or the issue that quotes it.

use std::f64::consts::PI;

use cosmo::{
    CosmoError, Cosmology, ShellOrbit, critical_seed, linear_collapse_threshold, seed_exact,
    seed_fit, turnaround_radius,
};

/// Double-precision round-off of the crate's quadratures.
const ROUNDOFF: f64 = 1e-13;
/// Issue 2: the E-dS seed "to 1e-10".
const EDS_SEED_TOL: f64 = 1e-10;

#[test]
fn eds_turnaround_radius_is_eq_xta_eds() {
    // eq:xta_eds: 𝔵_TA = [(5/3) δ̄_i/a_i]⁻¹.
    for d in [0.1, 1.0, 1.686, 40.0] {
        let x = turnaround_radius(&Cosmology::eds(), d).unwrap();
        assert!((x * 5.0 / 3.0 * d - 1.0).abs() < ROUNDOFF, "d = {d}");
    }
}

#[test]
fn eds_turnaround_time_is_pi_over_two_times_the_seed_power() {
    // sec. spherical_collapse: t_ta H0 = (π/2)[(5/3)(δ̄_i/a_i)]^{-3/2} (eq:eq_of_motion_param2
    // at Θ = π); collapse (Θ = 2π) at twice that (eq:collapse_time).
    for d in [0.5, 1.68647, 10.0] {
        let orbit = ShellOrbit::new(&Cosmology::eds(), d).unwrap();
        let t_ta = PI / 2.0 * (5.0 / 3.0 * d).powf(-1.5);
        assert!((orbit.turnaround_time() / t_ta - 1.0).abs() < ROUNDOFF);
        assert!((orbit.collapse_time() / (2.0 * t_ta) - 1.0).abs() < ROUNDOFF);
        // Θ = π is the turn-around radius, Θ = 2π the centre (eq:eq_of_motion_param1).
        assert!((orbit.radius_at_angle(PI) / orbit.turnaround_radius() - 1.0).abs() < ROUNDOFF);
        assert!(orbit.radius_at_angle(2.0 * PI) < ROUNDOFF * orbit.turnaround_radius());
    }
}

#[test]
fn eds_seed_and_age() {
    // eq:collapse_time = eq:friedmann in E-dS: seed = (3/5)(3π/2)^{2/3}(1 + z_c), and
    // H0·t(a) = (2/3)a^{3/2}.
    let c = Cosmology::eds();
    for z in [0.0, 1.0, 6.0, 30.0] {
        let exact = 0.6 * (1.5 * PI).powf(2.0 / 3.0) * (1.0 + z);
        assert!((seed_exact(&c, z).unwrap() / exact - 1.0).abs() < EDS_SEED_TOL);
        let a = 1.0 / (1.0 + z);
        assert!((c.age(a).unwrap() / (2.0 / 3.0 * a.powf(1.5)) - 1.0).abs() < ROUNDOFF);
    }
    // The amplitude of eq:fitting_di_ai, 0.674588 = 1.68647/(5/2), is the E-dS δ_c.
    let delta_c = linear_collapse_threshold(&c, 0.0).unwrap();
    assert!((delta_c / 2.5 - 0.674588).abs() < 5e-7, "{delta_c}");
}

#[test]
fn critical_seed_is_the_double_root_of_eq_cubic_ta() {
    // eq:di_ai_cr: just above it eq:cubic_ta has a positive root, just below it has none.
    for (om, ol) in [(0.27, 0.73), (0.5, 0.7), (0.3, 0.0), (2.0, 0.0), (0.2, 0.5)] {
        let c = Cosmology::with_densities(om, ol).unwrap();
        let d_cr = critical_seed(&c);
        let margin = 1e-9 * d_cr.abs().max(1e-3);
        assert!(turnaround_radius(&c, d_cr + margin).is_ok(), "({om}, {ol})");
        assert!(matches!(
            turnaround_radius(&c, d_cr - margin),
            Err(CosmoError::NoTurnaround { .. })
        ));
    }
    // E-dS: every overdense shell collapses.
    assert_eq!(critical_seed(&Cosmology::eds()), 0.0);
}

#[test]
fn fitted_seed_agrees_with_the_exact_solve_once_its_sign_is_corrected() {
    // eq:fitting_di_ai, as corrected (−Ω_Λ(z_c), the CPT braces of App. B): the draft's
    // "~0.25% at z_c ≈ 0 for Ω_m = 0.27, Ω_Λ = 0.73, orders of magnitude better at higher z_c".
    let c = Cosmology::wmap7();
    let rel = |z: f64| (seed_fit(&c, z).unwrap() / seed_exact(&c, z).unwrap() - 1.0).abs();
    assert!(rel(0.0) < 2.5e-3);
    assert!(rel(10.0) < 2.5e-5);
    assert!(matches!(
        seed_fit(&Cosmology::with_densities(0.3, 0.6).unwrap(), 0.0),
        Err(CosmoError::FitNeedsFlat { .. })
    ));
}

#[test]
fn linear_collapse_threshold_in_wmap7() {
    // δ_c(z_c) = seed·D(a_c) → 1.68647 at high z_c and ≈ 1.6745 at z_c = 0 (issue 2), close to
    // Mo et al.'s 1.686 Ω_m(z_c)^0.0055 used for ν_th (App. B).
    let c = Cosmology::wmap7();
    assert!((linear_collapse_threshold(&c, 100.0).unwrap() - 1.68647).abs() < 5e-6);
    assert!((linear_collapse_threshold(&c, 0.0).unwrap() - 1.6745).abs() < 5e-5);
}

#[test]
fn cpt_growth_within_two_percent_in_the_paper_cosmology() {
    // App. B: the CPT fit is within ~2% of the exact growth for Ω_m > 0.1.
    let c = Cosmology::wmap7();
    for z in [0.0, 0.5, 1.0, 3.0, 10.0] {
        let exact = c.growth(1.0 / (1.0 + z)).unwrap();
        assert!(
            (c.growth_cpt(1.0 / (1.0 + z)).unwrap() / exact - 1.0).abs() < 0.02,
            "z = {z}"
        );
    }
}
