//! Errors as Python exceptions: `ValueError` for a value out of range (the CLI's one-line
//! message: the key, its value, what is allowed), `TypeError` for a value of the wrong type,
//! `OSError` for files, `KeyboardInterrupt` for a cancelled run, `RuntimeError` for a bug.

use deltac_cli::error::CliError;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Why a call into the library failed.
#[derive(Debug)]
pub(crate) enum Failure {
    /// The CLI's error (parsing, validation, a failed point, files).
    Cli(CliError),
    /// A value of the wrong type: the message.
    Type(String),
    /// A value out of range outside the run-file path (tables, helpers): the message.
    Value(String),
    /// Ctrl-C was pressed.
    Cancelled,
    /// A panic in the library: its message.
    Panic(String),
}

/// How messages name their source.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Messages {
    /// A run file on disk: exactly what `deltac run` prints, the file name first.
    Cli,
    /// A table built in Python: the CLI's message without the (generated) file and line.
    Python,
}

impl Failure {
    /// The exception this failure raises.
    pub(crate) fn to_py(&self, msgs: Messages) -> PyErr {
        match self {
            Failure::Cli(e) => {
                let text = match msgs {
                    Messages::Cli => e.to_string(),
                    Messages::Python => python_message(e),
                };
                match e {
                    CliError::Syntax { message, .. } if message.starts_with("invalid type") => {
                        PyTypeError::new_err(text)
                    }
                    CliError::Read { .. } | CliError::Output { .. } => PyOSError::new_err(text),
                    _ => PyValueError::new_err(text),
                }
            }
            Failure::Type(m) => PyTypeError::new_err(m.clone()),
            Failure::Value(m) => PyValueError::new_err(m.clone()),
            Failure::Cancelled => PyKeyboardInterrupt::new_err("deltac: computation interrupted"),
            Failure::Panic(m) => {
                PyRuntimeError::new_err(format!("deltac: internal error (please report): {m}"))
            }
        }
    }
}

/// The CLI's one-line message without the run file's name and line, which mean nothing for
/// a table written by the Python layer.
fn python_message(e: &CliError) -> String {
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
            format!(
                "{} (and {more} more failing point(s))",
                python_message(first)
            )
        }
        other => other.to_string(),
    }
}

/// A Python object's type name, for messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}
