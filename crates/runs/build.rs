//! Computes the physics fingerprint (see `src/fingerprint.rs`) into `DELTAC_PHYSICS`, and the
//! compiler line it covers into `DELTAC_RUSTC`.

#[path = "src/fingerprint.rs"]
mod fingerprint;

use std::path::Path;

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let root = Path::new(&manifest).join("../..");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let version = std::process::Command::new(rustc)
        .arg("-V")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let hash = fingerprint::physics(&root, &version).expect("physics sources are readable");
    for s in fingerprint::PHYSICS_SOURCES {
        println!("cargo::rerun-if-changed=../../{s}");
    }
    println!("cargo::rustc-env=DELTAC_PHYSICS={hash}");
    println!("cargo::rustc-env=DELTAC_RUSTC={version}");
}
