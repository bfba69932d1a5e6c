//! Brent's method: a bracketed root by inverse quadratic interpolation, safeguarded by
//! bisection (R. P. Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4).
//!
//! One function evaluation per iteration: the `roots` crate's version re-evaluates the
//! function at both bracket ends every iteration, which doubles the cost when every
//! evaluation is an orbit or an integral.
//!
//! ```
//! use numerics::{Brent, brent};
//! let r = brent(|x| x * x - 2.0, 1.0, 2.0, Brent::default()).unwrap();
//! assert!((r - 2f64.sqrt()).abs() < 1e-15);
//! ```

/// When Brent's method stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brent {
    /// Relative bracket tolerance: stop when half the bracket is below
    /// `x_relative`·|x| + `x_absolute`.
    pub x_relative: f64,
    /// Absolute bracket tolerance (guards roots at 0).
    pub x_absolute: f64,
    /// Stop when |f(x)| ≤ this (0: only an exact zero stops early).
    pub f_absolute: f64,
    /// Most iterations.
    pub max_iterations: usize,
}

impl Default for Brent {
    /// To the last bits of x: 2ε relative, no residual test, 200 iterations.
    fn default() -> Self {
        Self {
            x_relative: 2.0 * f64::EPSILON,
            x_absolute: 1e-300,
            f_absolute: 0.0,
            max_iterations: 200,
        }
    }
}

/// Why [`brent`] found no root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BrentError {
    /// f(lo) and f(hi) have the same sign (or one is NaN).
    NotBracketed {
        /// Bracket ends and their values.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// f(lo).
        f_lo: f64,
        /// f(hi).
        f_hi: f64,
    },
    /// f returned a non-finite value inside the bracket.
    NonFinite {
        /// Where.
        x: f64,
    },
    /// The iteration limit was reached.
    NoConvergence {
        /// The last iterate.
        x: f64,
        /// f there.
        f: f64,
    },
}

impl std::fmt::Display for BrentError {
    fn fmt(&self, out: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotBracketed { lo, hi, f_lo, f_hi } => write!(
                out,
                "no sign change on [{lo}, {hi}] (f = {f_lo:e} and {f_hi:e})"
            ),
            Self::NonFinite { x } => write!(out, "the function is not finite at {x}"),
            Self::NoConvergence { x, f } => {
                write!(out, "no convergence (last x = {x}, f = {f:e})")
            }
        }
    }
}

impl std::error::Error for BrentError {}

/// A root of `f` in [lo, hi], where f(lo) and f(hi) differ in sign (or one is zero).
///
/// # Errors
/// [`BrentError`]: no sign change, a non-finite value, or too many iterations.
pub fn brent(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    options: Brent,
) -> Result<f64, BrentError> {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || (fa > 0.0) == (fb > 0.0) {
        return Err(BrentError::NotBracketed {
            lo,
            hi,
            f_lo: fa,
            f_hi: fb,
        });
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..options.max_iterations {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = options.x_relative * b.abs() + options.x_absolute;
        let m = 0.5 * (c - b);
        if fb == 0.0 || fb.abs() <= options.f_absolute || m.abs() <= tol {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(BrentError::NonFinite { x: b });
        }
    }
    Err(BrentError::NoConvergence { x: b, f: fb })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_smooth_functions_and_one_evaluation_per_step() {
        // cos x = x at 0.7390851332151607 (the Dottie number).
        let mut calls = 0;
        let r = brent(
            |x| {
                calls += 1;
                x.cos() - x
            },
            0.0,
            1.0,
            Brent::default(),
        )
        .unwrap();
        assert!((r - 0.739_085_133_215_160_7).abs() < 2e-16);
        // Superlinear convergence: far fewer calls than the ~52 of bisection.
        assert!(calls < 15, "{calls}");
    }

    #[test]
    fn failures_are_reported() {
        assert!(matches!(
            brent(|x| x * x + 1.0, -1.0, 1.0, Brent::default()),
            Err(BrentError::NotBracketed { .. })
        ));
        assert!(matches!(
            brent(
                |x| if x > 0.3 { f64::NAN } else { x - 0.5 },
                0.0,
                0.2,
                Brent::default()
            ),
            Err(BrentError::NotBracketed { .. })
        ));
    }
}
