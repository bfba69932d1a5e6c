//! Per-point result files under `DIR/points/`, keyed by a stable hash of the point's inputs.
//!
//! The key is FNV-1a/64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3) over the
//! canonical text of the point's resolved inputs: one `name=value\n` line per input column in
//! [`crate::output::INPUT_COLUMNS`] order, numbers as the 16 hex digits of their IEEE-754 bits,
//! text verbatim, absent values as `-`, preceded by a line `deltac=<version>` (so a new
//! version never reuses old results). std's `DefaultHasher` is not used: it may change between
//! Rust releases. Every file is written to `NAME.tmp.<pid>` and renamed into place.

use std::path::{Path, PathBuf};

use crate::atomic::write_atomic;
use crate::error::CliError;
use crate::output::{Record, Scalar};
use crate::traces::Traces;

/// FNV-1a, 64 bits.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// The canonical text of a point's inputs (see the module doc).
pub fn canonical(inputs: &Record) -> String {
    let mut s = format!("deltac={}\n", env!("CARGO_PKG_VERSION"));
    for (name, v) in inputs.iter() {
        let text = match v {
            Scalar::Null => "-".to_string(),
            Scalar::Num(x) => format!("{:016x}", x.to_bits()),
            Scalar::Int(n) => n.to_string(),
            Scalar::Text(t) => t.clone(),
        };
        s.push_str(name);
        s.push('=');
        s.push_str(&text);
        s.push('\n');
    }
    s
}

/// The point's key: 16 hex digits of FNV-1a/64 of [`canonical`].
pub fn key(inputs: &Record) -> String {
    format!("{:016x}", fnv1a64(canonical(inputs).as_bytes()))
}

/// The file holding the point with `key` in run directory `dir`.
pub fn point_path(dir: &Path, key: &str) -> PathBuf {
    dir.join("points").join(format!("{key}.json"))
}

/// A stored point: its key, its full record (inputs then outputs) and the curves its
/// figure draws.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct StoredPoint {
    /// [`key`] of its inputs.
    pub key: String,
    /// Every column.
    pub record: Record,
    /// The curves a figure of the run draws for this point (see `traces`).
    #[serde(default, skip_serializing_if = "Traces::is_empty")]
    pub traces: Traces,
}

/// Read a stored point, `None` if absent; a file that does not parse or whose key does not
/// match is an error (it was not written by this version).
pub fn read(dir: &Path, key: &str) -> Result<Option<StoredPoint>, CliError> {
    let path = point_path(dir, key);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(CliError::output(&path, e)),
    };
    let p: StoredPoint = serde_json::from_str(&text).map_err(|e| CliError::output(&path, e))?;
    if p.key != key {
        return Err(CliError::output(
            &path,
            format!("holds point {} (delete it to recompute)", p.key),
        ));
    }
    Ok(Some(p))
}

/// Store a point.
pub fn write(dir: &Path, p: &StoredPoint) -> Result<(), CliError> {
    let path = point_path(dir, &p.key);
    let text = serde_json::to_string_pretty(p).map_err(|e| CliError::output(&path, e))?;
    write_atomic(&path, text.as_bytes())
}

/// `--shard K/N`: K in 0..N selects points K, K+N, K+2N, …
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole run.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parse `K/N` with 0 ≤ K < N.
    pub fn parse(s: &str) -> Result<Shard, CliError> {
        let bad = || CliError::Argument {
            flag: "--shard",
            value: s.to_string(),
            allowed: "expected K/N with integers 0 ≤ K < N".to_string(),
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether point `i` belongs to this shard.
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_reference_vectors() {
        // Reference values of FNV-1a/64 from the FNV authors' test suite (isthe.com/chongo/tech/comp/fnv).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn shard_parse_and_ownership() {
        let s = Shard::parse("1/3").unwrap();
        let owned: Vec<usize> = (0..8).filter(|&i| s.owns(i)).collect();
        assert_eq!(owned, vec![1, 4, 7]);
        assert!(Shard::parse("3/3").is_err());
        assert!(Shard::parse("0/0").is_err());
        assert!(Shard::parse("x").is_err());
    }

    #[test]
    fn key_changes_with_any_bit_of_an_input() {
        let a = Record::from(vec![("z_c", Scalar::Num(0.5))]);
        let b = Record::from(vec![(
            "z_c",
            Scalar::Num(f64::from_bits(0.5f64.to_bits() + 1)),
        )]);
        assert_ne!(key(&a), key(&b));
        assert_eq!(key(&a), key(&a.clone()));
    }
}
