//! Spherical Bessel functions and the windows built from them, with small-argument series
//! where the closed forms cancel; and how far the windows reach in k, which sets the radii a
//! spectrum's k range covers (`PowerSpectrum::radius_range`, and the errors that quote it).

/// k_hi R_f ≥ 8 keeps the Gaussian window e^{−k²R_f²} ≤ e^{−64} at the spectrum's end.
pub const RADIUS_HIGH_K_FACTOR: f64 = 8.0;
/// k_lo R ≤ 0.01 keeps the missing low-k part of σ(R)² below ~1e-8 (it scales as (k_lo R)^{n+3}).
pub const RADIUS_LOW_K_FACTOR: f64 = 0.01;

/// Below this argument the closed forms lose more than ~1 digit; the series are used instead.
const SERIES_BELOW: f64 = 1.0;
/// Number of series terms: the first omitted term is < 1e-17 of the leading one for y < 1.
const SERIES_TERMS: usize = 10;

/// Below this argument [`quartic_window_moment`] uses its series: at y = 2 the closed form
/// cancels by a factor 3 only, and 14 series terms leave < 1e-18 of the sum.
const QUARTIC_SERIES_BELOW: f64 = 2.0;
/// Terms of the series of [`quartic_window_moment`].
const QUARTIC_SERIES_TERMS: i32 = 14;

/// 5∫₀¹ x⁴ W(yx) dx = 15[(3 − y²) sin y − 3y cos y]/y⁵ (1 at y = 0): the weight of one
/// k-mode of a top-hat-averaged profile in the moment m₄ = 5∫₀¹ x⁴ shape(x) dx. Below y = 2
/// it is the series 15 Σ (−1)ⁿ (2n + 2) y²ⁿ / [(2n + 3)! (2n + 5)], term by term the
/// integral of W's series.
pub(crate) fn quartic_window_moment(y: f64) -> f64 {
    let y = y.abs();
    if y < QUARTIC_SERIES_BELOW {
        let t = y * y;
        // a_n = (−1)ⁿ (2n + 2) tⁿ/(2n + 3)!, a_0 = 2/3!
        let mut a = 2.0 / 6.0;
        let mut sum = a / 5.0;
        for n in 1..QUARTIC_SERIES_TERMS {
            let m = f64::from(n);
            a *= -t * (2.0 * m + 2.0) / (2.0 * m * (2.0 * m + 2.0) * (2.0 * m + 3.0));
            sum += a / (2.0 * m + 5.0);
        }
        15.0 * sum
    } else {
        let (sin, cos) = y.sin_cos();
        15.0 * ((3.0 - y * y) * sin - 3.0 * y * cos) / y.powi(5)
    }
}

/// Top-hat window in k space, W(y) = 3 j₁(y)/y = 3(sin y − y cos y)/y³; W(0) = 1.
pub(crate) fn top_hat_window(y: f64) -> f64 {
    let y = y.abs();
    if y < SERIES_BELOW {
        // 3 j1(y)/y = Σ (−1)^n 3(2n+2) y^{2n}/(2n+3)!
        let t = y * y;
        let mut term = 1.0; // n = 0: 3·2/3! = 1
        let mut sum = 1.0;
        for n in 1..SERIES_TERMS {
            let nf = n as f64;
            // ratio term_n/term_{n-1} = −t (2n+2)/(2n) / ((2n+2)(2n+3)) = −t/(2n(2n+3))
            term *= -t / (2.0 * nf * (2.0 * nf + 3.0));
            sum += term;
        }
        sum
    } else {
        let (s, c) = y.sin_cos();
        3.0 * (s - y * c) / (y * y * y)
    }
}

/// 1 − W(y) without cancellation at small y (reference for [`window_set`]).
#[cfg(test)]
pub(crate) fn one_minus_top_hat_window(y: f64) -> f64 {
    let y = y.abs();
    if y < SERIES_BELOW {
        let t = y * y;
        let mut term = 1.0;
        let mut sum = 0.0;
        for n in 1..SERIES_TERMS {
            let nf = n as f64;
            term *= -t / (2.0 * nf * (2.0 * nf + 3.0));
            sum -= term;
        }
        sum
    } else {
        1.0 - top_hat_window(y)
    }
}

/// dW/dy = −3 j₂(y)/y; W'(0) = 0 (reference for [`window_set`]).
#[cfg(test)]
pub(crate) fn top_hat_window_derivative(y: f64) -> f64 {
    let ya = y.abs();
    let d = if ya < SERIES_BELOW {
        // W' = y Σ_{n≥1} 2n a_n y^{2n−2}, with a_n the coefficients of the series of W
        let t = ya * ya;
        let mut c = -0.1; // a_1 = −1/10
        let mut sum = 2.0 * c;
        for n in 2..SERIES_TERMS {
            let nf = n as f64;
            c *= -t / (2.0 * nf * (2.0 * nf + 3.0));
            sum += 2.0 * nf * c;
        }
        ya * sum
    } else {
        let (s, c) = ya.sin_cos();
        // −3 j2/y with j2 = (3/y² − 1) sin y / y − 3 cos y / y²
        let j2 = (3.0 / (ya * ya) - 1.0) * s / ya - 3.0 * c / (ya * ya);
        -3.0 * j2 / ya
    };
    if y < 0.0 { -d } else { d }
}

/// (W, 1 − W, W', j₀, j₁) at y ≥ 0 in one pass (the profile sums' inner loop): one shared,
/// early-terminating series below y = 1, one sin/cos above.
pub(crate) fn window_set(y: f64) -> (f64, f64, f64, f64, f64) {
    if y < SERIES_BELOW {
        let t = y * y;
        let mut c = -0.1; // a_1 y^0: W = 1 + Σ_{n≥1} a_n y^{2n}
        let mut om = -c * t; // 1 − W
        let mut dsum = 2.0 * c; // W'/y
        for n in 2..SERIES_TERMS {
            let nf = n as f64;
            c *= -t / (2.0 * nf * (2.0 * nf + 3.0));
            om -= c * t;
            dsum += 2.0 * nf * c;
            if (c * t).abs() < 1e-18 * om.abs() {
                break;
            }
        }
        let w = 1.0 - om;
        (w, om, y * dsum, j0(y), y * w / 3.0)
    } else {
        let (sn, cs) = y.sin_cos();
        let y2 = y * y;
        let w = 3.0 * (sn - y * cs) / (y2 * y);
        let j2 = (3.0 / y2 - 1.0) * sn / y - 3.0 * cs / y2;
        (w, 1.0 - w, -3.0 * j2 / y, sn / y, (sn - y * cs) / y2)
    }
}

/// j₀(y) = sin y / y; j₀(0) = 1.
pub(crate) fn j0(y: f64) -> f64 {
    if y.abs() < 1e-4 {
        let t = y * y;
        1.0 - t / 6.0 * (1.0 - t / 20.0)
    } else {
        y.sin() / y
    }
}

/// j₁(y) = (sin y − y cos y)/y² = y W(y)/3 (reference for [`window_set`]).
#[cfg(test)]
pub(crate) fn j1(y: f64) -> f64 {
    y * top_hat_window(y) / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Near the series/closed-form switch both branches must agree to double precision
    /// (closed form at y = 1 loses ~1 digit: sin 1 − cos 1 ≈ 0.30).
    const SWITCH_TOL: f64 = 1e-14;

    #[test]
    fn window_branches_agree_at_switch() {
        for &y in &[0.999_999_9, 1.000_000_1] {
            let (s, c) = f64::sin_cos(y);
            let closed = 3.0 * (s - y * c) / (y * y * y);
            assert!((top_hat_window(y) - closed).abs() < SWITCH_TOL);
            let d_closed = {
                let j2 = (3.0 / (y * y) - 1.0) * s / y - 3.0 * c / (y * y);
                -3.0 * j2 / y
            };
            assert!((top_hat_window_derivative(y) - d_closed).abs() < SWITCH_TOL);
        }
    }

    /// Small argument: W = 1 − y²/10 + y⁴/280 (Taylor series): 1 − W and W' keep full precision.
    #[test]
    fn small_argument_series() {
        let y: f64 = 1e-3;
        let want = y * y / 10.0 - y.powi(4) / 280.0;
        assert!(((one_minus_top_hat_window(y) - want) / want).abs() < 1e-13);
        let dw = -y / 5.0 + y.powi(3) / 70.0;
        assert!(((top_hat_window_derivative(y) - dw) / dw).abs() < 1e-13);
        assert_eq!(top_hat_window_derivative(0.0), 0.0);
        assert_eq!(one_minus_top_hat_window(0.0), 0.0);
        assert_eq!(top_hat_window(0.0), 1.0);
    }

    /// The one-pass set agrees with the separate functions on both sides of the switch, to
    /// rounding (different summation order; relative, or absolute where the value is 0).
    #[test]
    fn window_set_matches_separate_functions() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs() || a == b;
        for &y in &[0.0, 1e-6, 0.01, 0.3, 0.999, 1.0, 3.0, 50.0] {
            let (w, om, dw, a0, a1) = window_set(y);
            assert!(close(w, top_hat_window(y)), "W at y = {y}");
            assert!(close(om, one_minus_top_hat_window(y)), "1 - W at y = {y}");
            assert!(close(dw, top_hat_window_derivative(y)), "W' at y = {y}");
            assert!(close(a0, j0(y)) && close(a1, j1(y)), "j0, j1 at y = {y}");
        }
    }

    /// 5∫₀¹ x⁴ W(yx) dx against a 64-point Gauss–Legendre sum of the window itself (an
    /// independent path: the integrand is smooth, and 64 points integrate it to ~1e-15 for
    /// y ≤ 40), on both sides of the series switch at y = 2.
    #[test]
    fn quartic_window_moment_matches_quadrature_of_the_window() {
        let rule = numerics::GaussLegendre::<64>::compute();
        for &y in &[0.0, 1e-4, 0.5, 1.999_999, 2.000_001, 3.7, 12.0, 40.0] {
            let direct = 5.0 * rule.integrate(0.0, 1.0, |x| x.powi(4) * top_hat_window(y * x));
            let moment = quartic_window_moment(y);
            assert!(
                (moment - direct).abs() < 1e-14,
                "y = {y}: {moment} against {direct}"
            );
        }
        assert_eq!(quartic_window_moment(0.0), 1.0);
    }

    /// Derivative against a central difference of the window (independent path).
    #[test]
    fn derivative_matches_finite_difference() {
        for &y in &[0.3, 2.0, 7.5, 40.0] {
            let h = 1e-5;
            let fd = (top_hat_window(y + h) - top_hat_window(y - h)) / (2.0 * h);
            assert!((top_hat_window_derivative(y) - fd).abs() < 1e-9, "y = {y}");
        }
    }
}
