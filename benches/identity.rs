//! Criterion benchmarks of Δ_c from the energy identity (issue 19): m₄ of a BBKS peak (one
//! k-sum), Δ_c of a new BBKS peak once its spectrum is set up (the ν solve and the profile's
//! tables included), and fig_results_realistic's 60 (M, M_f, z_c) points by `method =
//! "energy"` with a fresh evaluator (the spectrum set up once inside).

use cosmo::Cosmology;
use criterion::{Criterion, criterion_group, criterion_main};
use deltac::{
    Evaluator, FinalSpec, GrowthChoice, InitialSpec, Method, PeakSpec, Request, SeedChoice,
    Smoothing, SpectrumChoice,
};
use std::hint::black_box;

/// fig_results_realistic's (M, M_f) pairs (M_⊙/h) and redshifts.
const PAIRS: [(f64, f64); 5] = [
    (1e15, 1e10),
    (1e13, 1e8),
    (1e11, 1e7),
    (1e9, 1e5),
    (1e9, 1e3),
];
const REDSHIFTS: [f64; 12] = [
    0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0,
];

fn peak(mass: f64, smoothing: f64) -> Request {
    Request {
        method: Method::Energy,
        ..Request::new(
            InitialSpec::Peak(PeakSpec {
                mass_msun_h: Some(mass),
                smoothing: Smoothing::Mass(smoothing),
                spectrum: SpectrumChoice::EisensteinHu,
                k_max_h_mpc: Some(1000.0),
                growth: GrowthChoice::CarrollPressTurner,
            }),
            FinalSpec::Nfw { concentration: 4.0 },
        )
    }
}

fn identity(c: &mut Criterion) {
    let cosmo = Cosmology::wmap7();
    let mut group = c.benchmark_group("energy identity");
    group.sample_size(20);
    let eval = Evaluator::new();
    let context = eval.context(&cosmo, 0.0, SeedChoice::Fit).unwrap();
    let request = peak(1e13, 1e8);
    let profile = eval.profile(&context, &request.initial).unwrap();
    group.bench_function("m4 of a 1e13 BBKS peak (k-sum)", |b| {
        b.iter(|| black_box(profile.as_ref()).quartic_moment())
    });
    // A new mass each call, so that nothing but the spectrum and the context is shared.
    let mut mass = 1e13;
    group.bench_function("delta_c of a new BBKS peak, spectrum set up", |b| {
        b.iter(|| {
            mass *= 1.0 + 1e-9;
            let out = eval.collapse(&context, &peak(mass, 1e8)).unwrap();
            out.delta_c.unwrap().critical
        })
    });
    group.bench_function("fig_results_realistic's 60 points, fresh evaluator", |b| {
        b.iter(|| {
            let eval = Evaluator::new();
            let mut sum = 0.0;
            for z_c in REDSHIFTS {
                for (m, mf) in PAIRS {
                    let out = eval
                        .evaluate(&cosmo, z_c, SeedChoice::Fit, &peak(m, mf))
                        .unwrap();
                    sum += out.delta_c.unwrap().critical;
                }
            }
            sum
        })
    });
    group.finish();
}

criterion_group!(benches, identity);
criterion_main!(benches);
