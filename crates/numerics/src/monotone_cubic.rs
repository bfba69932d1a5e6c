//! Steffen's monotone piecewise-cubic Hermite interpolation.
//!
//! M. Steffen, A&A 239, 443 (1990): the node slopes are limited so the interpolant is C¹,
//! has no extrema between nodes (monotone wherever the data are), and stays within the
//! range of the neighbouring data (`profiles` uses it for the tabulated initial shape and the
//! log-log tabulated final density).

/// A C¹ monotonicity-preserving cubic through (xₖ, yₖ), xₖ strictly increasing, ≥ 3 nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct MonotoneCubic {
    x: Vec<f64>,
    y: Vec<f64>,
    slope: Vec<f64>,
}

/// Steffen's limited slope (his eq. 11): [sign s_left + sign s_right]·min(|s_left|, |s_right|,
/// |p|/2), from the neighbouring secants and the slope p of the parabola through three nodes.
fn limited(s_left: f64, s_right: f64, p: f64) -> f64 {
    if s_left * s_right <= 0.0 {
        0.0
    } else {
        2.0 * s_left.signum() * s_left.abs().min(s_right.abs()).min(0.5 * p.abs())
    }
}

/// Steffen's end slope from the first two intervals (h0, s0 the end interval).
fn end_slope(h0: f64, h1: f64, s0: f64, s1: f64) -> f64 {
    let p = s0 * (1.0 + h0 / (h0 + h1)) - s1 * h0 / (h0 + h1);
    if p * s0 <= 0.0 {
        0.0
    } else if p.abs() > 2.0 * s0.abs() {
        2.0 * s0
    } else {
        p
    }
}

impl MonotoneCubic {
    /// Builds the interpolant; the caller guarantees ≥ 3 finite nodes with increasing x.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|p| p[1] - p[0]).collect();
        let s: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
        let mut slope = vec![0.0; n];
        for k in 1..n - 1 {
            let p = (s[k - 1] * h[k] + s[k] * h[k - 1]) / (h[k - 1] + h[k]);
            slope[k] = limited(s[k - 1], s[k], p);
        }
        slope[0] = end_slope(h[0], h[1], s[0], s[1]);
        slope[n - 1] = end_slope(h[n - 2], h[n - 3], s[n - 2], s[n - 3]);
        Self { x, y, slope }
    }

    /// Interval index k with x_k ≤ t ≤ x_{k+1} (t clamped to the table).
    fn interval(&self, t: f64) -> usize {
        let k = self.x.partition_point(|&xk| xk <= t);
        k.clamp(1, self.x.len() - 1) - 1
    }

    /// Hermite basis at t: (k, h, τ) with τ ∈ [0, 1] the position in interval k.
    fn locate(&self, t: f64) -> (usize, f64, f64) {
        let t = t.clamp(self.x[0], self.x[self.x.len() - 1]);
        let k = self.interval(t);
        let h = self.x[k + 1] - self.x[k];
        (k, h, (t - self.x[k]) / h)
    }

    /// Interpolated value.
    pub fn value(&self, t: f64) -> f64 {
        let (k, h, tau) = self.locate(t);
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let (m0, m1) = (self.slope[k] * h, self.slope[k + 1] * h);
        let tau2 = tau * tau;
        let tau3 = tau2 * tau;
        (2.0 * tau3 - 3.0 * tau2 + 1.0) * y0
            + (tau3 - 2.0 * tau2 + tau) * m0
            + (-2.0 * tau3 + 3.0 * tau2) * y1
            + (tau3 - tau2) * m1
    }

    /// Derivative of the interpolant (continuous: the interpolant is C¹).
    pub fn derivative(&self, t: f64) -> f64 {
        let (k, h, tau) = self.locate(t);
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let (m0, m1) = (self.slope[k] * h, self.slope[k + 1] * h);
        let tau2 = tau * tau;
        ((6.0 * tau2 - 6.0 * tau) * (y0 - y1)
            + (3.0 * tau2 - 4.0 * tau + 1.0) * m0
            + (3.0 * tau2 - 2.0 * tau) * m1)
            / h
    }

    /// Slope at the first node.
    pub fn first_slope(&self) -> f64 {
        self.slope[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exactness on data a cubic Hermite reproduces, to rounding.
    const ROUNDING: f64 = 1e-14;

    #[test]
    fn reproduces_a_straight_line() {
        // Steffen's slopes equal the common secant on linear data, so the cubic is the line.
        let x = vec![0.0, 0.1, 0.35, 0.6, 1.0];
        let y: Vec<f64> = x.iter().map(|t| 2.0 - 0.7 * t).collect();
        let f = MonotoneCubic::new(x, y);
        for t in [0.0, 0.05, 0.3, 0.77, 1.0] {
            assert!((f.value(t) - (2.0 - 0.7 * t)).abs() < ROUNDING);
            assert!((f.derivative(t) + 0.7).abs() < ROUNDING);
        }
    }

    #[test]
    fn stays_monotone_on_a_step() {
        // A step that an unlimited cubic spline overshoots; Steffen stays within [0, 1].
        let x = vec![0.0, 0.2, 0.4, 0.45, 0.6, 1.0];
        let y = vec![1.0, 1.0, 0.95, 0.1, 0.0, 0.0];
        let f = MonotoneCubic::new(x, y);
        let mut last = f.value(0.0);
        for i in 1..=1000 {
            let v = f.value(f64::from(i) / 1000.0);
            assert!(
                v <= last && (0.0..=1.0).contains(&v),
                "at {i}: {v} after {last}"
            );
            last = v;
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        // Central difference of the value, step 1e-6: truncation ~1e-12, rounding ~1e-10.
        let x = vec![0.0, 0.3, 0.5, 0.8, 1.0];
        let y = vec![3.0, 2.2, 1.9, 1.2, 1.0];
        let f = MonotoneCubic::new(x, y);
        for t in [0.1, 0.42, 0.65, 0.9] {
            let fd = (f.value(t + 1e-6) - f.value(t - 1e-6)) / 2e-6;
            assert!((f.derivative(t) - fd).abs() < 1e-8, "t = {t}");
        }
    }
}
