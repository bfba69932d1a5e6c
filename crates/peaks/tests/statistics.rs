//! Peak statistics: θ exact vs the BBKS fit, G and N_pk against the BBKS total peak density,
//! ν̄ ≥ ν_th, and reference values.

use peaks::{
    GrowthChoice, PeaksError, SpectralMoments, TabulatedSpectrum, g_function, peak_averages,
    peak_number_density, theta, theta_bbks_fit, threshold_height, total_peak_density,
};
use proptest::prelude::*;
use std::path::Path;

/// θ exact against 25-digit mpmath quadratures of the App. B integral ratio.
const THETA_REFERENCE_TOL: f64 = 1e-12;
/// BBKS quote their fit (eq. 6.14) as 1% accurate for 0.4 < γ < 0.7, 1 < γν < 3. Measured
/// against the exact ratio, that holds for γν ≤ 2 (max 0.78%) …
const BBKS_FIT_CLAIM: f64 = 0.01;
/// … but the corner γ → 0.4, γν → 3 reaches 2.58% (mpmath confirms both θ values).
const BBKS_FIT_MEASURED_MAX: f64 = 0.026;
/// ∫N_pk dν is exact in closed form (x marginal of the joint Gaussian is N(0,1)); our ν and
/// x quadratures reproduce the BBKS constant to this.
const TOTAL_DENSITY_TOL: f64 = 1e-10;

#[test]
fn theta_matches_mpmath_reference_values() {
    // (γ, γν, θ) from mpmath.quad at 25 digits; `stats(γ, γν)` in
    // scripts/peak_curvature_reference.py reproduces them (40 digits).
    let cases = [
        (0.38, 0.5, 1.887_155_819_144_752_8),
        (0.7, 6.0, 0.262_236_838_645_305_2),
        (0.5, -1.0, 2.734_462_567_226_086_5),
        (0.4, 3.0, 0.845_047_398_896_696_7),
        (0.55, 2.0, 1.022_241_162_793_569_2),
    ];
    for (g, y, want) in cases {
        let got = theta(y, g).unwrap();
        assert!(
            (got / want - 1.0).abs() < THETA_REFERENCE_TOL,
            "gamma {g}, gamma nu {y}: {got}"
        );
    }
}

#[test]
fn bbks_fit_inside_its_stated_range() {
    let mut worst_low: f64 = 0.0;
    let mut worst_all: f64 = 0.0;
    for gi in 0..=30 {
        let g = 0.4 + 0.3 * gi as f64 / 30.0;
        for yi in 0..=40 {
            let y = 1.0 + 2.0 * yi as f64 / 40.0;
            let dev = (theta_bbks_fit(y, g).unwrap() / theta(y, g).unwrap() - 1.0).abs();
            worst_all = worst_all.max(dev);
            if y <= 2.0 {
                worst_low = worst_low.max(dev);
            }
        }
    }
    println!(
        "BBKS theta fit: max |fit/exact - 1| = {worst_low} (gamma nu <= 2), {worst_all} (whole range)"
    );
    assert!(worst_low < BBKS_FIT_CLAIM, "{worst_low}");
    assert!(worst_all < BBKS_FIT_MEASURED_MAX, "{worst_all}");
}

/// Outside the fit's range it degrades (reported, not a claim): at γ = 0.7, γν = 6 it is 5%
/// low; both tend to the asymptote 3(1−γ²)/(γν) for γν → ∞ (the curvature weight f → x³).
#[test]
fn theta_outside_fit_range_and_asymptote() {
    let dev = theta_bbks_fit(6.0, 0.7).unwrap() / theta(6.0, 0.7).unwrap() - 1.0;
    assert!((dev + 0.050).abs() < 1e-3, "{dev}");
    for &g in &[0.3, 0.6, 0.9] {
        let y = 1e3;
        let asym = 3.0 * (1.0 - g * g) / y;
        assert!(
            (theta(y, g).unwrap() / asym - 1.0).abs() < 1e-5,
            "gamma {g}"
        );
        assert!((theta_bbks_fit(y, g).unwrap() / asym - 1.0).abs() < 1e-3);
    }
}

fn camb_moments(m_f: f64) -> peaks::SmoothedMoments {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/pk_wmap7_camb.dat");
    let t = TabulatedSpectrum::from_file(&path)
        .unwrap()
        .with_k_max(1e3)
        .unwrap();
    SpectralMoments::new(&t)
        .smoothed_mass(&cosmo::Cosmology::wmap7(), m_f)
        .unwrap()
}

/// BBKS eq. 4.11b: n_pk = (29 − 6√6)/(5^{3/2}·2·(2π)² r_*³) ≈ 0.016 r_*⁻³.
#[test]
fn integral_of_npk_is_the_bbks_total_density() {
    assert!(
        (total_peak_density(1.0) - 0.016_2).abs() < 1e-4,
        "≈ 0.016 r_*^-3"
    );
    for &m_f in &[1e6, 1e10, 1e14] {
        let m = camb_moments(m_f);
        // ν from −12 to 12 (the weight e^{−ν²/2} is < 1e-31 beyond), midpoint-free GL panels
        let n = 480;
        let (a, b) = (-12.0, 12.0);
        let h: f64 = (b - a) / n as f64;
        let gl = [
            (-0.577_350_269_189_625_8, 1.0),
            (0.577_350_269_189_625_8, 1.0),
        ];
        let mut sum = 0.0;
        for i in 0..n {
            let mid = a + h * (i as f64 + 0.5);
            for (x, w) in gl {
                sum += 0.5 * h * w * peak_number_density(&m, mid + 0.5 * h * x).unwrap();
            }
        }
        let want = total_peak_density(m.r_star);
        assert!(
            (sum / want - 1.0).abs() < TOTAL_DENSITY_TOL,
            "M_f {m_f:e}: {sum} vs {want}"
        );
    }
}

/// G(γ, y) → y³ − 3γ²y for y ≫ 1 (BBKS eq. A19's large-y limit: f → x³ − 3x, averaged over
/// x ~ N(y, 1−γ²)).
#[test]
fn g_function_large_argument_limit() {
    for &g in &[0.4, 0.7] {
        let y: f64 = 30.0;
        let want = y.powi(3) - 3.0 * g * g * y;
        assert!((g_function(g, y).unwrap() / want - 1.0).abs() < 1e-12);
    }
}

#[test]
fn averages_lie_above_threshold() {
    let c = cosmo::Cosmology::wmap7();
    for &(m_f, z) in &[
        (1e10, 0.0),
        (1e4, 5.0),
        (1e14, 1.0),
        (1e8, 10.0),
        (1e3, 10.0),
        (1e15, 0.0),
    ] {
        let m = camb_moments(m_f);
        let nu_th = threshold_height(&c, z, &m, GrowthChoice::CarrollPressTurner).unwrap();
        let a = peak_averages(&m, nu_th).unwrap();
        assert!(a.nu_mean >= nu_th, "{a:?}");
        assert!(a.nu_sigma > 0.0 && a.theta_sigma > 0.0 && a.theta_mean > 0.0);
        // σ_ν of a distribution truncated at ν_th is below the untruncated peak spread (~1).
        assert!(a.nu_sigma < 1.0, "{a:?}");
    }
}

/// ν_th = D(0)/D(z_c)·δ_c(z_c)/σ_0 (App. B) with the exact threshold δ_c, recomputed by hand.
#[test]
fn threshold_formula() {
    let c = cosmo::Cosmology::wmap7();
    let m = camb_moments(1e12);
    let z = 2.0;
    let delta_c = cosmo::linear_collapse_threshold(&c, z).unwrap();
    let want =
        c.growth_cpt(1.0).unwrap() / c.growth_cpt(1.0 / (1.0 + z)).unwrap() * delta_c / m.sigma0;
    let got = threshold_height(&c, z, &m, GrowthChoice::CarrollPressTurner).unwrap();
    assert!((got / want - 1.0).abs() < 1e-14);
    // CPT fit vs exact growth: the paper quotes the fit to ~2% for Ω_m > 0.1.
    let exact = threshold_height(&c, z, &m, GrowthChoice::Exact).unwrap();
    assert!((exact / got - 1.0).abs() < 0.02, "{exact} vs {got}");
}

/// Mo, van den Bosch & White's flat-universe fit 1.686 Ω_m(z)^0.0055 (the paper's App. B)
/// against the exact δ_c: within FLAT_FIT_TOL for flat ΛCDM, but not for an open universe
/// (Ω_m, Ω_Λ) = (0.3, 0), which is why ν_th uses the exact value.
#[test]
fn exact_threshold_vs_the_flat_fit() {
    /// The fit's accuracy in flat ΛCDM (measured 3e-4 at z = 0 for WMAP7).
    const FLAT_FIT_TOL: f64 = 1e-3;
    let fit = |c: &cosmo::Cosmology, z: f64| 1.686 * c.omega_m_at(z).powf(0.0055);
    let flat = cosmo::Cosmology::wmap7();
    for z in [0.0, 1.0, 3.0] {
        let exact = cosmo::linear_collapse_threshold(&flat, z).unwrap();
        let dev = fit(&flat, z) / exact - 1.0;
        assert!(dev.abs() < FLAT_FIT_TOL, "z = {z}: {dev}");
    }
    let open = cosmo::Cosmology::with_densities(0.3, 0.0).unwrap();
    let exact = cosmo::linear_collapse_threshold(&open, 0.0).unwrap();
    let dev = fit(&open, 0.0) / exact - 1.0;
    println!("open (0.3, 0): exact δ_c = {exact}, flat fit off by {dev}");
    assert!(dev.abs() > 0.01, "{dev}");
}

#[test]
fn bad_curvature_arguments_are_errors() {
    assert!(matches!(
        theta(1.0, 1.0),
        Err(PeaksError::InvalidParameter { name: "gamma", .. })
    ));
    assert!(matches!(
        theta(-20.0, 0.5),
        Err(PeaksError::InvalidParameter { .. })
    ));
    assert!(matches!(
        g_function(0.5, f64::NAN),
        Err(PeaksError::InvalidParameter { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// θ > 0 and decreasing in γν; the curvature mean γν + θ increases with ν.
    #[test]
    fn theta_positive_and_monotone(g in 0.05f64..0.95, y in -5.0f64..50.0) {
        let t0 = theta(y, g).unwrap();
        let t1 = theta(y + 0.1, g).unwrap();
        prop_assert!(t0 > 0.0);
        prop_assert!(t1 < t0);
        prop_assert!(y + 0.1 + t1 > y + t0);
    }

    /// 0 < γ < 1 and σ_0 decreasing in R_f for the CAMB spectrum (Cauchy–Schwarz; window).
    #[test]
    fn gamma_in_unit_interval_and_sigma0_decreasing(lg in 3.5f64..16.0) {
        let m = camb_moments(10f64.powf(lg));
        let m2 = camb_moments(10f64.powf(lg + 0.1));
        prop_assert!(m.gamma > 0.0 && m.gamma < 1.0);
        prop_assert!(m2.sigma0 < m.sigma0);
    }
}
