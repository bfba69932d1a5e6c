//! `[shells] start`: the paper's t₀, the early start, or `auto` (t₀ where it exists, else
//! early, saying so), App. C.

mod common;

use common::{deltac, read_csv, scratch};

/// A crossing power law (central ratio 3, t₀ exists at 400 shells) and a non-crossing one
/// (1.2: no shell reaches the inner sphere before the outer turn-around, no t₀).
fn run_file(ratios: &str, starts: &str) -> String {
    format!(
        "[collapse]\nmethod = \"shells\"\nstage = \"turnaround\"\n[initial]\nprofile = \
         \"power-law\"\nbeta = 1\ncentral_ratio = {ratios}\n[shells]\ncount = 400\nsafety = \
         1e-2\nstart = {starts}\nconvergence = \"off\"\nenergy_tolerance = 1\n[output]\nplots = \
         false\n"
    )
}

#[test]
fn each_start_rule_takes_its_start_and_auto_says_when_it_falls_back() {
    let dir = scratch("start");
    let file = dir.join("start.toml");
    std::fs::write(&file, run_file("[1.2, 3]", "[\"auto\", \"t0\", \"early\"]")).unwrap();
    let out = dir.join("out");
    let args = |f: &std::path::Path, o: &std::path::Path| {
        vec![
            "run".to_string(),
            f.display().to_string(),
            "--out".into(),
            o.display().to_string(),
            "--quiet".into(),
        ]
    };
    let run = |f: &std::path::Path, o: &std::path::Path| {
        let a = args(f, o);
        deltac(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    // `t0` refuses the point without one, naming the start
    let o = run(&file, &out);
    let msg = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(
        msg.contains("shells.start = \"t0\", central ratio 1.2): no start time t0"),
        "{msg}"
    );
    // without t0 on the non-crossing ratio (a new directory: the points the failed run
    // stored would be reused, and the note is of the points a run evaluates)
    std::fs::write(&file, run_file("[1.2, 3]", "[\"auto\", \"early\"]")).unwrap();
    let out = dir.join("out2");
    let o = run(&file, &out);
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{msg}");
    assert!(
        msg.contains(
            "note: 1 shell point(s) started early (a = 10⁻³) under shells.start = \"auto\""
        ),
        "{msg}"
    );
    let rows = read_csv(&out.join("results.csv"));
    let row = |ratio: &str, rule: &str| {
        rows.iter()
            .find(|r| r["central_ratio"] == ratio && r["start_rule"] == rule)
            .unwrap_or_else(|| panic!("{ratio} {rule}"))
    };
    assert_eq!(row("1.2", "auto")["shell_start"], "early");
    assert_eq!(row("3.0", "auto")["shell_start"], "bounce");
    assert_eq!(row("3.0", "early")["shell_start"], "early");
    // where auto falls back it is the early start, bit for bit
    for c in ["u_ta", "k_ta", "steps", "crossings", "energy_error"] {
        assert_eq!(row("1.2", "auto")[c], row("1.2", "early")[c], "{c}");
    }
    // the early start adds the expansion from a = 10⁻³ to the steps from t₀ (4 405 against
    // 3 675), and no more: the step criteria's length is 𝔛_c from either start (it was
    // R₀, 200× smaller from the early start, and took 75 878 steps)
    let steps = |r: &std::collections::HashMap<String, String>| r["steps"].parse::<f64>().unwrap();
    let (early, t0) = (steps(row("3.0", "early")), steps(row("3.0", "auto")));
    assert!(early > t0 && early < 1.5 * t0, "{early} against {t0}");
    // `t0` where t₀ exists is `auto`'s run
    let crossing = dir.join("crossing.toml");
    std::fs::write(&crossing, run_file("3", "[\"auto\", \"t0\"]")).unwrap();
    let o = run(&crossing, &dir.join("crossing"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = read_csv(&dir.join("crossing/results.csv"));
    for c in ["u_ta", "k_ta", "steps", "crossings", "shell_start"] {
        assert_eq!(rows[0][c], rows[1][c], "{c}");
    }
}
