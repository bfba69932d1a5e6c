//! Criterion benchmarks for `cosmo`: the exact seed solve (eq:collapse_time = eq:friedmann),
//! the collapse-time integral 𝓘 (eq:def_I), and the orbit's time ↔ angle maps that the
//! collapse mapping and shell initial conditions call 10⁴–10⁵ times; and the two `collapse`
//! computations built on them: the no-crossing limit (eq:t_ta_max) and one analytic
//! turn-around mapping with its energies.

use std::hint::black_box;

use cosmo::{Cosmology, ShellOrbit, collapse_time_integral, seed_exact, turnaround_radius};
use criterion::{Criterion, criterion_group, criterion_main};

fn seed(c: &mut Criterion) {
    let wmap7 = Cosmology::wmap7();
    let closed = Cosmology::with_densities(0.5, 0.7).expect("valid closed cosmology");
    c.bench_function("seed_exact/wmap7/z_c=0", |b| {
        b.iter(|| seed_exact(black_box(&wmap7), black_box(0.0)))
    });
    c.bench_function("seed_exact/wmap7/z_c=3", |b| {
        b.iter(|| seed_exact(black_box(&wmap7), black_box(3.0)))
    });
    c.bench_function("seed_exact/closed(0.5,0.7)/z_c=0", |b| {
        b.iter(|| seed_exact(black_box(&closed), black_box(0.0)))
    });
}

fn integral(c: &mut Criterion) {
    let wmap7 = Cosmology::wmap7();
    let d = seed_exact(&wmap7, 0.0).expect("seed at z_c = 0");
    let x = turnaround_radius(&wmap7, d).expect("turn-around");
    c.bench_function("collapse_time_integral/wmap7/(0,x_ta)", |b| {
        b.iter(|| collapse_time_integral(black_box(&wmap7), 0.0, black_box(x), black_box(d)))
    });
    c.bench_function("collapse_time_integral/wmap7/(0.2x,0.7x)", |b| {
        b.iter(|| {
            collapse_time_integral(black_box(&wmap7), black_box(0.2 * x), black_box(0.7 * x), d)
        })
    });
    let orbit = ShellOrbit::new(&wmap7, d).expect("orbit");
    c.bench_function("ShellOrbit::new/wmap7", |b| {
        b.iter(|| ShellOrbit::new(black_box(&wmap7), black_box(d)))
    });
    c.bench_function("ShellOrbit::time_at_angle", |b| {
        b.iter(|| orbit.time_at_angle(black_box(2.0)))
    });
    let t = orbit.time_at_angle(2.0);
    c.bench_function("ShellOrbit::angle_at_time", |b| {
        b.iter(|| orbit.angle_at_time(black_box(t)))
    });
    c.bench_function("Cosmology::age/wmap7/a=0.5", |b| {
        b.iter(|| wmap7.age(black_box(0.5)))
    });
    c.bench_function("Cosmology::growth/wmap7/a=0.5", |b| {
        b.iter(|| wmap7.growth(black_box(0.5)))
    });
}

fn collapse_limit_and_mapping(c: &mut Criterion) {
    let wmap7 = Cosmology::wmap7();
    let d = seed_exact(&wmap7, 0.0).expect("seed at z_c = 0");
    c.bench_function("collapse::max_central_ratio/wmap7/z_c=0", |b| {
        b.iter(|| collapse::max_central_ratio(black_box(&wmap7), black_box(d)))
    });
    let profile = profiles::PowerLaw::new(1.0, 1.479).expect("valid power law");
    c.bench_function(
        "AnalyticCollapse::energies/wmap7/z_c=0/beta=1/C=1.479",
        |b| {
            b.iter(|| {
                collapse::AnalyticCollapse::new(black_box(&wmap7), &profile, black_box(d))
                    .and_then(|a| a.energies())
            })
        },
    );
}

criterion_group!(benches, seed, integral, collapse_limit_and_mapping);
criterion_main!(benches);
