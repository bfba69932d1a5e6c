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

    /// The drift r̃ → `x` with velocity `u` (sign only) from `r`, with the inner sphere: the
    /// new radius and velocity and whether the shell bounced off the sphere. The sphere is
    /// App. C's hard wall, which stands in for the unresolved passage through the centre: a
    /// shell that would end inside r̃_in moving inward bounces elastically, its speed kept.
    /// One that comes from outside is mirrored about r̃_in (x → 2r̃_in − x: the drift with a
    /// bounce at the wall), the only event counted as a reflection. One that is already
    /// inside (an early start puts shells there, still expanding) and turns inward there
    /// has turned around inside the wall: it bounces where it is (x → r) and so stays at its
    /// turn-around radius with its energy, neither falling through the unresolved centre nor
    /// pushed outward. Branch-free.
    #[inline(always)]
    pub(crate) fn reflect(&self, r: f64, x: f64, u: f64) -> (f64, f64, bool) {
        let rin = self.inner_radius;
        let inward = x < rin && u < 0.0;
        let outside = r >= rin;
        let bounced = if outside { 2.0 * rin - x } else { r };
        let x = if inward { bounced } else { x };
        let u = if inward { -u } else { u };
        (x, u, inward && outside)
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

#[cfg(test)]
mod tests {
    use super::Dynamics;

    const SPHERE: Dynamics = Dynamics {
        grav: 1.0,
        lambda: 0.0,
        inner_radius: 0.5,
        shell_mass: 1.0,
        softening: 0.0,
    };

    #[test]
    fn the_sphere_mirrors_shells_from_outside_and_turns_inner_ones_where_they_are() {
        // from outside, a drift 0.6 → 0.3 is the drift 0.6 → 0.5 → 0.7 with the bounce:
        // a reflection, the speed kept
        assert_eq!(SPHERE.reflect(0.6, 0.3, -2.0), (0.7, 2.0, true));
        // onto the sphere exactly (the paper's t₀ puts the innermost shell there)
        assert_eq!(SPHERE.reflect(0.5, 0.4, -1.0), (0.6, 1.0, true));
        // inside, turning inward: it stays where it is, with its speed (so its energy)
        // kept, and is no reflection
        assert_eq!(SPHERE.reflect(0.2, 0.1, -1.0), (0.2, 1.0, false));
        // inside, moving out, and outside, moving anywhere: free
        assert_eq!(SPHERE.reflect(0.2, 0.3, 1.0), (0.3, 1.0, false));
        assert_eq!(SPHERE.reflect(0.8, 0.6, -1.0), (0.6, -1.0, false));
    }
}
