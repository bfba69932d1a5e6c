//! Long computations off the Python thread: the work runs on a worker thread (and from there
//! on rayon's pool, all cores) with the GIL released, while the calling thread wakes every
//! [`POLL`] to run Python's signal handlers. On Ctrl-C it sets the worker's cancel flag —
//! checked before each point, so no new point starts — and raises `KeyboardInterrupt` at
//! once; a point already running (a shell simulation has no cancel hook yet) finishes in the
//! background and its result is dropped. A panic in the library becomes a `RuntimeError`.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use pyo3::prelude::*;

use crate::Cancel;
use crate::errors::{Failure, Messages};

/// How often the caller checks for Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a worker thread; its result, or the exception it or Ctrl-C raises.
pub(crate) fn run<T, F>(py: Python<'_>, msgs: Messages, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(&AtomicBool) -> Result<T, Failure> + Send + 'static,
{
    let cancel = Cancel::default();
    let flag = cancel.clone();
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("deltac-worker".into())
        .spawn(move || {
            let result = catch_unwind(AssertUnwindSafe(|| work(&flag)))
                .unwrap_or_else(|p| Err(Failure::Panic(panic_message(p.as_ref()))));
            // The caller may have gone (Ctrl-C): nobody to tell.
            let _ = tx.send(result);
        })
        .map_err(|e| Failure::Panic(format!("cannot start a worker thread: {e}")).to_py(msgs))?;
    let mut rx = rx;
    loop {
        let (back, received) = py.detach(move || {
            let r = rx.recv_timeout(POLL);
            (rx, r)
        });
        rx = back;
        match received {
            Ok(result) => return result.map_err(|e| e.to_py(msgs)),
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    return Err(interrupt);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(Failure::Panic("the worker thread vanished".into()).to_py(msgs));
            }
        }
    }
}

/// The text of a panic payload.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".to_string())
}
