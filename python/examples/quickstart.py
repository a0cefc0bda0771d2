"""Quick start: the paper's idling gear pair, simulated from Python.

The spur pair of Chen, Shao & Lim (2012), Table 1 (19/48 teeth, module 2 mm, 40 um
backlash, time-varying mesh stiffness, no friction) at 1000 rpm with a 30 Hz, 1000 rad/s^2
pinion speed fluctuation: above the rattle threshold, so the teeth hit on both flanks.
Prints a summary and, when matplotlib is installed, plots the dynamic transmission error
with the backlash band.

    python python/examples/quickstart.py

Writes out/quickstart-py/dte.png (with matplotlib).
"""

import pathlib

import geardyn

scenario = geardyn.Scenario.paper()
response = geardyn.simulate(scenario)
eta = 0.5 * scenario.get("mesh.backlash")  # half backlash [m]
print(f"{len(response)} samples, {response.stats['accepted']} steps")
print(
    f"{len(response.impacts_on('drive'))} drive and {len(response.impacts_on('coast'))} coast "
    f"impacts; rattle threshold {scenario.rattle_threshold():.0f} rad/s^2 "
    f"< A = {scenario.get('drive.accel_amplitude'):.0f} rad/s^2"
)
metrics = geardyn.rattle_metrics(response, scenario, t_from=0.1)
print(f"rattle index {metrics['rattle_index']:.0f} rad/s^2 after the transient")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot (pip install matplotlib)")
else:
    out = pathlib.Path("out/quickstart-py")
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(response.t, response.dte * 1e6, lw=0.8, label="DTE $\\delta_d$")
    for y in (eta, -eta):
        ax.axhline(y * 1e6, color="k", ls="--", lw=0.8)
    impacts = response.impacts
    ax.plot(impacts["t"], [eta * 1e6 if f > 0 else -eta * 1e6 for f in impacts["flank"]],
            "rv", ms=4, label="impacts")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("DTE [µm]")
    ax.set_title("Table 1 pair, 1000 rpm, A = 1000 rad/s², f_e = 30 Hz")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out / "dte.png", dpi=120)
    print(f"wrote {out / 'dte.png'}")
