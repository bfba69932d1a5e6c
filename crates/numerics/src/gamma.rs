//! The regularised lower incomplete gamma function P(a, x) (used for the Einasto mass).
//!
//! P(a, x) = γ(a, x)/Γ(a) = (1/Γ(a)) ∫₀^x t^{a−1} e^{−t} dt. For x < a + 1 the power series
//! P = x^a e^{−x}/Γ(a+1) · Σₙ xⁿ/((a+1)…(a+n)) converges fast; otherwise the complement
//! Q = 1 − P is taken from its continued fraction (modified Lentz). ln Γ is `libm::lgamma`.
//! Relative accuracy is ~ε·(a ln x + x) from the prefactor, ≈ 1e-14 for a ≤ 60, x ≤ 100.

/// Series / continued-fraction terms stop below this relative size.
const EPS: f64 = 1e-17;

/// Iteration cap; both expansions converge in ≲ a + 50 steps for the ranges used here.
const MAX_TERMS: usize = 2000;

/// x^a e^{−x}/Γ(a), the common prefactor, in logarithms.
fn prefactor(a: f64, x: f64) -> f64 {
    (a * x.ln() - x - libm::lgamma(a)).exp()
}

/// Regularised lower incomplete gamma P(a, x) for a > 0, x ≥ 0 (0 at x = 0, → 1 as x → ∞).
pub fn regularized_lower_gamma(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x < a + 1.0 {
        let mut term = 1.0 / a;
        let mut sum = term;
        let mut denom = a;
        for _ in 0..MAX_TERMS {
            denom += 1.0;
            term *= x / denom;
            sum += term;
            if term < EPS * sum {
                break;
            }
        }
        (prefactor(a, x) * sum).min(1.0)
    } else {
        1.0 - upper_continued_fraction(a, x)
    }
}

/// Q(a, x) by the continued fraction 1/(x+1−a− 1(1−a)/(x+3−a− 2(2−a)/(x+5−a− …))), x ≥ a + 1.
fn upper_continued_fraction(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..=MAX_TERMS {
        let i = i as f64;
        let an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let step = d * c;
        h *= step;
        if (step - 1.0).abs() < EPS {
            break;
        }
    }
    prefactor(a, x) * h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TanhSinh;

    /// The elementary special cases are evaluated with libm to ~1 ulp; allow 1e-14 relative.
    const CLOSED_FORM_TOL: f64 = 1e-14;

    #[test]
    fn exponential_case() {
        // P(1, x) = 1 − e^{−x}.
        for x in [1e-8_f64, 0.3, 1.9, 2.1, 7.0, 40.0] {
            let exact = -(-x).exp_m1();
            let got = regularized_lower_gamma(1.0, x);
            assert!((got / exact - 1.0).abs() < CLOSED_FORM_TOL, "x = {x}");
        }
    }

    #[test]
    fn half_integer_cases() {
        // P(1/2, x) = erf √x; P(3/2, x) = erf √x − 2√(x/π) e^{−x}.
        for x in [0.01_f64, 0.5, 1.4, 1.6, 3.0, 12.0] {
            let erf = libm::erf(x.sqrt());
            let p_half = regularized_lower_gamma(0.5, x);
            assert!((p_half / erf - 1.0).abs() < CLOSED_FORM_TOL, "x = {x}");
            let exact = erf - 2.0 * (x / std::f64::consts::PI).sqrt() * (-x).exp();
            let p_three_halves = regularized_lower_gamma(1.5, x);
            assert!((p_three_halves / exact - 1.0).abs() < 1e-13, "x = {x}");
        }
    }

    #[test]
    fn integer_case() {
        // P(n, x) = e^{−x} Σ_{k≥n} x^k/k! (Poisson tail, no cancellation), n = 12.
        for x in [2.0_f64, 11.5, 13.5, 30.0] {
            let mut term = (-x).exp();
            for k in 1..=12 {
                term *= x / f64::from(k);
            }
            let (mut tail, mut k) = (0.0, 12.0);
            while term > 1e-20 * tail {
                tail += term;
                k += 1.0;
                term *= x / k;
            }
            let got = regularized_lower_gamma(12.0, x);
            assert!((got / tail - 1.0).abs() < 1e-13, "x = {x}: {got} vs {tail}");
        }
    }

    #[test]
    fn matches_quadrature_of_the_definition() {
        // Independent path: tanh-sinh of t^{a−1}e^{−t}/Γ(a) over [0, x], Einasto-like a = 3/α.
        for (a, x) in [
            (3.0 / 0.17, 8.0),
            (3.0 / 0.17, 25.0),
            (20.0, 40.0),
            (0.6, 0.2),
        ] {
            let lg = libm::lgamma(a);
            let quad = TanhSinh::default()
                .integrate(0.0, x, |t: f64| {
                    Ok::<_, ()>(((a - 1.0) * t.ln() - t - lg).exp())
                })
                .unwrap()
                .value;
            let got = regularized_lower_gamma(a, x);
            assert!(
                (got / quad - 1.0).abs() < 1e-12,
                "a = {a}, x = {x}: {got} vs {quad}"
            );
        }
    }
}
