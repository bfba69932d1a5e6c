//! Workspace cross-checks of the shell code (issue 5) against the analytic mapping
//! (`collapse::turnaround_energies`, sec:mapping_gen) where no shell crosses before the outer
//! turn-around: power law β = 1, central ratio 1.479 (just below the z_c = 0 no-crossing
//! limit ≈ 1.48, fig:d_max_v_zc), ΛCDM (0.27, 0.73), z_c = 0.
//!
//! The runs (10⁴ shells, safety 10⁻⁴, from a = 10⁻³: 4.3·10⁴ steps, 3·10⁶ while the
//! step criteria's length was the start's R₀) run by default, beside a reduced pair (10⁴
//! shells at safety 2.5·10⁻⁴ and 1.25·10⁻⁴), with tolerances from the convergence measured on
//! this grid (`deltac run`, the same profile, start and sphere; the idle 2-core machine):
//!
//! | run (no crossing, from a = 10⁻³) | steps | Δ𝒰 | Δ𝒦 | Δ𝒰^Λ | drift |
//! |---|---|---|---|---|---|
//! | N = 10⁴, c = 10⁻³ | 4.27·10³ | 1.7·10⁻³ | 1.61·10⁻² | −2.8·10⁻³ | 9.10·10⁻⁴ |
//! | N = 10⁴, c = 2.5·10⁻⁴ | 1.70·10⁴ | 1.7·10⁻⁴ | 9.9·10⁻⁴ | −7.9·10⁻⁵ | 5.70·10⁻⁵ |
//! | N = 10⁴, c = 1.25·10⁻⁴ | 3.40·10⁴ | 9.8·10⁻⁵ | 2.4·10⁻⁴ | 5.8·10⁻⁵ | 1.43·10⁻⁵ |
//! | N = 10⁴, c = 10⁻⁴ (paper) | 4.25·10⁴ | 8.9·10⁻⁵ | 1.5·10⁻⁴ | 7.4·10⁻⁵ | 9.12·10⁻⁶ |
//! | N = 5000 / 20000, c = 10⁻⁴ | | 1.6 / 0.52·10⁻⁴ | 1.3 / 1.6·10⁻⁴ | 1.8 / 0.22·10⁻⁴ | 9.12·10⁻⁶ |
//!
//! 𝒦 and the drift follow the leapfrog's c² law (×4.04 and ×4.00 per halving of c); 𝒰 and
//! 𝒰^Λ sit at the mass-binning floor of ~10⁻⁴ at N = 10⁴ from c = 2.5·10⁻⁴ on. Block
//! against global steps on the crossing case (central ratio 3, from t₀): |Δ𝒦| = 1.5·10⁻²,
//! 2.7·10⁻³, 4.1·10⁻⁴ at N = 2000, 4000, 10⁴ (c = 10⁻³) and 7.6·10⁻⁵ at the paper's
//! resolution; 𝒰 about half that.
//! These are mostly the chaotic part of the multistream core: at N = 10⁴, c = 10⁻³ global runs
//! whose c differs by 1 % differ by 1.1·10⁻³ in 𝒦, while 𝒰 − 𝒦 moves by ~10⁻⁵ (issue 13).

use collapse::TurnaroundEnergies;
use cosmo::Cosmology;
use profiles::PowerLaw;
use shellsim::{
    Estimate, Orders, ShellConfig, ShellRun, StartRule, StepScheme, simulate,
    simulate_with_estimate,
};

/// Issue 5: with 10⁴ shells the energies agree with the analytic mapping to 10⁻³ relative.
const ANALYTIC_TOL: f64 = 1e-3;
/// Issue 5: |ΔE/E| ≤ 10⁻⁵ for the no-crossing case at c = 10⁻⁴.
const ENERGY_DRIFT_TOL: f64 = 1e-5;
/// The inner sphere (units of 𝔛_c = 𝔛_ta here) of the cross-checks: the analytic mapping has
/// none, and at the default 0.01 the innermost shells of this near-limit profile just reach
/// it at t_ta (1–4 crossings at N = 10⁴); at 10⁻³ none does.
const SPHERE_FREE: f64 = 1e-3;
/// The extrapolated value must sit well inside the error band, not just at its edge:
/// |Q∞ − Q_analytic| ≤ this fraction of the estimated error (seen ≤ 0.28 over N ∈ {10³, 10⁴}
/// × c ∈ {10⁻³, 5·10⁻⁴, 3·10⁻⁴, 2·10⁻⁴, 10⁻⁴}; an order assumed wrong by one gives > 1).
const BRACKET_SHARPNESS: f64 = 0.5;

fn lcdm() -> (Cosmology, f64) {
    let cosmo = Cosmology::with_densities(0.27, 0.73).expect("ΛCDM (0.27, 0.73)");
    let seed = cosmo::seed_exact(&cosmo, 0.0).expect("seed at z_c = 0");
    (cosmo, seed)
}

fn no_crossing(n: usize, c: f64, a_start: f64) -> (ShellRun, TurnaroundEnergies) {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 1.479).expect("profile");
    let config = ShellConfig {
        start: StartRule::ScaleFactor(a_start),
        inner_radius: SPHERE_FREE,
        ..ShellConfig::with_resolution(n, c)
    };
    let run = simulate(&cosmo, &profile, seed, &config).expect("shell run");
    let analytic = collapse::turnaround_energies(&cosmo, &profile, seed).expect("analytic");
    (run, analytic)
}

/// Relative differences (𝒰, 𝒦, 𝒰^Λ) of the shell run from the analytic values.
fn differences(e: TurnaroundEnergies, a: TurnaroundEnergies) -> [f64; 3] {
    [
        e.potential / a.potential - 1.0,
        e.kinetic / a.kinetic - 1.0,
        e.lambda_potential / a.lambda_potential - 1.0,
    ]
}

#[test]
fn shells_match_the_analytic_mapping_and_converge_in_n() {
    // A late start (a = 0.05) keeps this cheap (≈ 10⁴ steps): the difference is then
    // dominated by the O(1/N) mass bins, and must shrink from N = 10³ to 10⁴.
    let (coarse, analytic) = no_crossing(1_000, 2.5e-4, 0.05);
    let (fine, _) = no_crossing(10_000, 2.5e-4, 0.05);
    assert_eq!(fine.crossings, 0);
    let dc = differences(coarse.energies, analytic);
    let df = differences(fine.energies, analytic);
    for (k, (c, f)) in dc.iter().zip(&df).enumerate() {
        assert!(f.abs() < ANALYTIC_TOL, "N = 1e4, component {k}: {df:?}");
        if k != 1 {
            // 𝒰 and 𝒰^Λ: the right-end mass-bin error ~(5/6)/N falls tenfold.
            assert!(f.abs() < 0.5 * c.abs(), "component {k}: {dc:?} → {df:?}");
        }
    }
    // The Λ and total energies of the same run are conserved to the c² law (6.5·10⁻⁷ at
    // c = 2.5·10⁻⁴ from a = 0.05 is seen; ENERGY_DRIFT_TOL holds already).
    assert!(
        fine.energy_error < ENERGY_DRIFT_TOL,
        "{:e}",
        fine.energy_error
    );
}

#[test]
fn paper_resolution_matches_the_analytic_mapping() {
    let (run, analytic) = no_crossing(10_000, 1e-4, 1e-3);
    let d = differences(run.energies, analytic);
    assert!(d.iter().all(|x| x.abs() < ANALYTIC_TOL), "{d:?}");
    assert!(
        run.energy_error < ENERGY_DRIFT_TOL,
        "{:e}",
        run.energy_error
    );
}

/// The issue-5 crossing case (β = 1, central ratio 3, ΛCDM, z_c = 0, from the paper's t₀) at
/// 10⁴ shells and safety `safety`, with global and with block steps.
fn crossing_case_both_schemes(safety: f64) -> (ShellRun, ShellRun) {
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 3.0).expect("profile");
    let run = |steps| {
        let config = ShellConfig {
            start: StartRule::Paper,
            steps,
            ..ShellConfig::with_resolution(10_000, safety)
        };
        simulate(&cosmo, &profile, seed, &config).expect("crossing run")
    };
    (run(StepScheme::Global), run(StepScheme::Block))
}

#[test]
#[ignore = "issue 5 crossing case: 3.4·10⁵ steps of 10⁴ shells, global and block steps"]
fn crossing_case_block_steps_agree_with_global_steps() {
    let (g, b) = crossing_case_both_schemes(1e-4);
    assert!(g.energy_within_tolerance() && b.energy_within_tolerance());
    let d = differences(b.energies, g.energies);
    // The run's energy tolerance (10⁻³) bounds how well either run knows its energies.
    assert!(d.iter().all(|x| x.abs() < 1e-3), "{d:?}");
}

/// The mass-binning floor of 𝒰 and 𝒰^Λ at N = 10⁴ (measured ≤ 1.8·10⁻⁴, table above),
/// with a margin of 1.7.
const BINNING_FLOOR: f64 = 3e-4;
/// The leapfrog's c² law: halving c divides the 𝒦 error and the drift by 4 (measured 4.04
/// and 4.00); a first-order error would give 2, a third-order one 8.
const SECOND_ORDER: (f64, f64) = (3.5, 4.7);

#[test]
fn reduced_resolution_converges_to_the_analytic_mapping_as_c_squared() {
    // The CI version of `paper_resolution_matches_the_analytic_mapping`: the same start and
    // shells at c = 2.5·10⁻⁴ and 1.25·10⁻⁴. 𝒰 and 𝒰^Λ are at the binning floor already; 𝒦 and the
    // drift converge as c², so their Richardson extrapolation to c → 0, (4 Δ(c/2) − Δ(c))/3,
    // must meet the analytic value to the floor, and the drift extrapolated to the paper's
    // c = 10⁻⁴ must be within issue 5's 10⁻⁵.
    let (coarse, analytic) = no_crossing(10_000, 2.5e-4, 1e-3);
    let (fine, _) = no_crossing(10_000, 1.25e-4, 1e-3);
    assert_eq!((coarse.crossings, fine.crossings), (0, 0));
    let (dc, df) = (
        differences(coarse.energies, analytic),
        differences(fine.energies, analytic),
    );
    for k in [0, 2] {
        assert!(
            dc[k].abs() < BINNING_FLOOR && df[k].abs() < BINNING_FLOOR,
            "{k}: {dc:?} {df:?}"
        );
    }
    let ratio = dc[1] / df[1];
    assert!(
        (SECOND_ORDER.0..SECOND_ORDER.1).contains(&ratio),
        "𝒦: {dc:?} → {df:?}"
    );
    let extrapolated = (4.0 * df[1] - dc[1]) / 3.0;
    assert!(
        extrapolated.abs() < BINNING_FLOOR,
        "𝒦 extrapolated: {extrapolated:e}"
    );
    let drift_ratio = coarse.energy_error / fine.energy_error;
    assert!(
        (SECOND_ORDER.0..SECOND_ORDER.1).contains(&drift_ratio),
        "drift {:e} → {:e}",
        coarse.energy_error,
        fine.energy_error
    );
    let drift_at_paper = fine.energy_error * (1e-4f64 / 1.25e-4).powi(2);
    assert!(drift_at_paper < ENERGY_DRIFT_TOL, "{drift_at_paper:e}");
}

/// Block against global steps at N = 10⁴, c = 10⁻³ on the crossing case, 𝒰^Λ: the runs' own
/// energy tolerance, 10⁻³, bounds it (measured 2·10⁻⁶).
const BLOCK_GLOBAL_TOL: f64 = 1e-3;
/// The same for 𝒰 and 𝒦 alone, which carry the chaotic part of the multistream core: global
/// runs at c from 0.98·10⁻³ to 1.02·10⁻³ span 1.1·10⁻³ in 𝒦 (c = 10⁻³ against 0.99·10⁻³
/// alone: 1.1·10⁻³), and block runs differ from global by 4·10⁻⁴ to 1.2·10⁻³ in 𝒦 with
/// the moment they switch schemes (issue 13); so about twice that spread.
const BLOCK_GLOBAL_CHAOTIC: f64 = 3e-3;
/// The same for the binding energy 𝒰 − 𝒦 + ζ𝒰^Λ that sets Δ_c (eq:cubic_gen), which the
/// chaos leaves alone: 𝒰 − 𝒦 moved by ≤ 1.6·10⁻⁵ over those global runs and by 1.3·10⁻⁵
/// between block and global.
const BLOCK_GLOBAL_BINDING: f64 = 1e-4;

#[test]
fn reduced_resolution_block_steps_agree_with_global_steps() {
    // The CI version of `crossing_case_block_steps_agree_with_global_steps` at c = 10⁻³
    // (3.3·10⁴ global, 5.2·10⁴ block steps measured). The block run must not be the global
    // run under another name, or the comparison could not fail: its step count differs.
    let (g, b) = crossing_case_both_schemes(1e-3);
    assert!(g.energy_within_tolerance() && b.energy_within_tolerance());
    assert!(
        g.crossings > 0 && b.steps != g.steps,
        "{} {}",
        g.steps,
        b.steps
    );
    let d = differences(b.energies, g.energies);
    assert!(
        d[0].abs() < BLOCK_GLOBAL_CHAOTIC && d[1].abs() < BLOCK_GLOBAL_CHAOTIC,
        "{d:?}"
    );
    assert!(d[2].abs() < BLOCK_GLOBAL_TOL, "{d:?}");
    let (cosmo, seed) = lcdm();
    let zeta = virial::zeta(&cosmo, seed).expect("ζ");
    let binding = |e: TurnaroundEnergies| e.potential - e.kinetic + zeta * e.lambda_potential;
    let db = binding(b.energies) / binding(g.energies) - 1.0;
    assert!(db.abs() < BLOCK_GLOBAL_BINDING, "binding {db:e}");
}

#[test]
fn convergence_estimate_brackets_the_true_error_without_crossings() {
    // Issue 13: where no shell crosses, the analytic mapping is the truth. For each energy the
    // truth lies inside the estimate's band around the extrapolated value, and the band is
    // sharp: the extrapolation removes most of the run's error. The CI-sized corner of the
    // grid (the full table is the `estimate` subcommand of shellsim's example).
    let (cosmo, seed) = lcdm();
    let profile = PowerLaw::new(1.0, 1.479).expect("profile");
    let analytic = collapse::turnaround_energies(&cosmo, &profile, seed).expect("analytic");
    for (n, c) in [(1_000, 1e-3), (1_000, 3e-4), (10_000, 1e-3), (10_000, 3e-4)] {
        let config = ShellConfig {
            start: StartRule::ScaleFactor(1e-3),
            inner_radius: SPHERE_FREE,
            ..ShellConfig::with_resolution(n, c)
        };
        let run = simulate_with_estimate(&cosmo, &profile, seed, &config, Orders::default())
            .expect("estimated run");
        assert_eq!(run.run.crossings, 0);
        let e = run.estimate;
        let parts: [(Estimate, f64); 3] = [
            (e.potential(), analytic.potential),
            (e.kinetic(), analytic.kinetic),
            (e.lambda_potential(), analytic.lambda_potential),
        ];
        for (k, (q, truth)) in parts.into_iter().enumerate() {
            let miss = (q.extrapolated() - truth).abs();
            assert!(
                miss <= BRACKET_SHARPNESS * q.error(),
                "N = {n}, c = {c}, component {k}: {q:?} vs analytic {truth}"
            );
            // Not vacuous: the band is no wider than a few times the run's true error (seen
            // ≤ 2.3 here; it is wider where the binning and step errors cancel in the run,
            // e.g. 16× for 𝒰^Λ at (10⁴, 2·10⁻⁴), so the grid keeps away from those c).
            assert!(
                q.error() < 4.0 * (q.value - truth).abs(),
                "N = {n}, c = {c}, component {k}: {q:?} vs analytic {truth}"
            );
        }
    }
}
