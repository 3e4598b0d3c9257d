"""irk campaign tune: irk tune fitted on a campaign's episodes (the first ones for training, the next
ones held out), then the failure rates of irk on both, before and after, as the report counts them.
Every run is a task on a Dask cluster: the runs of the rates, and the fit's own (Ceres' evaluations:
each point and its finite-difference neighbours on every training episode, one task a run; Ceres
itself stays in this process). The fit is the one irk tune makes on its own threads. The fit keeps irk tune's safety constraint: no training step comes
closer than min(d_S, before) or further beyond a limit, and a held-out run that does makes the fit
keep the starting values."""

from __future__ import annotations

import os
import sys
import tempfile
import threading
from typing import Dict, List, Optional, TextIO

import yaml

from .. import InputError, _irk
from . import episode, runner, spec
from .reporting import FAILURES, Tally, failures
from .runner import _client


def _episode_files(campaign: spec.Campaign, numbers: range, folder: str) -> List[str]:
    """The episodes as scenario files of irk alone (the method the fit is for)."""
    paths = []
    for e in numbers:
        s = episode.scenario(campaign, e)
        s["methods"] = ["irk"]
        path = os.path.join(folder, f"episode{e}.yaml")
        with open(path, "w") as f:
            f.write(f"# Episode {e} of campaign {campaign.name}, irk alone (irk campaign tune)\n")
            yaml.safe_dump(s, f, sort_keys=False)
        paths.append(path)
    return paths


def run_task(text: str, params_text: Optional[str], tolerance: float) -> Dict[str, bool]:
    """What a worker runs: one episode's scenario text (irk alone), with a parameter file's text laid
    over it or not; which failures its run has. Texts, not paths: a cluster's workers need no shared folder."""
    with tempfile.TemporaryDirectory(prefix="irk-campaign-tune-run-") as folder:
        params = None
        if params_text is not None:
            params = os.path.join(folder, "params.yaml")
            with open(params, "w") as f:
                f.write(params_text)
        s = episode._load({}, "tune", text)
        if params:
            s.override(params=params)
        metrics = s.run().summary["methods"]["irk"]
        return failures(dict(metrics, safety_distance=s.simulation.safety_distance), tolerance)


_READ = threading.local()  # each worker thread's episodes read, by text (a fit runs each one many times)


def residual_task(text: str, run: Dict) -> Dict:
    """What a worker runs for the fit: the terms of one run of a Ceres evaluation (irk.tune's
    evaluate hook's dict) on one training episode's scenario text (irk alone)."""
    read = _READ.__dict__.setdefault("scenarios", {})
    if text not in read:
        if len(read) >= 64:
            read.clear()
        read[text] = episode._load({}, "tune", text)
    return _irk.tune_run_terms(read[text], run)


class _ClusterEvaluation:
    """irk.tune's evaluate hook: the runs of each Ceres evaluation as tasks on the cluster; counts them."""

    def __init__(self, client, texts: List[str]):
        self.client, self.texts, self.runs = client, texts, 0

    def __call__(self, runs: List[Dict]) -> List[Dict]:
        futures = [self.client.submit(residual_task, self.texts[r["scenario"]], r, pure=False) for r in runs]
        self.runs += len(futures)
        return [f.result() for f in futures]  # (gather, cut short by Ctrl-C, leaves asyncio's noise on stderr)


def _tallies(client, jobs: Dict[str, List[str]], params_text: Optional[str], tolerance: float) -> Dict[str, Tally]:
    """The failures of each role's episodes (paths), every run a task on the cluster."""
    futures = {role: [client.submit(run_task, open(p).read(), params_text, tolerance, pure=False) for p in paths]
               for role, paths in jobs.items()}
    out = {}
    for role, fs in futures.items():
        out[role] = Tally()
        for f in fs:
            out[role].add(f.result())
    return out


def tune(file: str, output: str, *, train: int = 8, held_out: int = 8, iterations: int = 3,
         params: str = "", force: bool = False, progress: bool = True, workers: Optional[int] = None,
         scheduler: Optional[str] = None, out: TextIO = sys.stdout) -> Dict:
    """Fits irk's parameters to the campaign's first `train` episodes, checks them on the next
    `held_out`; writes the parameter file output (irk tune's). The runs of the failure rates before
    and after are tasks on a Dask cluster (runner's: a LocalCluster of `workers`, or `scheduler`).
    The fit's own runs (each Ceres evaluation's) are tasks on the same cluster. Returns irk.tune's
    result with the failure rates ("rates": role -> "before"/"after" -> failure -> rate),
    "cluster_workers", the workers that ran them, and "cluster_runs", the fit's runs they ran."""
    campaign = spec.load(file)
    for name, value, lo in (("--train", train, 1), ("--held-out", held_out, 0)):
        if not lo <= value <= 10_000:
            raise InputError(f"{name}: expected a whole number in [{lo}, 10000], got {value}")
    if train + held_out > campaign.total:
        raise InputError(f"--train {train} --held-out {held_out}: campaign {campaign.name} has {campaign.total} episodes")
    runner.check_workers(workers)
    episode.check(campaign)
    tol = campaign.tracking_tolerance
    with tempfile.TemporaryDirectory(prefix="irk-campaign-tune-") as folder:
        training = _episode_files(campaign, range(train), folder)
        held = _episode_files(campaign, range(train, train + held_out), folder)
        jobs = {role: paths for role, paths in (("train", training), ("held out", held)) if paths}
        client, cluster = _client(workers, scheduler)
        try:
            result = {"cluster_workers": len(client.scheduler_info()["workers"])}
            before = _tallies(client, jobs, None, tol)
            evaluation = _ClusterEvaluation(client, [open(p).read() for p in training])
            result.update(_irk.tune(training, held_out=held or None, params=params, iterations=iterations,
                                    output=output, force=force, progress=progress, evaluate=evaluation))
            result["cluster_runs"] = evaluation.runs
            with open(output) as f:
                after = _tallies(client, jobs, f.read(), tol)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    rates = {role: {"before": before[role], "after": after[role]} for role in jobs}
    out.write(f"\nfailure rates of irk (clearance < d_S - 1 mm, a limit, tracking > {tol} m after settle, a reversal; "
              f"run on {result['cluster_workers']} Dask worker(s), as were the fit's {result['cluster_runs']} runs):\n")
    for role, both in rates.items():
        for when, t in both.items():
            cells = "  ".join(f"{f} {100 * t.rate(f)[0]:.1f} % [{100 * t.rate(f)[1]:.1f}, {100 * t.rate(f)[2]:.1f}]"
                              for f in FAILURES)
            out.write(f"  {role:9s} {when:6s} ({t.n} episodes): {cells}\n")
    out.write(f"safety: {result['unsafe_steps']} step(s) rejected for coming closer or beyond a limit"
              + (f"; held-out {result['unsafe_held_out']} did with the fitted set: the starting values are written"
                 if result["unsafe_held_out"] else "") + f"\nwrote {output}\n")
    result["rates"] = {role: {when: {f: t.rate(f) for f in FAILURES} for when, t in both.items()}
                       for role, both in rates.items()}
    return result
