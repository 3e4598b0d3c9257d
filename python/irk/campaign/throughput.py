"""irk campaign scaling (irk.campaign.scaling): a campaign run on a LocalCluster of each worker count in turn, each into a
new database of its own (in a temporary folder, removed after), and what the runs measured on their
tasks' own clocks: episodes per second against workers, Dask's overhead per episode against the
time an episode takes in its task, and what N machines give. Written as DIR/scaling.json and
DIR/scaling.png (irk's own charts)."""

from __future__ import annotations

import json
import os
import shutil
import sqlite3
import sys
import tempfile
from typing import Any, Dict, List, Sequence, TextIO, Union

from .. import ControllerOptions, InputError, _irk
from . import episode, runner, spec
from .reporting import prepare_folder

MARK = ".irk-campaign-scaling"  # the folder's mark: irk campaign scaling wrote it, --force may replace it
OVERHEAD_BOUND = 0.05  # the bound on Dask's share for episodes of 1 s of simulated time


def worker_counts(workers: Union[str, Sequence[int]]) -> List[int]:
    """The worker counts of --workers (a text "1,2"; in Python a list or one number, read as that
    text): each a whole number in [1, runner.max_local_workers()], none twice."""
    given = ",".join(str(w) for w in workers) if isinstance(workers, (list, tuple)) else str(workers)
    counts: List[int] = []
    for item in given.split(","):
        text = item.strip()
        if not (text.isascii() and text.isdigit() and 1 <= int(text) <= runner.max_local_workers()):
            raise InputError(f"--workers: expected whole numbers in {runner.worker_range()} separated by commas, "
                             f"got {item!r} in {given!r}")
        if int(text) in counts:
            raise InputError(f"--workers: {int(text)} given twice in {given!r}")
        counts.append(int(text))
    return counts


def _simulated_seconds(campaign: spec.Campaign, database: str) -> float:
    """The simulated time of the run's episodes, per episode: their steps (the first method's) × their
    dt (the campaign's controller.dt, or their parameter cell's)."""
    dt = float(campaign.controller.get("dt", ControllerOptions().dt))
    with sqlite3.connect(f"file:{database}?mode=ro", uri=True) as c:
        seconds = [steps * float(json.loads(cell or "{}").get("controller.dt", dt)) for steps, cell in c.execute(
            "SELECT steps, parameters FROM results WHERE method = ? AND steps IS NOT NULL",  # a refused one has none
            (campaign.methods[0],))]
    return sum(seconds) / len(seconds) if seconds else 0.0


def _measured(result: Dict[str, float], simulated: float) -> Dict[str, Any]:
    """One run's figures: the rate after the cluster started, the tasks' time per episode, the rest of
    the workers' time per episode (overhead), of it the workers' wait for the last chunks (drain),
    and the difference, Dask's own cost (the scheduler's round trips, the rows' transfer, the commits)."""
    ran = result["ran"]
    running = result["seconds"] - result["cluster_seconds"]
    in_task = result["in_task_seconds"] / ran if ran else 0.0
    overhead, drain = result["overhead_per_episode"], result["drain_per_episode"]
    return {"workers": result["workers"], "episodes": ran, "seconds": result["seconds"],
            "cluster_seconds": result["cluster_seconds"], "running_seconds": running,
            "episodes_per_second": ran / running if running > 0 else 0.0,
            "in_task_seconds": result["in_task_seconds"], "in_task_cpu_seconds": result["in_task_cpu_seconds"],
            "in_task_seconds_per_episode": in_task, "overhead_seconds_per_episode": overhead,
            "overhead_fraction": overhead / in_task if in_task > 0 else 0.0,
            "drain_seconds_per_episode": drain, "dask_seconds_per_episode": overhead - drain,
            "dask_fraction": (overhead - drain) / in_task if in_task > 0 else 0.0,
            "simulated_seconds_per_episode": simulated, "load_average": list(os.getloadavg())}


def cluster_statement(runs: List[Dict[str, Any]]) -> Dict[str, Any]:
    """What N machines of c cores give: the episodes are independent and the client's share is one
    transaction per batch, so N × c workers run N × c × R episodes/s, R the rate per worker measured
    with the most workers here (on this machine's load)."""
    top = max(runs, key=lambda r: r["workers"])
    per_worker = top["episodes_per_second"] / top["workers"]
    return {"episodes_per_second_per_worker": per_worker, "measured_with_workers": top["workers"],
            "text": (f"N machines of c cores (a worker a core) run about N x c x {per_worker:.2f} episodes/s of this "
                     f"campaign ({top['workers']} workers here: {top['episodes_per_second']:.2f} episodes/s, the time outside "
                     f"the tasks, {100 * top['overhead_fraction']:.1f} % of an episode's, included); the client's share "
                     "is one transaction per batch")}


def _chart(path: str, name: str, runs: List[Dict[str, Any]]) -> None:
    runs = sorted(runs, key=lambda r: r["workers"])
    w = [float(r["workers"]) for r in runs]
    first = runs[0]["episodes_per_second"] / runs[0]["workers"]
    sim = runs[0]["simulated_seconds_per_episode"]
    panels = [
        {"ylabel": "episodes/s", "note": f"episodes of {sim:.2f} s simulated",
         "series": [{"label": "measured", "x": w, "y": [r["episodes_per_second"] for r in runs]},
                    {"label": f"linear from {min(w):g} worker(s)", "x": w, "y": [first * x for x in w]}]},
        {"ylabel": "% of the task time", "note": "a worker's time outside the tasks, per episode",
         "series": [{"label": "", "x": [], "y": []}] * 2 + [  # unlabelled, empty: the colours after panel 1's
                    {"label": "Dask's overhead", "x": w, "y": [100 * r["dask_fraction"] for r in runs]},
                    {"label": "with the wait for the last chunks", "x": w, "y": [100 * r["overhead_fraction"] for r in runs]},
                    {"label": f"{100 * OVERHEAD_BOUND:g} %", "x": w, "y": [100 * OVERHEAD_BOUND] * len(w)}]},
    ]
    _irk.write_chart(path, f"{name}: episodes per second against workers (LocalCluster)", "workers", panels)


def _runs(file: str, campaign: spec.Campaign, counts: List[int], out: TextIO) -> List[Dict[str, Any]]:
    """The campaign run once per worker count, each into a new database in a temporary folder (removed after)."""
    scratch = tempfile.mkdtemp(prefix="irk-campaign-scaling-")
    try:
        runs = []
        for w in counts:
            database = os.path.join(scratch, f"workers{w}.db")
            result = runner.run(file, database, workers=w, progress=False, out=out)
            runs.append(_measured(result, _simulated_seconds(campaign, database)))
        return runs
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def scaling(file: str, folder: str, *, workers: Union[str, Sequence[int]] = (1, 2), force: bool = False,
            out: TextIO = sys.stdout) -> Dict[str, Any]:
    """Runs the campaign once per worker count and writes folder/scaling.json and folder/scaling.png."""
    counts = worker_counts(workers)
    campaign = spec.load(file)
    episode.check(campaign)
    made = not os.path.exists(folder)
    prepare_folder(folder, force, MARK, "irk campaign scaling")
    written = [MARK, "scaling.json", "scaling.png"]
    with open(os.path.join(folder, MARK), "w") as f:  # first: a folder cut short is still irk's
        f.write("\n".join(written) + "\n")
    try:
        runs = _runs(file, campaign, counts, out)
    except BaseException:  # Ctrl-C, a lost scheduler: a folder made here goes again (it holds only the mark)
        if made:
            os.unlink(os.path.join(folder, MARK))
            os.rmdir(folder)
        raise
    data = {"campaign": campaign.name, "file": campaign.file, "episodes": campaign.total,
            "cpu_count": os.cpu_count(), "runs": runs, "cluster": cluster_statement(runs)}
    with open(os.path.join(folder, "scaling.json"), "w") as f:
        json.dump(data, f, indent=1)
    _chart(os.path.join(folder, "scaling.png"), campaign.name, runs)
    for r in runs:
        out.write(f"{r['workers']} workers: {r['episodes_per_second']:.2f} episodes/s, Dask's overhead "
                  f"{1000 * r['dask_seconds_per_episode']:.1f} ms per episode "
                  f"({100 * r['dask_fraction']:.1f} % of its {1000 * r['in_task_seconds_per_episode']:.0f} ms in the task; "
                  f"{100 * r['overhead_fraction']:.1f} % with the wait for the last chunks), "
                  f"load average {r['load_average'][0]:.1f}\n")
    out.write(f"{data['cluster']['text']} -> {folder}\n")
    return data
