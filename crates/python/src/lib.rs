//! `deltac._core`: the compiled half of the Python package `deltac`, over the library's own
//! types.
//!
//! - [`cosmology`], [`profiles`], [`shells`]: immutable `#[pyclass(frozen)]` values over
//!   `deltac::Cosmology`, the initial and final profile specs and `ShellConfig`, compared,
//!   hashed and pickled by value. Numeric parameters are numbers or arrays ([`params`]).
//! - [`calls`]: the functions, which broadcast their arguments and evaluate each element with
//!   the shared `deltac::Evaluator` ([`worker`]: threads, Ctrl-C, fork safety).
//! - [`results`]: `Collapse` and `Halo`, typed columns over the broadcast shape.
//! - [`errors`]: the library's errors in the caller's words (argument names, not run-file
//!   keys).
//! - [`run_files`]: `deltac.run(config)`, the one call that reads a run file, through the
//!   CLI's run-file layer, so it is bit-identical to `deltac run`.

mod calls;
mod convert;
mod cosmology;
mod errors;
mod helpers;
mod params;
mod profiles;
mod results;
mod run_files;
mod shells;
mod worker;

use pyo3::prelude::*;

/// The module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CollapseError", m.py().get_type::<errors::CollapseError>())?;
    m.add_class::<cosmology::PyCosmology>()?;
    m.add_class::<profiles::PyInitial>()?;
    m.add_class::<profiles::PyFinal>()?;
    m.add_class::<profiles::PowerLaw>()?;
    m.add_class::<profiles::TopHat>()?;
    m.add_class::<profiles::Peak>()?;
    m.add_class::<profiles::TableProfile>()?;
    m.add_class::<profiles::Nfw>()?;
    m.add_class::<profiles::Einasto>()?;
    m.add_class::<profiles::Hernquist>()?;
    m.add_class::<profiles::TopHatHalo>()?;
    m.add_class::<profiles::TableHalo>()?;
    m.add_class::<shells::PyShells>()?;
    m.add_class::<results::Collapse>()?;
    m.add_class::<results::Halo>()?;
    for f in [
        wrap_pyfunction!(calls::delta_c, m)?,
        wrap_pyfunction!(calls::collapse, m)?,
        wrap_pyfunction!(calls::realistic, m)?,
        wrap_pyfunction!(calls::estimate_cost, m)?,
        wrap_pyfunction!(calls::top_hat_delta_c, m)?,
        wrap_pyfunction!(calls::bryan_norman, m)?,
        wrap_pyfunction!(calls::no_crossing_limit, m)?,
        wrap_pyfunction!(calls::seed, m)?,
        wrap_pyfunction!(calls::growth, m)?,
        wrap_pyfunction!(calls::concentration, m)?,
        wrap_pyfunction!(calls::watson_rescaling, m)?,
        wrap_pyfunction!(calls::default_threads, m)?,
        wrap_pyfunction!(calls::clear_cache, m)?,
        wrap_pyfunction!(run_files::records, m)?,
        wrap_pyfunction!(run_files::run_dir, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
