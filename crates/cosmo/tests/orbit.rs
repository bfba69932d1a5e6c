//! Shell orbits: eq:def_I, eq:cubic_ta, the ψ parametrisation and its inverse, checked
//! against the E-dS parametric solution and an independent tanh-sinh quadrature.

use std::f64::consts::PI;

use cosmo::{
    CosmoError, Cosmology, ShellOrbit, collapse_time_integral, critical_seed, turnaround_radius,
};
use numerics as cubic;
use proptest::prelude::*;

/// Round-off level of the ψ quadrature (20-point Gauss–Legendre panels, sums of O(1) terms).
const QUAD_TOL: f64 = 1e-13;
/// The requirement for 𝓘 against an independent quadrature (eq:def_I).
const INDEPENDENT_TOL: f64 = 1e-10;

/// The bracket of eq:def_I, exactly as printed.
fn bracket(c: &Cosmology, lam: f64, d: f64) -> f64 {
    1.0 + c.omega_m() * (1.0 / lam - 1.0 - 5.0 / 3.0 * d) + c.omega_lambda() * (lam * lam - 1.0)
}

/// 𝓘(l, u, d) by tanh-sinh, an independent path using neither the factorisation of the
/// bracket nor the angle substitution. Both ends are made smooth separately: λ = v² on
/// [l, m] (the bracket ~ Ω_m/λ at λ → 0) and λ = X − w² on [m, u], with the cubic of
/// eq:cubic_ta Taylor-expanded about its root X (P = −P'(X)w² + 3Ω_ΛXw⁴ − Ω_Λw⁶, P'(X) from
/// the printed coefficients). The printed bracket itself cancels near X and cannot resolve
/// the singular end below ~1e-8. The limits are fractions of X: X − u must not inherit a
/// one-ulp difference between two root solvers (√ulp ~ 1e-8 of the integral).
fn brute_force(c: &Cosmology, l_frac: f64, u_frac: f64, d: f64) -> f64 {
    let (om, ol) = (c.omega_m(), c.omega_lambda());
    let a1 = c.omega_k() - 5.0 / 3.0 * d * om;
    let x = cubic::smallest_positive_root(ol, 0.0, a1, om).unwrap();
    let dp = 3.0 * ol * x * x + a1;
    let tanh_sinh = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
        quadrature::double_exponential::integrate(f, a, b, 1e-15).integral
    };
    let near_zero = |v: f64| {
        let v2 = v * v;
        2.0 * v2 / (om + a1 * v2 + ol * v2 * v2 * v2).sqrt()
    };
    let near_root = |w: f64| {
        let w2 = w * w;
        2.0 * (x - w2).sqrt() / (-dp + 3.0 * ol * x * w2 - ol * w2 * w2).sqrt()
    };
    let m = 0.5f64.clamp(l_frac, u_frac);
    tanh_sinh(&near_zero, (l_frac * x).sqrt(), (m * x).sqrt())
        + tanh_sinh(
            &near_root,
            ((1.0 - u_frac) * x).sqrt(),
            ((1.0 - m) * x).sqrt(),
        )
}

fn cosmologies() -> Vec<(&'static str, Cosmology)> {
    vec![
        ("wmap7", Cosmology::wmap7()),
        (
            "open (0.3, 0)",
            Cosmology::with_densities(0.3, 0.0).unwrap(),
        ),
        (
            "closed (0.5, 0.7)",
            Cosmology::with_densities(0.5, 0.7).unwrap(),
        ),
        (
            "open Λ (0.2, 0.5)",
            Cosmology::with_densities(0.2, 0.5).unwrap(),
        ),
    ]
}

#[test]
fn eds_orbit_is_the_parametric_cycloid() {
    // eq:eq_of_motion_param2 with eq:xta_eds: t = X^{3/2}(ψ − sin ψ)/2, 𝔵 = X sin²(ψ/2).
    let d = 1.3;
    let orbit = ShellOrbit::new(&Cosmology::eds(), d).unwrap();
    let x = 1.0 / (5.0 / 3.0 * d);
    assert!((orbit.turnaround_radius() / x - 1.0).abs() < QUAD_TOL);
    for psi in [
        1e-4f64,
        0.01,
        0.5,
        1.0,
        2.0,
        3.0,
        PI,
        3.5,
        5.0,
        6.0,
        2.0 * PI,
    ] {
        // ψ − sin ψ by its series where it cancels.
        let cyc = if psi < 0.1 {
            psi.powi(3) / 6.0 - psi.powi(5) / 120.0 + psi.powi(7) / 5040.0
        } else {
            psi - psi.sin()
        };
        let exact = 0.5 * x.powf(1.5) * cyc;
        let t = orbit.time_at_angle(psi);
        assert!(
            (t / exact - 1.0).abs() < QUAD_TOL,
            "ψ = {psi}: {t} vs {exact}"
        );
        let r = orbit.radius_at_angle(psi);
        assert!((r - x * (0.5 * psi).sin().powi(2)).abs() < QUAD_TOL * x);
    }
    // H0·t_ta = (π/2)(5d/3)^{-3/2} (sec. spherical_collapse).
    let t_ta = PI / 2.0 * (5.0 / 3.0 * d).powf(-1.5);
    assert!((orbit.turnaround_time() / t_ta - 1.0).abs() < QUAD_TOL);
    assert_eq!(orbit.collapse_time(), 2.0 * orbit.turnaround_time());
}

#[test]
fn integral_matches_independent_tanh_sinh_quadrature() {
    for (name, c) in cosmologies() {
        let d = critical_seed(&c).max(0.0) + 1.0;
        let x = turnaround_radius(&c, d).unwrap();
        for (l, u) in [
            (0.0, 1.0),
            (0.0, 0.3),
            (0.2, 0.9),
            (0.5, 1.0),
            (0.7, 1.0 - 1e-9),
        ] {
            let ours = collapse_time_integral(&c, l * x, u * x, d).unwrap();
            let reference = brute_force(&c, l, u, d);
            assert!(
                (ours / reference - 1.0).abs() < INDEPENDENT_TOL,
                "{name}: 𝓘({l}, {u}, {d}) = {ours} vs {reference}"
            );
        }
    }
}

#[test]
fn close_limits_keep_relative_accuracy() {
    // 𝓘(l, l + h) → h/√bracket(l) as h → 0 (first-order Taylor), with no cancellation.
    let c = Cosmology::wmap7();
    let d = 3.0;
    let x = turnaround_radius(&c, d).unwrap();
    for l in [0.1 * x, 0.74 * x, 0.999 * x] {
        // The representable width: (l + h) − l is exact (Sterbenz), h itself is not.
        let u = l + 1e-7 * x;
        let h = u - l;
        let ours = collapse_time_integral(&c, l, u, d).unwrap();
        let approx = h / bracket(&c, l + 0.5 * h, d).sqrt();
        // Midpoint rule error ~ (h/L)²/24 with L ≥ 1e-3 X the scale of the integrand, plus the
        // conditioning of the limits, eps·l/h ~ 1e-9.
        assert!(
            (ours / approx - 1.0).abs() < 1e-8,
            "l = {l}: {ours} vs {approx}"
        );
    }
}

#[test]
fn angle_at_time_inverts_time_at_angle() {
    for (name, c) in cosmologies() {
        let d = critical_seed(&c).max(0.0) + 0.7;
        let orbit = ShellOrbit::new(&c, d).unwrap();
        for psi in [
            1e-6,
            1e-3,
            0.3,
            1.5,
            3.0,
            PI - 1e-7,
            PI,
            PI + 1e-5,
            4.0,
            6.2,
            2.0 * PI,
        ] {
            let t = orbit.time_at_angle(psi);
            let back = orbit.angle_at_time(t).unwrap();
            // Near ψ = 0 relative accuracy in ψ (t ∝ ψ³); elsewhere absolute, limited by
            // dt/dψ → 0 at ψ = 0, 2π.
            let tol = if psi < 0.01 { 1e-12 * psi } else { 1e-7 };
            assert!(
                (back - psi).abs() < tol,
                "{name}: ψ = {psi} → t = {t} → {back}"
            );
            let t_back = orbit.time_at_angle(back);
            assert!((t_back - t).abs() <= QUAD_TOL * t.max(orbit.turnaround_time() * 1e-3));
        }
        assert!(matches!(
            orbit.angle_at_time(orbit.collapse_time() * 1.001),
            Err(CosmoError::TimeOutsideOrbit { .. })
        ));
        assert!(orbit.angle_at_time(-1.0).is_err());
        assert!(orbit.angle_at_time(f64::NAN).is_err());
    }
}

#[test]
fn dtime_dangle_is_the_derivative_of_time_at_angle() {
    // Central difference with h = 1e-4: truncation h²t'''/(6t') ≲ 1e-8/ψ² relative.
    let c = Cosmology::with_densities(0.5, 0.7).unwrap();
    let orbit = ShellOrbit::new(&c, 2.0).unwrap();
    let h = 1e-4;
    for psi in [0.5, 2.0, PI, 4.0, 5.5] {
        let fd = (orbit.time_at_angle(psi + h) - orbit.time_at_angle(psi - h)) / (2.0 * h);
        let exact = orbit.dtime_dangle(psi);
        assert!(
            (fd / exact - 1.0).abs() < 1e-7,
            "ψ = {psi}: {fd} vs {exact}"
        );
    }
}

#[test]
fn velocity_squared_is_the_bracket_of_eq_of_motion() {
    let c = Cosmology::wmap7();
    let d = 2.5;
    let orbit = ShellOrbit::new(&c, d).unwrap();
    let x = orbit.turnaround_radius();
    for frac in [0.01, 0.3, 0.8, 0.999] {
        let r = frac * x;
        let direct = bracket(&c, r, d);
        assert!((orbit.velocity_squared(r) / direct - 1.0).abs() < 1e-12);
    }
    assert_eq!(orbit.velocity_squared(x), 0.0);
    assert_eq!(orbit.velocity_squared(1.1 * x), 0.0);
    // Along the orbit, (d𝔵/dt)² = (d𝔵/dψ / dt/dψ)² with d𝔵/dψ = X sin(ψ/2)cos(ψ/2).
    for psi in [0.7f64, 2.0, 4.0] {
        let dx = x * (0.5 * psi).sin() * (0.5 * psi).cos();
        let v2 = (dx / orbit.dtime_dangle(psi)).powi(2);
        let ours = orbit.velocity_squared(orbit.radius_at_angle(psi));
        assert!((ours / v2 - 1.0).abs() < 1e-12);
    }
}

#[test]
fn time_diverges_logarithmically_at_the_critical_seed() {
    // At d → d_cr the roots of eq:cubic_ta merge at X* and the bracket of eq:def_I becomes
    // 3Ω_Λ(X* − λ)², so t_TA ≈ −ln(d/d_cr − 1)/(2√(3Ω_Λ)) + const: each factor 10⁴ closer
    // adds ln(10⁴)/(2√(3Ω_Λ)). The next term is O(√ε), so ε ≤ 1e-6 gives ~1e-3 agreement.
    let c = Cosmology::wmap7();
    let d_cr = critical_seed(&c);
    let slope = (1e4f64).ln() / (2.0 * (3.0 * c.omega_lambda()).sqrt());
    let t = |eps: f64| {
        ShellOrbit::new(&c, d_cr * (1.0 + eps))
            .unwrap()
            .turnaround_time()
    };
    for eps in [1e-6, 1e-8] {
        let step = t(eps * 1e-4) - t(eps);
        assert!(
            (step / slope - 1.0).abs() < 1e-3,
            "ε = {eps}: {step} vs {slope}"
        );
    }
    // Still accurate against the independent quadrature close to the critical seed.
    for eps in [1e-2, 1e-4, 1e-6] {
        let d = d_cr * (1.0 + eps);
        let x = turnaround_radius(&c, d).unwrap();
        let reference = brute_force(&c, 0.0, 1.0, d);
        let ours = collapse_time_integral(&c, 0.0, x, d).unwrap();
        assert!(
            (ours / reference - 1.0).abs() < INDEPENDENT_TOL,
            "{ours} vs {reference}"
        );
    }
}

#[test]
fn bad_inputs_are_named_errors() {
    let c = Cosmology::wmap7();
    let d = 3.0;
    let x = turnaround_radius(&c, d).unwrap();
    assert!(matches!(
        collapse_time_integral(&c, 0.0, 1.01 * x, d),
        Err(CosmoError::InvalidParameter { name: "u", .. })
    ));
    assert!(matches!(
        collapse_time_integral(&c, 0.5 * x, 0.4 * x, d),
        Err(CosmoError::InvalidParameter { name: "l", .. })
    ));
    assert!(matches!(
        collapse_time_integral(&c, -0.1, 0.4 * x, d),
        Err(CosmoError::InvalidParameter { name: "l", .. })
    ));
    assert!(matches!(
        turnaround_radius(&c, f64::NAN),
        Err(CosmoError::InvalidParameter { name: "seed", .. })
    ));
    assert!(matches!(
        ShellOrbit::new(&c, f64::INFINITY),
        Err(CosmoError::InvalidParameter { name: "seed", .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn x_ta_satisfies_its_cubic(om in 0.05..1.5f64, ol in 0.0..1.0f64, excess in 1e-3..50.0f64) {
        // eq:cubic_ta: Ω_Λx³ + (Ω_k − 5dΩ_m/3)x + Ω_m = 0, smallest positive root.
        let built = Cosmology::with_densities(om, ol);
        prop_assume!(built.is_ok(), "no such universe: {:?}", built);
        let c = built.unwrap();
        let d = critical_seed(&c).max(-1.0) + excess;
        let x = turnaround_radius(&c, d).unwrap();
        let a1 = c.omega_k() - 5.0 / 3.0 * d * om;
        let res = ol * x.powi(3) + a1 * x + om;
        let scale = (ol * x.powi(3)).abs() + (a1 * x).abs() + om;
        prop_assert!(res.abs() < 1e-14 * scale, "residual {res}");
        // The general cubic solver finds the same smallest positive root.
        let other = cubic::smallest_positive_root(ol, 0.0, a1, om).unwrap();
        prop_assert!((other / x - 1.0).abs() < 1e-9, "{other} vs {x}");
        // And no smaller positive root: the bracket of eq:def_I is positive below x.
        prop_assert!(bracket(&c, 0.5 * x, d) > 0.0);
    }

    #[test]
    fn below_critical_there_is_no_turnaround(om in 0.05..1.5f64, ol in 0.0..1.0f64,
                                              shortfall in 1e-6..10.0f64) {
        let built = Cosmology::with_densities(om, ol);
        prop_assume!(built.is_ok(), "no such universe: {:?}", built);
        let c = built.unwrap();
        let d_cr = critical_seed(&c);
        let d = d_cr - shortfall * d_cr.abs().max(1e-3);
        match ShellOrbit::new(&c, d) {
            Err(CosmoError::NoTurnaround { seed, critical }) => {
                prop_assert_eq!(seed, d);
                prop_assert_eq!(critical, d_cr);
            }
            other => prop_assert!(false, "expected NoTurnaround, got {:?}", other),
        }
        prop_assert!(cubic::smallest_positive_root(ol, 0.0, c.omega_k() - 5.0 / 3.0 * d * om, om)
            .is_none());
    }

    #[test]
    fn integral_increases_with_the_upper_limit(f1 in 0.0..1.0f64, f2 in 0.0..1.0f64,
                                                d in 1.6..20.0f64) {
        let c = Cosmology::wmap7();
        let x = turnaround_radius(&c, d).unwrap();
        let (lo, hi) = if f1 < f2 { (f1, f2) } else { (f2, f1) };
        prop_assume!(hi - lo > 1e-9);
        let a = collapse_time_integral(&c, 0.0, lo * x, d).unwrap();
        let b = collapse_time_integral(&c, 0.0, hi * x, d).unwrap();
        prop_assert!(b > a);
        // Additivity: 𝓘(0, u) = 𝓘(0, l) + 𝓘(l, u).
        let part = collapse_time_integral(&c, lo * x, hi * x, d).unwrap();
        prop_assert!((a + part - b).abs() < 1e-14 * b.max(1e-300) + 1e-300);
    }
}

#[test]
fn graded_panels_keep_the_inverse_accurate_near_the_critical_seed() {
    // ε = 1e-10 above eq:di_ai_cr the orbit lingers near 𝔵_TA for most of its time; the
    // round trip t → ψ → t must still hold to round-off of t_TA.
    let c = Cosmology::wmap7();
    let orbit = ShellOrbit::new(&c, critical_seed(&c) * (1.0 + 1e-10)).unwrap();
    let t_ta = orbit.turnaround_time();
    for frac in [1e-6, 0.1, 0.5, 0.9, 0.99, 0.999_999, 1.0, 1.5, 1.99] {
        let t = frac * t_ta;
        let psi = orbit.angle_at_time(t).unwrap();
        assert!(
            (orbit.time_at_angle(psi) - t).abs() < QUAD_TOL * t_ta,
            "t/t_TA = {frac}"
        );
    }
    // Radius and time stay finite and ordered along the orbit.
    let x = orbit.turnaround_radius();
    assert!(orbit.radius_at_angle(orbit.angle_at_time(0.5 * t_ta).unwrap()) < x);
}

#[test]
fn extreme_seeds_follow_the_eds_scaling() {
    // For d → ∞ the orbit is so small that Λ does not act on it: with |c| = 5dΩ_m/3 − Ω_k,
    // (d𝔵/dt)² ≈ Ω_m/𝔵 − |c|, the cycloid with 𝔵_TA = Ω_m/|c| and t_TA = (π/2)Ω_m/|c|^{3/2};
    // the Λ correction is O(Ω_Λ𝔵_TA³/Ω_m) ~ 1e-18 at d = 1e6.
    let c = Cosmology::wmap7();
    let d = 1e6;
    let abs_c = 5.0 / 3.0 * d * c.omega_m() - c.omega_k();
    let orbit = ShellOrbit::new(&c, d).unwrap();
    let t_ta = PI / 2.0 * c.omega_m() / abs_c.powf(1.5);
    assert!((orbit.turnaround_time() / t_ta - 1.0).abs() < QUAD_TOL);
    assert!((orbit.turnaround_radius() * abs_c / c.omega_m() - 1.0).abs() < QUAD_TOL);
}

#[test]
fn coincident_limits_give_zero_time_even_at_panel_boundaries() {
    // 𝓘(l, l) = 0 and 𝓘(l, next_up(l)) ≥ 0, including l on the first panel boundary
    // ψ = 3π/4 and next to turn-around.
    let c = Cosmology::wmap7();
    let d = 2.0;
    let x = turnaround_radius(&c, d).unwrap();
    let boundary = x * (0.375 * PI).sin().powi(2);
    for l in [0.0, 0.3 * x, boundary, x * (1.0 - 1e-12)] {
        assert_eq!(collapse_time_integral(&c, l, l, d).unwrap(), 0.0);
        let u = l.next_up().min(x);
        let t = collapse_time_integral(&c, l, u, d).unwrap();
        // At most the time to cross one ulp of radius at the slowest point (turn-around),
        // ≈ 2√(ulp/(X·g(X))) ~ 1e-8.
        assert!((0.0..1e-7).contains(&t), "l = {l}: {t}");
    }
}

/// t_c(d) − t_c(d₀) without cancellation: in E-dS t_c = π(5d/3)^{-3/2} exactly
/// (eq:eq_of_motion_param2 at Θ = 2π), so the change is t_c(d₀)·expm1(−(3/2) ln1p(δd/d₀));
/// in ΛCDM it matches the plain difference where that difference keeps its digits.
#[test]
fn collapse_time_change_matches_closed_form_and_plain_difference() {
    /// The GL rule and the closed form agree to rounding of the change itself.
    const CHANGE_TOL: f64 = 1e-13;
    let eds = Cosmology::eds();
    let d0 = 2.0;
    let reference = ShellOrbit::new(&eds, d0).unwrap();
    for rel in [-1e-2, -1e-6, -1e-12, -1e-15] {
        let dd = rel * d0;
        let orbit = ShellOrbit::new(&eds, d0 + dd).unwrap();
        let got = orbit.collapse_time_change(&reference, dd);
        let exact = PI * (5.0 * d0 / 3.0).powf(-1.5) * (-1.5 * rel.ln_1p()).exp_m1();
        assert!(
            (got / exact - 1.0).abs() < CHANGE_TOL,
            "δd/d {rel}: {got} vs {exact}"
        );
    }
    let wmap7 = Cosmology::wmap7();
    let d0 = 3.2;
    let reference = ShellOrbit::new(&wmap7, d0).unwrap();
    // At δd/d = −1e-3 the plain difference loses ~3 of 16 digits.
    let dd = -1e-3 * d0;
    let orbit = ShellOrbit::new(&wmap7, d0 + dd).unwrap();
    let plain = orbit.collapse_time() - reference.collapse_time();
    let got = orbit.collapse_time_change(&reference, dd);
    assert!((got / plain - 1.0).abs() < 1e-11, "{got} vs {plain}");
}
