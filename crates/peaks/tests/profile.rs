//! The peak profile and the ν solve: round trip to the seed, interpolant against direct sums,
//! the local/volume-averaged relation, and the properties of the cases the paper shows.

use peaks::{
    GrowthChoice, LagrangianRadius, PeakProfile, PeakRequest, PeakSolver, PeaksError, SeedChoice,
    SolveOptions, SpectralMoments, TabulatedSpectrum,
};
use profiles::InitialProfile;
use proptest::prelude::*;
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// The round trip: δ̄_i(R_i)/a_i of the solved profile equals the seed.
const ROUND_TRIP_TOL: f64 = 1e-10;
/// Cubic-Hermite interpolant with exact node derivatives, spacing 0.01 in u = ln(1 + x/x_s):
/// measured ≤ 7e-9 relative for shape, ≤ 7.3e-8 of the central ratio for local_shape
/// (worst case z_c = 10, M = 1e9, M_f/M = 1e-6).
const INTERPOLANT_TOL: f64 = 1e-7;
/// depth = x²·(interpolated depth/x²): full relative precision to x = 0, measured ≤ 3e-9.
const DEPTH_TOL: f64 = 1e-8;
/// δ(0) = νσ_0 exactly by the algebra of A and B (eq:gauss_field_density at r = 0); the
/// kernel reproduces it to rounding of its sums.
const CENTRE_TOL: f64 = 1e-10;

fn solver(options: SolveOptions) -> PeakSolver {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/pk_wmap7_camb.dat");
    let t = TabulatedSpectrum::from_file(&path)
        .unwrap()
        .with_k_max(1e3)
        .unwrap();
    PeakSolver::new(cosmo::Cosmology::wmap7(), Arc::new(t), options)
}

fn paper_solver() -> &'static PeakSolver {
    static S: OnceLock<PeakSolver> = OnceLock::new();
    S.get_or_init(|| solver(SolveOptions::paper()))
}

#[test]
fn nu_solve_round_trips_to_the_seed() {
    let options = [
        SolveOptions::paper(),
        SolveOptions {
            seed: SeedChoice::Exact,
            growth: GrowthChoice::Exact,
            ..Default::default()
        },
        SolveOptions {
            lagrangian: LagrangianRadius::WithOverdensity {
                initial_scale_factor: 1e-3,
            },
            ..Default::default()
        },
    ];
    for opt in options {
        let s = solver(opt);
        for &(z, m, ratio) in &[
            (0.0, 1e15, 1e-5),
            (5.0, 1e9, 1e-4),
            (10.0, 1e11, 1e-6),
            (1.0, 1e13, 1e-5),
        ] {
            let sol = s.solve(&PeakRequest::with_ratio(z, m, ratio)).unwrap();
            let seed = opt.seed.seed(&cosmo::Cosmology::wmap7(), z).unwrap();
            assert_eq!(sol.seed, seed);
            assert!(
                (sol.implied_seed() / seed - 1.0).abs() < ROUND_TRIP_TOL,
                "{opt:?} z {z} M {m:e}: {} vs {seed}",
                sol.implied_seed()
            );
            assert!((sol.profile.shape(1.0) - 1.0).abs() < 1e-14);
        }
    }
}

/// The (1 + δ̄_i) option shrinks R_i by (1 + seed·a_i)^{-1/3}; the paper's default does not.
#[test]
fn lagrangian_radius_options() {
    let c = cosmo::Cosmology::wmap7();
    let plain = paper_solver().lagrangian_radius(1e12, 2.0).unwrap();
    assert!((plain / peaks::top_hat_radius(&c, 1e12).unwrap() - 1.0).abs() < 1e-15);
    // paper: M ≅ 1.16e12 Ω_m R³ M_⊙/h
    // (4π/3)·2.77536627e11 = 1.1626e12: the paper's 1.16e12 is rounded (0.22%)
    assert!((1e12 / (1.16e12 * 0.27 * plain.powi(3)) - 1.0).abs() < 3e-3);
    let s = solver(SolveOptions {
        lagrangian: LagrangianRadius::WithOverdensity {
            initial_scale_factor: 0.01,
        },
        ..Default::default()
    });
    let r = s.lagrangian_radius(1e12, 2.0).unwrap();
    assert!((r / plain - 1.02f64.powf(-1.0 / 3.0)).abs() < 1e-14);
}

#[test]
fn interpolant_matches_direct_sums() {
    for &(z, m, ratio) in &[
        (0.0, 1e15, 1e-6),
        (0.0, 1e9, 1e-4),
        (10.0, 1e9, 1e-6),
        (3.0, 1e11, 1e-5),
    ] {
        let p = paper_solver()
            .solve(&PeakRequest::with_ratio(z, m, ratio))
            .unwrap()
            .profile;
        let (mut es, mut el, mut ed) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..=3000 {
            let x = (i as f64 / 3000.0).powi(3);
            let (s, l, d) = (p.shape(x), p.local_shape(x), p.depth(x));
            assert!(s.is_finite() && l.is_finite() && d.is_finite(), "x = {x}");
            es = es.max((s / p.shape_direct(x) - 1.0).abs());
            el = el.max((l - p.local_shape_direct(x)).abs() / p.central_ratio());
            let dd = p.depth_direct(x);
            if dd > 0.0 {
                ed = ed.max((d / dd - 1.0).abs());
            }
        }
        println!(
            "z {z} M {m:e} Mf/M {ratio:e}: interpolant errors shape {es:.2e} local {el:.2e} depth {ed:.2e}"
        );
        assert!(
            es < INTERPOLANT_TOL && el < INTERPOLANT_TOL,
            "shape {es}, local {el}"
        );
        assert!(ed < DEPTH_TOL, "depth {ed}");
        // depth and shape are two independent sums: shape + depth = central ratio
        for &x in &[0.0, 0.01, 0.5, 1.0] {
            assert!(
                (p.shape_direct(x) + p.depth_direct(x) - p.central_ratio()).abs()
                    < 1e-12 * p.central_ratio()
            );
        }
    }
}

/// δ = δ̄ + (x/3) dδ̄/dx (eq:vol_avg), with the derivative by central differences of the
/// direct volume-averaged sum: an independent path to eq:gauss_field_density.
#[test]
fn local_profile_is_the_derivative_of_the_average() {
    let p = paper_solver()
        .solve(&PeakRequest::with_ratio(1.0, 1e13, 1e-5))
        .unwrap()
        .profile;
    for &x in &[0.02, 0.1, 0.4, 0.9] {
        let h = 1e-5;
        let d = (p.shape_direct(x + h) - p.shape_direct(x - h)) / (2.0 * h);
        let want = p.shape_direct(x) + x / 3.0 * d;
        assert!(
            (p.local_shape_direct(x) - want).abs() < 1e-7 * p.central_ratio(),
            "x = {x}"
        );
    }
    assert!((p.local_shape(0.0) - p.central_ratio()).abs() < 1e-12 * p.central_ratio());
}

#[test]
fn centre_is_nu_sigma0() {
    let s = paper_solver()
        .solve(&PeakRequest::with_ratio(2.0, 1e11, 1e-4))
        .unwrap();
    let want = s.nu * s.moments().sigma0;
    assert!((s.profile.central_overdensity() / want - 1.0).abs() < CENTRE_TOL);
    // A profile built directly from ν reproduces the solver's.
    let direct = PeakProfile::new(
        paper_solver().spectrum(),
        s.moments(),
        s.lagrangian_radius,
        s.nu,
    )
    .unwrap();
    assert!((direct.central_ratio() / s.profile.central_ratio() - 1.0).abs() < 1e-13);
    assert_eq!(direct.theta(), s.theta);
}

/// The paper's Fig. density_profiles_gen: these profiles' centres far exceed the no-crossing
/// limit ≈ 1.48 (so they go to the shell code).
#[test]
fn central_ratios_exceed_the_no_crossing_limit() {
    for &(z, m, ratio) in &[(0.0, 1e15, 1e-4), (0.0, 1e11, 1e-6), (10.0, 1e9, 1e-6)] {
        let p = paper_solver()
            .solve(&PeakRequest::with_ratio(z, m, ratio))
            .unwrap()
            .profile;
        assert!(p.central_ratio() > 1.48, "{}", p.central_ratio());
    }
}

#[test]
fn bad_requests_are_errors() {
    let s = paper_solver();
    assert!(matches!(
        s.solve(&PeakRequest {
            z_c: 0.0,
            mass_msun_h: 1e12,
            smoothing_mass_msun_h: 1e-4
        }),
        Err(PeaksError::MassOutOfRange {
            what: "smoothing mass M_f",
            ..
        })
    ));
    assert!(matches!(
        s.solve(&PeakRequest {
            z_c: 0.0,
            mass_msun_h: 1e30,
            smoothing_mass_msun_h: 1e10
        }),
        Err(PeaksError::MassOutOfRange {
            what: "halo mass M",
            ..
        })
    ));
    assert!(matches!(
        s.solve(&PeakRequest {
            z_c: 0.0,
            mass_msun_h: f64::NAN,
            smoothing_mass_msun_h: 1e10
        }),
        Err(PeaksError::InvalidParameter { .. })
    ));
    let m = SpectralMoments::new(s.spectrum()).smoothed(0.1).unwrap();
    assert!(PeakProfile::new(s.spectrum(), &m, 1.0, f64::INFINITY).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The cases the paper shows: M 1e9–1e15, M_f/M 1e-4…1e-6, z_c 0…10 — shape(1) = 1,
    /// shape non-increasing, depth ≥ 0, central ratio ≥ 1.
    #[test]
    fn paper_profiles_are_normalised_and_non_increasing(
        lm in 9.0f64..15.0, lr in -6.0f64..-4.0, z in 0.0f64..10.0
    ) {
        let sol = paper_solver().solve(&PeakRequest::with_ratio(z, 10f64.powf(lm), 10f64.powf(lr))).unwrap();
        let p = &sol.profile;
        prop_assert!((p.shape(1.0) - 1.0).abs() < 1e-14);
        prop_assert!(p.central_ratio() >= 1.0);
        let mut prev = p.shape(0.0);
        for i in 1..=400 {
            let x = i as f64 / 400.0;
            let v = p.shape(x);
            prop_assert!(v.is_finite() && v <= prev, "shape rises at x = {}: {} > {}", x, v, prev);
            prop_assert!(p.depth(x) >= 0.0);
            prev = v;
        }
    }
}
