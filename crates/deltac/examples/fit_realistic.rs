//! Fits the realistic-halo formula of `deltac::fit` to `data/realistic_delta_c_grid.csv`
//! (made by the `realistic_grid` example): least squares for ln Δ_c on the terms of
//! `deltac::fit_terms`, by nalgebra's SVD, over the training cosmologies' halos inside their
//! turn-around radius. Prints the coefficients and the ranges as Rust (for `fit.rs`), the
//! residuals on the training and the held-out cosmologies, and writes every halo's residual
//! to `data/realistic_fit_residuals.csv`.
//!
//!     cargo run --release -p deltac --example fit_realistic

use std::collections::HashMap;

use deltac::{FIT_TERMS, fit_terms};
use nalgebra::{DMatrix, DVector};

/// One halo of the grid.
struct Halo {
    training: bool,
    row: HashMap<String, String>,
    nu: f64,
    omega_m_z: f64,
    slope: f64,
    n_s: f64,
    delta_c: f64,
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("data/realistic_delta_c_grid.csv"))
        .expect("data/realistic_delta_c_grid.csv (run the realistic_grid example)");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let halos: Vec<Halo> = lines
        .map(|l| {
            header
                .iter()
                .map(|h| h.to_string())
                .zip(l.split(',').map(str::to_string))
        })
        .map(|cells| cells.collect::<HashMap<_, _>>())
        .filter(|row| row["inside_turnaround"] == "true")
        .map(|row| {
            let num = |k: &str| row[k].parse::<f64>().expect("a number");
            Halo {
                training: row["set"] == "train",
                nu: num("nu"),
                omega_m_z: num("omega_m_z"),
                slope: num("slope"),
                n_s: num("n_s"),
                delta_c: num("delta_c"),
                row,
            }
        })
        .collect();
    let training: Vec<&Halo> = halos.iter().filter(|h| h.training).collect();
    let design = DMatrix::from_fn(training.len(), FIT_TERMS, |r, c| {
        let h = training[r];
        fit_terms(h.nu, h.omega_m_z, h.slope, h.n_s)[c]
    });
    let target = DVector::from_iterator(training.len(), training.iter().map(|h| h.delta_c.ln()));
    let coefficients = design
        .svd(true, true)
        .solve(&target, 1e-14)
        .expect("the least-squares solve");
    println!("pub const FIT_COEFFICIENTS: [f64; FIT_TERMS] = [");
    for a in coefficients.iter() {
        println!("    {a:e},");
    }
    println!("];");
    let range = |f: fn(&Halo) -> f64| {
        training
            .iter()
            .map(|h| f(h))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    println!("nu: {:?}", range(|h| h.nu));
    println!("omega_m_z: {:?}", range(|h| h.omega_m_z));
    println!("slope: {:?}", range(|h| h.slope));
    let mut out = String::from(
        "# residuals of the realistic-halo fit (deltac::fit), made by \
         crates/deltac/examples/fit_realistic.rs\nset,omega_m,sigma8,n_s,h,log10_mass,z,nu,\
         delta_c,fitted,relative_residual\n",
    );
    for set in [true, false] {
        let mut residuals = Vec::new();
        for h in halos.iter().filter(|h| h.training == set) {
            let terms = fit_terms(h.nu, h.omega_m_z, h.slope, h.n_s);
            let fitted = terms
                .iter()
                .zip(coefficients.iter())
                .map(|(t, a)| t * a)
                .sum::<f64>()
                .exp();
            let r = fitted / h.delta_c - 1.0;
            residuals.push(r);
            let cell = |k: &str| h.row[k].as_str();
            out += &format!(
                "{},{},{},{},{},{},{},{},{},{fitted},{r}\n",
                cell("set"),
                cell("omega_m"),
                cell("sigma8"),
                cell("n_s"),
                cell("h"),
                cell("log10_mass"),
                cell("z"),
                h.nu,
                h.delta_c
            );
        }
        let max = residuals.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt();
        let mut sorted: Vec<f64> = residuals.iter().map(|r| r.abs()).collect();
        sorted.sort_by(f64::total_cmp);
        let p95 = sorted[(0.95 * sorted.len() as f64) as usize];
        let name = if set { "training" } else { "held out" };
        let above = residuals.iter().filter(|r| r.abs() > 0.005).count();
        println!(
            "{name}: {} halos, max |residual| {max:.4}, 95 % below {p95:.4}, rms {rms:.4}, \
             {above} above 0.5 %",
            residuals.len()
        );
    }
    std::fs::write(root.join("data/realistic_fit_residuals.csv"), out).expect("residuals written");
}
