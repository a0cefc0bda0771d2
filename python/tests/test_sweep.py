"""Sweeps: one row per point in grid order, the same table serially, on threads and on a
Dask LocalCluster with worker processes."""

import numpy as np
import pytest

import geardyn
from geardyn import Scenario

GRID = {"drive.excitation_hz": [30.0, 60.0], "drive.accel_amplitude": [0.0, 400.0, 1000.0]}


@pytest.fixture(scope="module")
def base():
    return Scenario.paper().replace({"run.t_end": 0.04})


@pytest.fixture(scope="module")
def serial(base):
    return geardyn.sweep(GRID, base=base, threads=1, progress=False)


def test_table_is_in_grid_order(serial, base):
    assert len(serial) == 6
    assert list(serial["point"]) == list(range(6))
    assert list(serial["drive.excitation_hz"]) == [30.0] * 3 + [60.0] * 3
    assert list(serial["drive.accel_amplitude"]) == [0.0, 400.0, 1000.0] * 2
    # Row 4 is the point (60 Hz, 400 rad/s^2), computed on its own.
    alone = geardyn.rattle_metrics(
        base.replace({"drive.excitation_hz": 60.0, "drive.accel_amplitude": 400.0}), t_from=0.02
    )
    assert all(serial[k][4] == v for k, v in alone.items())
    # The metrics vary over the grid (else equality below would prove little).
    assert len(set(serial["rattle_index"])) == 5  # A = 0 gives the same at both f_e


def test_threads_give_the_serial_table(serial, base):
    assert geardyn.sweep(GRID, base=base, threads=4, progress=False).equals(serial)


def test_a_list_of_scenarios_and_named_metrics(base, serial):
    points = [base.replace(drive__accel_amplitude=a) for a in (0.0, 400.0, 1000.0)]
    table = geardyn.sweep(points, metrics=["rattle_index", "a_crit"], threads=2, progress=False)
    assert table.columns == ["point", "rattle_index", "a_crit"]
    assert np.array_equal(table["rattle_index"], serial["rattle_index"][:3])


def test_a_bad_point_raises_before_anything_runs(base):
    with pytest.raises(geardyn.ScenarioError) as e:
        geardyn.sweep({"mesh.backlash": [40e-6, -1.0]}, base=base, progress=False)
    assert e.value.key == "mesh.backlash"


def test_local_cluster_gives_the_serial_table(serial, base):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        on_dask = geardyn.sweep(GRID, base=base, client=client, progress=False)
        batched = geardyn.sweep(GRID, base=base, client=client, batch_size=4, progress=False)

        def dte_peak(response, scenario):
            return {"dte_max": float(response["dte"].max()), "n": len(response)}

        custom = geardyn.sweep(GRID, dte_peak, client=client, base=base, progress=False)
    assert on_dask.equals(serial)
    assert batched.equals(serial)
    local = geardyn.sweep(GRID, dte_peak, base=base, threads=2, progress=False)
    assert custom.equals(local) and custom.columns[-2:] == ["dte_max", "n"]


def test_grid_helper_and_mapping_agree(base, serial):
    points = geardyn.grid(drive__excitation_hz=GRID["drive.excitation_hz"],
                          drive__accel_amplitude=GRID["drive.accel_amplitude"])
    assert len(points) == 6 and points[1] == {"drive.excitation_hz": 30.0, "drive.accel_amplitude": 400.0}
    assert geardyn.sweep(points, base=base, threads=2, progress=False).equals(serial)
