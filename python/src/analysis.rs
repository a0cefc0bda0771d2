//! The library's analysis functions on NumPy arrays and scenario dicts.

use geardyn::analysis::{RattleAccumulator, poincare_samples};
use geardyn::signal::Window;
use geardyn::{Flank, Impact, ResponseObserver, Sample};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::scenario_of;
use crate::errors::{ParameterError, to_py};
use crate::run::metric_pairs;

/// `(frequencies, amplitudes)`.
type Spectrum<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

fn window_of(name: &str) -> PyResult<Window> {
    Ok(match name.to_ascii_lowercase().as_str() {
        "rectangular" | "boxcar" | "none" => Window::Rectangular,
        "hann" | "hanning" => Window::Hann,
        "hamming" => Window::Hamming,
        "blackman" => Window::Blackman,
        "flattop" | "flat_top" => Window::FlatTop,
        _ => {
            return Err(ParameterError::new_err(format!(
                "invalid window = `{name}`: expected one of rectangular, hann, hamming, \
                 blackman, flattop"
            )));
        }
    })
}

/// The one-sided amplitude spectrum of `signal` sampled at `sample_rate` [Hz]:
/// `(frequencies [Hz], amplitudes [unit of the signal])`.
#[pyfunction]
#[pyo3(signature = (signal, sample_rate, window = "hann", detrend = false))]
pub(crate) fn amplitude_spectrum<'py>(
    py: Python<'py>,
    signal: PyReadonlyArray1<'py, f64>,
    sample_rate: f64,
    window: &str,
    detrend: bool,
) -> PyResult<Spectrum<'py>> {
    let window = window_of(window)?;
    let values = signal.as_slice()?;
    let spectrum = py
        .detach(|| geardyn::signal::amplitude_spectrum(values, sample_rate, window, detrend))
        .map_err(|e| to_py(py, e))?;
    Ok((
        PyArray1::from_slice(py, spectrum.frequencies()),
        PyArray1::from_slice(py, spectrum.amplitudes()),
    ))
}

/// The closed-form rattle threshold `A_crit` [rad/s^2] from its six parameters.
#[pyfunction]
pub(crate) fn rattle_threshold(
    py: Python<'_>,
    gear_inertia: f64,
    shaft_damping: f64,
    drag_torque: f64,
    base_radius_ratio: f64,
    mean_speed: f64,
    excitation_frequency: f64,
) -> PyResult<f64> {
    geardyn::pair::rattle_threshold(
        gear_inertia,
        shaft_damping,
        drag_torque,
        base_radius_ratio,
        mean_speed,
        excitation_frequency,
    )
    .map_err(|e| to_py(py, e))
}

/// The closed-form rattle threshold `A_crit` [rad/s^2] of a scenario dict.
#[pyfunction]
pub(crate) fn scenario_rattle_threshold(scenario: &Bound<'_, PyAny>) -> PyResult<f64> {
    let py = scenario.py();
    let scenario = scenario_of(scenario)?;
    scenario
        .pair()
        .and_then(|p| p.rattle_threshold())
        .map_err(|e| to_py(py, e))
}

fn column<'py>(columns: &Bound<'py, PyDict>, name: &str) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let Some(values) = columns.get_item(name)? else {
        return Err(ParameterError::new_err(format!(
            "invalid columns: the column `{name}` is missing"
        )));
    };
    values.extract()
}

/// The rattle metrics of a response given as columns (a dict of float64 arrays by name,
/// `contact` as its codes) and impacts (`t`, `flank` +1/-1, `velocity`), for the pair and
/// excitation of a scenario dict, from `t_from` [s] on.
#[pyfunction]
pub(crate) fn rattle_metrics_of<'py>(
    py: Python<'py>,
    columns: &Bound<'py, PyDict>,
    impacts: &Bound<'py, PyDict>,
    scenario: &Bound<'py, PyAny>,
    t_from: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = scenario_of(scenario)?;
    let pair = scenario.pair().map_err(|e| to_py(py, e))?;
    let mut acc = RattleAccumulator::for_pair(&pair, t_from).map_err(|e| to_py(py, e))?;
    let arrays = geardyn::pair::COLUMN_NAMES
        .iter()
        .map(|&name| Ok((name, column(columns, name)?)))
        .collect::<PyResult<Vec<_>>>()?;
    let slices = arrays
        .iter()
        .map(|(name, a)| Ok((*name, a.as_slice()?)))
        .collect::<PyResult<Vec<_>>>()?;
    let len = slices.first().map_or(0, |(_, s)| s.len());
    if let Some((name, s)) = slices.iter().find(|(_, s)| s.len() != len) {
        return Err(ParameterError::new_err(format!(
            "invalid columns: `{name}` has {} values, `t` has {len}",
            s.len()
        )));
    }
    for i in 0..len {
        let mut sample = Sample::default();
        for (name, s) in &slices {
            if !sample.set(name, s[i]) {
                return Err(ParameterError::new_err(format!(
                    "invalid columns: `{name}`[{i}] = {} is not a valid value",
                    s[i]
                )));
            }
        }
        acc.on_sample(&sample);
    }
    let t = column(impacts, "t")?;
    let v = column(impacts, "velocity")?;
    let flank: PyReadonlyArray1<'py, f64> = impacts
        .get_item("flank")?
        .ok_or_else(|| ParameterError::new_err("invalid impacts: `flank` is missing"))?
        .call_method1("astype", ("float64",))?
        .extract()?;
    for ((&t, &v), &f) in t
        .as_slice()?
        .iter()
        .zip(v.as_slice()?)
        .zip(flank.as_slice()?)
    {
        let flank = if f > 0.0 { Flank::Drive } else { Flank::Coast };
        acc.on_impact(&Impact::new(t, flank, v));
    }
    let metrics = acc.finish().map_err(|e| to_py(py, e))?;
    let a_crit = pair.rattle_threshold().map_err(|e| to_py(py, e))?;
    let dict = PyDict::new(py);
    for (k, v) in metric_pairs(&metrics, a_crit) {
        dict.set_item(k, v)?;
    }
    Ok(dict)
}

/// The Poincaré points of a scenario: its state once per excitation period after
/// `transient_periods` periods, `periods` of them, as `(t, dte, dte_rate)` arrays.
#[pyfunction]
pub(crate) fn poincare_points<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    transient_periods: usize,
    periods: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_of(scenario)?;
    let samples = py
        .detach(|| -> geardyn::Result<Vec<Sample>> {
            let pair = scenario.pair()?;
            let f_e = scenario.drive.excitation_hz;
            poincare_samples(
                &pair,
                &scenario.simulation()?,
                f_e,
                transient_periods,
                periods,
            )
        })
        .map_err(|e| to_py(py, e))?;
    let pick = |f: fn(&Sample) -> f64| PyArray1::from_vec(py, samples.iter().map(f).collect());
    let out = (pick(|s| s.t), pick(|s| s.dte), pick(|s| s.dte_rate));
    Ok(out.into_pyobject(py)?.into_any())
}
