//! PyO3 bindings of adaptfuzz-core: constructors, conversions, pickling and GIL release only.
//! Every number is computed in the core; every check is the core's.
//!
//! One file per concept. Each file uses only the files before it in this list (the `use
//! crate::` graph is a chain from the bottom up, with no cycle):
//!
//! 1. `errors`: the extension's errors `AdaptfuzzError` and `ParameterError` (re-exported by `adaptfuzz.errors`)
//! 2. `convert`: Python sequences and arrays to and from the core's slices
//! 3. `pickling`: `__reduce__` and equality by value
//! 4. `friction`: Stribeck, tanh and LuGre friction
//! 5. `plant`: the `Plant` base, the models and `PythonPlant`,
//!    and `literature_plant`: the adaptive-control literature's benchmark plants
//! 6. `adaptation`: the robust modifications of the adaptation law
//!    and `estimator`: the estimators of the error's derivatives (position-only measurement)
//! 7. `fuzzy`: triangular partitions and the grid fuzzy system
//! 8. `fis`: the general fuzzy system, its variables and rule tables
//! 9. `controller`: the `Controller` base and the adaptive controllers
//! 10. `baselines`: the controllers compared with the adaptive law,
//!     and `literature_controller`: the literature's adaptive controllers
//! 11. `metrics`: the metrics of a run
//! 12. `sim`: signals, settings, sensor, actuator and the simulation loop

use pyo3::prelude::*;

mod errors;
mod convert;
mod pickling;
mod friction;
mod plant;
mod literature_plant;
mod adaptation;
mod estimator;
mod fuzzy;
mod fis;
mod controller;
mod baselines;
mod literature_controller;
mod metrics;
mod sim;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    friction::register(m)?;
    plant::register(m)?;
    literature_plant::register(m)?;
    adaptation::register(m)?;
    estimator::register(m)?;
    fuzzy::register(m)?;
    fis::register(m)?;
    controller::register(m)?;
    baselines::register(m)?;
    literature_controller::register(m)?;
    metrics::register(m)?;
    sim::register(m)?;
    Ok(())
}
