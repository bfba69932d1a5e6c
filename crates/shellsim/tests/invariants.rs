//! Property tests of the integrator's invariants on random shell states: radius order and
//! the inner sphere are kept, every shell survives, and the energy of a short run is kept
//! to the leapfrog's accuracy.

use cosmo::Cosmology;
use proptest::prelude::*;
use shellsim::{ShellConfig, ShellIntegrator, StartKind, StartState};

/// Energy drift allowed over 200 steps at c = 10⁻³ from a random (crossing, bouncing) state:
/// crossings and reflections break the leapfrog's symplecticity, each by O(c²·force jump);
/// 10⁻³ is the default tolerance of a run.
const SHORT_RUN_DRIFT: f64 = 1e-3;

fn state(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    // A small deterministic generator (xorshift) so that the case is reproducible.
    let mut s = seed | 1;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let radius = (0..n).map(|_| 0.01 + 0.99 * next()).collect();
    let velocity = (0..n).map(|_| 4.0 * (next() - 0.5)).collect();
    (radius, velocity)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn order_inner_sphere_and_energy_are_kept(n in 2usize..300, seed in any::<u64>()) {
        let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM");
        let (radius, velocity) = state(n, seed);
        let start = StartState {
            kind: StartKind::Early,
            time: 0.1,
            outer_radius: 0.05,
            turnaround_time: 10.0,
            turnaround_radius: 0.5,
            inner_radius: 0.01,
        };
        let config = ShellConfig::with_resolution(n, 1e-3);
        let mut s = ShellIntegrator::from_state(&cosmo, start, radius, velocity, &config)
            .expect("state");
        let e0 = s.energies().total();
        s.advance(200);
        let r = s.radius();
        prop_assert!(r.windows(2).all(|w| w[0] <= w[1]), "radius order");
        prop_assert!(r.iter().all(|&x| x >= start.inner_radius), "inner sphere");
        prop_assert_eq!(r.len(), n);
        let e1 = s.energies().total();
        prop_assert!(((e1 - e0) / e0).abs() < SHORT_RUN_DRIFT, "{} → {}", e0, e1);
    }
}
