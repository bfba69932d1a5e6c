//! Shared helpers of the end-to-end tests: run the `deltac` binary, read its CSV output.

#![allow(dead_code)] // each test binary uses a subset

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Shell count the tests pass with `--shells-count` (the run files' values are for
/// `deltac reproduce`; the physics of the shell code is tested in its own crate).
pub const TEST_SHELLS: &str = "300";
/// Safety factor floor the tests pass with `--shells-safety`.
pub const TEST_SAFETY: &str = "3e-3";

/// The repository's runs/ directory.
pub fn runs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../runs")
}

/// A fresh, empty scratch directory for test `name`.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("deltac-e2e-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Run `deltac` with `args`.
pub fn deltac(args: &[&str]) -> Output {
    command().args(args).output().expect("deltac runs")
}

/// The `deltac` binary, its cost calibration pinned to the development machine's
/// (`DELTAC_CALIBRATION=1`): what a cost cap refuses is then a count, the same on every
/// machine.
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_deltac"));
    c.env("DELTAC_CALIBRATION", "1");
    c
}

/// Run `deltac run runs/NAME.toml` into `out` with the test shell settings; panics on failure.
pub fn run_file(name: &str, out: &Path) {
    let file = runs_dir().join(format!("{name}.toml"));
    let o = deltac(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--shells-count",
        TEST_SHELLS,
        "--shells-safety",
        TEST_SAFETY,
    ]);
    assert!(
        o.status.success(),
        "deltac run {name} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The rows of a CSV file as column → text maps.
pub fn read_csv(path: &Path) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).expect("csv opens");
    let header: Vec<String> = r
        .headers()
        .expect("header")
        .iter()
        .map(str::to_string)
        .collect();
    r.records()
        .map(|rec| {
            let rec = rec.expect("row");
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(str::to_string))
                .collect()
        })
        .collect()
}

/// Column `col` of `row` as a number.
pub fn num(row: &HashMap<String, String>, col: &str) -> f64 {
    row.get(col)
        .unwrap_or_else(|| panic!("no column {col}"))
        .parse()
        .unwrap_or_else(|_| panic!("column {col} = {:?} is not a number", row[col]))
}

/// Run runs/NAME.toml and return its results.csv rows, checking that results.json, the
/// resolved.toml and (unless a table) the PNG and SVG figure exist.
pub fn run_and_read(name: &str) -> Vec<HashMap<String, String>> {
    let out = scratch(name);
    run_file(name, &out);
    for f in ["results.json", "resolved.toml"] {
        assert!(out.join(f).is_file(), "{name}: {f} missing");
    }
    if name.starts_with("tab_") {
        assert!(
            out.join(format!("{name}.csv")).is_file(),
            "{name}: table csv missing"
        );
    } else {
        let png = std::fs::read(out.join(format!("{name}.png"))).expect("png written");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}: not a PNG");
        let svg = std::fs::read_to_string(out.join(format!("{name}.svg"))).expect("svg written");
        assert!(svg.contains("<svg"), "{name}: not an SVG");
    }
    read_csv(&out.join("results.csv"))
}

/// The whole bytes of a results file: they depend on the physics only (no wall time, issue
/// 21), so two evaluations of the same points give the same bytes.
pub fn read_bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The number of points and companion points a `deltac run` says it evaluated, from its
/// summary line "… (N evaluated[, with M companion run(s)] in …".
pub fn evaluated(msg: &str) -> usize {
    let after = |pat: &str| -> usize {
        msg.split(pat)
            .next()
            .and_then(|head| head.rsplit(|c: char| !c.is_ascii_digit()).next())
            .filter(|_| msg.contains(pat))
            .and_then(|n| n.parse().ok())
            .unwrap_or(0)
    };
    after(" evaluated") + after(" companion run(s)")
}

/// The stored rows of run directory `out`: every line after the header of each segment of
/// its point store, with the segment's path (`crates/runs/src/store.rs`).
pub fn stored_rows(out: &Path) -> Vec<(PathBuf, String)> {
    let mut segments: Vec<PathBuf> = std::fs::read_dir(out.join("points"))
        .map(|d| d.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    segments.retain(|p| p.extension().is_some_and(|e| e == "csv"));
    segments.sort();
    let mut rows = Vec::new();
    for s in segments {
        let text = std::fs::read_to_string(&s).unwrap();
        rows.extend(text.lines().skip(1).map(|l| (s.clone(), l.to_string())));
    }
    rows
}

/// The points with an intact row in the store of `out` (a torn row is not one).
pub fn stored_points(out: &Path) -> usize {
    deltac_runs::store::Store::open(out).map_or(0, |s| s.len())
}

/// Rewrite the store of `out` as one segment holding `rows` (lines without their newline).
pub fn rewrite_store(out: &Path, rows: &[String]) {
    let points = out.join("points");
    let header = std::fs::read_dir(&points)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find_map(|p| {
            std::fs::read_to_string(p)
                .ok()
                .and_then(|t| t.lines().next().map(str::to_string))
        })
        .expect("a segment");
    std::fs::remove_dir_all(&points).unwrap();
    std::fs::create_dir_all(&points).unwrap();
    let mut text = header + "\n";
    for r in rows {
        text += r;
        text.push('\n');
    }
    std::fs::write(points.join("edited.csv"), text).unwrap();
}

/// A row with `body` (everything after the checksum) sealed with its checksum, as a forger
/// who knows the format would write it.
pub fn sealed(body: &str) -> String {
    format!(
        "{:016x},{body}",
        deltac_runs::hash::fnv1a64(body.as_bytes())
    )
}

/// The key of a stored row.
pub fn row_key(row: &str) -> &str {
    &row[17..33]
}
