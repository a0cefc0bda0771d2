"""Per-point overhead of the Dask sweep against the library's in-process rayon sweep.

The same grid of short simulations (the paper's pair over the excitation amplitude A) is
run three ways, and the wall time per point reported for each:

- ``rayon``: ``geardyn._geardyn.sweep_rattle``, the Rust sweep on its own thread pool,
  with no Python between the points (the floor);
- ``threads``: ``geardyn.sweep`` on a local thread pool (a Python call per point);
- ``dask``: ``geardyn.sweep`` on a ``LocalCluster`` of worker processes, one task per
  point, and with ``--batch`` points per task.

It also times four simulations of the paper case in four Python threads against one
(the GIL is released while the library integrates).

The overhead per point is (wall time - the rayon sweep's wall time) / points, all on the
same number of workers. Short runs (``--t-end``) make the overhead visible; figures from a
shared machine vary with its load.

    python python/benches/sweep_overhead.py --points 64 --t-end 0.02 --workers 2
"""

import argparse
import time

import numpy as np

import geardyn
from geardyn import _geardyn


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=64)
    parser.add_argument("--t-end", type=float, default=0.02, help="simulated time per point [s]")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--batch", type=int, default=8, help="points per Dask task, second run")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    args = parser.parse_args()

    base = geardyn.Scenario.paper().replace({"run.t_end": args.t_end})
    amplitudes = list(np.linspace(0.0, 1000.0, args.points))
    grid = {"drive.accel_amplitude": amplitudes}
    t_from = 0.5 * args.t_end
    payloads = [base.replace({"drive.accel_amplitude": a}).to_dict() for a in amplitudes]

    def best(run):
        times = []
        for _ in range(args.repeat):
            started = time.perf_counter()
            result = run()
            times.append(time.perf_counter() - started)
        return min(times), result

    rayon, rows = best(lambda: _geardyn.sweep_rattle(payloads, t_from, args.workers))
    threads, table = best(
        lambda: geardyn.sweep(grid, base=base, t_from=t_from, threads=args.workers, progress=False)
    )
    assert np.array_equal(table["rattle_index"], [r["rattle_index"] for r in rows])

    from dask.distributed import Client, LocalCluster

    with LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as client:
        # Warm the workers up (imports, first task) before timing.
        geardyn.sweep(grid, base=base, t_from=t_from, client=client, progress=False)
        dask_one, on_dask = best(
            lambda: geardyn.sweep(grid, base=base, t_from=t_from, client=client, progress=False)
        )
        dask_batch, batched = best(
            lambda: geardyn.sweep(
                grid, base=base, t_from=t_from, client=client, batch_size=args.batch,
                progress=False,
            )
        )
    assert on_dask.equals(table) and batched.equals(table)

    # Four simulations in four Python threads against one: the GIL is released.
    import threading

    paper = geardyn.Scenario.paper()

    def in_threads(count):
        threads = [threading.Thread(target=geardyn.simulate, args=(paper,)) for _ in range(count)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    one, _ = best(lambda: in_threads(1))
    four, _ = best(lambda: in_threads(4))

    n = args.points
    print(f"paper case (0.2 s): 1 thread {one:.3f} s, 4 threads {four:.3f} s = {four / one:.2f}x one run")
    print(f"{n} points of {args.t_end} s simulated time, {args.workers} workers, best of {args.repeat}")
    print(f"{'sweep':<28}{'wall [s]':>10}{'per point [ms]':>16}{'overhead/point [ms]':>22}")
    for name, wall in [
        ("rayon (in process)", rayon),
        ("threads (geardyn.sweep)", threads),
        ("dask, 1 point per task", dask_one),
        (f"dask, {args.batch} points per task", dask_batch),
    ]:
        print(f"{name:<28}{wall:>10.3f}{1e3 * wall / n:>16.2f}{1e3 * (wall - rayon) / n:>22.2f}")


if __name__ == "__main__":
    main()
