//! `deltac reproduce --paper-resolution` sharded like any sweep: `--shard K/N` runs the
//! shell-code run files' points, `--collect` merges them and draws everything, with the same
//! bytes as one whole run.

mod common;

use std::path::Path;

use common::{deltac, read_bytes, scratch};

/// Two shell-code run files and a cheap analytic one, at a resolution cheap enough for a test
/// (the cap and floor apply on top of the paper's 10⁴ shells and 10⁻⁴).
fn args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "reproduce",
        "--out",
        out,
        "--only",
        "fig_example,fig_results_realistic,fig_y_v_z",
        "--paper-resolution",
        "--shells-count",
        "100",
        "--shells-safety",
        "1e-2",
        "--quiet",
    ];
    v.extend_from_slice(extra);
    v
}

fn ok(args: &[&str]) -> String {
    let o = deltac(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "deltac {args:?} failed: {err}");
    err
}

#[test]
fn sharded_paper_resolution_collects_to_the_whole_runs_bytes() {
    let dir = scratch("reproduce-shards");
    let (whole, sharded) = (dir.join("whole"), dir.join("sharded"));
    let (whole, sharded) = (whole.to_str().unwrap(), sharded.to_str().unwrap());
    ok(&args(whole, &[]));
    let first = ok(&args(sharded, &["--shard", "0/2"]));
    // the estimate comes first and counts this shard's shell runs only: 30 of
    // fig_results_realistic's 60 points and fig_example's one, each with its two companions
    assert!(first.contains("in shard 0/2: 93 shell run(s)"), "{first}");
    // a shard draws nothing and runs no analytic run file
    assert!(!dir.join("sharded/index.html").exists());
    assert!(!dir.join("sharded/fig_y_v_z").exists());
    // collecting before every shard is done fails, naming the run file
    let early = deltac(&args(sharded, &["--collect"]));
    assert!(!early.status.success());
    assert!(String::from_utf8_lossy(&early.stderr).contains("fig_results_realistic"));
    ok(&args(sharded, &["--shard", "1/2"]));
    ok(&args(sharded, &["--collect"]));
    for name in ["fig_example", "fig_results_realistic", "fig_y_v_z"] {
        // the same bytes
        let read = |root: &str| read_bytes(Path::new(&format!("{root}/{name}/results.csv")));
        assert_eq!(read(whole), read(sharded), "{name}: sharded ≠ whole");
        assert!(dir.join(format!("sharded/{name}.png")).is_file());
    }
    // the figures say their resolution
    let index = std::fs::read_to_string(dir.join("sharded/index.html")).unwrap();
    assert!(
        index.contains("100 shells, safety 10<sup>−2</sup> (reduced"),
        "{index}"
    );
    // Labels come from the data: collected without the reduced-resolution flags, the index
    // still says what the shards ran, not "the paper's resolution" (issue 21).
    let plain = [
        "reproduce",
        "--out",
        sharded,
        "--only",
        "fig_example,fig_results_realistic,fig_y_v_z",
        "--paper-resolution",
        "--quiet",
        "--collect",
    ];
    ok(&plain);
    let index = std::fs::read_to_string(dir.join("sharded/index.html")).unwrap();
    assert!(
        index.contains("100 shells, safety 10<sup>−2</sup> (reduced"),
        "{index}"
    );
    assert!(!index.contains("the paper's resolution"), "{index}");
    // a shard of one, or a shard with --collect, is refused
    assert!(!deltac(&args(sharded, &["--shard", "0/1"])).status.success());
    let both = deltac(&args(sharded, &["--shard", "0/2", "--collect"]));
    assert_eq!(both.status.code(), Some(2), "clap refuses the pair");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn paper_resolution_above_the_cap_is_refused_before_anything_runs() {
    let dir = scratch("reproduce-cap");
    let out = dir.join("out");
    let o = deltac(&args(out.to_str().unwrap(), &["--max-cost", "1e-6"]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    // one refusal for all run files together, naming the cap and how to raise it
    assert!(
        err.contains("estimated cost")
            && err.contains("183 shell run(s)")
            && err.contains("--max-cost"),
        "{err}"
    );
    // nothing ran: not even the run files that come before the shell-code ones
    assert!(!out.join("fig_example").exists() && !out.join("fig_y_v_z").exists());
}
