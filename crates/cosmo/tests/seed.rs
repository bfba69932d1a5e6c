//! The seed δ̄_i(R_i)/a_i(z_c): exact solve (eq:collapse_time = eq:friedmann) against closed
//! forms and a brute-force solve written here; the fit eq:fitting_di_ai; δ_c(z_c).

use std::f64::consts::PI;

use cosmo::{
    CosmoError, Cosmology, critical_seed, linear_collapse_threshold, seed_exact, seed_fit,
};
use numerics as cubic;
use proptest::prelude::*;

/// The requirement for the E-dS seed.
const EDS_SEED_TOL: f64 = 1e-10;
/// Closed forms for Λ = 0 universes: both sides of the solve to ~1e-15; the seed inherits it
/// times the condition number d ln d / d ln t_c = 2/3 plus the age inversion.
const CLOSED_FORM_TOL: f64 = 1e-12;
/// Brute-force tanh-sinh + bisection reference (~1e-14 per integral).
const BRUTE_FORCE_TOL: f64 = 1e-11;

#[test]
fn eds_seed_is_the_classic_value() {
    // (3/5)(3π/2)^{2/3}(1 + z_c): eq:eq_of_motion_param2 at Θ = 2π equated with (2/3)a_c^{3/2}.
    let c = Cosmology::eds();
    for z in [0.0, 0.5, 1.0, 3.0, 10.0, 100.0, 1e4] {
        let exact = 0.6 * (1.5 * PI).powf(2.0 / 3.0) * (1.0 + z);
        let s = seed_exact(&c, z).unwrap();
        assert!(
            (s / exact - 1.0).abs() < EDS_SEED_TOL,
            "z = {z}: {s} vs {exact}"
        );
    }
}

/// For Ω_Λ = 0 the shell obeys (d𝔵/dt)² = Ω_m/𝔵 − |c| (c = Ω_k − 5dΩ_m/3), a cycloid with
/// H0·t_c = πΩ_m/|c|^{3/2}; so d = 3(Ω_k + (πΩ_m/t_c)^{2/3})/(5Ω_m).
fn seed_for_matter_only(om: f64, t_c: f64) -> f64 {
    let ok = 1.0 - om;
    3.0 * (ok + (PI * om / t_c).powf(2.0 / 3.0)) / (5.0 * om)
}

#[test]
fn open_matter_only_seed_matches_the_cycloid_and_hyperbolic_age() {
    // Ω_m = 0.3, Ω_Λ = 0: age from a = Ω_m(cosh η − 1)/(2(1−Ω_m)),
    // H0·t = Ω_m(sinh η − η)/(2(1−Ω_m)^{3/2}).
    let om = 0.3;
    let c = Cosmology::with_densities(om, 0.0).unwrap();
    for z in [0.0, 1.0, 5.0] {
        let a = 1.0 / (1.0 + z);
        let eta: f64 = (1.0 + 2.0 * (1.0 - om) * a / om).acosh();
        let t_c = om / (2.0 * (1.0 - om).powf(1.5)) * (eta.sinh() - eta);
        let exact = seed_for_matter_only(om, t_c);
        let s = seed_exact(&c, z).unwrap();
        assert!(
            (s / exact - 1.0).abs() < CLOSED_FORM_TOL,
            "z = {z}: {s} vs {exact}"
        );
    }
}

#[test]
fn closed_matter_only_seed_matches_the_cycloid() {
    // Ω_m = 2, Ω_Λ = 0: a = (1 − cos θ)·Ω_m/(2(Ω_m − 1)), H0·t = Ω_m(θ − sin θ)/(2(Ω_m−1)^{3/2}).
    let om = 2.0;
    let c = Cosmology::with_densities(om, 0.0).unwrap();
    for z in [0.0, 1.0, 5.0] {
        let a = 1.0 / (1.0 + z);
        let theta: f64 = (1.0 - 2.0 * (om - 1.0) * a / om).acos();
        let t_c = om / (2.0 * (om - 1.0).powf(1.5)) * (theta - theta.sin());
        let exact = seed_for_matter_only(om, t_c);
        let s = seed_exact(&c, z).unwrap();
        assert!(
            (s / exact - 1.0).abs() < CLOSED_FORM_TOL,
            "z = {z}: {s} vs {exact}"
        );
    }
    // z_c = −0.6 needs a_c = 2.5 beyond the recollapse at a_max = 2.
    assert!(matches!(
        seed_exact(&c, -0.6),
        Err(CosmoError::NotExpanding { .. })
    ));
}

/// The seed by bisection on tanh-sinh integrals of the printed integrands of eq:def_I and
/// eq:friedmann (with the end-point substitutions λ = v², λ = X − w², a = s²).
fn seed_brute_force(c: &Cosmology, z: f64) -> f64 {
    let (om, ol, ok) = (c.omega_m(), c.omega_lambda(), c.omega_k());
    let ts = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
        quadrature::double_exponential::integrate(f, a, b, 1e-15).integral
    };
    let a_c = 1.0 / (1.0 + z);
    let t_c = ts(
        &|s: f64| 2.0 * s * s / (om + ok * s * s + ol * s.powi(6)).sqrt(),
        0.0,
        a_c.sqrt(),
    );
    let collapse_time = |d: f64| {
        let a1 = ok - 5.0 / 3.0 * d * om;
        let x = cubic::smallest_positive_root(ol, 0.0, a1, om)?;
        let dp = 3.0 * ol * x * x + a1;
        let near_zero = |v: f64| 2.0 * v * v / (om + a1 * v * v + ol * v.powi(6)).sqrt();
        let near_root = |w: f64| {
            let w2 = w * w;
            2.0 * (x - w2).sqrt() / (-dp + 3.0 * ol * x * w2 - ol * w2 * w2).sqrt()
        };
        let half = (0.5 * x).sqrt();
        Some(2.0 * (ts(&near_zero, 0.0, half) + ts(&near_root, 0.0, half)))
    };
    let (mut lo, mut hi) = (critical_seed(c) + 1e-6, 100.0 * (1.0 + z));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        match collapse_time(mid) {
            Some(t) if t < t_c => hi = mid,
            _ => lo = mid,
        }
        if hi - lo < 1e-16 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn curved_lambda_seeds_match_the_brute_force_solve() {
    // Closed with Λ (Ω_k = −0.2), open with Λ (Ω_k = +0.3), flat WMAP7.
    for (om, ol) in [(0.5, 0.7), (0.2, 0.5), (0.27, 0.73)] {
        let c = Cosmology::with_densities(om, ol).unwrap();
        for z in [0.0, 0.5, 2.0] {
            let s = seed_exact(&c, z).unwrap();
            let reference = seed_brute_force(&c, z);
            assert!(
                (s / reference - 1.0).abs() < BRUTE_FORCE_TOL,
                "({om}, {ol}) z {z}: {s} vs {reference}"
            );
        }
    }
}

#[test]
fn seed_is_continuous_through_flatness() {
    // Ω_m = 0.3 + ε, Ω_Λ = 0.7 (Ω_k = −ε): the central slopes at ε = 1e-3 and 1e-5 agree to
    // O(ε²), and seed(±1e-7) lies on the line through seed(0) (remainder ~1e-14).
    let seed =
        |eps: f64| seed_exact(&Cosmology::with_densities(0.3 + eps, 0.7).unwrap(), 0.5).unwrap();
    let s0 = seed(0.0);
    let slope = |eps: f64| (seed(eps) - seed(-eps)) / (2.0 * eps);
    let (s3, s5) = (slope(1e-3), slope(1e-5));
    assert!((s3 - s5).abs() < 1e-5 * s5.abs(), "slopes {s3} vs {s5}");
    for eps in [1e-7, -1e-7] {
        let off_line = seed(eps) - s0 - s5 * eps;
        assert!(off_line.abs() < 1e-12 * s0, "ε = {eps}: {off_line}");
    }
    // The flat fit applies only at ε = 0.
    let curved = Cosmology::with_densities(0.3 + 1e-3, 0.7).unwrap();
    assert!(matches!(
        seed_fit(&curved, 0.5),
        Err(CosmoError::FitNeedsFlat { .. })
    ));
}

#[test]
fn linear_threshold_tends_to_the_eds_value() {
    // δ_c = seed·D(a_c) → (3/5)(3π/2)^{2/3} = 1.68647 as Ω_m(z_c) → 1 (issue 2), and 1.6745 at
    // z_c = 0 for (0.27, 0.73) (quoted to 4 decimals: half a unit is 5e-5).
    let c = Cosmology::wmap7();
    let eds = 0.6 * (1.5 * PI).powf(2.0 / 3.0);
    let high = linear_collapse_threshold(&c, 200.0).unwrap();
    // At z_c = 200, Ω_Λ(z_c) ~ 3e-7 shifts δ_c by ~1e-7 relative (δ_c ∝ Ω_m^0.0055).
    assert!((high / eds - 1.0).abs() < 1e-6, "{high}");
    assert!((eds - 1.68647).abs() < 5e-6);
    let today = linear_collapse_threshold(&c, 0.0).unwrap();
    assert!((today - 1.6745).abs() < 5e-5, "{today}");
    // Mo et al.'s 1.686 Ω_m(z_c)^0.0055, the fit's ingredient, agrees to its quoted ~0.1%.
    let mo = eds * c.omega_m_at(0.0).powf(0.0055);
    assert!((today / mo - 1.0).abs() < 1e-3);
}

#[test]
fn corrected_fit_reproduces_the_claimed_accuracy_and_the_printed_one_does_not() {
    // eq:fitting_di_ai corrected (−Ω_Λ(z_c), as in App. B's CPT braces) is within the draft's
    // ~0.25% at z_c ≈ 0 for (0.27, 0.73), and orders of magnitude better at high z_c.
    const DRAFT_CLAIM: f64 = 0.0025;
    let c = Cosmology::wmap7();
    let rel = |z: f64| seed_fit(&c, z).unwrap() / seed_exact(&c, z).unwrap() - 1.0;
    assert!(rel(0.0).abs() < DRAFT_CLAIM, "{}", rel(0.0));
    assert!(rel(10.0).abs() < DRAFT_CLAIM / 100.0, "{}", rel(10.0));
    // The printed form (+Ω_Λ(z_c)) misses by a factor 2.6 at z_c = 0.
    let (om, ol) = (c.omega_m_at(0.0), c.omega_lambda_at(0.0));
    let printed = 0.674588 / om.powf(0.9945)
        * (om.powf(4.0 / 7.0) + ol + (1.0 + om / 2.0) * (1.0 + ol / 70.0));
    assert!(printed / seed_exact(&c, 0.0).unwrap() > 2.0);
}

#[test]
fn bad_redshifts_are_named() {
    let c = Cosmology::wmap7();
    for z in [-1.0, -3.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            seed_exact(&c, z),
            Err(CosmoError::InvalidParameter { name: "z_c", .. })
        ));
        assert!(matches!(
            seed_fit(&c, z),
            Err(CosmoError::InvalidParameter { name: "z_c", .. })
        ));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn seed_increases_with_collapse_redshift(om in 0.1..1.0f64, ol in 0.0..0.9f64,
                                             z1 in 0.0..20.0f64, dz in 1e-3..5.0f64) {
        // Earlier collapse needs a larger seed (t_TA decreases with d, sec. spherical_collapse).
        let built = Cosmology::with_densities(om, ol);
        prop_assume!(built.is_ok(), "no such universe: {:?}", built);
        let c = built.unwrap();
        let s1 = seed_exact(&c, z1).unwrap();
        let s2 = seed_exact(&c, z1 + dz).unwrap();
        prop_assert!(s2 > s1, "{s1} at {z1} vs {s2} at {}", z1 + dz);
        prop_assert!(s1 > critical_seed(&c));
    }
}

#[test]
fn seed_approaches_the_critical_seed_for_collapse_in_the_far_future() {
    // With Λ the collapse time diverges at the critical seed (eq:di_ai_cr), so as z_c → −1
    // (a_c → ∞) the seed decreases towards it from above, never below.
    let c = Cosmology::wmap7();
    let d_cr = critical_seed(&c);
    let mut previous = seed_exact(&c, 0.0).unwrap();
    for z in [-0.5, -0.9, -0.99, -0.999] {
        let s = seed_exact(&c, z).unwrap();
        assert!(s < previous && s > d_cr, "z = {z}: {s}");
        previous = s;
    }
    assert!((previous / d_cr - 1.0) < 1e-3, "{previous} vs {d_cr}");
}
