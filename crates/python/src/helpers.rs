//! Reading single arguments: a number, a string; each a `TypeError` naming the argument when
//! it is of another type (decided by type, never by a message's text).

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyString};

use crate::errors::type_name;

/// The argument `name` as one number: a Python or NumPy number or a 0-d array (a bool, a
/// string or an array of more elements is a `TypeError`).
pub(crate) fn number(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    let wrong = || {
        PyTypeError::new_err(format!(
            "{name}: expected a number, got {} {}",
            type_name(obj),
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    };
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyString>() || obj.is_none() {
        return Err(wrong());
    }
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
        return obj.extract::<f64>().map_err(|_| wrong());
    }
    let values = crate::params::Values::from_py(name, obj).map_err(|_| wrong())?;
    if values.is_scalar() {
        Ok(values.values[0])
    } else {
        Err(PyTypeError::new_err(format!(
            "{name}: expected a number, got an array of shape {:?}",
            values.shape
        )))
    }
}

/// The argument `name` as a string.
pub(crate) fn text(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    obj.cast::<PyString>().map(|s| s.to_string()).map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a string, got {} {}",
            type_name(obj),
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })
}

/// The argument `name` as a string from `allowed`, or a `ValueError` listing them.
pub(crate) fn choice<'a>(
    name: &str,
    obj: &Bound<'_, PyAny>,
    allowed: &[&'a str],
) -> PyResult<&'a str> {
    let given = text(name, obj)?;
    allowed
        .iter()
        .find(|a| **a == given)
        .copied()
        .ok_or_else(|| {
            let list: Vec<String> = allowed.iter().map(|a| format!("\"{a}\"")).collect();
            pyo3::exceptions::PyValueError::new_err(format!(
                "{name} = \"{given}\": one of {}",
                list.join(", ")
            ))
        })
}

/// A 1-D column of floats for a table, or a `TypeError` naming it.
pub(crate) fn column(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let v = crate::params::Values::from_py(name, obj)?;
    if v.shape.len() != 1 {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected a 1-D array of numbers, got shape {:?}",
            v.shape
        )));
    }
    Ok(v.values.to_vec())
}
