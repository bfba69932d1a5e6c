//! The no-crossing limit of the central ratio (eq:t_ta_max).
//!
//! The innermost shell, with seed C·δ̄_i(R_i)/a_i, must not reach the centre (collapse time
//! 2𝓘(0, 𝔵_TA, C·seed)) before the outer shell turns around (𝓘(0, 𝔛_ta, seed)). The largest
//! such C is the root of collapse_time(C·seed) = t_ta(seed); it is 2^{2/3} in E-dS.

use crate::CollapseError;
use crate::mapping_eds::EDS_MAX_CENTRAL_RATIO;
use cosmo::{Cosmology, ShellOrbit};

/// The one margin of the no-crossing decision: a central ratio within this relative distance
/// of the limit counts as *at* the limit (the rounding of the limit's root solve, ~1e-14,
/// with room), above it shells cross before turn-around. Both the analytic path and any
/// method choice must decide through [`crosses_before_turnaround`] so that they agree.
pub const LIMIT_MARGIN: f64 = 1e-12;

/// Whether shells cross before the outer turn-around: `central_ratio` > `max`·(1 +
/// [`LIMIT_MARGIN`]), with `max` from [`max_central_ratio`]. Exactly when this is false the
/// analytic mapping accepts the profile.
pub fn crosses_before_turnaround(central_ratio: f64, max: f64) -> bool {
    central_ratio.is_nan() || max.is_nan() || central_ratio > max * (1.0 + LIMIT_MARGIN)
}

/// Whether `central_ratio` is at the no-crossing limit `max` to within [`LIMIT_MARGIN`]: the
/// innermost shell then reaches the centre exactly at the outer turn-around.
pub fn at_limit(central_ratio: f64, max: f64) -> bool {
    (central_ratio / max - 1.0).abs() <= LIMIT_MARGIN
}

/// Relative tolerance of the root in C: rounding of the orbit times (~1e-15) limits it.
const LIMIT_TOL: f64 = 1e-14;

/// (δ̄_i(0)/δ̄_i(R_i))_max for an outer seed δ̄_i(R_i)/a_i (eq:t_ta_max).
///
/// # Errors
/// When the outer shell has no turn-around, or the root solve fails.
#[doc(alias = "central_ratio_max")]
pub fn max_central_ratio(cosmo: &Cosmology, seed: f64) -> Result<f64, CollapseError> {
    if cosmo.omega_m() == 1.0 && cosmo.omega_lambda() == 0.0 {
        return Ok(EDS_MAX_CENTRAL_RATIO);
    }
    let t_ta = ShellOrbit::new(cosmo, seed)?.turnaround_time();
    let mut failure = None;
    let mut excess = |c: f64| match ShellOrbit::new(cosmo, c * seed) {
        Ok(orbit) => orbit.collapse_time() - t_ta,
        Err(e) => {
            failure = Some(e);
            f64::NAN
        }
    };
    // The collapse time falls monotonically with the seed: at C = 1 it is 2t_ta > t_ta.
    let mut upper = 2.0;
    while excess(upper) > 0.0 {
        upper *= 2.0;
        if upper > 1e6 {
            return Err(CollapseError::InvalidArgument {
                name: "seed",
                value: seed,
                allowed: "a seed whose no-crossing limit is below 1e6",
            });
        }
    }
    let options = numerics::Brent {
        x_relative: LIMIT_TOL,
        f_absolute: LIMIT_TOL,
        ..numerics::Brent::default()
    };
    let root = numerics::brent(&mut excess, 1.0, upper, options);
    if let Some(e) = failure {
        return Err(e.into());
    }
    root.map_err(|_| CollapseError::RootNotFound {
        what: "no-crossing limit (eq:t_ta_max)",
    })
}

/// (δ̄_i(0)/δ̄_i(R_i))_max at collapse redshift `z_c`, with the exact seed.
///
/// # Errors
/// As [`max_central_ratio`], and when the seed cannot be found for `z_c`.
pub fn max_central_ratio_at(cosmo: &Cosmology, z_c: f64) -> Result<f64, CollapseError> {
    let seed = cosmo::seed_exact(cosmo, z_c)?;
    max_central_ratio(cosmo, seed)
}
