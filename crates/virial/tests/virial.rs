//! Tests of R_vir/R_ta, Δ_c, the top-hat reference values and the mass-function rescaling.

use cosmo::Cosmology;
use profiles::TurnaroundEnergies;
use proptest::prelude::*;
use std::f64::consts::PI;
use virial::{
    Overdensity, VirialEnergies, VirialError, delta_c, delta_c_bryan_norman, delta_c_top_hat,
    radius_ratio, radius_ratio_for_zeta, watson_rescaling,
};

/// 18π² and 1/2 are exact in E-dS; the seed solve and cubic are good to ~1e-14.
const EDS_TOP_HAT_TOL: f64 = 1e-12;
/// Bryan & Norman's fit is good to about 1% (their paper); the issue allows 1.2%.
const BRYAN_NORMAN_TOL: f64 = 0.012;

#[test]
fn eds_top_hat_is_eighteen_pi_squared() {
    // sec. eds_formulas: R_vir/R_ta = 1/2 and Δ_c = 18π² for a uniform sphere.
    let eds = Cosmology::eds();
    for z_c in [0.0, 1.0, 10.0] {
        let seed = cosmo::seed_exact(&eds, z_c).unwrap();
        let r = radius_ratio(
            &eds,
            seed,
            &TurnaroundEnergies::TOP_HAT,
            &VirialEnergies::TOP_HAT,
        )
        .unwrap();
        assert!((r - 0.5).abs() < EDS_TOP_HAT_TOL, "{r}");
        let d = delta_c(&eds, z_c, seed, r).unwrap();
        assert!((d / (18.0 * PI * PI) - 1.0).abs() < EDS_TOP_HAT_TOL, "{d}");
        let t = delta_c_top_hat(&eds, z_c).unwrap();
        assert!((t / (18.0 * PI * PI) - 1.0).abs() < EDS_TOP_HAT_TOL, "{t}");
    }
}

#[test]
fn eds_delta_c_matches_the_closed_form_of_eq_delta_c() {
    // eq:delta_c: Δ_c = 18π² ((𝒰_ta − 𝒦_ta)/𝒰_vir)³, an independent path from eq:cubic_gen
    // + eq:delta_c_gen through the seed and 𝔛_ta.
    let eds = Cosmology::eds();
    let seed = cosmo::seed_exact(&eds, 2.0).unwrap();
    let ta = TurnaroundEnergies {
        potential: 0.9,
        kinetic: 0.2,
        lambda_potential: 1.1,
    };
    let vir = VirialEnergies {
        potential: 1.4,
        lambda_potential: 0.5,
    };
    let r = radius_ratio(&eds, seed, &ta, &vir).unwrap();
    let d = delta_c(&eds, 2.0, seed, r).unwrap();
    let closed = 18.0 * PI * PI * ((0.9_f64 - 0.2) / 1.4).powi(3);
    assert!(
        (d / closed - 1.0).abs() < EDS_TOP_HAT_TOL,
        "{d} vs {closed}"
    );
}

#[test]
fn lcdm_top_hat_agrees_with_bryan_norman() {
    for omega_m in [0.1, 0.27] {
        let cosmo = Cosmology::with_densities(omega_m, 1.0 - omega_m).unwrap();
        let mut z = 0.0;
        while z <= 63.0 {
            let exact = delta_c_top_hat(&cosmo, z).unwrap();
            let fit = delta_c_bryan_norman(&cosmo, z).unwrap();
            assert!(
                (exact / fit - 1.0).abs() < BRYAN_NORMAN_TOL,
                "Ω_m {omega_m}, z {z}: {exact} vs {fit}"
            );
            z += if z < 3.0 { 0.25 } else { 4.0 };
        }
    }
}

#[test]
fn lcdm_top_hat_today_and_at_high_redshift() {
    let cosmo = Cosmology::wmap7();
    let today = delta_c_top_hat(&cosmo, 0.0).unwrap();
    println!("top-hat Δ_c(z_c = 0), (0.27, 0.73): {today:.6}");
    // "≈ 100 today" (introduction; sec. results_gen).
    assert!((today - 100.0).abs() < 3.0, "{today}");
    // → 18π² as Ω_m(z) → 1: the correction is O(Ω_Λ(z)) ~ 3e-8 at z = 1000.
    let early = delta_c_top_hat(&cosmo, 1000.0).unwrap();
    assert!((early / (18.0 * PI * PI) - 1.0).abs() < 1e-6, "{early}");
}

#[test]
fn no_virial_root_is_an_error() {
    // A sphere with more kinetic than potential energy at turn-around is unbound.
    let ta = TurnaroundEnergies {
        potential: 0.5,
        kinetic: 0.7,
        lambda_potential: 1.0,
    };
    assert!(matches!(
        radius_ratio_for_zeta(0.0, &ta, &VirialEnergies::TOP_HAT),
        Err(VirialError::NoVirialRoot { .. })
    ));
    assert!(matches!(
        radius_ratio_for_zeta(0.4, &ta, &VirialEnergies::TOP_HAT),
        Err(VirialError::NoVirialRoot { .. })
    ));
}

#[test]
fn overdensity_conversions_use_omega_m_of_z() {
    let cosmo = Cosmology::wmap7();
    let d = Overdensity::Critical(100.0);
    let mean = d.mean(&cosmo, 0.0);
    assert!((mean - 100.0 / 0.27).abs() < 1e-9);
    assert!((Overdensity::Mean(mean).critical(&cosmo, 0.0) - 100.0).abs() < 1e-9);
}

#[test]
fn watson_rescaling_is_one_at_178_mean() {
    // Γ(178, σ, z) = 1 by construction (Watson et al. 2013, eq. 13).
    let cosmo = Cosmology::wmap7();
    for sigma in [0.3, 1.0, 3.0] {
        let g = watson_rescaling(&cosmo, Overdensity::Mean(178.0), sigma, 0.5).unwrap();
        assert!((g - 1.0).abs() < 1e-15);
    }
    // A lower threshold admits more haloes, most at small σ (high mass): fig:mass_func.
    let low = Overdensity::Mean(60.0);
    let rare = watson_rescaling(&cosmo, low, 0.5, 0.0).unwrap();
    let common = watson_rescaling(&cosmo, low, 2.0, 0.0).unwrap();
    assert!(rare > common && common > 1.0, "{rare} {common}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn radius_ratio_solves_the_cubic(
        u in 0.3f64..1.5, k in 0.0f64..0.2, ul in 0.5f64..1.5,
        zeta in 0.0f64..0.5, uv in 0.3f64..2.0, ulv in 0.2f64..1.5,
    ) {
        let ta = TurnaroundEnergies { potential: u, kinetic: k, lambda_potential: ul };
        let vir = VirialEnergies { potential: uv, lambda_potential: ulv };
        // eq:cubic_gen has a positive root iff its minimum on ρ > 0 is not above zero: with
        // b > 0, f(ρ) = 4ζ𝒰_vir^Λρ³ − 2bρ + 𝒰_vir is least at ρ_m = √(b/(6ζ𝒰_vir^Λ)), where
        // f = 𝒰_vir − (4/3)bρ_m (for ζ = 0 it is linear with root 𝒰_vir/(2b)).
        let b = u - k + zeta * ul;
        let exists = b > 0.0 && (zeta == 0.0 || uv <= 4.0 / 3.0 * b * (b / (6.0 * zeta * ulv)).sqrt());
        let result = radius_ratio_for_zeta(zeta, &ta, &vir);
        prop_assert_eq!(result.is_ok(), exists, "{:?}", result);
        if let Ok(r) = result {
            let residual = 4.0 * zeta * ulv * r.powi(3) - 2.0 * b * r + uv;
            prop_assert!(residual.abs() < 1e-12 * (uv + 2.0 * b * r));
            prop_assert!(r > 0.0);
            // The smallest root is above the E-dS value ρ = 𝒰_vir/(2b): Λ opposes binding.
            prop_assert!(r >= uv / (2.0 * b) * (1.0 - 1e-12));
        } else {
            let no_root = matches!(result, Err(VirialError::NoVirialRoot { .. }));
            prop_assert!(no_root, "{:?}", result);
        }
    }
}

#[test]
fn redshifts_without_a_collapse_are_errors() {
    // z_c ≤ −1 is no time at all; NaN is not a redshift: both are typed errors, never NaN.
    let cosmo = Cosmology::wmap7();
    for z_c in [-1.0, -2.0, f64::NAN] {
        assert!(delta_c_top_hat(&cosmo, z_c).is_err(), "z_c = {z_c}");
    }
    let seed = cosmo::seed_exact(&cosmo, 0.0).unwrap();
    assert!(matches!(
        delta_c(&cosmo, f64::NAN, seed, 0.5),
        Err(VirialError::InvalidArgument { name: "z_c", .. })
    ));
    assert!(matches!(
        delta_c(&cosmo, 0.0, seed, -0.5),
        Err(VirialError::InvalidArgument {
            name: "radius_ratio",
            ..
        })
    ));
}

/// What is physical at high concentration (issue 12): NFW at c = 30 virializes beyond its
/// turn-around radius (R_vir/R_ta > 1) and is still a dense halo; Einasto α = 1 at c = 1000
/// would balance at R_vir/R_ta ≈ 245, no denser than the background, and is refused.
#[test]
fn concentrated_final_profiles_beyond_turnaround_and_not_halos() {
    let cosmo = Cosmology::wmap7();
    let seed = cosmo::seed_exact(&cosmo, 0.0).unwrap();
    let nfw = VirialEnergies::of(&profiles::Nfw::new(30.0).unwrap());
    let ratio = radius_ratio(&cosmo, seed, &TurnaroundEnergies::TOP_HAT, &nfw).unwrap();
    assert!(ratio > 1.0, "{ratio}");
    let d = delta_c(&cosmo, 0.0, seed, ratio).unwrap();
    assert!(d > cosmo.omega_m_at(0.0), "{d}");
    let einasto = VirialEnergies::of(&profiles::Einasto::new(1.0, 1000.0).unwrap());
    let ratio = radius_ratio(&cosmo, seed, &TurnaroundEnergies::TOP_HAT, &einasto).unwrap();
    // Δ_c = (a_c/(𝔛_ta ρ))³ Ω_m(z_c) (eq:delta_c_gen) falls below Ω_m(z_c) once ρ > 1/𝔛_ta.
    let x_ta = cosmo::turnaround_radius(&cosmo, seed).unwrap();
    assert!(ratio * x_ta > 1.0, "{ratio}");
    assert!(matches!(
        delta_c(&cosmo, 0.0, seed, ratio),
        Err(VirialError::NotOverdense { .. })
    ));
}
