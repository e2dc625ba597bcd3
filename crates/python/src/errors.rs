//! The errors of the extension, created in its own module `adaptfuzz._core` (and re-exported by
//! `adaptfuzz.errors`): `AdaptfuzzError`, a `ValueError`, base of every error adaptfuzz raises on
//! bad input, and `ParameterError(message, field="", reason=None)`, what every refusal of the
//! core raises. A `ParameterError` carries `field` (the argument at fault, "" for the call as a
//! whole) and `reason` (the message without the field) besides its message; it pickles as every
//! exception does (its message, then its attributes).

use adaptfuzz_core as core_;
use pyo3::exceptions::{PyBaseException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyType};

const ADAPTFUZZ_ERROR_DOC: &str = "Base of every error adaptfuzz raises on bad input.\n\n\
Its ``str`` is the one-line message a user reads; the subclasses add where the problem is. Each \
is also a `ValueError`, so that code catching the builtin keeps working.";

const PARAMETER_ERROR_DOC: &str = "A value refused by a core constructor or call.\n\n\
Parameters\n----------\nmessage : str\n    The whole message (``\"mp: must be > 0, got -1\"``).\n\
field : str, optional\n    The argument or field at fault (``\"mp\"``), ``\"\"`` when the call as a whole is at fault.\n\
reason : str, optional\n    The message without the field (default the message).";

static ADAPTFUZZ_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static PARAMETER_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// `ParameterError.__init__(self, message, field=None, reason=None)`: the message is the
/// exception's only argument (its `str` and `args`), the field ("" when None) and the reason (the
/// message when None) are attributes.
#[pyfunction]
#[pyo3(name = "__init__", signature = (this, message, field = None, reason = None))]
fn parameter_error_init(this: &Bound<'_, PyAny>, message: Bound<'_, PyAny>, field: Option<Bound<'_, PyAny>>,
                        reason: Option<Bound<'_, PyAny>>) -> PyResult<()> {
    let py = this.py();
    py.get_type::<PyBaseException>().getattr("__init__")?.call1((this, &message))?;
    match field {
        Some(f) => this.setattr("field", f)?,
        None => this.setattr("field", "")?,
    }
    this.setattr("reason", reason.unwrap_or(message))
}

fn adaptfuzz_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    ADAPTFUZZ_ERROR
        .get_or_try_init(py, || {
            PyErr::new_type(py, c"adaptfuzz._core.AdaptfuzzError", Some(cstr(ADAPTFUZZ_ERROR_DOC).as_c_str()),
                            Some(&py.get_type::<PyValueError>()), None)
        })
        .map(|t| t.bind(py))
}

fn parameter_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    PARAMETER_ERROR
        .get_or_try_init(py, || {
            let init = wrap_pyfunction!(parameter_error_init, py)?;
            // a builtin function binds no instance: partialmethod hands it the exception first
            let method = py.import("functools")?.getattr("partialmethod")?.call1((init,))?;
            let dict = PyDict::new(py);
            dict.set_item("__init__", method)?;
            // `new_type` lends the dict's pointer on after dropping its own reference: `dict` keeps
            // the dict alive until the type is made (the type copies it)
            PyErr::new_type(py, c"adaptfuzz._core.ParameterError", Some(cstr(PARAMETER_ERROR_DOC).as_c_str()),
                            Some(adaptfuzz_error(py)?), Some(dict.clone().into_any().unbind()))
        })
        .map(|t| t.bind(py))
}

fn cstr(text: &str) -> std::ffi::CString {
    std::ffi::CString::new(text).expect("the docstrings hold no NUL")
}

/// Core error -> `ParameterError(message, field, reason)`.
pub(crate) fn err(e: core_::Error) -> PyErr {
    Python::attach(|py| {
        let made = parameter_error(py).and_then(|cls| cls.call1((e.to_string(), e.field.clone(), e.message.clone())));
        match made {
            Ok(obj) => PyErr::from_value(obj),
            Err(failed) => failed,
        }
    })
}

/// A `ParameterError` about `field` with the reason `msg`.
pub(crate) fn value_error(field: &str, msg: impl std::fmt::Display) -> PyErr {
    err(core_::Error::new(field, msg))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AdaptfuzzError", adaptfuzz_error(py)?)?;
    m.add("ParameterError", parameter_error(py)?)?;
    Ok(())
}
