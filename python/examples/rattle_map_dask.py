"""Rattle map on a Dask cluster: impacts per excitation cycle over (f_e, A).

The paper's pair (Chen, Shao & Lim 2012, Table 1) idling at 1000 rpm, swept over the
excitation frequency f_e (10 to 100 Hz) and amplitude A (0 to 1000 rad/s^2) of the pinion
speed fluctuation. Each point runs on a worker of a local Dask cluster (two worker
processes), which reduces its response to rattle metrics and sends back only those. The
map is drawn as an image with the closed-form threshold A_crit(f_e) over it: below the
line the drive flank stays loaded and nothing hits.

    pip install './python[dask,plot]'                    # dask[distributed], matplotlib
    python python/examples/rattle_map_dask.py            # needs dask[distributed]
    python python/examples/rattle_map_dask.py --scheduler tcp://host:8786   # a real cluster

Writes out/rattle_map_dask/rattle_map.csv, and rattle_map.png when
matplotlib is installed.
"""

import argparse
import csv
import pathlib
import time

import numpy as np

import geardyn

def main():
    from dask.distributed import Client, LocalCluster

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    parser.add_argument("--frequencies", type=int, default=10, help="points along f_e")
    parser.add_argument("--amplitudes", type=int, default=11, help="points along A")
    args = parser.parse_args()


    frequencies = np.linspace(10.0, 100.0, args.frequencies)
    amplitudes = np.linspace(0.0, 1000.0, args.amplitudes)
    # A short transient and a window of at least four excitation periods, as the Rust example.
    base = geardyn.Scenario.paper().replace({"run.t_end": 0.25})
    grid = {"drive.excitation_hz": list(frequencies), "drive.accel_amplitude": list(amplitudes)}

    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    started = time.perf_counter()
    table = geardyn.sweep(grid, client=client, base=base, t_from=0.1)
    elapsed = time.perf_counter() - started
    client.close()
    if cluster is not None:
        cluster.close()
    print(f"{len(table)} points in {elapsed:.1f} s")

    out = pathlib.Path("out/rattle_map_dask")
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "rattle_map.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(table.columns)
        writer.writerows(zip(*(table[c] for c in table.columns)))
    print(f"wrote {out / 'rattle_map.csv'}")

    impacts = (table["impacts_per_cycle_drive"] + table["impacts_per_cycle_coast"]).reshape(
        len(frequencies), len(amplitudes)
    )
    fine = np.linspace(10.0, 100.0, 181)
    threshold = [base.replace({"drive.excitation_hz": f}).rattle_threshold() for f in fine]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no image (pip install matplotlib)")
    else:
        fig, ax = plt.subplots(figsize=(8, 5.5))
        df, da = np.diff(frequencies[:2])[0], np.diff(amplitudes[:2])[0]
        image = ax.imshow(
            impacts.T, origin="lower", aspect="auto", cmap="viridis",
            extent=(frequencies[0] - df / 2, frequencies[-1] + df / 2,
                    amplitudes[0] - da / 2, amplitudes[-1] + da / 2),
        )
        fig.colorbar(image, label="impacts per excitation cycle (both flanks)")
        ax.plot(fine, threshold, "w--", lw=2, label="$A_{crit}(f_e)$, closed form")
        ax.set_ylim(amplitudes[0] - da / 2, amplitudes[-1] + da / 2)
        ax.set_xlabel("excitation frequency $f_e$ [Hz]")
        ax.set_ylabel("amplitude A [rad/s²]")
        ax.set_title("Rattle of the Table 1 pair at 1000 rpm, on a Dask cluster")
        ax.legend(loc="upper right")
        fig.tight_layout()
        fig.savefig(out / "rattle_map.png", dpi=120)
        print(f"wrote {out / 'rattle_map.png'}")


# Worker processes import this file as a module: run only as a script.
if __name__ == "__main__":
    main()
