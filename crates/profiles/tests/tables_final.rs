//! Tabulated final profiles read from CSV, and their validation.

use std::path::PathBuf;

use profiles::{FinalProfile, ProfileError, TabulatedFinal};

/// Power-law tables are exact up to quadrature (see final_profiles.rs).
const QUADRATURE_TOL: f64 = 1e-12;

#[test]
fn csv_power_law_gives_the_exact_energies() {
    // Fixture header: ρ = 7 w^{-1.5}; 𝒰 = 5(3−γ)/(3(5−2γ)) = 1.25, 𝒰^Λ = 5(3−γ)/(3(5−γ)) = 5/7.
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/final_power_law_gamma1p5.csv");
    let t = TabulatedFinal::from_csv(&path).unwrap();
    assert!((t.potential_energy() - 1.25).abs() < QUADRATURE_TOL);
    assert!((t.lambda_potential_energy() - 5.0 / 7.0).abs() < QUADRATURE_TOL);
    assert!((t.enclosed_mass(0.5) - 0.5f64.powf(1.5)).abs() < QUADRATURE_TOL);
    // ϱ = (3−γ)/3 · w^{−γ} after normalisation.
    assert!((t.density(0.5) - 0.5 * 0.5f64.powf(-1.5)).abs() < QUADRATURE_TOL);
}

#[test]
fn invalid_final_tables_are_refused_with_the_index() {
    let w = vec![0.01, 0.1, 0.5, 1.0];
    let rho = vec![100.0, 10.0, 2.0, 1.0];
    let cases: Vec<(Vec<f64>, Vec<f64>, usize)> = vec![
        (vec![0.0, 0.1, 0.5, 1.0], rho.clone(), 0), // w = 0 (log-log needs w > 0)
        (vec![0.01, 0.1, 0.5, 0.8], rho.clone(), 3), // does not end at 1
        (vec![0.01, 0.5, 0.1, 1.0], rho.clone(), 2), // not increasing
        (w.clone(), vec![100.0, 0.0, 2.0, 1.0], 1), // zero density
        (w.clone(), vec![1e6, 1e3, 8.0, 1.0], 0),   // ρ = w^{-3}: U_vir diverges
        (w.clone(), vec![100.0, 10.0, 12.0, 1.0], 2), // density rises outward
    ];
    for (w, rho, expected) in cases {
        match TabulatedFinal::from_points(w.clone(), rho.clone()) {
            Err(ProfileError::InvalidPoint { index, .. }) => {
                assert_eq!(index, expected, "{w:?} {rho:?}")
            }
            other => panic!("{w:?} {rho:?}: expected InvalidPoint, got {other:?}"),
        }
    }
    assert!(matches!(
        TabulatedFinal::from_points(vec![0.5, 1.0], vec![2.0, 1.0]),
        Err(ProfileError::TooFewPoints { .. })
    ));
}

/// A copy of the γ = 1.5 fixture with `edit` applied, written to a file of its own.
fn edited_fixture(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let source =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/final_power_law_gamma1p5.csv");
    let text = std::fs::read_to_string(source).unwrap();
    let dir = std::env::temp_dir().join(format!("profiles-tables-final-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[test]
fn a_byte_order_mark_is_skipped_and_other_invisible_characters_are_shown() {
    // The same table behind a UTF-8 BOM gives the same energies to the bit.
    let plain = edited_fixture("plain.csv", |t| t);
    let bom = edited_fixture("bom.csv", |t| format!("\u{feff}{t}"));
    let (a, b) = (
        TabulatedFinal::from_csv(&plain).unwrap(),
        TabulatedFinal::from_csv(&bom).unwrap(),
    );
    assert_eq!(a.potential_energy(), b.potential_energy());
    // A BOM before a number further down is named, escaped, with its line.
    let inner = edited_fixture("inner_bom.csv", |t| {
        t.replacen("0.01, 7000.0", "\u{feff}0.01, 7000.0", 1)
    });
    match TabulatedFinal::from_csv(&inner) {
        Err(ProfileError::Table { line, reason, .. }) => {
            assert_eq!(line, 4);
            assert_eq!(reason, "`\\u{feff}0.01` is not a finite number");
        }
        other => panic!("expected a Table error, got {other:?}"),
    }
}

#[test]
fn a_density_rising_outward_is_refused_with_its_line() {
    // Line 5 is the second point (w ≈ 0.0152): make it denser than the first.
    let path = edited_fixture("rising.csv", |t| t.replacen("3735.689461844416", "8000", 1));
    match TabulatedFinal::from_csv(&path) {
        Err(ProfileError::Table { path, line, reason }) => {
            assert!(path.ends_with("rising.csv"), "{path}");
            assert_eq!(line, 5);
            assert!(reason.starts_with("density = 8000 at w = 0.01519911082952934 rises above the previous density = 7000"), "{reason}");
        }
        other => panic!("expected a Table error, got {other:?}"),
    }
}
