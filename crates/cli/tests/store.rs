//! The run store keeps its promises (issue 14): a changed data file or physics is a new point;
//! a rejected run or failed collect leaves no results; a directory belongs to one run file;
//! stored points are validated; sweeps are checked before any point runs; `[output]` names are
//! checked; temporaries are cleaned; resources are bounded; a run killed at any moment
//! resumes to the bytes of an uninterrupted run.

mod common;

use common::{deltac, read_csv, scratch};
use std::path::{Path, PathBuf};
use std::process::Output;

/// Table interpolation error of a 200-node NFW table against the closed form (measured
/// 7e-6 relative; profiles' own tests bound the interpolation).
const TABLE_TOL: f64 = 1e-4;

/// A top-hat collapsing into a tabulated final profile: analytic, instantaneous.
const TABLE_RUN: &str = "[collapse]\nmethod = \"analytic\"\n[initial]\nprofile = \"top-hat\"\n\
    [final]\nprofile = \"table\"\nfile = \"final.csv\"\n[output]\nplots = false\n";

/// A peak profile from a P(k) file: ν without any shell run.
const SPECTRUM_RUN: &str = "[collapse]\nstage = \"profile\"\n[initial]\nprofile = \"peak\"\n\
    mass_msun_h = 1e12\nsmoothing_mass_ratio = 0.1\npower_spectrum = \"pk.dat\"\n\
    [output]\nplots = false\n";

/// Twelve analytic points (3 z_c × 2 β × 2 central ratios).
const SMALL: &str = "[collapse]\nmethod = \"analytic\"\nz_c = [0, 1, 2]\n[initial]\n\
    profile = \"power-law\"\nbeta = [1, 3]\ncentral_ratio = [1.05, 1.2]\n\
    [final]\nprofile = \"nfw\"\nconcentration = 4\n[output]\nplots = false\n";

/// An NFW density table ρ ∝ 1/(cw(1+cw)²) on 200 nodes of w = r/R_vir.
fn nfw_table(c: f64) -> String {
    let mut s = String::from("w,density\n");
    for i in 1..=200 {
        let w = f64::from(i) / 200.0;
        s.push_str(&format!("{w},{}\n", 1.0 / (c * w * (1.0 + c * w).powi(2))));
    }
    s
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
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

/// A command that must fail with exit status 1 and one line; returns the line.
fn fails(args: &[&str]) -> String {
    let o: Output = deltac(args);
    assert_eq!(o.status.code(), Some(1), "{args:?}: exit status");
    let msg = String::from_utf8(o.stderr).unwrap();
    assert_eq!(msg.trim_end().lines().count(), 1, "{args:?}: {msg}");
    msg
}

fn col(out: &Path, c: &str) -> f64 {
    common::num(&read_csv(&out.join("results.csv"))[0], c)
}

/// Δ_c of the closed-form NFW final profile with concentration `c` (the independent path).
fn nfw_delta_c(dir: &Path, c: f64) -> f64 {
    let text = TABLE_RUN
        .replace("profile = \"table\"", "profile = \"nfw\"")
        .replace("file = \"final.csv\"", &format!("concentration = {c}"));
    let file = write(dir, &format!("nfw{c}.toml"), &text);
    let out = dir.join(format!("nfw{c}"));
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    col(&out, "delta_c")
}

#[test]
fn an_edited_table_is_a_new_input() {
    let dir = scratch("store-table");
    write(&dir, "final.csv", &nfw_table(4.0));
    let file = write(&dir, "t.toml", TABLE_RUN);
    let out = dir.join("out");
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    let c4 = col(&out, "delta_c");
    write(&dir, "final.csv", &nfw_table(10.0));
    let msg = ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    assert!(
        msg.contains("(1 evaluated"),
        "the edited table reruns: {msg}"
    );
    let c10 = col(&out, "delta_c");
    for (got, c) in [(c4, 4.0), (c10, 10.0)] {
        let want = nfw_delta_c(&dir, c);
        assert!(
            (got / want - 1.0).abs() < TABLE_TOL,
            "c = {c}: {got} vs {want}"
        );
    }
}

#[test]
fn an_edited_spectrum_is_a_new_input() {
    let dir = scratch("store-spectrum");
    let pk = std::fs::read_to_string(common::runs_dir().join("../data/pk_wmap7_camb.dat")).unwrap();
    write(&dir, "pk.dat", &pk);
    let file = write(&dir, "p.toml", SPECTRUM_RUN);
    let out = dir.join("out");
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    let before = col(&out, "nu");
    // tilt the spectrum: P(k) → P(k)·k^0.1 changes its shape and so ν
    let tilted: String = pk
        .lines()
        .map(|l| {
            let f: Vec<f64> = l
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            if l.trim_start().starts_with('#') || f.len() < 2 {
                format!("{l}\n")
            } else {
                format!("{:e} {:e}\n", f[0], f[1] * f[0].powf(0.1))
            }
        })
        .collect();
    write(&dir, "pk.dat", &tilted);
    let msg = ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    assert!(msg.contains("(1 evaluated"), "{msg}");
    let fresh = dir.join("fresh");
    ok(&["run", s(&file), "--out", s(&fresh), "--quiet"]);
    // the rerun equals a run that never saw the old spectrum, bit for bit (same code path)
    assert_eq!(col(&out, "nu").to_bits(), col(&fresh, "nu").to_bits());
    assert!(col(&out, "nu") != before, "ν must move with the spectrum");
}

#[test]
fn reproduce_resume_recomputes_an_edited_table() {
    let dir = scratch("store-reproduce");
    let runs = dir.join("runs");
    std::fs::create_dir_all(&runs).unwrap();
    write(&runs, "final.csv", &nfw_table(4.0));
    write(&runs, "fig_t.toml", TABLE_RUN);
    let out = dir.join("out");
    let args = [
        "reproduce",
        "--runs",
        s(&runs),
        "--out",
        s(&out),
        "--quiet",
        "--resume",
    ];
    ok(&args);
    write(&runs, "final.csv", &nfw_table(10.0));
    ok(&args);
    let got = col(&out.join("fig_t"), "delta_c");
    let want = nfw_delta_c(&dir, 10.0);
    assert!((got / want - 1.0).abs() < TABLE_TOL, "{got} vs {want}");
}

#[test]
fn keys_carry_the_physics_fingerprint_of_the_sources() {
    use deltac_runs::fingerprint::{PHYSICS_SOURCES, physics};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // the fingerprint built in is that of the sources as they are now
    let now = physics(&root, deltac_runs::points::RUSTC).unwrap();
    assert_eq!(now, deltac_runs::points::PHYSICS);
    // one changed byte of a physics source changes it; a file outside the list does not
    let copy = scratch("store-physics");
    for rel in PHYSICS_SOURCES {
        let to = copy.join(rel);
        let file = if root.join(rel).is_file() {
            to
        } else {
            to.join("src/lib.rs")
        };
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(&file, "// a source\n").unwrap();
    }
    let lib = copy.join("crates/shellsim/src/lib.rs");
    std::fs::write(&lib, "pub const G: f64 = 1.0;\n").unwrap();
    let a = physics(&copy, "rustc x").unwrap();
    std::fs::write(copy.join("README.md"), "not physics").unwrap();
    assert_eq!(physics(&copy, "rustc x").unwrap(), a);
    std::fs::write(&lib, "pub const G: f64 = 1.5;\n").unwrap();
    assert_ne!(physics(&copy, "rustc x").unwrap(), a);
    assert_ne!(
        physics(&copy, "rustc y").unwrap(),
        a,
        "a new compiler is new physics"
    );
    // and the key of a point moves with it
    let inputs =
        deltac_runs::output::Record::from(vec![("z_c", deltac_runs::output::Scalar::Num(0.0))]);
    let k = |p: &str| deltac_runs::points::key_hash(p, &inputs, &[]);
    assert_ne!(k(&a), k(&now));
}

#[test]
fn a_rejected_run_leaves_no_previous_results() {
    let dir = scratch("store-rejected");
    let out = dir.join("out");
    for bad in [
        SMALL.replace("beta = [1, 3]", "beta = [0.5, -1, 3]"),
        SMALL.replace("[final]", "[final\n"),
    ] {
        let file = write(&dir, "small.toml", SMALL);
        ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
        assert!(out.join("results.csv").is_file());
        write(&dir, "small.toml", &bad);
        fails(&["run", s(&file), "--out", s(&out), "--quiet"]);
        for f in [
            "results.csv",
            "results.json",
            "small.png",
            "results.incomplete",
        ] {
            assert!(!out.join(f).exists(), "{f} survived a rejected run");
        }
    }
}

#[test]
fn a_rerun_over_its_own_results_replaces_them_byte_for_byte() {
    // The second run reuses every point and replaces the results set and the figure, whose
    // name (the run file's stem) is also the one resolved.toml records: removed once.
    let dir = scratch("store-rerun");
    let out = dir.join("out");
    let file = write(
        &dir,
        "small.toml",
        &SMALL.replace("plots = false", "plots = true"),
    );
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    let first: Vec<Vec<u8>> = ["results.csv", "results.json", "small.svg"]
        .iter()
        .map(|f| std::fs::read(out.join(f)).unwrap())
        .collect();
    let msg = ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    assert!(msg.contains("(0 evaluated"), "{msg}");
    for (f, bytes) in ["results.csv", "results.json", "small.svg"]
        .iter()
        .zip(first)
    {
        assert_eq!(std::fs::read(out.join(f)).unwrap(), bytes, "{f}");
    }
    assert!(out.join("small.png").is_file());
}

#[test]
fn a_failed_collect_leaves_no_previous_results() {
    let dir = scratch("store-collect-fail");
    let file = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    let rows = common::stored_rows(&out);
    let kept: Vec<String> = rows.into_iter().skip(1).map(|(_, r)| r).collect();
    common::rewrite_store(&out, &kept);
    let msg = fails(&["collect", s(&out)]);
    assert!(msg.contains("1 of 12 points not computed"), "{msg}");
    assert!(!out.join("results.csv").exists() && !out.join("results.json").exists());
}

#[test]
fn a_directory_belongs_to_one_run_file() {
    let dir = scratch("store-owner");
    let a = write(&dir, "a.toml", SMALL);
    let b = write(&dir, "b.toml", &SMALL.replace("z_c = [0, 1, 2]", "z_c = 5"));
    let out = dir.join("out");
    // a live writer holds the lock (this test process stands in for it)
    std::fs::create_dir_all(&out).unwrap();
    let host = deltac_runs::atomic::host();
    std::fs::write(
        out.join(".lock"),
        format!("{host} {}\n", std::process::id()),
    )
    .unwrap();
    let msg = fails(&["run", s(&a), "--out", s(&out), "--quiet"]);
    assert!(
        msg.contains(&format!("process {}", std::process::id())),
        "{msg}"
    );
    std::fs::remove_file(out.join(".lock")).unwrap();
    ok(&["run", s(&a), "--out", s(&out), "--quiet"]);
    let csv = std::fs::read(out.join("results.csv")).unwrap();
    let msg = fails(&["run", s(&b), "--out", s(&out), "--quiet"]);
    assert!(msg.contains("a directory belongs to one run file"), "{msg}");
    assert_eq!(
        std::fs::read(out.join("results.csv")).unwrap(),
        csv,
        "a's results untouched"
    );
    // shards of two different files in one directory
    let sh = dir.join("shards");
    ok(&["run", s(&a), "--out", s(&sh), "--quiet", "--shard", "0/2"]);
    let msg = fails(&["run", s(&b), "--out", s(&sh), "--quiet", "--shard", "1/2"]);
    assert!(msg.contains("a directory belongs to one run file"), "{msg}");
    // a shard marker of another run (left by an older version of the directory)
    ok(&["run", s(&a), "--out", s(&sh), "--quiet", "--shard", "1/2"]);
    std::fs::write(sh.join("shards/1-of-2"), "0123456789abcdef\n").unwrap();
    let msg = fails(&["collect", s(&sh)]);
    assert!(
        msg.contains("shards of different run files: shard(s) 1/2"),
        "{msg}"
    );
}

#[test]
fn forged_and_foreign_stored_points_are_recomputed() {
    let dir = scratch("store-forged");
    let file = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    let csv = common::read_bytes(&out.join("results.csv"));
    let mut rows: Vec<String> = common::stored_rows(&out)
        .into_iter()
        .map(|(_, r)| r)
        .collect();
    let body = |r: &str| r[17..].to_string();
    let delta_c = |r: &str, v: &str| {
        // the delta_c cell of a row: its header's position
        let header = std::fs::read_to_string(
            std::fs::read_dir(out.join("points"))
                .unwrap()
                .next()
                .unwrap()
                .unwrap()
                .path(),
        )
        .unwrap();
        let at = header
            .lines()
            .next()
            .unwrap()
            .split(',')
            .position(|c| c == "delta_c")
            .unwrap();
        let mut cells: Vec<String> = r.split(',').map(str::to_string).collect();
        cells[at] = v.to_string();
        cells.join(",")
    };
    let (k0, k2) = (
        common::row_key(&rows[0]).to_string(),
        common::row_key(&rows[2]).to_string(),
    );
    // Sealed with a valid checksum, as a forger who knows the format would: a row that is
    // another point's under this key, a row with a name for a number. Unsealed: a hand edit
    // of a number (issue 21) and a flipped bit.
    rows[0] = common::sealed(&body(&rows[2]).replacen(&k2, &k0, 1));
    rows[3] = common::sealed(&body(&delta_c(&rows[3], "banana")));
    rows[4] = delta_c(&rows[4], "1.0");
    let mut flipped = rows[5].clone().into_bytes();
    flipped[60] ^= 0x04;
    rows[5] = String::from_utf8(flipped).unwrap();
    common::rewrite_store(&out, &rows);
    let msg = ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    assert!(msg.contains("(4 evaluated"), "{msg}");
    assert_eq!(msg.matches("recomputing it").count(), 4, "{msg}");
    let store = out.join("points/edited.csv");
    for (line, why) in [
        (6, "does not match its checksum"),
        (7, "does not match its checksum"),
    ] {
        let named = format!("{} line {line}: {why}", store.display());
        assert!(msg.contains(&named), "{named} not in {msg}");
    }
    assert!(msg.contains(&format!("(point {k0}): input `")), "{msg}");
    assert!(
        msg.contains("output `delta_c` = \"banana\" has the wrong type"),
        "{msg}"
    );
    assert_eq!(common::read_bytes(&out.join("results.csv")), csv);
}

#[test]
fn collect_refuses_points_that_are_not_the_run_s() {
    // resolved.toml holds the sweep and the run id (the keys' digest), not the keys: collect
    // plans the points again and must find the run id (a key is computed, never read, so no
    // file outside points/ can be named).
    let dir = scratch("store-evil");
    let file = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    let resolved = std::fs::read_to_string(out.join("resolved.toml")).unwrap();
    assert!(!resolved.contains("[[points]]") && resolved.contains("points = 12"));
    let start = resolved.find("run_id = \"").unwrap() + "run_id = \"".len();
    let mut edited = resolved.clone();
    edited.replace_range(start..start + 16, "0123456789abcdef");
    std::fs::write(out.join("resolved.toml"), edited).unwrap();
    let msg = fails(&["collect", s(&out)]);
    assert!(
        msg.contains("its points are not what their inputs give now"),
        "{msg}"
    );
}

#[test]
fn collect_names_every_missing_point_and_refuses_an_empty_list() {
    let dir = scratch("store-missing");
    let file = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    ok(&[
        "run",
        s(&file),
        "--out",
        s(&out),
        "--quiet",
        "--shard",
        "0/3",
    ]);
    let msg = fails(&["collect", s(&out)]);
    // shard 0/3 ran points 0, 3, 6, 9: the other eight are named
    assert!(
        msg.contains("8 of 12 points not computed yet: point(s) 1-2, 4-5, 7-8, 10-11"),
        "{msg}"
    );
    let resolved = std::fs::read_to_string(out.join("resolved.toml")).unwrap();
    let cut: String = resolved
        .lines()
        .filter(|l| !l.starts_with("points = "))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(out.join("resolved.toml"), cut).unwrap();
    let msg = fails(&["collect", s(&out)]);
    assert!(msg.contains("records no point count"), "{msg}");
}

#[test]
fn sweeps_are_checked_before_any_point_runs() {
    let dir = scratch("store-sweep");
    let out = dir.join("out");
    // 16 lists of 16 values: 16^16 = 2^64 points, which wrapped to "0 points"
    let list = |scale: f64| {
        (1..=16)
            .map(|i| format!("{}", f64::from(i) * scale))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut text = String::from("[cosmology]\n");
    // every value inside its range (h ≥ 0.1, ε ≤ 1e-3): only the count is wrong
    for (k, scale) in [
        ("omega_m", 0.05),
        ("h", 0.1),
        ("sigma8", 0.05),
        ("n_s", 0.05),
        ("omega_lambda", 0.05),
    ] {
        text.push_str(&format!("{k} = [{}]\n", list(scale)));
    }
    text.push_str(&format!(
        "[collapse]\nz_c = [{}]\n[initial]\nprofile = \"power-law\"\n",
        list(0.1)
    ));
    text.push_str(&format!(
        "beta = [{}]\ncentral_ratio = [{}]\n",
        list(0.1),
        list(1.0)
    ));
    text.push_str("[final]\nprofile = \"nfw\"\n");
    text.push_str(&format!("concentration = [{}]\n[shells]\n", list(1.0)));
    for (k, scale) in [
        ("safety", 1e-3),
        ("safety_dyn", 1e-3),
        ("safety_v", 1e-3),
        ("safety_a", 1e-3),
        ("crossing_steps", 1e-3),
        ("epsilon", 1e-5),
        ("energy_tolerance", 1e-3),
    ] {
        text.push_str(&format!("{k} = [{}]\n", list(scale)));
    }
    let file = write(&dir, "huge.toml", &text);
    let msg = fails(&["run", s(&file), "--out", s(&out), "--quiet"]);
    assert!(msg.contains("more than 2^64 points"), "{msg}");
    // a bad value in the last place of a list is found before the count is even looked at
    let bad = write(
        &dir,
        "bad.toml",
        &text.replace("beta = [0.1,", "beta = [-0.1,"),
    );
    let msg = fails(&["run", s(&bad), "--out", s(&out), "--quiet"]);
    assert!(msg.contains("initial.beta = -0.1"), "{msg}");
    // overlapping zip groups
    let zip = write(
        &dir,
        "zip.toml",
        &format!(
            "{SMALL}[sweep]\nzip = [[\"collapse.z_c\", \"initial.beta\"], [\"initial.beta\", \"initial.central_ratio\"]]\n"
        )
        .replace("beta = [1, 3]", "beta = [1, 3, 4]")
        .replace("central_ratio = [1.05, 1.2]", "central_ratio = [1.05, 1.1, 1.2]"),
    );
    let msg = fails(&["run", s(&zip), "--out", s(&out), "--quiet"]);
    assert!(
        msg.contains("sweep.zip (initial.beta)") && msg.contains("zip groups 1 and 2"),
        "{msg}"
    );
}

#[test]
fn unknown_output_names_are_refused() {
    let dir = scratch("store-output");
    let out = dir.join("out");
    let base = SMALL.replace("plots = false", "plots = true");
    for (extra, key, value) in [
        ("x = \"betta\"", "output.x", "\"betta\""),
        ("color_by = \"delta_c\"", "output.color_by", "\"delta_c\""),
        (
            "figure = \"table\"\ncolumns = [\"z_c\", \"deltac\"]",
            "output.columns",
            "\"deltac\"",
        ),
        (
            "figure = \"columns\"\npanels = [[\"z_c\", \"k_tta\"]]",
            "output.panels",
            "\"k_tta\"",
        ),
        (
            "figure = \"bands\"\npanels = [[\"z_c\", \"nu_mean\"]]",
            "output.panels",
            "[\"z_c\", \"nu_mean\"]",
        ),
        (
            "figure = \"shell-example\"\nrecord_shells = [0, 50000]",
            "output.record_shells",
            "50000",
        ),
    ] {
        let file = write(&dir, "o.toml", &format!("{base}{extra}\n"));
        let o = deltac(&["run", s(&file), "--out", s(&out), "--quiet"]);
        let msg = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(1), "{extra}: {msg}");
        assert!(msg.contains(&format!("{key} = {value}")), "{extra}: {msg}");
    }
}

#[test]
fn stale_temporaries_are_cleaned_and_the_results_set_is_complete() {
    let dir = scratch("store-tmp");
    let file = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    let host = deltac_runs::atomic::host();
    let stale = out.join(format!(
        "points/0123456789abcdef.json.tmp.{host}.4294967295.0"
    ));
    let other = out.join("points/0123456789abcdef.json.tmp.node-b.1.0");
    std::fs::create_dir_all(stale.parent().unwrap()).unwrap();
    std::fs::write(&stale, "half").unwrap();
    std::fs::write(&other, "another host's, maybe live").unwrap();
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    assert!(!stale.exists(), "a dead process's temporary is removed");
    assert!(other.exists(), "another host's temporary is left to it");
    assert!(!out.join("results.incomplete").exists() && !out.join(".lock").exists());
}

#[test]
fn resources_are_bounded() {
    let dir = scratch("store-resources");
    let file = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    let msg = fails(&["run", s(&file), "--out", s(&out), "--threads", "100000"]);
    assert!(msg.contains("--threads 100000: allowed 1 to"), "{msg}");
    let fifo = dir.join("fifo.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    let mut specials = vec![PathBuf::from("/dev/zero"), dir.clone()];
    if made.is_ok_and(|s| s.success()) {
        specials.push(fifo);
    }
    for special in &specials {
        let msg = fails(&["run", s(special), "--out", s(&out), "--quiet"]);
        assert!(
            msg.contains("not a regular file"),
            "{}: {msg}",
            special.display()
        );
    }
    let table = write(&dir, "t.toml", &TABLE_RUN.replace("final.csv", "/dev/zero"));
    let msg = fails(&["run", s(&table), "--out", s(&out), "--quiet"]);
    assert!(
        msg.contains("final.file = \"/dev/zero\": not a regular file"),
        "{msg}"
    );
    // a usage error is status 2 (clap), an input error status 1 (above)
    assert_eq!(deltac(&["run"]).status.code(), Some(2));
}

#[test]
fn an_out_that_is_not_a_run_directory_is_refused_before_anything_is_written() {
    let dir = scratch("store-out");
    let file = write(&dir, "small.toml", SMALL);
    // A directory of other files (`--out /`, `--out ~`): refused, untouched.
    let home = dir.join("home");
    std::fs::create_dir_all(&home).unwrap();
    std::fs::write(home.join("notes.txt"), "mine\n").unwrap();
    let msg = fails(&["run", s(&file), "--out", s(&home), "--quiet"]);
    assert!(
        msg.contains("holds 1 other file(s) and no deltac run"),
        "{msg}"
    );
    let names: Vec<_> = std::fs::read_dir(&home)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("notes.txt")]);
    // A file, and a path below a file: the OS error says what was being done.
    let afile = write(&dir, "afile", "x\n");
    let msg = fails(&["run", s(&file), "--out", s(&afile), "--quiet"]);
    assert!(msg.contains("is a file, not a directory"), "{msg}");
    let below = afile.join("sub");
    let msg = fails(&["run", s(&file), "--out", s(&below), "--quiet"]);
    assert!(
        msg.contains(&format!(
            "{}: creating the run directory: ",
            below.display()
        )),
        "{msg}"
    );
}

#[test]
fn an_empty_lock_left_by_a_full_disk_is_taken_over() {
    let dir = scratch("store-empty-lock");
    let file = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    let csv = common::read_bytes(&out.join("results.csv"));
    // The lock's creator could not write its owner (a full disk): an empty file, seconds old.
    let lock = out.join(".lock");
    std::fs::write(&lock, "").unwrap();
    let old = std::time::SystemTime::now() - std::time::Duration::from_secs(10);
    std::fs::File::options()
        .write(true)
        .open(&lock)
        .unwrap()
        .set_modified(old)
        .unwrap();
    ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
    assert!(!lock.exists());
    assert_eq!(common::read_bytes(&out.join("results.csv")), csv);
}

#[test]
fn shards_of_one_run_write_one_directory_at_the_same_time() {
    // The cluster recipe (docs/cli.md): every shard of a run with the same --out, all at once.
    let dir = scratch("store-concurrent");
    let file = write(&dir, "small.toml", SMALL);
    let (whole, shared) = (dir.join("whole"), dir.join("shared"));
    ok(&["run", s(&file), "--out", s(&whole), "--quiet"]);
    for round in 0..3 {
        let _ = std::fs::remove_dir_all(&shared);
        let children: Vec<_> = (0..4)
            .map(|k| {
                common::command()
                    .args([
                        "run",
                        s(&file),
                        "--out",
                        s(&shared),
                        "--quiet",
                        "--threads",
                        "1",
                    ])
                    .arg("--shard")
                    .arg(format!("{k}/4"))
                    .stdin(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for c in children {
            let o = c.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "round {round}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        ok(&["collect", s(&shared)]);
        assert_eq!(
            common::read_bytes(&shared.join("results.csv")),
            common::read_bytes(&whole.join("results.csv")),
            "round {round}"
        );
        assert!(!shared.join(".lock").exists());
    }
}

/// The files of a directory tree whose names mark a leftover of a failed writer: a
/// temporary or a lock.
fn temporaries(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for sub in [dir.to_path_buf(), dir.join("points"), dir.join("shards")] {
        for e in std::fs::read_dir(&sub).into_iter().flatten() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            if name.contains(".tmp.") || name == ".lock" {
                found.push(name);
            }
        }
    }
    found
}

#[test]
fn a_full_disk_at_any_moment_leaves_a_state_the_next_run_recovers_from() {
    // A file-size limit (RLIMIT_FSIZE through `ulimit -f`, in KiB, with SIGXFSZ ignored so
    // that a write past it fails with EFBIG as a write to a full disk fails with ENOSPC)
    // stops the run at a different moment for each limit: in the store's segment, in
    // results.csv, results.parquet or results.json (12 points: about 6 kB of store, 6 kB of
    // CSV, 35 kB of JSON). Each failed run must say which file failed and leave no lock and
    // no temporary; the next run, without a limit, must give the bytes of a run that never
    // failed.
    let dir = scratch("store-full");
    let file = write(&dir, "small.toml", SMALL);
    let reference = dir.join("reference");
    ok(&["run", s(&file), "--out", s(&reference), "--quiet"]);
    let results = |out: &Path| -> Vec<Vec<u8>> {
        let json = std::fs::read_to_string(out.join("results.json")).unwrap();
        vec![
            common::read_bytes(&out.join("results.csv")),
            common::read_bytes(&out.join("results.parquet")),
            json.replace(s(out), "OUT").into_bytes(),
        ]
    };
    let want = results(&reference);
    let mut failed = Vec::new();
    for kib in [1, 2, 3, 4, 6, 8, 12, 16, 24, 32] {
        let out = dir.join(format!("full-{kib}"));
        let o = std::process::Command::new("bash")
            .arg("-c")
            .arg(format!("trap '' XFSZ; ulimit -f {kib}; exec \"$0\" \"$@\""))
            .arg(env!("CARGO_BIN_EXE_deltac"))
            .args([
                "run",
                s(&file),
                "--out",
                s(&out),
                "--quiet",
                "--threads",
                "1",
            ])
            .env("DELTAC_CALIBRATION", "1")
            .output()
            .unwrap();
        let msg = String::from_utf8_lossy(&o.stderr).into_owned();
        if !o.status.success() {
            assert_eq!(o.status.code(), Some(1), "{kib} KiB: {msg}");
            assert!(
                msg.contains(s(&out)),
                "{kib} KiB: the failed file is named: {msg}"
            );
            assert!(msg.contains("File too large"), "{kib} KiB: {msg}");
            failed.push(kib);
        }
        assert_eq!(temporaries(&out), Vec::<String>::new(), "{kib} KiB: {msg}");
        ok(&["run", s(&file), "--out", s(&out), "--quiet"]);
        assert_eq!(results(&out), want, "{kib} KiB: recovered to other bytes");
        assert!(!out.join("results.incomplete").exists());
    }
    assert!(
        failed.len() >= 6,
        "the limits stop runs at several moments, not only at the end: {failed:?}"
    );
}
