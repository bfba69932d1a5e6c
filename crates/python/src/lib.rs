//! `deltac._core`: the compiled half of the Python package `deltac`.
//!
//! Every evaluation goes through the CLI's own path: the Python layer writes a run-file table
//! (the `[cosmology]`, `[collapse]`, `[initial]`, `[final]` and `[shells]` sections of a run
//! file), [`run_file`] turns it into TOML text, `deltac_cli::resolve` validates it with the
//! CLI's messages and `deltac_cli::evaluate` runs the library, so the numbers are those of
//! `deltac run` by construction. In-memory tables (`TableProfile`, `TableHalo`) replace a
//! placeholder profile after validation ([`tables`]). Work runs on a worker thread with the
//! GIL released, over all cores; the caller polls for Ctrl-C ([`worker`]).

mod convert;
mod errors;
mod helpers;
mod tables;
mod worker;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, PoisonError};

use pyo3::prelude::*;
use pyo3::types::PyDict;

use deltac_cli::output::Record;
use deltac_cli::resolve::{self, Loaded, Overrides};
use deltac_cli::run::{self, Planned, RunOptions};

use crate::errors::{Failure, Messages};
use crate::tables::Tables;

/// The name a run file built in Python goes by (it has no file).
const PYTHON_RUN: &str = "<python>";

/// Parses a run-file table given as a Python dict.
fn loaded_from_dict(config: &Bound<'_, PyDict>, base_dir: PathBuf) -> Result<Loaded, Failure> {
    let text = convert::run_file(config)?;
    resolve::parse(Path::new(PYTHON_RUN), &text, base_dir).map_err(Failure::Cli)
}

/// The run's points, in sweep order, with the in-memory tables put in place.
fn planned(loaded: &Loaded, tables: &Tables) -> Result<Vec<Planned>, Failure> {
    let plan = run::plan(loaded, Overrides::default()).map_err(Failure::Cli)?;
    Ok(plan.into_iter().map(|p| tables.apply(p)).collect())
}

/// Every point evaluated as `deltac run` does, as the points of `results.json`; stops
/// between points once `cancel` is set.
fn evaluate_all(
    loaded: &Loaded,
    plan: &[Planned],
    cancel: &AtomicBool,
) -> Result<Vec<Record>, Failure> {
    let eval = shared_evaluator(plan.len());
    run::records(loaded, plan, &eval, cancel)
        .map_err(Failure::Cli)?
        .ok_or(Failure::Cancelled)
}

/// Points an evaluator serves before it is replaced by a fresh one: it remembers every
/// context and turn-around mapping it computed (a few kB each), so a long session's memory
/// stays bounded while loops of scalar calls still share them.
const EVALUATOR_POINTS: usize = 20_000;

/// The evaluator shared by successive calls (sharing never changes a number, see
/// `deltac::Evaluator`), with the points it has served.
static EVALUATOR: Mutex<Option<(Arc<deltac::Evaluator>, usize)>> = Mutex::new(None);

/// The shared evaluator, for `points` more points.
fn shared_evaluator(points: usize) -> Arc<deltac::Evaluator> {
    let mut slot = EVALUATOR.lock().unwrap_or_else(PoisonError::into_inner);
    let (eval, served) = match slot.take() {
        Some((e, n)) if n + points <= EVALUATOR_POINTS => (e, n + points),
        _ => (Arc::new(deltac::Evaluator::new()), points),
    };
    *slot = Some((eval.clone(), served));
    eval
}

/// Validates a run-file table and returns the input columns of each point (nothing is
/// evaluated).
#[pyfunction]
#[pyo3(signature = (config, base_dir, initial_table=None, final_table=None))]
fn plan(
    py: Python<'_>,
    config: &Bound<'_, PyDict>,
    base_dir: PathBuf,
    initial_table: Option<(Vec<f64>, Vec<f64>)>,
    final_table: Option<(Vec<f64>, Vec<f64>)>,
) -> PyResult<Vec<Py<PyDict>>> {
    let msgs = Messages::Python;
    let tables = Tables::new(initial_table, final_table).map_err(|e| e.to_py(msgs))?;
    let loaded = loaded_from_dict(config, base_dir).map_err(|e| e.to_py(msgs))?;
    let plan = planned(&loaded, &tables).map_err(|e| e.to_py(msgs))?;
    plan.iter()
        .map(|p| convert::record_to_dict(py, &p.inputs))
        .collect()
}

/// Evaluates every point of a run-file table (a dict, or the text of a run file read from
/// `file`) and returns the points of `results.json`.
#[pyfunction]
#[pyo3(signature = (config, base_dir, initial_table=None, final_table=None))]
fn records(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    base_dir: PathBuf,
    initial_table: Option<(Vec<f64>, Vec<f64>)>,
    final_table: Option<(Vec<f64>, Vec<f64>)>,
) -> PyResult<Vec<Py<PyDict>>> {
    let (loaded, msgs) = loaded_from(config, base_dir)?;
    let tables = Tables::new(initial_table, final_table).map_err(|e| e.to_py(msgs))?;
    let recs = worker::run(py, msgs, move |cancel| {
        let plan = planned(&loaded, &tables)?;
        evaluate_all(&loaded, &plan, cancel)
    })?;
    recs.iter()
        .map(|r| convert::record_to_dict(py, r))
        .collect()
}

/// `deltac run` into the directory `out`: the run's `resolved.toml`, point files, results
/// and figure, exactly as the CLI writes them. Returns the directory.
#[pyfunction]
fn run_dir(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    base_dir: PathBuf,
    out: PathBuf,
) -> PyResult<PathBuf> {
    let (loaded, msgs) = loaded_from(config, base_dir)?;
    let opts = RunOptions {
        out: Some(out),
        shard: deltac_cli::points::Shard::WHOLE,
        threads: None,
        overrides: Overrides::default(),
        no_plots: false,
        quiet: true,
        max_cost: None,
    };
    worker::run(py, msgs, move |_cancel| {
        run::run_loaded(&loaded, &opts)
            .map(|s| s.dir)
            .map_err(Failure::Cli)
    })
}

/// A run file from a path (`str` or `os.PathLike`) or a dict, with the messages to use.
fn loaded_from(config: &Bound<'_, PyAny>, base_dir: PathBuf) -> PyResult<(Loaded, Messages)> {
    if let Ok(dict) = config.cast::<PyDict>() {
        let msgs = Messages::Python;
        return loaded_from_dict(dict, base_dir)
            .map(|l| (l, msgs))
            .map_err(|e| e.to_py(msgs));
    }
    let path: PathBuf = config.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "config: expected a run-file path or a dict, got {}",
            errors::type_name(config)
        ))
    })?;
    let msgs = Messages::Cli;
    resolve::load(&path)
        .map(|l| (l, msgs))
        .map_err(|e| Failure::Cli(e).to_py(msgs))
}

/// The flag a worker checks between points, shared with the thread that polls for Ctrl-C.
type Cancel = Arc<AtomicBool>;

/// The module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(records, m)?)?;
    m.add_function(wrap_pyfunction!(run_dir, m)?)?;
    m.add_function(wrap_pyfunction!(helpers::growth, m)?)?;
    m.add_function(wrap_pyfunction!(helpers::watson_rescaling, m)?)?;
    Ok(())
}
