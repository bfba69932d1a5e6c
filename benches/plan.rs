//! Criterion benchmark of planning a sweep (issue 14): 10⁶ points (100 z_c × 100 β × 100
//! concentrations, power-law initial, NFW final) resolved, keyed and deduplicated by
//! `deltac_runs::run::Plan::new`. The goal is ≤ 5 s and ≤ 1 GB (peak memory measured with
//! `/usr/bin/time -v` around the bench binary); the sweep before the streamed plan was
//! quadratic (10⁵ points in 158 s).

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use deltac_runs::resolve::{Overrides, parse};
use deltac_runs::run::Plan;

/// `n` values `start + step·i`.
fn list(n: usize, start: f64, step: f64) -> String {
    (0..n)
        .map(|i| format!("{}", start + step * i as f64))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A run file of `side³` points.
fn sweep(side: usize) -> String {
    format!(
        "[collapse]\nmethod = \"analytic\"\nz_c = [{}]\n[initial]\nprofile = \"power-law\"\n\
         beta = [{}]\ncentral_ratio = 1.1\n[final]\nprofile = \"nfw\"\nconcentration = [{}]\n",
        list(side, 0.0, 0.05),
        list(side, 0.5, 0.02),
        list(side, 2.0, 0.1)
    )
}

fn plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    for side in [10usize, 100] {
        let loaded = parse(Path::new("sweep.toml"), &sweep(side), PathBuf::from("."))
            .expect("the bench's run file parses");
        let n = side * side * side;
        group.bench_function(format!("{n} points"), |b| {
            b.iter(|| {
                let p = Plan::new(black_box(&loaded), Overrides::default()).expect("valid sweep");
                assert_eq!(p.len(), n);
                p
            })
        });
    }
    group.finish();
}

criterion_group!(benches, plan);
criterion_main!(benches);
