"""Responses: columns, impacts, stats, pickling, the analysis functions against closed
forms, and simulations in parallel Python threads."""

import math
import os
import pickle
import threading
import time

import numpy as np
import pytest

import geardyn
from geardyn import Scenario


def test_response_columns_impacts_and_stats(short):
    r = geardyn.simulate(short)
    assert r.keys() == geardyn.COLUMN_NAMES
    assert all(len(r[k]) == len(r) for k in r.keys())
    assert np.allclose(np.diff(r.t), 1.0 / r.sample_rate)
    assert r.dte is r["dte"] and not r.dte.flags.writeable
    assert r["contact"].dtype == np.int8 and set(np.unique(r["contact"])) <= {-1, 0, 1, 2}
    assert r.impacts.dtype == geardyn.IMPACT_DTYPE
    drive, coast = r.impacts_on("drive"), r.impacts_on("coast")
    assert len(drive) > 0 and len(coast) > 0
    assert (drive["velocity"] > 0).all() and (coast["velocity"] < 0).all()
    assert r.stats["accepted"] > 0 and r.stats["rhs_evals"] > r.stats["accepted"]
    with pytest.raises(KeyError):
        r["no_such_column"]


def test_pickle_round_trips(short):
    r = geardyn.simulate(short)
    back = pickle.loads(pickle.dumps(r))
    assert back == r and back.stats == r.stats and np.array_equal(back.impacts, r.impacts)
    s = pickle.loads(pickle.dumps(short))
    assert s == short and s.to_dict() == short.to_dict()
    # A scenario pickles as its dict: plain data for a Dask worker.
    constructor, (payload,) = short.__reduce__()
    assert payload == short.to_dict() and constructor(payload) == short


def test_a_failing_integration_is_a_value_error():
    tiny = Scenario.paper().replace({"run.integrator": "rk4", "run.rk4_step": 0.1, "run.t_end": 0.2})
    try:
        geardyn.simulate(tiny)
    except ValueError as e:
        assert isinstance(e, geardyn.GeardynError)


def test_spectrum_of_a_sine_gives_its_amplitude():
    fs, n, f0 = 1000.0, 1000, 50.0
    t = np.arange(n) / fs
    for window in geardyn.WINDOWS:
        f, a = geardyn.amplitude_spectrum(0.3 * np.sin(2 * np.pi * f0 * t) + 2.0, fs, window, True)
        k = int(np.argmax(a))
        assert f[k] == f0
        assert abs(a[k] - 0.3) < 1e-9, window
    with pytest.raises(geardyn.ParameterError):
        geardyn.amplitude_spectrum(np.ones(8), fs, "triangle")
    with pytest.raises(ValueError):
        geardyn.amplitude_spectrum(np.ones(8), -1.0)


def test_threshold_is_the_closed_form():
    s = Scenario.paper()
    j_g, c_s = s.get("inertia.moment")[1], s.get("gear_load.shaft_damping")
    omega = s.get("drive.mean_speed_rpm") * math.pi / 30
    w = 2 * math.pi * s.get("drive.excitation_hz")
    expected = c_s * omega / math.sqrt(j_g**2 + (c_s / w) ** 2)
    assert s.rattle_threshold() == pytest.approx(expected, rel=1e-12)
    f = np.array([30.0, 60.0])
    vec = geardyn.rattle_threshold(
        gear_inertia=j_g, shaft_damping=c_s, base_radius_ratio=48 / 19, mean_speed=omega,
        excitation_frequency=f,
    )
    assert vec.shape == (2,) and vec[0] == pytest.approx(expected, rel=1e-12)
    with pytest.raises(geardyn.ParameterError) as e:
        geardyn.rattle_threshold(gear_inertia=-1.0, shaft_damping=c_s, base_radius_ratio=2.0,
                                 mean_speed=omega, excitation_frequency=30.0)
    assert e.value.name == "gear_inertia" and "-1" in str(e.value)


def test_rattle_metrics_of_a_response_equal_the_streamed_ones(short):
    r = geardyn.simulate(short)
    stored = geardyn.rattle_metrics(r, short, 0.02)
    streamed = geardyn.rattle_metrics(short, t_from=0.02)
    assert stored == streamed
    assert stored["impacts_drive"] + stored["impacts_coast"] > 0
    # Below the threshold nothing hits after the transient.
    quiet = short.replace({"drive.accel_amplitude": 0.5 * short.rattle_threshold(), "run.t_end": 0.3})
    assert geardyn.rattle_metrics(quiet, t_from=0.2)["impacts_coast"] == 0


def test_poincare_points_are_once_per_period():
    s = Scenario.paper().replace({"drive.accel_amplitude": 100.0})
    p = geardyn.poincare_points(s, transient_periods=30, periods=5)
    assert len(p["t"]) == 5 and np.allclose(np.diff(p["t"]), 1 / 30.0)
    # Below the threshold the response is period 1: one repeated point (up to what is
    # left of the transient), on the drive flank.
    assert np.ptp(p["dte"]) < 2e-2 * 20e-6 and (p["dte"] > 20e-6).all()
    # The paper's rattling case is in free flight inside the backlash at that phase.
    rattling = geardyn.poincare_points(Scenario.paper(), transient_periods=30, periods=5)
    assert (np.abs(rattling["dte"]) < 20e-6).all()


def run_timed(scenario, n_threads):
    results = [None] * n_threads

    def work(i):
        results[i] = geardyn.simulate(scenario)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n_threads)]
    started = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - started, results


def test_simulations_release_the_gil():
    """While a simulation runs in another thread, this one keeps running Python: the
    counter advances only if the simulation released the GIL."""
    scenario = Scenario.paper().replace({"run.t_end": 0.4})
    done = threading.Event()
    worker = threading.Thread(target=lambda: (geardyn.simulate(scenario), done.set()))
    count = 0
    worker.start()
    time.sleep(0.005)
    while not done.is_set():
        count += 1
    worker.join()
    assert count > 10_000


def test_four_threads_run_concurrently_with_identical_results():
    scenario = Scenario.paper().replace({"run.t_end": 0.2})
    reference = geardyn.simulate(scenario)
    one = min(run_timed(scenario, 1)[0] for _ in range(3))
    four, results = min((run_timed(scenario, 4) for _ in range(3)), key=lambda x: x[0])
    assert all(r == reference for r in results)
    # Loose, and only on a machine with a core to spare: four runs in sequence take 4x,
    # in threads well under that. (test_simulations_release_the_gil shows the overlap on
    # any machine; python/benches/sweep_overhead.py measures the speed-up.)
    idle = os.cpu_count() - os.getloadavg()[0]
    if os.cpu_count() >= 2 and idle >= 1.5:
        assert four < 3.5 * one, f"4 threads {four:.3f} s, 1 thread {one:.3f} s"


def test_data_frames_when_the_libraries_are_installed(short):
    r = geardyn.simulate(short)
    table = geardyn.sweep([short], metrics=["rattle_index"], threads=1, progress=False)
    pd = pytest.importorskip("pandas")
    frame = r.to_pandas()
    assert list(frame.columns) == geardyn.COLUMN_NAMES[1:] and frame.index.name == "t"
    assert np.array_equal(frame["dte"].to_numpy(), r.dte)
    assert list(r.impacts_to_pandas()["flank"].unique()) <= ["drive", "coast"]
    assert isinstance(table.to_pandas(), pd.DataFrame)
