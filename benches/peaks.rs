//! Criterion benchmarks for `peaks`: one spectral moment σ_l, one exact θ(γν, γ), a full
//! ν solve (kernel, Brent on ν, profile tables), and profile evaluation as the shell code uses it.

use criterion::{Criterion, criterion_group, criterion_main};
use peaks::{PeakRequest, PeakSolver, SolveOptions, SpectralMoments, TabulatedSpectrum, theta};
use profiles::InitialProfile;
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

fn camb_cut() -> TabulatedSpectrum {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/pk_wmap7_camb.dat");
    TabulatedSpectrum::from_file(&path)
        .expect("shipped CAMB table")
        .with_k_max(1000.0)
        .expect("k_max inside the table")
}

fn benches(c: &mut Criterion) {
    let spectrum = camb_cut();
    let moments = SpectralMoments::new(&spectrum);
    c.bench_function(
        "peaks/sigma_l (l = 2, R_f = 0.1 Mpc/h, precomputed grid)",
        |b| b.iter(|| moments.sigma_l(black_box(2), black_box(0.1)).unwrap()),
    );
    c.bench_function("peaks/theta exact (gamma = 0.5, gamma nu = 1.5)", |b| {
        b.iter(|| theta(black_box(1.5), black_box(0.5)).unwrap())
    });
    let solver = PeakSolver::new(
        cosmo::Cosmology::wmap7(),
        Arc::new(spectrum),
        SolveOptions::paper(),
    );
    let request = PeakRequest::with_ratio(1.0, 1e12, 1e-5);
    let mut group = c.benchmark_group("peaks/nu solve");
    group.sample_size(20);
    group.bench_function(
        "z_c = 1, M = 1e12, M_f/M = 1e-5 (with profile tables)",
        |b| b.iter(|| solver.solve(black_box(&request)).unwrap()),
    );
    group.finish();
    let profile = solver.solve(&request).unwrap().profile;
    c.bench_function("peaks/profile shape, 1e5 calls", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for i in 0..100_000 {
                s += profile.shape(black_box(i as f64 * 1e-5));
            }
            s
        })
    });
}

criterion_group!(peaks_benches, benches);
criterion_main!(peaks_benches);
