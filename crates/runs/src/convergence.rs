//! Convergence estimates of shell points (issue 13): the `[shells]` keys `convergence`,
//! `tolerance`, `max_shells`, `min_safety`, the companion points of a shell point and the
//! error columns computed from the three records.
//!
//! With `convergence = "estimate"` every point that may run the shell code has two companion
//! points, both at ⌊N/2⌋ shells, one at the point's safety factors and one at twice every
//! safety factor (`deltac::convergence::companion_configs`), each its own keyed stored point (so resumable
//! and shared with any point of the same settings). When the results are assembled, the
//! point's record gets a Richardson estimate from the three (`ConvergenceEstimate`:
//! first order in 1/N from the point and the first companion, second in the safety factor
//! from the two companions): for Δ_c its signed error from each resolution, its total
//! absolute error and the
//! extrapolated value, the total error of R_vir/R_ta, Δ_c/Ω_m and the turn-around energies,
//! and `converged` against `tolerance`. After shell crossing 𝒰_ta and 𝒦_ta each carry a
//! chaotic part no Richardson step captures; their difference, which fixes Δ_c, converges at
//! those orders, so a crossing run is judged by its Δ_c estimate. With `"refine"` the point
//! itself doubles its dominant resolution (`deltac::convergence::refine_with` through the library's
//! evaluator) until the tolerance or a cap, and says which in `refine_stop`.

use deltac::convergence::{ConvergenceEstimate, Orders, Sample};

use crate::output::{Record, Scalar};
use crate::resolve::{Convergence, Point};

pub use crate::resolve::convergence_defaults as defaults;
pub use crate::schema::ConvergenceMode;

/// Whether `point`'s shell runs get companion points (`convergence = "estimate"`).
pub fn has_companions(point: &Point) -> bool {
    point
        .convergence
        .is_some_and(|c| c.mode == ConvergenceMode::Estimate)
        && point.shells.is_some()
}

/// The companion points of `point` (see the module documentation): with ⌊N/2⌋ shells, and
/// with ⌊N/2⌋ shells and every safety factor doubled, themselves without companions. `None`
/// where the point has none.
pub fn companions(point: &Point) -> Option<[Point; 2]> {
    if !has_companions(point) {
        return None;
    }
    let configs = deltac::convergence::companion_configs(point.shells.as_ref()?).ok()?;
    Some(configs.map(|config| Point {
        shells: Some(config),
        convergence: point.convergence.map(|c| Convergence {
            mode: ConvergenceMode::Off,
            ..c
        }),
        ..point.clone()
    }))
}

/// A shell record's sample for the estimate: its energies and resolution (`shells`,
/// `shell_safety`: the run's own, after any refinement).
fn sample(rec: &Record, which: &str) -> Result<Sample, String> {
    let get = |c: &str| {
        rec.num(c)
            .ok_or_else(|| format!("the {which} has no `{c}` (did the shell code run?)"))
    };
    if rec.get("method").csv() != "shells" {
        return Err(format!("the {which} did not run the shell code"));
    }
    Ok(Sample {
        energies: deltac::TurnaroundEnergies {
            potential: get("u_ta")?,
            kinetic: get("k_ta")?,
            lambda_potential: get("u_ta_lambda")?,
        },
        count: get("shells")? as usize,
        safety: get("shell_safety")?,
    })
}

/// Δ_c's error split exactly (`deltac::convergence::exact_delta_c_error`), where the point
/// has the energy identity's Δ_c and the Δ_c of its shells' starting energy B₀.
fn exact_delta_c_error(rec: &Record) -> Option<deltac::convergence::Estimate> {
    Some(deltac::convergence::exact_delta_c_error(
        rec.num("delta_c")?,
        rec.num("delta_c_identity")?,
        rec.num("delta_c_start")?,
    ))
}

/// Writes the estimate columns of `rec` (a shell point) from its companions' records
/// `fewer_shells` and `larger_step` (see the module documentation); `converged` is `yes`
/// when Δ_c's estimated error over its extrapolated value is within `tolerance`. Columns
/// that the three records do not all have (Δ_c before the virial stage) stay empty.
///
/// # Errors
/// A phrase naming the companion that is not a shell run of the expected resolution.
pub fn add_estimate(
    rec: &mut Record,
    fewer_shells: &Record,
    larger_step: &Record,
    tolerance: f64,
) -> Result<(), String> {
    let estimate = ConvergenceEstimate::combine(
        sample(rec, "point")?,
        sample(fewer_shells, "fewer-shells companion")?,
        sample(larger_step, "larger-step companion")?,
        Orders::default(),
    )
    .map_err(|e| e.to_string())?;
    let point = rec.clone();
    let of =
        |c: &str| Some(estimate.estimate(point.num(c)?, fewer_shells.num(c)?, larger_step.num(c)?));
    if let Some(d) = exact_delta_c_error(&point).or_else(|| of("delta_c")) {
        rec.set("delta_c_error", Scalar::Num(d.error()));
        rec.set("delta_c_error_shells", Scalar::Num(d.shells_error));
        rec.set("delta_c_error_safety", Scalar::Num(d.step_error));
        rec.set("delta_c_extrapolated", Scalar::Num(d.extrapolated()));
        let ok = d.relative_error() <= tolerance;
        rec.set("converged", Scalar::text(if ok { "yes" } else { "no" }));
    }
    for (column, quantity) in [
        ("delta_c_mean_error", "delta_c_mean"),
        ("radius_ratio_error", "radius_ratio"),
        ("u_ta_error", "u_ta"),
        ("k_ta_error", "k_ta"),
        ("u_ta_lambda_error", "u_ta_lambda"),
    ] {
        if let Some(e) = of(quantity) {
            rec.set(column, Scalar::Num(e.error()));
        }
    }
    Ok(())
}

/// Fills the convergence input columns of a results record of `point` that its stored
/// record leaves empty (with `estimate` and `off` the stored numbers do not depend on them,
/// so a point and its companions share files with the same shell settings under any policy).
pub fn add_policy(rec: &mut Record, point: &Point) {
    let Some(c) = point.convergence else { return };
    if c.mode == ConvergenceMode::Refine {
        return;
    }
    rec.set("convergence", Scalar::text(c.mode.name()));
    if c.mode == ConvergenceMode::Estimate {
        rec.set("tolerance", Scalar::Num(c.tolerance));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shell_record(n: u64, c: f64, delta_c: f64) -> Record {
        Record::from(vec![
            ("method", Scalar::text("shells")),
            ("shells", Scalar::Int(n)),
            ("shell_safety", Scalar::Num(c)),
            ("u_ta", Scalar::Num(2.0)),
            ("k_ta", Scalar::Num(0.5)),
            ("u_ta_lambda", Scalar::Num(0.9)),
            ("delta_c", Scalar::Num(delta_c)),
        ])
    }

    #[test]
    fn estimate_columns_recover_a_known_error_model() {
        // Δ_c = 100 + 1000/N + 10⁵ c² (first order in 1/N, second in c): runs at
        // (1000, 10⁻³), (500, 10⁻³), (500, 2·10⁻³) give E_N = 1, E_c = 0.1, Δ∞ = 100.
        let q = |n: f64, c: f64| 100.0 + 1000.0 / n + 1e5 * c * c;
        let mut rec = shell_record(1000, 1e-3, q(1000.0, 1e-3));
        let fewer = shell_record(500, 1e-3, q(500.0, 1e-3));
        let larger = shell_record(500, 2e-3, q(500.0, 2e-3));
        add_estimate(&mut rec, &fewer, &larger, 1e-3).unwrap();
        let close = |c: &str, want: f64| {
            let got = rec.num(c).unwrap();
            assert!((got - want).abs() < 1e-9, "{c}: {got} vs {want}");
        };
        close("delta_c_error_shells", 1.0);
        close("delta_c_error_safety", 0.1);
        close("delta_c_error", 1.1);
        close("delta_c_extrapolated", 100.0);
        // 1.1 % > 10⁻³; the energies did not change between the runs
        assert_eq!(rec.get("converged"), &Scalar::text("no"));
        close("u_ta_error", 0.0);
        assert_eq!(rec.get("radius_ratio_error"), &Scalar::Null);
        let mut loose = shell_record(1000, 1e-3, q(1000.0, 1e-3));
        add_estimate(&mut loose, &fewer, &larger, 0.02).unwrap();
        assert_eq!(loose.get("converged"), &Scalar::text("yes"));
    }

    #[test]
    fn a_companion_that_is_not_a_shell_run_is_named() {
        let mut rec = shell_record(1000, 1e-3, 100.0);
        let mut fewer = shell_record(500, 1e-3, 100.0);
        fewer.set("method", Scalar::text("analytic"));
        let larger = shell_record(500, 2e-3, 100.0);
        let e = add_estimate(&mut rec, &fewer, &larger, 1e-3).unwrap_err();
        assert!(e.contains("fewer-shells companion"), "{e}");
        // a companion with the wrong resolution is refused by shellsim's combination
        let e = add_estimate(&mut rec, &larger, &larger, 1e-3).unwrap_err();
        assert!(e.contains("fewer_shells.safety"), "{e}");
    }
}
