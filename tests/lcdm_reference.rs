//! ΛCDM values pinned against an independent 30-digit mpmath evaluation of the paper's
//! integrals (`data/lcdm_reference.csv`, made by `scripts/lcdm_reference.py`; see its
//! docstring for the equations): the exact seed, the top-hat Δ_c(z_c), the no-crossing limit
//! (eq:t_ta_max; the paper prints 1.479450 at z_c = 0, we pin 1.4794973629) and Δ_c for power
//! laws virializing into NFW halos, for (Ω_m, Ω_Λ) = (0.27, 0.73).

use collapse::{AnalyticCollapse, max_central_ratio};
use cosmo::Cosmology;
use profiles::{Nfw, PowerLaw, VirialEnergies};
use std::path::Path;

/// Seeds and the limit are root solves on orbit times accurate to ~1e-15; 1e-12 leaves room
/// for the solve tolerances (the limit's Brent stops at 1e-14).
const ROOT_TOL: f64 = 1e-12;
/// Δ_c goes through the seed, 𝔛_ta³, the cubic and (for power laws) the tanh-sinh energies
/// (1e-12) and the NFW closed forms: ~1e-9 is the bar; measured max 6e-15.
const DELTA_C_TOL: f64 = 1e-9;

struct Row {
    quantity: String,
    z_c: f64,
    beta: f64,
    central_ratio: f64,
    concentration: f64,
    value: f64,
}

fn table() -> Vec<Row> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/lcdm_reference.csv");
    let num = |s: &str| {
        if s.is_empty() {
            f64::NAN
        } else {
            s.parse().unwrap()
        }
    };
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Row {
                quantity: f[0].to_string(),
                z_c: num(f[1]),
                beta: num(f[2]),
                central_ratio: num(f[3]),
                concentration: num(f[4]),
                value: num(f[5]),
            }
        })
        .collect()
}

fn lcdm() -> Cosmology {
    Cosmology::with_densities(0.27, 0.73).unwrap()
}

#[test]
fn seeds_top_hats_and_limits_match_mpmath() {
    let cosmo = lcdm();
    let mut checked = 0;
    for row in table() {
        let (got, tol) = match row.quantity.as_str() {
            "seed" => (cosmo::seed_exact(&cosmo, row.z_c).unwrap(), ROOT_TOL),
            "delta_c_top_hat" => (
                virial::delta_c_top_hat(&cosmo, row.z_c).unwrap(),
                DELTA_C_TOL,
            ),
            "max_central_ratio" => (
                collapse::max_central_ratio_at(&cosmo, row.z_c).unwrap(),
                ROOT_TOL,
            ),
            _ => continue,
        };
        assert!(
            (got / row.value - 1.0).abs() < tol,
            "{} at z_c = {}: {got} vs mpmath {}",
            row.quantity,
            row.z_c,
            row.value
        );
        checked += 1;
    }
    assert_eq!(checked, 8, "3 seeds, 3 top-hats, 2 limits");
}

#[test]
fn power_law_into_nfw_grid_matches_mpmath() {
    let cosmo = lcdm();
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for row in table()
        .into_iter()
        .filter(|r| r.quantity == "delta_c_power_law_nfw")
    {
        let seed = cosmo::seed_exact(&cosmo, row.z_c).unwrap();
        let profile = PowerLaw::new(row.beta, row.central_ratio).unwrap();
        assert!(row.central_ratio < max_central_ratio(&cosmo, seed).unwrap());
        let turnaround = AnalyticCollapse::new(&cosmo, &profile, seed)
            .and_then(|a| a.energies())
            .unwrap();
        let virial = VirialEnergies::of(&Nfw::new(row.concentration).unwrap());
        let ratio = virial::radius_ratio(&cosmo, seed, &turnaround, &virial).unwrap();
        let got = virial::delta_c(&cosmo, row.z_c, seed, ratio).unwrap();
        let dev = (got / row.value - 1.0).abs();
        assert!(
            dev < DELTA_C_TOL,
            "z_c {}, β {}, c {}: {got} vs mpmath {}",
            row.z_c,
            row.beta,
            row.concentration,
            row.value
        );
        worst = worst.max(dev);
        checked += 1;
    }
    println!("worst |Δ_c/mpmath − 1| on the β × c grid: {worst:e}");
    assert_eq!(checked, 32, "2 redshifts × 4 slopes × 4 concentrations");
}
