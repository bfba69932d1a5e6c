//! A shell's bound orbit: the turn-around radius 𝔵_TA (eq:cubic_ta), the collapse-time
//! integral 𝓘(l, u, d) (eq:def_I) and the time ↔ angle maps of [`ShellOrbit`].
//!
//! # Numerics
//! With X = 𝔵_TA the smallest positive root of P(λ) = Ω_Λλ³ + (Ω_k − 5dΩ_m/3)λ + Ω_m
//! (eq:cubic_ta), the bracket of eq:def_I is P(λ)/λ = (X − λ)·g(λ)/λ with
//! g(λ) = Ω_m/X − Ω_Λλ(λ + X) = g(X) + Ω_Λ(X − λ)(λ + 2X) > 0 on [0, X]. The substitution
//! λ = X sin²(ψ/2) turns dλ/√(P/λ) into X sin²(ψ/2)/√g dψ, smooth on ψ ∈ [0, 2π]
//! (ψ > π is the infalling branch; in E-dS it is X^{3/2}(ψ − sin ψ)/2, eq:eq_of_motion_param2).
//! The only nearby singularity is a branch point at ψ = π ± iη, where g vanishes; η → 0 as the
//! seed approaches the critical one (eq:di_ai_cr, g(X) → 0, the time diverges
//! logarithmically). The orbit is split into panels graded geometrically towards ψ = π down to
//! the scale η, each integrated by a fixed 20-point Gauss–Legendre rule; near-π panels are
//! integrated in s = π − ψ so that X − λ = X sin²(s/2) keeps full relative precision.
//!
//! ```
//! use cosmo::{Cosmology, ShellOrbit};
//! // E-dS: t_TA = (π/2)(5d/3)^{-3/2} (eq:eq_of_motion_param2 at Θ = π).
//! let orbit = ShellOrbit::new(&Cosmology::eds(), 2.0).unwrap();
//! let exact = std::f64::consts::FRAC_PI_2 * (5.0 * 2.0 / 3.0f64).powf(-1.5);
//! assert!((orbit.turnaround_time() / exact - 1.0).abs() < 1e-14);
//! ```

use std::f64::consts::PI;

// eq:cubic_ta lives in `cosmology` (which checks its zero-seed root for a bounce); re-exported
// so `cosmo::orbit::turnaround_radius` stays a path.
pub use crate::cosmology::turnaround_radius;
use crate::cosmology::{Cosmology, critical_seed};
use crate::error::CosmoError;
use numerics::gauss::{GaussLegendre, NODES, rule20 as rule};

/// Most geometric panels towards ψ = π: π/4²⁶ ≈ 7e-16 resolves η (the distance of the branch
/// point of the integrand from the real axis) down to round-off of ψ.
const MAX_GRADED: usize = 26;
/// Total panels: the outer panel [0, 3π/4] plus the graded ones.
const MAX_PANELS: usize = MAX_GRADED + 1;
/// Newton iterations of [`ShellOrbit::angle_at_time`] before giving up (bisection-safeguarded,
/// so 60 halvings alone already reach round-off).
const MAX_INVERSE_STEPS: usize = 100;
/// Relative size of a Newton step in [`ShellOrbit::angle_at_time`] after which the next
/// iterate is at round-off (quadratic convergence).
const NEWTON_FINAL_STEP: f64 = 1e-8;
/// Relative slack allowed when an upper limit u exceeds 𝔵_TA by round-off.
const ROOT_SLACK: f64 = 1e-12;

/// A shell's closed orbit with seed d = δ̄_i(r_i)/a_i (eq:eq_of_motion), parametrised by the
/// angle ψ ∈ [0, 2π] with 𝔵 = 𝔵_TA sin²(ψ/2): ψ = π is turn-around, ψ = 2π collapse. In E-dS
/// ψ is the development angle Θ exactly (eq:eq_of_motion_param1).
///
/// Times are H0·t (dimensionless), radii 𝔵 = r a_i/r_i (eq:def_x). Building an orbit costs
/// about 20·(panels) square roots; afterwards every time/angle evaluation costs at most 20
/// and no allocation.
#[derive(Debug, Clone, Copy)]
pub struct ShellOrbit {
    seed: f64,
    omega_m: f64,
    omega_lambda: f64,
    /// 𝔵_TA.
    x_ta: f64,
    /// g(𝔵_TA) = Ω_m/𝔵_TA − 2Ω_Λ𝔵_TA² > 0.
    g_ta: f64,
    /// Number of graded panels K; panels are 0 (ψ ∈ [0, π − π/4]) and j = 1..=K
    /// (s = π − ψ ∈ [π/4^{j+1}, π/4^j] for j < K, [0, π/4^K] for j = K).
    graded: usize,
    /// Time spent in each panel.
    panel: [f64; MAX_PANELS],
    /// Time at the start (smaller ψ) of each panel.
    start: [f64; MAX_PANELS],
    /// H0·t_TA.
    t_ta: f64,
}

/// A point on the outgoing half of the orbit, ψ ∈ [0, π], with s = π − ψ carried exactly.
#[derive(Debug, Clone, Copy)]
struct Point {
    psi: f64,
    s: f64,
    panel: usize,
}

/// s-coordinate of the upper (in s) end of graded panel j ≥ 1: π/4^j.
#[inline]
fn s_top(j: usize) -> f64 {
    PI * 0.25f64.powi(j as i32)
}

impl ShellOrbit {
    /// The orbit of a shell with seed d = δ̄_i(r_i)/a_i.
    ///
    /// # Errors
    /// [`CosmoError::InvalidParameter`] for a non-finite seed; [`CosmoError::NoTurnaround`]
    /// if d is not above the critical seed (eq:di_ai_cr), so that eq:cubic_ta has no positive
    /// root (the shell expands for ever).
    pub fn new(cosmo: &Cosmology, seed: f64) -> Result<ShellOrbit, CosmoError> {
        let x_ta = turnaround_radius(cosmo, seed)?;
        let (om, ol) = (cosmo.omega_m(), cosmo.omega_lambda());
        let g_ta = om / x_ta - 2.0 * ol * x_ta * x_ta;
        if g_ta.is_nan() || g_ta <= 0.0 {
            return Err(CosmoError::NoTurnaround {
                seed,
                critical: critical_seed(cosmo),
            });
        }
        // Branch point of 1/√g at ψ = π ± iη: g(λ) = 0 at λ = X + u with g(X) = Ω_Λu(u + 3X),
        // and sin²(ψ/2) = 1 + u/X there, so η = 2 asinh(√(u/X)).
        let eta = if ol > 0.0 {
            let q = g_ta / ol;
            let u = 2.0 * q / (3.0 * x_ta + (9.0 * x_ta * x_ta + 4.0 * q).sqrt());
            2.0 * (u / x_ta).sqrt().asinh()
        } else {
            f64::INFINITY
        };
        let mut graded = 1;
        while graded < MAX_GRADED && s_top(graded) > eta {
            graded += 1;
        }
        let mut orbit = ShellOrbit {
            seed,
            omega_m: om,
            omega_lambda: ol,
            x_ta,
            g_ta,
            graded,
            panel: [0.0; MAX_PANELS],
            start: [0.0; MAX_PANELS],
            t_ta: 0.0,
        };
        let gl = rule();
        let mut t = 0.0;
        for j in 0..=graded {
            let (lo, hi) = orbit.panel_range(j);
            let dt = if j == 0 {
                gl.integrate(lo, hi, |psi| orbit.integrand_psi(psi))
            } else {
                gl.integrate(lo, hi, |s| orbit.integrand_s(s))
            };
            orbit.start[j] = t;
            orbit.panel[j] = dt;
            t += dt;
        }
        if !t.is_finite() {
            return Err(CosmoError::NoConvergence {
                what: "collapse-time integral eq:def_I",
                detail: format!("non-finite turn-around time for seed {seed}, x_ta {x_ta}"),
            });
        }
        orbit.t_ta = t;
        Ok(orbit)
    }

    /// The range of panel j in its own variable: ψ for j = 0, s = π − ψ for j ≥ 1.
    fn panel_range(&self, j: usize) -> (f64, f64) {
        if j == 0 {
            (0.0, PI - s_top(1))
        } else if j == self.graded {
            (0.0, s_top(j))
        } else {
            (s_top(j + 1), s_top(j))
        }
    }

    /// d(H0 t)/dψ written with sin²(ψ/2) = σ, cos²(ψ/2) = κ given separately (σ + κ = 1).
    #[inline]
    fn integrand_parts(&self, sin2: f64, cos2: f64) -> f64 {
        let x = self.x_ta;
        // g(λ) = g(X) + Ω_Λ(X − λ)(λ + 2X) with λ = X sin², X − λ = X cos².
        let g = self.g_ta + self.omega_lambda * x * x * cos2 * (2.0 + sin2);
        x * sin2 / g.sqrt()
    }

    #[inline]
    fn integrand_psi(&self, psi: f64) -> f64 {
        let (sn, cs) = (0.5 * psi).sin_cos();
        self.integrand_parts(sn * sn, cs * cs)
    }

    #[inline]
    fn integrand_s(&self, s: f64) -> f64 {
        let (sn, cs) = (0.5 * s).sin_cos();
        self.integrand_parts(cs * cs, sn * sn)
    }

    /// Locates ψ (with s = π − ψ) in its panel.
    fn point(&self, psi: f64, s: f64) -> Point {
        let panel = if psi <= PI - s_top(1) {
            0
        } else {
            let mut j = 1;
            while j < self.graded && s <= s_top(j + 1) {
                j += 1;
            }
            j
        };
        Point { psi, s, panel }
    }

    /// H0·t from the start of the orbit to the outgoing radius λ ∈ [0, 𝔵_TA] (crate use:
    /// the background age is the orbit of a zero seed).
    pub(crate) fn time_to_radius(&self, lambda: f64) -> f64 {
        self.time_to(self.point_at_radius(lambda))
    }

    /// The outgoing point at radius λ ∈ [0, X]: ψ = 2 atan2(√λ, √(X − λ)), s likewise.
    fn point_at_radius(&self, lambda: f64) -> Point {
        let (a, b) = (lambda.sqrt(), (self.x_ta - lambda).max(0.0).sqrt());
        self.point(2.0 * a.atan2(b), 2.0 * b.atan2(a))
    }

    /// Time from the start of p's panel to p (positive terms only).
    fn time_in_panel(&self, p: Point) -> f64 {
        let gl: &GaussLegendre<NODES> = rule();
        // The orbit's end points need no quadrature: ψ = 0 and turn-around (s = 0).
        if p.panel == 0 && p.psi == 0.0 {
            return 0.0;
        }
        if p.panel == self.graded && p.s == 0.0 {
            return self.panel[p.panel];
        }
        if p.panel == 0 {
            gl.integrate(0.0, p.psi, |psi| self.integrand_psi(psi))
        } else {
            let (_, top) = self.panel_range(p.panel);
            gl.integrate(p.s, top, |s| self.integrand_s(s))
        }
    }

    /// H0·t from ψ = 0 to the outgoing point p.
    fn time_to(&self, p: Point) -> f64 {
        self.start[p.panel] + self.time_in_panel(p)
    }

    /// H0·t between two outgoing points a ≤ b, as a sum of positive terms (no cancellation
    /// when a and b are close).
    fn time_between(&self, a: Point, b: Point) -> f64 {
        let gl = rule();
        if a.panel > b.panel {
            // Only when l and u straddle a panel boundary within round-off of each other.
            return (self.time_to(b) - self.time_to(a)).max(0.0);
        }
        if a.panel == b.panel {
            let t = if a.panel == 0 {
                gl.integrate(a.psi, b.psi, |psi| self.integrand_psi(psi))
            } else {
                gl.integrate(b.s, a.s, |s| self.integrand_s(s))
            };
            // A round-off inversion of two coincident limits must not give a negative time.
            return t.max(0.0);
        }
        let rest_of_a = if a.panel == 0 && a.psi == 0.0 {
            self.panel[0]
        } else if a.panel == 0 {
            gl.integrate(a.psi, PI - s_top(1), |psi| self.integrand_psi(psi))
        } else {
            let (lo, _) = self.panel_range(a.panel);
            gl.integrate(lo, a.s, |s| self.integrand_s(s))
        };
        let middle: f64 = self.panel[a.panel + 1..b.panel].iter().sum();
        rest_of_a + middle + self.time_in_panel(b)
    }

    /// t_c(d) − t_c(d₀): this orbit's collapse time minus that of `reference` (seed d₀, same
    /// cosmology), given `seed_change` = d − d₀ formed by the caller without cancellation.
    ///
    /// Formed without the cancellation of the difference of two nearly equal times: with
    /// P(λ; c) = Ω_Λλ³ + cλ + Ω_m (eq:cubic_ta) and δc = −(5/3)Ω_m δd, subtracting P(X; c) = 0
    /// at both seeds gives δX = −δc X₀/(Ω_Λ(X² + XX₀ + X₀²) + c) exactly, then δg(X) and the
    /// integrand's change X sin²/√g (module docs) follow as products of small differences.
    /// Relative accuracy ~1e-14 however small δd is; meant for |δd| ≪ d (it stays exact but
    /// the panels follow this orbit, so the reference should have the larger seed).
    pub fn collapse_time_change(&self, reference: &ShellOrbit, seed_change: f64) -> f64 {
        let (ol, om) = (self.omega_lambda, self.omega_m);
        let (x1, x0) = (self.x_ta, reference.x_ta);
        // c at this seed from P(X₁) = 0.
        let c1 = -(ol * x1 * x1 * x1 + om) / x1;
        let dc = -5.0 / 3.0 * om * seed_change;
        let dx = -dc * x0 / (ol * (x1 * x1 + x1 * x0 + x0 * x0) + c1);
        // g(X) = Ω_m/X − 2Ω_ΛX².
        let dg_ta = -om * dx / (x0 * x1) - 2.0 * ol * dx * (x1 + x0);
        let change = |sin2: f64, cos2: f64| {
            let shape = ol * cos2 * (2.0 + sin2);
            let g1 = self.g_ta + shape * x1 * x1;
            let g0 = reference.g_ta + shape * x0 * x0;
            let dg = dg_ta + shape * (x1 + x0) * dx;
            let (r1, r0) = (g1.sqrt(), g0.sqrt());
            sin2 * (dx / r1 - x0 * dg / (r1 * r0 * (r1 + r0)))
        };
        let gl = rule();
        let mut total = 0.0;
        for j in 0..=self.graded {
            let (lo, hi) = self.panel_range(j);
            total += if j == 0 {
                gl.integrate(lo, hi, |psi| {
                    let (sn, cs) = (0.5 * psi).sin_cos();
                    change(sn * sn, cs * cs)
                })
            } else {
                gl.integrate(lo, hi, |s| {
                    let (sn, cs) = (0.5 * s).sin_cos();
                    change(cs * cs, sn * sn)
                })
            };
        }
        2.0 * total
    }

    /// The seed d = δ̄_i(r_i)/a_i of this shell.
    pub fn seed(&self) -> f64 {
        self.seed
    }

    /// 𝔵_TA, the turn-around radius: smallest positive root of eq:cubic_ta.
    #[doc(alias = "x_ta")]
    pub fn turnaround_radius(&self) -> f64 {
        self.x_ta
    }

    /// 𝔵(ψ) = 𝔵_TA sin²(ψ/2) (eq:eq_of_motion_param1 generalised). A NaN angle gives NaN.
    pub fn radius_at_angle(&self, psi: f64) -> f64 {
        let s = (0.5 * psi).sin();
        self.x_ta * s * s
    }

    /// H0·t(ψ) for ψ ∈ [0, 2π] (eq:int_eq_of_mo); ψ is clamped to [0, 2π].
    ///
    /// Accuracy ~1e-15 relative for ψ ≤ π (also for ψ → 0, where t ∝ ψ³) and ~1e-15·t_TA
    /// absolute beyond. A NaN angle gives NaN (the only way to get one).
    pub fn time_at_angle(&self, psi: f64) -> f64 {
        let psi = psi.clamp(0.0, 2.0 * PI);
        if psi <= PI {
            let s = PI - psi;
            self.time_to(self.point(psi, s))
        } else {
            // Mirror: t(ψ) = 2 t_TA − t(2π − ψ); both differences are exact (Sterbenz).
            let mirrored = 2.0 * PI - psi;
            let s = psi - PI;
            2.0 * self.t_ta - self.time_to(self.point(mirrored, s))
        }
    }

    /// d(H0 t)/dψ = 𝔵_TA sin²(ψ/2)/√g(𝔵_TA sin²(ψ/2)), the integrand of eq:def_I after the
    /// substitution (symmetric about ψ = π). A NaN angle gives NaN.
    pub fn dtime_dangle(&self, psi: f64) -> f64 {
        let (sn, cs) = (0.5 * psi).sin_cos();
        self.integrand_parts(sn * sn, cs * cs)
    }

    /// The angle ψ ∈ [0, 2π] at time H0·t (inverse of [`ShellOrbit::time_at_angle`]), by
    /// Newton's method on ψ safeguarded by bisection; ~1e-15 relative.
    ///
    /// # Errors
    /// [`CosmoError::TimeOutsideOrbit`] if H0·t is not in [0, collapse time];
    /// [`CosmoError::NoConvergence`] if the iteration fails (not observed).
    pub fn angle_at_time(&self, h0_t: f64) -> Result<f64, CosmoError> {
        let tc = self.collapse_time();
        if !(h0_t >= 0.0 && h0_t <= tc) {
            return Err(CosmoError::TimeOutsideOrbit {
                h0_t,
                collapse_time: tc,
            });
        }
        if h0_t <= self.t_ta {
            self.outgoing_angle(h0_t)
        } else {
            let back = (2.0 * self.t_ta - h0_t).max(0.0);
            Ok(2.0 * PI - self.outgoing_angle(back)?)
        }
    }

    /// ψ ∈ [0, π] with t(ψ) = t ≤ t_TA.
    fn outgoing_angle(&self, t: f64) -> Result<f64, CosmoError> {
        if t <= 0.0 {
            return Ok(0.0);
        }
        if t >= self.t_ta {
            return Ok(PI);
        }
        let mut j = 0;
        while j < self.graded && self.start[j + 1] <= t {
            j += 1;
        }
        let (lo, hi) = self.panel_range(j);
        let frac = (t - self.start[j]) / self.panel[j];
        if j == 0 {
            // t ∝ ψ³ near ψ = 0 in every cosmology: start from the cube-root law.
            let guess = (hi * frac.cbrt()).clamp(lo, hi);
            self.newton(t, 0, lo, hi, guess, |psi| (psi, PI - psi))
        } else {
            // In s = π − ψ the time decreases; interpolate linearly.
            let guess = (hi - frac * (hi - lo)).clamp(lo, hi);
            let s = self.newton(t, j, lo, hi, guess, |s| (PI - s, s))?;
            Ok(PI - s)
        }
    }

    /// Safeguarded Newton in panel j's variable v ∈ [lo, hi] (ψ for j = 0, s otherwise).
    fn newton(
        &self,
        t: f64,
        j: usize,
        mut lo: f64,
        mut hi: f64,
        mut v: f64,
        to_psi_s: impl Fn(f64) -> (f64, f64),
    ) -> Result<f64, CosmoError> {
        // In ψ the time increases with v, in s it decreases.
        let sign = if j == 0 { 1.0 } else { -1.0 };
        for _ in 0..MAX_INVERSE_STEPS {
            let (psi, s) = to_psi_s(v);
            let r = sign * (self.time_to(Point { psi, s, panel: j }) - t);
            if r == 0.0 {
                return Ok(v);
            }
            if r.is_nan() {
                break;
            }
            if r > 0.0 {
                hi = v;
            } else {
                lo = v;
            }
            let step = r / self.dtime_dangle(psi);
            let mut next = v - step;
            let newton = next > lo && next < hi;
            if !newton {
                next = 0.5 * (lo + hi);
            }
            // Quadratic convergence: after a Newton step of relative size δ the error is
            // ~δ² (times t''/t'·v = O(1) here), so δ ≤ 1e-8 already means round-off.
            let converged = if newton {
                (next - v).abs() <= NEWTON_FINAL_STEP * v.abs()
            } else {
                hi - lo <= f64::EPSILON * hi
            };
            if converged {
                return Ok(next);
            }
            v = next;
        }
        Err(CosmoError::NoConvergence {
            what: "ShellOrbit::angle_at_time",
            detail: format!("time {t} in panel {j}, bracket [{lo}, {hi}]"),
        })
    }

    /// H0·t_TA = 𝓘(0, 𝔵_TA, d), the turn-around time (eq:int_eq_of_mo).
    pub fn turnaround_time(&self) -> f64 {
        self.t_ta
    }

    /// H0·t_c = 2𝓘(0, 𝔵_TA, d), the collapse time (eq:collapse_time).
    pub fn collapse_time(&self) -> f64 {
        2.0 * self.t_ta
    }

    /// (d𝔵/d(H0 t))² = Ω_m/𝔵 + Ω_Λ𝔵² + Ω_k − (5/3)dΩ_m (eq:eq_of_motion) at radius 𝔵.
    ///
    /// Written as (𝔵_TA − 𝔵)·g(𝔵)/𝔵 so that it vanishes exactly at turn-around. Clamped at 0
    /// beyond 𝔵_TA (the forbidden region between the roots of eq:cubic_ta); +∞ at 𝔵 ≤ 0; a
    /// NaN radius gives NaN.
    pub fn velocity_squared(&self, radius: f64) -> f64 {
        if radius.is_nan() {
            return radius;
        }
        if radius <= 0.0 {
            return f64::INFINITY;
        }
        let x = self.x_ta;
        let d = x - radius;
        if d <= 0.0 {
            return 0.0;
        }
        let g = self.g_ta + self.omega_lambda * d * (radius + 2.0 * x);
        d * g / radius
    }
}

/// The collapse-time integral 𝓘(l, u, d) = ∫_l^u dλ [1 + Ω_m(1/λ − 1 − 5d/3) + Ω_Λ(λ² − 1)]^{-1/2}
/// (eq:def_I), for 0 ≤ l ≤ u ≤ 𝔵_TA(d): the time H0·Δt a shell of seed d takes to expand from
/// radius l to radius u. Accurate to ~1e-14 relative, also for u = 𝔵_TA where the integrand
/// is singular (see the module docs for the substitution).
///
/// # Errors
/// [`CosmoError::NoTurnaround`] if d has no turn-around; [`CosmoError::InvalidParameter`]
/// naming `l` or `u` if they are not finite with 0 ≤ l ≤ u ≤ 𝔵_TA (an u above 𝔵_TA by
/// relative round-off 1e-12 is taken as 𝔵_TA).
#[doc(alias = "I")]
pub fn collapse_time_integral(
    cosmo: &Cosmology,
    l: f64,
    u: f64,
    d: f64,
) -> Result<f64, CosmoError> {
    let orbit = ShellOrbit::new(cosmo, d)?;
    let x = orbit.x_ta;
    if !(u.is_finite() && u <= x * (1.0 + ROOT_SLACK)) {
        return Err(CosmoError::InvalidParameter {
            name: "u",
            value: u,
            allowed: "finite, l <= u <= x_ta(d) (eq:cubic_ta)",
        });
    }
    let u = u.min(x);
    if !(l >= 0.0 && l <= u) {
        return Err(CosmoError::InvalidParameter {
            name: "l",
            value: l,
            allowed: "finite, 0 <= l <= u",
        });
    }
    Ok(orbit.time_between(orbit.point_at_radius(l), orbit.point_at_radius(u)))
}
