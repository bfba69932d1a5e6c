//! Points' keys, a stable hash of what a point's numbers depend on, and the checks a stored
//! point passes before it is reused (the store itself is [`crate::store`]).
//!
//! The key is FNV-1a/64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3) over the
//! canonical text of the point: a line `physics=<fingerprint>` (see [`crate::fingerprint`]:
//! the sources of every crate that computes a number, so a rebuilt deltac with different
//! physics never reuses old results), one `name=value\n` line per input column in
//! [`crate::output::INPUT_COLUMNS`] order (numbers as the 16 hex digits of their IEEE-754
//! bits, text verbatim, absent values as `-`), then one `contents:name=<hash>` line per data
//! file the point reads (FNV-1a/64 of the file's bytes, so an edited table or spectrum is a
//! new point). std's `DefaultHasher` is not used: it may change between Rust releases.
//!
//! A stored point is trusted only after its row's checksum and [`validate`]: its key, its
//! inputs and the type of every output column are checked; a point that fails is recomputed
//! by `run` (and named).

use crate::error::CliError;
use crate::hash::{FNV_OFFSET, Fnv};
use crate::output::{INPUT_COLUMNS, Kind, OUTPUT_COLUMNS, Record, Scalar, kind};
use crate::traces::Traces;

/// The physics fingerprint of this build (computed by `build.rs`).
pub const PHYSICS: &str = env!("DELTAC_PHYSICS");

/// The compiler line the fingerprint covers (`rustc -V` at build time).
pub const RUSTC: &str = env!("DELTAC_RUSTC");

/// Writes the canonical text (see the module doc) into `w`.
fn write_canonical(
    w: &mut impl std::fmt::Write,
    physics: &str,
    inputs: &Record,
    contents: &[(&str, u64)],
) -> std::fmt::Result {
    writeln!(w, "physics={physics}")?;
    for (name, v) in inputs.iter() {
        match v {
            Scalar::Null => writeln!(w, "{name}=-")?,
            Scalar::Num(x) => writeln!(w, "{name}={:016x}", x.to_bits())?,
            Scalar::Int(n) => writeln!(w, "{name}={n}")?,
            Scalar::Text(t) => writeln!(w, "{name}={t}")?,
        }
    }
    for (name, h) in contents {
        writeln!(w, "contents:{name}={h:016x}")?;
    }
    Ok(())
}

/// The canonical text of a point (see the module doc) under physics fingerprint `physics`;
/// `contents` pairs each data-file column with the hash of the file's bytes.
pub fn canonical(physics: &str, inputs: &Record, contents: &[(&str, u64)]) -> String {
    let mut s = String::new();
    let _ = write_canonical(&mut s, physics, inputs, contents);
    s
}

/// The point's key under this build's physics: [`key_hash`] as 16 hex digits.
pub fn key(inputs: &Record, contents: &[(&str, u64)]) -> String {
    format!("{:016x}", key_hash(PHYSICS, inputs, contents))
}

/// FNV-1a/64 of [`canonical`], computed without building the text.
pub fn key_hash(physics: &str, inputs: &Record, contents: &[(&str, u64)]) -> u64 {
    let mut h = Fnv(FNV_OFFSET);
    let _ = write_canonical(&mut h, physics, inputs, contents);
    h.0
}

/// Whether `key` is a key (16 lower-case hex digits).
pub fn is_key(key: &str) -> bool {
    key.len() == 16 && key.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'))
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
    /// Wall time of the point's evaluation in seconds: kept in the store, never in the
    /// results, whose bytes depend on the physics only (issue 21).
    pub seconds: f64,
}

/// What looking up a stored point found.
#[derive(Debug)]
pub enum Found {
    /// No file.
    Absent,
    /// A row that fails its checksum or [`validate`]: where it lies, and why.
    Invalid(String),
    /// A valid point.
    Valid(StoredPoint),
}

/// Checks a stored point (whose row matched its checksum, [`crate::store`]): its key is `key`; its record holds only known columns; every input
/// column equals `inputs` bit for bit (`central_ratio = "max"` becomes the evaluated number);
/// every output column has its [`kind`], and
/// the outputs its stage and method always produce are present (x_ta, 𝒰_ta, 𝒦_ta from
/// turn-around on; the solver, 𝒰_vir, R_vir/R_ta and Δ_c at the virial stage; the shell
/// counters when the shell code ran).
///
/// # Errors
/// One phrase saying what is wrong.
pub fn validate(p: &StoredPoint, key: &str, inputs: &Record) -> Result<(), String> {
    if p.key != key {
        return Err(format!("holds point {:?}, not {key}", p.key));
    }
    let r = &p.record;
    if let Some((c, _)) = r
        .iter()
        .find(|(c, _)| !INPUT_COLUMNS.contains(c) && !OUTPUT_COLUMNS.contains(c))
    {
        return Err(format!("has an unknown column `{c}`"));
    }
    for (i, &c) in INPUT_COLUMNS.iter().enumerate() {
        let (want, got) = (inputs.get_at(i, c), r.get_at(i, c));
        let same = match (want, got) {
            // evaluated: "max" becomes its value, and peaks and tables get theirs
            (Scalar::Text(m), Scalar::Num(x)) if c == "central_ratio" && m == "max" => {
                x.is_finite() && *x >= 1.0
            }
            (Scalar::Null, Scalar::Num(x)) if c == "central_ratio" => x.is_finite(),
            (Scalar::Num(a), Scalar::Num(b)) => a.to_bits() == b.to_bits(),
            (a, b) => a == b,
        };
        if !same {
            return Err(format!(
                "input `{c}` is {} but the point has {}",
                shown(want),
                shown(got)
            ));
        }
    }
    for (i, &c) in OUTPUT_COLUMNS.iter().enumerate() {
        let cell = r.get_at(INPUT_COLUMNS.len() + i, c);
        let ok = match cell {
            Scalar::Null => true,
            Scalar::Text(_) => kind(c) == Kind::Name,
            Scalar::Num(x) => x.is_finite() && kind(c) != Kind::Name,
            Scalar::Int(_) => kind(c) != Kind::Name,
        };
        if !ok {
            return Err(format!("output `{c}` = {} has the wrong type", shown(cell)));
        }
    }
    let stage = r.get("stage").csv();
    let mut required = Vec::new();
    if matches!(stage.as_str(), "turnaround" | "virial") {
        required.extend(["x_ta", "binding"]);
        // 𝒰_ta and 𝒦_ta exist where a solver ran; the energy identity gives B alone
        if r.get("method").csv() != "energy" {
            required.extend(["u_ta", "k_ta"]);
        }
    }
    if stage == "virial" {
        required.extend(["method", "u_vir", "radius_ratio", "delta_c"]);
    }
    if r.get("method").csv() == "shells" {
        required.extend(["shells", "steps", "energy_error", "energy_ok"]);
    }
    match required.into_iter().find(|c| *r.get(c) == Scalar::Null) {
        Some(c) => Err(format!("output `{c}` is missing")),
        None => Ok(()),
    }
}

/// A cell as quoted in messages.
fn shown(v: &Scalar) -> String {
    match v {
        Scalar::Null => "absent".to_string(),
        Scalar::Text(t) => format!("{t:?}"),
        other => other.csv(),
    }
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
    use crate::hash::fnv1a64;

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
        assert_ne!(key(&a, &[]), key(&b, &[]));
        assert_eq!(key(&a, &[]), key(&a.clone(), &[]));
        // a data file's contents and the physics are part of the key
        assert_ne!(key(&a, &[("final_file", 1)]), key(&a, &[("final_file", 2)]));
        assert_ne!(key_hash("0", &a, &[]), key_hash("1", &a, &[]));
        assert!(is_key(&key(&a, &[])) && !is_key("../../evil") && !is_key("ABCDEF0123456789"));
        // the streamed hash is the hash of the canonical text
        let c = [("final_file", 7)];
        assert_eq!(
            key_hash("p", &a, &c),
            fnv1a64(canonical("p", &a, &c).as_bytes())
        );
    }
}
