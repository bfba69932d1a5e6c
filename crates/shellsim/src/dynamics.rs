//! The equations of motion of the shells in code units (App. C): gravity of the mass at or
//! inside a shell, the Λ push, the reflecting inner sphere and the thick-shell width. Both
//! integrators (`integrator`, `block`) and the softened forces (`soften`) read them.

/// The constants of the equations of motion in code units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dynamics {
    /// K·Δm̃ = Ω_m/(2𝔛_0³N): the gravitational acceleration of rank k is −grav·(k+1)/r̃².
    pub grav: f64,
    /// Ω_Λ: the outward Λ acceleration Ω_Λ r̃.
    pub lambda: f64,
    /// r̃_in, the radius of the reflecting inner sphere (see [`Dynamics::reflect`]).
    pub inner_radius: f64,
    /// Δm̃ = 1/N.
    pub shell_mass: f64,
    /// w, the thick-shell width in r̃ (0: thin shells), see the `soften` module.
    pub softening: f64,
}

impl Dynamics {
    /// (K m̃/r̃², 1/r̃) for the shell with `count` = rank + 1 shells at or inside it, at
    /// radius `r`: the inward gravity of eq:eom_appendix and the reciprocal it took. Every
    /// force of the integrators goes through here, so all round alike.
    #[inline(always)]
    pub(crate) fn gravity(&self, count: f64, r: f64) -> (f64, f64) {
        let inv = 1.0 / r;
        (self.grav * count * inv * inv, inv)
    }

    /// The drift r̃ → `x` with velocity `u` (sign only) from `r`, with the inner sphere:
    /// the new radius and velocity and whether the shell was reflected. A shell that would
    /// end inside r̃_in moving inward is mirrored: about r̃_in when it came from outside (a
    /// bounce, App. C), about its old radius when it was already inside (an early start puts
    /// shells there: they move out freely but are never let fall in). Branch-free.
    #[inline(always)]
    pub(crate) fn reflect(&self, r: f64, x: f64, u: f64) -> (f64, f64, bool) {
        let rin = self.inner_radius;
        let hit = x < rin && u < 0.0;
        let pivot = r.min(rin);
        let x = if hit { 2.0 * pivot - x } else { x };
        let u = if hit { -u } else { u };
        (x, u, hit)
    }

    /// Acceleration du/dt̃ of the shell of rank `rank` at radius `r` (eq:eom_appendix).
    #[inline(always)]
    pub(crate) fn acceleration(&self, rank: usize, r: f64) -> f64 {
        self.lambda * r - self.gravity(rank as f64 + 1.0, r).0
    }

    /// K m̃/r̃³ for the shell with `count` = rank + 1 shells at or inside it, at radius `r`:
    /// the inverse square of its dynamical time up to π/2.
    #[inline(always)]
    pub(crate) fn density(&self, count: i32, r: f64) -> f64 {
        let (gg, inv) = self.gravity(f64::from(count), r);
        gg * inv
    }
}
