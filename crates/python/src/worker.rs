//! Where a call's work runs.
//!
//! - A short call (one element that cannot run the shell code or a ν solve) runs on the
//!   calling thread: no thread to start, microseconds.
//! - A long call runs on a worker thread, and from there on a rayon pool of `threads`
//!   threads, while the calling thread wakes every [`POLL`] to run Python's signal handlers.
//!   On Ctrl-C it sets the call's cancel flag, which every element checks before it starts
//!   and every shell simulation checks at each step (`deltac::Request::cancel`), and raises
//!   `KeyboardInterrupt`.
//! - Fork safety: the pools and the shared evaluator belong to the process that made them.
//!   A forked child (multiprocessing's default on Linux) has none of the parent's threads,
//!   so a pool inherited from the parent would wait forever; each call checks the process
//!   id and a child builds its own pools and evaluator (the parent's are left untouched,
//!   never dropped, in the child).
//!
//! A panic in the library becomes a `RuntimeError`.

use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors::Failure;

/// How often the caller checks for Ctrl-C.
const POLL: Duration = Duration::from_millis(20);

/// Values each kind of intermediate the shared evaluator remembers
/// (`deltac::Evaluator::bounded`): a context is a few hundred bytes, so this keeps a
/// session's memory to tens of MB while loops of calls at one z_c share everything.
const EVALUATOR_BOUND: usize = 10_000;

/// What a process owns: its id, its evaluator and its pools by thread count.
struct Owned {
    pid: u32,
    evaluator: Arc<deltac::Evaluator>,
    pools: HashMap<usize, Arc<rayon::ThreadPool>>,
}

static OWNED: Mutex<Option<Owned>> = Mutex::new(None);

/// Runs `f` on this process's state, made afresh in a new (forked) process.
fn owned<T>(f: impl FnOnce(&mut Owned) -> T) -> T {
    let mut slot = OWNED.lock().unwrap_or_else(PoisonError::into_inner);
    let pid = std::process::id();
    if slot.as_ref().is_none_or(|o| o.pid != pid) {
        // An inherited state's threads are the parent's: never touch (or drop) it here.
        if let Some(inherited) = slot.take() {
            std::mem::forget(inherited);
        }
        *slot = Some(Owned {
            pid,
            evaluator: Arc::new(deltac::Evaluator::bounded(EVALUATOR_BOUND)),
            pools: HashMap::new(),
        });
    }
    f(slot.as_mut().unwrap_or_else(|| unreachable!("set above")))
}

/// The shared evaluator of this process (sharing never changes a number).
pub(crate) fn evaluator() -> Arc<deltac::Evaluator> {
    owned(|o| o.evaluator.clone())
}

/// Forgets every remembered intermediate.
pub(crate) fn clear() {
    owned(|o| o.evaluator.clear());
}

/// The default thread count: `RAYON_NUM_THREADS` if set, else the cores this process may
/// use, read once (finding the cores reads the cgroup files, tens of µs).
pub(crate) fn default_threads() -> usize {
    static THREADS: OnceLock<usize> = OnceLock::new();
    *THREADS.get_or_init(|| {
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
            .filter(|&n| n > 0)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    })
}

/// The pool of `threads` threads. Long work always runs in one of these, even on one
/// thread: the library's own rayon iterators (the shell code's initial state) then stay in
/// this process's pool, never in rayon's global one, which a forked child cannot use.
fn pool(threads: usize) -> Result<Arc<rayon::ThreadPool>, Failure> {
    let threads = threads.max(1);
    owned(|o| {
        if let Some(p) = o.pools.get(&threads) {
            return Ok(p.clone());
        }
        let p = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("deltac-{i}"))
            .build()
            .map_err(|e| Failure::Panic(format!("cannot start {threads} threads: {e}")))?;
        let p = Arc::new(p);
        o.pools.insert(threads, p.clone());
        Ok(p)
    })
}

/// The cancel flag of a call.
pub(crate) type Cancel = Arc<AtomicBool>;

/// Runs `work` with the GIL released: on this thread when `long` is false, else on a worker
/// thread over a pool of `threads` (polling for Ctrl-C, see the module docs). `work` gets
/// the call's cancel flag and runs inside the pool, so its rayon iterators use it.
pub(crate) fn run<T, F>(py: Python<'_>, long: bool, threads: usize, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(&Cancel) -> Result<T, Failure> + Send + 'static,
{
    let cancel = Cancel::default();
    if !long {
        // Microseconds of work: releasing and retaking the GIL would cost more.
        return guarded(|| work(&cancel)).map_err(Failure::into_py);
    }
    let pool = pool(threads).map_err(Failure::into_py)?;
    let flag = cancel.clone();
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("deltac-worker".into())
        .spawn(move || {
            let result = guarded(|| pool.install(|| work(&flag)));
            // The caller may have gone (Ctrl-C): nobody to tell.
            let _ = tx.send(result);
        })
        .map_err(|e| Failure::Panic(format!("cannot start a worker thread: {e}")).into_py())?;
    let mut rx = rx;
    loop {
        let (back, received) = py.detach(move || {
            let r = rx.recv_timeout(POLL);
            (rx, r)
        });
        rx = back;
        match received {
            Ok(result) => return result.map_err(Failure::into_py),
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.store(true, std::sync::atomic::Ordering::Relaxed);
                    return Err(interrupt);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(Failure::Panic("the worker thread vanished".into()).into_py());
            }
        }
    }
}

/// `work`, with a panic turned into [`Failure::Panic`].
fn guarded<T>(work: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    catch_unwind(AssertUnwindSafe(work))
        .unwrap_or_else(|p| Err(Failure::Panic(panic_message(p.as_ref()))))
}

/// The text of a panic payload.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".to_string())
}
