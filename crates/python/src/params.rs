//! Numeric arguments that broadcast as NumPy does: a number, or an array of any shape whose
//! elements are numbers. A call's arguments are broadcast to one shape, and each element of
//! the result reads its own element of every argument.

use std::sync::Arc;

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyTuple};

use crate::errors::type_name;

/// `numpy.asarray`.
static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// `numpy.asarray`, imported once.
pub(crate) fn asarray(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    ASARRAY.import(py, "numpy", "asarray")
}

/// A number or an array of numbers: its values in C order and its shape (`[]` for a
/// number).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Values {
    /// The elements, in C order.
    pub(crate) values: Arc<[f64]>,
    /// The shape (`[]`: a number).
    pub(crate) shape: Vec<usize>,
}

impl Values {
    /// One number.
    pub(crate) fn scalar(v: f64) -> Values {
        Values {
            values: Arc::from([v]),
            shape: Vec::new(),
        }
    }

    /// Whether this is one number.
    pub(crate) fn is_scalar(&self) -> bool {
        self.shape.is_empty()
    }

    /// The argument `name` as numbers: a Python or NumPy number, or anything `numpy.asarray`
    /// turns into an array of floats. A bool, a string or an object that is not numbers is a
    /// `TypeError` naming `name`.
    pub(crate) fn from_py(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Values> {
        let not_numbers = || {
            PyTypeError::new_err(format!(
                "{name}: expected a number or an array of numbers, got {} {}",
                type_name(obj),
                short_repr(obj)
            ))
        };
        if obj.is_instance_of::<PyBool>() {
            return Err(not_numbers());
        }
        if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
            return obj
                .extract::<f64>()
                .map(Values::scalar)
                .map_err(|_| not_numbers());
        }
        if obj.is_none() || obj.is_instance_of::<pyo3::types::PyString>() {
            return Err(not_numbers());
        }
        let py = obj.py();
        let array = asarray(py)?.call1((obj,)).map_err(|_| not_numbers())?;
        let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
        // b: bool, i/u: integers, f: floats; anything else (strings, objects, complex) is not
        // a number.
        if !matches!(kind.as_str(), "i" | "u" | "f") {
            return Err(not_numbers());
        }
        let shape: Vec<usize> = array.getattr("shape")?.extract()?;
        let flat = array
            .call_method1("astype", ("float64",))?
            .call_method0("ravel")?
            .call_method0("tolist")?;
        let values: Vec<f64> = flat.extract()?;
        Ok(Values {
            values: Arc::from(values),
            shape,
        })
    }

    /// The number, or a NumPy array of the shape.
    pub(crate) fn to_py(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        if self.is_scalar() {
            return Ok(PyFloat::new(py, self.values[0]).into_any().unbind());
        }
        array(py, &self.values, &self.shape)
    }

    /// The bits of every element and the shape, for equality and hashing.
    pub(crate) fn bits(&self) -> (Vec<u64>, &[usize]) {
        (
            self.values.iter().map(|v| v.to_bits()).collect(),
            &self.shape,
        )
    }
}

/// A NumPy float64 array of `shape` holding `values` (C order).
pub(crate) fn array(py: Python<'_>, values: &[f64], shape: &[usize]) -> PyResult<Py<PyAny>> {
    let list = PyList::new(py, values)?;
    let a = asarray(py)?.call1((list, "float64"))?;
    Ok(a.call_method1("reshape", (PyTuple::new(py, shape)?,))?
        .unbind())
}

/// A value's repr, cut to 60 characters.
fn short_repr(obj: &Bound<'_, PyAny>) -> String {
    let r = obj
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".to_string());
    if r.chars().count() > 60 {
        format!("{}…", r.chars().take(59).collect::<String>())
    } else {
        r
    }
}

/// The NumPy broadcast of the shapes of the named arguments.
///
/// # Errors
/// `ValueError` naming two arguments whose shapes do not broadcast.
pub(crate) fn broadcast(args: &[(&str, &[usize])]) -> PyResult<Vec<usize>> {
    let ndim = args.iter().map(|(_, s)| s.len()).max().unwrap_or(0);
    let mut out = vec![1usize; ndim];
    let mut set_by: Vec<Option<(&str, &[usize])>> = vec![None; ndim];
    for &(name, shape) in args {
        for (k, &n) in shape.iter().enumerate() {
            let d = ndim - shape.len() + k;
            if n == out[d] || n == 1 {
                continue;
            }
            if out[d] == 1 {
                out[d] = n;
                set_by[d] = Some((name, shape));
                continue;
            }
            let (other, other_shape) = set_by[d].unwrap_or(("?", &[]));
            return Err(PyValueError::new_err(format!(
                "{other} of shape {other_shape:?} and {name} of shape {shape:?} do not broadcast \
                 to one shape (NumPy's rules)"
            )));
        }
    }
    Ok(out)
}

/// Named arguments broadcast together: the result's shape, and where each element reads each
/// argument.
#[derive(Debug, Clone)]
pub(crate) struct Broadcast {
    /// The broadcast shape.
    pub(crate) shape: Vec<usize>,
    /// One reader per argument, in the arguments' order.
    pub(crate) readers: Vec<Reader>,
}

impl Broadcast {
    /// The broadcast of `args`.
    ///
    /// # Errors
    /// As [`broadcast`].
    pub(crate) fn of(args: &[(&str, &Values)]) -> PyResult<Broadcast> {
        let shapes: Vec<(&str, &[usize])> = args.iter().map(|(n, v)| (*n, &v.shape[..])).collect();
        let shape = broadcast(&shapes)?;
        let readers = args
            .iter()
            .map(|(_, v)| Reader::new(&v.shape, &shape))
            .collect();
        Ok(Broadcast { shape, readers })
    }

    /// Elements of the result.
    pub(crate) fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// Argument `k`'s value (of `values`) at the result's flat index `i`.
    pub(crate) fn read(&self, k: usize, values: &Values, i: usize) -> f64 {
        values.values[self.readers[k].index(&self.shape, i)]
    }
}

/// Where each element of a broadcast result reads one argument.
#[derive(Debug, Clone)]
pub(crate) struct Reader {
    /// The argument's stride along each dimension of the result (0 where it broadcasts).
    strides: Vec<usize>,
}

impl Reader {
    /// The reader of an argument of `shape` in a result of `out` (`broadcast` succeeded).
    pub(crate) fn new(shape: &[usize], out: &[usize]) -> Reader {
        let mut strides = vec![0; out.len()];
        let mut stride = 1;
        for (k, &n) in shape.iter().enumerate().rev() {
            let d = out.len() - shape.len() + k;
            if n != 1 {
                strides[d] = stride;
            }
            stride *= n;
        }
        Reader { strides }
    }

    /// The argument's flat index for the result's flat index `flat`.
    pub(crate) fn index(&self, out: &[usize], mut flat: usize) -> usize {
        let mut at = 0;
        for (d, &n) in out.iter().enumerate().rev() {
            at += (flat % n) * self.strides[d];
            flat /= n;
        }
        at
    }
}

/// The multi-index of the flat index `flat` in `shape`, as written after a name (`[2]`,
/// `[1, 0]`; nothing for a number).
pub(crate) fn index_text(shape: &[usize], mut flat: usize) -> String {
    if shape.is_empty() {
        return String::new();
    }
    let mut idx = vec![0; shape.len()];
    for (d, &n) in shape.iter().enumerate().rev() {
        idx[d] = flat % n.max(1);
        flat /= n.max(1);
    }
    let parts: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
    format!("[{}]", parts.join(", "))
}
