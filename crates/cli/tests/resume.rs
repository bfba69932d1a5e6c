//! Resuming and sharding: a killed run resumes to identical results; shards collected equal one
//! whole run byte for byte; the thread count does not change a byte (results hold no wall
//! time). The shell points carry convergence estimates (the default), so their
//! companion points are resumed and sharded too.

mod common;

use common::{deltac, read_bytes, runs_dir, scratch};
use std::path::Path;

/// A small run with analytic, energy-identity and shell points (so every path is resumed and
/// sharded).
const RUN: &str = "[cosmology]\npreset = \"wmap7\"\n[collapse]\nz_c = [0, 2]\n\
    method = [\"auto\", \"shells\"]\n\
    [initial]\nprofile = \"power-law\"\nbeta = [1, 3]\ncentral_ratio = [1.3, 2.5]\n\
    [final]\nprofile = \"nfw\"\nconcentration = 4\n[shells]\ncount = 200\nsafety = 3e-3\n\
    [output]\nplots = false\n";

fn write_run(dir: &Path) -> String {
    let file = dir.join("small.toml");
    std::fs::write(&file, RUN).unwrap();
    file.to_string_lossy().into_owned()
}

fn ok(args: &[&str]) -> String {
    let o = deltac(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stderr).unwrap()
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn deleted_points_are_recomputed_to_identical_results() {
    let dir = scratch("resume");
    let file = write_run(&dir);
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    ok(&["run", &file, "--out", o, "--quiet"]);
    let csv = read_bytes(&out.join("results.csv"));
    let json = read_bytes(&out.join("results.json"));
    let parquet = read_bytes(&out.join("results.parquet"));
    let rows = common::stored_rows(&out);
    assert_eq!(
        rows.len(),
        16 + 2 * 8,
        "2 z_c × 2 methods × 2 β × 2 central ratios, and two companions of each of the 8 \
         shell points"
    );
    let kept: Vec<String> = rows
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % 3 != 0)
        .map(|(_, (_, r))| r)
        .collect();
    common::rewrite_store(&out, &kept);
    let msg = ok(&["run", &file, "--out", o, "--quiet"]);
    assert_eq!(
        common::evaluated(&msg),
        11,
        "only the 11 deleted points (every third of 32, companions included) rerun: {msg}"
    );
    assert_eq!(read_bytes(&out.join("results.csv")), csv);
    assert_eq!(read_bytes(&out.join("results.json")), json);
    assert_eq!(read_bytes(&out.join("results.parquet")), parquet);
}

#[test]
fn shards_collected_equal_the_whole_run() {
    let dir = scratch("shard");
    let file = write_run(&dir);
    let whole = dir.join("whole");
    ok(&[
        "run",
        &file,
        "--out",
        whole.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ]);
    let sharded = dir.join("sharded");
    let s = sharded.to_str().unwrap();
    // The shards on every core the machine gives this test (the CLI refuses more): 2 on the
    // development machine, 1 under `taskset -c 0`, where only sharding differs.
    let cores = std::thread::available_parallelism()
        .map_or(1, usize::from)
        .min(2)
        .to_string();
    for k in 0..3 {
        let shard = format!("{k}/3");
        ok(&[
            "run",
            &file,
            "--out",
            s,
            "--quiet",
            "--shard",
            &shard,
            "--threads",
            &cores,
        ]);
        assert!(
            !sharded.join("results.csv").exists(),
            "a shard writes no results"
        );
    }
    ok(&["collect", s]);
    for f in ["results.csv", "results.parquet"] {
        assert_eq!(
            read_bytes(&sharded.join(f)),
            read_bytes(&whole.join(f)),
            "{f}"
        );
    }
    // three shards' segments are merged into one by collect
    assert_eq!(
        std::fs::read_dir(sharded.join("points")).unwrap().count(),
        1
    );
    // whole files: results.json too, but for the output directory its run section names
    let json = |d: &Path| {
        String::from_utf8(read(&d.join("results.json")))
            .unwrap()
            .replace(d.to_str().unwrap(), "OUT")
    };
    assert_eq!(json(&sharded), json(&whole));
}

#[test]
fn collect_refuses_missing_shards() {
    let dir = scratch("missing");
    let file = write_run(&dir);
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    ok(&["run", &file, "--out", o, "--quiet", "--shard", "0/2"]);
    let r = deltac(&["collect", o]);
    assert!(!r.status.success());
    let msg = String::from_utf8(r.stderr).unwrap();
    assert!(msg.contains("8 of 16 points not computed"), "{msg}");
    assert!(!out.join("results.csv").exists());
}

#[test]
fn bad_shard_argument_is_refused() {
    let file = runs_dir().join("quickstart.toml");
    let r = deltac(&["run", file.to_str().unwrap(), "--shard", "3/3"]);
    assert!(!r.status.success());
    assert!(String::from_utf8(r.stderr).unwrap().contains("--shard 3/3"));
}
