//! Realistic halos (issue 19): the self-consistent concentration against an independent NFW
//! conversion, and the model's domain against the issue's scan with the shell code.

use deltac::{
    Concentration, ConcentrationModel, Cosmology, CosmologyParams, Error, Evaluator, Field,
    HaloError, HaloRequest, MassDefinition,
};

/// NFW μ(x) = ln(1 + x) − x/(1 + x), written here again on purpose (an independent path).
fn mu(x: f64) -> f64 {
    x.ln_1p() - x / (1.0 + x)
}

/// The x = r/r_s inside which an NFW halo of concentration c has `ratio` times its mean
/// density inside c, by plain bisection in ln x (μ(x)/x³ falls monotonically).
fn x_at_density_ratio(c: f64, ratio: f64) -> f64 {
    let target = ratio * mu(c) / c.powi(3);
    let (mut lo, mut hi) = ((1e-6f64).ln(), (1e6f64).ln());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mu(mid.exp()) / mid.exp().powi(3) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// The halo's own (M, c, Δ_c), converted to 200c by the bisection above, has the relation's
/// c_200c at its M_200c to 1e-9 (Brent solves c to the last bits; the relation's own
/// evaluation noise is ~1e-12), for both relations, in Planck 2018, where the halo exists.
#[test]
fn the_self_consistent_concentration_survives_an_independent_conversion() {
    let cosmo = Cosmology::planck18();
    let eval = Evaluator::new();
    let spectrum = peaks::EisensteinHu::new(&cosmo, peaks::EhForm::Wiggles).unwrap();
    for model in [ConcentrationModel::Diemer19, ConcentrationModel::Duffy08] {
        for (mass, z) in [(1e15, 0.0), (1e14, 0.0), (1e12, 2.0), (1e10, 4.0)] {
            let request = HaloRequest {
                concentration: Concentration::Model(model),
                ..HaloRequest::new(mass, z)
            };
            let halo = eval.realistic_halo(&cosmo, &request).unwrap();
            let x = x_at_density_ratio(halo.concentration, 200.0 / halo.delta_c.critical);
            let m200 = mass * mu(x) / mu(halo.concentration);
            assert!(
                (x / halo.concentration_200c - 1.0).abs() < 1e-12,
                "{model:?} {mass:e} {z}"
            );
            assert!((m200 / halo.mass_200c_msun_h - 1.0).abs() < 1e-12);
            let relation = virial::concentration(
                model,
                &cosmo,
                &spectrum,
                m200,
                z,
                MassDefinition::Critical(200.0),
            )
            .unwrap();
            assert!(
                (x / relation - 1.0).abs() < 1e-9,
                "{model:?}, M = {mass:e}, z = {z}: c_200c {x} against the relation's {relation}"
            );
            // A fixed c gives the same halo back.
            let fixed = HaloRequest {
                concentration: Concentration::Fixed(halo.concentration),
                ..request
            };
            assert_eq!(eval.realistic_halo(&cosmo, &fixed).unwrap(), halo);
        }
    }
}

/// The issue's scan (shell code, 2000 shells, M_f/M = 10⁻⁵, Colossus's diemer19, (Ω_m, σ8,
/// n_s, h) = (0.33, 0.78, 0.95, 0.71); Ω_b not stated, 0.045 here) at z = 0: 10¹⁵ M_⊙/h at
/// c ≈ 7.2, Δ_c ≈ 46, R_vir/R_ta ≈ 0.64; 10¹² at c ≈ 46, Δ_c ≈ 2.8, R_vir/R_ta ≈ 1.65; no
/// root below c = 100 for ≤ 10¹¹. Measured with the identity: c = 7.147, Δ_c = 46.93,
/// R_vir/R_ta = 0.637 and c = 48.05, Δ_c = 2.52, R_vir/R_ta = 1.69. The tolerances (5 %,
/// 15 % for the flat 10¹² root, whose Δ_c varies fast with c) cover the shell code's
/// resolution, the unstated Ω_b and the growth choice.
#[test]
fn the_domain_matches_the_issue_scan() {
    let params = CosmologyParams {
        omega_m: 0.33,
        omega_lambda: 0.67,
        h: 0.71,
        omega_b: 0.045,
        sigma8: 0.78,
        n_s: 0.95,
    };
    let cosmo = Cosmology::new(params).unwrap();
    let eval = Evaluator::new();
    let near = |got: f64, want: f64, tol: f64| (got / want - 1.0).abs() < tol;
    let heavy = eval
        .realistic_halo(&cosmo, &HaloRequest::new(1e15, 0.0))
        .unwrap();
    assert!(heavy.inside_turnaround, "{heavy:?}");
    assert!(near(heavy.concentration, 7.2, 0.05) && near(heavy.delta_c.critical, 46.0, 0.05));
    assert!(near(heavy.radius_ratio, 0.64, 0.05), "{heavy:?}");
    let request = HaloRequest::new(1e12, 0.0);
    let light = eval.realistic_halo(&cosmo, &request).unwrap();
    assert!(!light.inside_turnaround, "{light:?}");
    assert!(near(light.concentration, 46.0, 0.15) && near(light.delta_c.critical, 2.8, 0.15));
    assert!(near(light.radius_ratio, 1.65, 0.05), "{light:?}");
    let refused = light.require_inside_turnaround(&request).unwrap_err();
    assert!(
        matches!(refused, Error::Halo(HaloError::OutsideTurnaround { .. })),
        "{refused}"
    );
    assert!(
        refused
            .to_string()
            .contains("beyond its turn-around radius"),
        "{refused}"
    );
    for mass in [1e9, 1e11] {
        let e = eval
            .realistic_halo(&cosmo, &HaloRequest::new(mass, 0.0))
            .unwrap_err();
        assert!(
            matches!(
                e,
                Error::Halo(HaloError::NoConcentration { tried: 100.0, .. })
            ),
            "{e}"
        );
    }
}

#[test]
fn bad_halo_inputs_are_named() {
    let eval = Evaluator::new();
    let cosmo = Cosmology::planck18();
    let e = eval
        .realistic_halo(&cosmo, &HaloRequest::new(-1.0, 0.0))
        .unwrap_err();
    assert!(
        matches!(&e, Error::Invalid { field: Field::Mass, value, .. } if value == "-1"),
        "{e}"
    );
    assert_eq!(e.to_string(), "initial.mass_msun_h = -1: allowed M > 0");
    let fixed = HaloRequest {
        concentration: Concentration::Fixed(0.0),
        ..HaloRequest::new(1e12, 0.0)
    };
    let e = eval.realistic_halo(&cosmo, &fixed).unwrap_err();
    assert_eq!(
        e.to_string(),
        "final.concentration = 0: allowed 0 < c ≤ 100 (simulated halos: 3–30)"
    );
}
