//! Criterion benchmarks of the `deltac` library's one call on the analytic path (issue 10):
//! one evaluation, and the 90-point ΛCDM grid β ∈ {0.1, 0.5, 1, 3, 7} × c ∈ {1, 5, 10} ×
//! z_c ∈ {0, 0.5, 1, 3, 5, 10} (power law at central ratio 1.479, NFW), once with one shared
//! [`Evaluator`] (30 mappings: the turn-around energies depend on (z_c, β), not on c) and once
//! with a fresh evaluator per point (90 mappings, as without sharing). `benches/grid90.toml`
//! is the same grid as a run file for `deltac run --threads 1`.

use cosmo::Cosmology;
use criterion::{Criterion, criterion_group, criterion_main};
use deltac::{CentralRatio, Evaluator, FinalSpec, InitialSpec, Request, SeedChoice};
use std::hint::black_box;

const BETAS: [f64; 5] = [0.1, 0.5, 1.0, 3.0, 7.0];
const CONCENTRATIONS: [f64; 3] = [1.0, 5.0, 10.0];
const REDSHIFTS: [f64; 6] = [0.0, 0.5, 1.0, 3.0, 5.0, 10.0];

fn request(beta: f64, concentration: f64) -> Request {
    Request::new(
        InitialSpec::PowerLaw {
            beta,
            central_ratio: CentralRatio::Value(1.479),
        },
        FinalSpec::Nfw { concentration },
    )
}

/// Σ Δ_c over the grid, each point evaluated by `point(z_c, β, c)`.
fn grid(mut point: impl FnMut(f64, f64, f64) -> f64) -> f64 {
    let mut sum = 0.0;
    for z_c in REDSHIFTS {
        for beta in BETAS {
            for c in CONCENTRATIONS {
                sum += point(black_box(z_c), beta, c);
            }
        }
    }
    sum
}

/// Δ_c of one grid point by `eval`.
fn delta_c(eval: &Evaluator, cosmo: &Cosmology, z_c: f64, beta: f64, c: f64) -> f64 {
    let out = eval
        .evaluate(cosmo, z_c, SeedChoice::Exact, &request(beta, c))
        .unwrap();
    out.delta_c.unwrap().critical
}

fn pipeline(c: &mut Criterion) {
    let cosmo = Cosmology::wmap7();
    let mut group = c.benchmark_group("delta_c");
    group.sample_size(20);
    group.bench_function("one evaluation (z_c = 0, fresh evaluator)", |b| {
        b.iter(|| delta_c(&Evaluator::new(), &cosmo, black_box(0.0), 1.0, 5.0))
    });
    group.bench_function("90-point grid, one shared evaluator", |b| {
        b.iter(|| {
            let eval = Evaluator::new();
            grid(|z, beta, c| delta_c(&eval, &cosmo, z, beta, c))
        })
    });
    group.bench_function("90-point grid, a fresh evaluator per point", |b| {
        b.iter(|| grid(|z, beta, c| delta_c(&Evaluator::new(), &cosmo, z, beta, c)))
    });
    group.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
