//! The metrics of a run (`adaptfuzz.metrics.compute` calls this): time, tracking error and
//! applied input in, the eleven numbers of `adaptfuzz_core::metrics::KEYS` out.

use crate::convert::{mat2, real, vec1};
use crate::errors::value_error;
use adaptfuzz_core::metrics::{compute, Window};
use pyo3::prelude::*;

/// Metrics of a run: `t` (N,) times, `e` (N, n) tracking error (column 0 = e1), `u` (N,) input.
/// Returns the metrics in the order of `adaptfuzz_core::metrics::KEYS`.
#[pyfunction]
#[pyo3(signature = (t, e, u, *, steady_from = 5.0, settling_band = 0.01))]
fn metrics(t: &Bound<'_, PyAny>, e: &Bound<'_, PyAny>, u: &Bound<'_, PyAny>, #[pyo3(from_py_with = real)] steady_from: f64, #[pyo3(from_py_with = real)] settling_band: f64) -> PyResult<Vec<f64>> {
    let t = vec1(t, "t")?;
    let u = vec1(u, "u")?;
    let (e, rows, n) = mat2(e, "e")?;
    if rows != t.len() || u.len() != t.len() {
        return Err(value_error("e", format!("t, e and u must have as many rows, got {}, {rows} and {}", t.len(), u.len())));
    }
    Ok(compute(&t, &e, n, &u, Window { steady_from, settling_band }).to_vec())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(metrics, m)?)?;
    Ok(())
}
