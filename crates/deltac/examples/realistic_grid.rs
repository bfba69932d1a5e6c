//! The training and test data of the realistic-halo fitting formula (`deltac::fit`): Δ_c of
//! self-consistent realistic halos (`Evaluator::realistic_halo`, diemer19, M_f/M = 10⁻⁵) over
//! flat ΛCDM cosmologies in Ω_m ∈ [0.2, 0.4], σ8 ∈ [0.7, 0.9], n_s ∈ [0.92, 1.0],
//! h ∈ [0.6, 0.8] (Ω_b = 0.16 Ω_m), M = 10⁹–10¹⁵ M_⊙/h and z = 0–6, with the fit's variables:
//! the peak height ν = δ_c/σ(M, z) (top-hat σ of the Eisenstein & Hu spectrum, exact growth),
//! Ω_m(z) and the slope −dlnσ/dlnM at M (a central difference over M·(1 ± 1 %)). The cosmologies are the points of a Halton sequence (bases 2, 3, 5, 7); the
//! first `TRAINING` train the fit, the rest are held out.
//!
//!     cargo run --release -p deltac --example realistic_grid > data/realistic_delta_c_grid.csv
//!
//! Then `cargo run --release -p deltac --example fit_realistic` fits it.

use std::io::Write;

use deltac::{Cosmology, CosmologyParams, Evaluator, HaloRequest};

/// Cosmologies that train the fit; the next `HELD_OUT` test it.
const TRAINING: usize = 16;
const HELD_OUT: usize = 6;
const LOG_MASSES: [f64; 13] = [
    9.0, 9.5, 10.0, 10.5, 11.0, 11.5, 12.0, 12.5, 13.0, 13.5, 14.0, 14.5, 15.0,
];
const REDSHIFTS: [f64; 9] = [0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0];

/// The k-th element (from 1) of the van der Corput sequence in `base`.
fn halton(mut k: usize, base: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= base as f64;
        r += f * (k % base) as f64;
        k /= base;
    }
    r
}

fn cosmology(k: usize) -> Cosmology {
    let u = |base: usize, lo: f64, hi: f64| lo + (hi - lo) * halton(k + 1, base);
    let omega_m = u(2, 0.2, 0.4);
    Cosmology::new(CosmologyParams {
        omega_m,
        omega_lambda: 1.0 - omega_m,
        h: u(7, 0.6, 0.8),
        omega_b: 0.16 * omega_m,
        sigma8: u(3, 0.7, 0.9),
        n_s: u(5, 0.92, 1.0),
    })
    .expect("a flat ΛCDM cosmology")
}

fn main() {
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "# Δ_c of self-consistent realistic halos (diemer19, M_f/M = 1e-5, energy identity); \
         made by crates/deltac/examples/realistic_grid.rs\n\
         set,omega_m,sigma8,n_s,h,log10_mass,z,nu,omega_m_z,slope,delta_c,inside_turnaround"
    )
    .unwrap();
    // the cosmologies over the machine's cores, each its own evaluator, printed in order
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    let all: Vec<usize> = (0..TRAINING + HELD_OUT).collect();
    let ordered: Vec<String> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|t| {
                let mine: Vec<usize> = all.iter().copied().skip(t).step_by(threads).collect();
                scope.spawn(move || mine.into_iter().map(|k| (k, rows(k))).collect::<Vec<_>>())
            })
            .collect();
        let mut done: Vec<(usize, String)> = workers
            .into_iter()
            .flat_map(|w| w.join().unwrap())
            .collect();
        done.sort_by_key(|(k, _)| *k);
        done.into_iter().map(|(_, rows)| rows).collect()
    });
    for rows in ordered {
        write!(out, "{rows}").unwrap();
    }
}

/// The CSV rows of cosmology `k`.
fn rows(k: usize) -> String {
    use std::fmt::Write;
    let eval = Evaluator::new();
    let mut out = String::new();
    {
        let cosmo = cosmology(k);
        let p = cosmo.params();
        let set = if k < TRAINING { "train" } else { "test" };
        let spectrum = peaks::EisensteinHu::new(&cosmo, peaks::EhForm::Wiggles).unwrap();
        for z in REDSHIFTS {
            let growth = cosmo.growth(1.0 / (1.0 + z)).unwrap() / cosmo.growth(1.0).unwrap();
            for lm in LOG_MASSES {
                let mass = 10f64.powf(lm);
                let Ok(halo) = eval.realistic_halo(&cosmo, &HaloRequest::new(mass, z)) else {
                    continue; // no self-consistent concentration
                };
                let sigma = peaks::sigma_top_hat_mass(&spectrum, &cosmo, mass).unwrap() * growth;
                let nu = virial::DELTA_COLLAPSE / sigma;
                let slope = deltac::sigma_slope(&spectrum, &cosmo, mass).unwrap();
                writeln!(
                    out,
                    "{set},{},{},{},{},{lm},{z},{nu},{},{slope},{},{}",
                    p.omega_m,
                    p.sigma8,
                    p.n_s,
                    p.h,
                    cosmo.omega_m_at(z),
                    halo.delta_c.critical,
                    halo.inside_turnaround
                )
                .unwrap();
            }
        }
    }
    out
}
