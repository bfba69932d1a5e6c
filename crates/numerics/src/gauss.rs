//! Fixed Gauss–Legendre rules and a small adaptive driver built on them.
//!
//! For integrands made analytic on the interval by a substitution (as `cosmo` does for
//! eq:def_I, eq:friedmann and the growth integral) a fixed rule converges geometrically: one
//! 20-node panel reaches ~1e-16 where tanh-sinh spent 385 evaluations per half of
//! 𝓘(0, 𝔵_TA) for ~1e-14, and a fixed rule needs no allocation in hot loops. The adaptive
//! driver only has to bisect where an integrand varies on a short scale.

use std::sync::OnceLock;

/// Number of nodes of the shared rule [`rule20`]: exact for polynomials of degree 39.
pub const NODES: usize = 20;

/// Nodes `x` on [−1, 1] and weights `w` of an `N`-point Gauss–Legendre rule.
#[derive(Debug, Clone, Copy)]
pub struct GaussLegendre<const N: usize> {
    /// Nodes on [−1, 1], descending.
    pub x: [f64; N],
    /// Weights, summing to 2.
    pub w: [f64; N],
}

impl<const N: usize> GaussLegendre<N> {
    /// Computes the rule by Newton's method on the Legendre recurrence (nodes to ~1 ulp).
    pub fn compute() -> Self {
        let mut x = [0.0; N];
        let mut w = [0.0; N];
        let n = N as f64;
        for i in 0..N {
            // Tricomi's initial guess for the i-th root, counted from +1.
            let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre(N, z);
                dp = d;
                let dz = p / d;
                z -= dz;
                if dz.abs() <= 1e-16 * z.abs().max(1e-3) {
                    break;
                }
            }
            let (_, d) = legendre(N, z);
            if d.is_finite() {
                dp = d;
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
        Self { x, w }
    }

    /// ∫_a^b f over one panel with this rule.
    #[inline]
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let c = 0.5 * (a + b);
        let h = 0.5 * (b - a);
        let mut sum = 0.0;
        for (&x, &w) in self.x.iter().zip(self.w.iter()) {
            sum += w * f(c + h * x);
        }
        sum * h
    }
}

/// P_n(z) and P_n'(z) by the three-term recurrence.
fn legendre(n: usize, z: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = z;
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let n = n as f64;
    let dp = n * (z * p1 - p0) / (z * z - 1.0);
    (p1, dp)
}

/// The shared 20-point rule, computed once.
pub fn rule20() -> &'static GaussLegendre<NODES> {
    static RULE: OnceLock<GaussLegendre<NODES>> = OnceLock::new();
    RULE.get_or_init(GaussLegendre::compute)
}

/// Deepest bisection level of [`adaptive`]; 2⁻⁴⁰ of the interval is far below any scale of
/// the crate's smooth integrands.
const MAX_DEPTH: u32 = 40;
/// Round-off floor of a panel comparison, in ulps of the panel sums.
const ROUNDOFF_ULPS: f64 = 16.0;

/// ∫_a^b f by recursive bisection with the 20-point rule until a panel and its two halves
/// agree to `abs_tol` (halved at each level). Returns `None` if a panel fails to settle at
/// depth 40 (`MAX_DEPTH`) or the integrand is not finite.
pub fn adaptive(f: &impl Fn(f64) -> f64, a: f64, b: f64, rel_tol: f64) -> Option<f64> {
    let gl = rule20();
    let whole = gl.integrate(a, b, f);
    if !whole.is_finite() {
        return None;
    }
    let abs_tol = rel_tol * whole.abs().max(f64::MIN_POSITIVE);
    refine(gl, f, a, b, whole, abs_tol, 0)
}

fn refine(
    gl: &GaussLegendre<NODES>,
    f: &impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    whole: f64,
    abs_tol: f64,
    depth: u32,
) -> Option<f64> {
    let m = 0.5 * (a + b);
    let left = gl.integrate(a, m, f);
    let right = gl.integrate(m, b, f);
    let halves = left + right;
    if !halves.is_finite() {
        return None;
    }
    // Accept at the requested tolerance, or once the difference is at the round-off of the
    // 40-term sums (a tolerance halved at every level would otherwise ask for the impossible).
    let roundoff = ROUNDOFF_ULPS * f64::EPSILON * (left.abs() + right.abs());
    if (halves - whole).abs() <= abs_tol.max(roundoff) {
        return Some(halves);
    }
    if depth >= MAX_DEPTH {
        return None;
    }
    let l = refine(gl, f, a, m, left, 0.5 * abs_tol, depth + 1)?;
    let r = refine(gl, f, m, b, right, 0.5 * abs_tol, depth + 1)?;
    Some(l + r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off level for sums of 20 terms of order one.
    const RULE_TOL: f64 = 1e-14;

    #[test]
    fn weights_sum_to_two_and_rule_is_exact_to_degree_39() {
        // ∫_{-1}^{1} x^k dx = 2/(k+1) for even k, 0 for odd k: exact for k ≤ 2N − 1 = 39.
        let gl = rule20();
        for k in 0..=39u32 {
            let exact = if k % 2 == 0 {
                2.0 / (k as f64 + 1.0)
            } else {
                0.0
            };
            let q = gl.integrate(-1.0, 1.0, |x| x.powi(k as i32));
            assert!((q - exact).abs() < RULE_TOL, "k = {k}: {q} vs {exact}");
        }
    }

    #[test]
    fn adaptive_resolves_a_narrow_peak() {
        // ∫_0^1 ε/(x² + ε²) dx = atan(1/ε): a Lorentzian of width 1e-4 at the end point.
        let eps = 1e-4;
        let q = adaptive(&|x: f64| eps / (x * x + eps * eps), 0.0, 1.0, 1e-13).unwrap();
        let exact = (1.0 / eps).atan();
        assert!((q / exact - 1.0).abs() < 1e-12, "{q} vs {exact}");
    }
}
