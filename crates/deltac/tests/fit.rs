//! The realistic-halo fitting formula (`deltac::fit`, issue 19) against the full
//! self-consistent solution it was fitted to, on cosmologies held out of the fit.

use deltac::{
    Cosmology, CosmologyParams, Evaluator, HaloRequest, fitted_delta_c, realistic_delta_c_fit,
};

/// Measured by `examples/fit_realistic.rs` on the 488 held-out halos: max 0.93 % (one halo,
/// Δ_c = 11 at ν = 1.48, at the edge of the domain), all others within 0.5 %; on the 1312
/// training halos max 0.62 %.
const HELD_OUT_MAX: f64 = 0.0095;
const TRAINING_MAX: f64 = 0.0065;
/// The goal, met by all held-out halos but one.
const GOAL: f64 = 0.005;

/// The rows of data/realistic_delta_c_grid.csv, as (column → text) maps.
fn grid() -> Vec<std::collections::HashMap<String, String>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/realistic_delta_c_grid.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &std::collections::HashMap<String, String>, k: &str) -> f64 {
    row[k].parse().unwrap()
}

#[test]
fn the_fit_holds_on_held_out_cosmologies() {
    let mut above_goal = 0;
    let mut counted = [0, 0];
    for row in grid().iter().filter(|r| r["inside_turnaround"] == "true") {
        let fitted = fitted_delta_c(
            num(row, "nu"),
            num(row, "omega_m_z"),
            num(row, "slope"),
            num(row, "n_s"),
        );
        let training = row["set"] == "train";
        // the ranges are the training halos': a held-out one may lie just outside, and says so
        assert!(
            !training || fitted.warnings.is_empty(),
            "{:?}",
            fitted.warnings
        );
        let off = (fitted.delta_c / num(row, "delta_c") - 1.0).abs();
        let bound = if training { TRAINING_MAX } else { HELD_OUT_MAX };
        assert!(off <= bound, "{row:?}: off by {off:e}");
        if !training && off > GOAL {
            above_goal += 1;
        }
        counted[usize::from(training)] += 1;
    }
    assert_eq!(
        counted,
        [488, 1312],
        "held-out and training halos inside R_ta"
    );
    assert!(above_goal <= 1, "{above_goal} held-out halos above 0.5 %");
}

/// The grid is the library's: three of its rows recomputed by `realistic_halo` to 1e-10.
#[test]
fn the_grid_is_what_the_library_computes() {
    let rows = grid();
    let eval = Evaluator::new();
    for row in [&rows[100], &rows[1000], &rows[2000]] {
        let om = num(row, "omega_m");
        let cosmo = Cosmology::new(CosmologyParams {
            omega_m: om,
            omega_lambda: 1.0 - om,
            h: num(row, "h"),
            omega_b: 0.16 * om,
            sigma8: num(row, "sigma8"),
            n_s: num(row, "n_s"),
        })
        .unwrap();
        let mass = 10f64.powf(num(row, "log10_mass"));
        let halo = eval
            .realistic_halo(&cosmo, &HaloRequest::new(mass, num(row, "z")))
            .unwrap();
        let stored = num(row, "delta_c");
        assert!(
            (halo.delta_c.critical / stored - 1.0).abs() < 1e-10,
            "{row:?}"
        );
    }
}

/// Planck 2018 (not a fitted cosmology, inside the ranges): the fit against the full solve,
/// measured within 1.8e-4; held to the held-out maximum.
#[test]
fn the_fit_matches_the_full_solution_in_planck18() {
    let cosmo = Cosmology::planck18();
    let eval = Evaluator::new();
    for (mass, z) in [(1e15, 0.0), (1e13, 1.0), (1e12, 3.0), (1e10, 5.0)] {
        let halo = eval
            .realistic_halo(&cosmo, &HaloRequest::new(mass, z))
            .unwrap();
        assert!(halo.inside_turnaround);
        let fit = realistic_delta_c_fit(&cosmo, mass, z).unwrap();
        assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
        let off = fit.delta_c / halo.delta_c.critical - 1.0;
        println!("Planck 2018, M = {mass:e}, z = {z}: fit off by {off:e}");
        assert!(off.abs() < HELD_OUT_MAX, "M = {mass:e}, z = {z}: {off:e}");
    }
}

/// Out of range, the fit says so rather than extrapolating silently.
#[test]
fn outside_its_ranges_the_fit_warns() {
    let flat = |omega_m: f64| {
        Cosmology::new(CosmologyParams {
            omega_m,
            omega_lambda: 1.0 - omega_m,
            ..Cosmology::planck18().params()
        })
        .unwrap()
    };
    let fit = realistic_delta_c_fit(&flat(0.5), 1e14, 0.0).unwrap();
    assert!(
        fit.warnings
            .iter()
            .any(|w| w.starts_with("Ω_m = 0.5 is outside the fitted 0.2–0.4")),
        "{:?}",
        fit.warnings
    );
    let fit = realistic_delta_c_fit(&Cosmology::planck18(), 1e14, 10.0).unwrap();
    assert!(
        fit.warnings.iter().any(|w| w.starts_with("ν = ")),
        "{:?}",
        fit.warnings
    );
    let open = Cosmology::with_densities(0.3, 0.5).unwrap();
    let fit = realistic_delta_c_fit(&open, 1e14, 0.0).unwrap();
    assert!(
        fit.warnings.iter().any(|w| w.contains("not flat")),
        "{:?}",
        fit.warnings
    );
}
