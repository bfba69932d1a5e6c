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

/// Age after which a lock file without an owner is garbage: its creator writes the owner
/// within microseconds of creating it, or removes it.
const UNWRITTEN_AGE: std::time::Duration = std::time::Duration::from_secs(2);

/// A held directory lock; dropping it releases the directory.
#[derive(Debug)]
pub struct Lock {
    path: PathBuf,
    token: String,
}

/// What a lock is held for, written after its owner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// A whole run or a collect: held until its results are in.
    Run,
    /// A shard's setup (`resolved.toml` and its shard record): held for milliseconds, so
    /// shards of one run on one `--out` wait for each other instead of failing, on one host
    /// or many.
    ShardSetup,
}

impl Purpose {
    fn name(self) -> &'static str {
        match self {
            Purpose::Run => "run",
            Purpose::ShardSetup => "shard-setup",
        }
    }
}

/// How long a shard waits for another writer's setup before giving up.
const SHARD_WAIT: std::time::Duration = std::time::Duration::from_secs(600);

/// Age after which another host's shard-setup lock is stale (its owner died mid-setup: a
/// setup writes two small files; planning, which can take a minute for 10⁶ points, happens
/// before the lock is taken).
const STALE_SETUP: std::time::Duration = std::time::Duration::from_secs(300);

/// The owner written in a lock file: host, pid and purpose (a lock of an older deltac has no
/// purpose: a run).
fn parse_owner(text: &str) -> Option<(&str, u32, Purpose)> {
    let mut it = text.split_whitespace();
    let host = it.next()?;
    let pid = it.next()?.parse().ok()?;
    let purpose = match it.next() {
        Some("shard-setup") => Purpose::ShardSetup,
        _ => Purpose::Run,
    };
    Some((host, pid, purpose))
}

impl Lock {
    /// Take the lock of run directory `dir` (created if absent) for a whole run or collect.
    ///
    /// # Errors
    /// [`CliError::Output`] naming the owner when another live process holds it.
    pub fn acquire(dir: &Path) -> Result<Lock, CliError> {
        Lock::acquire_for(dir, Purpose::Run)
    }

    /// Take the lock of `dir` for `purpose`. A shard's setup waits (up to [`SHARD_WAIT`])
    /// while another shard sets up, and takes over another host's setup lock older than
    /// [`STALE_SETUP`].
    ///
    /// # Errors
    /// [`CliError::Output`] naming the owner when another live process holds it for a run,
    /// or a setup outlasts the wait.
    pub fn acquire_for(dir: &Path, purpose: Purpose) -> Result<Lock, CliError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::io(dir, "creating the run directory", &e))?;
        let path = dir.join(".lock");
        let token = format!("{} {} {}\n", host(), std::process::id(), purpose.name());
        let started = std::time::Instant::now();
        let mut unreadable = 0;
        loop {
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
            let age = unwritten_for(&path);
            match parse_owner(&text) {
                Some((h, pid, _)) if h == host() && !alive(pid) => {
                    // stale: its owner died without releasing it
                    let _ = std::fs::remove_file(&path);
                }
                Some((h, _, Purpose::ShardSetup)) if h != host() && age >= STALE_SETUP => {
                    // another host's setup that never finished: its owner is gone
                    let _ = std::fs::remove_file(&path);
                }
                Some((_, _, Purpose::ShardSetup))
                    if purpose == Purpose::ShardSetup && started.elapsed() < SHARD_WAIT =>
                {
                    // another shard of the run sets up: wait for it
                    std::thread::sleep(std::time::Duration::from_millis(20));
                }
                Some((h, pid, held)) => {
                    let what = match held {
                        Purpose::Run => "another run or collect writes here",
                        Purpose::ShardSetup => "a shard is setting up here",
                    };
                    return Err(CliError::output(
                        dir,
                        format!(
                            "in use by deltac process {pid} on {h} ({what}); wait for it, use \
                             another --out, or delete {} if that process is gone",
                            path.display()
                        ),
                    ));
                }
                // garbage left by a creator that could not write it: take it over
                None if age >= UNWRITTEN_AGE => {
                    let _ = std::fs::remove_file(&path);
                }
                // being written by its creator this instant: look again
                None => {
                    unreadable += 1;
                    if unreadable > 1000 {
                        return Err(CliError::output(
                            &path,
                            "cannot take the directory lock (a lock file that stays unreadable)",
                        ));
                    }
                    std::thread::sleep(std::time::Duration::from_millis(2));
                }
            }
        }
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
        // a lock file holding `text`, last written `age` ago
        let aged = |text: &str, age: std::time::Duration| {
            std::fs::write(dir.join(".lock"), text).unwrap();
            std::fs::File::options()
                .write(true)
                .open(dir.join(".lock"))
                .unwrap()
                .set_modified(std::time::SystemTime::now() - age)
                .unwrap();
        };
        // an empty lock (a full disk while it was written) is taken over once it is old
        aged("", 2 * UNWRITTEN_AGE);
        let taken = Lock::acquire(&dir).unwrap();
        drop(taken);
        assert!(!dir.join(".lock").exists());
        // a shard waits for another shard's setup, here or on another host
        let setup = Lock::acquire_for(&dir, Purpose::ShardSetup).unwrap();
        let waiter = std::thread::spawn({
            let dir = dir.clone();
            move || Lock::acquire_for(&dir, Purpose::ShardSetup).map(drop)
        });
        std::thread::sleep(std::time::Duration::from_millis(100));
        drop(setup);
        waiter.join().unwrap().unwrap();
        // another host's setup lock older than STALE_SETUP is taken over; a run's is not
        aged("elsewhere 1 shard-setup\n", 2 * STALE_SETUP);
        drop(Lock::acquire_for(&dir, Purpose::ShardSetup).unwrap());
        aged("elsewhere 1 run\n", 2 * STALE_SETUP);
        let e = Lock::acquire_for(&dir, Purpose::ShardSetup)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("on elsewhere (another run or collect writes here)"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
