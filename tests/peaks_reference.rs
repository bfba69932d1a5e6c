//! Reference tests for `peaks`: the paper's Table tab:mf_stuff (r_*, γ, σ_0 for
//! M_f = 1e4 … 1e15 M_⊙/h, WMAP7 CAMB spectrum) and the ν solve on the grid of tab:nu_table.

use peaks::{
    EhForm, EisensteinHu, PeakRequest, PeakSolver, PowerSpectrum, SolveOptions, SpectralMoments,
    TabulatedSpectrum,
};
use profiles::InitialProfile;
use std::path::Path;
use std::sync::Arc;

/// The requirement: with the shipped CAMB table cut at k = 1000 h/Mpc every entry of
/// tab:mf_stuff is reproduced to 0.2% (measured max 0.11%, σ_0 at M_f = 1e5).
const TABLE_TOL: f64 = 2e-3;
/// Eisenstein & Hu 1998 against the table for M_f ≥ 1e8 (issue: "within about 1%"; measured
/// max 0.64%, σ_0 at 1e8).
const EH_LARGE_SCALE_TOL: f64 = 1e-2;
/// The ν solve round trip (issue 4).
const ROUND_TRIP_TOL: f64 = 1e-10;

/// tab:mf_stuff: (M_f [M_⊙/h], r_* [Mpc/h], γ, σ_0), from `data/tab_mf_stuff_paper.csv`.
fn mf_table() -> Vec<(f64, f64, f64, f64)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tab_mf_stuff_paper.csv");
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.trim().parse().unwrap()).collect();
            (v[0], v[1], v[2], v[3])
        })
        .collect()
}

fn camb() -> TabulatedSpectrum {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/pk_wmap7_camb.dat");
    TabulatedSpectrum::from_file(&path).unwrap()
}

/// Relative deviations (r_*, γ, σ_0) from tab:mf_stuff, one row per M_f.
fn deviations(spectrum: &dyn PowerSpectrum, label: &str) -> Vec<[f64; 3]> {
    let c = cosmo::Cosmology::wmap7();
    let m = SpectralMoments::new(spectrum);
    println!("tab:mf_stuff, {label}: M_f, r_* (dev), gamma (dev), sigma_0 (dev)");
    mf_table()
        .into_iter()
        .map(|(m_f, r, g, s0)| {
            let s = m.smoothed_mass(&c, m_f).unwrap();
            let d = [s.r_star / r - 1.0, s.gamma / g - 1.0, s.sigma0 / s0 - 1.0];
            println!(
                "  {m_f:.0e}  {:.6} ({:+.3}%)  {:.6} ({:+.3}%)  {:.6} ({:+.3}%)",
                s.r_star,
                100.0 * d[0],
                s.gamma,
                100.0 * d[1],
                s.sigma0,
                100.0 * d[2]
            );
            d
        })
        .collect()
}

fn column_max(d: &[[f64; 3]]) -> [f64; 3] {
    let mut m = [0.0f64; 3];
    for row in d {
        for j in 0..3 {
            m[j] = m[j].max(row[j].abs());
        }
    }
    m
}

#[test]
fn table_mf_stuff_with_camb_cut_at_k_1000() {
    let d = deviations(
        &camb().with_k_max(1000.0).unwrap(),
        "CAMB cut at k = 1000 h/Mpc",
    );
    let m = column_max(&d);
    println!(
        "  max |dev|: r_* {:.3}%, gamma {:.3}%, sigma_0 {:.3}%",
        100.0 * m[0],
        100.0 * m[1],
        100.0 * m[2]
    );
    for (row, (m_f, ..)) in d.iter().zip(mf_table()) {
        for (j, name) in ["r_*", "gamma", "sigma_0"].iter().enumerate() {
            assert!(
                row[j].abs() < TABLE_TOL,
                "M_f = {m_f:e}: {name} off by {}",
                row[j]
            );
        }
    }
}

/// Without the cut the smallest smoothing scale (M_f = 1e4, k_max R_f ≈ 2) is 2.8% off in r_*
/// and 2.3% in γ, all others agree with the cut table: evidence that the paper's integrals
/// stopped at k = 1000 h/Mpc.
#[test]
fn table_mf_stuff_uncut_differs_only_at_the_smallest_scale() {
    let cut = deviations(
        &camb().with_k_max(1000.0).unwrap(),
        "CAMB cut (for comparison)",
    );
    let uncut = deviations(&camb(), "CAMB uncut (k to 2e4 h/Mpc)");
    let m = column_max(&uncut);
    println!(
        "  max |dev| uncut: r_* {:.3}%, gamma {:.3}%, sigma_0 {:.3}%",
        100.0 * m[0],
        100.0 * m[1],
        100.0 * m[2]
    );
    assert!(
        uncut[0][0].abs() > 0.02 && uncut[0][1].abs() > 0.02,
        "{:?}",
        uncut[0]
    );
    for (u, c) in uncut.iter().zip(&cut).skip(1) {
        for j in 0..3 {
            assert!((u[j] - c[j]).abs() < 1e-6, "{u:?} vs {c:?}");
        }
    }
}

#[test]
fn table_mf_stuff_with_eisenstein_hu() {
    let c = cosmo::Cosmology::wmap7();
    let eh = EisensteinHu::new(&c, EhForm::Wiggles).unwrap();
    let d = deviations(&eh, "Eisenstein & Hu 1998 (wiggles)");
    let m = column_max(&d);
    let m8 = column_max(&d[4..]);
    println!(
        "  max |dev| EH: all M_f: r_* {:.2}%, gamma {:.2}%, sigma_0 {:.2}%; M_f >= 1e8: {:.2}%, {:.2}%, {:.2}%",
        100.0 * m[0],
        100.0 * m[1],
        100.0 * m[2],
        100.0 * m8[0],
        100.0 * m8[1],
        100.0 * m8[2]
    );
    assert!(m8.iter().all(|&v| v < EH_LARGE_SCALE_TOL), "{m8:?}");
    // ... and worse on small scales, where EH lacks CAMB's small-scale physics (10% in r_* at 1e4).
    assert!(d[0][0].abs() > EH_LARGE_SCALE_TOL);
}

/// The grid of tab:nu_table (its values are withheld from our copy of the paper): the solve
/// converges everywhere, round-trips to the seed, and ν grows with z_c at fixed M, M_f/M.
#[test]
fn nu_solve_on_the_paper_grid() {
    let spectrum = Arc::new(camb().with_k_max(1000.0).unwrap());
    let solver = PeakSolver::new(cosmo::Cosmology::wmap7(), spectrum, SolveOptions::paper());
    println!("tab:nu_table grid (paper defaults: seed fit, CPT growth, no (1+delta) factor):");
    println!("  z_c      M       M_f/M      nu          theta      central ratio");
    for &m in &[1e15, 1e13, 1e11, 1e9] {
        for &ratio in &[1e-4, 1e-5, 1e-6] {
            let mut prev_nu = f64::NEG_INFINITY;
            for &z in &[0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 10.0] {
                let s = solver.solve(&PeakRequest::with_ratio(z, m, ratio)).unwrap();
                println!(
                    "  {z:<4}  {m:.0e}  {ratio:.0e}  {:>10.6}  {:.6}  {:.4}",
                    s.nu,
                    s.theta,
                    s.profile.central_ratio()
                );
                assert!((s.implied_seed() / s.seed - 1.0).abs() < ROUND_TRIP_TOL);
                assert!(
                    s.nu > prev_nu,
                    "nu must grow with z_c: {} after {prev_nu}",
                    s.nu
                );
                prev_nu = s.nu;
            }
        }
    }
}
