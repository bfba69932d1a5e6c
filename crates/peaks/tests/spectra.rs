//! Power spectra: σ8 normalisation, closed forms for a power law, Eisenstein & Hu against the
//! shipped CAMB table, and the file-format errors.

use peaks::{
    Bbks, EhForm, EisensteinHu, PeaksError, PowerLawSpectrum, PowerSpectrum, SpectralMoments,
    TabulatedSpectrum, sigma_top_hat, sigma_top_hat_mass,
};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// The requirement: σ8 of each normalised spectrum equals the cosmology's σ8.
const SIGMA8_TOL: f64 = 1e-6;
/// Power-law closed forms: quadrature error ~1e-14; the top-hat σ² additionally loses the
/// tail beyond kR = 2000 (∫ y^{n+2} W² ~ 1.5 y^{-3} for n = −2: 2e-10 of the total).
const POWER_LAW_TOL: f64 = 1e-9;
/// EH98 quote their fit as accurate to ~2% in T(k), so ~4% in P ∝ T²; against CAMB (an
/// independent Boltzmann code) on 1e-3 ≤ k ≤ 1 h/Mpc we measure 4.2%, at the BAO wiggles.
const EH_VS_CAMB_TOL: f64 = 0.05;
/// EH98 eq. 26 approximates the sound horizon of eq. 6 "to 2%".
const SOUND_HORIZON_TOL: f64 = 0.02;

fn camb_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/pk_wmap7_camb.dat")
}

fn write_temp(name: &str, text: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("peaks-test-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn every_normalised_spectrum_has_sigma8() {
    let c = cosmo::Cosmology::wmap7();
    let s8 = c.sigma8();
    let spectra: Vec<(&str, Box<dyn PowerSpectrum>)> = vec![
        (
            "EH wiggles",
            Box::new(EisensteinHu::new(&c, EhForm::Wiggles).unwrap()),
        ),
        (
            "EH no-wiggle",
            Box::new(EisensteinHu::new(&c, EhForm::NoWiggle).unwrap()),
        ),
        (
            "EH k_max 1000",
            Box::new(
                EisensteinHu::new(&c, EhForm::Wiggles)
                    .unwrap()
                    .with_k_max(1e3)
                    .unwrap(),
            ),
        ),
        ("BBKS", Box::new(Bbks::new(&c).unwrap())),
        (
            "BBKS k_max 10",
            Box::new(Bbks::new(&c).unwrap().with_k_max(10.0).unwrap()),
        ),
        (
            "CAMB renormalised, cut",
            Box::new(
                TabulatedSpectrum::from_file(&camb_path())
                    .unwrap()
                    .with_k_max(1e3)
                    .unwrap()
                    .normalised_to(s8)
                    .unwrap(),
            ),
        ),
    ];
    for (name, s) in &spectra {
        let got = sigma_top_hat(s.as_ref(), 8.0).unwrap();
        assert!((got - s8).abs() < SIGMA8_TOL, "{name}: sigma8 = {got}");
    }
    // A different cosmology's σ8 is honoured too.
    let p = cosmo::Cosmology::planck18();
    let eh = EisensteinHu::new(&p, EhForm::Wiggles).unwrap();
    assert!((sigma_top_hat(&eh, 8.0).unwrap() - p.sigma8()).abs() < SIGMA8_TOL);
}

/// The shipped table's header says its own σ8 integral is 0.8099999: ours agrees (it is used
/// as given, without rescaling, to reproduce tab:mf_stuff).
#[test]
fn shipped_camb_table_has_sigma8_as_its_header_says() {
    let t = TabulatedSpectrum::from_file(&camb_path()).unwrap();
    assert!(
        (t.sigma8() - 0.81).abs() < SIGMA8_TOL,
        "sigma8 = {}",
        t.sigma8()
    );
    assert_eq!(t.len(), 931, "data rows of the shipped file");
    let r = t.clone().normalised_to(0.81).unwrap();
    assert!((r.normalisation_factor() - 1.0).abs() < 1e-6);
}

/// σ_l² = A Γ((n+2l+3)/2) / (4π² R^{n+2l+3}) for P = A kⁿ and a Gaussian window squared;
/// σ²_TH = (A/2π²) R^{−(n+3)} (9π/2) Γ(1−n)Γ((3+n)/2) / (2^{1−n} Γ(1−n/2)² Γ((5−n)/2))
/// (Gradshteyn–Ryzhik 6.574.2 with j₁ = √(π/2y) J_{3/2}).
#[test]
fn power_law_moments_match_closed_forms() {
    let (a, n) = (2.5e3, -2.0);
    let p = PowerLawSpectrum::new(a, n, (1e-12, 1e6)).unwrap();
    let m = SpectralMoments::new(&p);
    for &r in &[0.01f64, 0.3, 8.0, 100.0] {
        for l in 0..3u32 {
            let e = n + 2.0 * l as f64 + 3.0;
            let want = (a * libm::tgamma(e / 2.0) / (4.0 * PI * PI * r.powf(e))).sqrt();
            let got = m.sigma_l(l, r).unwrap();
            assert!(
                (got / want - 1.0).abs() < POWER_LAW_TOL,
                "l = {l}, R = {r}: {got} vs {want}"
            );
        }
        let th = 4.5 * PI * libm::tgamma(1.0 - n) * libm::tgamma((3.0 + n) / 2.0)
            / (2f64.powf(1.0 - n)
                * libm::tgamma(1.0 - n / 2.0).powi(2)
                * libm::tgamma((5.0 - n) / 2.0));
        let want = (a / (2.0 * PI * PI) * r.powf(-(n + 3.0)) * th).sqrt();
        let got = sigma_top_hat(&p, r).unwrap();
        assert!(
            (got / want - 1.0).abs() < POWER_LAW_TOL,
            "top hat R = {r}: {got} vs {want}"
        );
    }
}

#[test]
fn eisenstein_hu_against_camb_and_limits() {
    let c = cosmo::Cosmology::wmap7();
    let eh = EisensteinHu::new(&c, EhForm::Wiggles).unwrap();
    let nw = EisensteinHu::new(&c, EhForm::NoWiggle).unwrap();
    let camb = TabulatedSpectrum::from_file(&camb_path()).unwrap();
    // T → 1 on scales far above the horizon at equality (EH98 normalisation).
    assert!((eh.transfer(1e-5) - 1.0).abs() < 1e-5);
    assert!((nw.transfer(1e-5) - 1.0).abs() < 1e-5);
    let worst = (0..=600)
        .map(|i| 10f64.powf(-3.0 + 3.0 * i as f64 / 600.0))
        .map(|k| (eh.power(k) / camb.power(k) - 1.0).abs())
        .fold(0.0, f64::max);
    println!("max |P_EH/P_CAMB - 1| on 1e-3..1 h/Mpc: {worst}");
    assert!(worst < EH_VS_CAMB_TOL, "EH/CAMB deviates by {worst}");
    // The sound horizon (eq. 6) against EH98's approximation eq. 26.
    let (wm, wb) = (c.omega_m() * c.h().powi(2), c.omega_b() * c.h().powi(2));
    let approx = 44.5 * (9.83 / wm).ln() / (1.0 + 10.0 * wb.powf(0.75)).sqrt();
    assert!((eh.sound_horizon_mpc() / approx - 1.0).abs() < SOUND_HORIZON_TOL);
    // BAO: the full fit oscillates about the no-wiggle one near the first peaks.
    let ratios: Vec<f64> = (0..40)
        .map(|i| eh.power(0.03 + 0.005 * i as f64) / nw.power(0.03 + 0.005 * i as f64))
        .collect();
    assert!(
        ratios.iter().any(|&r| r > 1.03) && ratios.iter().any(|&r| r < 0.97),
        "{ratios:?}"
    );
}

/// BBKS Γ = Ω_m h exp(−Ω_b − √(2h) Ω_b/Ω_m) (Sugiyama 1995) for WMAP7 = 0.1475.
#[test]
fn bbks_shape_parameter() {
    let b = Bbks::new(&cosmo::Cosmology::wmap7()).unwrap();
    let want = 0.27 * 0.7 * (-0.046f64 - (1.4f64).sqrt() * 0.046 / 0.27).exp();
    assert!((b.shape_parameter() - want).abs() < 1e-12);
}

#[test]
fn class_and_camb_text_formats_load() {
    let class = "# Matter power spectrum P(k) at redshift z=0\n# for k=1e-05 to 10 h/Mpc,\n#    1:k (h/Mpc)              2:P (Mpc/h)^3\n  1.0e-05  5.9e+01\n  1.0e-04  5.8e+02\n  1.0e-03  5.2e+03\n  1.0e-02  2.4e+04\n  1.0e-01  6.0e+03\n";
    let t = TabulatedSpectrum::from_file(&write_temp("class.dat", class)).unwrap();
    assert_eq!(t.len(), 5);
    assert!(
        (t.power(1e-3) / 5.2e3 - 1.0).abs() < 1e-12,
        "nodes are reproduced"
    );
    let camb =
        "1.0e-4 580.0 0.1\n1.0e-3 5200.0 0.2\n1.0e-2 24000.0 0.3\n1.0e-1 6000.0 0.4 # trailing\n";
    let t = TabulatedSpectrum::from_file(&write_temp("camb.dat", camb)).unwrap();
    assert_eq!(t.valid_k_range(), (1e-4, 1e-1));
    assert_eq!(t.power(0.2), 0.0, "zero beyond the table");
}

#[test]
fn bad_files_name_the_file_and_line() {
    let p = write_temp("garbage.dat", "# header\n1e-3 10\n2e-3 x\n");
    match TabulatedSpectrum::from_file(&p) {
        Err(PeaksError::SpectrumParse { path, line, .. }) => {
            assert_eq!(line, 3);
            assert!(path.ends_with("garbage.dat"));
        }
        other => panic!("{other:?}"),
    }
    let p = write_temp("decreasing.dat", "1e-3 10\n2e-3 11\n2e-3 12\n3e-3 9\n");
    assert!(matches!(
        TabulatedSpectrum::from_file(&p),
        Err(PeaksError::SpectrumNotIncreasing { line: 3, k, previous, .. }) if k == 2e-3 && previous == 2e-3
    ));
    let p = write_temp("negative.dat", "1e-3 10\n\n2e-3 -1\n");
    assert!(matches!(
        TabulatedSpectrum::from_file(&p),
        Err(PeaksError::SpectrumNonPositive { line: 3, power, .. }) if power == -1.0
    ));
    let p = write_temp("short.dat", "1e-3 10\n2e-3 11\n");
    assert!(matches!(
        TabulatedSpectrum::from_file(&p),
        Err(PeaksError::SpectrumTooShort { rows: 2, .. })
    ));
    let missing = std::env::temp_dir().join("peaks-test-does-not-exist.dat");
    assert!(matches!(
        TabulatedSpectrum::from_file(&missing),
        Err(PeaksError::SpectrumIo { .. })
    ));
    let t = TabulatedSpectrum::from_file(&camb_path()).unwrap();
    assert!(matches!(
        t.with_k_max(5e4),
        Err(PeaksError::KMaxOutOfRange { k_max, k_hi, .. }) if k_max == 5e4 && k_hi == 2e4
    ));
}

/// The shipped table covers 1e-5 … 2e4 h/Mpc, so smoothing radii [8/2e4, 0.01/1e-5] Mpc/h:
/// masses outside are errors naming the limits, not extrapolations.
#[test]
fn masses_outside_the_table_are_errors_with_limits() {
    let c = cosmo::Cosmology::wmap7();
    let t = TabulatedSpectrum::from_file(&camb_path()).unwrap();
    let m = SpectralMoments::new(&t);
    match m.smoothed_mass(&c, 1e-3) {
        Err(PeaksError::MassOutOfRange { min, max, mass, .. }) => {
            let rho = 0.27 * peaks::RHO_CRIT_MSUN_H_MPC_H3;
            let want_min = (2.0 * PI).powf(1.5) * rho * (8.0f64 / 2e4).powi(3);
            assert!((min / want_min - 1.0).abs() < 1e-12, "{min} vs {want_min}");
            assert!(max > 1e20 && mass == 1e-3);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        m.smoothed_mass(&c, 1e25),
        Err(PeaksError::MassOutOfRange { .. })
    ));
    assert!(matches!(
        m.smoothed_mass(&c, -1.0),
        Err(PeaksError::InvalidParameter { .. })
    ));
    assert!(matches!(
        sigma_top_hat_mass(&t, &c, 1e-2),
        Err(PeaksError::MassOutOfRange { .. })
    ));
    assert!(matches!(
        m.sigma_l(0, f64::NAN),
        Err(PeaksError::RadiusOutOfRange { .. })
    ));
}

/// σ(M) with the top hat at the mass of an 8 Mpc/h sphere is σ8 (the two paths: mass → R).
#[test]
fn sigma_of_mass_at_eight_mpc_is_sigma8() {
    let c = cosmo::Cosmology::wmap7();
    let t = TabulatedSpectrum::from_file(&camb_path()).unwrap();
    let m8 = peaks::top_hat_mass(&c, 8.0);
    assert!((m8 / (4.0 * PI / 3.0 * 0.27 * 2.775_366_27e11 * 512.0) - 1.0).abs() < 1e-14);
    assert!((sigma_top_hat_mass(&t, &c, m8).unwrap() - t.sigma8()).abs() < 1e-12);
}

/// Refining the moment grid's ln-k panels fivefold changes σ_0, σ_1, σ_2 of a table by less
/// than this: its panels end at the spline knots, so each sees a smooth integrand
/// (measured 4e-15).
const MOMENT_CONVERGENCE_TABLE_TOL: f64 = 1e-13;
/// The same for Eisenstein & Hu: its damped BAO wiggles (period 2π/(k s) in ln k) become
/// shorter than a panel above k ≈ 1 h/Mpc (measured 4e-12).
const MOMENT_CONVERGENCE_EH_TOL: f64 = 1e-11;

#[test]
fn moment_grid_converged() {
    let c = cosmo::Cosmology::wmap7();
    let camb = TabulatedSpectrum::from_file(&camb_path())
        .unwrap()
        .with_k_max(1e3)
        .unwrap();
    let eh = EisensteinHu::new(&c, EhForm::Wiggles).unwrap();
    for (s, tol) in [
        (&camb as &dyn PowerSpectrum, MOMENT_CONVERGENCE_TABLE_TOL),
        (&eh, MOMENT_CONVERGENCE_EH_TOL),
    ] {
        let coarse = SpectralMoments::new(s);
        let fine = SpectralMoments::with_panel_width(s, 0.005);
        for &r in &[1e-3, 0.01, 0.3, 3.0, 30.0] {
            for l in 0..3 {
                let (a, b) = (coarse.sigma_l(l, r).unwrap(), fine.sigma_l(l, r).unwrap());
                assert!((a / b - 1.0).abs() < tol, "l {l}, R {r}: {a} vs {b}");
            }
        }
    }
}
/// The paper's mass–radius constants: M_f = 4.37e12 Ω_m R_f³ (Gaussian) and
/// M = 1.16e12 Ω_m R³ (top hat), both rounded to 3 digits from ρ_crit = 2.77536627e11.
#[test]
fn mass_radius_relations_match_the_paper() {
    let c = cosmo::Cosmology::wmap7();
    let r = peaks::gaussian_radius(&c, 1e12).unwrap();
    assert!((1e12 / (4.37e12 * 0.27 * r.powi(3)) - 1.0).abs() < 1e-3);
    assert!((peaks::gaussian_mass(&c, r) / 1e12 - 1.0).abs() < 1e-14);
    let r = peaks::top_hat_radius(&c, 1e12).unwrap();
    assert!((1e12 / (1.16e12 * 0.27 * r.powi(3)) - 1.0).abs() < 3e-3);
    assert!((peaks::top_hat_mass(&c, r) / 1e12 - 1.0).abs() < 1e-14);
    assert!(
        peaks::gaussian_radius(&c, 0.0).is_err()
            && peaks::top_hat_radius(&c, f64::INFINITY).is_err()
    );
}

/// Ω_b = 0 (allowed by `Cosmology`): EH98's sound horizon (eq. 6) is 0·∞ as written; its
/// limit 2√6/(3k_eq)(√(1 + z_eq/z_d) − 1) makes the full fit the pure-CDM T̃₀(q, 1, 1) (eq. 16
/// with f_b = 0, α_c = β_c = 1, eq. 19–20), which this test evaluates by hand, and the
/// spectrum is continuous in Ω_b there.
#[test]
fn eisenstein_hu_without_baryons() {
    /// T̃₀ evaluated the same way up to rounding.
    const CLOSED_FORM_TOL: f64 = 1e-13;
    /// P is smooth in ω_b: a change of 1e-9 in Ω_b moves it by ~1e-9·(d ln P/dΩ_b ~ 10).
    const CONTINUITY_TOL: f64 = 1e-7;
    let params = |omega_b: f64| {
        cosmo::Cosmology::new(cosmo::CosmologyParams {
            omega_b,
            ..cosmo::Cosmology::wmap7().params()
        })
        .unwrap()
    };
    let c0 = params(0.0);
    let eh = EisensteinHu::new(&c0, EhForm::Wiggles).unwrap();
    let nearly = EisensteinHu::new(&params(1e-9), EhForm::Wiggles).unwrap();
    assert!(eh.sound_horizon_mpc().is_finite() && eh.sound_horizon_mpc() > 0.0);
    let w_m = c0.omega_m() * c0.h() * c0.h();
    let theta = peaks::T_CMB_KELVIN / 2.7;
    let k_eq = 7.46e-2 * w_m / (theta * theta);
    for k_h in [1e-3, 0.01, 0.1, 1.0, 10.0] {
        let q = k_h * c0.h() / (13.41 * k_eq);
        let l = (std::f64::consts::E + 1.8 * q).ln();
        let t0 = l / (l + (14.2 + 386.0 / (1.0 + 69.9 * q.powf(1.08))) * q * q);
        let t = eh.transfer(k_h);
        assert!(
            (t / t0 - 1.0).abs() < CLOSED_FORM_TOL,
            "k {k_h}: {t} vs {t0}"
        );
        let p = eh.power(k_h);
        assert!(
            (nearly.power(k_h) / p - 1.0).abs() < CONTINUITY_TOL,
            "k {k_h}"
        );
    }
    // The other fits need no limit: both normalise to σ8.
    assert!(EisensteinHu::new(&c0, EhForm::NoWiggle).is_ok());
    assert!(Bbks::new(&c0).is_ok());
}

/// A table from k = 1 to 10 h/Mpc: its integrals need R ≥ 8/10 and R ≤ 0.01/1 Mpc/h
/// (RADIUS_HIGH_K_FACTOR/k_hi, RADIUS_LOW_K_FACTOR/k_lo), an empty range.
const NARROW_TABLE: &str = "1 1\n2 0.5\n5 0.2\n10 0.1\n";

#[test]
fn an_empty_valid_range_is_named_not_printed_reversed() {
    let table = TabulatedSpectrum::parse(NARROW_TABLE, "<narrow>").unwrap();
    let moments = SpectralMoments::new(&table);
    let e = moments
        .smoothed_mass(&cosmo::Cosmology::wmap7(), 1e12)
        .expect_err("no mass can be integrated")
        .to_string();
    assert!(e.starts_with("smoothing mass M_f = 1e12 M_sun/h cannot be integrated: the spectrum's k range is too narrow"), "{e}");
    assert!(e.contains("k_max/k_min must exceed 800"), "{e}");
    // A wide spectrum's range is printed in order, the smaller end first.
    let camb = TabulatedSpectrum::from_file(&camb_path()).unwrap();
    let e = SpectralMoments::new(&camb)
        .smoothed_mass(&cosmo::Cosmology::wmap7(), 1e-30)
        .expect_err("far below the range")
        .to_string();
    let range = e.split_once('[').unwrap().1.split_once(']').unwrap().0;
    let (lo, hi) = range.split_once(", ").unwrap();
    assert!(
        lo.parse::<f64>().unwrap() < hi.parse::<f64>().unwrap(),
        "{e}"
    );
}

#[test]
fn a_byte_order_mark_before_the_first_row_is_skipped() {
    let plain = TabulatedSpectrum::parse(NARROW_TABLE, "<plain>").unwrap();
    let bom = TabulatedSpectrum::parse(&format!("\u{feff}{NARROW_TABLE}"), "<bom>").unwrap();
    assert_eq!(plain.power(3.0), bom.power(3.0));
    // Elsewhere, the invisible character is shown escaped.
    let e = TabulatedSpectrum::parse("1 1\n\u{feff}2 0.5\n5 0.2\n10 0.1\n", "<t>")
        .expect_err("a BOM inside a number")
        .to_string();
    assert!(e.contains("\\u{feff}2 0.5"), "{e}");
}
