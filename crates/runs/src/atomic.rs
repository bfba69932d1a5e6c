//! Files that appear whole or not at all, under names unique across hosts.
//!
//! A file is written to `NAME.tmp.<host>.<pid>.<n>` (host name, process id and a per-process
//! counter, so shards on different nodes of a shared filesystem never share a temporary) and
//! renamed into place. [`clean_temporaries`] removes the temporaries a killed process of this
//! host left behind.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::CliError;

/// The marker between a file's name and the owner of its temporary.
const TMP_MARK: &str = ".tmp.";

/// This machine's host name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else `localhost`),
/// with anything but `[A-Za-z0-9-]` replaced by `-` so that it fits in a file name.
pub fn host() -> String {
    let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "localhost".to_string());
    let name: String = raw
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if name.is_empty() {
        "localhost".to_string()
    } else {
        name
    }
}

/// Whether process `pid` of this host is alive; `true` where it cannot be told (no `/proc`).
pub fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

/// A temporary name for `path`, unique across hosts, processes and calls.
fn temporary(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!("{TMP_MARK}{}.{}.{n}", host(), std::process::id()));
    PathBuf::from(tmp)
}

/// Write `bytes` to a fresh temporary beside `path` (creating the directory); returns its name.
fn stage(path: &Path, bytes: &[u8]) -> Result<PathBuf, CliError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::io(dir, "creating the directory", &e))?;
    }
    let tmp = temporary(path);
    std::fs::write(&tmp, bytes).map_err(|e| {
        // a full disk must not leave a partial temporary behind
        let _ = std::fs::remove_file(&tmp);
        CliError::io(path, "writing", &e)
    })?;
    Ok(tmp)
}

/// Write `bytes` to `path` atomically (temporary name, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let tmp = stage(path, bytes)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        CliError::io(path, "moving the written temporary into place", &e)
    })
}

/// A file written through a temporary beside `path`: [`Staged::commit`] renames it into
/// place; dropped uncommitted (an error on the way), the temporary is removed.
#[derive(Debug)]
pub struct Staged {
    path: PathBuf,
    tmp: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
}

impl Staged {
    /// Start writing `path` (creating its directory).
    ///
    /// # Errors
    /// An OS error, naming `path`.
    pub fn create(path: &Path) -> Result<Staged, CliError> {
        let tmp = stage(path, b"")?;
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(&tmp)
            .map_err(|e| CliError::io(path, "writing", &e))?;
        Ok(Staged {
            path: path.to_path_buf(),
            tmp,
            file: Some(std::io::BufWriter::with_capacity(1 << 20, file)),
        })
    }

    /// The file's final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The buffered temporary to write into.
    pub fn writer(&mut self) -> &mut std::io::BufWriter<std::fs::File> {
        self.file
            .as_mut()
            .expect("a staged file is open until committed")
    }

    /// An OS error while writing, naming the final path.
    pub fn error(&self, e: &std::io::Error) -> CliError {
        CliError::io(&self.path, "writing", e)
    }

    /// Flush and rename the temporary into place.
    ///
    /// # Errors
    /// An OS error (the temporary is removed), naming the final path.
    pub fn commit(mut self) -> Result<(), CliError> {
        use std::io::Write as _;
        let mut file = self.file.take().expect("committed once");
        if let Err(e) = file.flush() {
            drop(file);
            let _ = std::fs::remove_file(&self.tmp);
            return Err(self.error(&e));
        }
        drop(file);
        std::fs::rename(&self.tmp, &self.path).map_err(|e| {
            let _ = std::fs::remove_file(&self.tmp);
            CliError::io(&self.path, "moving the written temporary into place", &e)
        })
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Create `path` holding `bytes` unless it exists, atomically (a hard link of a complete
/// temporary, which fails when the name is taken); `false` if it existed.
pub fn create_new(path: &Path, bytes: &[u8]) -> Result<bool, CliError> {
    let tmp = stage(path, bytes)?;
    let linked = std::fs::hard_link(&tmp, path);
    let _ = std::fs::remove_file(&tmp);
    match linked {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(false),
        Err(e) => Err(CliError::io(path, "creating", &e)),
    }
}

/// Remove the temporaries in `dir` that dead processes of this host left behind (those of
/// live processes and of other hosts are kept); returns how many were removed.
pub fn clean_temporaries(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let me = host();
    entries
        .filter_map(Result::ok)
        .filter(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            let Some((_, owner)) = name.rsplit_once(TMP_MARK) else {
                return false;
            };
            let mut parts = owner.rsplitn(3, '.');
            let (_n, pid, host) = (parts.next(), parts.next(), parts.next());
            let pid = pid.and_then(|p| p.parse::<u32>().ok());
            host == Some(me.as_str()) && pid.is_some_and(|p| !alive(p))
        })
        .filter(|e| std::fs::remove_file(e.path()).is_ok())
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporaries_are_unique_and_name_their_owner() {
        let p = Path::new("dir/results.json");
        let (a, b) = (temporary(p), temporary(p));
        assert_ne!(a, b);
        let owner = format!("{TMP_MARK}{}.{}.", host(), std::process::id());
        assert!(a.to_string_lossy().contains(&owner), "{}", a.display());
    }

    #[test]
    fn create_new_never_replaces() {
        let dir = std::env::temp_dir().join(format!("deltac-unit-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let p = dir.join("owned.toml");
        assert!(create_new(&p, b"first").unwrap());
        assert!(!create_new(&p, b"second").unwrap());
        assert_eq!(std::fs::read(&p).unwrap(), b"first");
        // a dead process's temporary is removed, a live one's (ours) is kept
        let dead = dir.join(format!("x.json{TMP_MARK}{}.4294967295.0", host()));
        let live = temporary(&dir.join("y.json"));
        std::fs::write(&dead, b"").unwrap();
        std::fs::write(&live, b"").unwrap();
        assert_eq!(clean_temporaries(&dir), 1);
        assert!(!dead.exists() && live.exists());
    }
}
