//! The grid fuzzy system of the paper (eq. 11-13) and its triangular partitions; scikit-fuzzy's
//! operations on sampled sets (defuzz, dcentroid, lambda-cuts).

use crate::convert::{array1, array2, count, list_of, mat2, real, text, vec1};
use crate::errors::{err, value_error};
use crate::pickling::{equal, kwargs, reduce};
use adaptfuzz_core::fuzzy::sampled::{self, Mode};
use adaptfuzz_core::fuzzy::{GridFls, TNorm, TriangularPartition};
use numpy::{PyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// N triangular sets with shoulders (Fig. 5), a partition of unity.
#[pyclass(name = "TriangularPartition", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyTriangularPartition {
    pub inner: TriangularPartition,
}

#[pymethods]
impl PyTriangularPartition {
    /// Sets peaking on strictly increasing `breakpoints`.
    #[new]
    #[pyo3(signature = (breakpoints))]
    fn new(breakpoints: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self { inner: TriangularPartition::new(vec1(breakpoints, "breakpoints")?).map_err(err)? })
    }

    /// `sets` sets evenly spaced on [-span, span].
    #[staticmethod]
    #[pyo3(signature = (sets, span))]
    fn uniform(#[pyo3(from_py_with = count)] sets: usize, #[pyo3(from_py_with = real)] span: f64) -> PyResult<Self> {
        Ok(Self { inner: TriangularPartition::uniform(sets, span).map_err(err)? })
    }

    #[getter]
    fn breakpoints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.breakpoints().to_vec())
    }

    /// (first breakpoint, 1 / spacing) of a uniform partition, with which a cell is located in one
    /// multiply; None for a partition on given breakpoints.
    #[getter]
    fn uniform_cell(&self) -> Option<(f64, f64)> {
        self.inner.uniform_cell()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Membership of set `j` at each x (array in, array out).
    fn membership<'py>(&self, py: Python<'py>, #[pyo3(from_py_with = count)] j: usize, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if j >= self.inner.len() {
            return Err(value_error("j", format!("set index {j} out of range for {} sets", self.inner.len())));
        }
        let xs = vec1(x, "x")?;
        Ok(array1(py, xs.iter().map(|&v| self.inner.membership(j, v)).collect()))
    }

    /// A uniform partition pickles as `uniform(sets, span)`, any other as its breakpoints.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let (py, p) = (slf.py(), &slf.get().inner);
        let cls = slf.get_type();
        match p.uniform_cell() {
            Some(_) => reduce(&cls.getattr("uniform")?, &kwargs!(py, "sets" => p.len(), "span" => p.breakpoints()[p.len() - 1]), None),
            None => reduce(cls.as_any(), &kwargs!(py, "breakpoints" => p.breakpoints().to_vec()), None),
        }
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        format!("TriangularPartition({:?})", self.inner.breakpoints())
    }
}

/// Zero-order fuzzy system on a grid of triangular partitions, eq. (11)-(13). Rules are
/// numbered in C order of the set indices (input 0 slowest).
#[pyclass(name = "GridFls", module = "adaptfuzz._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyGridFls {
    pub inner: GridFls,
}

#[pymethods]
impl PyGridFls {
    #[new]
    #[pyo3(signature = (partitions, tnorm = "product".to_string()), text_signature = "(partitions, tnorm='product')")]
    fn new(#[pyo3(from_py_with = list_of)] partitions: Vec<PyTriangularPartition>, #[pyo3(from_py_with = text)] tnorm: String) -> PyResult<Self> {
        let t = TNorm::parse(&tnorm).map_err(err)?;
        Ok(Self { inner: GridFls::new(partitions.into_iter().map(|p| p.inner).collect(), t).map_err(err)? })
    }

    #[getter]
    fn n_inputs(&self) -> usize {
        self.inner.n_inputs()
    }
    #[getter]
    fn n_rules(&self) -> usize {
        self.inner.n_rules()
    }
    #[getter]
    fn tnorm(&self) -> &'static str {
        self.inner.tnorm().name()
    }
    #[getter]
    fn partitions(&self) -> Vec<PyTriangularPartition> {
        self.inner.partitions().iter().map(|p| PyTriangularPartition { inner: p.clone() }).collect()
    }

    /// Regressor Psi-hat (eq. 13) at one input (length n_inputs) or at each row of X.
    fn regressor<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let r = self.inner.n_rules();
        if let Ok(xs) = vec1(x, "x") {
            check_width(&xs, self.inner.n_inputs())?;
            let mut out = vec![0.0; r];
            self.inner.regressor(&xs, &mut out).map_err(err)?;
            return Ok(array1(py, out).into_any());
        }
        let (rows, vals) = rows_of(x, self.inner.n_inputs())?;
        let p = self.inner.n_inputs();
        let fls = &self.inner;
        let out = py.detach(|| {
            let mut out = vec![0.0; rows * r];
            for i in 0..rows {
                fls.regressor(&vals[i * p..(i + 1) * p], &mut out[i * r..(i + 1) * r])?;
            }
            Ok::<_, adaptfuzz_core::Error>(out)
        });
        Ok(array2(py, out.map_err(err)?, rows, r)?.into_any())
    }

    /// Output Psi-hat^T theta (eq. 12) at each row of X (n, n_inputs) -> (n,), in parallel over
    /// rows with the GIL released.
    fn evaluate<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, theta: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let th = vec1(theta, "theta")?;
        if th.len() != self.inner.n_rules() {
            return Err(value_error("theta", format!("must have {} elements (one per rule), got {}", self.inner.n_rules(), th.len())));
        }
        let (rows, vals) = rows_of(x, self.inner.n_inputs())?;
        let fls = &self.inner;
        let mut out = vec![0.0; rows];
        py.detach(|| fls.output_rows(&vals, &th, &mut out)).map_err(err)?;
        Ok(array1(py, out))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let g = slf.get();
        reduce(slf.get_type().as_any(), &kwargs!(slf.py(), "partitions" => g.partitions(), "tnorm" => g.tnorm()), None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        format!("GridFls(inputs={}, rules={}, tnorm={:?})", self.inner.n_inputs(), self.inner.n_rules(), self.inner.tnorm().name())
    }
}

fn check_width(x: &[f64], p: usize) -> PyResult<()> {
    if x.len() != p {
        return Err(value_error("x", format!("must have {p} values (one per input), got {}", x.len())));
    }
    Ok(())
}

/// Rows of a (n, p) matrix (a 1-D input of length p is one row).
fn rows_of(x: &Bound<'_, PyAny>, p: usize) -> PyResult<(usize, Vec<f64>)> {
    if let Ok(a) = x.extract::<PyReadonlyArray2<'_, f64>>() {
        if a.shape()[1] != p {
            return Err(value_error("X", format!("must have {p} columns (one per input), got {}", a.shape()[1])));
        }
        let v = a.as_array().iter().copied().collect::<Vec<f64>>();
        return Ok((a.shape()[0], v));
    }
    let (v, rows, cols) = mat2(x, "X")?;
    if cols != p {
        return Err(value_error("X", format!("must have {p} columns (one per input), got {cols}")));
    }
    Ok((rows, v))
}

/// scikit-fuzzy's defuzz of the set sampled as `mfx` at `x` (mode centroid, bisector, mom,
/// som or lom).
#[pyfunction]
fn defuzz(x: &Bound<'_, PyAny>, mfx: &Bound<'_, PyAny>, mode: &str) -> PyResult<f64> {
    let m = Mode::parse(mode).map_err(err)?;
    sampled::defuzzify(&vec1(x, "x")?, &vec1(mfx, "mfx")?, m).map_err(err)
}

/// scikit-fuzzy's dcentroid: the centroid computed about `x0`.
#[pyfunction]
fn dcentroid(x: &Bound<'_, PyAny>, mfx: &Bound<'_, PyAny>, x0: f64) -> PyResult<f64> {
    sampled::dcentroid(&vec1(x, "x")?, &vec1(mfx, "mfx")?, x0).map_err(err)
}

/// scikit-fuzzy's lambda_cut: 1 where mfx > level (>= for level 1), else 0.
#[pyfunction]
fn lambda_cut<'py>(py: Python<'py>, mfx: &Bound<'py, PyAny>, level: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let ys = vec1(mfx, "mfx")?;
    let mut out = vec![0.0; ys.len()];
    sampled::lambda_cut(&ys, level, &mut out);
    Ok(array1(py, out))
}

/// The x where the sampled set crosses its lambda-cut at `level`.
#[pyfunction]
fn lambda_cut_boundaries<'py>(py: Python<'py>, x: &Bound<'py, PyAny>, mfx: &Bound<'py, PyAny>, level: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
    Ok(array1(py, sampled::lambda_cut_boundaries(&vec1(x, "x")?, &vec1(mfx, "mfx")?, level).map_err(err)?))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTriangularPartition>()?;
    m.add_class::<PyGridFls>()?;
    m.add_function(wrap_pyfunction!(defuzz, m)?)?;
    m.add_function(wrap_pyfunction!(dcentroid, m)?)?;
    m.add_function(wrap_pyfunction!(lambda_cut, m)?)?;
    m.add_function(wrap_pyfunction!(lambda_cut_boundaries, m)?)?;
    Ok(())
}

