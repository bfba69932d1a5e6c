//! Peak-curvature statistics of BBKS (1986): the curvature weight f(x) (BBKS eq. A15),
//! θ(γν, γ) from its integral ratio (App. B), the BBKS fit to θ (BBKS eq. 6.14), and
//! G(γ, y) (eq:g_func).
//!
//! All three integrals share the Gaussian weight exp[−(x−y)²/(2(1−γ²))] on x ≥ 0; they are
//! done with fixed Gauss–Legendre panels on the interval where that weight times f(x)
//! exceeds e^{−80} of its maximum, with the weight's maximum factored out (no underflow).

use crate::error::{Result, check};
use std::f64::consts::PI;

/// Below this x, f(x) comes from its Taylor series (the closed form cancels: f ~ 0.0756 x⁸).
const F_SERIES_BELOW: f64 = 0.6;
/// Taylor coefficients of f(x) in x⁸, x¹⁰, …, x³⁸ (80-digit mpmath Taylor expansion of
/// eq. A15, `scripts/curvature_series.py`; the first omitted term is < 1e-15 of the sum for
/// x < 0.6).
const F_SERIES: [f64; 16] = [
    0.07560375282943697,
    -0.04725234551839811,
    0.01879354651299925,
    -0.005980547081746556,
    0.0016453899485807885,
    -0.00040468653973273357,
    9.049098581513186e-05,
    -1.8582813019789603e-05,
    3.5297336204235074e-06,
    -6.23683651870964e-07,
    1.0300644804109378e-07,
    -1.59682716510578e-08,
    2.3321127708574147e-09,
    -3.2193639770507845e-10,
    4.213116209391181e-11,
    -5.240924986520455e-12,
];

/// Allowed range of y = γν for θ and G: far below −10 the peaks' weight is negligible, and
/// above 1e4 θ is its asymptote to 1e-12.
pub const GAMMA_NU_RANGE: (f64, f64) = (-10.0, 1e4);
/// The weight is integrated out to e^{−LOG_WEIGHT_SPAN} of its maximum.
const LOG_WEIGHT_SPAN: f64 = 80.0;
/// Gauss–Legendre panels for the curvature integrals (convergence checked in the tests).
const CURVATURE_PANELS: usize = 32;

/// BBKS curvature weight f(x) (BBKS eq. A15; the paper's App. B), x = −∇²δ/σ_2 ≥ 0.
///
/// f = (x³−3x)/2 {erf[√(5/2) x] + erf[√(5/2) x/2]} + √(2/(5π)) [(31x²/4 + 8/5) e^{−5x²/8} +
/// (x²/2 − 8/5) e^{−5x²/2}]; for x < 0.6 its Taylor series f ≈ 0.0756 x⁸ − … (the closed
/// form cancels there). f → x³ − 3x for large x.
#[doc(alias = "f(x)")]
pub fn curvature_weight(x: f64) -> f64 {
    let x = x.abs();
    if x < F_SERIES_BELOW {
        let t = x * x;
        let mut acc = 0.0;
        for c in F_SERIES.iter().rev() {
            acc = acc * t + c;
        }
        let t2 = t * t;
        acc * t2 * t2
    } else {
        let a = (2.5f64).sqrt() * x;
        (x * x * x - 3.0 * x) / 2.0 * (libm::erf(a) + libm::erf(a / 2.0))
            + (2.0 / (5.0 * PI)).sqrt()
                * ((31.0 * x * x / 4.0 + 1.6) * (-5.0 * x * x / 8.0).exp()
                    + (x * x / 2.0 - 1.6) * (-2.5 * x * x).exp())
    }
}

/// The three Gaussian-weighted integrals of f: m0 = ∫ e^{ℓ(x)} f dx, m1 = ∫ e^{ℓ(x)} (x−y) f dx,
/// with ℓ(x) = −(x−y)²/(2s²) − ℓ_max, and ℓ_max the weight's log-maximum on x ≥ 0.
struct Weighted {
    log_max: f64,
    m0: f64,
    m1: f64,
}

/// The integration interval [lo, hi] of the weight and its log-maximum ℓ_max on x ≥ 0.
///
/// For y ≥ 0 the weight peaks at x = y and falls by e^{−L} at y ± √(2L)s. For y < 0 it is
/// e^{−y²/(2s²)} e^{−x(x−2y)/(2s²)}, largest at x = 0, and falls by e^{−L} at the positive
/// root of x² − 2yx − 2s²L = 0, x = y + √(y² + 2s²L) = 2s²L/(√(y² + 2s²L) − y) (written
/// without cancellation). Beyond either end f grows at most like x³ while the weight falls
/// faster than e^{−L}, so the neglected tail is below e^{−L/2} of the integral for the
/// allowed γ and y (checked against mpmath in `tests/peaks_reference.rs`).
fn interval(s2: f64, y: f64) -> (f64, f64, f64) {
    if y >= 0.0 {
        let span = (2.0 * LOG_WEIGHT_SPAN * s2).sqrt();
        ((y - span).max(0.0), y + span, 0.0)
    } else {
        let c = 2.0 * s2 * LOG_WEIGHT_SPAN;
        (0.0, c / ((y * y + c).sqrt() - y), -y * y / (2.0 * s2))
    }
}

/// ln of the weight relative to its maximum on x ≥ 0 (see [`interval`]).
fn log_weight(s2: f64, y: f64, x: f64) -> f64 {
    if y >= 0.0 {
        -(x - y) * (x - y) / (2.0 * s2)
    } else {
        -x * (x - 2.0 * y) / (2.0 * s2)
    }
}

fn weighted(gamma: f64, y: f64) -> Weighted {
    let s2 = 1.0 - gamma * gamma;
    let (lo, hi, log_max) = interval(s2, y);
    let (m0, m1) = integrate_panels_pair(
        |x| log_weight(s2, y, x).exp() * curvature_weight(x),
        y,
        lo,
        hi,
    );
    Weighted { log_max, m0, m1 }
}

/// (∫ g, ∫ (x − y) g) over [lo, hi] in one pass of `CURVATURE_PANELS` 8-point panels.
fn integrate_panels_pair(g: impl Fn(f64) -> f64, y: f64, lo: f64, hi: f64) -> (f64, f64) {
    let (nodes, weights) = crate::quad::gauss_legendre();
    let h = (hi - lo) / CURVATURE_PANELS as f64;
    let (mut m0, mut m1) = (0.0, 0.0);
    for p in 0..CURVATURE_PANELS {
        let mid = lo + h * (p as f64 + 0.5);
        for (xi, wi) in nodes.iter().zip(weights) {
            let x = mid + 0.5 * h * xi;
            let v = wi * g(x);
            m0 += v;
            m1 += v * (x - y);
        }
    }
    (0.5 * h * m0, 0.5 * h * m1)
}

fn check_args(gamma: f64, gamma_nu: f64) -> Result<()> {
    check("gamma", gamma, "0 < gamma < 1", |g| g > 0.0 && g < 1.0)?;
    check("gamma*nu", gamma_nu, "-10 <= gamma*nu <= 1e4", |y| {
        (GAMMA_NU_RANGE.0..=GAMMA_NU_RANGE.1).contains(&y)
    })?;
    Ok(())
}

/// θ(γν, γ), the mean of x − γν over peaks of height ν (App. B, from BBKS):
/// θ = ∫₀^∞ e^{−(x−γν)²/(2(1−γ²))} x f(x) dx / ∫₀^∞ e^{…} f(x) dx − γν, computed as the ratio
/// of ∫ e^{…}(x−γν) f to ∫ e^{…} f (no cancellation).
///
/// Errors: γ ∉ (0,1), γν outside [`GAMMA_NU_RANGE`].
#[doc(alias = "θ")]
pub fn theta(gamma_nu: f64, gamma: f64) -> Result<f64> {
    check_args(gamma, gamma_nu)?;
    let w = weighted(gamma, gamma_nu);
    Ok(w.m1 / w.m0)
}

/// The BBKS fit to θ (BBKS eq. 6.14), quoted as 1% accurate for 0.4 < γ < 0.7, 1 < γν < 3:
/// θ ≈ [3(1−γ²) + (1.216 − 0.9γ⁴) e^{−(γ/2)(γν/2)²}] / {[3(1−γ²) + 0.45 + (γν/2)²]^{1/2} + γν/2}.
///
/// Errors: γ ∉ (0,1), γν outside [`GAMMA_NU_RANGE`].
pub fn theta_bbks_fit(gamma_nu: f64, gamma: f64) -> Result<f64> {
    check_args(gamma, gamma_nu)?;
    let g2 = gamma * gamma;
    let h = gamma_nu / 2.0;
    let num = 3.0 * (1.0 - g2) + (1.216 - 0.9 * g2 * g2) * (-(gamma / 2.0) * h * h).exp();
    let den = (3.0 * (1.0 - g2) + 0.45 + h * h).sqrt() + h;
    Ok(num / den)
}

/// G(γ, y) = [2π(1−γ²)]^{−1/2} ∫₀^∞ exp[−(x−y)²/(2(1−γ²))] f(x) dx (eq:g_func).
///
/// Errors: γ ∉ (0,1), y outside [`GAMMA_NU_RANGE`].
#[doc(alias = "G")]
pub fn g_function(gamma: f64, y: f64) -> Result<f64> {
    check_args(gamma, y)?;
    let w = weighted(gamma, y);
    Ok(w.log_max.exp() * w.m0 / (2.0 * PI * (1.0 - gamma * gamma)).sqrt())
}

/// ln G(γ, y) (eq:g_func), finite where G itself underflows (γ → 1 with y ≪ 0, e.g.
/// G(0.99, −10) ≈ 1e−1112).
///
/// Errors: γ ∉ (0,1), y outside [`GAMMA_NU_RANGE`].
pub fn log_g_function(gamma: f64, y: f64) -> Result<f64> {
    check_args(gamma, y)?;
    Ok(log_g_and_theta(gamma, y).0)
}

/// ln G(γ, y) and θ(y, γ) together (one pass; for the ν averages). Arguments pre-checked.
pub(crate) fn log_g_and_theta(gamma: f64, y: f64) -> (f64, f64) {
    let w = weighted(gamma, y);
    let log_g = w.log_max + w.m0.ln() - 0.5 * (2.0 * PI * (1.0 - gamma * gamma)).ln();
    (log_g, w.m1 / w.m0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quad::integrate_panels;

    /// Series and closed form overlap at the switch to ~1e-13 relative (closed form loses
    /// log10(1/f(0.6)) ≈ 3 digits to cancellation there).
    const F_SWITCH_TOL: f64 = 1e-12;

    #[test]
    fn series_matches_closed_form_at_switch() {
        let x: f64 = F_SERIES_BELOW;
        let a = (2.5f64).sqrt() * x;
        let closed = (x * x * x - 3.0 * x) / 2.0 * (libm::erf(a) + libm::erf(a / 2.0))
            + (2.0 / (5.0 * PI)).sqrt()
                * ((31.0 * x * x / 4.0 + 1.6) * (-5.0 * x * x / 8.0).exp()
                    + (x * x / 2.0 - 1.6) * (-2.5 * x * x).exp());
        let series = curvature_weight(x * (1.0 - 1e-15));
        assert!(
            (series / closed - 1.0).abs() < F_SWITCH_TOL,
            "{series} vs {closed}"
        );
    }

    /// Reference values of f from 30-digit mpmath evaluations of BBKS eq. A15.
    #[test]
    fn f_reference_values() {
        let cases = [
            (0.01, 7.559_902_778_281_495e-18),
            (0.1, 7.513_310_276_477_073e-10),
            (1.0, 0.042_480_013_459_704_29),
            (3.0, 18.084_655_046_515_13),
        ];
        for (x, want) in cases {
            assert!((curvature_weight(x) / want - 1.0).abs() < 1e-13, "x = {x}");
        }
    }

    /// 4× the panels changes the integrals by < 3e-13: the fixed rule has converged. The
    /// slowest corner is γ → 1 with γν ≪ 0 (measured 1.0e-13 at γ = 0.99, γν = −10), where the
    /// integrand ~ x⁸e^{−|γν|x/(1−γ²)} sits in the first few panels.
    const PANEL_CONVERGENCE_TOL: f64 = 3e-13;

    #[test]
    fn curvature_integrals_converged() {
        for &(g, y) in &[
            (0.4, 0.3),
            (0.6, 2.0),
            (0.7, -3.0),
            (0.38, 40.0),
            (0.95, 1.0),
            (0.95, -5.0),
            (0.99, -10.0),
        ] {
            let w = weighted(g, y);
            let s2: f64 = 1.0 - g * g;
            let (lo, hi, _) = interval(s2, y);
            let lw = |x: f64| log_weight(s2, y, x);
            let m0 = integrate_panels(
                |x| lw(x).exp() * curvature_weight(x),
                lo,
                hi,
                4 * CURVATURE_PANELS,
            );
            assert!(
                (w.m0 / m0 - 1.0).abs() < PANEL_CONVERGENCE_TOL,
                "gamma {g}, y {y}: {}",
                w.m0 / m0 - 1.0
            );
        }
    }
}
