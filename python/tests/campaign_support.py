"""Campaign files and processes for the campaign tests (test_campaign*.py)."""

import os
import signal
import sqlite3
import subprocess
import sys
import time

import yaml

from conftest import PROJECT

METHODS = ["irk", "irk_plain", "dls"]


def campaign_file(folder, episodes=6, batch=2, cells=None, **top):
    """A small campaign of irk7: episodes of at most 1 s of simulated time, obstacles of every shape."""
    data = {
        "name": "small",
        "seed": 11,
        "episodes": episodes,
        "batch": batch,
        "robots": [{"name": "irk7", "urdf": str(PROJECT / "robots/irk7/irk7.urdf"), "tip": "irk7_tool0",
                    "joint_limits": str(PROJECT / "robots/irk7/joint_limits.yaml")}],
        "families": [{"name": "crossing", "trajectory": {"length": [0.1, 0.12], "speed": [0.15, 0.2], "hold": 0.1},
                      "obstacles": {"count": [1, 2], "shapes": ["sphere", "box", "cylinder", "capsule", "mesh"],
                                    "mesh": str(PROJECT / "data/campaigns/tetrahedron.obj"), "size": [0.02, 0.04],
                                    "speed": [0.25, 0.4], "offset": [0.0, 0.08]}}],
        "methods": METHODS,
        "controller": {"dt": 0.002, "safety_distance": 0.05, "sigma1": 0.1, "sigma2": 0.2,
                       "smoothing": "velocity_damper"},
    }
    if cells:
        data["parameters"] = cells
    data.update(top)
    path = os.path.join(str(folder), "small.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(data, f, sort_keys=False)
    return path


def campaign_env():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    return env


def start(cli, file, db, workers=2):
    """irk campaign run FILE -o DB in its own process group (its workers with it)."""
    return subprocess.Popen([cli, "campaign", "run", file, "-o", db, "--workers", str(workers), "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            env=campaign_env())


def kill_group(process):
    """Ends the client's process group (the workers a killed client leaves behind)."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    process.wait(timeout=60)


def rows(db):
    """(episode, method) of every row, read without the writer's lock."""
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=30) as c:
            return list(c.execute("SELECT episode, method FROM results"))
    except sqlite3.OperationalError:
        return []


def wait_rows(db, count, process, timeout=300):
    """Waits until the database holds at least count rows (or the process ends)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if len(rows(db)) >= count or process.poll() is not None:
            return len(rows(db))
        time.sleep(0.05)
    raise AssertionError(f"{db}: fewer than {count} rows after {timeout} s")
