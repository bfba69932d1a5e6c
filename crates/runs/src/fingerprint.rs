//! The physics fingerprint: FNV-1a/64 over every source file whose change can change a
//! result, computed by `build.rs` at build time and put into every point key.
//!
//! The files are [`PHYSICS_SOURCES`] (relative to the workspace root; directories are walked),
//! each hashed as its path, a NUL, its bytes and a NUL, in sorted path order, after the
//! compiler's `rustc -V` line. A rebuilt binary with any physics change (or a new compiler or
//! dependency lock) therefore never resumes from old points. This file is shared with
//! `build.rs` and uses only `std`.

use std::path::{Path, PathBuf};

/// Sources of the numbers: the physics crates, the library crate, the CLI modules that build
/// records and traces, and the dependency lock.
pub const PHYSICS_SOURCES: &[&str] = &[
    "Cargo.lock",
    "crates/numerics",
    "crates/cosmo",
    "crates/profiles",
    "crates/peaks",
    "crates/collapse",
    "crates/shellsim",
    "crates/virial",
    "crates/deltac",
    "crates/runs/src/evaluate.rs",
    "crates/runs/src/output.rs",
    "crates/runs/src/traces.rs",
];

/// Every file under `path` (itself if a file), sorted, skipping `target` directories.
fn files(path: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    if path.is_file() {
        out.push(path.to_path_buf());
        return Ok(());
    }
    for entry in std::fs::read_dir(path)? {
        let p = entry?.path();
        if p.file_name().is_some_and(|n| n == "target") {
            continue;
        }
        files(&p, out)?;
    }
    Ok(())
}

/// The fingerprint (16 hex digits) of the sources under workspace `root` built by `rustc`
/// (its `rustc -V` line).
///
/// # Errors
/// An unreadable source.
pub fn physics(root: &Path, rustc: &str) -> std::io::Result<String> {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let mut all = Vec::new();
    for s in PHYSICS_SOURCES {
        files(&root.join(s), &mut all)?;
    }
    all.sort();
    let mut h = OFFSET;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h = (h ^ u64::from(b)).wrapping_mul(PRIME);
        }
    };
    eat(rustc.trim().as_bytes());
    eat(b"\0");
    for f in &all {
        let rel = f.strip_prefix(root).unwrap_or(f);
        eat(rel.to_string_lossy().replace('\\', "/").as_bytes());
        eat(b"\0");
        eat(&std::fs::read(f)?);
        eat(b"\0");
    }
    Ok(format!("{h:016x}"))
}
