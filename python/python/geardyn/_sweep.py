"""Parameter sweeps: on a local thread pool, or on a Dask cluster."""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _geardyn
from ._response import Response, simulate
from ._scenario import Scenario

__all__ = ["sweep", "grid", "Table", "RATTLE_METRICS"]

#: The names of the built-in rattle metrics (``metrics="rattle"``), in column order.
RATTLE_METRICS = (
    "impacts_drive",
    "impacts_coast",
    "impacts_per_cycle_drive",
    "impacts_per_cycle_coast",
    "mean_impact_velocity_drive",
    "mean_impact_velocity_coast",
    "max_impact_velocity_drive",
    "max_impact_velocity_coast",
    "impact_energy_drive",
    "impact_energy_coast",
    "side_changes",
    "contact_fraction_drive",
    "contact_fraction_coast",
    "rattle_index",
    "mesh_force_rms_drive",
    "mesh_force_rms_coast",
    "bearing_force_rms_pinion",
    "bearing_force_rms_gear",
    "duration",
    "samples",
    "a_crit",
)

Metrics = Union[str, Sequence[str], Callable[[Response, Scenario], Mapping[str, float]]]


class Table(dict):
    """A sweep's result: one NumPy column per axis and metric, one row per point, in
    point order (a ``dict`` of equal-length arrays, so ``table["rattle_index"]``)."""

    def __len__(self) -> int:  # the number of rows
        return len(next(iter(self.values()))) if dict.__len__(self) else 0

    @property
    def columns(self) -> List[str]:
        """The column names."""
        return list(self.keys())

    def to_pandas(self):
        """The table as a ``pandas.DataFrame`` (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(dict(self))

    def to_polars(self):
        """The table as a ``polars.DataFrame`` (polars must be installed)."""
        import polars as pl

        return pl.DataFrame(dict(self))

    def equals(self, other: "Table") -> bool:
        """Same columns in the same order with bit-identical values (NaN equal to NaN)."""
        return list(self.keys()) == list(other.keys()) and all(
            np.array_equal(self[k], other[k], equal_nan=True) for k in self
        )


def grid(**axes: Sequence[Any]) -> List[Dict[str, Any]]:
    """The points of a cartesian grid as change sets for :meth:`Scenario.replace`, in
    row-major order (the last axis fastest, as the library's ``Grid``). Axis names are
    dotted keys with ``__`` for the dot: ``grid(drive__excitation_hz=[30, 60],
    drive__accel_amplitude=[0, 500, 1000])`` gives six dicts; :func:`sweep` takes the
    list (and adds the axes as columns)."""
    names = [k.replace("__", ".") for k in axes]
    return [dict(zip(names, values)) for values in itertools.product(*axes.values())]


def _points(
    scenarios_or_grid: Union[Mapping[str, Sequence[Any]], Iterable[Any]], base: Scenario
) -> "tuple[List[Scenario], Dict[str, List[Any]]]":
    """The scenarios of the points, and the axis columns of the table."""
    if isinstance(scenarios_or_grid, Mapping):
        axes = {k.replace("__", "."): list(v) for k, v in scenarios_or_grid.items()}
        changes = [dict(zip(axes, values)) for values in itertools.product(*axes.values())]
    else:
        changes = list(scenarios_or_grid)
    scenarios: List[Scenario] = []
    columns: Dict[str, List[Any]] = {}
    for i, item in enumerate(changes):
        if isinstance(item, Scenario):
            scenarios.append(item)
            continue
        scenarios.append(base.replace(item))
        for key, value in item.items():
            columns.setdefault(key, [np.nan] * i).append(value)
        for key in columns:
            if len(columns[key]) < i + 1:
                columns[key].append(np.nan)
    return scenarios, columns


def _run_point(scenario_dict: Dict[str, Any], metrics: Metrics, t_from: float) -> Dict[str, float]:
    """One point, reduced to its metrics where it runs (a thread or a Dask worker)."""
    if callable(metrics):
        scenario = Scenario._trusted(scenario_dict)
        return dict(metrics(simulate(scenario), scenario))
    values = _geardyn.rattle_point(scenario_dict, t_from)
    names = RATTLE_METRICS if isinstance(metrics, str) else metrics
    return {k: values[k] for k in names}


def _run_batch(batch: List[Dict[str, Any]], metrics: Metrics, t_from: float) -> List[Dict[str, float]]:
    return [_run_point(s, metrics, t_from) for s in batch]


def _progress(total: int, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="point")


def sweep(
    scenarios_or_grid: Union[Mapping[str, Sequence[Any]], Iterable[Any]],
    metrics: Metrics = "rattle",
    client: Any = None,
    *,
    base: Optional[Scenario] = None,
    t_from: Optional[float] = None,
    threads: Optional[int] = None,
    batch_size: int = 1,
    progress: bool = True,
) -> Table:
    """Runs one simulation per point and reduces each to metrics, returning a :class:`Table`.

    ``scenarios_or_grid`` is a grid ``{"drive.excitation_hz": [...], "drive.accel_amplitude":
    [...]}`` (cartesian, the last axis fastest), or a list of :class:`Scenario` objects or
    change sets for ``base.replace`` (``base`` defaults to the paper's case). ``metrics``
    is ``"rattle"`` (all of :data:`RATTLE_METRICS`, computed while the run streams, no
    samples kept), a list of those names, or a function ``f(response, scenario) ->
    dict`` run where the point runs. ``t_from`` [s] leaves a transient out of the rattle
    metrics (default: half of each point's ``run.t_end``).

    With ``client`` (a ``dask.distributed.Client``: a ``LocalCluster``, a scheduler, a
    ``dask-jobqueue`` cluster) the points run as Dask tasks of ``batch_size`` points
    each; otherwise on a local pool of ``threads`` threads (default: the CPU count). The
    results stream back as they finish (a ``tqdm`` bar when it is installed and
    ``progress`` is true) and land in point order, so the table depends only on the
    points: the same on 1 thread, 8 threads or a cluster.
    """
    base = Scenario.paper() if base is None else base
    scenarios, axis_columns = _points(scenarios_or_grid, base)
    payloads = [s._dict for s in scenarios]
    t_froms = [
        0.5 * p["run"]["t_end"] if t_from is None else float(t_from) for p in payloads
    ]
    if batch_size < 1:
        raise _geardyn.ParameterError(f"invalid batch_size = {batch_size}: expected >= 1")
    results: List[Optional[Dict[str, float]]] = [None] * len(payloads)
    bar = _progress(len(payloads), progress)
    try:
        if client is not None:
            _on_dask(client, payloads, metrics, t_froms, batch_size, results, bar)
        else:
            _on_threads(threads, payloads, metrics, t_froms, results, bar)
    finally:
        if bar is not None:
            bar.close()
    table = Table()
    table["point"] = np.arange(len(payloads))
    for key, values in axis_columns.items():
        table[key] = np.asarray(values)
    names = list(results[0].keys()) if results else []
    for name in names:
        table[name] = np.array([r[name] for r in results])  # type: ignore[index]
    return table


def _on_threads(threads, payloads, metrics, t_froms, results, bar) -> None:
    workers = threads or os.cpu_count() or 1
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {
            pool.submit(_run_point, p, metrics, t): i
            for i, (p, t) in enumerate(zip(payloads, t_froms))
        }
        from concurrent.futures import as_completed

        for future in as_completed(futures):
            results[futures[future]] = future.result()
            if bar is not None:
                bar.update(1)


def _on_dask(client, payloads, metrics, t_froms, batch_size, results, bar) -> None:
    from dask.distributed import as_completed

    # Points that share a `t_from` go in one batch (it is the same for a plain grid).
    starts = list(range(0, len(payloads), batch_size))
    futures = []
    for s in starts:
        chunk = list(range(s, min(s + batch_size, len(payloads))))
        groups: Dict[float, List[int]] = {}
        for i in chunk:
            groups.setdefault(t_froms[i], []).append(i)
        for t, idx in groups.items():
            future = client.submit(
                _run_batch, [payloads[i] for i in idx], metrics, t, pure=False
            )
            future.indices = idx  # type: ignore[attr-defined]
            futures.append(future)
    index_of = {f.key: f.indices for f in futures}  # type: ignore[attr-defined]
    for future, batch in as_completed(futures, with_results=True):
        for i, r in zip(index_of[future.key], batch):
            results[i] = r
        if bar is not None:
            bar.update(len(batch))
        future.release()
