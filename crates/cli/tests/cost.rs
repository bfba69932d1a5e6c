//! The cost estimate end to end (issue 13): a run prints it before it starts, the paper's
//! figure at the paper's resolution passes the default cap, and a block-step run that really
//! does more work than one under its cap is refused before any point runs. Nothing here
//! measures time: the estimate is a fit of fixed coefficients, and work is counted.

mod common;

use common::{deltac, num, read_csv, scratch};
use std::io::{BufRead, BufReader};
use std::process::Stdio;

/// fig_results_realistic at the paper's resolution (10⁴ shells, safety 10⁻⁴, block steps):
/// its 60 points and 120 convergence companions are 180 shell runs, and the run prints their
/// estimate before it starts (docs/performance.md compares the estimate with measured
/// runs). The estimate is below the default cap (1 h), so the run starts. Killed once the
/// estimate is out.
#[test]
fn the_paper_resolution_figure_prints_its_estimate_and_passes_the_default_cap() {
    let dir = scratch("estimate-printed");
    let runs = common::runs_dir();
    let text = std::fs::read_to_string(runs.join("fig_results_realistic.toml"))
        .unwrap()
        .replace("count = 2000", "count = 10000")
        .replace("safety = 1e-3", "safety = 1e-4")
        .replace(
            "\"../data/",
            &format!("\"{}/", runs.join("../data").to_str().unwrap()),
        );
    assert!(text.contains("count = 10000") && text.contains("safety = 1e-4"));
    let file = dir.join("paper.toml");
    std::fs::write(&file, text).unwrap();
    let mut child = common::command()
        .args(["run", file.to_str().unwrap(), "--out"])
        .arg(dir.join("out"))
        .args(["--no-plots", "--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    child.kill().unwrap();
    child.wait().unwrap();
    // "…: 180 shell run(s), estimated 10 min of CPU time (about 10 min on 1 thread(s))"
    assert!(first.contains("180 shell run(s), estimated "), "{first}");
    let minutes: f64 = first
        .split("estimated ")
        .nth(1)
        .and_then(|rest| rest.split_once(" min of CPU time"))
        .and_then(|(m, _)| m.parse().ok())
        .unwrap_or_else(|| panic!("{first}"));
    let default_cap_minutes = 60.0;
    assert!(
        minutes > 0.0 && minutes < default_cap_minutes,
        "estimated {minutes} min: {first}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A block-step run of a power law of central ratio 20 (N = 1000, c = 10⁻³, from t₀) is
/// estimated at about 1.2 CPU s, one of central ratio 3 at about 0.04 s (the block fit of
/// `shellsim::cost`), so a cap of 0.5 s refuses the first before any point runs and lets the
/// second through. Run anyway, the refused one really does more work: more block events and
/// more crossings (counts, so the check holds on any machine).
#[test]
fn a_block_run_above_its_cap_is_refused_and_really_does_more_work() {
    let dir = scratch("cost-cap-block");
    let run = |ratio: &str, cap: &str| {
        let text = format!(
            "[cosmology]\npreset = \"wmap7\"\n[collapse]\nz_c = 0\nmethod = \"shells\"\n\
            [initial]\nprofile = \"power-law\"\nbeta = 1\ncentral_ratio = {ratio}\n[final]\n\
            profile = \"nfw\"\nconcentration = 4\n[shells]\ncount = 1000\nsafety = 1e-3\n\
            steps = \"block\"\nconvergence = \"off\"\n"
        );
        let file = dir.join(format!("cap-{ratio}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("cap-{ratio}"));
        let o = deltac(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--no-plots",
            "--max-cost",
            cap,
        ]);
        (o, out)
    };
    let (refused, out) = run("20", "0.5");
    let msg = String::from_utf8(refused.stderr).unwrap();
    assert!(!refused.status.success(), "{msg}");
    assert!(
        msg.contains("estimated cost") && msg.contains("above the cap of 0.5 s"),
        "{msg}"
    );
    assert!(!out.join("results.csv").exists(), "no point ran");
    let work = |(o, out): (std::process::Output, std::path::PathBuf)| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let rows = read_csv(&out.join("results.csv"));
        assert_eq!(rows.len(), 1);
        (num(&rows[0], "steps"), num(&rows[0], "crossings"))
    };
    let (cheap_steps, cheap_crossings) = work(run("3", "0.5"));
    let (steps, crossings) = work(run("20", "10"));
    assert!(
        steps > cheap_steps && crossings > cheap_crossings,
        "central ratio 20: {steps} events, {crossings} crossings; central ratio 3 (under the \
         cap): {cheap_steps} events, {cheap_crossings} crossings"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
