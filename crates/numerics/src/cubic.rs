//! Real roots of a cubic a₃x³ + a₂x² + a₁x + a₀ (eq:cubic_ta, eq:cubic_gen).
//!
//! The closed form (Cardano for one real root, Viète's trigonometric form for three, the
//! cancellation-free quadratic formula when a₃ = 0) gives starting values that safeguarded
//! Newton steps polish; the polish restores full precision when a₃ is small compared with
//! the other coefficients (the Ω_Λ → 0 limit of eq:cubic_ta).
//!
//! ```
//! // (x − 1)(x − 2)(x + 3) = x³ − 7x + 6
//! let r = numerics::real_roots(1.0, 0.0, -7.0, 6.0);
//! assert_eq!(r.len(), 3);
//! assert!((r[0] + 3.0).abs() < 1e-14 && (r[2] - 2.0).abs() < 1e-14);
//! assert_eq!(numerics::smallest_positive_root(1.0, 0.0, -7.0, 6.0), Some(r[1]));
//! ```

use std::f64::consts::PI;

/// Newton polishing steps per root; quadratic convergence needs 2–3 from the closed form.
const POLISH_STEPS: usize = 8;

fn eval(a3: f64, a2: f64, a1: f64, a0: f64, x: f64) -> (f64, f64) {
    let p = ((a3 * x + a2) * x + a1) * x + a0;
    let dp = (3.0 * a3 * x + 2.0 * a2) * x + a1;
    (p, dp)
}

/// Newton steps from `x`, each kept only if it reduces |p|.
fn polish(a3: f64, a2: f64, a1: f64, a0: f64, mut x: f64) -> f64 {
    let (mut p, mut dp) = eval(a3, a2, a1, a0, x);
    for _ in 0..POLISH_STEPS {
        if p == 0.0 || dp == 0.0 {
            break;
        }
        let xn = x - p / dp;
        let (pn, dpn) = eval(a3, a2, a1, a0, xn);
        if pn.is_nan() || pn.abs() >= p.abs() {
            break;
        }
        x = xn;
        p = pn;
        dp = dpn;
    }
    x
}

/// All real roots of a₃x³ + a₂x² + a₁x + a₀ = 0, sorted ascending, each Newton-polished.
///
/// Degenerate leading coefficients fall back to the quadratic or linear case; a double root
/// is reported once. Non-finite coefficients or the zero polynomial give no roots.
pub fn real_roots(a3: f64, a2: f64, a1: f64, a0: f64) -> Vec<f64> {
    if ![a3, a2, a1, a0].iter().all(|c| c.is_finite()) {
        return Vec::new();
    }
    let raw = if a3 == 0.0 {
        quadratic_roots(a2, a1, a0)
    } else {
        cubic_roots(a2 / a3, a1 / a3, a0 / a3)
    };
    let mut out: Vec<f64> = raw
        .into_iter()
        .filter(|x| x.is_finite())
        .map(|x| polish(a3, a2, a1, a0, x))
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// Roots of a₂x² + a₁x + a₀ (a₂ = 0: linear), without the cancellation of −a₁ ± √disc.
fn quadratic_roots(a2: f64, a1: f64, a0: f64) -> Vec<f64> {
    if a2 == 0.0 {
        return if a1 == 0.0 {
            Vec::new()
        } else {
            vec![-a0 / a1]
        };
    }
    let disc = a1 * a1 - 4.0 * a2 * a0;
    if disc < 0.0 {
        return Vec::new();
    }
    let q = -0.5 * (a1 + disc.sqrt().copysign(a1));
    if q == 0.0 {
        // a₁ = a₀ = 0: the double root 0.
        return vec![0.0];
    }
    vec![q / a2, a0 / q]
}

/// Roots of the monic x³ + bx² + cx + d: x = t − b/3 with t³ + pt + q = 0.
fn cubic_roots(b: f64, c: f64, d: f64) -> Vec<f64> {
    let shift = b / 3.0;
    let p = c - b * shift;
    let q = (2.0 * shift * shift - c) * shift + d;
    let half_q = 0.5 * q;
    let third_p = p / 3.0;
    let disc = half_q * half_q + third_p * third_p * third_p;
    if disc > 0.0 {
        // One real root (Cardano), with the larger cube root formed without cancellation.
        let u = (-half_q - disc.sqrt().copysign(half_q)).cbrt();
        let t = if u == 0.0 { 0.0 } else { u - third_p / u };
        vec![t - shift]
    } else if p == 0.0 {
        vec![-shift]
    } else {
        // Three real roots (Viète): t = 2√(−p/3) cos(φ/3 − 2πk/3).
        let r = (-third_p).sqrt();
        let phi = (-half_q / (r * r * r)).clamp(-1.0, 1.0).acos();
        (0..3)
            .map(|k| 2.0 * r * (phi / 3.0 - 2.0 * PI * f64::from(k) / 3.0).cos() - shift)
            .collect()
    }
}

/// The smallest strictly positive real root of a₃x³ + a₂x² + a₁x + a₀ = 0, if any.
#[doc(alias = "x_ta")]
pub fn smallest_positive_root(a3: f64, a2: f64, a1: f64, a0: f64) -> Option<f64> {
    real_roots(a3, a2, a1, a0).into_iter().find(|&x| x > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Residual bound relative to the size of the largest term, a few ulp.
    const RESIDUAL_TOL: f64 = 1e-13;

    fn residual(a3: f64, a2: f64, a1: f64, a0: f64, x: f64) -> f64 {
        let scale = (a3 * x * x * x).abs() + (a2 * x * x).abs() + (a1 * x).abs() + a0.abs();
        eval(a3, a2, a1, a0, x).0.abs() / scale
    }

    #[test]
    fn zero_one_and_two_positive_roots() {
        // (x+1)(x+2)(x+3): none positive.
        assert_eq!(smallest_positive_root(1.0, 6.0, 11.0, 6.0), None);
        // (x−1)(x+2)(x+3) = x³ + 4x² + x − 6: one positive root, 1.
        let r = smallest_positive_root(1.0, 4.0, 1.0, -6.0).unwrap();
        assert!((r - 1.0).abs() < 1e-15);
        // (x−0.5)(x−4)(x+4.5) = x³ − 18.25x + 9: two positive roots, smallest 0.5.
        let r = smallest_positive_root(1.0, 0.0, -18.25, 9.0).unwrap();
        assert!((r - 0.5).abs() < 1e-15);
        // Linear fallback (a₃ = a₂ = 0): 2x − 1.
        assert_eq!(smallest_positive_root(0.0, 0.0, 2.0, -1.0), Some(0.5));
    }

    #[test]
    fn tiny_leading_coefficient_keeps_the_small_root() {
        // ε x³ − x + 1 with ε = 1e-14: the small root is 1 + ε + 3ε² + … (series in ε).
        let eps = 1e-14;
        let r = smallest_positive_root(eps, 0.0, -1.0, 1.0).unwrap();
        assert!((r - (1.0 + eps)).abs() < 1e-15, "{r}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn roots_satisfy_the_cubic(r1 in -5.0..5.0f64, r2 in -5.0..5.0f64, r3 in -5.0..5.0f64,
                                   lead in 0.1..10.0f64) {
            // Build the cubic from its roots: every returned root must be a root.
            let (a2, a1, a0) = (-(r1 + r2 + r3), r1 * r2 + r1 * r3 + r2 * r3, -r1 * r2 * r3);
            let roots = real_roots(lead, lead * a2, lead * a1, lead * a0);
            prop_assert!(!roots.is_empty());
            for &x in &roots {
                prop_assert!(residual(lead, lead * a2, lead * a1, lead * a0, x) < RESIDUAL_TOL);
            }
            prop_assert!(roots.windows(2).all(|w| w[0] < w[1]));
        }
    }
}
