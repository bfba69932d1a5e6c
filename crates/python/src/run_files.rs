//! `deltac.run(config)`: a run file (a path, or a dict with the run-file schema) evaluated
//! by the CLI's run-file layer, so its points are bit-identical to `deltac run`'s
//! `results.json`. Errors are the CLI's messages, naming run-file keys (for a path, exactly
//! what `deltac run` prints after `deltac: error: `).

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use deltac_runs::error::CliError;
use deltac_runs::resolve::{self, Loaded, Overrides};
use deltac_runs::run::{self, RunOptions};

use crate::errors::{Failure, type_name};
use crate::worker;

/// The name a run file built in Python goes by (it has no file).
const PYTHON_RUN: &str = "<python>";

/// The exception of a CLI error: `OSError` for files, `ValueError` for everything a run
/// file holds (a run file's wrong type is a bad file, not a wrong Python argument); `bare`
/// drops the file name and line.
fn cli_error(e: &CliError, bare: bool) -> PyErr {
    let text = if bare { bare_message(e) } else { e.to_string() };
    match e {
        CliError::Read { .. } | CliError::Output { .. } => PyOSError::new_err(text),
        _ => PyValueError::new_err(text),
    }
}

/// The CLI's one-line message without the run file's name and line, which mean nothing for
/// a dict.
fn bare_message(e: &CliError) -> String {
    match e {
        CliError::Invalid {
            key,
            value,
            allowed,
            ..
        } => format!("{key} = {value}: {allowed}"),
        CliError::Syntax { key, message, .. } => format!("{key}{message}"),
        CliError::Physics { what, message, .. } => format!("{what}: {message}"),
        CliError::Several { first, more } => {
            format!("{} (and {more} more failing point(s))", bare_message(first))
        }
        other => other.to_string(),
    }
}

/// A run file from a path (`str` or `os.PathLike`) or a dict; whether its messages drop the
/// file name (a dict).
fn loaded(config: &Bound<'_, PyAny>, base_dir: PathBuf) -> PyResult<(Loaded, bool)> {
    if let Ok(dict) = config.cast::<PyDict>() {
        let text = crate::convert::run_file(dict)?;
        return resolve::parse(Path::new(PYTHON_RUN), &text, base_dir)
            .map(|l| (l, true))
            .map_err(|e| cli_error(&e, true));
    }
    let path: PathBuf = config.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "config: expected a run-file path or a dict, got {}",
            type_name(config)
        ))
    })?;
    resolve::load(&path)
        .map(|l| (l, false))
        .map_err(|e| cli_error(&e, false))
}

/// Evaluates every point of a run file and returns the points of `results.json`.
#[pyfunction]
pub(crate) fn records(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    base_dir: PathBuf,
) -> PyResult<Vec<Py<PyDict>>> {
    let (loaded, bare) = loaded(config, base_dir)?;
    let recs = worker::run(py, true, worker::default_threads(), move |cancel| {
        let eval = deltac::Evaluator::new();
        let plan = run::plan(&loaded, Overrides::default())
            .map_err(|e| Failure::Raised(cli_error(&e, bare)))?;
        run::records(&loaded, &plan, &eval, cancel)
            .map_err(|e| Failure::Raised(cli_error(&e, bare)))?
            .ok_or(Failure::Cancelled)
    })?;
    recs.iter()
        .map(|r| crate::convert::record_to_dict(py, r))
        .collect()
}

/// `deltac run` into the directory `out`: the run's `resolved.toml`, point store, results
/// and figure, exactly as the CLI writes them. Returns the directory.
#[pyfunction]
pub(crate) fn run_dir(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    base_dir: PathBuf,
    out: PathBuf,
) -> PyResult<PathBuf> {
    let (loaded, bare) = loaded(config, base_dir)?;
    let opts = RunOptions {
        out: Some(out),
        shard: deltac_runs::points::Shard::WHOLE,
        threads: None,
        overrides: Overrides::default(),
        no_plots: false,
        quiet: true,
        max_cost: None,
        json: true,
    };
    worker::run(py, true, worker::default_threads(), move |_cancel| {
        run::run_loaded(&loaded, &opts)
            .map(|s| s.dir)
            .map_err(|e| Failure::Raised(cli_error(&e, bare)))
    })
}
