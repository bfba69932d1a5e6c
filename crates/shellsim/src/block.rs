//! Block (individual power-of-two) time steps: a hierarchical KDK leapfrog.
//!
//! The algorithm, in short: hierarchical block time steps as in Aarseth's and Makino's
//! (1991) N-body codes. Each shell steps by the power-of-two fraction of a base step that
//! its own step criteria allow; at each event (the end of a finest step) every shell drifts
//! to the event, the radius order is restored, and the shells whose step ends there get
//! their closing and next opening half kick. Ours adds two lazy tiers: the slow outer shells
//! are drifted only when one of them is due or the fast ones could reach them. A base step
//! is [`BlockSystem::block_step`]: its set-up passes [`BlockSystem::own_steps`],
//! [`BlockSystem::base_step`], [`BlockSystem::open_kicks`], [`BlockSystem::census`] and
//! [`BlockSystem::tiers`], then one event per finest step ([`next_event`]):
//! [`BlockSystem::drift_to_event`] (the drifts by tier and [`BlockSystem::restore_order`]),
//! [`BlockSystem::kick_pass`] and [`BlockSystem::raise_splits`]. The details:
//!
//! Each base step Δ is split into 2^40 ticks. Shell i takes steps τ_i = Δ/2^{k_i}, with k_i
//! the smallest level whose step is within its own criteria min{Δt̃_dyn,i, Δt̃_v,i, Δt̃_a,i}
//! (the global scheme takes the minimum over all shells instead). Δ is chosen so that the
//! finest level's step is exactly the global step (the smallest own step); it spans at
//! least 2^8 and at most 2^40 of those and never passes Δt̃_end. A shell's steps end at
//! multiples of its step, so at tick T the shells with k_i ≥ 40 − trailing_zeros(T) are due.
//! At every event (a finest step) the shells drift to the event time — a shell's velocity is
//! constant during its own step, so several short drifts are one long one — the radius order
//! is restored, and only the due shells get their closing half kick (with their rank at that
//! time) and the opening half kick of their next step. A due shell may refine to any finer
//! level, or coarsen by one level when the coarser step is aligned with T. At the end of a
//! base step all shells are synchronised: energies are sampled and levels reassigned there.
//!
//! Cost per event: the shells below a split rank are drifted at every event, scanned for
//! descents of the radius order while still in L1 and re-sorted; above it two lazy tiers
//! (all shells at or above a tier's split are on levels ≤ its coarse level) are drifted only
//! at events where one of their shells is due, or when the shells below could reach them
//! (checked at every event against the largest speed at and above the tier, so the ranks
//! stay exact). The levels are chosen at each base step to minimise the shells drifted per
//! event (see [`BlockSystem::choose_tiers`]). The levels are kept by rank and moved by the
//! insertion sort with the radii and velocities; a census of the levels gives the number of
//! due shells and the finest level without a pass, and the due shells are found 32 ranks at a
//! time by a mask, the scan stopping at the last one: a whole chunk with many due shells is
//! kicked by one branch-free pass, one with few shell by shell along its mask.
//!
//! Measured (issue 13, N = 10⁴, c = 10⁻⁴, CPU seconds on a 2-core AVX-512 EPYC, Zen 4): a
//! 10¹⁵ M_⊙/h peak (M_f = 10⁻⁵ M, Eisenstein–Hu spectrum) takes 11.1 s (1.9·10⁹ kicks in
//! 7.1·10⁶ events, 580 shells drifted per event, 3.1·10⁷ crossings), the central-ratio-3 run
//! from t₀ 1.7–2.4 s against 4.9 s with the global step. The kicks take half of the time
//! (90 % of them in whole-chunk passes, 31 of 32 shells due), the drift and descent scan 28 %,
//! the base-step set-up and event loop 10 %, the sort 5 %, the due masks 3 %. When the step
//! criteria's length was R₀ (before issue 22), the early start (a = 10⁻³) of the same run
//! took 7.6·10⁶ global steps (23× those from t₀, 105 s) with Σ τ_min/τ_i / N between 0.15
//! and 0.5 over its last 70 %: block steps there took 1.76·10³ kicks and 3.9·10³ drifts per
//! event in 1.7× as many events as global steps, 5–10 % more time than the global step (20 %
//! with one lazy tier), so [`BlockRun`] keeps the fused global step wherever
//! Σ τ_min/τ_i / N ≥ [`TO_BLOCK`] (also where nearly all shells need about the same step,
//! the expanding phase of an early start). With the length 𝔛_c an early start steps as the
//! run from t₀ once the core has formed, and block steps pay there as from t₀ (central
//! ratio 3, N = 10³, c = 10⁻³: 0.053 s against 0.10 s with the global step).

use crate::dynamics::Dynamics;
use crate::integrator::{EventCounts, StepRule, from_key, magnitude_key, max_abs};
use crate::order::{self, Descents};
use crate::system::{Outcome, ShellSystem, View, code_energies};

/// Ticks per base step: 2^TICK_BITS; the finest level is TICK_BITS.
const TICK_BITS: u32 = 40;
/// Number of levels 0..=TICK_BITS.
const LEVELS: usize = TICK_BITS as usize + 1;
/// Lazily drifted tiers above the eager ranks (see [`BlockSystem::choose_tiers`]).
const TIERS: usize = 2;
/// Ranks per chunk of the drift's order check (see [`Descents::scan`]).
const SORT_BLOCK: usize = 256;
/// A base step spans at least 2^MIN_DEPTH finest steps, so that its O(N) set-up (all own
/// steps, levels, opening kicks) is spread over many events even when all shells need
/// about the same step.
const MIN_DEPTH: u32 = 8;

/// Σ_i τ_min/τ_i / N for the shells of a global-step system: the kicks that block steps
/// would take per shell-step of the global step (1 when all shells need the same step).
#[inline(always)]
pub(crate) fn global_step_work(s: &ShellSystem) -> f64 {
    let (d, rule) = (&s.dynamics, &s.rule);
    let a = &s.arrays;
    let mut smallest = f64::INFINITY;
    let mut rate = 0.0f64;
    for (((&r, &v), &g), count) in a.radius.iter().zip(&a.velocity).zip(&a.accel).zip(1..) {
        let own = BlockSystem::own_step(d, rule, count, r, v, g);
        smallest = smallest.min(own);
        rate += 1.0 / own;
    }
    rate * smallest / a.len() as f64
}

/// A shell system advanced with block time steps.
#[derive(Debug, Clone)]
pub(crate) struct BlockSystem {
    /// r̃ by rank: the inner ranks drifted to the last event, the outer ones to the last
    /// event that drifted them.
    radius: Vec<f64>,
    /// u by rank: half-kicked for the shell's current step (synchronised between base steps).
    velocity: Vec<f64>,
    /// Initial index of the shell at each rank.
    id: Vec<u32>,
    /// Level of the shell at each rank.
    level: Vec<u8>,
    /// Number of shells on each level.
    census: [u32; LEVELS],
    /// Scratch: own steps of all shells at a base-step start.
    own: Vec<f64>,
    /// Scratch: their accelerations then.
    accel: Vec<f64>,
    /// Step of each level in the current base step, Δ·2^{−k} (exact).
    step: [f64; LEVELS],
    /// Scratch: where the drifts since the last re-sort broke the radius order (scanned per
    /// [`SORT_BLOCK`] ranks).
    descents: Descents,
    /// Scratch: the rank ranges the last re-sort changed (not needed here: every kick takes
    /// the rank of its shell at that event).
    reranked: Vec<(usize, usize)>,
    /// Levels between the finest and the coarsest level of each lazy tier; `None`: chosen
    /// at each base step (see [`BlockSystem::choose_tiers`]).
    tier_gaps: Option<[u8; TIERS]>,
    dynamics: Dynamics,
    rule: StepRule,
    time: f64,
    end_time: f64,
    events: u64,
    kicks: u64,
    counts: EventCounts,
    /// Σ_i τ_min/τ_i / N at the last base-step start: the kicks of block steps per shell-step
    /// of the global step (before the power-of-two rounding).
    work_fraction: f64,
}

/// What one kick pass found.
#[derive(Debug, Clone, Copy)]
struct KickPass {
    /// The finest occupied level after the pass (over all ranks).
    finest: u8,
    /// Shells kicked.
    kicked: u64,
}

/// The lazy tiers of one base step: tier t holds the ranks from split[t] up to the next
/// tier's split, all on levels ≤ coarse[t]; it is drifted only at events where one of its
/// shells may be due, or when the shells below it might reach it.
#[derive(Debug, Clone, Copy)]
struct Tiers {
    /// The coarsest level of each tier.
    coarse: [u8; TIERS],
    /// The rank where each tier starts.
    split: [usize; TIERS],
    /// The tick each tier was last drifted to.
    drifted_to: [u64; TIERS],
    /// max |u| over each tier's ranks and all above.
    speed: [f64; TIERS],
}

impl Tiers {
    /// One past the last rank of tier `t` of `n` shells.
    #[inline(always)]
    fn end(&self, t: usize, n: usize) -> usize {
        self.split.get(t + 1).copied().unwrap_or(n)
    }
}

/// The next event after tick `now`, the next end of a step of level `finest` (a level that
/// just emptied may leave `now` off the grid of the new finest level), and the coarsest
/// level due there: the shells with k ≥ 40 − trailing_zeros(tick).
#[inline(always)]
fn next_event(now: u64, finest: u8) -> (u64, u8) {
    let stride = 1u64 << (TICK_BITS - u32::from(finest));
    let next = (now / stride + 1) * stride;
    let due = (TICK_BITS - next.trailing_zeros().min(TICK_BITS)) as u8;
    (next, due)
}

impl BlockSystem {
    /// The same shells, clock and rules as a (not yet stepped) global-step system.
    pub(crate) fn from_system(s: ShellSystem) -> BlockSystem {
        let n = s.arrays.len();
        BlockSystem {
            radius: s.arrays.radius,
            velocity: s.arrays.velocity,
            id: s.arrays.id,
            level: vec![0; n],
            census: [0; LEVELS],
            own: vec![0.0; n],
            accel: vec![0.0; n],
            step: [0.0; LEVELS],
            descents: Descents::default(),
            reranked: Vec::new(),
            tier_gaps: None,
            dynamics: s.dynamics,
            rule: s.rule,
            time: s.time,
            end_time: s.end_time,
            events: 0,
            kicks: 0,
            counts: EventCounts::default(),
            work_fraction: 0.0,
        }
    }

    /// True once the clock sits exactly on the end time.
    /// A NaN clock (a step maximum that became NaN) also ends the run, which `simulate` then
    /// reports as [`crate::ShellError::NonFinite`], rather than a loop that never ends.
    pub(crate) fn finished(&self) -> bool {
        self.time >= self.end_time || self.time.is_nan()
    }

    /// Σ_i τ_min/τ_i / N of the last base step (see [`global_step_work`]).
    pub(crate) fn work_fraction(&self) -> f64 {
        self.work_fraction
    }

    /// The same shells as a global-step system (valid between base steps, when all shells
    /// are synchronised), and this system's counters.
    pub(crate) fn into_system(self) -> (ShellSystem, Outcome) {
        let mut system = ShellSystem::new(
            self.radius.clone(),
            self.velocity.clone(),
            self.dynamics,
            self.rule,
            self.time,
            self.end_time,
        );
        system.arrays.id.clone_from(&self.id);
        (system, self.outcome())
    }

    /// The step the shell with `count` = rank + 1 may take by its own criteria (App. C's
    /// three).
    #[inline(always)]
    fn own_step(d: &Dynamics, rule: &StepRule, count: i32, r: f64, v: f64, g: f64) -> f64 {
        let density = d.grav * f64::from(count) / (r * r * r);
        let dyn_step = rule.dyn_factor / density.sqrt();
        let v_step = rule.safety_v / (v.abs() + rule.epsilon);
        let a_step = rule.safety_a / (g.abs() + rule.epsilon).sqrt();
        dyn_step.min(v_step).min(a_step)
    }

    /// The smallest level k ≤ [`TICK_BITS`] whose step `base`·2^{−k} is ≤ `want` (> 0), read
    /// off the bits: with base = (1 + f_b)·2^{e_b} and want = (1 + f_w)·2^{e_w}, that is
    /// k = e_b − e_w, plus one where f_b > f_w. Branch-free, so that the pass vectorises.
    #[inline(always)]
    fn level_for(base: f64, want: f64) -> i64 {
        let (b, w) = (base.to_bits() as i64, want.to_bits() as i64);
        let mantissa = MANTISSA as i64;
        let k = (b >> 52) - (w >> 52) + i64::from((b & mantissa) > (w & mantissa));
        k.clamp(0, i64::from(TICK_BITS))
    }

    /// Every shell's acceleration and own step; the smallest and largest own step.
    #[inline(always)]
    fn own_steps(&mut self) -> (f64, f64) {
        let d = self.dynamics;
        let rule = self.rule;
        // Extremes of the (positive) own steps as magnitude keys: float minima and maxima
        // would keep the pass from vectorising.
        let (mut smallest, mut largest) = (i64::MAX, 0i64);
        let shells = self.radius.iter().zip(&self.velocity);
        let scratch = self.own.iter_mut().zip(self.accel.iter_mut());
        for (((&r, &v), (own, accel)), count) in shells.zip(scratch).zip(1..) {
            let (gg, _) = d.gravity(f64::from(count), r);
            let g = d.lambda * r - gg;
            *accel = g;
            *own = Self::own_step(&d, &rule, count, r, v, g);
            smallest = smallest.min(magnitude_key(*own));
            largest = largest.max(magnitude_key(*own));
        }
        (from_key(smallest), from_key(largest))
    }

    /// Σ_i τ_min/τ_i / N of the own steps, `smallest` = τ_min (only the choice of scheme
    /// reads it): Σ 1/τ_i in four partial sums, a vectorised pass.
    #[inline(always)]
    fn set_work_fraction(&mut self, smallest: f64) {
        let (chunks, tail) = self.own.as_chunks::<4>();
        let mut rates = [0.0f64; 4];
        for chunk in chunks {
            for (rate, &own) in rates.iter_mut().zip(chunk) {
                *rate += 1.0 / own;
            }
        }
        let rate = tail
            .iter()
            .fold((rates[0] + rates[1]) + (rates[2] + rates[3]), |s, &o| {
                s + 1.0 / o
            });
        self.work_fraction = rate * smallest / self.radius.len() as f64;
    }

    /// The base step Δ, and whether it ends the run: the finest level steps exactly by the
    /// global step `smallest`; the base spans the largest own step, at least 2^MIN_DEPTH and
    /// at most 2^40 finest steps, and never passes the end. Sets each level's step.
    #[inline(always)]
    fn base_step(&mut self, smallest: f64, largest: f64) -> (f64, bool) {
        let remaining = self.end_time - self.time;
        let mut span = smallest;
        let mut levels = 0u32;
        while levels < TICK_BITS && (span * 2.0 <= largest || levels < MIN_DEPTH) {
            span *= 2.0;
            levels += 1;
        }
        let (base, last) = if span >= remaining {
            (remaining, true)
        } else {
            (span, false)
        };
        let mut s = base;
        for step in &mut self.step {
            *step = s;
            s *= 0.5;
        }
        (base, last)
    }

    /// Every shell's level for the base step `base` and its opening half kick,
    /// g·Δ·2^{−k}/2 with the bits of Δ/2 as in [`Kick::half`].
    #[inline(always)]
    fn open_kicks(&mut self, base: f64) {
        let half_base = (0.5 * base).to_bits();
        let shells = self.velocity.iter_mut().zip(self.level.iter_mut());
        for ((v, lv), (&own, &g)) in shells.zip(self.own.iter().zip(&self.accel)) {
            let k = Self::level_for(base, own);
            *lv = k as u8;
            *v += g * f64::from_bits(half_base - ((k as u64) << 52));
        }
    }

    /// The census of the levels, and one past the highest rank on each level.
    #[inline(always)]
    fn census(&mut self) -> [usize; LEVELS] {
        self.census = [0; LEVELS];
        let mut top_of = [0usize; LEVELS];
        for (&l, top) in self.level.iter().zip(1..) {
            self.census[l as usize] += 1;
            top_of[l as usize] = top;
        }
        top_of
    }

    /// One base step: from a synchronised state to the next synchronised state. Its
    /// set-up passes (own steps, the base step, opening kicks, the census, the lazy tiers),
    /// then one event per finest step: drift to it, kick the due shells, move the tiers'
    /// splits.
    #[inline(always)]
    pub(crate) fn block_step(&mut self) {
        let (smallest, largest) = self.own_steps();
        self.set_work_fraction(smallest);
        let (base, last) = self.base_step(smallest, largest);
        self.open_kicks(base);
        let tick = base / (1u64 << TICK_BITS) as f64;
        let full: u64 = 1 << TICK_BITS;
        let top_of = self.census();
        let mut finest = self.census.iter().rposition(|&c| c > 0).unwrap_or(0) as u8;
        let mut tiers = self.tiers(finest, &top_of);
        let mut now: u64 = 0;
        while now < full {
            let (next, due) = next_event(now, finest);
            let (top, drifted) = self.drift_to_event(&mut tiers, now, next, due, tick);
            now = next;
            self.events += 1;
            let pass = self.kick_pass(top, due, now == full);
            self.kicks += pass.kicked;
            finest = pass.finest;
            self.raise_splits(&mut tiers, top, drifted);
        }
        self.time = if last {
            self.end_time
        } else {
            self.time + base
        };
    }

    /// The lazy tiers of a base step whose finest level is `finest`
    /// ([`BlockSystem::choose_tiers`]), all drifted to its start.
    #[inline(always)]
    fn tiers(&self, finest: u8, top_of: &[usize; LEVELS]) -> Tiers {
        let (coarse, split) = self.choose_tiers(finest, top_of);
        let mut tiers = Tiers {
            coarse,
            split,
            drifted_to: [0; TIERS],
            speed: [0.0; TIERS],
        };
        self.tier_speeds(&tiers.split, TIERS, &mut tiers.speed);
        tiers
    }

    /// Drift to the event at tick `next` (the last one was at `now`): the eager ranks below
    /// split[0] always; then tier by tier, those where one of its levels is `due`, or where
    /// the shells below could have reached it (the largest speed at and above the tier times
    /// the time since it was drifted), so that every rank stays exact; the radius order is
    /// restored over the drifted ranks. Returns the ranks drifted (all below the first) and
    /// the number of tiers drifted.
    #[inline(always)]
    fn drift_to_event(
        &mut self,
        tiers: &mut Tiers,
        now: u64,
        next: u64,
        due: u8,
        tick: f64,
    ) -> (usize, usize) {
        let n = self.radius.len();
        self.descents.clear();
        self.drift(0, tiers.split[0], (next - now) as f64 * tick);
        // Ranks below `top` are drifted to `next`, those below `sorted` in radius order.
        let (mut top, mut sorted, mut t) = (tiers.split[0], 0, 0);
        while t < TIERS {
            let end = tiers.end(t, n);
            if end > top && due > tiers.coarse[t] {
                self.restore_order(sorted, top);
                sorted = top;
                let reach = tiers.speed[t] * (next - tiers.drifted_to[t]) as f64 * tick;
                if self.radius[top - 1] < self.radius[top] - reach {
                    break;
                }
            }
            self.drift(top, end, (next - tiers.drifted_to[t]) as f64 * tick);
            tiers.drifted_to[t] = next;
            top = end;
            t += 1;
        }
        self.restore_order(sorted, top);
        (top, t)
    }

    /// After the kicks of an event that drifted the ranks below `top` and `drifted` tiers:
    /// shells the kicks refined or the sort moved raise those tiers' splits (the tiers above
    /// were not touched), and their speeds are taken again.
    #[inline(always)]
    fn raise_splits(&self, tiers: &mut Tiers, top: usize, drifted: usize) {
        if drifted == 0 {
            return;
        }
        let n = self.radius.len();
        for (tier, s) in tiers.split.iter_mut().enumerate().take(drifted) {
            *s = (*s)
                .max(last_above(&self.level[..top], tiers.coarse[tier]) + 1)
                .min(n);
        }
        self.tier_speeds(&tiers.split, drifted, &mut tiers.speed);
    }

    /// The coarsest level of each lazy tier and the rank where it starts: every shell at or
    /// above split[t] is on level coarse[t] or coarser.
    ///
    /// The shells below split[0] are drifted at every event, those of tier t at the events
    /// where one of its levels is due, every 2^{finest − coarse[t]} events (or when the ones
    /// below might reach them); the levels are chosen to minimise
    /// split[0] + Σ_t split[t + 1]/2^{finest − coarse[t]} (split[TIERS] = N), the shells
    /// drifted and scanned per event. Equal levels leave a tier empty.
    #[inline(always)]
    fn choose_tiers(&self, finest: u8, top_of: &[usize; LEVELS]) -> ([u8; TIERS], [usize; TIERS]) {
        let n = self.radius.len();
        let split_for = |coarse: u8| {
            let top = top_of[coarse as usize + 1..=finest as usize].iter().max();
            top.copied().unwrap_or(0).clamp(1, n)
        };
        let tiers = |gaps: [u8; TIERS]| {
            let coarse = gaps.map(|g| finest.saturating_sub(g));
            (coarse, coarse.map(split_for))
        };
        if let Some(gaps) = self.tier_gaps {
            return tiers(gaps);
        }
        let cost = |(coarse, split): &([u8; TIERS], [usize; TIERS])| {
            let above = split.iter().skip(1).chain([&n]);
            let lazy: usize = above.zip(coarse).map(|(&s, &c)| s >> (finest - c)).sum();
            split[0] + lazy
        };
        (1..=finest.max(1))
            .flat_map(|inner| (inner..=finest.max(1)).map(move |outer| [inner, outer]))
            .map(tiers)
            .min_by_key(cost)
            .expect("at least one choice")
    }

    /// speed[t] = max |u| over the ranks at and above split[t], for the tiers below `upto`
    /// (those above keep theirs).
    #[inline(always)]
    fn tier_speeds(&self, split: &[usize; TIERS], upto: usize, speed: &mut [f64; TIERS]) {
        let n = self.radius.len();
        let mut above = speed.get(upto).copied().unwrap_or(0.0);
        for t in (0..upto).rev() {
            let end = split.get(t + 1).copied().unwrap_or(n);
            above = above.max(max_abs(self.velocity[split[t]..end].iter().copied()));
            speed[t] = above;
        }
    }

    /// Drift of the shells of rank lo..hi by `delta`, with the inner sphere
    /// ([`Dynamics::reflect`]), [`SORT_BLOCK`] ranks at a time: one branch-free, vectorised
    /// loop, then the scan of those ranks for descents of the radius order (appended to
    /// `descents`) while they are still in L1.
    #[inline(always)]
    fn drift(&mut self, lo: usize, hi: usize, delta: f64) {
        let d = self.dynamics;
        let mut hits = 0u64;
        let mut prev = if lo > 0 {
            self.radius[lo - 1]
        } else {
            f64::NEG_INFINITY
        };
        for start in (lo..hi).step_by(SORT_BLOCK) {
            let end = (start + SORT_BLOCK).min(hi);
            let (radius, velocity) = (&mut self.radius[start..end], &mut self.velocity[start..end]);
            for (r, v) in radius.iter_mut().zip(velocity.iter_mut()) {
                let (x, u, hit) = d.reflect(*r, *r + *v * delta, *v);
                *r = x;
                *v = u;
                hits += u64::from(hit);
            }
            self.descents.scan(radius, start, prev);
            prev = radius[radius.len() - 1];
        }
        self.counts.reflections += hits;
    }

    /// Restores the radius order of the ranks below `hi` from the descents recorded since
    /// the last restore, the ranks below `start` being in order already; each adjacent
    /// exchange is a crossing.
    #[inline(always)]
    fn restore_order(&mut self, start: usize, hi: usize) {
        if self.descents.is_empty() {
            return;
        }
        let mut payload = (
            &mut self.velocity[..],
            &mut self.id[..],
            &mut self.level[..],
        );
        self.reranked.clear();
        self.counts.crossings += order::restore(
            &mut self.radius[..hi],
            start,
            &self.descents,
            &mut payload,
            &mut self.reranked,
        );
        self.descents.clear();
    }

    /// The closing half kick and, unless `closing`, the new level and opening half kick of
    /// every shell below rank `below` whose level is at least `due` (those whose step ends
    /// at this event), each with its rank now.
    ///
    /// The new level comes from the ratio
    /// q = max{τ²(Km̃/r̃³)/(c_dyn π/2)², τ²(|du/dt̃|+ε)/c_a², (τ(|u|+ε)/c_v)²} at the shell's
    /// step τ: refine by the m ≥ 0 levels with q ≤ 4^m (read off the exponent of q), or
    /// coarsen by one where q ≤ 1/4 and the coarser step starts at this event.
    ///
    /// The census gives the number of due shells, so the scan of the levels stops at the
    /// last one. The levels are scanned [`LEVEL_CHUNK`] at a time for a mask of the due ones
    /// ([`due_mask`]); a whole chunk with at least [`DENSE_CHUNK`] due shells is kicked by one
    /// branch-free pass over it, one with fewer shell by shell along its mask, with the same
    /// arithmetic. The census follows the levels that changed.
    #[inline(always)]
    fn kick_pass(&mut self, below: usize, due: u8, closing: bool) -> KickPass {
        let kick = Kick::new(&self.dynamics, &self.rule, self.step[0], due);
        let count: u32 = self.census[due as usize..].iter().sum();
        let census = &mut self.census;
        let levels = &mut self.level[..below];
        let (radius, velocity) = (&self.radius[..below], &mut self.velocity[..below]);
        if closing {
            // Every shell is due (due = 0) and keeps its level.
            for (((&r, v), &l), count) in radius.iter().zip(velocity).zip(levels.iter()).zip(1..) {
                *v = kick.close(count, r, *v, l);
            }
        } else {
            let mut left = count;
            for (c, chunk) in levels.chunks_mut(LEVEL_CHUNK).enumerate() {
                if left == 0 {
                    break;
                }
                let mut mask = due_mask(chunk, due);
                if mask == 0 {
                    continue;
                }
                let lo = c * LEVEL_CHUNK;
                let hi = lo + chunk.len();
                let (r, v) = (&radius[lo..hi], &mut velocity[lo..hi]);
                let first = lo as i32 + 1;
                left -= mask.count_ones();
                // Only whole chunks take the dense pass: its copies and comparisons are then
                // of a known length, inlined rather than calls to memcpy and memcmp.
                if chunk.len() == LEVEL_CHUNK && mask.count_ones() >= DENSE_CHUNK {
                    let chunk = <&mut [u8; LEVEL_CHUNK]>::try_from(chunk).expect("whole");
                    let old = *chunk;
                    // Selected into a scratch copy and copied back: a select stored to where
                    // it was loaded from becomes a masked store, slow on some CPUs.
                    let mut kicked = [0.0f64; LEVEL_CHUNK];
                    let shells = r.iter().zip(v.iter()).zip(chunk.iter_mut());
                    for ((((&r, &v), lv), out), count) in shells.zip(&mut kicked).zip(first..) {
                        let (v_new, new) = kick.shell(count, r, v, *lv);
                        let is_due = *lv >= due;
                        *out = if is_due { v_new } else { v };
                        *lv = if is_due { new } else { *lv };
                    }
                    <&mut [f64; LEVEL_CHUNK]>::try_from(v)
                        .expect("whole")
                        .copy_from_slice(&kicked);
                    let mut changed =
                        (0..LEVEL_CHUNK).fold(0u32, |m, i| m | u32::from(chunk[i] != old[i]) << i);
                    while changed != 0 {
                        let i = changed.trailing_zeros() as usize;
                        changed &= changed - 1;
                        census[old[i] as usize] -= 1;
                        census[chunk[i] as usize] += 1;
                    }
                } else {
                    while mask != 0 {
                        let i = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        let old = chunk[i];
                        (v[i], chunk[i]) = kick.shell(first + i as i32, r[i], v[i], old);
                        // Most kicks keep their level: skipping the census there keeps
                        // successive kicks from waiting on each other's stores to it.
                        if chunk[i] != old {
                            census[old as usize] -= 1;
                            census[chunk[i] as usize] += 1;
                        }
                    }
                }
            }
        }
        let finest = census.iter().rposition(|&c| c > 0).unwrap_or(0) as u8;
        KickPass {
            finest,
            kicked: u64::from(count),
        }
    }

    /// A synchronised snapshot (valid between base steps).
    pub(crate) fn view(&self) -> View<'_> {
        View {
            time: self.time,
            steps: self.events,
            radius: &self.radius,
            velocity: &self.velocity,
            id: &self.id,
            energies: code_energies(&self.radius, &self.velocity, &self.dynamics),
        }
    }

    /// Hands back the final state and counters.
    pub(crate) fn outcome(self) -> Outcome {
        Outcome {
            steps: self.events,
            shell_steps: self.kicks,
            crossings: self.counts.crossings,
            reflections: self.counts.reflections,
            radius: self.radius,
            velocity: self.velocity,
            id: self.id,
        }
    }
}

/// Global steps taken between checks of whether block steps would pay.
const CHECK_INTERVAL: u64 = 256;
/// Switch to block steps below this Σ τ_min/τ_i / N: a block kick (with its share of the
/// per-event passes and the power-of-two rounding, 1.5–1.7× more events than global steps)
/// costs a few fused global shell-steps, so block steps pay only where they skip most
/// kicks. Measured (issue 13, N = 10⁴, c = 10⁻⁴, central ratio 3): from t₀, where the
/// fraction is ~0.1, block steps take 2.6× less CPU time than global ones; from a = 10⁻³
/// with the step criteria's old length R₀, where it stayed between 0.15 and 0.5 over the
/// last 70 % of the run, they took 5–10 % more (1.76·10³ kicks and 3.9·10³ drifts per
/// event, 1.7× as many events as global steps). The no-crossing run keeps the global step
/// throughout.
const TO_BLOCK: f64 = 0.15;
/// Switch back to global steps above this fraction (twice [`TO_BLOCK`], so that a fraction
/// near the threshold does not flip the scheme at every check).
const TO_GLOBAL: f64 = 0.3;

/// The integrator of [`crate::StepScheme::Block`]: block steps while they skip most kicks,
/// the fused global step while nearly all shells need about the same step (an early start
/// before any crossing). Both are KDK leapfrogs that end every step (global) or base step
/// (block) with all shells synchronised, so switching there keeps the scheme second order.
#[derive(Debug, Clone)]
pub(crate) struct BlockRun {
    mode: Mode,
    /// Counters of the systems already handed over.
    done: Totals,
    /// Global steps plus base steps: the unit of the energy-sampling interval.
    units: u64,
}

#[derive(Debug, Clone)]
enum Mode {
    Global(Box<ShellSystem>),
    Block(Box<BlockSystem>),
}

#[derive(Debug, Clone, Copy, Default)]
struct Totals {
    steps: u64,
    shell_steps: u64,
    crossings: u64,
    reflections: u64,
}

impl Totals {
    /// The counters of a global-step system (N shell-steps per step).
    fn add_global(&mut self, s: &ShellSystem) {
        self.steps += s.steps;
        self.shell_steps += s.steps * s.arrays.len() as u64;
        self.crossings += s.events.crossings;
        self.reflections += s.events.reflections;
    }

    fn add(&mut self, o: &Outcome) {
        self.steps += o.steps;
        self.shell_steps += o.shell_steps;
        self.crossings += o.crossings;
        self.reflections += o.reflections;
    }
}

impl BlockRun {
    /// Starts from a (not yet stepped) global-step system.
    pub(crate) fn new(system: ShellSystem) -> BlockRun {
        BlockRun {
            mode: Mode::Global(Box::new(system)),
            done: Totals::default(),
            units: 0,
        }
        .choose()
    }

    /// True once the clock sits exactly on the end time.
    pub(crate) fn finished(&self) -> bool {
        match &self.mode {
            Mode::Global(s) => s.finished(),
            Mode::Block(b) => b.finished(),
        }
    }

    /// Global steps plus base steps taken.
    pub(crate) fn units(&self) -> u64 {
        self.units
    }

    /// One global step or one base step, then the scheme for the next one.
    #[inline(always)]
    pub(crate) fn advance(mut self) -> BlockRun {
        self.units += 1;
        let check = match &mut self.mode {
            Mode::Global(s) => {
                s.step();
                s.steps.is_multiple_of(CHECK_INTERVAL)
            }
            Mode::Block(b) => {
                b.block_step();
                true
            }
        };
        if check && !self.finished() {
            self.choose()
        } else {
            self
        }
    }

    /// Switches to block steps where they would skip most kicks, and back where not.
    #[inline(always)]
    fn choose(self) -> BlockRun {
        let BlockRun {
            mode,
            mut done,
            units,
        } = self;
        let mode = match mode {
            Mode::Global(s) if global_step_work(&s) < TO_BLOCK => {
                done.add_global(&s);
                Mode::Block(Box::new(BlockSystem::from_system(*s)))
            }
            Mode::Block(b) if b.work_fraction() > TO_GLOBAL => {
                let (system, outcome) = b.into_system();
                done.add(&outcome);
                Mode::Global(Box::new(system))
            }
            mode => mode,
        };
        BlockRun { mode, done, units }
    }

    /// A synchronised snapshot, steps counted over the whole run.
    pub(crate) fn view(&self) -> View<'_> {
        let mut view = match &self.mode {
            Mode::Global(s) => s.view(),
            Mode::Block(b) => b.view(),
        };
        view.steps += self.done.steps;
        view
    }

    /// The final state and the counters of the whole run.
    pub(crate) fn outcome(self) -> Outcome {
        let mut o = match self.mode {
            Mode::Global(s) => s.outcome(),
            Mode::Block(b) => b.outcome(),
        };
        o.steps += self.done.steps;
        o.shell_steps += self.done.shell_steps;
        o.crossings += self.done.crossings;
        o.reflections += self.done.reflections;
        o
    }
}

/// Levels per chunk of the scans of the level array.
const LEVEL_CHUNK: usize = 32;
/// Due shells from which a chunk is kicked by one branch-free pass over all its shells
/// rather than shell by shell.
const DENSE_CHUNK: u32 = 8;

/// Bit i set where `levels[i] ≥ due` (at most 32 levels, all ≤ [`TICK_BITS`]): eight levels
/// per word, each byte compared without a borrow into the next one (l + 128 − due ≥ 128
/// exactly when l ≥ due, as levels are below 128), the eight flags gathered by a multiply.
#[inline(always)]
fn due_mask(levels: &[u8], due: u8) -> u32 {
    const HIGH: u64 = 0x8080_8080_8080_8080;
    const ONES: u64 = 0x0101_0101_0101_0101;
    // Bit 8i times 2^{7(k+1)} lands on bit 56 + i exactly for k = 7 − i; no two products
    // share a bit, so nothing carries.
    const GATHER: u64 = 0x0102_0408_1020_4080;
    let flags_of = |x: u64| {
        let flags = ((x | HIGH) - u64::from(due) * ONES) & HIGH;
        ((flags >> 7).wrapping_mul(GATHER) >> 56) as u32
    };
    // Whole words are loaded as they are (a copy of a slice of unknown length would be a
    // call to memcpy); only a short last word goes through a padded copy.
    let (words, tail) = levels.as_chunks::<8>();
    let mut mask = 0u32;
    for (w, word) in words.iter().enumerate() {
        mask |= flags_of(u64::from_le_bytes(*word)) << (8 * w);
    }
    if !tail.is_empty() {
        let mut bytes = [0u8; 8];
        bytes[..tail.len()].copy_from_slice(tail);
        let low = (1u32 << tail.len()) - 1;
        mask |= (flags_of(u64::from_le_bytes(bytes)) & low) << (8 * words.len());
    }
    mask
}

/// The highest rank whose level is above `threshold` (0 if none), scanning [`TOP_CHUNK`]
/// levels at a time from the top by their maximum (a vectorised reduction) first.
#[inline(always)]
fn last_above(levels: &[u8], threshold: u8) -> usize {
    let mut hi = levels.len();
    for chunk in levels.rchunks(TOP_CHUNK) {
        let lo = hi - chunk.len();
        if chunk.iter().fold(0u8, |m, &l| m.max(l)) > threshold {
            return lo + chunk.iter().rposition(|&l| l > threshold).unwrap_or(0);
        }
        hi = lo;
    }
    0
}

/// Levels per chunk of [`last_above`].
const TOP_CHUNK: usize = 256;

/// The kick of one due shell at one event: its closing half kick and, unless closing, its
/// new level and opening half kick (see [`BlockSystem::kick_pass`]).
struct Kick {
    dynamics: Dynamics,
    /// 1/(c_dyn π/2)², 1/c_a², 1/c_v and ε of the own criteria.
    inv_dyn: f64,
    inv_a: f64,
    inv_v: f64,
    epsilon: f64,
    /// Bits of half the base step: half the step of level l is 2^{−l} times it, exactly.
    half_base: u64,
    due: i64,
}

/// The mantissa bits of an f64.
const MANTISSA: u64 = (1 << 52) - 1;

impl Kick {
    #[inline(always)]
    fn new(d: &Dynamics, rule: &StepRule, base: f64, due: u8) -> Kick {
        Kick {
            dynamics: *d,
            inv_dyn: 1.0 / (rule.dyn_factor * rule.dyn_factor),
            inv_a: 1.0 / (rule.safety_a * rule.safety_a),
            inv_v: 1.0 / rule.safety_v,
            epsilon: rule.epsilon,
            half_base: (0.5 * base).to_bits(),
            due: i64::from(due),
        }
    }

    /// Half the step of level `l`.
    #[inline(always)]
    fn half(&self, l: i64) -> f64 {
        f64::from_bits(self.half_base - ((l as u64) << 52))
    }

    /// The acceleration du/dt̃ and the inward gravity K m̃/r̃² and 1/r̃ of the shell with
    /// `count` = rank + 1 at `r`.
    #[inline(always)]
    fn forces(&self, count: i32, r: f64) -> (f64, f64, f64) {
        let (gg, inv) = self.dynamics.gravity(f64::from(count), r);
        (self.dynamics.lambda * r - gg, gg, inv)
    }

    /// The closing half kick of a shell on level `l` (the end of a base step).
    #[inline(always)]
    fn close(&self, count: i32, r: f64, v: f64, l: u8) -> f64 {
        v + self.forces(count, r).0 * self.half(i64::from(l))
    }

    /// The new velocity and level of the shell with `count` = rank + 1 at `r` with velocity
    /// `v` on level `l` (meaningful when l ≥ due). Integer work in 64-bit lanes, beside the
    /// floats, so that a vectorised pass needs no conversions between lane widths.
    #[inline(always)]
    fn shell(&self, count: i32, r: f64, v: f64, l: u8) -> (f64, u8) {
        let (g, gg, inv) = self.forces(count, r);
        let l = i64::from(l);
        let h = self.half(l);
        let v_sync = v + g * h;
        let tau = 2.0 * h;
        let t2 = tau * tau;
        let sv = tau * (v_sync.abs() + self.epsilon) * self.inv_v;
        // The largest of three non-negative ratios, as the largest magnitude key (as in the
        // fused global pass; a NaN ends on the finest level).
        let key = magnitude_key(t2 * gg * inv * self.inv_dyn)
            .max(magnitude_key(t2 * (g.abs() + self.epsilon) * self.inv_a))
            .max(magnitude_key(sv * sv));
        let q = from_key(key);
        let m = levels_finer(key);
        let refined = (l + m).min(i64::from(TICK_BITS));
        let new = if m == 0 && l > self.due && q <= 0.25 {
            l - 1
        } else {
            refined
        };
        (v_sync + g * self.half(new), new as u8)
    }
}

/// The least m ≥ 0 with q ≤ 4^m, for the ratio q ≥ 0 whose [`magnitude_key`] is `key`:
/// m = ⌈½ ⌈log₂ q⌉⌉ where q > 1, with ⌈log₂ q⌉ the exponent of q once a non-zero mantissa
/// has carried into it (a NaN or +∞ gives m > [`TICK_BITS`]).
#[inline(always)]
fn levels_finer(key: i64) -> i64 {
    let ceil_log2 = (((key as u64) + MANTISSA) >> 52) as i64 - 1023;
    ((ceil_log2.max(0) + 1) as u64 >> 1) as i64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ShellConfig, ShellIntegrator, StartRule};
    use cosmo::Cosmology;
    use profiles::PowerLaw;

    /// The crossing case (β = 1, central ratio 3, ΛCDM 0.27/0.73, z_c = 0) at the paper's
    /// t₀ with `n` shells and safety `c`, before its first step.
    fn crossing_system(n: usize, c: f64) -> ShellSystem {
        let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM");
        let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed");
        let profile = PowerLaw::new(1.0, 3.0).expect("profile");
        let config = ShellConfig {
            start: StartRule::Paper,
            ..ShellConfig::with_resolution(n, c)
        };
        ShellIntegrator::new(&cosmo, &profile, seed, &config)
            .expect("start")
            .into_system()
    }

    /// |ΔE/E| of block steps only, central ratio 3 from t₀ (N = 10³, c = 10⁻³), with the lazy
    /// tiers `tier_gaps` levels under the finest (`None`: the chosen gaps).
    fn crossing_energy_error(tier_gaps: Option<[u8; TIERS]>) -> f64 {
        let mut system = BlockSystem::from_system(crossing_system(1000, 1e-3));
        system.tier_gaps = tier_gaps;
        let start = system.view().energies.total();
        while !system.finished() {
            system.block_step();
        }
        (system.view().energies.total() - start).abs() / start.abs()
    }

    /// A clock that became NaN ends both schemes' loops (`time >= end_time` alone never
    /// would); `simulate` then reports the non-finite energies.
    #[test]
    fn a_nan_clock_ends_the_run() {
        let mut global = crossing_system(100, 1e-2);
        assert!(!global.finished());
        global.time = f64::NAN;
        assert!(global.finished());
        assert!(BlockSystem::from_system(global).finished());
    }

    proptest::proptest! {
        /// The due mask against the comparison it packs.
        #[test]
        fn due_mask_flags_the_due_levels(
            levels in proptest::collection::vec(0u8..=TICK_BITS as u8, 1..=LEVEL_CHUNK),
            due in 0u8..=TICK_BITS as u8,
        ) {
            let mask = due_mask(&levels, due);
            for (i, &l) in levels.iter().enumerate() {
                proptest::prop_assert_eq!(mask >> i & 1 == 1, l >= due, "rank {}", i);
            }
            proptest::prop_assert_eq!(u64::from(mask) >> levels.len(), 0);
        }

        /// The level read off the exponents against the definition: the first k of the
        /// halving steps Δ, Δ/2, … that is ≤ the own step (at most [`TICK_BITS`]).
        #[test]
        fn level_from_the_bits_is_the_first_short_enough_step(
            base_exp in -30.0f64..5.0,
            ratio_exp in -3.0f64..45.0,
        ) {
            let base = 10f64.powf(base_exp);
            let want = base / 2f64.powf(ratio_exp);
            let mut step = base;
            let mut k = 0;
            while k < TICK_BITS && step > want {
                step *= 0.5;
                k += 1;
            }
            proptest::prop_assert_eq!(BlockSystem::level_for(base, want), i64::from(k));
            // Exactly on a power of two the step itself is allowed.
            let exact = base / 2f64.powi(k as i32);
            proptest::prop_assert_eq!(BlockSystem::level_for(base, exact), i64::from(k));
        }

        /// The refinement against the definition: the least m ≥ 0 with q ≤ 4^m.
        #[test]
        fn refinement_is_the_least_power_of_four_above_the_ratio(q_exp in -20.0f64..80.0) {
            let q = 2f64.powf(q_exp);
            let least = (0..).find(|&m| q <= 4f64.powi(m)).expect("a power of four");
            proptest::prop_assert_eq!(levels_finer(magnitude_key(q)), i64::from(least));
            // On a power of four itself, and just above it.
            let p = 4f64.powi(least);
            proptest::prop_assert_eq!(levels_finer(magnitude_key(p)), i64::from(least));
            let above = f64::from_bits(p.to_bits() + 1);
            proptest::prop_assert_eq!(levels_finer(magnitude_key(above)), i64::from(least + 1));
        }
    }

    #[test]
    fn lazy_drifts_keep_the_energy_of_eager_ones() {
        // The global step conserves energy to 4.3e-5 on this run (c² law, issue 5 note); block
        // steps gave 4.0e-5 with the chosen tiers, 4.9e-5 with one lazy tier 3 or 7 levels
        // under the finest (at 7 nearly all shells are on the finer levels and drifted
        // eagerly) and 5.7e-6 with tiers 2 and 5 levels under it. A sort skipped when no
        // shell was lazy (fixed) gave 5e-2 there, so 3e-4 (7× the global run) separates them.
        const BOUND: f64 = 3e-4;
        for gap in [None, Some([3, 3]), Some([7, 7]), Some([2, 5])] {
            let error = crossing_energy_error(gap);
            assert!(error < BOUND, "gap {gap:?}: |dE/E| = {error:e}");
        }
    }
}
