//! One writer per run directory: `DIR/.lock`, created with `create_new`, holding
//! `host pid` of its owner; removed when the owner is done.
//!
//! A lock whose owner is a dead process of this host (a run killed with `kill -9`) is stale and
//! taken over; a lock of a live process, or of another host (whose processes cannot be seen
//! from here), is an error naming its owner and the file to delete if that owner is gone.
//! A lock file that holds no owner (its creator could not write it: a full disk, or a kill
//! between the two steps) is removed by its creator when the write fails, and taken over by
//! anyone once it is older than [`UNWRITTEN_AGE`], so no run has to delete it by hand.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::atomic::{alive, host};
use crate::error::CliError;

/// How often a stale lock is taken over before giving up (another process racing for it).
const TAKEOVER_TRIES: usize = 3;

/// Age after which a lock file without an owner is garbage: its creator writes the owner
/// within microseconds of creating it, or removes it.
const UNWRITTEN_AGE: std::time::Duration = std::time::Duration::from_secs(2);

/// A held directory lock; dropping it releases the directory.
#[derive(Debug)]
pub struct Lock {
    path: PathBuf,
    token: String,
}

/// The owner written in a lock file.
fn parse_owner(text: &str) -> Option<(&str, u32)> {
    let mut it = text.split_whitespace();
    let host = it.next()?;
    let pid = it.next()?.parse().ok()?;
    Some((host, pid))
}

impl Lock {
    /// Take the lock of run directory `dir` (created if absent).
    ///
    /// # Errors
    /// [`CliError::Output`] naming the owner when another live process holds it.
    pub fn acquire(dir: &Path) -> Result<Lock, CliError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::io(dir, "creating the run directory", &e))?;
        let path = dir.join(".lock");
        let token = format!("{} {}\n", host(), std::process::id());
        for _ in 0..TAKEOVER_TRIES {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    if let Err(e) = f.write_all(token.as_bytes()).and_then(|()| f.sync_all()) {
                        drop(f);
                        let _ = std::fs::remove_file(&path);
                        return Err(CliError::output(&path, format!("writing the lock: {e}")));
                    }
                    return Ok(Lock { path, token });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => return Err(CliError::io(&path, "creating the lock", &e)),
            }
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            match parse_owner(&text) {
                Some((h, pid)) if h == host() && !alive(pid) => {
                    // stale: its owner died without releasing it
                    let _ = std::fs::remove_file(&path);
                }
                Some((h, pid)) => {
                    return Err(CliError::output(
                        dir,
                        format!(
                            "in use by deltac process {pid} on {h} (another run or collect writes here); \
                             wait for it, use another --out, or delete {} if that process is gone",
                            path.display()
                        ),
                    ));
                }
                // garbage left by a creator that could not write it: take it over
                None if unwritten_for(&path) >= UNWRITTEN_AGE => {
                    let _ = std::fs::remove_file(&path);
                }
                // being written by its creator this instant: look again
                None => std::thread::sleep(std::time::Duration::from_millis(20)),
            }
        }
        Err(CliError::output(
            &path,
            "cannot take the directory lock (unreadable lock file); delete it if no deltac runs here",
        ))
    }
}

/// How long the lock file at `path` has gone unchanged (zero when that cannot be told).
fn unwritten_for(path: &Path) -> std::time::Duration {
    std::fs::metadata(path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.elapsed().ok())
        .unwrap_or_default()
}

impl Drop for Lock {
    fn drop(&mut self) {
        if std::fs::read_to_string(&self.path).is_ok_and(|t| t == self.token) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_lock_refuses_a_second_writer_and_a_dead_owner_is_taken_over() {
        let dir = std::env::temp_dir().join(format!("deltac-unit-lock-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let held = Lock::acquire(&dir).unwrap();
        let e = Lock::acquire(&dir).unwrap_err().to_string();
        assert!(
            e.contains(&format!("process {}", std::process::id())),
            "{e}"
        );
        drop(held);
        assert!(!dir.join(".lock").exists());
        // pid 4294967295 never exists: a stale lock of this host
        std::fs::write(dir.join(".lock"), format!("{} 4294967295\n", host())).unwrap();
        let taken = Lock::acquire(&dir).unwrap();
        drop(taken);
        // another host's lock cannot be judged from here
        std::fs::write(dir.join(".lock"), "elsewhere 1\n").unwrap();
        let e = Lock::acquire(&dir).unwrap_err().to_string();
        assert!(e.contains("on elsewhere"), "{e}");
        // an empty lock (a full disk while it was written) is taken over once it is old
        std::fs::write(dir.join(".lock"), "").unwrap();
        let old = std::time::SystemTime::now() - 2 * UNWRITTEN_AGE;
        std::fs::File::options()
            .write(true)
            .open(dir.join(".lock"))
            .unwrap()
            .set_modified(old)
            .unwrap();
        let taken = Lock::acquire(&dir).unwrap();
        drop(taken);
        assert!(!dir.join(".lock").exists());
    }
}
