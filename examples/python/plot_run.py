"""Runs a scenario from Python and plots its methods with matplotlib (where it is installed):
tracking error, clearance and the rung of every step.

    PYTHONPATH=build/python python3 examples/python/plot_run.py data/scenarios/irk7_moving_sphere.yaml -o run.png
"""
import argparse
import pathlib
import sys

import irk

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("scenario", help="a scenario file")
parser.add_argument("-o", "--output", required=True, help="the PNG to write (an existing file is kept)")
parser.add_argument("--duration", type=float, help="override the scenario's duration (s)")
args = parser.parse_args()
output = pathlib.Path(args.output)
if output.exists():
    sys.exit(f"plot_run: {output} exists: choose another name (nothing is replaced)")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot_run: needs matplotlib (Debian: python3-matplotlib)")

run = irk.run_scenario(args.scenario, duration=args.duration)
figure, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 8))
rungs = ["hard", "task_relaxed", "obstacles_softened", "brake"]
for method, log in run.logs.items():
    axes[0].plot(log["t"], log["position_error"] * 1000, label=method)
    axes[1].plot(log["t"], log["min_distance"], label=method)
    axes[2].step(log["t"], [rungs.index(r) for r in log["rung"]], where="post", label=method)
axes[0].set_ylabel("position error (mm)")
axes[1].set_ylabel("clearance (m)")
axes[2].set_yticks(range(4), rungs)
axes[2].set_xlabel("t (s)")
axes[0].set_title(run.summary["scenario"])
axes[0].legend()
figure.tight_layout()
figure.savefig(output, dpi=100)
for method, metrics in run.summary["methods"].items():
    print(f"{method}: position error rms {metrics['position_error_rms'] * 1000:.2f} mm, "
          f"min clearance {metrics['min_clearance']}")
print(f"wrote {output}")
