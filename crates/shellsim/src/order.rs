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

    /// Records the descents of `radius`, the ranks from `lo` on, where the shell below `lo` is
    /// at `prev` (−∞ for none). Chunks must be scanned in ascending order of rank.
    ///
    /// A vectorisable count first; only a chunk with descents is searched for the first and
    /// last of them, which bound one range.
    #[inline(always)]
    pub(crate) fn scan(&mut self, radius: &[f64], lo: usize, prev: f64) {
        let inner = radius
            .iter()
            .zip(&radius[1..])
            .fold(0u32, |n, (&a, &b)| n + u32::from(b < a));
        let edge = radius.first().is_some_and(|&r| r < prev);
        if inner == 0 && !edge {
            return;
        }
        let descent = |i: &usize| radius[*i] < if *i == 0 { prev } else { radius[*i - 1] };
        if let (Some(first), Some(last)) = (
            (0..radius.len()).find(descent),
            (0..radius.len()).rfind(descent),
        ) {
            self.ranges.push((lo + first, lo + last));
        }
    }

    /// Scans all of `radius` in chunks of `chunk` ranks.
    pub(crate) fn scan_all(&mut self, radius: &[f64], chunk: usize) {
        let mut prev = f64::NEG_INFINITY;
        for (c, part) in radius.chunks(chunk).enumerate() {
            self.scan(part, c * chunk, prev);
            prev = part[part.len() - 1];
        }
    }
}

/// Moves `a[i]` down to rank `j ≤ i`, shifting `a[j..i]` up by one.
#[inline(always)]
pub(crate) fn lift<T: Copy>(a: &mut [T], j: usize, i: usize) {
    let x = a[i];
    for k in (j..i).rev() {
        a[k + 1] = a[k];
    }
    a[j] = x;
}

/// Sorts `radius` ascending by insertion over the recorded descents; returns the number of
/// adjacent exchanges (crossings).
///
/// After the shell at rank i has moved down to rank j (radius already moved), `moved(j, i)`
/// lets the caller move its parallel arrays alike ([`lift`]) and note the re-ranked range.
#[inline(always)]
pub(crate) fn restore(
    radius: &mut [f64],
    descents: &Descents,
    mut moved: impl FnMut(usize, usize),
) -> u64 {
    let n = radius.len();
    let mut crossings = 0u64;
    // Sinks the shell at i (≥ 1) below the larger radii of the sorted prefix; false if it is
    // already in place.
    let mut sink = |i: usize| -> bool {
        let r = radius[i];
        if r >= radius[i - 1] {
            return false;
        }
        let mut j = i - 1;
        while j > 0 && radius[j - 1] > r {
            j -= 1;
        }
        lift(radius, j, i);
        moved(j, i);
        crossings += (i - j) as u64;
        true
    };
    let mut next = 1;
    for &(first, last) in &descents.ranges {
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
    crossings
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Small random drifts of a sorted array: the restored order equals a full sort, the
        /// payload follows its radius, and the crossings are the inversions of the drifted
        /// array (each adjacent exchange removes exactly one).
        #[test]
        fn restore_matches_a_full_sort(
            kicks in proptest::collection::vec(-3.0f64..3.0, 2..600),
            chunk in 1usize..70,
        ) {
            let mut radius: Vec<f64> = kicks.iter().enumerate().map(|(i, k)| i as f64 + k).collect();
            let mut payload: Vec<usize> = (0..radius.len()).collect();
            let inversions = (0..radius.len())
                .flat_map(|i| (i + 1..radius.len()).map(move |j| (i, j)))
                .filter(|&(i, j)| radius[j] < radius[i])
                .count() as u64;
            let mut expected: Vec<(f64, usize)> =
                radius.iter().copied().zip(payload.iter().copied()).collect();
            expected.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut descents = Descents::default();
            descents.scan_all(&radius, chunk);
            let before = radius.clone();
            let crossings = restore(&mut radius, &descents, |j, i| lift(&mut payload, j, i));
            prop_assert_eq!(crossings, inversions);
            for (k, &p) in payload.iter().enumerate() {
                prop_assert_eq!(radius[k], before[p]);
            }
            let got: Vec<f64> = radius.clone();
            let want: Vec<f64> = expected.iter().map(|e| e.0).collect();
            prop_assert_eq!(got, want);
        }
    }
}
