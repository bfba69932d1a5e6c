//! Fixed Gauss–Legendre rules and composite panels used by every integral of the crate.
//!
//! The integrands here (spectral moments, window oscillations, curvature weights) are smooth
//! inside panels chosen to resolve their scales, so a fixed 8-point rule per panel converges
//! far below 1e-12; the tests check this by halving the panels.

use std::sync::OnceLock;

/// Number of Gauss–Legendre points per panel.
pub(crate) const GL_POINTS: usize = 8;

/// Nodes (on [-1, 1]) and weights of the `GL_POINTS`-point Gauss–Legendre rule.
pub(crate) fn gauss_legendre() -> &'static ([f64; GL_POINTS], [f64; GL_POINTS]) {
    static RULE: OnceLock<([f64; GL_POINTS], [f64; GL_POINTS])> = OnceLock::new();
    RULE.get_or_init(|| {
        let rule = numerics::GaussLegendre::<GL_POINTS>::compute();
        (rule.x, rule.w)
    })
}

/// Appends the nodes and weights of the 8-point rule on [a, b] to `nodes`/`weights`.
pub(crate) fn push_panel(a: f64, b: f64, nodes: &mut Vec<f64>, weights: &mut Vec<f64>) {
    let (x, w) = gauss_legendre();
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    for (xi, wi) in x.iter().zip(w) {
        nodes.push(mid + half * xi);
        weights.push(half * wi);
    }
}

/// ∫_a^b f with `panels` equal 8-point Gauss–Legendre panels (test reference).
#[cfg(test)]
pub(crate) fn integrate_panels(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let (x, w) = gauss_legendre();
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let lo = a + h * p as f64;
        let mid = lo + 0.5 * h;
        let mut s = 0.0;
        for (xi, wi) in x.iter().zip(w) {
            s += wi * f(mid + 0.5 * h * xi);
        }
        sum += 0.5 * h * s;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An 8-point rule is exact for polynomials of degree ≤ 15 (Gauss–Legendre theory).
    const EXACT_POLY_TOL: f64 = 1e-14;

    #[test]
    fn rule_integrates_degree_15_exactly() {
        for deg in 0..=15 {
            let got = integrate_panels(|x| x.powi(deg), 0.0, 1.0, 1);
            let want = 1.0 / (deg as f64 + 1.0);
            assert!(
                (got - want).abs() < EXACT_POLY_TOL,
                "degree {deg}: {got} vs {want}"
            );
        }
    }

    /// Composite rule on a transcendental integrand: ∫_0^π sin = 2.
    #[test]
    fn composite_rule_sine() {
        let got = integrate_panels(f64::sin, 0.0, std::f64::consts::PI, 4);
        assert!((got - 2.0).abs() < EXACT_POLY_TOL);
    }
}
