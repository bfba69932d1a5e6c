//! Property tests of the analytic mapping: monotonicity, positivity and the energy identity.

use collapse::{AnalyticCollapse, energy_identity, max_central_ratio};
use cosmo::Cosmology;
use profiles::PowerLaw;
use proptest::prelude::*;

/// Shell-by-shell energy conservation (see `collapse::energy_identity`) holds to the
/// quadrature tolerance of the energies, 1e-12 of the largest (measured ≤ 3e-15 in
/// `limit_grid.rs`, the error after a converged tanh-sinh level being ~ its change squared).
const IDENTITY_TOL: f64 = 1e-12;

fn cosmology(index: usize) -> Cosmology {
    match index {
        0 => Cosmology::eds(),
        1 => Cosmology::wmap7(),
        2 => Cosmology::with_densities(0.3, 0.0).unwrap(),
        _ => Cosmology::with_densities(0.5, 0.7).unwrap(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn mapping_is_monotone_and_energies_obey_the_identity(
        index in 0usize..4,
        z_c in 0.0f64..5.0,
        beta in 0.2f64..6.0,
        depth in 0.0f64..=1.0,
    ) {
        let cosmo = cosmology(index);
        let seed = cosmo::seed_exact(&cosmo, z_c).unwrap();
        let max = max_central_ratio(&cosmo, seed).unwrap();
        let profile = PowerLaw::new(beta, 1.0 + depth * (max - 1.0)).unwrap();
        let c = AnalyticCollapse::new(&cosmo, &profile, seed).unwrap();
        // y(x) increasing: no shell crossing before turn-around.
        let mut previous = 0.0;
        for i in 1..=40 {
            let y = c.shell(f64::from(i) / 40.0).unwrap().y;
            prop_assert!(y > previous, "y not increasing at x = {}", f64::from(i) / 40.0);
            previous = y;
        }
        let e = c.energies().unwrap();
        prop_assert!(e.kinetic >= 0.0);
        prop_assert!(e.potential > 0.0 && e.lambda_potential > 0.0);
        let lhs = e.potential - e.kinetic + c.zeta() * e.lambda_potential;
        let rhs = energy_identity(&cosmo, &profile, seed).unwrap();
        prop_assert!((lhs / rhs - 1.0).abs() < IDENTITY_TOL, "{} vs {}", lhs, rhs);
    }
}
