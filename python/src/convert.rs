//! Scenarios between Python objects, TOML text and the library's `Scenario`.
//!
//! A scenario crosses the boundary as a plain dict with the keys of the TOML format
//! (`{"gears": {"module": 2e-3, ...}, ...}`); the library validates it with the same
//! checks and key names as a TOML file.

use geardyn::Scenario;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use toml::Value;

use crate::errors::{scenario_error, to_py};

/// `key` below `parent` in dotted form.
fn child(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// A Python object as a TOML value, or a `ScenarioError` naming `key` if it has no TOML
/// equivalent. Integers stay integers (`teeth`); NumPy scalars and arrays convert through
/// `tolist`.
fn to_value(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<Value> {
    let py = obj.py();
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<i64>().map(Value::Integer).map_err(|_| {
            scenario_error(
                py,
                key,
                format!("scenario key `{key}`: integer {obj} is out of range"),
            )
        });
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(obj.extract()?));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.extract::<String>()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return to_table(d, key).map(Value::Table);
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .enumerate()
            .map(|(i, item)| to_value(&item?, &format!("{key}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(Value::Array(items));
    }
    // NumPy scalars and arrays: `tolist` gives Python ints, floats and lists.
    if obj.hasattr("tolist")? {
        let plain = obj.call_method0("tolist")?;
        if !plain.is(obj) {
            return to_value(&plain, key);
        }
    }
    let type_name = obj.get_type().name()?.to_string();
    Err(scenario_error(
        py,
        key,
        format!(
            "scenario key `{key}`: a value of type `{type_name}` has no TOML equivalent \
             (expected a number, a string, a list or a dict)"
        ),
    ))
}

/// A Python dict as a TOML table; keys must be strings.
fn to_table(dict: &Bound<'_, PyDict>, parent: &str) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (k, v) in dict.iter() {
        let Ok(name) = k.cast::<PyString>() else {
            let shown = k.repr()?.to_string();
            let key = child(parent, &shown);
            return Err(scenario_error(
                dict.py(),
                &key,
                format!("scenario key `{key}`: keys must be strings, found {shown}"),
            ));
        };
        let name: String = name.extract()?;
        let key = child(parent, &name);
        let value = to_value(&v, &key)?;
        table.insert(name, value);
    }
    Ok(table)
}

/// A TOML value as a plain Python object.
fn from_value<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(f) => f.into_pyobject(py)?.into_any(),
        Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(from_value(py, item)?)?;
            }
            list.into_any()
        }
        Value::Table(table) => {
            let dict = PyDict::new(py);
            for (k, v) in table {
                dict.set_item(k, from_value(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// The library scenario of a Python dict (validated).
pub(crate) fn scenario_of(dict: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    let py = dict.py();
    let Ok(dict) = dict.cast::<PyDict>() else {
        let type_name = dict.get_type().name()?.to_string();
        return Err(scenario_error(
            py,
            "(top level)",
            format!("scenario key `(top level)`: expected a dict of sections, found `{type_name}`"),
        ));
    };
    let table = to_table(dict, "")?;
    Scenario::from_deserializer(Value::Table(table.clone())).map_err(|e| match e {
        geardyn::Error::Scenario { key, reason } => {
            let found = value_at(&table, &key).map(Value::to_string);
            let message = match found {
                Some(found) if !reason.contains(&found) => {
                    format!("scenario key `{key}`: {reason} (found {found})")
                }
                _ => format!("scenario key `{key}`: {reason}"),
            };
            scenario_error(py, &key, message)
        }
        e => to_py(py, e),
    })
}

/// The value at a dotted key of `table`, if there is one.
fn value_at<'a>(table: &'a toml::Table, key: &str) -> Option<&'a Value> {
    let mut parts = key.split('.');
    let mut value = table.get(parts.next()?)?;
    for part in parts {
        value = value.as_table()?.get(part)?;
    }
    Some(value)
}

/// A library scenario as a plain Python dict.
pub(crate) fn dict_of<'py>(py: Python<'py>, scenario: &Scenario) -> PyResult<Bound<'py, PyAny>> {
    let value = Value::try_from(scenario)
        .map_err(|e| crate::errors::GeardynError::new_err(e.to_string()))?;
    from_value(py, &value)
}

/// Parses and validates TOML text; returns the scenario as a dict.
#[pyfunction]
pub(crate) fn scenario_from_toml<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let scenario = Scenario::from_toml(text).map_err(|e| to_py(py, e))?;
    dict_of(py, &scenario)
}

/// Reads, parses and validates a TOML file; returns the scenario as a dict.
#[pyfunction]
pub(crate) fn scenario_from_file<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = Scenario::from_file(&path).map_err(|e| match e {
        geardyn::Error::Io { .. } => pyo3::exceptions::PyOSError::new_err(e.to_string()),
        e => to_py(py, e),
    })?;
    dict_of(py, &scenario)
}

/// Validates a dict; returns its canonical form (every optional key filled in).
#[pyfunction]
pub(crate) fn scenario_from_dict<'py>(
    py: Python<'py>,
    dict: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_of(dict)?;
    dict_of(py, &scenario)
}

/// The TOML text of a scenario dict.
#[pyfunction]
pub(crate) fn scenario_to_toml(dict: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(scenario_of(dict)?.to_toml())
}

/// The paper's case as a dict.
#[pyfunction]
pub(crate) fn scenario_paper(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    dict_of(py, &Scenario::paper())
}
