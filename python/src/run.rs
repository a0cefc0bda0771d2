//! Simulations and sweeps, with the GIL released while the library integrates.

use geardyn::analysis::{RattleMetrics, rattle_metrics};
use geardyn::sweep::{Parallelism, sweep};
use geardyn::{Flank, Response, Scenario};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::scenario_of;
use crate::errors::to_py;

/// The Python objects of a response: `(columns, impacts, stats, sample_rate)` with the
/// columns a dict of NumPy arrays by name (`contact` as `int8` codes), the impacts a dict
/// of three arrays (`t`, `flank` as +1 drive / -1 coast, `velocity`) and the stats a dict.
pub(crate) fn response_objects<'py>(
    py: Python<'py>,
    response: &Response,
) -> PyResult<Bound<'py, PyAny>> {
    let columns = PyDict::new(py);
    for &name in geardyn::pair::COLUMN_NAMES {
        match response.column(name) {
            Some(values) => columns.set_item(name, PyArray1::from_slice(py, values))?,
            None => {
                let codes: Vec<i8> = response.contact().iter().map(|c| c.code()).collect();
                columns.set_item(name, PyArray1::from_vec(py, codes))?
            }
        }
    }
    let impacts = response.impacts();
    let impact_dict = PyDict::new(py);
    let t: Vec<f64> = impacts.iter().map(|i| i.t).collect();
    let flank: Vec<i8> = impacts
        .iter()
        .map(|i| if i.flank == Flank::Drive { 1 } else { -1 })
        .collect();
    let velocity: Vec<f64> = impacts.iter().map(|i| i.velocity).collect();
    impact_dict.set_item("t", PyArray1::from_vec(py, t))?;
    impact_dict.set_item("flank", PyArray1::from_vec(py, flank))?;
    impact_dict.set_item("velocity", PyArray1::from_vec(py, velocity))?;
    let s = response.stats();
    let stats = PyDict::new(py);
    stats.set_item("rhs_evals", s.rhs_evals)?;
    stats.set_item("steps", s.steps)?;
    stats.set_item("accepted", s.accepted)?;
    stats.set_item("rejected", s.rejected)?;
    stats.set_item("events", s.events)?;
    let out = (columns, impact_dict, stats, response.sample_rate());
    Ok(out.into_pyobject(py)?.into_any())
}

/// Simulates a scenario dict; returns `(columns, impacts, stats, sample_rate)`.
#[pyfunction]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_of(scenario)?;
    let response = py
        .detach(|| -> geardyn::Result<Response> {
            let pair = scenario.pair()?;
            pair.simulate(&scenario.simulation()?)
        })
        .map_err(|e| to_py(py, e))?;
    response_objects(py, &response)
}

/// The rattle metrics of one scenario and its closed-form threshold, as flat
/// `(name, value)` pairs in a fixed order.
pub(crate) fn metric_pairs(m: &RattleMetrics, a_crit: f64) -> Vec<(&'static str, f64)> {
    vec![
        ("impacts_drive", m.impacts[0] as f64),
        ("impacts_coast", m.impacts[1] as f64),
        ("impacts_per_cycle_drive", m.impacts_per_cycle[0]),
        ("impacts_per_cycle_coast", m.impacts_per_cycle[1]),
        ("mean_impact_velocity_drive", m.mean_impact_velocity[0]),
        ("mean_impact_velocity_coast", m.mean_impact_velocity[1]),
        ("max_impact_velocity_drive", m.max_impact_velocity[0]),
        ("max_impact_velocity_coast", m.max_impact_velocity[1]),
        ("impact_energy_drive", m.impact_energy[0]),
        ("impact_energy_coast", m.impact_energy[1]),
        ("side_changes", m.side_changes as f64),
        ("contact_fraction_drive", m.contact_fraction[0]),
        ("contact_fraction_coast", m.contact_fraction[1]),
        ("rattle_index", m.rattle_index),
        ("mesh_force_rms_drive", m.mesh_force_rms[0]),
        ("mesh_force_rms_coast", m.mesh_force_rms[1]),
        ("bearing_force_rms_pinion", m.bearing_force_rms[0]),
        ("bearing_force_rms_gear", m.bearing_force_rms[1]),
        ("duration", m.duration),
        ("samples", m.samples as f64),
        ("a_crit", a_crit),
    ]
}

/// Simulates `scenario` streaming its samples into the rattle metrics from `t_from` on.
fn rattle_of(scenario: &Scenario, t_from: f64) -> geardyn::Result<Vec<(&'static str, f64)>> {
    let pair = scenario.pair()?;
    let metrics = rattle_metrics(&pair, &scenario.simulation()?, t_from)?;
    Ok(metric_pairs(&metrics, pair.rattle_threshold()?))
}

fn pairs_to_dict<'py>(py: Python<'py>, pairs: &[(&str, f64)]) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (k, v) in pairs {
        dict.set_item(k, v)?;
    }
    Ok(dict)
}

/// The rattle metrics of one scenario dict (simulated without keeping its samples), with
/// the closed-form threshold `a_crit`, as a dict of floats.
#[pyfunction]
pub(crate) fn rattle_point<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    t_from: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = scenario_of(scenario)?;
    let pairs = py
        .detach(|| rattle_of(&scenario, t_from))
        .map_err(|e| to_py(py, e))?;
    pairs_to_dict(py, &pairs)
}

/// The rattle metrics of many scenario dicts on the library's own thread pool (rayon),
/// in order: the in-process sweep, without Python between the points.
#[pyfunction]
pub(crate) fn sweep_rattle<'py>(
    py: Python<'py>,
    scenarios: Vec<Bound<'py, PyAny>>,
    t_from: f64,
    threads: usize,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let scenarios = scenarios
        .iter()
        .map(scenario_of)
        .collect::<PyResult<Vec<_>>>()?;
    let results = py.detach(|| {
        sweep(&scenarios, Parallelism::Threads(threads), &|_, _| {}, |s| {
            rattle_of(s, t_from)
        })
    });
    results
        .into_iter()
        .map(|r| pairs_to_dict(py, &r.map_err(|e| to_py(py, e))?))
        .collect()
}
