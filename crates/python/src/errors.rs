//! The library's errors in the caller's words. A [`deltac::Field`] is named by the Python
//! argument it came from (`beta`, `z_c[3]`), never by a run-file key; the exception class
//! follows from the kind of error, never from its text:
//! - `ValueError` for a value out of range ([`deltac::Error::Invalid`]);
//! - `deltac.CollapseError`, a `ValueError`, for a collapse that fails ([`deltac::Error::Physics`],
//!   [`deltac::Error::Halo`]);
//! - `TypeError` for an argument of the wrong type (raised where arguments are read);
//! - `KeyboardInterrupt` for a cancelled call, `RuntimeError` for a bug.

use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use deltac::{Error, Field};

create_exception!(
    deltac,
    CollapseError,
    PyValueError,
    "A collapse that has no answer for valid inputs: the analytic mapping refused crossing \
     shells, a shell simulation failed, a halo has no self-consistent concentration or \
     virializes beyond its turn-around radius. A ValueError."
);

/// The Python argument of a field.
pub(crate) fn argument(field: Field) -> String {
    match field {
        Field::Cosmology(name) | Field::Shells(name) => name.to_string(),
        Field::CollapseRedshift => "z_c".into(),
        Field::Stage => "stage".into(),
        Field::Beta => "beta".into(),
        Field::CentralRatio => "central_ratio".into(),
        Field::InitialTable => "initial".into(),
        Field::Mass => "mass".into(),
        Field::SmoothingMass => "smoothing_mass".into(),
        Field::SmoothingRatio => "smoothing_ratio".into(),
        Field::KMax => "k_max".into(),
        Field::Concentration => "concentration".into(),
        Field::Alpha => "alpha".into(),
        other => other.run_file_key(),
    }
}

/// Why a call failed: the library's error, with where in an array call it happened.
#[derive(Debug)]
pub(crate) enum Failure {
    /// The library's error at one element; `index` writes the element (`[3]`, empty for
    /// a scalar call) after the argument's name.
    Library {
        /// The error (boxed: it is large, and failures are rare).
        error: Box<Error>,
        /// The element's index, as text.
        index: String,
    },
    /// A value out of range found by this crate: the message.
    Value(String),
    /// An exception made where the failure was understood.
    Raised(PyErr),
    /// Ctrl-C was pressed.
    Cancelled,
    /// A panic in the library: its message.
    Panic(String),
}

impl Failure {
    /// The exception.
    pub(crate) fn into_py(self) -> PyErr {
        match self {
            Failure::Library { error, index } => library_error(*error, &index),
            Failure::Value(m) => PyValueError::new_err(m),
            Failure::Raised(e) => e,
            Failure::Cancelled => cancelled(),
            Failure::Panic(m) => {
                PyRuntimeError::new_err(format!("deltac: internal error (please report): {m}"))
            }
        }
    }
}

/// The `KeyboardInterrupt` of a cancelled call.
pub(crate) fn cancelled() -> PyErr {
    PyKeyboardInterrupt::new_err("deltac: computation interrupted")
}

/// The exception of a library error at the element `index` (text after the argument).
pub(crate) fn library_error(error: Error, index: &str) -> PyErr {
    match error {
        Error::Invalid {
            field,
            value,
            allowed,
        } => PyValueError::new_err(format!("{}{index} = {value}: {allowed}", argument(field))),
        Error::Cancelled => cancelled(),
        Error::Physics { .. } | Error::Halo(_) => {
            let at = if index.is_empty() {
                String::new()
            } else {
                format!("element {index}: ")
            };
            CollapseError::new_err(format!("{at}{}", error.to_string().replace('\n', " ")))
        }
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// A Python object's type name, for messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}
