//! The kill -9 harness: a run killed at pseudo-random moments (a fixed seed, so a failure
//! reproduces), then run to the end, gives the bytes of an uninterrupted run, and leaves no
//! lock, temporary or incomplete-results marker behind.

mod common;

use common::scratch;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// Twelve points, half through the shell code (central ratio 2.5 is beyond the analytic
/// limit), so that a kill lands during evaluation, point writes and the results.
const RUN: &str = "[collapse]\nz_c = [0, 1, 2]\n[initial]\nprofile = \"power-law\"\n\
    beta = [1, 3]\ncentral_ratio = [1.3, 2.5]\n[final]\nprofile = \"nfw\"\nconcentration = 4\n\
    [shells]\ncount = 200\nsafety = 3e-3\n[output]\nplots = true\n";

/// Kills per test: enough to land in each phase of a run at this size, few enough for CI.
const TRIALS: u64 = 8;

/// Seed of the kill moments.
const SEED: u64 = 0x9e37_79b9_7f4a_7c15;

fn command(file: &Path, out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_deltac"));
    c.args([
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::null());
    c
}

/// The results set with the output directory's name taken out (results.json records it),
/// without the wall-time column.
fn results(out: &Path) -> Vec<Vec<u8>> {
    let dir = out.to_str().unwrap();
    ["results.csv", "results.json", "small.svg"]
        .iter()
        .map(|f| {
            let text = String::from_utf8(common::without_seconds(&out.join(f))).unwrap();
            text.replace(dir, "OUT").into_bytes()
        })
        .collect()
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

#[test]
fn runs_killed_at_random_moments_resume_to_the_same_bytes() {
    let dir = scratch("kill");
    let file = dir.join("small.toml");
    std::fs::write(&file, RUN).unwrap();
    let reference = dir.join("reference");
    let t0 = Instant::now();
    assert!(command(&file, &reference).status().unwrap().success());
    let full = t0.elapsed();
    let want = results(&reference);
    let out = dir.join("killed");
    let mut state = SEED;
    for _ in 0..TRIALS {
        // 64-bit LCG (Knuth's MMIX constants): the kill moment in [0, 1.2 × a full run)
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let fraction = (state >> 11) as f64 / (1u64 << 53) as f64;
        let mut child = command(&file, &out).spawn().unwrap();
        std::thread::sleep(full.mul_f64(1.2 * fraction));
        let _ = child.kill(); // SIGKILL on Unix
        child.wait().unwrap();
    }
    let status = command(&file, &out).status().unwrap();
    assert!(status.success(), "the run after the kills completes");
    assert_eq!(
        results(&out),
        want,
        "killed-then-resumed equals uninterrupted"
    );
    assert_eq!(leftovers(&out), Vec::<String>::new());
}
