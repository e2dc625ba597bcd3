//! The general fuzzy system (fuzzylite semantics) as `adaptfuzz._core.FuzzySystem`.
//!
//! Built from a plain dict (what the .fis / .fll readers produce; `spec()` gives it back):
//! ```text
//! {"name": str,
//!  "inputs":  [{"name", "enabled", "range": (lo, hi), "lock_range", "fuzzifier": "singleton",
//!               "terms": [{"name", "kind", "params": [...], "text": ""}]}],
//!  "outputs": [{"name", "enabled", "range", "lock_range", "aggregation": "Maximum" | None,
//!               "defuzzifier": "Centroid 200" | None, "default": nan, "lock_previous", "terms"}],
//!  "rule_blocks": [{"name", "enabled", "conjunction": "Minimum" | "NormFunction a * b" | None,
//!                   "disjunction", "implication", "activation": "General", "rules": [str]}],
//!  "remainder": "fmod" | "floored", "hedges": {name: expression of x}}
//! ```

use crate::convert::{array1, array2, flag, is_vector, mat2, opt_text, real_of, reals, text, texts, vec1};
use crate::errors::{err, value_error};
use crate::fuzzy::PyGridFls;
use crate::pickling::{equal, kwargs, reduce, same};
use adaptfuzz_core::fuzzy::engine::{Activation, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec, Workspace};
use adaptfuzz_core::fuzzy::function::Remainder;
use adaptfuzz_core::fuzzy::{Defuzzifier, Engine, Fuzzifier, NoRuleFired, SNorm, TNorm};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::sync::Mutex;

fn get<'py>(d: &Bound<'py, PyDict>, key: &str, at: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?.ok_or_else(|| value_error(at, format!("missing key {key:?}")))
}

fn opt<'py, T: for<'a> FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str, at: &str, default: T) -> PyResult<T> {
    match d.get_item(key)? {
        None => Ok(default),
        Some(v) if v.is_none() => Ok(default),
        Some(v) => v.extract::<T>().map_err(|_| value_error(at, format!("{key:?} has the wrong type ({})", v.get_type().name().map(|n| n.to_string()).unwrap_or_default()))),
    }
}

fn dict<'py>(v: &Bound<'py, PyAny>, at: &str) -> PyResult<Bound<'py, PyDict>> {
    v.cast::<PyDict>().cloned().map_err(|_| value_error(at, "must be a dict"))
}

fn range(d: &Bound<'_, PyDict>, at: &str) -> PyResult<(f64, f64)> {
    get(d, "range", at)?.extract::<(f64, f64)>().map_err(|_| value_error(at, "\"range\" must be a pair of numbers"))
}

fn terms(d: &Bound<'_, PyDict>, at: &str) -> PyResult<Vec<TermSpec>> {
    let list = get(d, "terms", at)?;
    let mut out = Vec::new();
    for (i, t) in list.try_iter()?.enumerate() {
        let at = format!("{at} term {}", i + 1);
        let t = dict(&t?, &at)?;
        out.push(TermSpec {
            name: get(&t, "name", &at)?.extract().map_err(|_| value_error(&at, "\"name\" must be a string"))?,
            kind: get(&t, "kind", &at)?.extract().map_err(|_| value_error(&at, "\"kind\" must be a string"))?,
            params: opt(&t, "params", &at, Vec::new())?,
            text: opt(&t, "text", &at, String::new())?,
        });
    }
    Ok(out)
}

fn tnorm(d: &Bound<'_, PyDict>, key: &str, at: &str) -> PyResult<Option<TNorm>> {
    let s: Option<String> = opt(d, key, at, None)?;
    match s.as_deref() {
        None | Some("") | Some("none") => Ok(None),
        Some(n) => TNorm::from_name(n).map(Some).map_err(|e| value_error(&format!("{at} {key}"), e.message)),
    }
}

fn snorm(d: &Bound<'_, PyDict>, key: &str, at: &str) -> PyResult<Option<SNorm>> {
    let s: Option<String> = opt(d, key, at, None)?;
    match s.as_deref() {
        None | Some("") | Some("none") => Ok(None),
        Some(n) => SNorm::from_name(n).map(Some).map_err(|e| value_error(&format!("{at} {key}"), e.message)),
    }
}

fn spec_from(d: &Bound<'_, PyDict>) -> PyResult<EngineSpec> {
    let name: String = opt(d, "name", "system", String::new())?;
    let mut inputs = Vec::new();
    for (i, v) in get(d, "inputs", "system")?.try_iter()?.enumerate() {
        let at = format!("input {}", i + 1);
        let v = dict(&v?, &at)?;
        let (min, max) = range(&v, &at)?;
        let fz: String = opt(&v, "fuzzifier", &at, String::from("singleton"))?;
        inputs.push(InputSpec {
            name: get(&v, "name", &at)?.extract().map_err(|_| value_error(&at, "\"name\" must be a string"))?,
            enabled: opt(&v, "enabled", &at, true)?,
            min,
            max,
            lock_range: opt(&v, "lock_range", &at, false)?,
            terms: terms(&v, &at)?,
            fuzzifier: Fuzzifier::parse(&fz).map_err(|e| value_error(&format!("{at} fuzzifier"), e.message))?,
        });
    }
    let mut outputs = Vec::new();
    for (i, v) in get(d, "outputs", "system")?.try_iter()?.enumerate() {
        let at = format!("output {}", i + 1);
        let v = dict(&v?, &at)?;
        let (min, max) = range(&v, &at)?;
        let df: Option<String> = opt(&v, "defuzzifier", &at, None)?;
        let defuzzifier = match df.as_deref() {
            None | Some("") | Some("none") => None,
            Some(t) => Some(Defuzzifier::parse_text(t).map_err(|e| value_error(&format!("{at} {}", e.field), e.message))?),
        };
        outputs.push(OutputSpec {
            name: get(&v, "name", &at)?.extract().map_err(|_| value_error(&at, "\"name\" must be a string"))?,
            enabled: opt(&v, "enabled", &at, true)?,
            min,
            max,
            lock_range: opt(&v, "lock_range", &at, false)?,
            aggregation: snorm(&v, "aggregation", &at)?,
            defuzzifier,
            default: opt(&v, "default", &at, f64::NAN)?,
            lock_previous: opt(&v, "lock_previous", &at, false)?,
            terms: terms(&v, &at)?,
        });
    }
    let mut blocks = Vec::new();
    if let Some(list) = d.get_item("rule_blocks")? {
        for (i, b) in list.try_iter()?.enumerate() {
            let at = format!("rule block {}", i + 1);
            let b = dict(&b?, &at)?;
            let act: String = opt(&b, "activation", &at, String::from("General"))?;
            blocks.push(RuleBlockSpec {
                name: opt(&b, "name", &at, String::new())?,
                enabled: opt(&b, "enabled", &at, true)?,
                conjunction: tnorm(&b, "conjunction", &at)?,
                disjunction: snorm(&b, "disjunction", &at)?,
                implication: tnorm(&b, "implication", &at)?,
                activation: Activation::parse(&act).map_err(|e| value_error(&format!("{at} activation"), e.message))?,
                rules: opt(&b, "rules", &at, Vec::new())?,
            });
        }
    }
    let firing_threshold: f64 = opt(d, "firing_threshold", "system", 0.0)?;
    let rem: String = opt(d, "remainder", "system", String::from("fmod"))?;
    let remainder = Remainder::parse(&rem).map_err(|e| value_error("system remainder", e.message))?;
    let mut hedges = Vec::new();
    if let Some(h) = d.get_item("hedges")? {
        let h = dict(&h, "system hedges")?;
        for (k, v) in h.iter() {
            let name: String = k.extract().map_err(|_| value_error("system hedges", "names must be strings"))?;
            let text: String = v.extract().map_err(|_| value_error(&format!("system hedges {name}"), "must be an expression (a string)"))?;
            hedges.push((name, text));
        }
    }
    Ok(EngineSpec { name, inputs, outputs, blocks, firing_threshold, remainder, hedges })
}

fn terms_to<'py>(py: Python<'py>, ts: &[TermSpec]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for t in ts {
        let d = PyDict::new(py);
        d.set_item("name", &t.name)?;
        d.set_item("kind", &t.kind)?;
        d.set_item("params", t.params.clone())?;
        d.set_item("text", &t.text)?;
        list.append(d)?;
    }
    Ok(list)
}

fn spec_to<'py>(py: Python<'py>, s: &EngineSpec) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &s.name)?;
    let ins = PyList::empty(py);
    for v in &s.inputs {
        let e = PyDict::new(py);
        e.set_item("name", &v.name)?;
        e.set_item("enabled", v.enabled)?;
        e.set_item("range", (v.min, v.max))?;
        e.set_item("lock_range", v.lock_range)?;
        e.set_item("fuzzifier", v.fuzzifier.to_text())?;
        e.set_item("terms", terms_to(py, &v.terms)?)?;
        ins.append(e)?;
    }
    d.set_item("inputs", ins)?;
    let outs = PyList::empty(py);
    for v in &s.outputs {
        let e = PyDict::new(py);
        e.set_item("name", &v.name)?;
        e.set_item("enabled", v.enabled)?;
        e.set_item("range", (v.min, v.max))?;
        e.set_item("lock_range", v.lock_range)?;
        e.set_item("aggregation", v.aggregation.as_ref().map(|a| a.to_text()))?;
        e.set_item("defuzzifier", v.defuzzifier.map(|f| f.to_text()))?;
        e.set_item("default", v.default)?;
        e.set_item("lock_previous", v.lock_previous)?;
        e.set_item("terms", terms_to(py, &v.terms)?)?;
        outs.append(e)?;
    }
    d.set_item("outputs", outs)?;
    let blocks = PyList::empty(py);
    for b in &s.blocks {
        let e = PyDict::new(py);
        e.set_item("name", &b.name)?;
        e.set_item("enabled", b.enabled)?;
        e.set_item("conjunction", b.conjunction.as_ref().map(|t| t.to_text()))?;
        e.set_item("disjunction", b.disjunction.as_ref().map(|t| t.to_text()))?;
        e.set_item("implication", b.implication.as_ref().map(|t| t.to_text()))?;
        e.set_item("activation", b.activation.to_text())?;
        e.set_item("rules", b.rules.clone())?;
        blocks.append(e)?;
    }
    d.set_item("rule_blocks", blocks)?;
    d.set_item("firing_threshold", s.firing_threshold)?;
    d.set_item("remainder", s.remainder.name())?;
    let hedges = PyDict::new(py);
    for (k, v) in &s.hedges {
        hedges.set_item(k, v)?;
    }
    d.set_item("hedges", hedges)?;
    Ok(d)
}

/// A variable of a fuzzy system: name, range and term names.
#[pyclass(name = "Variable", module = "adaptfuzz._core", frozen, get_all)]
pub struct PyVariable {
    name: String,
    range: (f64, f64),
    terms: Vec<String>,
}

#[pymethods]
impl PyVariable {
    #[new]
    #[pyo3(signature = (name, range, terms))]
    fn new(#[pyo3(from_py_with = text)] name: String, range: (f64, f64), #[pyo3(from_py_with = texts)] terms: Vec<String>) -> Self {
        Self { name, range, terms }
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let v = slf.get();
        reduce(slf.get_type().as_any(), &kwargs!(slf.py(), "name" => &v.name, "range" => v.range, "terms" => v.terms.clone()), None)
    }
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        equal(slf.as_any(), other)
    }
    fn __repr__(&self) -> String {
        format!("Variable({:?}, range={:?}, terms={:?})", self.name, self.range, self.terms)
    }
}

/// A general fuzzy inference system (Mamdani, Larsen, Takagi-Sugeno, Tsukamoto, hybrid) with
/// fuzzylite's semantics. Read one with `adaptfuzz.io.read_fis` / `read_fll`.
#[pyclass(name = "FuzzySystem", module = "adaptfuzz._core", frozen)]
pub struct PyFuzzySystem {
    pub inner: Engine,
    ws: Mutex<Workspace>,
}

#[pymethods]
impl PyFuzzySystem {
    /// Build from a specification dict (see `spec()`).
    #[new]
    fn new(spec: &Bound<'_, PyAny>) -> PyResult<Self> {
        let d = dict(spec, "system")?;
        let inner = Engine::new(spec_from(&d)?).map_err(err)?;
        let ws = Mutex::new(inner.workspace());
        Ok(Self { inner, ws })
    }

    /// The specification dict this system was built from.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        spec_to(py, self.inner.spec())
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.spec().name.clone()
    }
    /// "Mamdani", "Larsen", "TakagiSugeno", "Tsukamoto", "Hybrid" or "Unknown".
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }
    #[getter]
    fn inputs(&self) -> Vec<PyVariable> {
        self.inner.spec().inputs.iter().map(|v| PyVariable { name: v.name.clone(), range: (v.min, v.max), terms: v.terms.iter().map(|t| t.name.clone()).collect() }).collect()
    }
    #[getter]
    fn outputs(&self) -> Vec<PyVariable> {
        self.inner.spec().outputs.iter().map(|v| PyVariable { name: v.name.clone(), range: (v.min, v.max), terms: v.terms.iter().map(|t| t.name.clone()).collect() }).collect()
    }
    #[getter]
    fn n_rules(&self) -> usize {
        self.inner.n_rules()
    }
    /// Rule texts, in the order of `firing`.
    #[getter]
    fn rules(&self) -> Vec<String> {
        self.inner.rules().iter().map(|r| r.text.clone()).collect()
    }

    /// Outputs at X: shape (n, inputs) -> (n, outputs), in parallel with the GIL released; a
    /// 1-D X of length inputs is one row -> (outputs,). With `detail`, a dict of how each row's
    /// outputs came about (see `detail_rows`).
    #[pyo3(signature = (x, detail = false))]
    fn evaluate<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, #[pyo3(from_py_with = flag)] detail: bool) -> PyResult<Bound<'py, PyAny>> {
        let (ni, no) = (self.inner.n_inputs(), self.inner.n_outputs());
        if detail {
            return self.detail_rows(py, x).map(|d| d.into_any());
        }
        if let Ok(a) = x.extract::<PyReadonlyArray1<'_, f64>>() {
            let v = a.as_array().to_vec();
            return self.one(py, &v);
        }
        if let Ok(a) = x.extract::<PyReadonlyArray2<'_, f64>>() {
            if a.shape()[1] != ni {
                return Err(value_error("X", format!("must have {ni} columns (one per input), got {}", a.shape()[1])));
            }
            let rows = a.shape()[0];
            let owned;
            let xs: &[f64] = match (a.is_c_contiguous(), a.as_slice()) {
                (true, Ok(s)) => s,
                _ => {
                    owned = a.as_array().iter().copied().collect::<Vec<f64>>();
                    &owned
                }
            };
            return self.rows(py, xs, rows, no);
        }
        if let Ok(v) = x.extract::<Vec<f64>>() {
            return self.one(py, &v);
        }
        let (v, rows, cols) = mat2(x, "X")?;
        if cols != ni {
            return Err(value_error("X", format!("must have {ni} columns (one per input), got {cols}")));
        }
        self.rows(py, &v, rows, no)
    }

    /// Per rule, the (variable, term) of each antecedent proposition (term None for `any`) and
    /// the (output, term) of each consequent: `[(propositions, consequents)]`, in the order of
    /// `rules`.
    #[allow(clippy::type_complexity)]
    fn rule_terms(&self) -> Vec<(Vec<(String, Option<String>)>, Vec<(String, String)>)> {
        use adaptfuzz_core::fuzzy::rule::VarRef;
        let spec = self.inner.spec();
        let name = |v: VarRef| match v {
            VarRef::Input(i) => (&spec.inputs[i].name, &spec.inputs[i].terms),
            VarRef::Output(o) => (&spec.outputs[o].name, &spec.outputs[o].terms),
        };
        self.inner
            .rules()
            .iter()
            .map(|r| {
                let props = r.propositions.iter().map(|p| {
                    let (n, ts) = name(p.var);
                    (n.clone(), p.term.map(|t| ts[t].name.clone()))
                });
                let cons = r.consequents.iter().map(|c| (spec.outputs[c.output].name.clone(), spec.outputs[c.output].terms[c.term].name.clone()));
                (props.collect(), cons.collect())
            })
            .collect()
    }

    /// Firing strength (weight x antecedent) of each rule at one input, 0 below the firing
    /// threshold (before any activation method other than General).
    fn firing<'py>(&self, py: Python<'py>, #[pyo3(from_py_with = reals)] x: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut ws = self.ws.lock().map_err(|_| value_error("system", "workspace poisoned"))?;
        let mut d = vec![0.0; self.inner.n_rules()];
        self.inner.firing(&x, &mut ws, &mut d).map_err(err)?;
        Ok(array1(py, d))
    }

    /// Membership of term `term` of variable `variable` at each x (for plots).
    fn membership<'py>(&self, py: Python<'py>, #[pyo3(from_py_with = text)] variable: String, #[pyo3(from_py_with = text)] term: String, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let xs = vec1(x, "x")?;
        let s = self.inner.spec();
        let (terms, var_index) = if let Some(i) = s.inputs.iter().position(|v| v.name == variable) {
            (self.inner.input_terms(i), i)
        } else if let Some(o) = s.outputs.iter().position(|v| v.name == variable) {
            (self.inner.output_terms(o), s.inputs.len() + o)
        } else {
            return Err(value_error("variable", format!("no variable {variable:?}")));
        };
        let t = terms.iter().find(|t| t.name == term).ok_or_else(|| value_error("term", format!("variable {variable:?} has no term {term:?}")))?;
        let mut vars = vec![0.0; s.inputs.len() + s.outputs.len()];
        Ok(array1(py, xs.iter().map(|&x| {
            vars[var_index] = x;
            t.membership(x, &vars)
        }).collect()))
    }

    /// The equivalent grid system and its consequents Theta-hat, for a complete grid of rules
    /// with constant consequents on triangular partitions: `(GridFls, theta)`.
    fn to_grid<'py>(&self, py: Python<'py>) -> PyResult<(PyGridFls, Bound<'py, PyArray1<f64>>)> {
        let (g, theta) = adaptfuzz_core::fuzzy::bridge::to_grid(&self.inner).map_err(err)?;
        Ok((PyGridFls { inner: g }, array1(py, theta)))
    }

    /// The constant consequent of each rule (Theta-hat(0) of the adaptive version).
    fn rule_constants<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(py, adaptfuzz_core::fuzzy::bridge::rule_constants(&self.inner).map_err(err)?))
    }

    /// Outputs at X as `evaluate` gives them, and per output the number of rows in which no
    /// rule activated it (it took its no-rule-fired value): `(Y, counts)`.
    fn evaluate_counting<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<(Bound<'py, PyAny>, Vec<u64>)> {
        let no = self.inner.n_outputs();
        let (v, rows, one_row) = self.input_rows(x, false)?;
        let mut out = vec![0.0; rows * no];
        let mut counts = vec![0u64; no];
        let eng = &self.inner;
        self.with_workspace(|ws| py.detach(|| adaptfuzz_core::fuzzy::fallback::evaluate_rows_counting(eng, &v, &mut out, &mut counts, ws)))?.map_err(err)?;
        let y = if one_row { array1(py, out).into_any() } else { array2(py, out, rows, no)?.into_any() };
        Ok((y, counts))
    }

    /// Per output, what it gives when no rule activates it: "midpoint", "nan", "previous" or
    /// the default value as text.
    #[getter]
    fn no_rule_fired(&self) -> Vec<String> {
        self.inner.spec().outputs.iter().map(|o| NoRuleFired::of(o).to_text()).collect()
    }

    /// A copy whose outputs (or the output named `output`) take `policy` when no rule
    /// activates them: "midpoint", "nan", "previous" or a number (the default value).
    #[pyo3(signature = (policy, output = None))]
    fn with_no_rule_fired(&self, policy: &Bound<'_, PyAny>, #[pyo3(from_py_with = opt_text)] output: Option<String>) -> PyResult<Self> {
        let output = output.as_deref();
        let p = match policy.extract::<String>() {
            Ok(name) => NoRuleFired::parse(&name).map_err(err)?,
            Err(_) => match real_of(policy, "policy") {
                Ok(v) if v.is_nan() => NoRuleFired::Nan,
                Ok(v) => NoRuleFired::Default(v),
                Err(_) => return Err(value_error("no_rule_fired", "must be 'midpoint', 'nan', 'previous' or a number")),
            },
        };
        let mut spec = self.inner.spec().clone();
        if let Some(name) = output {
            if !spec.outputs.iter().any(|o| o.name == name) {
                return Err(value_error("output", format!("no output {name:?}")));
            }
        }
        for o in spec.outputs.iter_mut().filter(|o| output.is_none_or(|n| n == o.name)) {
            p.apply(o);
        }
        let inner = Engine::new(spec).map_err(err)?;
        let ws = Mutex::new(inner.workspace());
        Ok(Self { inner, ws })
    }

    /// Forget lock-previous state.
    fn reset(&self) -> PyResult<()> {
        let mut ws = self.ws.lock().map_err(|_| value_error("system", "workspace poisoned"))?;
        *ws = self.inner.workspace();
        Ok(())
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(slf.get_type().as_any(), &kwargs!(slf.py(), "spec" => slf.get().spec(slf.py())?), None)
    }
    /// Equal when the specifications are (NaN defaults equal).
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        match other.cast::<Self>() {
            Ok(o) => same(slf.get().spec(slf.py())?.as_any(), o.get().spec(slf.py())?.as_any()),
            Err(_) => Ok(false),
        }
    }
    fn __repr__(&self) -> String {
        format!("FuzzySystem({:?}, kind={}, inputs={}, outputs={}, rules={})", self.inner.spec().name, self.inner.kind(), self.inner.n_inputs(), self.inner.n_outputs(), self.inner.n_rules())
    }
}

impl PyFuzzySystem {
    /// Run `f` with the system's own workspace when previous values carry over between calls
    /// (lock-previous), with a fresh one otherwise.
    fn with_workspace<R>(&self, f: impl FnOnce(&mut Workspace) -> R) -> PyResult<R> {
        if self.inner.is_stateful() {
            let mut ws = self.ws.lock().map_err(|_| value_error("system", "workspace poisoned"))?;
            Ok(f(&mut ws))
        } else {
            Ok(f(&mut self.inner.workspace()))
        }
    }

    /// The rows of X, row-major, their number and whether X was one 1-D row (whose length is
    /// checked only with `check_row`: the core checks it otherwise).
    fn input_rows(&self, x: &Bound<'_, PyAny>, check_row: bool) -> PyResult<(Vec<f64>, usize, bool)> {
        let ni = self.inner.n_inputs();
        if is_vector(x) {
            let v = vec1(x, "X")?;
            if check_row && v.len() != ni {
                return Err(value_error("X", format!("must have {ni} values (one per input), got {}", v.len())));
            }
            return Ok((v, 1, true));
        }
        let (v, rows, cols) = mat2(x, "X")?;
        if cols != ni {
            return Err(value_error("X", format!("must have {ni} columns (one per input), got {cols}")));
        }
        Ok((v, rows, false))
    }

    /// The inference detail of every row of X (a 1-D X is one row), rows in order with the
    /// system's workspace when an output keeps its previous value. Every array has a leading
    /// row axis n:
    /// ```text
    /// {"y": (n, outputs), "inputs": [names], "outputs": [names], "rules": [texts],
    ///  "membership": {input: (n, terms)},        degree of each term at the input
    ///  "activation": (n, rules),                 weight x antecedent degree
    ///  "firing": (n, rules),                     degree the rule fired with (0: did not fire)
    ///  "term_degree": {output: (n, terms)},      aggregated activation of each output term
    ///  "term_value": {output: (n, terms)},       z of weighted outputs' activated terms, else NaN
    ///  "grid": {output: (samples,)},             sampled outputs only: the defuzzifier's abscissae
    ///  "aggregated": {output: (n, samples)},     the aggregated set on that grid
    ///  "fell_back": (n, outputs) bool}           no rule activated the output
    /// ```
    fn detail_rows<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        use adaptfuzz_core::fuzzy::engine::Detail;
        let eng = &self.inner;
        let (ni, no) = (eng.n_inputs(), eng.n_outputs());
        let (v, n, _) = self.input_rows(x, true)?;
        let z = eng.detail_sizes();
        let (mut y, mut mu, mut act, mut fir) = (vec![0.0; n * no], vec![0.0; n * z.membership], vec![0.0; n * z.rules], vec![0.0; n * z.rules]);
        let (mut td, mut tv, mut agg, mut fb) = (vec![0.0; n * z.output_terms], vec![0.0; n * z.output_terms], vec![0.0; n * z.samples], vec![false; n * z.outputs]);
        self.with_workspace(|ws| py.detach(|| {
            for k in 0..n {
                let mut d = Detail {
                    membership: &mut mu[k * z.membership..(k + 1) * z.membership],
                    activation: &mut act[k * z.rules..(k + 1) * z.rules],
                    firing: &mut fir[k * z.rules..(k + 1) * z.rules],
                    term_degree: &mut td[k * z.output_terms..(k + 1) * z.output_terms],
                    term_value: &mut tv[k * z.output_terms..(k + 1) * z.output_terms],
                    aggregated: &mut agg[k * z.samples..(k + 1) * z.samples],
                    fell_back: &mut fb[k * z.outputs..(k + 1) * z.outputs],
                };
                eng.evaluate_detail(&v[k * ni..(k + 1) * ni], &mut y[k * no..(k + 1) * no], ws, &mut d)?;
            }
            Ok::<_, adaptfuzz_core::Error>(())
        }))?
        .map_err(err)?;
        // columns [start, start + width) of an (n, stride) row-major buffer, as an (n, width) array
        let cols = |buf: &[f64], stride: usize, start: usize, width: usize| -> PyResult<Bound<'py, PyAny>> {
            let v: Vec<f64> = (0..n).flat_map(|k| buf[k * stride + start..k * stride + start + width].iter().copied()).collect();
            Ok(array2(py, v, n, width)?.into_any())
        };
        let spec = eng.spec();
        let out = PyDict::new(py);
        out.set_item("y", array2(py, y, n, no)?)?;
        out.set_item("inputs", spec.inputs.iter().map(|v| v.name.clone()).collect::<Vec<_>>())?;
        out.set_item("outputs", spec.outputs.iter().map(|v| v.name.clone()).collect::<Vec<_>>())?;
        out.set_item("rules", eng.rules().iter().map(|r| r.text.clone()).collect::<Vec<_>>())?;
        let membership = PyDict::new(py);
        let mut at = 0;
        for v in &spec.inputs {
            membership.set_item(&v.name, cols(&mu, z.membership, at, v.terms.len())?)?;
            at += v.terms.len();
        }
        out.set_item("membership", membership)?;
        out.set_item("activation", array2(py, act, n, z.rules)?)?;
        out.set_item("firing", array2(py, fir, n, z.rules)?)?;
        let (degree, value, grid, aggregated) = (PyDict::new(py), PyDict::new(py), PyDict::new(py), PyDict::new(py));
        let (mut at, mut sat) = (0, 0);
        for (o, v) in spec.outputs.iter().enumerate() {
            degree.set_item(&v.name, cols(&td, z.output_terms, at, v.terms.len())?)?;
            value.set_item(&v.name, cols(&tv, z.output_terms, at, v.terms.len())?)?;
            at += v.terms.len();
            let g = eng.sample_grid(o);
            if !g.is_empty() {
                grid.set_item(&v.name, array1(py, g.to_vec()))?;
                aggregated.set_item(&v.name, cols(&agg, z.samples, sat, g.len())?)?;
                sat += g.len();
            }
        }
        out.set_item("term_degree", degree)?;
        out.set_item("term_value", value)?;
        out.set_item("grid", grid)?;
        out.set_item("aggregated", aggregated)?;
        let fell = numpy::PyArray1::from_vec(py, fb).reshape([n, no])?;
        out.set_item("fell_back", fell)?;
        Ok(out)
    }

    fn one<'py>(&self, py: Python<'py>, x: &[f64]) -> PyResult<Bound<'py, PyAny>> {
        let mut out = vec![0.0; self.inner.n_outputs()];
        let mut ws = self.ws.lock().map_err(|_| value_error("system", "workspace poisoned"))?;
        self.inner.evaluate(x, &mut out, &mut ws).map_err(err)?;
        Ok(array1(py, out).into_any())
    }

    fn rows<'py>(&self, py: Python<'py>, x: &[f64], rows: usize, no: usize) -> PyResult<Bound<'py, PyAny>> {
        let eng = &self.inner;
        let mut out = vec![0.0; rows * no];
        if eng.is_stateful() {
            let mut ws = self.ws.lock().map_err(|_| value_error("system", "workspace poisoned"))?;
            let ni = eng.n_inputs();
            for k in 0..rows {
                eng.evaluate(&x[k * ni..(k + 1) * ni], &mut out[k * no..(k + 1) * no], &mut ws).map_err(err)?;
            }
        } else {
            py.detach(|| eng.evaluate_rows(x, &mut out)).map_err(err)?;
        }
        Ok(array2(py, out, rows, no)?.into_any())
    }
}

/// Rule texts of a 2-input grid from a table like the paper's Table 1.
#[pyfunction]
#[pyo3(signature = (table, output))]
fn table_rules(#[pyo3(from_py_with = text)] table: String, #[pyo3(from_py_with = text)] output: String) -> PyResult<Vec<String>> {
    adaptfuzz_core::fuzzy::rule::table_rules(&table, &output).map_err(err)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(table_rules, m)?)?;
    m.add_class::<PyFuzzySystem>()?;
    m.add_class::<PyVariable>()?;
    Ok(())
}
