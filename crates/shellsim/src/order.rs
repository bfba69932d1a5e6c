//! The radius order after a drift: an insertion sort that visits only the descents.
//!
//! The enclosed mass of a shell is its rank, so after every drift the shells are put back in
//! radius order. Between two steps few shells pass each other, so the order is restored by
//! insertion, and only where the drift left a descent r̃_i < r̃_{i−1}: between descents the
//! radii are pairwise ordered, and once one shell there is in place above the sorted prefix,
//! all the shells up to the next descent are too. Each adjacent exchange is one crossing.

/// Scratch ranges of descents, filled by [`Descents::scan`] and consumed by [`restore`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Descents {
    /// [first, last] rank ranges holding every descent, ascending.
    ranges: Vec<(usize, usize)>,
}

impl Descents {
    /// Forgets the ranges of the last drift.
    pub(crate) fn clear(&mut self) {
        self.ranges.clear();
    }

    /// True if no descent was found since the last [`Descents::clear`].
    pub(crate) fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// Records the descents of `radius` (at most [`MAX_SCAN`] ranks), the ranks from `lo` on,
    /// where the shell below `lo` is at `prev` (−∞ for none). Chunks must be scanned in
    /// ascending order of rank.
    ///
    /// One pass packs the comparisons of neighbours into bit masks (64 pairs a word, a
    /// vectorised compare); a chunk with a few descents records each of them, one with many
    /// the range from the first to the last.
    #[inline(always)]
    pub(crate) fn scan(&mut self, radius: &[f64], lo: usize, prev: f64) {
        assert!(radius.len() <= MAX_SCAN, "a scan of {} ranks", radius.len());
        let Some((&first, rest)) = radius.split_first() else {
            return;
        };
        // Bit j of word w: a descent at rank 64w + j + 1 of the chunk.
        let mut words = [0u64; SCAN_WORDS];
        let pairs = |below: &[f64], above: &[f64]| {
            below
                .iter()
                .zip(above)
                .enumerate()
                .fold(0u64, |m, (j, (b, a))| m | u64::from(a < b) << j)
        };
        let (below, above) = (&radius[..rest.len()], rest);
        let (bc, bt) = below.as_chunks::<64>();
        let (ac, at) = above.as_chunks::<64>();
        for ((word, b), a) in words.iter_mut().zip(bc).zip(ac) {
            *word = pairs(b, a);
        }
        if !bt.is_empty() {
            // The last pairs as a whole word too where there are 64: the 64 pairs ending at
            // the top, shifted down past the ones the words below hold.
            words[bc.len()] = match rest.len().checked_sub(64) {
                Some(off) => {
                    let b = <&[f64; 64]>::try_from(&below[off..]).expect("64 pairs");
                    let a = <&[f64; 64]>::try_from(&above[off..]).expect("64 pairs");
                    pairs(b, a) >> (64 - bt.len())
                }
                None => pairs(bt, at),
            };
        }
        let edge = first < prev;
        let count = words.iter().map(|w| w.count_ones()).sum::<u32>() + u32::from(edge);
        if count == 0 {
            return;
        }
        let ranks = words.iter().enumerate().flat_map(|(w, &word)| {
            let mut bits = word;
            std::iter::from_fn(move || {
                (bits != 0).then(|| {
                    let j = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    64 * w + j + 1
                })
            })
        });
        let edge_rank = edge.then_some(0);
        if 4 * count as usize <= radius.len() {
            // Few descents: each is a range of its own.
            for i in edge_rank.into_iter().chain(ranks) {
                self.ranges.push((lo + i, lo + i));
            }
            return;
        }
        let top = words.iter().enumerate().rev().find(|(_, w)| **w != 0);
        let last = top.map_or(0, |(w, &word)| 64 * w + 64 - word.leading_zeros() as usize);
        let first = edge_rank.or_else(|| ranks.clone().next()).unwrap_or(0);
        self.ranges.push((lo + first, lo + last));
    }

    /// Forgets the last drift's descents and scans all of `radius` in chunks of `chunk` ranks.
    #[inline(always)]
    pub(crate) fn scan_all(&mut self, radius: &[f64], chunk: usize) {
        self.clear();
        let mut prev = f64::NEG_INFINITY;
        for (c, part) in radius.chunks(chunk).enumerate() {
            self.scan(part, c * chunk, prev);
            prev = part[part.len() - 1];
        }
    }
}

/// Words of descent flags of one [`Descents::scan`].
const SCAN_WORDS: usize = 4;
/// The most ranks one [`Descents::scan`] takes: one flag per neighbouring pair.
pub(crate) const MAX_SCAN: usize = 64 * SCAN_WORDS + 1;

/// The arrays that move with the radii, shell by shell.
pub(crate) trait Payload {
    /// Exchanges ranks i − 1 and i if `exchange` (without a branch).
    fn exchange(&mut self, i: usize, exchange: bool);
    /// Moves rank i down to rank `j < i`, shifting ranks j..i up by one.
    fn lift(&mut self, j: usize, i: usize);
}

/// Arrays that follow the radii, as a tuple of slices of any element types: every one moves
/// as the radii do. The softened step sorts (velocities, ids), the fused thin-shell step
/// (velocities, accelerations, ids) and the block scheme (velocities, ids, levels).
macro_rules! tuple_payload {
    ($($t:ident . $n:tt),+) => {
        impl<$($t: Copy),+> Payload for ($(&mut [$t],)+) {
            #[inline(always)]
            fn exchange(&mut self, i: usize, swap: bool) {
                $(exchange(self.$n, i, swap);)+
            }
            #[inline(always)]
            fn lift(&mut self, j: usize, i: usize) {
                $(lift(self.$n, j, i);)+
            }
        }
    };
}

tuple_payload!(A.0, B.1);
tuple_payload!(A.0, B.1, C.2);

/// Exchanges `a[i − 1]` and `a[i]` if `exchange`, by selects rather than a branch.
#[inline(always)]
pub(crate) fn exchange<T: Copy>(a: &mut [T], i: usize, exchange: bool) {
    let (x, y) = (a[i - 1], a[i]);
    a[i - 1] = if exchange { y } else { x };
    a[i] = if exchange { x } else { y };
}

/// Moves `a[i]` down to rank `j ≤ i`, shifting `a[j..i]` up by one.
#[inline(always)]
pub(crate) fn lift<T: Copy>(a: &mut [T], j: usize, i: usize) {
    let run = &mut a[j..=i];
    let x = run[run.len() - 1];
    if run.len() > GALLOP {
        run.copy_within(..run.len() - 1, 1);
    } else {
        for k in (1..run.len()).rev() {
            run[k] = run[k - 1];
        }
    }
    run[0] = x;
}

/// Ranks a sinking shell passes one by one before galloping; also the run length above
/// which [`lift`] moves by `copy_within`.
const GALLOP: usize = 8;

/// Puts the shell at rank i (≥ 1) in place in the sorted prefix below it, counting the
/// exchanges; returns the lowest rank it passed (i if it was in place).
///
/// The common case, one rank too high, is an exchange by selects; only a shell that must
/// sink further takes the insertion loop.
#[inline(always)]
fn settle(radius: &mut [f64], payload: &mut impl Payload, i: usize, crossings: &mut u64) -> usize {
    let (below, r) = (radius[i - 1], radius[i]);
    let out = r < below;
    radius[i - 1] = if out { r } else { below };
    radius[i] = if out { below } else { r };
    payload.exchange(i, out);
    *crossings += u64::from(out);
    if !(out && i >= 2 && radius[i - 2] > r) {
        return i - usize::from(out);
    }
    // The sorted prefix below i − 1 holds r's place: a few steps down, then by galloping
    // and bisection for a shell that passes many (fast shells at large N).
    let mut j = i - 2;
    let mut stride = 1;
    while j > 0 && radius[j - 1] > r {
        if stride > GALLOP {
            let floor = j.saturating_sub(stride);
            if radius[floor] > r && floor > 0 {
                j = floor;
                stride *= 2;
                continue;
            }
            j = floor + radius[floor..j].partition_point(|&x| x <= r);
            break;
        }
        j -= 1;
        stride += 1;
    }
    lift(radius, j, i - 1);
    payload.lift(j, i - 1);
    *crossings += (i - 1 - j) as u64;
    j
}

/// Sorts `radius` ascending by insertion over the recorded descents, all at or above rank
/// `start` (the ranks below it must be sorted already), moving `payload`
/// alike; returns the number of adjacent exchanges (crossings) and pushes onto `reranked`
/// ascending, disjoint rank ranges [lo, hi] outside which no shell changed rank.
///
/// Where shells cross densely (N ≳ 10⁵) about every other shell of a descent range is out
/// of place, so each shell there is settled by [`settle`] without a branch to mispredict;
/// sparse descents come as ranges of one shell each (see [`Descents::scan`]).
#[inline(always)]
pub(crate) fn restore(
    radius: &mut [f64],
    start: usize,
    descents: &Descents,
    payload: &mut impl Payload,
    reranked: &mut Vec<(usize, usize)>,
) -> u64 {
    let n = radius.len();
    let mut crossings = 0u64;
    let mut push = |mut lo: usize, mut hi: usize| {
        if lo >= hi {
            return;
        }
        while let Some(&(plo, phi)) = reranked.last() {
            if phi + 1 < lo {
                break;
            }
            (lo, hi) = (lo.min(plo), hi.max(phi));
            reranked.pop();
        }
        reranked.push((lo, hi));
    };
    let mut next = start.max(1);
    for &(first, last) in &descents.ranges {
        while next < first && radius[next] < radius[next - 1] {
            let j = settle(radius, payload, next, &mut crossings);
            push(j, next);
            next += 1;
        }
        // Every shell of the range is settled; the re-ranked span is noted once.
        let (mut lo, mut hi) = (usize::MAX, 0);
        for i in first.max(next)..=last {
            let j = settle(radius, payload, i, &mut crossings);
            lo = lo.min(j);
            hi = if j < i { i } else { hi };
        }
        push(lo, hi);
        next = next.max(last + 1);
    }
    while next < n && radius[next] < radius[next - 1] {
        let j = settle(radius, payload, next, &mut crossings);
        push(j, next);
        next += 1;
    }
    crossings
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Initial positions, to follow each radius through the sort.
    struct Ids(Vec<usize>);

    impl Payload for Ids {
        fn exchange(&mut self, i: usize, exchange: bool) {
            super::exchange(&mut self.0, i, exchange);
        }
        fn lift(&mut self, j: usize, i: usize) {
            super::lift(&mut self.0, j, i);
        }
    }

    proptest! {
        /// Random drifts of a sorted array: the restored order equals a full sort, the
        /// payload follows its radius, and the crossings are the inversions of the drifted
        /// array (each adjacent exchange removes exactly one).
        #[test]
        fn restore_matches_a_full_sort(
            kicks in proptest::collection::vec(-1.0f64..1.0, 2..600),
            reach in 0.5f64..60.0,
            chunk in 1usize..70,
        ) {
            // Shells displaced by up to `reach` ranks: long sinks take the galloping search.
            let mut radius: Vec<f64> =
                kicks.iter().enumerate().map(|(i, k)| i as f64 + reach * k).collect();
            let mut payload = Ids((0..radius.len()).collect());
            let inversions = (0..radius.len())
                .flat_map(|i| (i + 1..radius.len()).map(move |j| (i, j)))
                .filter(|&(i, j)| radius[j] < radius[i])
                .count() as u64;
            let mut expected: Vec<(f64, usize)> =
                radius.iter().copied().zip(payload.0.iter().copied()).collect();
            expected.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut descents = Descents::default();
            descents.scan_all(&radius, chunk);
            let before = radius.clone();
            let mut reranked = Vec::new();
            let crossings = restore(&mut radius, 0, &descents, &mut payload, &mut reranked);
            prop_assert_eq!(crossings, inversions);
            for (k, &p) in payload.0.iter().enumerate() {
                prop_assert_eq!(radius[k], before[p]);
                let inside = reranked.iter().any(|&(lo, hi)| lo <= k && k <= hi);
                prop_assert!(inside || p == k, "rank {} changed outside {:?}", k, reranked);
            }
            for w in reranked.windows(2) {
                prop_assert!(w[0].1 + 1 < w[1].0, "{:?}", reranked);
            }
            let got: Vec<f64> = radius.clone();
            let want: Vec<f64> = expected.iter().map(|e| e.0).collect();
            prop_assert_eq!(got, want);
        }
    }
}
