//! Pickling and equality by value. Every class pickles as `functools.partial(constructor,
//! **arguments)` called with no positional arguments, plus, for controllers, the running
//! state (Theta-hat and the internal state beyond it) handed to `__setstate__`. Two objects are equal when they are of the same
//! class and their constructors, arguments and states are equal (floats compared with NaN equal
//! to NaN, so that a system with a NaN default equals its copy).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyTuple};

/// The `__reduce__` value: `(partial(ctor, **kwargs), ())`, or with `state` for `__setstate__`.
pub(crate) fn reduce<'py>(ctor: &Bound<'py, PyAny>, kwargs: &Bound<'py, PyDict>, state: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyTuple>> {
    let py = ctor.py();
    let partial = py.import("functools")?.getattr("partial")?.call((ctor,), Some(kwargs))?;
    match state {
        Some(s) => PyTuple::new(py, [partial, PyTuple::empty(py).into_any(), s]),
        None => PyTuple::new(py, [partial, PyTuple::empty(py).into_any()]),
    }
}

/// `a == b` for two objects of the classes here: same class, and equal `__reduce__` parts.
pub(crate) fn equal(a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<bool> {
    if !a.get_type().is(b.get_type()) {
        return Ok(false);
    }
    let (ra, rb) = (a.call_method0("__reduce__")?, b.call_method0("__reduce__")?);
    let (pa, pb) = (ra.get_item(0)?, rb.get_item(0)?);
    if !same(&pa.getattr("func")?, &pb.getattr("func")?)? || !same(&pa.getattr("keywords")?, &pb.getattr("keywords")?)? {
        return Ok(false);
    }
    match (ra.get_item(2), rb.get_item(2)) {
        (Ok(sa), Ok(sb)) => same(&sa, &sb),
        (Err(_), Err(_)) => Ok(true),
        _ => Ok(false),
    }
}

/// Structural equality of plain Python values (dicts, lists, tuples, floats with NaN = NaN),
/// falling back on `==` for anything else.
pub(crate) fn same(a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<bool> {
    if a.is(b) {
        return Ok(true);
    }
    if let (Ok(x), Ok(y)) = (a.cast::<PyFloat>(), b.cast::<PyFloat>()) {
        let (x, y) = (x.value(), y.value());
        return Ok(x == y || (x.is_nan() && y.is_nan()));
    }
    if let (Ok(x), Ok(y)) = (a.cast::<PyDict>(), b.cast::<PyDict>()) {
        if x.len() != y.len() {
            return Ok(false);
        }
        for (k, v) in x.iter() {
            match y.get_item(&k)? {
                Some(w) if same(&v, &w)? => {}
                _ => return Ok(false),
            }
        }
        return Ok(true);
    }
    let seq = |o: &Bound<'_, PyAny>| o.is_instance_of::<PyList>() || o.is_instance_of::<PyTuple>();
    if seq(a) && seq(b) {
        if a.get_type().is(b.get_type()) && a.len()? == b.len()? {
            for (x, y) in a.try_iter()?.zip(b.try_iter()?) {
                if !same(&x?, &y?)? {
                    return Ok(false);
                }
            }
            return Ok(true);
        }
        return Ok(false);
    }
    a.eq(b)
}

/// A `PyDict` of keyword arguments: `kwargs!(py, "mc" => 1.0, "friction" => f)` (inside a
/// function returning `PyResult`).
macro_rules! kwargs {
    ($py:expr, $($k:literal => $v:expr),* $(,)?) => {{
        let d = pyo3::types::PyDict::new($py);
        $( d.set_item($k, $v)?; )*
        d
    }};
}
pub(crate) use kwargs;

/// A copy of a stored argument dict that the caller may change freely.
pub(crate) fn copied<'py>(d: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    Ok(d.py().import("copy")?.call_method1("deepcopy", (d,))?.cast_into::<PyDict>()?)
}
