//! The mapping x → y in a general (Ω_m, Ω_Λ, Ω_k) cosmology (sec. mapping_gen).
//!
//! Each shell moves on its own closed orbit with seed d(x) = shape(x)·δ̄_i(R_i)/a_i
//! (eq:eq_of_motion). The outer shell turns around at H0·t_ta = 𝓘(0, 𝔛_ta, seed) (eq:t_ta_1);
//! the shell at x is then at the angle ψ with t(ψ) = t_ta on its orbit (ψ > π on the infalling
//! branch), i.e. at 𝔵_ta = 𝔵_TA sin²(ψ/2), and y = x 𝔵_ta/𝔛_ta (eq:y_z_mapping_expr).
//! Velocities come from the orbit's kinematics, d𝔵/d(H0 t) = (d𝔵/dψ)/(d(H0 t)/dψ), which,
//! unlike the energy equation eq:norm_velocity_gen, does not cancel near a shell's own
//! turn-around.
//!
//! # Near the centre of a profile at its no-crossing limit
//! An infalling shell's position follows from the time it has left, τ = t_c(d(x)) − t_ta.
//! Near x = 0 this is a difference of nearly equal times: τ = [t_c(d(x)) − t_c(d₀)] + τ₀ with
//! d₀ = C·δ̄_i(R_i)/a_i the central seed and τ₀ = t_c(d₀) − t_ta. The first bracket is
//! formed without cancellation from the profile's depth, d₀ − d(x) = Δ(x)·δ̄_i(R_i)/a_i
//! ([`cosmo::ShellOrbit::collapse_time_change`]); τ₀ is 0 for a profile at the limit (central
//! ratio within [`crate::LIMIT_MARGIN`] of it) and a plain difference otherwise (it is not
//! small then). At the limit τ ∝ Δ(x), the shell has Φ ∝ τ^{1/3}, 𝔵 ∝ Φ² and
//! d𝔵/dτ ∝ 𝔵^{-1/2}, so for Δ ∝ x^β
//!
//!   y ∝ x^{1+2β/3},   𝓋² ∝ x^{2−2β/3},   and the integrands x⁵/y, x²𝓋² ∝ x^{4−2β/3}:
//!
//! integrable for β < 15/2 (the tanh-sinh rule handles the end-point power), divergent for
//! β ≥ 15/2 (then 𝒰_ta and 𝒦_ta are infinite at the limit; below it they are finite). This is
//! the general-cosmology form of the E-dS appendix-A behaviour; without the cancellation-free
//! τ, the relative error of τ grows like 1e-16/Δ(x) and the integrals stop converging for
//! β ≳ 5.

use crate::CollapseError;
use crate::mapping::{Mapping, ShellAtTurnaround};
use cosmo::{Cosmology, ShellOrbit};
use profiles::InitialProfile;

/// Relative rounding of orbit times: a shell whose collapse time falls short of the outer
/// turn-around by less than this has collapsed *at* turn-around (a profile at its limit).
const COLLAPSE_SLACK: f64 = 1e-12;
/// Below this relative seed change d₀ − d(x) the time left is formed from the central orbit
/// without cancellation (module docs); above it the plain difference t_c − t_ta loses at most
/// log10(1/0.01) ≈ 2 digits.
const DIFFERENCE_BELOW: f64 = 1e-2;

/// The general-cosmology mapping for one profile and one seed.
#[derive(Debug, Clone, Copy)]
pub struct GeneralMapping<'a> {
    cosmo: Cosmology,
    profile: &'a dyn InitialProfile,
    seed: f64,
    outer: ShellOrbit,
    /// The orbit of the central seed d₀ = C·seed.
    inner: ShellOrbit,
    /// τ₀ = t_c(d₀) − t_ta ≥ 0, zero at the no-crossing limit.
    inner_time_left: f64,
}

impl<'a> GeneralMapping<'a> {
    /// The mapping for `profile` with outer seed `seed` = δ̄_i(R_i)/a_i, whose no-crossing
    /// limit ([`crate::max_central_ratio`]) is `max_central_ratio`.
    ///
    /// # Errors
    /// When the outer shell never turns around (seed below eq:di_ai_cr);
    /// [`CollapseError::ShellCrossingBeforeTurnaround`] when the profile's central ratio
    /// exceeds the limit ([`crate::crosses_before_turnaround`]).
    pub fn new(
        cosmo: &Cosmology,
        profile: &'a dyn InitialProfile,
        seed: f64,
        max_central_ratio: f64,
    ) -> Result<Self, CollapseError> {
        let central = profile.central_ratio();
        if crate::crosses_before_turnaround(central, max_central_ratio) {
            return Err(CollapseError::ShellCrossingBeforeTurnaround {
                central_ratio: central,
                max: max_central_ratio,
                z_c: None,
            });
        }
        let outer = ShellOrbit::new(cosmo, seed)?;
        let inner = ShellOrbit::new(cosmo, central * seed)?;
        let inner_time_left = if crate::at_limit(central, max_central_ratio) {
            0.0
        } else {
            (inner.collapse_time() - outer.turnaround_time()).max(0.0)
        };
        Ok(Self {
            cosmo: *cosmo,
            profile,
            seed,
            outer,
            inner,
            inner_time_left,
        })
    }

    /// τ = t_c(d(x)) − t_ta, the time the shell at x has left when the outer shell turns
    /// around (module docs).
    fn time_left(&self, x: f64, orbit: &ShellOrbit) -> f64 {
        let seed_change = -self.profile.depth(x) * self.seed;
        if seed_change.abs() < DIFFERENCE_BELOW * self.inner.seed() {
            orbit.collapse_time_change(&self.inner, seed_change) + self.inner_time_left
        } else {
            orbit.collapse_time() - self.outer.turnaround_time()
        }
    }

    /// 𝔛_ta, the outer shell's turn-around radius (eq:x_ta_def).
    #[doc(alias = "X_ta")]
    pub fn x_ta(&self) -> f64 {
        self.outer.turnaround_radius()
    }

    /// H0·t_ta, the outer shell's turn-around time (eq:t_ta_1).
    pub fn turnaround_time(&self) -> f64 {
        self.outer.turnaround_time()
    }
}

impl Mapping for GeneralMapping<'_> {
    fn shell(&self, x: f64) -> Result<ShellAtTurnaround, CollapseError> {
        let t_ta = self.outer.turnaround_time();
        let orbit = ShellOrbit::new(&self.cosmo, self.profile.shape(x) * self.seed)?;
        let t_c = orbit.collapse_time();
        let time_left = self.time_left(x, &orbit);
        if time_left < -t_ta * COLLAPSE_SLACK {
            return Err(CollapseError::ShellCollapsed {
                x,
                collapse_time: t_c,
                turnaround_time: t_ta,
            });
        }
        // Expanding shells: ψ from t(ψ) = t_ta. Infalling shells: by the orbit's time symmetry
        // Φ = 2π − ψ solves t(Φ) = t_c − t_ta, which keeps Φ's relative precision as the shell
        // nears the centre (inverting t(ψ) near 2π would amplify rounding by 1/Φ³). A shell of
        // a profile at its no-crossing limit can reach the centre just as the outer shell turns
        // around: then Φ = 0, y = 0 and the infall speed is infinite.
        let (sin_half, cos_half, dtime_dangle, angle) = if t_ta <= orbit.turnaround_time() {
            let psi = orbit.angle_at_time(t_ta)?;
            let (s, c) = (0.5 * psi).sin_cos();
            (s, c, orbit.dtime_dangle(psi), psi)
        } else {
            let phi = orbit.angle_at_time(time_left.max(0.0))?;
            let (s, c) = (0.5 * phi).sin_cos();
            (
                s,
                -c,
                orbit.dtime_dangle(phi),
                2.0 * std::f64::consts::PI - phi,
            )
        };
        let x_ta = self.outer.turnaround_radius();
        let radius = orbit.turnaround_radius() * sin_half * sin_half;
        // d𝔵/dτ with 𝔵 = 𝔵_TA sin²(ψ/2): d𝔵/dψ = 𝔵_TA sin(ψ/2) cos(ψ/2).
        let speed = if sin_half == 0.0 {
            f64::INFINITY
        } else {
            orbit.turnaround_radius() * sin_half * cos_half / dtime_dangle
        };
        // eq:v_def in these units: 𝓋² = x² 𝔛_ta (d𝔵/dτ)² / Ω_m.
        Ok(ShellAtTurnaround {
            y: x * radius / x_ta,
            velocity_squared: x * x * x_ta * speed * speed / self.cosmo.omega_m(),
            angle,
        })
    }

    fn zeta(&self) -> f64 {
        self.cosmo.omega_lambda() / self.cosmo.omega_m() * self.x_ta().powi(3)
    }
}
