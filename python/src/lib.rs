//! The native part of the `geardyn` Python package: scenarios as plain dicts in and out,
//! simulations with the GIL released, analysis on NumPy arrays and the in-process sweep.
//!
//! The Python layer (`python/python/geardyn/`) wraps these functions in the public API
//! (`Scenario`, `Response`, `simulate`, `sweep`); everything here takes and returns
//! built-in Python objects and NumPy arrays, so that it stays small and easy to stub.

mod analysis;
mod convert;
mod errors;
mod run;

use pyo3::prelude::*;

/// The native module `geardyn._geardyn`.
#[pymodule]
fn _geardyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add("COLUMN_NAMES", geardyn::pair::COLUMN_NAMES.to_vec())?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(convert::scenario_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(convert::scenario_from_file, m)?)?;
    m.add_function(wrap_pyfunction!(convert::scenario_from_dict, m)?)?;
    m.add_function(wrap_pyfunction!(convert::scenario_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(convert::scenario_paper, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::rattle_point, m)?)?;
    m.add_function(wrap_pyfunction!(run::sweep_rattle, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::amplitude_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::rattle_threshold, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::scenario_rattle_threshold, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::rattle_metrics_of, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::poincare_points, m)?)?;
    Ok(())
}
