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
//! The arrays are kept sorted by radius, so the rank is the array index. After each drift the
//! order is restored by an insertion sort over the disordered range only; each adjacent swap is
//! one shell crossing. One fused pass per step does kick, drift, reflection at the inner sphere,
//! the new acceleration, the closing kick and the maxima that set the next step. With
//! thick-shell softening a separate, unfused step is taken instead (`step_softened`).

use crate::soften;

/// Shells per block of the step-size maxima: a re-sorted range only re-reduces its blocks.
const BLOCK: usize = 128;

/// The constants of the equations of motion in code units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dynamics {
    /// K·Δm̃ = Ω_m/(2𝔛_0³N): the gravitational acceleration of rank k is −grav·(k+1)/r̃².
    pub grav: f64,
    /// Ω_Λ: the outward Λ acceleration Ω_Λ r̃.
    pub lambda: f64,
    /// r̃_in, the radius of the reflecting inner sphere.
    pub inner_radius: f64,
    /// Δm̃ = 1/N.
    pub shell_mass: f64,
    /// w, the thick-shell width in r̃ (0: thin shells), see the `soften` module.
    pub softening: f64,
}

impl Dynamics {
    /// Acceleration du/dt̃ of the shell of rank `rank` at radius `r` (eq:eom_appendix).
    #[inline(always)]
    pub(crate) fn acceleration(&self, rank: usize, r: f64) -> f64 {
        let inv = 1.0 / r;
        self.lambda * r - self.grav * (rank as f64 + 1.0) * inv * inv
    }
}

/// The step-size criteria (App. C) in code units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepRule {
    /// c_dyn·π/2: Δt̃_dyn = c_dyn (π/2) / √(max K m̃/r̃³).
    pub dyn_factor: f64,
    /// c_v: Δt̃_v = c_v / (max|u| + εΩ_m/2).
    pub safety_v: f64,
    /// c_a: Δt̃_a = c_a / √(max|du/dt̃| + εΩ_m/2).
    pub safety_a: f64,
    /// εΩ_m/2, the paper's ε in code units.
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
    /// First and last offset i in the block with r̃_i < r̃_{i−1} (offset 0 compares with the
    /// shell below the block), or `None` if the block continues the order.
    disorder: Option<(usize, usize)>,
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
    /// Per-block maxima of the step criteria.
    block_max: Vec<StepMaxima>,
    /// Scratch: rank ranges [first, last] of the last drift's descents r̃_i < r̃_{i−1}, ascending;
    /// between them the radii were pairwise ordered.
    disorder: Vec<(usize, usize)>,
    /// Scratch: merged rank ranges [lo, hi] that moved in the last re-sort.
    moved: Vec<(usize, usize)>,
    /// Scratch: blocks whose maxima the re-sort invalidated.
    stale: Vec<bool>,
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
        let blocks = n.div_ceil(BLOCK);
        let mut arrays = ShellArrays {
            radius,
            velocity,
            accel,
            id: (0..n as u32).collect(),
            block_max: vec![StepMaxima::default(); blocks],
            disorder: Vec::new(),
            moved: Vec::new(),
            stale: vec![false; blocks],
        };
        for b in 0..blocks {
            arrays.reduce_block(b, dynamics);
        }
        arrays
    }

    /// Number of shells.
    pub(crate) fn len(&self) -> usize {
        self.radius.len()
    }

    /// Maxima of the step criteria over all shells.
    pub(crate) fn maxima(&self) -> StepMaxima {
        self.block_max
            .iter()
            .fold(StepMaxima::default(), |a, &b| a.merge(b))
    }

    /// Recomputes the maxima of block `b` from the stored state.
    fn reduce_block(&mut self, b: usize, dynamics: &Dynamics) {
        let lo = b * BLOCK;
        let hi = (lo + BLOCK).min(self.len());
        let radius = &self.radius[lo..hi];
        let mut density = [0.0f64; BLOCK];
        let density = &mut density[..radius.len()];
        for ((q, &r), count) in density.iter_mut().zip(radius).zip(lo as i32 + 1..) {
            let inv = 1.0 / r;
            *q = dynamics.grav * f64::from(count) * inv * inv * inv;
        }
        self.block_max[b] = StepMaxima {
            density: lane_max(density, |q| q),
            speed: lane_max(&self.velocity[lo..hi], f64::abs),
            accel: lane_max(&self.accel[lo..hi], f64::abs),
            approach: 0.0,
        };
    }

    /// One KDK step of length `dt` for all shells; returns the maxima for the next step.
    ///
    /// On return the arrays are sorted again, accelerations and velocities use the new ranks,
    /// and `events` has been advanced by this step's crossings and reflections.
    pub(crate) fn step(
        &mut self,
        dt: f64,
        dynamics: &Dynamics,
        events: &mut EventCounts,
    ) -> StepMaxima {
        let half = 0.5 * dt;
        let n = self.len();
        let mut total = StepMaxima::default();
        self.disorder.clear();
        let mut prev = f64::NEG_INFINITY;
        let blocks = self.block_max.len();
        for b in 0..blocks {
            let lo = b * BLOCK;
            let hi = (lo + BLOCK).min(n);
            let stats = kdk_block(
                &mut self.radius[lo..hi],
                &mut self.velocity[lo..hi],
                &mut self.accel[lo..hi],
                lo,
                prev,
                dt,
                half,
                dynamics,
            );
            prev = self.radius[hi - 1];
            self.block_max[b] = stats.maxima;
            if let Some((first, last)) = stats.disorder {
                self.disorder.push((lo + first, lo + last));
            }
            events.reflections += stats.reflections;
            total = total.merge(stats.maxima);
        }
        if !self.disorder.is_empty() {
            self.restore_order(half, dynamics, events);
            total = self.maxima();
        }
        total
    }

    /// Softened accelerations of the current (sorted, synchronised) state and the maxima of
    /// the step criteria, the crossing time scale included (see the `soften` module).
    pub(crate) fn soft_forces(&mut self, dynamics: &Dynamics) -> StepMaxima {
        let m = soften::accelerations(&self.radius, &self.velocity, &mut self.accel, dynamics);
        StepMaxima {
            density: m.density,
            speed: lane_max(&self.velocity, f64::abs),
            accel: m.accel,
            approach: m.approach,
        }
    }

    /// One KDK step of length `dt` with thick-shell softening; returns the next maxima.
    ///
    /// Kept apart from the fused thin-shell pass: the softened force needs the new radius
    /// order of the neighbours, so the passes are kick + drift, a full insertion sort
    /// (O(N + crossings)), the softened force and the closing kick.
    pub(crate) fn step_softened(
        &mut self,
        dt: f64,
        dynamics: &Dynamics,
        events: &mut EventCounts,
    ) -> StepMaxima {
        let half = 0.5 * dt;
        let rin = dynamics.inner_radius;
        for ((r, v), &g) in self
            .radius
            .iter_mut()
            .zip(self.velocity.iter_mut())
            .zip(&self.accel)
        {
            let vh = *v + g * half;
            let x = *r + vh * dt;
            if x < rin {
                *r = 2.0 * rin - x;
                *v = -vh;
                events.reflections += 1;
            } else {
                *r = x;
                *v = vh;
            }
        }
        for i in 1..self.len() {
            let r = self.radius[i];
            if r >= self.radius[i - 1] {
                continue;
            }
            let (v, id) = (self.velocity[i], self.id[i]);
            let mut j = i;
            while j > 0 && self.radius[j - 1] > r {
                self.radius[j] = self.radius[j - 1];
                self.velocity[j] = self.velocity[j - 1];
                self.id[j] = self.id[j - 1];
                j -= 1;
            }
            self.radius[j] = r;
            self.velocity[j] = v;
            self.id[j] = id;
            events.crossings += (i - j) as u64;
        }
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

    /// Insertion sort over the disordered ranges, then the rank-dependent fix-ups.
    ///
    /// Each descent range of the drift is sorted in; past its end only the shells that are
    /// still below the sorted prefix move, and the first one in place ends the run up to the
    /// next range (the radii there were pairwise ordered). Moving the shell at `i` down to `j`
    /// shifts the shells in [j, i] by one rank, so only those get their acceleration (and the
    /// closing half kick, which used the stale rank) redone; the ranges are merged as they
    /// come and their blocks re-reduced.
    fn restore_order(&mut self, half: f64, dynamics: &Dynamics, events: &mut EventCounts) {
        let n = self.len();
        let ShellArrays {
            radius,
            velocity,
            accel,
            id,
            disorder,
            moved,
            ..
        } = self;
        moved.clear();
        let mut crossings = 0u64;
        let mut sink = |i: usize| -> bool {
            let r = radius[i];
            if r >= radius[i - 1] {
                return false;
            }
            let (v, g, s) = (velocity[i], accel[i], id[i]);
            let mut j = i;
            while j > 0 && radius[j - 1] > r {
                radius[j] = radius[j - 1];
                velocity[j] = velocity[j - 1];
                accel[j] = accel[j - 1];
                id[j] = id[j - 1];
                j -= 1;
            }
            radius[j] = r;
            velocity[j] = v;
            accel[j] = g;
            id[j] = s;
            crossings += (i - j) as u64;
            let (mut lo, mut hi) = (j, i);
            while let Some(&(plo, phi)) = moved.last() {
                if phi + 1 < lo {
                    break;
                }
                lo = lo.min(plo);
                hi = hi.max(phi);
                moved.pop();
            }
            moved.push((lo, hi));
            true
        };
        let mut next = 1;
        for &(first, last) in disorder.iter() {
            while next < first && sink(next) {
                next += 1;
            }
            for i in first.max(next)..=last {
                sink(i);
            }
            next = next.max(last + 1);
        }
        while next < n && sink(next) {
            next += 1;
        }
        events.crossings += crossings;
        for &(lo, hi) in moved.iter() {
            for k in lo..=hi {
                let g_new = dynamics.acceleration(k, radius[k]);
                velocity[k] += (g_new - accel[k]) * half;
                accel[k] = g_new;
            }
            for b in lo / BLOCK..=hi / BLOCK {
                self.stale[b] = true;
            }
        }
        for b in 0..self.stale.len() {
            if self.stale[b] {
                self.reduce_block(b, dynamics);
                self.stale[b] = false;
            }
        }
    }
}

/// The fused KDK pass over one block of at most [`BLOCK`] ranks starting at `rank0`.
///
/// `prev` is the new radius of the shell just below the block (−∞ for the first block).
/// Phase 1 is an element-wise loop the compiler vectorises (its only loop-carried value is the
/// reflection count); phase 2 reduces the block, still in L1, to the maxima of the step
/// criteria, [`LANES`] shells at a time with one maximum per lane, and phase 3 checks the
/// radius order; both are vectorisable too.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn kdk_block(
    radius: &mut [f64],
    velocity: &mut [f64],
    accel: &mut [f64],
    rank0: usize,
    prev: f64,
    dt: f64,
    half: f64,
    d: &Dynamics,
) -> PassStats {
    let two_rin = 2.0 * d.inner_radius;
    let rin = d.inner_radius;
    let (grav, lam) = (d.grav, d.lambda);
    let mut density = [0.0f64; BLOCK];
    let density = &mut density[..radius.len()];
    let mut reflections = 0u64;
    // Ranks as i32 (N < 2³¹ is checked at construction): i32 → f64 converts in vector lanes.
    let first = rank0 as i32 + 1;
    for ((((r, v), g), q), count) in radius
        .iter_mut()
        .zip(velocity.iter_mut())
        .zip(accel.iter_mut())
        .zip(density.iter_mut())
        .zip(first..)
    {
        let vh = *v + *g * half;
        let x = *r + vh * dt;
        let hit = x < rin;
        let x = if hit { two_rin - x } else { x };
        let vh = if hit { -vh } else { vh };
        reflections += u64::from(hit);
        let inv = 1.0 / x;
        let gg = grav * f64::from(count) * inv * inv;
        let gn = lam * x - gg;
        *v = vh + gn * half;
        *g = gn;
        *r = x;
        *q = gg * inv;
    }
    PassStats {
        maxima: StepMaxima {
            density: lane_max(density, |q| q),
            speed: lane_max(velocity, f64::abs),
            accel: lane_max(accel, f64::abs),
            approach: 0.0,
        },
        reflections,
        disorder: descents(radius, prev),
    }
}

/// The first and last offset i with r̃_i < r̃_{i−1} (r̃_{−1} = `prev`), if any.
#[inline(always)]
fn descents(radius: &[f64], prev: f64) -> Option<(usize, usize)> {
    let inner = radius
        .iter()
        .zip(&radius[1..])
        .fold(0u32, |n, (&a, &b)| n + u32::from(b < a));
    let edge = radius.first().is_some_and(|&r| r < prev);
    if inner == 0 && !edge {
        return None;
    }
    let descent = |i: &usize| radius[*i] < if *i == 0 { prev } else { radius[*i - 1] };
    let first = (0..radius.len()).find(descent)?;
    let last = (0..radius.len()).rfind(descent)?;
    Some((first, last))
}

/// Lanes of the reductions: four independent maxima the compiler keeps in one vector register.
const LANES: usize = 4;

/// max over `values` of `f(value)` (all ≥ 0), by per-lane compare-and-select.
#[inline(always)]
fn lane_max(values: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    let mut lanes = [0.0f64; LANES];
    let (chunks, tail) = values.as_chunks::<LANES>();
    for c in chunks {
        for l in 0..LANES {
            let x = f(c[l]);
            lanes[l] = if x > lanes[l] { x } else { lanes[l] };
        }
    }
    for &v in tail {
        let x = f(v);
        lanes[0] = if x > lanes[0] { x } else { lanes[0] };
    }
    lanes.iter().fold(0.0f64, |m, &x| m.max(x))
}
