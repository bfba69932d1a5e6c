//! Thick-shell softening of shell crossings (App. C, "soften"; Lu et al. 2006).
//!
//! Each shell is given a thickness w in r̃ (a fixed width, [`crate::ShellConfig::softening`])
//! with its mass spread uniformly across it. To leading order in w/r̃ (w ≤ r̃_in ≤ r̃) the
//! mass is uniform in r̃ across the width, and the mutual energy of two shells at r̃_j, r̃_k,
//! −G Δm² ⟨1/max(r, r')⟩ over both profiles, becomes −G Δm²/M(r̃_j, r̃_k) with the smoothed
//! maximum
//!
//! ```text
//! M = (r̃_j + r̃_k)/2 + g(s)/2,   s = r̃_j − r̃_k,   g(s) = ⟨|s + D|⟩ = |s| + (w − |s|)³/(3w²)
//! ```
//!
//! (D, the difference of two uniform offsets on [−w/2, w/2], has the triangular density on
//! [−w, w]; g = |s| for |s| ≥ w). The force on shell j from shell k is then
//! −G Δm² F(s)/M², with F = ∂M/∂r̃_j = P(D < s) the fraction of shell k's mass that lies below
//! shell j: 0 for s ≤ −w, (w + s)²/(2w²) up to s = 0, 1 − (w − s)²/(2w²) up to s = w, then 1.
//! F rises smoothly, so crossing shells overlap gradually; F(s) + F(−s) = 1, so the pair
//! forces derive from one pair energy and the leapfrog conserves the total energy below,
//! as it does for thin shells. Outside the overlap (|s| ≥ w) everything is the thin-shell
//! value, so w → 0 is the thin-shell code. Each shell also carries its own mass in its own
//! force (m̃_j counts shell j, App. C), as in the thin-shell code.
//!
//! A fixed width rather than a fraction of r̃: the pair energy then depends on the two radii
//! only through M (a symmetric function, so Newton's third law holds exactly) and the
//! overlap time of a crossing is simply 2w/|Δu|; with w a fraction of r̃ the two shells of a
//! pair would have different widths and the pair energy no closed form.
//!
//! Only shells within w of each other overlap; in radius order they are near neighbours, so
//! the force costs O(N + overlapping pairs) per step.

use crate::dynamics::Dynamics;

/// F(s) and g(s) of the module doc for |s| < w: the mass fraction of the other shell below
/// this one and the mean |separation| of the two mass distributions.
#[inline]
fn overlap(s: f64, w: f64) -> (f64, f64) {
    let inv_w2 = 1.0 / (w * w);
    if s >= 0.0 {
        let t = w - s;
        (1.0 - 0.5 * t * t * inv_w2, s + t * t * t * inv_w2 / 3.0)
    } else {
        let t = w + s;
        (0.5 * t * t * inv_w2, -s + t * t * t * inv_w2 / 3.0)
    }
}

/// The smoothed maximum M(r̃_j, r̃_k) and F = ∂M/∂r̃_j of two overlapping shells (|s| < w).
#[inline]
pub(crate) fn pair(rj: f64, rk: f64, w: f64) -> (f64, f64) {
    let (f, g) = overlap(rj - rk, w);
    (0.5 * (rj + rk) + 0.5 * g, f)
}

/// Maxima of the step criteria from a softened force pass.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct SoftMaxima {
    /// max K m̃_eff/r̃³ with m̃_eff the softened enclosed mass.
    pub density: f64,
    /// max |du/dt̃|.
    pub accel: f64,
    /// max |u_j − u_k| over overlapping and adjacent pairs (the crossing time scale).
    pub approach: f64,
}

/// Softened accelerations du/dt̃ of shells sorted by radius (eq:eom_appendix with the
/// thick-shell enclosed mass), written to `accel`; `velocity` only feeds the crossing
/// criterion. Shell j feels the whole mass of the shells more than w below it (its rank
/// among them), its own mass and F/M² of each overlapping neighbour.
pub(crate) fn accelerations(
    radius: &[f64],
    velocity: &[f64],
    accel: &mut [f64],
    d: &Dynamics,
) -> SoftMaxima {
    let w = d.softening;
    let n = radius.len();
    let mut m = SoftMaxima::default();
    for j in 0..n {
        let r = radius[j];
        let u = velocity[j];
        let mut lo = j;
        let mut overlap_sum = 0.0;
        while lo > 0 && r - radius[lo - 1] < w {
            lo -= 1;
            let (big, f) = pair(r, radius[lo], w);
            overlap_sum += f / (big * big);
            m.approach = m.approach.max((u - velocity[lo]).abs());
        }
        let mut hi = j + 1;
        while hi < n && radius[hi] - r < w {
            let (big, f) = pair(r, radius[hi], w);
            overlap_sum += f / (big * big);
            m.approach = m.approach.max((u - velocity[hi]).abs());
            hi += 1;
        }
        if j + 1 < n {
            // The next shell outside: the pair that may overlap next.
            m.approach = m.approach.max((u - velocity[j + 1]).abs());
        }
        let inv = 1.0 / r;
        let gravity = d.grav * ((lo as f64 + 1.0) * inv * inv + overlap_sum);
        let g = d.lambda * r - gravity;
        accel[j] = g;
        m.density = m.density.max(gravity * inv);
        m.accel = m.accel.max(g.abs());
    }
    m
}

/// Σ over overlapping pairs of (1/M − 1/max(r̃_j, r̃_k)), the change of −Σ_pairs (the
/// gravitational energy in units of −G Δm²) that the softening makes; radii sorted.
pub(crate) fn energy_correction(radius: &[f64], w: f64) -> f64 {
    let mut sum = 0.0;
    for (j, &r) in radius.iter().enumerate() {
        for &below in radius[..j].iter().rev() {
            if r - below >= w {
                break;
            }
            let (big, _) = pair(r, below, w);
            sum += 1.0 / big - 1.0 / r;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences with h = 10⁻⁷ on O(1) sums: truncation ~h² and rounding
    /// ~10⁻¹⁶/h ≈ 10⁻⁹ relative; 10⁻⁶ leaves a wide margin.
    const DERIVATIVE_TOL: f64 = 1e-6;

    /// −W/(G Δm²) of sorted thick shells: Σ_j 1/r̃_j + Σ_pairs 1/M (thin-shell pair terms
    /// 1/max(r̃_j, r̃_k) = rank/r̃ of the outer one, plus the overlap correction).
    fn binding(radius: &[f64], w: f64) -> f64 {
        let mut sorted = radius.to_vec();
        sorted.sort_by(f64::total_cmp);
        let thin: f64 = sorted
            .iter()
            .enumerate()
            .map(|(k, r)| (k as f64 + 1.0) / r)
            .sum();
        thin + energy_correction(&sorted, w)
    }

    fn dynamics(w: f64) -> Dynamics {
        Dynamics {
            grav: 0.3,
            lambda: 0.7,
            inner_radius: 0.01,
            shell_mass: 0.01,
            softening: w,
        }
    }

    #[test]
    fn overlap_is_a_smooth_step_that_joins_the_thin_shell_values() {
        // F(−s) + F(s) = 1 (Newton's third law), and at |s| = w the values and slopes of the
        // thin shells: F ∈ {0, 1}, g = |s|, g′ = 2F − 1.
        let w = 0.1;
        for s in [-0.099, -0.05, -1e-3, 0.0, 0.02, 0.07] {
            let (f, g) = overlap(s, w);
            let (fm, gm) = overlap(-s, w);
            assert!((f + fm - 1.0).abs() < 1e-15, "F({s})");
            assert_eq!(g, gm, "g even at {s}");
            let h = 1e-7;
            let slope = (overlap(s + h, w).1 - overlap(s - h, w).1) / (2.0 * h);
            assert!((slope - (2.0 * f - 1.0)).abs() < DERIVATIVE_TOL, "g'({s})");
        }
        assert_eq!(overlap(w, w), (1.0, w));
        assert_eq!(overlap(-w, w), (0.0, w));
    }

    #[test]
    fn softened_force_is_minus_the_gradient_of_the_pair_energy() {
        // Radii with many overlaps (w = 0.05 over spacings ~0.01), sorted.
        let w = 0.05;
        let mut radius: Vec<f64> = (0..40)
            .map(|i| 0.5 + 0.0127 * i as f64 + 0.004 * (i as f64 * 1.7).sin())
            .collect();
        radius.sort_by(f64::total_cmp);
        let velocity = vec![0.0; radius.len()];
        let mut accel = vec![0.0; radius.len()];
        let d = dynamics(w);
        accelerations(&radius, &velocity, &mut accel, &d);
        for j in 0..radius.len() {
            let h = 1e-7;
            let mut up = radius.clone();
            up[j] += h;
            let mut down = radius.clone();
            down[j] -= h;
            // du_j/dt̃ = −N ∂W/∂r̃_j = grav ∂(−W/(GΔm²))/∂r̃_j (eq:eom_appendix).
            let gradient = (binding(&up, w) - binding(&down, w)) / (2.0 * h);
            let gravity = d.grav * gradient;
            let got = accel[j] - d.lambda * radius[j];
            assert!(
                (got - gravity).abs() < DERIVATIVE_TOL * gravity.abs(),
                "shell {j}: {got} vs {gravity}"
            );
        }
    }

    #[test]
    fn far_apart_shells_feel_the_thin_shell_force() {
        // Spacing 0.01 > w = 0.005: no overlaps, so the rank rule −grav (k+1)/r̃² holds.
        let radius: Vec<f64> = (0..50).map(|i| 0.2 + 0.01 * i as f64).collect();
        let mut accel = vec![0.0; radius.len()];
        let d = dynamics(0.005);
        accelerations(&radius, &vec![0.0; radius.len()], &mut accel, &d);
        for (k, (&a, &r)) in accel.iter().zip(&radius).enumerate() {
            let thin = d.lambda * r - d.grav * (k as f64 + 1.0) / (r * r);
            assert!((a - thin).abs() <= 1e-14 * thin.abs(), "rank {k}");
        }
        assert_eq!(energy_correction(&radius, 0.005), 0.0);
    }
}
