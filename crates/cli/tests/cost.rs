//! The cost estimate end to end (issue 13): a run prints it before it starts, the paper's
//! figure at the paper's resolution passes the default cap, and a block-step run that really
//! costs more than its cap is refused before any point runs.

mod common;

use common::{deltac, num, read_csv, scratch};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

/// fig_results_realistic at the paper's resolution (10⁴ shells, safety 10⁻⁴, block steps):
/// measured at 354 CPU s for its 60 points and 120 companions (the runs' `seconds`; 179 s
/// wall within `reproduce --paper-resolution` on the idle 2-core development machine). The run prints its estimate first; the
/// estimate is within the cost fit's 1.5× of the measurement, so the default cap (1 h) lets it
/// start. Killed once the estimate is out.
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
    let mut child = Command::new(env!("CARGO_BIN_EXE_deltac"))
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
    let measured = 354.2 / 60.0;
    assert!(
        (measured / 1.5..measured * 1.5).contains(&minutes),
        "estimated {minutes} min, measured {measured:.1} min: {first}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A block-step run of a power law of central ratio 20 (N = 1000, c = 10⁻³, from t₀):
/// estimated at 1.2 s and measured at 1.2 CPU s on the development machine, so a cap of
/// 0.5 s refuses it; run anyway, its own `seconds` confirm that it costs more than that cap.
#[test]
fn a_block_run_above_its_cap_is_refused_and_really_costs_more() {
    let dir = scratch("cost-cap-block");
    let text = "[cosmology]\npreset = \"wmap7\"\n[collapse]\nz_c = 0\nmethod = \"shells\"\n\
        [initial]\nprofile = \"power-law\"\nbeta = 1\ncentral_ratio = 20\n[final]\n\
        profile = \"nfw\"\nconcentration = 4\n[shells]\ncount = 1000\nsafety = 1e-3\n\
        steps = \"block\"\nconvergence = \"off\"\n";
    let file = dir.join("cap.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("cap");
    let run = |cap: &str| {
        deltac(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--no-plots",
            "--max-cost",
            cap,
        ])
    };
    let refused = run("0.5");
    let msg = String::from_utf8(refused.stderr).unwrap();
    assert!(!refused.status.success(), "{msg}");
    assert!(
        msg.contains("estimated cost") && msg.contains("above the cap of 0.5 s"),
        "{msg}"
    );
    assert!(!out.join("results.csv").exists(), "no point ran");
    let ran = run("10");
    assert!(
        ran.status.success(),
        "{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    let rows = read_csv(&out.join("results.csv"));
    assert_eq!(rows.len(), 1);
    let seconds = num(&rows[0], "seconds");
    assert!(
        seconds > 0.5,
        "the run took {seconds} s, below the cap it was refused at"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
