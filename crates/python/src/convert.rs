//! Conversions between Python values and the core's slices: numbers, counts, vectors, matrices,
//! numbers or vectors, and numpy arrays back.
//!
//! Every number and count a binding takes goes through [`real`] or [`count`] (as an argument,
//! `#[pyo3(from_py_with = real)]`), so that a bool is never read as 0 or 1, a string never
//! reaches a `TypeError` and a negative or huge count never an `OverflowError`: each is a
//! `ParameterError`. A refusal made here does not know the argument's name; PyO3 adds the note
//! "while processing 'name'" to it, from which `ParameterError.add_note` takes the field.

use crate::errors::value_error;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyInt, PySequence, PyString};

/// The name of a Python object's type, for messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_default()
}

/// Whether `obj` is a Python or numpy bool (numpy's is "bool" in numpy 2, "bool_" before).
fn is_bool(obj: &Bound<'_, PyAny>) -> bool {
    obj.is_instance_of::<PyBool>() || {
        let t = obj.get_type();
        let numpy = t.module().map(|m| m.to_string().starts_with("numpy")).unwrap_or(false);
        numpy && matches!(type_name(obj).as_str(), "bool" | "bool_")
    }
}

/// A short description of a refused value: its type, and the value when it is short.
fn shown(obj: &Bound<'_, PyAny>) -> String {
    let text = obj.repr().map(|r| r.to_string()).unwrap_or_default();
    if text.len() <= 40 { format!("{} {text}", type_name(obj)) } else { type_name(obj) }
}

/// One number (int, float or a numpy scalar), refusing bools and everything else with a
/// `ParameterError` about `field` (empty: the argument the value was given for).
pub(crate) fn real_of(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<f64> {
    if is_bool(obj) {
        return Err(value_error(field, format!("must be a number, got a bool ({})", shown(obj))));
    }
    // a string, or an array of one or more dimensions (which numpy would turn into its one
    // element): not a number
    let array = type_name(obj) == "ndarray" && obj.getattr("ndim").and_then(|d| d.extract::<usize>()).map_or(true, |d| d > 0);
    if obj.is_instance_of::<PyString>() || array {
        return Err(value_error(field, format!("must be a number, got {}", shown(obj))));
    }
    obj.extract::<f64>().map_err(|_| {
        if obj.is_instance_of::<PyInt>() {
            value_error(field, "is an integer too large for a double (beyond 1.8e308)")
        } else {
            value_error(field, format!("must be a number, got {}", shown(obj)))
        }
    })
}

/// A number argument (`#[pyo3(from_py_with = real)]`).
pub(crate) fn real(obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    real_of(obj, "")
}

/// An optional number argument: None gives None.
pub(crate) fn opt_real(obj: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if obj.is_none() { Ok(None) } else { real(obj).map(Some) }
}

/// A count or index (an int >= 0, a numpy integer), refusing bools, floats, negative and huge
/// values with a `ParameterError` about `field`.
pub(crate) fn count_of(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<usize> {
    if is_bool(obj) {
        return Err(value_error(field, format!("must be a whole number >= 0, got a bool ({})", shown(obj))));
    }
    if let Ok(v) = obj.extract::<i128>() {
        return if v < 0 {
            Err(value_error(field, format!("must be >= 0, got {v}")))
        } else {
            usize::try_from(v).map_err(|_| value_error(field, format!("is too large: at most {}, got {v}", usize::MAX)))
        };
    }
    if obj.is_instance_of::<PyInt>() {
        return Err(value_error(field, format!("is too large: at most {}", usize::MAX)));
    }
    Err(value_error(field, format!("must be a whole number >= 0, got {}", shown(obj))))
}

/// A count argument (`#[pyo3(from_py_with = count)]`).
pub(crate) fn count(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    count_of(obj, "")
}

/// A seed argument: a whole number in 0 .. 2^64 - 1.
pub(crate) fn seed(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    let v = count(obj)?;
    u64::try_from(v).map_err(|_| value_error("", format!("is too large: at most {}, got {v}", u64::MAX)))
}

/// A flag argument (`#[pyo3(from_py_with = flag)]`): True or False (Python's or numpy's), not
/// a number or None.
pub(crate) fn flag(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    if is_bool(obj) {
        obj.is_truthy()
    } else {
        Err(value_error("", format!("must be True or False, got {}", shown(obj))))
    }
}

/// A string argument (`#[pyo3(from_py_with = text)]`), anything else refused.
pub(crate) fn text(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    text_of(obj, "")
}

fn text_of(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<String> {
    match obj.cast::<PyString>() {
        Ok(s) => Ok(s.to_str().map_err(|_| value_error(field, "must be a valid UTF-8 string"))?.to_string()),
        Err(_) => Err(value_error(field, format!("must be a string, got {}", shown(obj)))),
    }
}

/// An optional string argument: None gives None.
pub(crate) fn opt_text(obj: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    if obj.is_none() { Ok(None) } else { text(obj).map(Some) }
}

/// A list of strings argument (`#[pyo3(from_py_with = texts)]`); a bare string is refused.
pub(crate) fn texts(obj: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    items(obj, "", "strings", text_of)
}

/// An optional list of strings: None gives None.
pub(crate) fn opt_texts(obj: &Bound<'_, PyAny>) -> PyResult<Option<Vec<String>>> {
    if obj.is_none() { Ok(None) } else { texts(obj).map(Some) }
}

/// An object of the extension's class `T` (`#[pyo3(from_py_with = instance)]`), anything else
/// refused with the class named.
pub(crate) fn instance<'py, T: pyo3::PyClass>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, T>> {
    obj.cast::<T>().cloned().map_err(|_| {
        let want = obj.py().get_type::<T>().name().map(|n| n.to_string()).unwrap_or_default();
        value_error("", format!("must be a {want}, got {}", shown(obj)))
    })
}

/// A copy of an object of the extension's class `T` (`#[pyo3(from_py_with = copy_of)]`).
pub(crate) fn copy_of<T: pyo3::PyClass + Clone>(obj: &Bound<'_, PyAny>) -> PyResult<T> {
    Ok(instance::<T>(obj)?.borrow().clone())
}

/// An optional copy of an object of the extension's class `T`: None gives None.
pub(crate) fn opt_copy_of<T: pyo3::PyClass + Clone>(obj: &Bound<'_, PyAny>) -> PyResult<Option<T>> {
    if obj.is_none() { Ok(None) } else { copy_of(obj).map(Some) }
}

/// Copies of a list of objects of the extension's class `T` (`#[pyo3(from_py_with = list_of)]`).
pub(crate) fn list_of<T: pyo3::PyClass + Clone>(obj: &Bound<'_, PyAny>) -> PyResult<Vec<T>> {
    items(obj, "", "objects", |x, at| {
        instance::<T>(x).map(|b| b.borrow().clone()).map_err(|e| value_error(at, e.value(x.py()).to_string()))
    })
}

/// The items of a sequence (not a string), each converted by `item` with its index in the field.
fn items<'py, T>(obj: &Bound<'py, PyAny>, field: &str, what: &str, item: impl Fn(&Bound<'py, PyAny>, &str) -> PyResult<T>) -> PyResult<Vec<T>> {
    if obj.is_instance_of::<PyString>() || !obj.is_instance_of::<PySequence>() && obj.getattr("__array__").is_err() {
        return Err(value_error(field, format!("must be a sequence of {what}, got {}", shown(obj))));
    }
    let seq = obj.try_iter().map_err(|_| value_error(field, format!("must be a sequence of {what}, got {}", shown(obj))))?;
    let mut out = Vec::new();
    for (i, v) in seq.enumerate() {
        let v = v?;
        let at = if field.is_empty() { format!("[{i}]") } else { format!("{field}[{i}]") };
        out.push(item(&v, &at)?);
    }
    Ok(out)
}

/// A 1-D float vector from any sequence or array (bools refused, in a list or as a bool array).
pub(crate) fn vec1(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Vec<f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        return Ok(a.as_slice().map(|s| s.to_vec()).unwrap_or_else(|_| a.as_array().to_vec()));
    }
    items(obj, field, "numbers", real_of)
}

/// Whether `obj` is one vector of numbers (a 1-D array, or a sequence of numbers) rather than
/// a matrix (a 2-D array, or a sequence of rows).
pub(crate) fn is_vector(obj: &Bound<'_, PyAny>) -> bool {
    if type_name(obj) == "ndarray" {
        obj.getattr("ndim").and_then(|d| d.extract::<usize>()).is_ok_and(|d| d == 1)
    } else {
        vec1(obj, "").is_ok()
    }
}

/// A vector argument (`#[pyo3(from_py_with = reals)]`).
pub(crate) fn reals(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    vec1(obj, "")
}

/// An optional vector argument: None gives None.
pub(crate) fn opt_reals(obj: &Bound<'_, PyAny>) -> PyResult<Option<Vec<f64>>> {
    if obj.is_none() { Ok(None) } else { reals(obj).map(Some) }
}

/// A list of counts or indices argument (`#[pyo3(from_py_with = counts)]`).
pub(crate) fn counts(obj: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    items(obj, "", "whole numbers >= 0", count_of)
}

/// An optional list of counts or indices: None gives None.
pub(crate) fn opt_counts(obj: &Bound<'_, PyAny>) -> PyResult<Option<Vec<usize>>> {
    if obj.is_none() { Ok(None) } else { counts(obj).map(Some) }
}

/// An optional list of (index, number) pairs: None gives None.
pub(crate) fn opt_pairs(obj: &Bound<'_, PyAny>) -> PyResult<Option<Vec<(usize, f64)>>> {
    if obj.is_none() { Ok(None) } else { pairs(obj).map(Some) }
}

/// A list of (index, number) pairs argument (`#[pyo3(from_py_with = pairs)]`).
pub(crate) fn pairs<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Vec<(usize, f64)>> {
    let pair = |v: &Bound<'py, PyAny>, at: &str| -> PyResult<(usize, f64)> {
        let two = items(v, at, "two values (index, number)", |x, a| Ok((x.clone(), a.to_string())))?;
        if two.len() != 2 {
            return Err(value_error(at, format!("must be a pair (state index, bound), got {} values", two.len())));
        }
        Ok((count_of(&two[0].0, &two[0].1)?, real_of(&two[1].0, &two[1].1)?))
    };
    items(obj, "", "(index, number) pairs", pair)
}

/// One number (a vector of length 1) or a sequence of numbers.
pub(crate) fn numbers(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Vec<f64>> {
    if !obj.is_instance_of::<PyString>() && obj.try_iter().is_ok() {
        vec1(obj, field)
    } else {
        Ok(vec![real_of(obj, field)?])
    }
}

/// An optional vector: None (or absent) gives an empty one.
pub(crate) fn opt_vec1(obj: Option<&Bound<'_, PyAny>>, field: &str) -> PyResult<Vec<f64>> {
    match obj {
        Some(v) if !v.is_none() => vec1(v, field),
        _ => Ok(Vec::new()),
    }
}

/// A 2-D float matrix from a nested sequence or array: (values row-major, rows, cols).
pub(crate) fn mat2(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<(Vec<f64>, usize, usize)> {
    let np = obj.py().import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|_| value_error(field, "must be a matrix of numbers"))?;
    let arr = np.call_method1("ascontiguousarray", (arr,))?;
    let a: PyReadonlyArray2<'_, f64> = arr.extract().map_err(|_| value_error(field, "must be a 2-D matrix"))?;
    let shape = a.shape();
    Ok((a.as_slice().map_err(|_| value_error(field, "not contiguous"))?.to_vec(), shape[0], shape[1]))
}

/// A square matrix: (values row-major, size).
pub(crate) fn square(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<(Vec<f64>, usize)> {
    let (v, rows, cols) = mat2(obj, field)?;
    if rows != cols {
        return Err(value_error(field, format!("must be square, got {rows}x{cols}")));
    }
    Ok((v, rows))
}

/// A row-major n x n matrix as nested lists (a constructor argument that compares and pickles
/// as plain Python values).
pub(crate) fn rows(v: &[f64], n: usize) -> Vec<Vec<f64>> {
    v.chunks(n.max(1)).map(|r| r.to_vec()).collect()
}

pub(crate) fn array1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

pub(crate) fn array2<'py>(py: Python<'py>, v: Vec<f64>, rows: usize, cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    v.into_pyarray(py).reshape([rows, cols])
}
