//! The library's errors as Python exceptions, all subclasses of `ValueError`.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    _geardyn,
    GeardynError,
    PyValueError,
    "Base of every geardyn error (a ValueError)."
);
create_exception!(
    _geardyn,
    ScenarioError,
    GeardynError,
    "A scenario key is missing, unknown, of the wrong type or out of range; `.key` is the dotted key."
);
create_exception!(
    _geardyn,
    ParameterError,
    GeardynError,
    "A function argument is out of range; `.name` and `.value` name it."
);
create_exception!(
    _geardyn,
    SimulationError,
    GeardynError,
    "The integration failed (step size too small, too many steps, a non-finite state)."
);

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("GeardynError", py.get_type::<GeardynError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    Ok(())
}

/// A `ScenarioError` naming `key`, with `message`.
pub(crate) fn scenario_error(py: Python<'_>, key: &str, message: String) -> PyErr {
    let err = ScenarioError::new_err(message);
    // Setting an attribute on a fresh exception instance cannot fail in practice; if it
    // did, the message still names the key.
    let _ = err.value(py).setattr("key", key);
    err
}

/// The Python exception of a library error.
pub(crate) fn to_py(py: Python<'_>, e: geardyn::Error) -> PyErr {
    let message = e.to_string();
    match e {
        geardyn::Error::Scenario { key, .. } => scenario_error(py, &key, message),
        geardyn::Error::InvalidParameter { name, value, .. } => {
            let err = ParameterError::new_err(message);
            let _ = err.value(py).setattr("name", name);
            let _ = err.value(py).setattr("value", value.to_string());
            err
        }
        geardyn::Error::Integration(_) => SimulationError::new_err(message),
        _ => GeardynError::new_err(message),
    }
}
