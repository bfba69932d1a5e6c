//! The kick–drift–kick leapfrog over equal-mass shells kept in radius order (App. C).
//!
//! Code units (App. C, "Integration Scheme"): radius r̃ = r/R_0, time t̃ = H₀t, mass m̃ = m/M_0.
//! The stored velocity is u = dr̃/dt̃ = (Ω_m/2)·ṽ (the paper's ṽ = v/(R_0H₀Ω_m/2)), so the drift
//! is r̃ += u Δt̃ and eq:eom_appendix with eq:mo_code and eq:delta_0 reads
//!
//! ```text
//! du_j/dt̃ = −K m̃_j / r̃_j² + Ω_Λ r̃_j,   K = Ω_m / (2 𝔛_0³)   (= (Ω_m/2)·ã_j of the paper)
//! ```
//!
//! with m̃_j = (rank_j + 1)·Δm̃ the mass at or inside shell j (rank 0 is the innermost shell).
//! The arrays are kept sorted by radius, so the rank is the array index. One fused pass per
//! step, block by block of `BLOCK` ranks, does kick, drift, reflection at the inner sphere,
//! the new acceleration, the closing kick and the maxima that set the next step; each block is
//! then sorted into the sorted ranks below it while it is still in cache, by an insertion sort
//! over the drift's descents only (the `order` module; each adjacent exchange is one shell
//! crossing), and the re-ranked shells get their force redone. With thick-shell softening a
//! separate, unfused step is taken instead (`step_softened`).

use crate::dynamics::Dynamics;
use crate::order::{self, Descents};
use crate::soften;

/// Shells per block of the fused pass: its descents are scanned while it is still in L1.
const BLOCK: usize = 128;

/// The step-size criteria (App. C) in code units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepRule {
    /// c_dyn·π/2: Δt̃_dyn = c_dyn (π/2) / √(max K m̃/r̃³).
    pub dyn_factor: f64,
    /// c_v ℓ: Δt̃_v = c_v ℓ / (max|u| + εℓΩ_m/2), with ℓ = ℓ_max/R₀ the criteria's length
    /// in r̃ (𝔛_c/𝔛_0: App. C's ℓ_max = R₀, taken at 𝔛_c so that it does not depend on the
    /// start).
    pub safety_v: f64,
    /// c_a √ℓ: Δt̃_a = c_a √ℓ / √(max|du/dt̃| + εℓΩ_m/2).
    pub safety_a: f64,
    /// εℓΩ_m/2, the paper's ε in code units.
    pub epsilon: f64,
    /// 2w/n_cross: Δt̃_cross = 2w/(n_cross max|Δu|), the overlap time 2w/|Δu| of a crossing
    /// pair split into n_cross steps (0 without softening).
    pub crossing: f64,
}

/// Maxima over shells that set the next global step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct StepMaxima {
    /// max K m̃/r̃³ (inverse square of the dynamical time up to π/2).
    pub density: f64,
    /// max |u|.
    pub speed: f64,
    /// max |du/dt̃|.
    pub accel: f64,
    /// max |u_j − u_k| over overlapping and adjacent pairs (softened runs only, else 0).
    pub approach: f64,
}

impl StepMaxima {
    #[inline]
    fn merge(self, o: StepMaxima) -> StepMaxima {
        StepMaxima {
            density: self.density.max(o.density),
            speed: self.speed.max(o.speed),
            accel: self.accel.max(o.accel),
            approach: self.approach.max(o.approach),
        }
    }
}

impl StepRule {
    /// min{Δt̃_dyn, Δt̃_v, Δt̃_a} from the maxima (the Δt̃_end cap is applied by the caller).
    pub(crate) fn step(&self, m: StepMaxima) -> f64 {
        let dyn_step = self.dyn_factor / m.density.sqrt();
        let v_step = self.safety_v / (m.speed + self.epsilon);
        let a_step = self.safety_a / (m.accel + self.epsilon).sqrt();
        let step = dyn_step.min(v_step).min(a_step);
        if self.crossing > 0.0 {
            step.min(self.crossing / (m.approach + self.epsilon))
        } else {
            step
        }
    }
}

/// Statistics of one fused pass over one block.
#[derive(Debug, Clone, Copy, Default)]
struct PassStats {
    maxima: StepMaxima,
    reflections: u64,
}

/// The shells in structure-of-arrays form, sorted by radius, with synchronised velocities.
#[derive(Debug, Clone)]
pub(crate) struct ShellArrays {
    /// r̃ of the shell at each rank, ascending.
    pub radius: Vec<f64>,
    /// u = dr̃/dt̃ at the same time as `radius`.
    pub velocity: Vec<f64>,
    /// du/dt̃ at the same time, with the rank-consistent enclosed mass.
    pub accel: Vec<f64>,
    /// The initial index (0 = innermost at the start) of the shell at each rank.
    pub id: Vec<u32>,
    /// Scratch: where the last drift broke the radius order.
    descents: Descents,
    /// Scratch: rank ranges [lo, hi] re-ranked by the last re-sort.
    moved: Vec<(usize, usize)>,
}

/// Counters of the events of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct EventCounts {
    /// Adjacent swaps done to restore radius order: pairwise shell crossings.
    pub crossings: u64,
    /// Bounces off the inner sphere.
    pub reflections: u64,
}

impl ShellArrays {
    /// Builds the arrays from radii and velocities already sorted by radius (ids 0..N).
    pub(crate) fn new(radius: Vec<f64>, velocity: Vec<f64>, dynamics: &Dynamics) -> ShellArrays {
        let n = radius.len();
        let accel = radius
            .iter()
            .enumerate()
            .map(|(k, &r)| dynamics.acceleration(k, r))
            .collect();
        ShellArrays {
            radius,
            velocity,
            accel,
            id: (0..n as u32).collect(),
            descents: Descents::default(),
            moved: Vec::new(),
        }
    }

    /// Number of shells.
    pub(crate) fn len(&self) -> usize {
        self.radius.len()
    }

    /// Maxima of the step criteria over all shells, from the stored state.
    pub(crate) fn maxima(&self, dynamics: &Dynamics) -> StepMaxima {
        let counts = 1..=self.len() as i32;
        StepMaxima {
            density: max_abs(
                counts
                    .zip(&self.radius)
                    .map(|(k, &r)| dynamics.density(k, r)),
            ),
            speed: max_abs(self.velocity.iter().copied()),
            accel: max_abs(self.accel.iter().copied()),
            approach: 0.0,
        }
    }

    /// One KDK step of length `dt` for all shells; returns the maxima for the next step.
    ///
    /// On return the arrays are sorted again, accelerations and velocities use the new ranks,
    /// and `events` has been advanced by this step's crossings and reflections.
    #[inline(always)]
    pub(crate) fn step(
        &mut self,
        dt: f64,
        dynamics: &Dynamics,
        events: &mut EventCounts,
    ) -> StepMaxima {
        let half = 0.5 * dt;
        let n = self.len();
        let mut total = StepMaxima::default();
        for lo in (0..n).step_by(BLOCK) {
            let hi = (lo + BLOCK).min(n);
            let stats = kdk_block(
                &mut self.radius[lo..hi],
                &mut self.velocity[lo..hi],
                &mut self.accel[lo..hi],
                lo,
                dt,
                half,
                dynamics,
            );
            events.reflections += stats.reflections;
            total = total.merge(stats.maxima);
            // The ranks below `lo` are sorted: sort this block in while it is still in cache.
            let prev = if lo > 0 {
                self.radius[lo - 1]
            } else {
                f64::NEG_INFINITY
            };
            self.descents.clear();
            self.descents.scan(&self.radius[lo..hi], lo, prev);
            if !self.descents.is_empty() {
                total = total.merge(self.restore_order(lo, hi, half, dynamics, events));
            }
        }
        total
    }

    /// Softened accelerations of the current (sorted, synchronised) state and the maxima of
    /// the step criteria, the crossing time scale included (see the `soften` module).
    pub(crate) fn soft_forces(&mut self, dynamics: &Dynamics) -> StepMaxima {
        let m = soften::accelerations(&self.radius, &self.velocity, &mut self.accel, dynamics);
        StepMaxima {
            density: m.density,
            speed: max_abs(self.velocity.iter().copied()),
            accel: m.accel,
            approach: m.approach,
        }
    }

    /// One KDK step of length `dt` with thick-shell softening; returns the next maxima.
    ///
    /// Kept apart from the fused thin-shell pass: the softened force needs the new radius
    /// order of the neighbours, so the passes are kick + drift, the insertion sort, the
    /// softened force and the closing kick.
    pub(crate) fn step_softened(
        &mut self,
        dt: f64,
        dynamics: &Dynamics,
        events: &mut EventCounts,
    ) -> StepMaxima {
        let half = 0.5 * dt;
        for ((r, v), &g) in self
            .radius
            .iter_mut()
            .zip(self.velocity.iter_mut())
            .zip(&self.accel)
        {
            let vh = *v + g * half;
            let (x, vh, hit) = dynamics.reflect(*r, *r + vh * dt, vh);
            *r = x;
            *v = vh;
            events.reflections += u64::from(hit);
        }
        self.descents.scan_all(&self.radius, BLOCK);
        let mut payload = (&mut self.velocity[..], &mut self.id[..]);
        self.moved.clear();
        events.crossings += order::restore(
            &mut self.radius,
            0,
            &self.descents,
            &mut payload,
            &mut self.moved,
        );
        let m = soften::accelerations(&self.radius, &self.velocity, &mut self.accel, dynamics);
        let mut speed = 0.0f64;
        for (v, &g) in self.velocity.iter_mut().zip(&self.accel) {
            *v += g * half;
            speed = speed.max(v.abs());
        }
        StepMaxima {
            density: m.density,
            speed,
            accel: m.accel,
            approach: m.approach,
        }
    }

    /// Insertion sort over the drift's descents, then the rank-dependent fix-ups.
    ///
    /// Only the shells in the re-ranked ranges get their acceleration (and the closing half
    /// kick, which used the stale rank) redone; for a shell there whose rank did not change
    /// the redo changes nothing, bit for bit. Returns the maxima of the step criteria over
    /// the redone shells: the step rule takes the larger of a re-ranked shell's values before
    /// and after, which never gives a longer step than the exact rule and spares a pass over
    /// all shells after every re-sort.
    #[inline(always)]
    fn restore_order(
        &mut self,
        lo: usize,
        hi: usize,
        half: f64,
        dynamics: &Dynamics,
        events: &mut EventCounts,
    ) -> StepMaxima {
        let ShellArrays {
            radius,
            velocity,
            accel,
            id,
            descents,
            moved,
        } = self;
        moved.clear();
        let mut payload = (&mut velocity[..], &mut accel[..], &mut id[..]);
        let crossings = order::restore(&mut radius[..hi], lo, descents, &mut payload, moved);
        events.crossings += crossings;
        // Maxima as integer maxima of magnitude keys, as in the fused pass.
        let (mut density, mut speed, mut acc) = (0i64, 0i64, 0i64);
        for &(lo, hi) in moved.iter() {
            let shells = radius[lo..=hi]
                .iter()
                .zip(&mut velocity[lo..=hi])
                .zip(&mut accel[lo..=hi]);
            for (((&r, v), g), count) in shells.zip(lo as i32 + 1..) {
                let (gg, inv) = dynamics.gravity(f64::from(count), r);
                let g_new = dynamics.lambda * r - gg;
                *v += (g_new - *g) * half;
                *g = g_new;
                density = density.max(magnitude_key(gg * inv));
                speed = speed.max(magnitude_key(*v));
                acc = acc.max(magnitude_key(g_new));
            }
        }
        StepMaxima {
            density: from_key(density),
            speed: from_key(speed),
            accel: from_key(acc),
            approach: 0.0,
        }
    }
}

/// The fused KDK pass over one block of at most [`BLOCK`] ranks starting at `rank0`.
///
/// One element-wise loop the compiler vectorises: its loop-carried values are the reflection
/// count and the maxima of the step criteria, all integer reductions ([`magnitude_key`]). The caller then scans
/// the block, still in L1, for descents of the radius order.
#[inline(always)]
fn kdk_block(
    radius: &mut [f64],
    velocity: &mut [f64],
    accel: &mut [f64],
    rank0: usize,
    dt: f64,
    half: f64,
    d: &Dynamics,
) -> PassStats {
    let lam = d.lambda;
    // Maxima as integer maxima of magnitude keys (a NaN would win and propagate).
    let (mut density, mut speed, mut acc) = (0i64, 0i64, 0i64);
    let mut reflections = 0u64;
    // Ranks as i32 (N < 2³¹ is checked at construction): i32 → f64 converts in vector lanes.
    let first = rank0 as i32 + 1;
    for (((r, v), g), count) in radius
        .iter_mut()
        .zip(velocity.iter_mut())
        .zip(accel.iter_mut())
        .zip(first..)
    {
        let vh = *v + *g * half;
        let (x, vh, hit) = d.reflect(*r, *r + vh * dt, vh);
        reflections += u64::from(hit);
        let (gg, inv) = d.gravity(f64::from(count), x);
        let gn = lam * x - gg;
        let vn = vh + gn * half;
        *v = vn;
        *g = gn;
        *r = x;
        density = density.max(magnitude_key(gg * inv));
        speed = speed.max(magnitude_key(vn));
        acc = acc.max(magnitude_key(gn));
    }
    PassStats {
        maxima: StepMaxima {
            density: from_key(density),
            speed: from_key(speed),
            accel: from_key(acc),
            approach: 0.0,
        },
        reflections,
    }
}

/// max |x| over `values` (0 when empty), as the maximum of their [`magnitude_key`]s.
#[inline(always)]
pub(crate) fn max_abs(values: impl Iterator<Item = f64>) -> f64 {
    from_key(values.fold(0, |m, x| m.max(magnitude_key(x))))
}

/// The bit pattern of |x| as a signed integer: keys of non-negative floats order like the
/// values (a NaN above +∞), so a maximum of keys is the maximum of the magnitudes, with a
/// NaN winning, as an integer reduction the compiler vectorises. Signed because the sign
/// bit is clear: AVX2 compares signed 64-bit lanes in one instruction but needs four for
/// unsigned ones (AVX-512 has both), which made the AVX2 copy of the passes 1.5–2× slower.
#[inline(always)]
pub(crate) fn magnitude_key(x: f64) -> i64 {
    x.abs().to_bits() as i64
}

/// The magnitude whose [`magnitude_key`] is `key` (≥ 0).
#[inline(always)]
pub(crate) fn from_key(key: i64) -> f64 {
    f64::from_bits(key as u64)
}
