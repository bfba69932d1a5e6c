//! The cartesian product of a run file's lists: one single-valued run file per point.
//!
//! Order (deterministic, documented in docs/cli.md): the swept keys are taken in the order
//! [`RunFile::axes`] lists them (sections cosmology, collapse, initial, final, shells; keys in
//! the order of the run-file reference) and the *last* swept key varies fastest.

use crate::schema::{OneOrMany, RunFile};

/// A key that can take one of several values.
pub trait Axis {
    /// How many values the key has (1 when absent or scalar).
    fn count(&self) -> usize;
    /// Keep only the `i`-th value.
    fn select(&mut self, i: usize);
}

impl<T: Clone> Axis for Option<OneOrMany<T>> {
    fn count(&self) -> usize {
        self.as_ref().map_or(1, OneOrMany::len)
    }
    fn select(&mut self, i: usize) {
        if let Some(v) = self {
            *v = OneOrMany::One(v.get(i).clone());
        }
    }
}

impl RunFile {
    /// Every sweepable key with its dotted name, in sweep order.
    pub fn axes(&mut self) -> Vec<(&'static str, &mut dyn Axis)> {
        let c = &mut self.cosmology;
        let k = &mut self.collapse;
        let i = &mut self.initial;
        let f = &mut self.final_;
        let s = &mut self.shells;
        vec![
            ("cosmology.preset", &mut c.preset as &mut dyn Axis),
            ("cosmology.omega_m", &mut c.omega_m),
            ("cosmology.omega_lambda", &mut c.omega_lambda),
            ("cosmology.h", &mut c.h),
            ("cosmology.omega_b", &mut c.omega_b),
            ("cosmology.sigma8", &mut c.sigma8),
            ("cosmology.n_s", &mut c.n_s),
            ("collapse.seed", &mut k.seed),
            ("collapse.method", &mut k.method),
            ("collapse.stage", &mut k.stage),
            ("initial.profile", &mut i.profile),
            ("initial.power_spectrum", &mut i.power_spectrum),
            ("initial.k_max_h_mpc", &mut i.k_max_h_mpc),
            ("initial.growth", &mut i.growth),
            ("initial.file", &mut i.file),
            ("initial.mass_msun_h", &mut i.mass_msun_h),
            (
                "initial.smoothing_mass_msun_h",
                &mut i.smoothing_mass_msun_h,
            ),
            ("initial.smoothing_mass_ratio", &mut i.smoothing_mass_ratio),
            ("initial.central_ratio", &mut i.central_ratio),
            ("final.profile", &mut f.profile),
            ("final.file", &mut f.file),
            ("final.alpha", &mut f.alpha),
            ("final.concentration", &mut f.concentration),
            ("initial.beta", &mut i.beta),
            ("shells.count", &mut s.count),
            ("shells.safety", &mut s.safety),
            ("shells.safety_dyn", &mut s.safety_dyn),
            ("shells.safety_v", &mut s.safety_v),
            ("shells.safety_a", &mut s.safety_a),
            ("shells.inner_radius", &mut s.inner_radius),
            ("shells.softening", &mut s.softening),
            ("shells.crossing_steps", &mut s.crossing_steps),
            ("shells.epsilon", &mut s.epsilon),
            ("shells.energy_tolerance", &mut s.energy_tolerance),
            ("shells.steps", &mut s.steps),
            ("shells.start", &mut s.start),
            ("collapse.z_c", &mut k.z_c),
        ]
    }
}

/// The swept keys (dotted names) and their lengths, for keys with more than one value.
pub fn swept_keys(run: &RunFile) -> Vec<(&'static str, usize)> {
    let mut copy = run.clone();
    copy.axes()
        .into_iter()
        .filter(|(_, a)| a.count() > 1)
        .map(|(k, a)| (k, a.count()))
        .collect()
}

/// Most points one run may have: its plan holds about 40 bytes per point (key, position and
/// the dedupe set) and its store one file per point; larger sweeps are split into several run
/// files.
pub const MAX_POINTS: usize = 10_000_000;

/// A sweep that cannot be formed: the key (or `sweep`) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepError {
    /// The offending key.
    pub key: String,
    /// Why.
    pub reason: String,
}

/// A run file's sweep: its points are produced one at a time ([`Sweep::point`]), never
/// stored together.
///
/// Keys in one `[sweep] zip` group advance together: the group counts as one axis, at the
/// position of its first member in sweep order. A key may belong to one group only.
#[derive(Debug, Clone)]
pub struct Sweep {
    run: RunFile,
    /// Each axis's values count.
    counts: Vec<usize>,
    /// `driver[i]`: the axis whose choice axis `i` follows (itself unless zipped).
    driver: Vec<usize>,
    /// The driving axes, in sweep order.
    drivers: Vec<usize>,
    /// Number of points, `None` if it overflows `usize`.
    total: Option<usize>,
}

impl Sweep {
    /// The sweep of `run`.
    ///
    /// # Errors
    /// An unknown, repeated or overlapping zip key, or zipped lists of different lengths.
    pub fn new(run: &RunFile) -> Result<Sweep, SweepError> {
        let mut probe = run.clone();
        let names_counts: Vec<(&'static str, usize)> =
            probe.axes().iter().map(|(k, a)| (*k, a.count())).collect();
        let mut driver: Vec<usize> = (0..names_counts.len()).collect();
        let mut group_of: Vec<Option<usize>> = vec![None; names_counts.len()];
        for (g, group) in run.sweep.iter().flat_map(|s| &s.zip).enumerate() {
            let mut members = Vec::new();
            for key in group {
                let i = names_counts
                    .iter()
                    .position(|(k, _)| k == key)
                    .ok_or_else(|| SweepError {
                        key: key.clone(),
                        reason: "is not a sweepable key".to_string(),
                    })?;
                if let Some(other) = group_of[i] {
                    return Err(SweepError {
                        key: key.clone(),
                        reason: if other == g {
                            format!("appears twice in zip group {}", g + 1)
                        } else {
                            format!(
                                "is in zip groups {} and {}: a key may be zipped in one group only (merge them)",
                                other + 1,
                                g + 1
                            )
                        },
                    });
                }
                group_of[i] = Some(g);
                members.push(i);
            }
            members.sort_unstable();
            let Some(&first) = members.first() else {
                continue;
            };
            for &m in &members {
                if names_counts[m].1 != names_counts[first].1 {
                    return Err(SweepError {
                        key: names_counts[m].0.to_string(),
                        reason: format!(
                            "has {} values but {} has {}: zipped lists must be equally long",
                            names_counts[m].1, names_counts[first].0, names_counts[first].1
                        ),
                    });
                }
                driver[m] = first;
            }
        }
        let drivers: Vec<usize> = (0..names_counts.len())
            .filter(|&i| driver[i] == i)
            .collect();
        let counts: Vec<usize> = names_counts.iter().map(|(_, c)| *c).collect();
        let total = drivers
            .iter()
            .try_fold(1usize, |acc, &i| acc.checked_mul(counts[i]));
        // the points carry only what `resolve` reads: no output, sweep or provenance sections
        let mut bare = run.clone();
        bare.output = Default::default();
        bare.sweep = None;
        bare.points = None;
        bare.deltac = None;
        Ok(Sweep {
            run: bare,
            counts,
            driver,
            drivers,
            total,
        })
    }

    /// The number of points.
    ///
    /// # Errors
    /// More than [`MAX_POINTS`] (including counts that overflow), naming the lists.
    pub fn count(&self) -> Result<usize, SweepError> {
        match self.total {
            Some(n) if n <= MAX_POINTS => Ok(n),
            _ => {
                let lists: Vec<String> = self
                    .drivers
                    .iter()
                    .filter(|&&d| self.counts[d] > 1)
                    .map(|&d| self.counts[d].to_string())
                    .collect();
                let count = self
                    .total
                    .map_or_else(|| "more than 2^64".to_string(), |n| n.to_string());
                Err(SweepError {
                    key: "sweep".to_string(),
                    reason: format!(
                        "{} lists of lengths {} make {count} points; at most {MAX_POINTS} points per run (split the run file)",
                        lists.len(),
                        lists.join(" × ")
                    ),
                })
            }
        }
    }

    /// The point whose driving axis `d` takes value `choice(d)`.
    fn select(&self, choice: impl Fn(usize) -> usize) -> RunFile {
        let mut point = self.run.clone();
        for (i, (_, axis)) in point.axes().into_iter().enumerate() {
            if self.counts[i] > 1 {
                axis.select(choice(self.driver[i]));
            }
        }
        point
    }

    /// The `n`-th point (last key fastest), as a run file whose keys each hold one value;
    /// `n` < [`Sweep::count`].
    pub fn point(&self, n: usize) -> RunFile {
        let mut choice = vec![0; self.counts.len()];
        let mut rest = n;
        for &d in self.drivers.iter().rev() {
            choice[d] = rest % self.counts[d];
            rest /= self.counts[d];
        }
        self.select(|d| choice[d])
    }

    /// One point per value of every list: that value (with its zip partners) and the first
    /// value of every other list. Each is a point of the sweep, so checking these first finds
    /// a bad value of any list before the whole product is walked.
    pub fn probes(&self) -> impl Iterator<Item = RunFile> + '_ {
        self.drivers.iter().flat_map(move |&d| {
            (1..self.counts[d]).map(move |i| self.select(|e| if e == d { i } else { 0 }))
        })
    }
}

/// Every combination, as a run file whose keys each hold one value (last key fastest).
///
/// # Errors
/// As [`Sweep::new`] and [`Sweep::count`].
pub fn expand(run: &RunFile) -> Result<Vec<RunFile>, SweepError> {
    let sweep = Sweep::new(run)?;
    Ok((0..sweep.count()?).map(|n| sweep.point(n)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use deltac::Concentration;

    fn parse(text: &str) -> RunFile {
        toml::from_str(text).expect("valid run file")
    }

    #[test]
    fn product_size_and_order() {
        // 2 concentrations × 3 betas = 6 points; beta (listed later in sweep order) varies fastest.
        let run = parse(
            "[initial]\nprofile = \"power-law\"\nbeta = [1, 2, 3]\n[final]\nconcentration = [4, 10]\n",
        );
        let points = expand(&run).unwrap();
        assert_eq!(points.len(), 6);
        let pairs: Vec<(f64, f64)> = points
            .iter()
            .map(|p| {
                let Concentration::Fixed(c) = *p.final_.concentration.as_ref().unwrap().get(0)
                else {
                    panic!("a number")
                };
                let b = *p.initial.beta.as_ref().unwrap().get(0);
                (c, b)
            })
            .collect();
        assert_eq!(
            pairs,
            vec![
                (4., 1.),
                (4., 2.),
                (4., 3.),
                (10., 1.),
                (10., 2.),
                (10., 3.)
            ]
        );
        assert_eq!(
            swept_keys(&run),
            vec![("final.concentration", 2), ("initial.beta", 3)]
        );
    }

    #[test]
    fn zipped_keys_advance_together() {
        // 2 zipped (M, M_f) pairs × 2 redshifts = 4 points, not 2 × 2 × 2 = 8.
        let run = parse(
            "[collapse]\nz_c = [0, 1]\n[initial]\nprofile = \"peak\"\nmass_msun_h = [1e15, 1e9]\n\
             smoothing_mass_msun_h = [1e10, 1e5]\n[sweep]\n\
             zip = [[\"initial.mass_msun_h\", \"initial.smoothing_mass_msun_h\"]]\n",
        );
        let points = expand(&run).unwrap();
        let one = |k: &Option<crate::schema::OneOrMany<f64>>| *k.as_ref().unwrap().get(0);
        let got: Vec<(f64, f64, f64)> = points
            .iter()
            .map(|p| {
                (
                    one(&p.initial.mass_msun_h),
                    one(&p.initial.smoothing_mass_msun_h),
                    one(&p.collapse.z_c),
                )
            })
            .collect();
        assert_eq!(
            got,
            vec![
                (1e15, 1e10, 0.),
                (1e15, 1e10, 1.),
                (1e9, 1e5, 0.),
                (1e9, 1e5, 1.)
            ]
        );
        let bad = parse(
            "[initial]\nmass_msun_h = [1, 2]\nsmoothing_mass_msun_h = [1]\n[sweep]\n\
             zip = [[\"initial.mass_msun_h\", \"initial.smoothing_mass_msun_h\"]]\n",
        );
        assert_eq!(
            expand(&bad).unwrap_err().key,
            "initial.smoothing_mass_msun_h"
        );
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// The product has Π lengths points, each combination exactly once.
        #[test]
        fn product_enumerates_each_combination_once(nz in 1usize..5, nb in 1usize..5, nc in 1usize..4) {
            let list = |n: usize| (0..n).map(|i| format!("{}", i + 1)).collect::<Vec<_>>().join(", ");
            let run = parse(&format!(
                "[collapse]\nz_c = [{}]\n[initial]\nbeta = [{}]\n[final]\nconcentration = [{}]\n",
                list(nz), list(nb), list(nc)
            ));
            let points = expand(&run).unwrap();
            proptest::prop_assert_eq!(points.len(), nz * nb * nc);
            let mut seen: Vec<(u64, u64, u64)> = points
                .iter()
                .map(|p| {
                    let one = |k: &Option<OneOrMany<f64>>| k.as_ref().unwrap().get(0).to_bits();
                    let c = match p.final_.concentration.as_ref().unwrap().get(0) {
                        Concentration::Fixed(c) => c.to_bits(),
                        Concentration::Model(m) => panic!("a number, not {m:?}"),
                    };
                    (one(&p.collapse.z_c), one(&p.initial.beta), c)
                })
                .collect();
            seen.sort_unstable();
            seen.dedup();
            proptest::prop_assert_eq!(seen.len(), nz * nb * nc);
        }
    }

    #[test]
    fn overlapping_zips_and_overflowing_products_are_refused() {
        let overlap = parse(
            "[collapse]\nz_c = [0, 1]\n[initial]\nbeta = [1, 2]\n[final]\nconcentration = [4, 5]\n\
             [sweep]\nzip = [[\"collapse.z_c\", \"initial.beta\"], [\"initial.beta\", \"final.concentration\"]]\n",
        );
        let e = Sweep::new(&overlap).unwrap_err();
        assert_eq!(e.key, "initial.beta");
        assert!(e.reason.contains("zip groups 1 and 2"), "{}", e.reason);
        // 16 lists of 16 values: 16^16 = 2^64 wraps a u64 to 0
        let mut text = String::from("[shells]\n");
        for k in [
            "safety",
            "safety_dyn",
            "safety_v",
            "safety_a",
            "inner_radius",
            "softening",
            "crossing_steps",
            "epsilon",
            "energy_tolerance",
        ] {
            text.push_str(&format!(
                "{k} = [{}]\n",
                (1..=16)
                    .map(|i| format!("{}e-3", i))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        text.push_str("[cosmology]\n");
        for k in ["omega_m", "omega_lambda", "h", "omega_b", "sigma8", "n_s"] {
            text.push_str(&format!(
                "{k} = [{}]\n",
                (1..=16)
                    .map(|i| format!("0.0{i}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        text.push_str("[collapse]\nz_c = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]\n");
        let big = parse(&text);
        let e = Sweep::new(&big).unwrap().count().unwrap_err();
        assert!(e.reason.contains("more than 2^64"), "{}", e.reason);
    }

    #[test]
    fn scalar_run_is_one_point() {
        let run = parse("[collapse]\nz_c = 0.5\n");
        assert_eq!(expand(&run).unwrap().len(), 1);
        assert!(swept_keys(&run).is_empty());
    }
}
