//! Tanh-sinh (double-exponential) quadrature on a finite interval, generic over the value of
//! the integrand, so that several integrals over one expensive function share every node.
//!
//! With x = (a+b)/2 + (b−a)/2·tanh(π/2 sinh t) the integrand decays double-exponentially in
//! t, which makes the trapezoidal rule in t converge geometrically in the number of nodes,
//! also for integrable algebraic or logarithmic singularities at a or b. The distance of a
//! node to the nearer end, (b−a)/(e^{π sinh|t|}+1), is formed directly rather than as a
//! difference, so nodes can approach an end to ~1e-300 without losing it (a `c·t + d` form
//! gives ∫₀¹ x^{−1/2} dx = 2 − 8e-9). The step is halved from h = 1/2, each level reusing
//! the previous nodes, until the change between levels is below the tolerance.
//!
//! ```
//! use numerics::TanhSinh;
//! // ∫₀¹ x^{-1/2} dx = 2 and ∫₀¹ ln x dx = −1 at once.
//! let e = TanhSinh::default()
//!     .integrate(0.0, 1.0, |x| Ok::<_, ()>([x.powf(-0.5), x.ln()]))
//!     .unwrap();
//! assert!(e.converged);
//! assert!((e.value[0] - 2.0).abs() < 1e-13 && (e.value[1] + 1.0).abs() < 1e-14);
//! ```

use std::f64::consts::FRAC_PI_2;

/// The value of an integrand: a number or a fixed set of numbers integrated together.
pub trait Integrand: Copy {
    /// The zero value.
    fn zero() -> Self;
    /// `self += weight · value`.
    fn add_scaled(&mut self, weight: f64, value: &Self);
    /// `self · factor`.
    fn scaled(&self, factor: f64) -> Self;
    /// The change from `previous` to `self`, relative to the size of `self`; for several
    /// components, the largest change relative to the largest component (a component far
    /// below the others, such as a kinetic energy ~1e-15 of the potential, is then held to
    /// the tolerance in the units of the largest, not of its own size).
    fn relative_change(&self, previous: &Self) -> f64;
    /// Whether every component is finite.
    fn is_finite(&self) -> bool;
}

impl Integrand for f64 {
    fn zero() -> Self {
        0.0
    }
    fn add_scaled(&mut self, weight: f64, value: &Self) {
        *self += weight * value;
    }
    fn scaled(&self, factor: f64) -> Self {
        self * factor
    }
    fn relative_change(&self, previous: &Self) -> f64 {
        (self - previous).abs() / self.abs().max(f64::MIN_POSITIVE)
    }
    fn is_finite(&self) -> bool {
        f64::is_finite(*self)
    }
}

impl<const N: usize> Integrand for [f64; N] {
    fn zero() -> Self {
        [0.0; N]
    }
    fn add_scaled(&mut self, weight: f64, value: &Self) {
        for (s, v) in self.iter_mut().zip(value) {
            *s += weight * v;
        }
    }
    fn scaled(&self, factor: f64) -> Self {
        self.map(|s| s * factor)
    }
    fn relative_change(&self, previous: &Self) -> f64 {
        let scale = self.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        let change = self
            .iter()
            .zip(previous)
            .fold(0.0, |m: f64, (c, p)| m.max((c - p).abs()));
        change / scale.max(f64::MIN_POSITIVE)
    }
    fn is_finite(&self) -> bool {
        self.iter().all(|v| v.is_finite())
    }
}

/// A tanh-sinh rule: where its nodes stop and when it stops refining.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TanhSinh {
    /// Nodes run to |t| ≤ t_max; a node at t lies e^{−π sinh t} of the interval from an end
    /// (t_max = 4: 1e-37; t_max = 6: 1e-275, for integrable singularities as strong as
    /// x^{−2/3} whose tail beyond would otherwise matter).
    pub t_max: f64,
    /// Relative change between levels below which the estimate counts as converged
    /// ([`Integrand::relative_change`]); the error after that level is then about its square.
    pub tolerance: f64,
    /// First level (step 2^{−level}/2) whose change is trusted.
    pub min_level: u32,
    /// Last level tried.
    pub max_level: u32,
}

impl Default for TanhSinh {
    /// t_max = 6, tolerance 1e-12, levels 1 to 9 (step 1/1024).
    fn default() -> Self {
        Self {
            t_max: 6.0,
            tolerance: 1e-12,
            min_level: 1,
            max_level: 9,
        }
    }
}

/// The result of [`TanhSinh::integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate<V> {
    /// The integral at the last level.
    pub value: V,
    /// The relative change between the last two levels.
    pub change: f64,
    /// Whether `change` fell below the tolerance (false: `max_level` was reached first).
    pub converged: bool,
}

impl TanhSinh {
    /// ∫_a^b f. `f` is never evaluated at a or b, nor at nodes whose distance to an end has
    /// underflowed; its errors are passed through. Nodes keep their full distance to an end
    /// at 0; next to a non-zero end they are rounded to its ulp (put a singularity at 0). A non-finite value is summed as it is (the
    /// estimate is then not finite and not converged): the caller decides what it means.
    ///
    /// # Errors
    /// The first error `f` returns.
    pub fn integrate<V: Integrand, E>(
        &self,
        a: f64,
        b: f64,
        mut f: impl FnMut(f64) -> Result<V, E>,
    ) -> Result<Estimate<V>, E> {
        let half = 0.5 * (b - a);
        if half == 0.0 {
            return Ok(Estimate {
                value: V::zero(),
                change: 0.0,
                converged: true,
            });
        }
        let mut h = 0.5;
        let mut sum = V::zero();
        self.add_nodes(&mut f, &mut sum, a, b, h, 0, 1)?;
        let mut estimate = sum.scaled(h * half);
        let mut change = f64::INFINITY;
        for level in 1..=self.max_level {
            h *= 0.5;
            self.add_nodes(&mut f, &mut sum, a, b, h, 1, 2)?;
            let next = sum.scaled(h * half);
            change = next.relative_change(&estimate);
            estimate = next;
            if level >= self.min_level && change <= self.tolerance {
                return Ok(Estimate {
                    value: estimate,
                    change,
                    converged: estimate.is_finite(),
                });
            }
        }
        Ok(Estimate {
            value: estimate,
            change,
            converged: false,
        })
    }

    /// Adds weight·f at t = ±(first + k·stride)·h, k = 0, 1, … (t = 0 once) up to t_max.
    #[allow(clippy::too_many_arguments)]
    fn add_nodes<V: Integrand, E>(
        &self,
        f: &mut impl FnMut(f64) -> Result<V, E>,
        sum: &mut V,
        a: f64,
        b: f64,
        h: f64,
        first: u32,
        stride: u32,
    ) -> Result<(), E> {
        let half = 0.5 * (b - a);
        let mut k = first;
        loop {
            let t = f64::from(k) * h;
            if t > self.t_max {
                return Ok(());
            }
            let u = FRAC_PI_2 * t.sinh();
            let e = (-2.0 * u).exp();
            // Distance to the nearer end in units of half the interval: 1 − tanh u.
            let delta = 2.0 * e / (1.0 + e);
            // dx/dt / half = (π/2) cosh t sech² u.
            let weight = FRAC_PI_2 * t.cosh() * 4.0 * e / ((1.0 + e) * (1.0 + e));
            if delta > 0.0 && weight > 0.0 {
                if k == 0 {
                    sum.add_scaled(weight, &f(a + half)?);
                } else {
                    sum.add_scaled(weight, &f(a + half * delta)?);
                    sum.add_scaled(weight, &f(b - half * delta)?);
                }
            }
            k += stride;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Double precision on O(1) results, a few ulps of the node sums.
    const QUAD_TOL: f64 = 2e-15;

    #[test]
    fn polynomial_and_singular_integrands() {
        // ∫₀¹ x⁴ = 1/5; ∫₀¹ x^{-2/3} = 3; ∫₀¹ ln x = −1 (closed forms).
        let e = TanhSinh::default()
            .integrate(0.0, 1.0, |x| {
                Ok::<_, ()>([x.powi(4), x.powf(-2.0 / 3.0), x.ln()])
            })
            .unwrap();
        assert!(e.converged);
        assert!((e.value[0] - 0.2).abs() < QUAD_TOL);
        // x^{-2/3}: the tail beyond t_max = 6 is ~(1e-275)^{1/3}, but rounding of the nodes'
        // function values near 0 limits it to ~1e-12.
        assert!((e.value[1] - 3.0).abs() < 1e-11, "{}", e.value[1]);
        assert!((e.value[2] + 1.0).abs() < QUAD_TOL);
    }

    #[test]
    fn scalar_on_a_longer_interval() {
        // ∫₀² 1/√x dx = 2√2, singular at the lower end.
        let e = TanhSinh::default()
            .integrate(0.0, 2.0, |x| Ok::<_, ()>(1.0 / x.sqrt()))
            .unwrap();
        assert!(
            (e.value - 2.0 * 2f64.sqrt()).abs() < 4.0 * QUAD_TOL,
            "{}",
            e.value
        );
    }

    #[test]
    fn errors_pass_through_and_non_finite_is_not_converged() {
        let r = TanhSinh::default().integrate(0.0, 1.0, |_| Err::<f64, _>("bad"));
        assert_eq!(r, Err("bad"));
        let e = TanhSinh::default()
            .integrate(0.0, 1.0, |x| {
                Ok::<_, ()>(if x < 0.5 { f64::NAN } else { 1.0 })
            })
            .unwrap();
        assert!(!e.converged);
    }

    #[test]
    fn relative_change_of_components_uses_the_largest() {
        // A component 1e-15 of the others changing by 1e-20 is a relative change of 1e-20.
        let now = [1.0, 1e-15];
        let before = [1.0, 1e-15 + 1e-20];
        assert!(now.relative_change(&before) < 2e-20);
    }
}
