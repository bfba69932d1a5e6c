//! Criterion benchmarks of the shell integrator (issues 5 and 13): ns per shell-step of the
//! global step at N = 10³ … 10⁶ on a no-crossing state and on a state after many crossings,
//! single-threaded (criterion's throughput is one element per shell, so "time per element" is
//! the cost of one shell-step); and whole runs with global and with block steps, whose ratio
//! is the speed-up of block steps: the paper's run (central ratio 3 from t₀) and the early
//! start (the same profile from a = 10⁻³, to H₀t = 0.25, when the core has collapsed).
//!
//! Times are the benchmark thread's CPU time where Linux reports it (`/proc/thread-self/
//! schedstat`, in ns), else the wall time: the development machine is shared by several
//! jobs, and the wall time of a single-threaded loop there counts the time the scheduler gave
//! to the others (2× swings between runs), while on an idle machine the two agree.

use std::hint::black_box;
use std::time::{Duration, Instant};

use cosmo::Cosmology;
use criterion::{
    BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use profiles::PowerLaw;
use shellsim::{ShellConfig, ShellIntegrator, StartRule, StartState, StepScheme, simulate};

const SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

fn lcdm() -> (Cosmology, f64) {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed at z_c = 0");
    (cosmo, seed)
}

/// The same shells with an end time far away, so that stepping never stops in a benchmark.
fn unbounded(cosmo: &Cosmology, s: &ShellIntegrator, config: &ShellConfig) -> ShellIntegrator {
    let start = StartState {
        time: s.time(),
        turnaround_time: f64::MAX,
        ..s.start()
    };
    ShellIntegrator::from_state(cosmo, start, s.radius().to_vec(), s.velocity(), config)
        .expect("bench state")
}

/// Central ratio 1.479 (β = 1, no crossing before turn-around) started at a = 10⁻³ with N
/// shells: the expanding, ordered state of the paper's no-crossing cross-check.
fn no_crossing_state(n: usize) -> ShellIntegrator {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 1.479).expect("profile");
    // r_in = 10⁻³: at N = 10⁶ the innermost shell starts at x = N^{-1/3} = 0.01.
    let config = ShellConfig {
        inner_radius: 1e-3,
        start: StartRule::ScaleFactor(1e-3),
        ..ShellConfig::with_resolution(n, 1e-4)
    };
    let s = ShellIntegrator::new(&cosmo, &profile, seed, &config).expect("no-crossing state");
    unbounded(&cosmo, &s, &config)
}

/// Central ratio 3 (β = 1) from the paper's t₀ with 10³ shells, run 60% of the way to the
/// outer turn-around (≈ 2·10⁵ crossings), then resampled to N shells by linear interpolation
/// between radius-ordered neighbours: a multi-stream core where shells cross every step.
fn crossed_state(n: usize) -> ShellIntegrator {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let coarse_config = ShellConfig {
        start: StartRule::Paper,
        ..ShellConfig::with_resolution(1_000, 1e-3)
    };
    let mut coarse =
        ShellIntegrator::new(&cosmo, &profile, seed, &coarse_config).expect("coarse state");
    let start = coarse.start();
    let stop = start.time + 0.6 * (start.turnaround_time - start.time);
    while coarse.time() < stop {
        coarse.step();
    }
    let (r, v) = (coarse.radius().to_vec(), coarse.velocity());
    let per = n / r.len();
    let mut radius = Vec::with_capacity(n);
    let mut velocity = Vec::with_capacity(n);
    for i in 0..r.len() {
        let (r1, v1) = if i + 1 < r.len() {
            (r[i + 1], v[i + 1])
        } else {
            (r[i] * 1.001, v[i])
        };
        for k in 0..per {
            let f = k as f64 / per as f64;
            radius.push(r[i] + f * (r1 - r[i]));
            velocity.push(v[i] + f * (v1 - v[i]));
        }
    }
    let config = ShellConfig::with_resolution(n, 1e-4);
    let s = ShellIntegrator::from_state(&cosmo, start, radius, velocity, &config)
        .expect("crossed state");
    unbounded(&cosmo, &s, &config)
}

/// The CPU time the calling thread has run so far, if the system reports it.
fn thread_cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns = stat.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// A stopwatch on the thread's CPU time, or on the wall clock where that is not reported.
struct Stopwatch {
    wall: Instant,
    cpu: Option<Duration>,
}

impl Stopwatch {
    fn start() -> Stopwatch {
        Stopwatch {
            wall: Instant::now(),
            cpu: thread_cpu_time(),
        }
    }

    fn elapsed(&self) -> Duration {
        match (self.cpu, thread_cpu_time()) {
            (Some(start), Some(now)) => now - start,
            _ => self.wall.elapsed(),
        }
    }
}

fn bench_state(c: &mut Criterion, name: &str, make: fn(usize) -> ShellIntegrator) {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for &n in &SIZES {
        let state = make(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &state, |b, state| {
            b.iter_custom(|iters| {
                let mut s = state.clone();
                let t = Stopwatch::start();
                for _ in 0..iters {
                    s.step();
                }
                let elapsed = t.elapsed();
                black_box(s.crossings());
                elapsed
            });
        });
    }
    group.finish();
}

fn shell_steps(c: &mut Criterion) {
    bench_state(c, "shellsim_step_no_crossing", no_crossing_state);
    bench_state(c, "shellsim_step_crossed", crossed_state);
}

/// Whole runs of the central-ratio-3 power law with each step scheme: the paper's run at
/// N = 10⁴, c = 10⁻³ (a tenth of the paper's steps) and the early start at N = 10³,
/// c = 10⁻³ to H₀t = 0.25. The ratio of the global to the block time of a case is the
/// speed-up of block steps there. Measured (issue 13, thread CPU time, AVX-512 Zen 4): paper
/// 1.14 s global, 0.79 s block; early 0.40 s and 0.43 s (with the inner sphere a fraction of
/// 𝔛_c block steps no longer pay from the early start, see the block module; with the old,
/// deeper sphere issue 5 measured 5.2× at N = 10⁴, c = 10⁻⁴).
fn schemes(c: &mut Criterion) {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let paper = ShellConfig {
        start: StartRule::Paper,
        ..ShellConfig::with_resolution(10_000, 1e-3)
    };
    let early = ShellConfig {
        start: StartRule::ScaleFactor(1e-3),
        stop_time: Some(0.25),
        ..ShellConfig::with_resolution(1_000, 1e-3)
    };
    let mut group = c.benchmark_group("shellsim_run");
    // Runs of 0.1–3 s: ten samples of one run each.
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    for (case, config) in [("paper", paper), ("early", early)] {
        for (name, steps) in [("global", StepScheme::Global), ("block", StepScheme::Block)] {
            let config = ShellConfig {
                steps,
                ..config.clone()
            };
            group.bench_function(BenchmarkId::new(case, name), |b| {
                b.iter_custom(|iters| {
                    let t = Stopwatch::start();
                    for _ in 0..iters {
                        black_box(
                            simulate(&cosmo, &profile, seed, black_box(&config)).expect("run"),
                        );
                    }
                    t.elapsed()
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, shell_steps, schemes);
criterion_main!(benches);
