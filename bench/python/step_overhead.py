#!/usr/bin/env python3
"""The Python step beside the C++ step, on the scene of `irk bench` (irk7, 8 primitive obstacles,
the sample configuration), in one run: runs `irk bench --json` for its C++ figures, then times on
the same scene, in this process and in alternating batches, Controller.step called from Python and
the same steps in a C++ loop; the overhead per call is the median of the batches' differences (the
two share the process, its memory and the machine's moment, which two processes do not).

    PYTHONPATH=build/python python3 bench/python/step_overhead.py --irk build/apps/irk
"""

import argparse
import json
import pathlib
import subprocess
import sys
import time

import numpy as np

import irk

ROOT = pathlib.Path(__file__).resolve().parents[2]


def at(x, y, z):
    X = np.eye(4)
    X[:3, 3] = [x, y, z]
    return X


def bench_primitives():
    """The eight obstacles of irk bench (bench/support/scenes.cpp)."""
    fixed = irk.Motion.fixed
    return [
        irk.Obstacle.sphere("s1", 0.08, fixed(at(-0.3, 0.0, 0.6))),
        irk.Obstacle.sphere("s2", 0.05, irk.Motion.constant_velocity(at(-0.6, -0.4, 0.4), [0.1, 0, 0])),
        irk.Obstacle.sphere("s3", 0.1, fixed(at(0.2, 0.4, 0.9))),
        irk.Obstacle.capsule("c1", 0.04, 0.3, fixed(at(-0.5, 0.2, 0.5))),
        irk.Obstacle.capsule("c2", 0.03, 0.5, fixed(at(0.3, -0.3, 0.3))),
        irk.Obstacle.capsule("c3", 0.05, 0.2, fixed(at(-0.2, -0.5, 0.8))),
        irk.Obstacle.box("b1", [0.6, 0.6, 0.02], fixed(at(-0.3, 0.0, 0.05))),
        irk.Obstacle.box("b2", [0.1, 0.4, 0.3], fixed(at(-0.8, 0.0, 0.5))),
    ]


def median_ns(call, seconds):
    """Median over 7 batches of the time per call, each batch about `seconds` long (as irk bench)."""
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            call()
        dt = time.perf_counter() - t0
        if dt > seconds / 10:
            n = max(1, int(n * seconds / dt))
            break
        n *= 4
    batches = []
    for _ in range(7):
        t0 = time.perf_counter()
        for _ in range(n):
            call()
        batches.append((time.perf_counter() - t0) / n * 1e9)
    return sorted(batches)[3]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--irk", default=str(ROOT / "build/apps/irk"), help="the irk binary (for irk bench)")
    parser.add_argument("--seconds", type=float, default=0.2, help="time per batch (7 batches a figure)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args()

    cpp = json.loads(subprocess.run([args.irk, "bench", "--json", "--seconds", str(args.seconds)],
                                    capture_output=True, text=True, check=True).stdout)

    robots = ROOT / "robots/irk7"
    model = irk.RobotModel.from_urdf(robots / "irk7.urdf", tip="irk7_tool0", joint_limits=robots / "joint_limits.yaml")
    q = np.array([0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1])
    options = irk.ControllerOptions()
    options.vpcm.safety_distance = 0.0
    options.vpcm.sigma1 = 0.1
    options.vpcm.sigma2 = 0.25
    options.vpcm.law = irk.SmoothingLaw.VELOCITY_DAMPER
    prox_options = irk.ProximityOptions()
    prox_options.query_distance = options.vpcm.reach()
    prox_options.self_collision = False
    proximity = irk.Proximity(model, bench_primitives(), prox_options)
    reference = irk.TaskReference(model.link_pose(q, model.tip_link), twist=[0.05, -0.02, 0.03, 0.1, 0.0, -0.05])
    witnesses = irk.WitnessList()
    proximity.compute(q, 0.0, out=witnesses)
    controller = irk.Controller(model, options)
    state = {"qdot": np.zeros(7)}
    for _ in range(50):
        state["qdot"] = controller.step(q, state["qdot"], reference, witnesses).qdot
    last = controller.step(q, state["qdot"], reference, witnesses)

    def step():
        state["qdot"] = controller.step(q, state["qdot"], reference, witnesses).qdot

    def cycle():
        proximity.compute(q, 0.0, out=witnesses)
        state["qdot"] = controller.step(q, state["qdot"], reference, witnesses).qdot

    # Alternating batches: Python calls, then the same number of steps in a C++ loop.
    n = max(1, int(args.seconds / (median_ns(step, args.seconds / 4) * 1e-9)))
    py_batches, cpp_batches = [], []
    for _ in range(7):
        t0 = time.perf_counter()
        for _ in range(n):
            step()
        py_batches.append((time.perf_counter() - t0) / n * 1e9)
        cpp_batches.append(irk._irk._time_cpp_steps(controller, q, state["qdot"], reference, witnesses, n) / n * 1e9)
    py_step = float(np.median(py_batches))
    cpp_here = float(np.median(cpp_batches))
    overhead = float(np.median(np.array(py_batches) - np.array(cpp_batches)))
    py_cycle = median_ns(cycle, args.seconds)
    cpp_step = cpp["median_ns"]["controller step, 8 primitives"]
    cpp_cycle = cpp["median_ns"]["full cycle (proximity + step), 8 primitives"]
    same_scene = last.obstacle_rows == cpp["obstacle_rows"]["8 primitives"]
    result = {
        "scene": "irk7, 8 primitives (irk bench)",
        "obstacle_rows": {"python": last.obstacle_rows, "irk bench": cpp["obstacle_rows"]["8 primitives"]},
        "rung": {"python": str(last.rung).split(".")[-1].lower(), "irk bench": cpp["rung"]["8 primitives"]},
        "step_us": {"irk bench": cpp_step / 1e3, "c++ loop": cpp_here / 1e3, "python": py_step / 1e3,
                    "overhead": overhead / 1e3},
        "cycle_us": {"irk bench": cpp_cycle / 1e3, "python": py_cycle / 1e3},
        "python": sys.version.split()[0],
        "numpy": np.__version__,
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"irk from Python on {result['scene']}: medians of 7 batches\n")
        r = result["step_us"]
        print(f"  controller step     irk bench {r['irk bench']:7.2f} us   C++ loop here {r['c++ loop']:7.2f} us"
              f"   from Python {r['python']:7.2f} us")
        print(f"  overhead of a call from Python: {r['overhead']:.2f} us (median of 7 paired batches)")
        r = result["cycle_us"]
        print(f"  full cycle (proximity + step)   irk bench {r['irk bench']:7.2f} us   from Python {r['python']:7.2f} us")
        print(f"\n  obstacle rows {last.obstacle_rows} (irk bench: {cpp['obstacle_rows']['8 primitives']}),"
              f" rung {result['rung']['python']} (irk bench: {result['rung']['irk bench']})")
    if not same_scene:
        print("step_overhead: the Python scene differs from irk bench's (obstacle rows)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
