//! The kill -9 harness: a run killed while its points are running, at pseudo-random points
//! of its progress (a fixed seed, so a failure reproduces), then run to the end, gives the
//! bytes of an uninterrupted run, and leaves no lock, temporary or incomplete-results marker
//! behind. Each kill waits on the store (a count of whole rows in it), never on a clock,
//! and the harness fails unless every kill left some points done and some still to do.

mod common;

use common::scratch;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// 24 points, all through the shell code (`method = "shells"`), on one thread so that they finish one at a time, each taking far longer than
/// the store is polled.
const RUN: &str = "[collapse]\nz_c = [0, 0.5, 1, 2, 3, 4]\nmethod = \"shells\"\n[initial]\nprofile = \"power-law\"\n\
    beta = [1, 3]\ncentral_ratio = [2.5, 3]\n[final]\nprofile = \"nfw\"\nconcentration = 4\n\
    [shells]\ncount = 400\nsafety = 1e-3\n[output]\nplots = true\n";

/// The stored points of [`RUN`]: each of its 24 points and its two convergence companions
/// (`convergence = "estimate"`, the default) are a row each.
const POINTS: usize = 3 * 24;

/// Kills per test: each advances the store by a point or two, so eight leave room to
/// spare.
const TRIALS: u64 = 8;

/// How often the store is looked at while waiting for the next kill.
const POLL: Duration = Duration::from_millis(1);

/// Seed of the kill moments.
const SEED: u64 = 0x9e37_79b9_7f4a_7c15;

fn command(file: &Path, out: &Path) -> Command {
    let mut c = common::command();
    c.args([
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::null());
    c
}

/// The results set, whole, with the output directory's name taken out (results.json records
/// it).
fn results(out: &Path) -> Vec<Vec<u8>> {
    let dir = out.to_str().unwrap();
    let mut files: Vec<Vec<u8>> = ["results.csv", "results.json", "small.svg"]
        .iter()
        .map(|f| {
            let text = String::from_utf8(common::read_bytes(&out.join(f))).unwrap();
            text.replace(dir, "OUT").into_bytes()
        })
        .collect();
    files.push(common::read_bytes(&out.join("results.parquet")));
    files
}

/// Every file under `dir` whose name marks it as a leftover.
fn leftovers(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for sub in [dir.to_path_buf(), dir.join("points")] {
        for e in std::fs::read_dir(&sub).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            if name.contains(".tmp.") || name == ".lock" || name == "results.incomplete" {
                found.push(name);
            }
        }
    }
    found
}

/// Points with a whole row in the store of `out` (a row torn by the kill is not one).
fn points_done(out: &Path) -> usize {
    common::stored_points(out)
}

#[test]
fn runs_killed_while_points_run_resume_to_the_same_bytes() {
    let dir = scratch("kill");
    let file = dir.join("small.toml");
    std::fs::write(&file, RUN).unwrap();
    let reference = dir.join("reference");
    assert!(command(&file, &reference).status().unwrap().success());
    assert_eq!(points_done(&reference), POINTS);
    let want = results(&reference);
    let out = dir.join("killed");
    let mut state = SEED;
    for trial in 0..TRIALS {
        let before = points_done(&out);
        assert!(
            before + 1 < POINTS,
            "kill {trial}: {before} of {POINTS} points done, no room left for a kill mid-run"
        );
        // 64-bit LCG (Knuth's MMIX constants): kill once 1 or 2 more points are stored
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let target = (before + 1 + (state >> 63) as usize).min(POINTS - 1);
        let mut child = command(&file, &out).spawn().unwrap();
        while points_done(&out) < target {
            assert!(
                child.try_wait().unwrap().is_none(),
                "kill {trial}: the run ended before {target} points were done"
            );
            std::thread::sleep(POLL);
        }
        let _ = child.kill(); // SIGKILL on Unix
        child.wait().unwrap();
        let after = points_done(&out);
        assert!(
            before < after && after < POINTS,
            "kill {trial} did not land while points ran: {before} → {after} of {POINTS} done"
        );
    }
    let status = command(&file, &out).status().unwrap();
    assert!(status.success(), "the run after the kills completes");
    assert_eq!(
        results(&out),
        want,
        "killed-then-resumed equals uninterrupted"
    );
    assert_eq!(leftovers(&out), Vec::<String>::new());
    // the killed runs' segments were merged into one by the complete run
    let segments = std::fs::read_dir(out.join("points")).unwrap().count();
    assert_eq!(segments, 1, "one segment after the complete run");
}
