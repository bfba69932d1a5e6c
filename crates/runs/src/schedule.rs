//! What a run will cost and in which order its points run (issues 12 and 13).
//!
//! Each shell run's cost is `deltac::Evaluator::shell_cost` (fits of steps ∝ 1/c and
//! crossings ∝ N² for the config's step scheme and the start the run will take, in the
//! profile's central ratio and, for block steps, its crossing fraction), priced in CPU
//! seconds by this machine's calibration. A run whose
//! shell runs add up to more than its cap (`--max-cost`, default [`DEFAULT_MAX_COST`]) is
//! refused before any of them starts; a long one prints its estimate first. The points then
//! run costliest first, each worker taking the next point when it is free, so that no long
//! point starts last while the other cores sit idle; results keep the plan's order.

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use deltac::CostEstimate;
use deltac::convergence::Calibration;

use crate::error::CliError;

/// The default cap: one hour of estimated CPU time.
pub const DEFAULT_MAX_COST: f64 = 3600.0;

/// Estimated CPU seconds above which a run prints its estimate before it starts.
pub const ANNOUNCE_COST: f64 = 60.0;

/// The CPU seconds on this machine of a shell run's expected work (steps, crossings:
/// `Evaluator::shell_cost`), by this machine's calibration.
pub fn seconds(estimate: &CostEstimate) -> f64 {
    Calibration::this_machine().seconds(estimate)
}

/// How the estimate was priced, for messages: this machine's factor over the development
/// machine's time (measured by a probe run, or `DELTAC_CALIBRATION`).
pub fn calibration_note() -> String {
    let factor = Calibration::this_machine().factor;
    format!("calibrated: this machine takes {factor:.2}× the development machine's time")
}

/// A duration in words: seconds, minutes or hours.
pub fn duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}

/// Refuses a run of `runs` shell runs estimated at `total` CPU seconds above `max_cost`
/// (default [`DEFAULT_MAX_COST`]), saying how to raise the cap; prints the estimate of a run
/// above [`ANNOUNCE_COST`] unless `quiet`.
///
/// # Errors
/// [`CliError::Invalid`] naming the estimate, the cap and `--max-cost`.
pub fn check_cost(
    file: &Path,
    runs: usize,
    total: f64,
    max_cost: Option<f64>,
    threads: usize,
    quiet: bool,
) -> Result<(), CliError> {
    let cap = max_cost.unwrap_or(DEFAULT_MAX_COST);
    if total > cap {
        return Err(CliError::Invalid {
            file: file.to_path_buf(),
            key: "estimated cost".to_string(),
            value: format!(
                "{} of CPU time ({runs} shell run(s), {total:.0} s; {})",
                duration(total),
                calibration_note()
            ),
            allowed: format!(
                "above the cap of {cap} s (--max-cost, default {DEFAULT_MAX_COST} s); raise it with --max-cost {:.0} (CPU seconds), or lower shells.count / raise shells.safety",
                (total * 1.2).ceil()
            ),
        });
    }
    if total > ANNOUNCE_COST && !quiet {
        eprintln!(
            "deltac: {}: {runs} shell run(s), estimated {} of CPU time (about {} on {threads} thread(s); {})",
            file.display(),
            duration(total),
            duration(total / threads.max(1) as f64),
            calibration_note()
        );
    }
    Ok(())
}

/// `f` of every job on the current rayon pool, the costliest (by `cost`) first: each of the
/// pool's threads takes the next job in order of decreasing cost when it is free. Results
/// come back in the jobs' order.
pub fn costliest_first<T: Sync, R: Send>(
    jobs: &[T],
    cost: impl Fn(&T) -> f64,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    // stable: equal costs keep the plan's order
    order.sort_by(|&a, &b| cost(&jobs[b]).total_cmp(&cost(&jobs[a])));
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<R>>> = jobs.iter().map(|_| Mutex::new(None)).collect();
    let workers = rayon::current_num_threads().min(jobs.len());
    rayon::scope(|s| {
        for _ in 0..workers {
            s.spawn(|_| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&i) = order.get(k) else { break };
                    let r = f(&jobs[i]);
                    *results[i]
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(r);
                }
            });
        }
    });
    results
        .into_iter()
        .map(|m| {
            m.into_inner()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .unwrap_or_else(|| unreachable!("every job ran"))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn costliest_jobs_start_first_and_results_keep_their_order() {
        // one thread: the jobs run exactly in order of decreasing cost
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let costs = [1.0, 5.0, 3.0, 5.0, 0.0];
        let started = Mutex::new(Vec::new());
        let out = pool.install(|| {
            costliest_first(
                &(0..costs.len()).collect::<Vec<_>>(),
                |&i| costs[i],
                |&i| {
                    started.lock().unwrap().push(i);
                    10 * i
                },
            )
        });
        assert_eq!(started.into_inner().unwrap(), vec![1, 3, 2, 0, 4]);
        assert_eq!(out, vec![0, 10, 20, 30, 40]);
    }

    #[test]
    fn a_run_above_its_cap_is_refused_with_the_flag_that_raises_it() {
        let e = check_cost(Path::new("f.toml"), 3, 7200.0, None, 2, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("2.0 h") && e.contains("--max-cost 8640"), "{e}");
        check_cost(Path::new("f.toml"), 3, 7200.0, Some(8000.0), 2, true).unwrap();
    }
}
