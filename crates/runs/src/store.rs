//! The point store: every evaluated point of a run directory, appended to segment files
//! under `DIR/points/`, so that a sweep of 10⁶ analytic points costs a few files, not 10⁶.
//!
//! A segment is a CSV file that one process appends to, one row per point:
//!
//! ```text
//! checksum,key,seconds,traces,preset,omega_m,…,refine_stop
//! 5f0c…,9a31…,0.0000123,,wmap7,0.272,…,
//! ```
//!
//! `checksum` is FNV-1a/64 of the row's bytes after its first comma (up to the newline), so
//! a hand edit or a flipped bit anywhere in the row makes it fail (FNV-1a changes under any
//! one-byte change); `key` is the point's key ([`crate::points::key`]); `seconds` its
//! wall time; `traces` the JSON of its figure curves (empty for none); then every column of
//! the output contract, in `results.csv`'s cell format (empty where absent). A row costs
//! about 60 bytes beyond its results row. Every row is written with one `write` call, so a
//! kill or a full disk leaves at most a torn last row without its newline, which readers
//! ignore (and a writer whose write failed cuts back to its last whole row).
//!
//! A writing process names its segment `HOST.PID.N.open.csv` and renames it to
//! `HOST.PID.N.csv` when it is done; shards on many hosts each append to their own, with no
//! lock. A whole run or a collect, which hold the directory's lock, then [`Store::compact`]
//! the finished segments (and those of dead processes of this host) into one, keeping the
//! last valid row of each key: the store stays a few files however often a run resumes.

use std::borrow::Cow;
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader, Write as _};
use std::os::unix::fs::FileExt;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::atomic::{alive, host};
use crate::error::CliError;
use crate::hash::fnv1a64;
use crate::output::{self, INPUT_COLUMNS, Kind, OUTPUT_COLUMNS, Record, Scalar, kind};
use crate::points::{self, Found, StoredPoint};

/// The end of a segment's name.
const SEGMENT: &str = ".csv";
/// The mark of a segment whose writer has not finished it.
const OPEN: &str = ".open";

/// A segment's first line.
fn header() -> String {
    let mut h = String::from("checksum,key,seconds,traces");
    for c in INPUT_COLUMNS.iter().chain(OUTPUT_COLUMNS) {
        h.push(',');
        h.push_str(c);
    }
    h.push('\n');
    h
}

/// The row of `p`, newline included (see the module doc).
///
/// # Errors
/// Curves that do not serialise (never: they are finite pairs).
pub fn encode(p: &StoredPoint) -> Result<Vec<u8>, String> {
    let traces = match p.traces.is_empty() {
        true => String::new(),
        false => serde_json::to_string(&p.traces).map_err(|e| e.to_string())?,
    };
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::with_capacity(1024));
    let cells = output::full_row(&p.record).into_iter().map(|c| c.csv());
    let fields = [p.key.clone(), Scalar::Num(p.seconds).csv(), traces]
        .into_iter()
        .chain(cells);
    w.write_record(fields).map_err(|e| e.to_string())?;
    let rest = w.into_inner().map_err(|e| e.to_string())?;
    let body = &rest[..rest.len() - 1];
    let mut line = format!("{:016x},", fnv1a64(body)).into_bytes();
    line.extend_from_slice(&rest);
    Ok(line)
}

/// The cell `text` of column `column` as the [`Scalar`] it was written from: empty is
/// absent; names stay names; digits alone are a count; any other number (JSON's form
/// always has a `.` or an exponent) is a real number.
fn cell(column: &str, text: &str) -> Scalar {
    if text.is_empty() {
        Scalar::Null
    } else if kind(column) == Kind::Name {
        Scalar::text(text)
    } else if text.bytes().all(|b| b.is_ascii_digit()) {
        text.parse()
            .map_or_else(|_| Scalar::text(text), Scalar::Int)
    } else {
        text.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .map_or_else(|| Scalar::text(text), Scalar::Num)
    }
}

/// The checksum and key of a row (`line` without its newline), if they read as such.
fn row_key(line: &[u8]) -> Option<(u64, &[u8])> {
    let key = line.get(17..33)?;
    let text = std::str::from_utf8(key).ok()?;
    (line.get(16) == Some(&b',') && points::is_key(text))
        .then(|| u64::from_str_radix(text, 16).ok())
        .flatten()
        .map(|k| (k, &line[17..]))
}

/// Whether `line` (without its newline) matches its checksum.
fn intact(line: &[u8]) -> bool {
    let (Some(sum), Some(b','), Some(body)) = (line.get(..16), line.get(16), line.get(17..)) else {
        return false;
    };
    std::str::from_utf8(sum)
        .ok()
        .and_then(|s| u64::from_str_radix(s, 16).ok())
        == Some(fnv1a64(body))
}

/// The point of an intact row `line` (without its newline).
///
/// # Errors
/// A row that does not match its checksum or does not parse: why.
pub fn decode(line: &[u8]) -> Result<StoredPoint, String> {
    if !intact(line) {
        return Err("does not match its checksum (edited by hand, or corrupted on disk)".into());
    }
    let row = split(&line[17..]).ok_or("does not parse as a row")?;
    let columns = INPUT_COLUMNS.len() + OUTPUT_COLUMNS.len();
    if row.len() != 3 + columns {
        return Err(format!("has {} cells, not {}", row.len(), 3 + columns));
    }
    let seconds = row[1].parse().map_err(|_| "has no wall time".to_string())?;
    let traces = match row[2].as_ref() {
        "" => Default::default(),
        t => serde_json::from_str(t).map_err(|e| format!("curves do not parse ({e})"))?,
    };
    let names = INPUT_COLUMNS.iter().chain(OUTPUT_COLUMNS).copied();
    let cells = names.zip(&row[3..]).map(|(c, text)| (c, cell(c, text)));
    let record = Record::from_cells(cells);
    Ok(StoredPoint {
        key: row[0].to_string(),
        record,
        traces,
        seconds,
    })
}

/// The cells of one CSV row as the csv crate's writer quotes them (a cell holding `,`, `"`
/// or a line break is quoted, `"` doubled): a one-row splitter, as building a csv reader for
/// each row cost a sixth of a 10⁵-point run.
fn split(row: &[u8]) -> Option<Vec<Cow<'_, str>>> {
    let text = std::str::from_utf8(row).ok()?;
    let mut cells = Vec::with_capacity(INPUT_COLUMNS.len() + OUTPUT_COLUMNS.len() + 3);
    let mut rest = text;
    loop {
        if let Some(quoted) = rest.strip_prefix('"') {
            let mut cell = String::new();
            let mut tail = quoted;
            loop {
                let end = tail.find('"')?;
                cell.push_str(&tail[..end]);
                tail = &tail[end + 1..];
                match tail.strip_prefix('"') {
                    Some(more) => {
                        cell.push('"');
                        tail = more;
                    }
                    None => break,
                }
            }
            cells.push(Cow::Owned(cell));
            match tail.strip_prefix(',') {
                Some(more) => rest = more,
                None if tail.is_empty() => return Some(cells),
                None => return None,
            }
        } else {
            match rest.find(',') {
                Some(end) => {
                    cells.push(Cow::Borrowed(&rest[..end]));
                    rest = &rest[end + 1..];
                }
                None => {
                    cells.push(Cow::Borrowed(rest));
                    return Some(cells);
                }
            }
        }
    }
}

/// Where a row lies.
#[derive(Debug, Clone, Copy)]
struct Place {
    segment: u32,
    offset: u64,
    len: u32,
}

/// A segment file and its writer's state.
#[derive(Debug)]
struct Segment {
    path: PathBuf,
    file: File,
    /// Its writer is done (or dead on this host): compaction may merge it.
    finished: bool,
}

/// The points of a run directory, indexed by key: opened once per run or collect.
#[derive(Debug)]
pub struct Store {
    dir: PathBuf,
    segments: Vec<Segment>,
    /// The last intact row of each key.
    rows: HashMap<u64, Place>,
    /// Rows that fail their checksum, by the key they read as: where, and why.
    damaged: HashMap<u64, String>,
    /// Whether compaction has something to do besides merging (damaged or repeated rows).
    untidy: bool,
}

/// The name a segment of `dir` gets when its writer is done.
fn finished_name(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let name = name
        .unwrap_or_default()
        .replace(&format!("{OPEN}{SEGMENT}"), SEGMENT);
    path.with_file_name(name)
}

/// Whether the open segment `name` belongs to a dead process of this host
/// (`HOST.PID.N.open.csv`).
fn abandoned(name: &str) -> bool {
    let mut parts = name.split('.');
    let (h, pid) = (
        parts.next(),
        parts.next().and_then(|p| p.parse::<u32>().ok()),
    );
    h == Some(host().as_str()) && pid.is_some_and(|p| p != std::process::id() && !alive(p))
}

impl Store {
    /// Index every segment of `dir/points` (none is fine). Rows that fail their checksum
    /// are remembered as damaged; a torn last row (a kill or a full disk mid-write) is
    /// ignored; a segment whose header is not this build's columns is left alone.
    ///
    /// # Errors
    /// An OS error reading the directory or a segment, naming it.
    pub fn open(dir: &Path) -> Result<Store, CliError> {
        let points = dir.join("points");
        let mut store = Store {
            dir: dir.to_path_buf(),
            segments: Vec::new(),
            rows: HashMap::new(),
            damaged: HashMap::new(),
            untidy: false,
        };
        let entries = match std::fs::read_dir(&points) {
            Ok(e) => e,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(store),
            Err(e) => return Err(CliError::io(&points, "listing the point store", &e)),
        };
        let mut names: Vec<String> = entries
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(SEGMENT) && !n.contains(".tmp."))
            .collect();
        names.sort();
        let header = header();
        for name in names {
            let path = points.join(&name);
            let file =
                File::open(&path).map_err(|e| CliError::io(&path, "opening the segment", &e))?;
            let mut reader = BufReader::with_capacity(1 << 20, &file);
            let mut line = Vec::new();
            let read = |r: &mut BufReader<&File>, line: &mut Vec<u8>| {
                line.clear();
                r.read_until(b'\n', line)
                    .map_err(|e| CliError::io(&path, "reading the segment", &e))
            };
            let mut offset = read(&mut reader, &mut line)? as u64;
            // a header torn by a kill is an empty segment; another build's columns are not
            // ours to read or merge
            if line != header.as_bytes() && !header.as_bytes().starts_with(&line) {
                continue;
            }
            let open = name.ends_with(&format!("{OPEN}{SEGMENT}"));
            let segment = store.segments.len() as u32;
            let mut number = 1u64;
            loop {
                let n = read(&mut reader, &mut line)?;
                if n == 0 || line.last() != Some(&b'\n') {
                    break; // the end, or a torn last row
                }
                number += 1;
                let row = &line[..n - 1];
                match row_key(row) {
                    Some((key, _)) if intact(row) => {
                        let place = Place {
                            segment,
                            offset,
                            len: row.len() as u32,
                        };
                        store.untidy |= store.rows.insert(key, place).is_some();
                        store.damaged.remove(&key);
                    }
                    found => {
                        store.untidy = true;
                        let why = format!(
                            "{} line {number}: does not match its checksum (edited by hand, or \
                             corrupted on disk)",
                            path.display()
                        );
                        match found {
                            Some((key, _)) if !store.rows.contains_key(&key) => {
                                store.damaged.insert(key, why);
                            }
                            Some(_) => {}
                            None => eprintln!("deltac: warning: {why}; ignored"),
                        }
                    }
                }
                offset += n as u64;
            }
            store.segments.push(Segment {
                path,
                file,
                finished: !open || abandoned(&name),
            });
        }
        Ok(store)
    }

    /// The number of keys with an intact row.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether no point is stored.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The bytes of a row, without its newline.
    fn row(&self, place: Place) -> Result<Vec<u8>, CliError> {
        let segment = &self.segments[place.segment as usize];
        let mut bytes = vec![0; place.len as usize];
        segment
            .file
            .read_exact_at(&mut bytes, place.offset)
            .map_err(|e| CliError::io(&segment.path, "reading a stored point", &e))?;
        Ok(bytes)
    }

    /// The point with `key` (16 hex digits), checked against its planned `inputs`
    /// ([`points::validate`]); a damaged row is [`Found::Invalid`], saying where it lies.
    ///
    /// # Errors
    /// An OS error reading its segment.
    pub fn read(&self, key: &str, inputs: &Record) -> Result<Found, CliError> {
        let Ok(k) = u64::from_str_radix(key, 16) else {
            return Ok(Found::Absent);
        };
        let Some(&place) = self.rows.get(&k) else {
            return Ok(match self.damaged.get(&k) {
                Some(why) => Found::Invalid(why.clone()),
                None => Found::Absent,
            });
        };
        let where_ = || {
            format!(
                "{} (point {key})",
                self.segments[place.segment as usize].path.display()
            )
        };
        let p = match decode(&self.row(place)?) {
            Ok(p) => p,
            Err(why) => return Ok(Found::Invalid(format!("{}: {why}", where_()))),
        };
        Ok(match points::validate(&p, key, inputs) {
            Ok(()) => Found::Valid(p),
            Err(why) => Found::Invalid(format!("{}: {why}", where_())),
        })
    }

    /// Merge the finished segments (and those of dead processes of this host) into one,
    /// keeping the last intact row of each key, then remove them. Only a holder of the
    /// directory's lock calls it; a live writer's segment is left as it is. Kill-safe: the
    /// merged segment appears whole (temporary, then rename) before anything is removed.
    ///
    /// # Errors
    /// An OS error, naming the file.
    pub fn compact(self) -> Result<(), CliError> {
        let merge: Vec<u32> = (0..self.segments.len() as u32)
            .filter(|&s| self.segments[s as usize].finished)
            .collect();
        if merge.len() < 2 && !(self.untidy && merge.len() == 1) {
            return Ok(());
        }
        let mut places: Vec<Place> = self
            .rows
            .values()
            .filter(|p| self.segments[p.segment as usize].finished)
            .copied()
            .collect();
        places.sort_by_key(|p| (p.segment, p.offset));
        let merged = create_segment(&self.dir)?;
        let failed = |e: std::io::Error| {
            let _ = std::fs::remove_file(&merged.path);
            CliError::io(&merged.path, "writing the merged segment", &e)
        };
        let mut out = std::io::BufWriter::with_capacity(1 << 20, &merged.file);
        for place in places {
            let mut row = self.row(place)?;
            row.push(b'\n');
            out.write_all(&row).map_err(failed)?;
        }
        out.flush().map_err(failed)?;
        drop(out);
        finish_segment(merged)?;
        for s in merge {
            let path = &self.segments[s as usize].path;
            match std::fs::remove_file(path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(CliError::io(path, "removing a merged segment", &e));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// A segment this process appends to: created at its first row, renamed to its finished
/// name by [`Appender::finish`]. Rows from many threads are whole lines, one `write` each.
#[derive(Debug)]
pub struct Appender {
    dir: PathBuf,
    state: Mutex<Option<Writing>>,
}

/// The segment being written.
#[derive(Debug)]
struct Writing {
    path: PathBuf,
    file: File,
    /// Bytes of whole rows written.
    len: u64,
    /// A write failed: the segment was cut back to its whole rows and takes no more.
    failed: bool,
}

/// Create this process's next segment of `dir/points`, `HOST.PID.N.open.csv`, with its
/// header.
fn create_segment(dir: &Path) -> Result<Writing, CliError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let points = dir.join("points");
    std::fs::create_dir_all(&points)
        .map_err(|e| CliError::io(&points, "creating the point store", &e))?;
    let (path, mut file) = loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let name = format!("{}.{}.{n}{OPEN}{SEGMENT}", host(), std::process::id());
        let path = points.join(name);
        if finished_name(&path).exists() {
            continue;
        }
        match std::fs::OpenOptions::new()
            .append(true)
            .create_new(true)
            .open(&path)
        {
            Ok(file) => break (path, file),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => {
                return Err(CliError::io(
                    &path,
                    "creating a segment of the point store",
                    &e,
                ));
            }
        }
    };
    let header = header();
    if let Err(e) = file.write_all(header.as_bytes()) {
        let _ = std::fs::remove_file(&path);
        return Err(CliError::io(&path, "writing a segment's header", &e));
    }
    Ok(Writing {
        path,
        file,
        len: header.len() as u64,
        failed: false,
    })
}

/// Rename a written segment to its finished name.
fn finish_segment(w: Writing) -> Result<(), CliError> {
    drop(w.file);
    std::fs::rename(&w.path, finished_name(&w.path))
        .map_err(|e| CliError::io(&w.path, "finishing the segment", &e))
}

impl Appender {
    /// An appender for `dir/points` (nothing is created until the first row).
    pub fn new(dir: &Path) -> Appender {
        Appender {
            dir: dir.to_path_buf(),
            state: Mutex::new(None),
        }
    }

    /// Append the row of `p`.
    ///
    /// # Errors
    /// An OS error (a full disk: the segment is cut back to its whole rows, and later rows
    /// are refused), naming the segment and the point.
    pub fn append(&self, p: &StoredPoint) -> Result<(), CliError> {
        let line = encode(p).map_err(|e| CliError::output(&self.dir, e))?;
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        if state.is_none() {
            *state = Some(create_segment(&self.dir)?);
        }
        let Some(w) = state.as_mut() else {
            unreachable!("the segment was just created")
        };
        if w.failed {
            return Err(CliError::output(
                &w.path,
                format!("not storing point {}: an earlier write failed", p.key),
            ));
        }
        if let Err(e) = w.file.write_all(&line) {
            w.failed = true;
            let _ = w.file.set_len(w.len);
            return Err(CliError::io(
                &w.path,
                &format!("storing point {}", p.key),
                &e,
            ));
        }
        w.len += line.len() as u64;
        Ok(())
    }

    /// Mark the segment finished (rename it), if one was created.
    ///
    /// # Errors
    /// An OS error, naming the segment.
    pub fn finish(self) -> Result<(), CliError> {
        let state = self.state.into_inner().unwrap_or_else(|e| e.into_inner());
        state.map_or(Ok(()), finish_segment)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(key: &str) -> StoredPoint {
        let mut record = Record::default();
        record.set("preset", Scalar::text("wmap7"));
        record.set("z_c", Scalar::Num(0.5));
        record.set("shell_count", Scalar::Int(1000));
        record.set("initial_file", Scalar::text("12,\"3\".csv"));
        record.set("concentration", Scalar::text("diemer19"));
        record.set("delta_c", Scalar::Num(1.0 / 3.0));
        record.set("steps", Scalar::Int(7));
        let mut traces = crate::traces::Traces::new();
        traces.insert("x".into(), vec![(0.1, 2.0)]);
        StoredPoint {
            key: key.to_string(),
            record,
            traces,
            seconds: 0.25,
        }
    }

    #[test]
    fn rows_round_trip_and_any_changed_byte_is_found() {
        let p = point("0123456789abcdef");
        let line = encode(&p).unwrap();
        assert_eq!(line.last(), Some(&b'\n'));
        let row = &line[..line.len() - 1];
        let back = decode(row).unwrap();
        assert_eq!(
            encode(&back).unwrap(),
            line,
            "decode ∘ encode is the identity"
        );
        assert_eq!(back.record.get("shell_count"), &Scalar::Int(1000));
        assert_eq!(
            back.record.get("initial_file"),
            &Scalar::text("12,\"3\".csv")
        );
        assert_eq!(back.record.get("delta_c"), &Scalar::Num(1.0 / 3.0));
        // FNV-1a/64 changes under any one-byte change: every byte of the row is covered
        for i in 0..row.len() {
            let mut bad = row.to_vec();
            bad[i] ^= 0x01;
            assert!(decode(&bad).is_err(), "byte {i} flipped unnoticed");
        }
    }

    proptest::proptest! {
        /// Any finite number and any count read back as what was written, bit for bit.
        #[test]
        fn cells_keep_their_type_and_bits(bits in proptest::prelude::any::<u64>(), n in proptest::prelude::any::<u64>()) {
            let x = f64::from_bits(bits);
            proptest::prop_assume!(x.is_finite());
            proptest::prop_assert_eq!(cell("delta_c", &Scalar::Num(x).csv()), Scalar::Num(x));
            proptest::prop_assert_eq!(cell("steps", &Scalar::Int(n).csv()), Scalar::Int(n));
        }
    }

    #[test]
    fn a_store_keeps_the_last_intact_row_and_ignores_a_torn_one() {
        let dir = std::env::temp_dir().join(format!("deltac-unit-store-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut first = point("0000000000000001");
        let a = Appender::new(&dir);
        a.append(&first).unwrap();
        first.seconds = 9.0;
        a.append(&first).unwrap();
        a.append(&point("0000000000000002")).unwrap();
        a.finish().unwrap();
        // a second writer, killed mid-row
        let b = Appender::new(&dir);
        b.append(&point("0000000000000003")).unwrap();
        let torn = {
            let s = b.state.lock().unwrap();
            s.as_ref().unwrap().path.clone()
        };
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&torn)
            .unwrap();
        f.write_all(&encode(&point("0000000000000004")).unwrap()[..40])
            .unwrap();
        drop(b);
        let store = Store::open(&dir).unwrap();
        assert_eq!(store.len(), 3);
        let inputs = first.record.clone();
        let found = |s: &Store, k: &str| match s.read(k, &inputs).unwrap() {
            Found::Valid(p) => Some(p.seconds),
            _ => None,
        };
        assert_eq!(found(&store, "0000000000000001"), Some(9.0));
        assert_eq!(found(&store, "0000000000000004"), None);
        // the open segment is this live process's: compaction merges only the finished one
        store.compact().unwrap();
        let again = Store::open(&dir).unwrap();
        assert_eq!(again.len(), 3);
        assert_eq!(found(&again, "0000000000000001"), Some(9.0));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
