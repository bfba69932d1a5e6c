//! Background: the age (eq:friedmann) and its inverse, and linear growth, each against
//! closed forms or an independent integration written here.

use cosmo::{CosmoError, Cosmology};

/// The requirement for the flat-ΛCDM closed-form age.
const AGE_CLOSED_FORM_TOL: f64 = 1e-12;
/// Round trip a → t → a: Newton to round-off, times the condition number of a(t) (~1).
const INVERSE_TOL: f64 = 1e-13;
/// Independent tanh-sinh reference (quadrature crate, target 1e-15 absolute).
const TANH_SINH_TOL: f64 = 1e-12;
/// RK4 growth ODE from a₀ = 1e-8 with 40000 steps: initial-condition error O(Ω_k a₀/Ω_m),
/// step error O(h⁴) ~ 1e-13.
const ODE_TOL: f64 = 1e-7;

fn flat(om: f64) -> Cosmology {
    Cosmology::with_densities(om, 1.0 - om).unwrap()
}

/// ∫_0^a da'/√B(a') by tanh-sinh in a' = s² (a smooth integrand): independent of the crate's
/// Gauss–Legendre panels and orbit mapping.
fn age_tanh_sinh(c: &Cosmology, a: f64) -> f64 {
    let (om, ol, ok) = (c.omega_m(), c.omega_lambda(), c.omega_k());
    let f = |s: f64| {
        let s2 = s * s;
        2.0 * s2 / (om + ok * s2 + ol * s2 * s2 * s2).sqrt()
    };
    quadrature::double_exponential::integrate(f, 0.0, a.sqrt(), 1e-15).integral
}

#[test]
fn eds_age_is_two_thirds_a_to_the_three_halves() {
    // eq:friedmann with Ω_m = 1: H0·t = (2/3)a^{3/2}.
    let c = Cosmology::eds();
    for a in [1e-6f64, 0.01, 0.5, 1.0, 7.0, 1e4] {
        let exact = 2.0 / 3.0 * a * a.sqrt();
        assert!(
            (c.age(a).unwrap() / exact - 1.0).abs() < AGE_CLOSED_FORM_TOL,
            "a = {a}"
        );
        assert!((c.scale_factor(exact).unwrap() / a - 1.0).abs() < INVERSE_TOL);
    }
}

#[test]
fn flat_lcdm_age_matches_the_closed_form() {
    // H0·t = 2/(3√Ω_Λ) asinh(√(Ω_Λ/Ω_m) a^{3/2}).
    for om in [0.05f64, 0.27, 0.3, 0.9] {
        let c = flat(om);
        let ol = 1.0 - om;
        for a in [1e-5f64, 0.1, 0.5, 1.0, 2.0, 50.0] {
            let exact = 2.0 / (3.0 * ol.sqrt()) * ((ol / om).sqrt() * a.powf(1.5)).asinh();
            let t = c.age(a).unwrap();
            assert!(
                (t / exact - 1.0).abs() < AGE_CLOSED_FORM_TOL,
                "Ω_m {om}, a {a}: {t} vs {exact}"
            );
            assert!((c.scale_factor(t).unwrap() / a - 1.0).abs() < INVERSE_TOL);
        }
    }
}

#[test]
fn open_matter_only_age_matches_the_hyperbolic_solution() {
    // Ω_Λ = 0, Ω_m < 1: a = Ω_m/(2(1−Ω_m))(cosh η − 1), H0·t = Ω_m/(2(1−Ω_m)^{3/2})(sinh η − η).
    let om = 0.3;
    let c = Cosmology::with_densities(om, 0.0).unwrap();
    for a in [0.1, 0.5, 1.0, 3.0] {
        let eta = (1.0 + 2.0 * (1.0 - om) * a / om).acosh();
        let exact = om / (2.0 * (1.0 - om).powf(1.5)) * (eta.sinh() - eta);
        assert!(
            (c.age(a).unwrap() / exact - 1.0).abs() < AGE_CLOSED_FORM_TOL,
            "a = {a}"
        );
    }
}

#[test]
fn closed_matter_only_age_and_recollapse() {
    // Ω_Λ = 0, Ω_m > 1: a = Ω_m/(2(Ω_m−1))(1 − cos θ), H0·t = Ω_m/(2(Ω_m−1)^{3/2})(θ − sin θ);
    // maximum expansion a_max = Ω_m/(Ω_m − 1) at θ = π.
    let om = 2.0;
    let c = Cosmology::with_densities(om, 0.0).unwrap();
    let a_max = om / (om - 1.0);
    assert!((c.recollapse_scale_factor().unwrap() / a_max - 1.0).abs() < 1e-15);
    for theta in [0.3f64, 1.0, 2.0, 3.0, 3.1] {
        let a = a_max / 2.0 * (1.0 - theta.cos());
        let t = om / (2.0 * (om - 1.0).powf(1.5)) * (theta - theta.sin());
        assert!(
            (c.age(a).unwrap() / t - 1.0).abs() < AGE_CLOSED_FORM_TOL,
            "θ = {theta}"
        );
        assert!(
            (c.scale_factor(t).unwrap() / a - 1.0).abs() < INVERSE_TOL,
            "θ = {theta}"
        );
    }
    assert!(matches!(
        c.age(2.5),
        Err(CosmoError::NotExpanding { a, a_max: m }) if a == 2.5 && (m - 2.0).abs() < 1e-15
    ));
    let t_max = std::f64::consts::PI * om / (2.0 * (om - 1.0).powf(1.5));
    assert!(matches!(
        c.scale_factor(1.01 * t_max),
        Err(CosmoError::TimeOutsideExpansion { .. })
    ));
    assert!(matches!(
        c.growth(2.0),
        Err(CosmoError::NotExpanding { .. })
    ));
}

#[test]
fn curved_lambda_ages_match_tanh_sinh() {
    // Closed and ever-expanding (0.5, 0.7); closed and recollapsing (1.5, 0.005); open Λ.
    for (om, ol) in [(0.5, 0.7), (1.5, 0.005), (0.2, 0.5)] {
        let c = Cosmology::with_densities(om, ol).unwrap();
        let top = c.recollapse_scale_factor().map_or(3.0, |m| 0.9 * m);
        for frac in [0.01, 0.3, 0.7, 1.0] {
            let a = frac * top;
            let ours = c.age(a).unwrap();
            let reference = age_tanh_sinh(&c, a);
            assert!(
                (ours / reference - 1.0).abs() < TANH_SINH_TOL,
                "({om}, {ol}) a = {a}"
            );
            assert!((c.scale_factor(ours).unwrap() / a - 1.0).abs() < INVERSE_TOL);
        }
    }
}

#[test]
fn bad_scale_factors_and_times_are_named() {
    let c = Cosmology::wmap7();
    for a in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            c.age(a),
            Err(CosmoError::InvalidParameter { name: "a", .. })
        ));
        assert!(matches!(
            c.growth(a),
            Err(CosmoError::InvalidParameter { name: "a", .. })
        ));
    }
    for t in [-1.0, f64::NAN] {
        assert!(matches!(
            c.scale_factor(t),
            Err(CosmoError::InvalidParameter { name: "h0_t", .. })
        ));
    }
    assert_eq!(c.scale_factor(0.0), Ok(0.0));
}

#[test]
fn eds_growth_is_the_scale_factor() {
    // Ω_m = 1: the growing mode is D = a, f = 1.
    let c = Cosmology::eds();
    for a in [1e-4, 0.3, 1.0, 5.0] {
        assert!((c.growth(a).unwrap() / a - 1.0).abs() < 1e-13, "a = {a}");
        assert!((c.growth_rate(a).unwrap() - 1.0).abs() < 1e-13, "a = {a}");
        assert!((c.growth_cpt(a).unwrap() / a - 1.0).abs() < 1e-13);
    }
}

#[test]
fn flat_growth_matches_the_benchmark() {
    // Issue 2's independent benchmark, flat Ω_m = 0.3, D → a: D(z=0) = 0.778981,
    // D(z=1) = 0.4765851. Tolerance: half a unit in the last quoted digit.
    let c = flat(0.3);
    assert!((c.growth(1.0).unwrap() - 0.778981).abs() < 5e-7);
    assert!((c.growth(0.5).unwrap() - 0.4765851).abs() < 5e-8);
}

#[test]
fn cpt_fit_is_within_two_percent_for_flat_omega_m_above_0_1() {
    // App. B: "to within ~2% for Ω_m > 0.1" (Carroll, Press & Turner 1992).
    const CPT_TOL: f64 = 0.02;
    // At Ω_m = 0.1 exactly the z = 0 error is 2.02%: the claim holds strictly above.
    for om in [0.12, 0.2, 0.27, 0.5, 0.8, 1.0] {
        let c = flat(om);
        for z in [0.0, 0.5, 1.0, 3.0, 10.0] {
            let a = 1.0 / (1.0 + z);
            let exact = c.growth(a).unwrap();
            let fit = c.growth_cpt(a).unwrap();
            assert!(
                (fit / exact - 1.0).abs() < CPT_TOL,
                "Ω_m {om}, z {z}: {fit} vs {exact}"
            );
        }
    }
    // Outside the expanding domain the fit is an error naming the scale factor, as the exact
    // growth is, never NaN or a silent 0.
    for a in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Cosmology::wmap7().growth_cpt(a),
            Err(cosmo::CosmoError::InvalidParameter { .. })
        ));
    }
    let closed = Cosmology::with_densities(2.0, 0.0).unwrap();
    assert!(matches!(
        closed.growth_cpt(3.0),
        Err(cosmo::CosmoError::NotExpanding { .. })
    ));
}

#[test]
fn growth_rate_is_the_log_derivative() {
    // Central difference in ln a with h = 1e-3: truncation ~h²·(ln D)'''/6 ≲ 1e-7.
    for (om, ol) in [(0.3, 0.7), (0.3, 0.0), (0.5, 0.7), (1.5, 0.005)] {
        let c = Cosmology::with_densities(om, ol).unwrap();
        let h: f64 = 1e-3;
        for a in [0.05f64, 0.5, 1.0] {
            let up = c.growth(a * h.exp()).unwrap().ln();
            let down = c.growth(a * (-h).exp()).unwrap().ln();
            let fd = (up - down) / (2.0 * h);
            let f = c.growth_rate(a).unwrap();
            assert!(
                (f / fd - 1.0).abs() < 1e-6,
                "({om}, {ol}) a {a}: {f} vs {fd}"
            );
        }
    }
}

/// D(a) and f(a) by RK4 on the linear growth ODE in N = ln a,
/// D'' + (2 + dlnE/dN) D' − (3/2)Ω_m(a) D = 0, from D = D' = a₀ at a₀ = 1e-8.
fn growth_ode(c: &Cosmology, a_end: f64) -> (f64, f64) {
    let (om, ol, ok) = (c.omega_m(), c.omega_lambda(), c.omega_k());
    let rhs = |n: f64, d: f64, dp: f64| {
        let a = n.exp();
        let e2 = om / (a * a * a) + ok / (a * a) + ol;
        let dln_e = -(3.0 * om / (a * a * a) + 2.0 * ok / (a * a)) / (2.0 * e2);
        let om_a = om / (a * a * a) / e2;
        (dp, -(2.0 + dln_e) * dp + 1.5 * om_a * d)
    };
    let a0: f64 = 1e-8;
    let steps = 40_000;
    let (n0, n1) = (a0.ln(), a_end.ln());
    let h = (n1 - n0) / steps as f64;
    let (mut d, mut dp) = (a0, a0);
    for i in 0..steps {
        let n = n0 + i as f64 * h;
        let (k1, l1) = rhs(n, d, dp);
        let (k2, l2) = rhs(n + 0.5 * h, d + 0.5 * h * k1, dp + 0.5 * h * l1);
        let (k3, l3) = rhs(n + 0.5 * h, d + 0.5 * h * k2, dp + 0.5 * h * l2);
        let (k4, l4) = rhs(n + h, d + h * k3, dp + h * l3);
        d += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        dp += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
    }
    (d, dp / d)
}

#[test]
fn heath_integral_matches_the_growth_ode_with_curvature() {
    // Open without Λ, closed with Λ (ever-expanding), closed recollapsing, flat.
    for (om, ol) in [(0.3, 0.0), (0.5, 0.7), (1.5, 0.005), (0.27, 0.73)] {
        let c = Cosmology::with_densities(om, ol).unwrap();
        for a in [0.2, 1.0, 1.5] {
            let (d, f) = growth_ode(&c, a);
            let ours = c.growth(a).unwrap();
            assert!(
                (ours / d - 1.0).abs() < ODE_TOL,
                "({om}, {ol}) a {a}: {ours} vs {d}"
            );
            let rate = c.growth_rate(a).unwrap();
            assert!(
                (rate / f - 1.0).abs() < ODE_TOL,
                "({om}, {ol}) a {a}: f {rate} vs {f}"
            );
        }
    }
}

/// Checks that v(ε) is smooth through ε = 0: the central slopes at ε = 1e-3 and 1e-5 agree
/// (their difference is O(ε²) ~ 1e-6 relative), and v(±1e-7) lies on the line through v(0)
/// with that slope to round-off (second-order remainder ~1e-14).
fn assert_smooth_through_zero(what: &str, v: impl Fn(f64) -> f64) {
    let v0 = v(0.0);
    let slope = |eps: f64| (v(eps) - v(-eps)) / (2.0 * eps);
    let (s3, s5) = (slope(1e-3), slope(1e-5));
    assert!(
        (s3 - s5).abs() < 1e-5 * s5.abs().max(1e-3),
        "{what}: slopes {s3} vs {s5}"
    );
    for eps in [1e-7, -1e-7] {
        let off_line = v(eps) - v0 - s5 * eps;
        assert!(
            off_line.abs() < 1e-12 * v0.abs(),
            "{what}: ε = {eps}, {off_line}"
        );
    }
}

#[test]
fn growth_is_continuous_through_flatness() {
    // Ω_m = 0.3 + ε, Ω_Λ = 0.7, so Ω_k = −ε changes sign; a = 0.5 and a = 1.
    let c = |eps: f64| Cosmology::with_densities(0.3 + eps, 0.7).unwrap();
    for a in [0.5, 1.0] {
        assert_smooth_through_zero("D", |eps| c(eps).growth(a).unwrap());
        assert_smooth_through_zero("f", |eps| c(eps).growth_rate(a).unwrap());
        assert_smooth_through_zero("age", |eps| c(eps).age(a).unwrap());
    }
}
