//! The crates' layering (docs/library.md, "Crates"): each crate's `[dependencies]` name only the crates
//! below it, and the front ends reach the physics through the library. Read from the
//! manifests themselves, so a dependency added against the layering fails here.

use std::path::Path;

/// The workspace crates `crate_dir`'s `[dependencies]` table names (dev-dependencies, which
/// tests use as independent paths, are not layering).
fn dependencies(crate_dir: &str) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(crate_dir)
        .join("Cargo.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let manifest: toml::Table = toml::from_str(&text).unwrap();
    manifest
        .get("dependencies")
        .and_then(|d| d.as_table())
        .map(|d| d.keys().cloned().collect())
        .unwrap_or_default()
}

/// The crates each crate may depend on (of the workspace's own).
const ALLOWED: &[(&str, &[&str])] = &[
    ("crates/numerics", &[]),
    ("crates/cosmo", &["numerics"]),
    ("crates/profiles", &["numerics"]),
    ("crates/collapse", &["cosmo", "profiles", "numerics"]),
    // virial needs no collapse (issue 22: its one use was an error variant nobody made)
    ("crates/virial", &["cosmo", "profiles", "numerics", "peaks"]),
    ("crates/peaks", &["cosmo", "profiles", "numerics"]),
    ("crates/shellsim", &["cosmo", "profiles", "numerics"]),
    (
        "crates/deltac",
        &[
            "numerics", "cosmo", "profiles", "peaks", "collapse", "shellsim", "virial",
        ],
    ),
    // The run-file layer reaches the analytic mapping and the shell code only through
    // `deltac`; the command is its arguments over the run-file layer.
    (
        "crates/runs",
        &["deltac", "cosmo", "profiles", "peaks", "virial"],
    ),
    ("crates/cli", &["deltac-runs"]),
];

const WORKSPACE: &[&str] = &[
    "numerics",
    "cosmo",
    "profiles",
    "collapse",
    "virial",
    "peaks",
    "shellsim",
    "deltac",
    "deltac-runs",
    "deltac-cli",
];

#[test]
fn every_crate_depends_only_on_the_crates_below_it() {
    for (dir, allowed) in ALLOWED {
        for dep in dependencies(dir) {
            if WORKSPACE.contains(&dep.as_str()) {
                assert!(allowed.contains(&dep.as_str()), "{dir} depends on {dep}");
            }
        }
    }
    // The Python package wraps the library, and the run-file layer serves `deltac.run`; it
    // never depends on the command (issue 20) nor on the physics the library drives.
    let python = dependencies("crates/python");
    for never in ["deltac-cli", "collapse", "shellsim"] {
        assert!(
            !python.contains(&never.to_string()),
            "python depends on {never}"
        );
    }
}
