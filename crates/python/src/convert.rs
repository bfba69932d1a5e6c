//! Python values to run-file TOML and `results.json` records to Python dicts.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use deltac_runs::output::{Record, Scalar};

use pyo3::exceptions::{PyTypeError, PyValueError};

use crate::errors::type_name;

/// The TOML text of a run-file table given as a dict of sections (keys whose value is `None`
/// are left out, as if not written).
pub(crate) fn run_file(config: &Bound<'_, PyDict>) -> PyResult<String> {
    let table = table(config, "")?;
    toml::to_string(&toml::Value::Table(table))
        .map_err(|e| PyValueError::new_err(format!("run file: {e}")))
}

fn table(dict: &Bound<'_, PyDict>, path: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{path}: keys must be strings, got {}",
                type_name(&k)
            ))
        })?;
        if v.is_none() {
            continue;
        }
        let dotted = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        t.insert(key, value(&v, &dotted)?);
    }
    Ok(t)
}

/// One value: bool, int, float (NumPy scalars included), str, list/tuple/array, dict.
fn value(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.is_truthy().unwrap_or(false)));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| PyValueError::new_err(format!("{path} = {v}: allowed a 64-bit integer")));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract::<f64>().unwrap_or(f64::NAN)));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_string()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return table(d, path).map(toml::Value::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        return v
            .try_iter()
            .map_err(|_| PyTypeError::new_err(format!("{path}: not iterable")))?
            .map(|item| {
                item.map_err(|_| PyTypeError::new_err(format!("{path}: not iterable")))
                    .and_then(|i| value(&i, path))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(toml::Value::Array);
    }
    if v.hasattr("tolist").unwrap_or(false) {
        // A NumPy array or scalar.
        if let Ok(plain) = v.call_method0("tolist") {
            return value(&plain, path);
        }
    }
    Err(PyTypeError::new_err(format!(
        "{path}: expected a number, a string, a list or a table, got {}",
        type_name(v)
    )))
}

/// A record as a dict with its columns in order: `None`, `float`, `int` or `str`.
pub(crate) fn record_to_dict(py: Python<'_>, rec: &Record) -> PyResult<Py<PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in rec.iter() {
        match v {
            Scalar::Null => d.set_item(k, py.None())?,
            Scalar::Num(x) => d.set_item(k, *x)?,
            Scalar::Int(n) => d.set_item(k, *n)?,
            Scalar::Text(s) => d.set_item(k, s)?,
        }
    }
    Ok(d.unbind())
}
