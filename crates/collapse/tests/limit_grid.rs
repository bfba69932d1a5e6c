//! The analytic energies at and near the no-crossing limit in ΛCDM (issue 12): for every
//! power-law slope the README allows they converge, and where they exist they satisfy the
//! energy identity, an independent path from the initial profile alone.

use collapse::{AnalyticCollapse, CollapseError, energy_identity, max_central_ratio};
use cosmo::Cosmology;
use profiles::PowerLaw;

/// 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ against [`energy_identity`], relative to 𝒰_ta: both sides are
/// integrated to 1e-12 relative to the largest energy (the error after a converged level is
/// about the square of that); measured max 2.8e-15 on this grid.
const IDENTITY_TOL: f64 = 1e-13;

/// Slopes with finite energies at the limit (β < 15/2) and beyond it.
const FINITE_BETAS: [f64; 12] = [0.05, 0.1, 0.5, 1.0, 2.0, 3.0, 4.0, 4.5, 5.0, 6.0, 7.0, 7.4];
const DIVERGENT_BETAS: [f64; 3] = [7.5, 8.0, 10.0];

fn identity_error(cosmo: &Cosmology, profile: &PowerLaw, seed: f64) -> Result<f64, CollapseError> {
    let collapse = AnalyticCollapse::new(cosmo, profile, seed)?;
    let e = collapse.energies()?;
    let binding = e.potential - e.kinetic + collapse.zeta() * e.lambda_potential;
    let identity = energy_identity(cosmo, profile, seed)?;
    Ok((binding - identity).abs() / e.potential)
}

#[test]
fn energies_converge_at_and_below_the_limit_in_wmap7() {
    let cosmo = Cosmology::wmap7();
    let mut worst: f64 = 0.0;
    for z_c in [0.0, 1.0, 3.0] {
        let seed = cosmo::seed_exact(&cosmo, z_c).unwrap();
        let max = max_central_ratio(&cosmo, seed).unwrap();
        for beta in FINITE_BETAS.iter().chain(&DIVERGENT_BETAS) {
            let ratios = [max, max * (1.0 - 1e-9), max * (1.0 - 1e-6), 1.0000001];
            for (k, central) in ratios.into_iter().enumerate() {
                let profile = PowerLaw::new(*beta, central).unwrap();
                let result = identity_error(&cosmo, &profile, seed);
                if k == 0 && DIVERGENT_BETAS.contains(beta) {
                    assert!(
                        matches!(result, Err(CollapseError::DivergentAtLimit { .. })),
                        "z_c {z_c}, β {beta}: {result:?}"
                    );
                    continue;
                }
                let err =
                    result.unwrap_or_else(|e| panic!("z_c {z_c}, β {beta}, C {central}: {e}"));
                assert!(
                    err < IDENTITY_TOL,
                    "z_c {z_c}, β {beta}, C {central}: {err:e}"
                );
                worst = worst.max(err);
            }
        }
    }
    println!("worst identity error on the grid: {worst:e}");
}

/// At the limit the central shells reach the centre exactly at turn-around, y ∝ x^{1+2β/3}
/// (mapping_gen's module docs): the local slope of ln y against ln x tends to 1 + 2β/3.
#[test]
fn central_shells_at_the_limit_follow_the_derived_power_law() {
    /// Corrections to the power law are O(Φ²) = O(x^{2β/3}) relative (Φ ∝ τ^{1/3} ∝ x^{β/3});
    /// at x = 1e-8 and β = 2 that is 2e-11, and the rounding of ln y ~ −40 is ~1e-14.
    const SLOPE_TOL: f64 = 1e-9;
    let cosmo = Cosmology::wmap7();
    let seed = cosmo::seed_exact(&cosmo, 0.0).unwrap();
    let max = max_central_ratio(&cosmo, seed).unwrap();
    for beta in [2.0, 5.0, 7.0] {
        let profile = PowerLaw::new(beta, max).unwrap();
        let collapse = AnalyticCollapse::new(&cosmo, &profile, seed).unwrap();
        let (x1, x2) = (1e-8, 2e-8);
        let (s1, s2) = (collapse.shell(x1).unwrap(), collapse.shell(x2).unwrap());
        let slope = (s2.y / s1.y).ln() / (x2 / x1).ln();
        let want = 1.0 + 2.0 * beta / 3.0;
        assert!(
            (slope - want).abs() < SLOPE_TOL,
            "β {beta}: {slope} vs {want}"
        );
        let v_slope = (s2.velocity_squared / s1.velocity_squared).ln() / (x2 / x1).ln();
        let v_want = 2.0 - 2.0 * beta / 3.0;
        assert!(
            (v_slope - v_want).abs() < SLOPE_TOL,
            "β {beta}: {v_slope} vs {v_want}"
        );
    }
}

/// β ≥ 15/2 at the limit is refused ([`CollapseError::DivergentAtLimit`]): 𝒰_ta and 𝒦_ta are
/// infinite there. Approached from below they grow without bound while the binding energy
/// 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ, all that eq:cubic_gen (hence R_vir/R_ta and Δ_c) uses, tends to
/// the energy identity's value at the limit itself, linearly in the distance: so a central
/// ratio limit·(1 − 10⁻⁹) gives the limit's Δ_c to ~10⁻⁹ and the refusal loses nothing.
#[test]
fn divergent_limit_is_approached_from_below_with_a_finite_binding_energy() {
    let cosmo = Cosmology::wmap7();
    let seed = cosmo::seed_exact(&cosmo, 0.0).unwrap();
    let max = max_central_ratio(&cosmo, seed).unwrap();
    for beta in DIVERGENT_BETAS {
        let at_limit = PowerLaw::new(beta, max).unwrap();
        let refused = AnalyticCollapse::new(&cosmo, &at_limit, seed).and_then(|c| c.energies());
        assert!(
            matches!(refused, Err(CollapseError::DivergentAtLimit { .. })),
            "β {beta}: {refused:?}"
        );
        // The identity needs the initial profile only: it exists at the limit.
        let limit_binding = energy_identity(&cosmo, &at_limit, seed).unwrap();
        let mut previous: Option<(f64, f64)> = None;
        for k in [3, 6, 9] {
            let distance = 10f64.powi(-k);
            let profile = PowerLaw::new(beta, max * (1.0 - distance)).unwrap();
            let collapse = AnalyticCollapse::new(&cosmo, &profile, seed).unwrap();
            let e = collapse.energies().unwrap();
            let binding = e.potential - e.kinetic + collapse.zeta() * e.lambda_potential;
            // Linear in the distance: the identity's integrand is linear in the central ratio.
            let miss = (binding / limit_binding - 1.0).abs();
            assert!(
                miss < 10.0 * distance,
                "β {beta}, 1 − C/limit = {distance:e}: {miss:e}"
            );
            if let Some((potential, previous_miss)) = previous {
                assert!(
                    e.potential > potential,
                    "β {beta}: 𝒰_ta must grow towards the limit"
                );
                assert!(
                    miss < 2e-3 * previous_miss.max(1e-15),
                    "β {beta}: {previous_miss:e} → {miss:e}"
                );
            }
            previous = Some((e.potential, miss));
        }
    }
}
