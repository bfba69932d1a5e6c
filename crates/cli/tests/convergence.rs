//! Convergence estimates of shell points end to end (issue 13): the estimate columns against
//! the analytic mapping where it is the truth, `refine` stopping at its tolerance or its cap
//! and saying which, companion points shared between points and policies, the cost cap, and
//! the convergence keys' errors. (Kill/resume and sharding with companion points:
//! `kill.rs` and `resume.rs`, whose shell points carry the default estimate.)

mod common;

use common::{deltac, num, read_csv, scratch};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

type Row = HashMap<String, String>;

/// Writes `text` as run file `name` in `dir` and runs it quietly into `dir/name` with
/// `flags`: its output and its output directory.
fn launch(dir: &Path, name: &str, text: &str, flags: &[&str]) -> (std::process::Output, PathBuf) {
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join(name);
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(flags);
    (deltac(&args), out)
}

fn run(dir: &Path, name: &str, text: &str, flags: &[&str]) -> (Vec<Row>, String) {
    let flags = [&["--no-plots"], flags].concat();
    let (o, out) = launch(dir, name, text, &flags);
    let msg = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{name}: {msg}");
    (read_csv(&out.join("results.csv")), msg)
}

fn fails(dir: &Path, name: &str, text: &str, flags: &[&str]) -> String {
    let (o, out) = launch(dir, name, text, flags);
    assert!(!o.status.success(), "{name} must fail");
    assert!(!out.join("results.csv").exists(), "{name}: results written");
    String::from_utf8(o.stderr).unwrap()
}

/// A power law of central ratio 1.3, below the no-crossing limit (1.4795 at z_c = 0): the
/// shell code (from the early start, a = 10⁻³) has the analytic mapping as its exact answer.
const NO_CROSSING: &str = "[cosmology]\npreset = \"wmap7\"\n[collapse]\nz_c = [0, 1]\n\
    method = [\"analytic\", \"shells\"]\n[initial]\nprofile = \"power-law\"\nbeta = 1\n\
    central_ratio = 1.3\n[final]\nprofile = \"nfw\"\nconcentration = 4\n";

#[test]
fn estimates_bracket_the_analytic_truth_without_crossings() {
    let dir = scratch("conv-truth");
    let text = format!("{NO_CROSSING}[shells]\ncount = [400, 1600]\nsafety = [1e-2, 3e-3]\n");
    let (rows, _) = run(&dir, "truth", &text, &[]);
    let truth: HashMap<String, f64> = rows
        .iter()
        .filter(|r| r["method"] == "analytic")
        .map(|r| (r["z_c"].clone(), num(r, "delta_c")))
        .collect();
    let shells: Vec<&Row> = rows.iter().filter(|r| r["method"] == "shells").collect();
    assert_eq!(shells.len(), 2 * 2 * 2, "z_c × count × safety");
    for r in rows.iter().filter(|r| r["method"] == "analytic") {
        // no shell code ran: no estimate
        assert_eq!(r["delta_c_error"], "", "{r:?}");
        assert_eq!(r["converged"], "", "{r:?}");
    }
    for r in shells {
        let what = format!(
            "z_c {} N {} c {}",
            r["z_c"], r["shell_count"], r["safety_dyn"]
        );
        let exact = truth[&r["z_c"]];
        let (dc, err) = (num(r, "delta_c"), num(r, "delta_c_error"));
        let extrapolated = num(r, "delta_c_extrapolated");
        // The true error of the run is 0.04–0.9 here (1e-3 to 3 %); the Richardson value is
        // within 5 % of the estimated error of the truth (measured: within 2 %), so the
        // estimate brackets the true error |Δ_c − Δ_exact| between 0.95 and 1.05 of itself.
        assert!(
            (extrapolated - exact).abs() <= 0.05 * err,
            "{what}: Δ_c {dc}, exact {exact}, extrapolated {extrapolated}, error {err}"
        );
        assert!(
            (dc - exact).abs() > 10.0 * (extrapolated - exact).abs(),
            "{what}"
        );
        // the parts add up to the total, and the binning error shrinks as 1/N
        let (e_n, e_c) = (
            num(r, "delta_c_error_shells"),
            num(r, "delta_c_error_safety"),
        );
        assert_eq!(err, e_n.abs() + e_c.abs(), "{what}");
        assert_eq!(extrapolated, dc - e_n - e_c, "{what}");
        assert_eq!(
            r["converged"],
            if err / extrapolated <= 1e-3 {
                "yes"
            } else {
                "no"
            }
        );
        assert_eq!(r["convergence"], "estimate");
        assert!(num(r, "radius_ratio_error") > 0.0 && num(r, "u_ta_error") > 0.0);
    }
}

#[test]
fn estimates_predict_a_finer_run_after_crossings() {
    // Central ratio 3 (the paper's crossing run, App. C): shells cross from the start, 𝒰_ta
    // and 𝒦_ta scatter by percents, their difference (which fixes Δ_c) converges. The
    // estimate of the run at (1600, 10⁻³) against the run at 4× both resolutions (6400,
    // 2.5·10⁻⁴): measured 0.0659 against a change of 0.0635 (β = 1) and 0.1408 against 0.0835
    // (β = 2), i.e. the estimate brackets the change and is within 2× of it.
    let dir = scratch("conv-crossing");
    let text = "[cosmology]\npreset = \"wmap7\"\n[collapse]\nmethod = \"shells\"\n\
        [initial]\nprofile = \"power-law\"\nbeta = [1, 2]\ncentral_ratio = 3\n\
        [final]\nprofile = \"nfw\"\nconcentration = 4\n[shells]\ncount = [1600, 6400]\n\
        safety = [1e-3, 2.5e-4]\n[sweep]\nzip = [[\"shells.count\", \"shells.safety\"]]\n";
    let (rows, _) = run(&dir, "crossing", text, &[]);
    for beta in ["1.0", "2.0"] {
        let at = |n: &str| {
            rows.iter()
                .find(|r| r["beta"] == beta && r["shell_count"] == n)
                .expect("point")
        };
        let (coarse, fine) = (at("1600"), at("6400"));
        assert_eq!(coarse["shell_start"], "bounce");
        assert!(num(coarse, "crossings") > 1e5, "{coarse:?}");
        let change = (num(coarse, "delta_c") - num(fine, "delta_c")).abs();
        let err = num(coarse, "delta_c_error");
        assert!(
            change <= 1.25 * err && err <= 2.0 * change,
            "β = {beta}: error estimate {err}, change to 4× the resolution {change}"
        );
        // the finer run's own estimate is smaller by about the resolution ratio
        assert!(num(fine, "delta_c_error") < 0.5 * err, "β = {beta}");
    }
}

#[test]
fn companions_are_shared_between_points_and_policies() {
    let dir = scratch("conv-share");
    let text = |policy: &str| {
        format!(
            "{}[shells]\ncount = [200, 400]\nsafety = 1e-2\nconvergence = \"{policy}\"\n",
            NO_CROSSING.replace("z_c = [0, 1]", "z_c = 0")
        )
    };
    // `off` first: the two points only, no estimate
    let (rows, msg) = run(&dir, "share", &text("off"), &[]);
    assert_eq!(common::evaluated(&msg), 3, "{msg}"); // one analytic, two shell points
    assert!(
        rows.iter().all(|r| r["delta_c_error"].is_empty()),
        "{rows:?}"
    );
    assert!(
        rows.iter()
            .all(|r| r["method"] == "analytic" || r["convergence"] == "off")
    );
    // `estimate` in the same directory reuses both points and runs only the companions:
    // (100, 10⁻²) and (100, 2·10⁻²) for N = 200; for N = 400 (200, 2·10⁻²) and (200, 10⁻²),
    // which is the point N = 200 itself.
    let (rows, msg) = run(&dir, "share", &text("estimate"), &[]);
    assert!(
        msg.contains("(0 evaluated, with 3 companion run(s)"),
        "{msg}"
    );
    assert_eq!(common::stored_points(&dir.join("share")), 3 + 3);
    assert_eq!(rows.len(), 3, "results hold the sweep's points only");
    for r in rows.iter().filter(|r| r["method"] == "shells") {
        assert!(num(r, "delta_c_error") > 0.0, "{r:?}");
        assert_eq!(r["tolerance"], "0.001");
    }
}

#[test]
fn refine_stops_at_its_tolerance_or_its_cap_and_says_which() {
    let dir = scratch("conv-refine");
    let text = |extra: &str| {
        format!(
            "{}[shells]\ncount = 200\nsafety = 1e-2\nconvergence = \"refine\"\n{extra}",
            NO_CROSSING
                .replace("z_c = [0, 1]", "z_c = 0")
                .replace("[\"analytic\", \"shells\"]", "\"shells\"")
        )
    };
    // At (200, 10⁻²) the step error (≈ 0.74) dominates the binning error (≈ 0.2; see
    // estimates_bracket_the_analytic_truth_without_crossings at 400 shells).
    let (rows, _) = run(&dir, "tol", &text("tolerance = 0.01\n"), &[]);
    let r = &rows[0];
    assert_eq!(r["refine_stop"], "tolerance", "{r:?}");
    assert_eq!(r["converged"], "yes");
    assert!(num(r, "delta_c_error") / num(r, "delta_c_extrapolated") <= 0.01);
    // the refinement halved the step first
    assert!(num(r, "shell_safety") < 1e-2, "{r:?}");
    assert_eq!(
        r["shell_count"], "200",
        "the input is the starting resolution"
    );
    let (rows, _) = run(&dir, "safety", &text("min_safety = 1e-2\n"), &[]);
    let r = &rows[0];
    assert_eq!(r["refine_stop"], "min_safety", "{r:?}");
    assert_eq!(
        (r["shells"].as_str(), num(r, "shell_safety")),
        ("200", 1e-2)
    );
    assert_eq!(r["converged"], "no");
    let (rows, _) = run(
        &dir,
        "shells",
        &text("max_shells = 200\nmin_safety = 1e-3\n"),
        &[],
    );
    let r = &rows[0];
    assert_eq!(r["refine_stop"], "max_shells", "{r:?}");
    assert_eq!(r["shells"], "200");
    assert!(
        num(r, "shell_safety") < 1e-2,
        "the step was refined until the shells dominated"
    );
    assert!(num(r, "delta_c_error_shells").abs() > num(r, "delta_c_error_safety").abs());
    // A tolerance no resolution reaches under caps far away (10⁵ shells, safety 10⁻⁵) is
    // bounded by the cost cap: the refinement stops where its next round would pass
    // --max-cost (issue 21), and says so.
    let (rows, _) = run(
        &dir,
        "cost",
        &text(
            "tolerance = 1e-9
",
        ),
        &["--max-cost", "2"],
    );
    let r = &rows[0];
    assert_eq!(r["refine_stop"], "max_cost", "{r:?}");
    assert_eq!(r["converged"], "no");
}

#[test]
fn a_run_above_its_cost_cap_is_refused_before_it_starts() {
    let dir = scratch("conv-cap");
    // 3.6·10³ steps of 4000 shells a run (about 0.02 s, from the early start), two z_c with
    // their companions
    let text = format!("{NO_CROSSING}[shells]\ncount = 4000\nsafety = 1e-3\n");
    let msg = fails(&dir, "cap", &text, &["--max-cost", "0.01"]);
    assert!(
        msg.contains("estimated cost") && msg.contains("above the cap of 0.01 s"),
        "{msg}"
    );
    assert!(msg.contains("raise it with --max-cost"), "{msg}");
    assert!(
        !dir.join("cap/points").exists()
            || std::fs::read_dir(dir.join("cap/points")).unwrap().count() == 0,
        "no point ran"
    );
    run(&dir, "cap", &text, &["--max-cost", "1000"]);
}

#[test]
fn convergence_keys_are_checked() {
    let dir = scratch("conv-keys");
    let base = format!("{NO_CROSSING}[shells]\ncount = 400\n");
    for (extra, want) in [
        (
            "tolerance = 0\n",
            "shells.tolerance = 0: allowed 0 < tolerance < 1",
        ),
        (
            "convergence = \"refine\"\nmax_shells = 100\n",
            "shells.max_shells = 100: allowed max_shells ≥ shells.count = 400",
        ),
        (
            "convergence = \"refine\"\nmin_safety = 1\n",
            "shells.min_safety = 1: allowed min_safety ≤ shells.safety_dyn = 0.0001",
        ),
        (
            "convergence = \"often\"\n",
            "key `shells.convergence` = \"often\"",
        ),
        (
            "tolerance = [1e-3, 1e-2]\n",
            "key `shells.tolerance` = [1e-3, 1e-2]",
        ),
    ] {
        let msg = fails(&dir, "keys", &format!("{base}{extra}"), &[]);
        assert!(msg.contains(want), "{extra}: {msg}");
        assert_eq!(msg.lines().count(), 1, "{msg}");
    }
    let turnaround = NO_CROSSING
        .replace("z_c = [0, 1]", "z_c = 0\nstage = \"turnaround\"")
        .replace("[final]\nprofile = \"nfw\"\nconcentration = 4\n", "");
    let msg = fails(
        &dir,
        "keys",
        &format!("{turnaround}[shells]\nconvergence = \"refine\"\n"),
        &[],
    );
    assert!(msg.contains("needs collapse.stage = \"virial\""), "{msg}");
}

/// Past shell crossing the energy identity is the exact truth (`delta_c_identity`), and Δ_c
/// depends on the turn-around state only through B, so a shell point's error splits exactly
/// (issue 19): the mass bins' part Δ_c(B₀) − Δ_c(identity), with B₀ the shells' own starting
/// energy, and the time integration's part Δ_c − Δ_c(B₀). Measured on 16 crossing power laws
/// (β ∈ {1, 3} × central ratio ∈ {2, 3, 5, 10} × z_c ∈ {0, 1}, N = 10³, block steps,
/// c = 10⁻³): the shells part is 0.55–2.30/N of Δ_c, positive (the same ×N at N = 4·10³ to
/// 1 %, docs/performance.md); the step part is 3.0–3.3 times the run's energy error (Δ_c ∝ B³
/// where ζ = 0, a little more with Λ). Asserted: the parts add up to the true error, the
/// extrapolated value is the identity's, the shells part within (0.3, 3)/N, the step part
/// within 3.5× the energy error.
#[test]
fn the_error_of_a_shell_point_splits_exactly_past_shell_crossing() {
    let dir = scratch("conv-identity");
    let text = "[cosmology]\npreset = \"wmap7\"\n[collapse]\nz_c = [0, 1]\nmethod = \"shells\"\n\
        [initial]\nprofile = \"power-law\"\nbeta = [1, 3]\ncentral_ratio = [2, 3, 5, 10]\n\
        [final]\nprofile = \"nfw\"\nconcentration = 4\n[shells]\ncount = 1000\n\
        safety = 1e-3\nsteps = \"block\"\n";
    let (rows, _) = run(&dir, "identity", text, &[]);
    assert_eq!(rows.len(), 16);
    for r in &rows {
        let at = format!(
            "β {}, ratio {}, z_c {}",
            r["beta"], r["central_ratio"], r["z_c"]
        );
        let (dc, exact) = (num(r, "delta_c"), num(r, "delta_c_identity"));
        let (shells, step) = (
            num(r, "delta_c_error_shells"),
            num(r, "delta_c_error_safety"),
        );
        assert!(
            ((shells + step) - (dc - exact)).abs() <= 1e-12 * dc,
            "{at}: parts {shells:e} + {step:e} against the true error {:e}",
            dc - exact
        );
        assert_eq!(num(r, "delta_c_extrapolated"), exact, "{at}");
        let per_n = shells / dc * 1000.0;
        assert!((0.3..3.0).contains(&per_n), "{at}: shells part {per_n}/N");
        let drift = step.abs() / dc / num(r, "energy_error");
        assert!(drift <= 3.5, "{at}: step part {drift} × the energy error");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
