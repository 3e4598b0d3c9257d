"""Campaigns on a real LocalCluster of 2 workers (irk campaign run): an episode's row replays bit for
bit from the file irk campaign show writes, and the faults: a worker killed, the client killed and
restarted, Ctrl-C and the same command again, a second client on the same database."""

import json
import os
import signal
import sqlite3
from collections import Counter

import psutil

from campaign_support import METHODS, campaign_file, kill_group, rows, start, wait_rows
from conftest import run_cli

TIMED = ("solve_time_us",)  # wall-clock times: the only metrics that differ between two runs


def each_once(db, episodes):
    got = Counter(rows(db))
    assert set(got.values()) == {1}
    assert sorted(got) == sorted((e, m) for e in range(episodes) for m in METHODS)


def test_a_shown_episode_replays_the_databases_metrics_exactly(tmp_path, cli):
    file, db = campaign_file(tmp_path, episodes=4), str(tmp_path / "c.db")
    p = start(cli, file, db)
    out, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    each_once(db, 4)
    with sqlite3.connect(db) as c:
        stored = {(m): json.loads(t) for m, t in c.execute("SELECT method, metrics FROM results WHERE episode = 3")}
    code, out, err = run_cli(cli, "campaign", "show", db, 3, "-o", tmp_path / "e3.yaml")
    assert code == 0, err
    code, out, err = run_cli(cli, "run", tmp_path / "e3.yaml", "-o", tmp_path / "e3")
    assert code == 0, err
    summary = json.load(open(tmp_path / "e3" / "summary.json"))["methods"]
    assert set(summary) == set(METHODS)
    for m in METHODS:
        for key in set(summary[m]) | set(stored[m]):
            if key not in TIMED:
                assert summary[m][key] == stored[m][key], (m, key)
    code, out, err = run_cli(cli, "campaign", "report", db, "-o", tmp_path / "rep")
    assert code == 0, err
    rates = json.load(open(tmp_path / "rep" / "report.json"))["a"]["rates"]
    assert sorted(r["method"] for r in rates) == sorted(METHODS) and all(r["episodes"] == 4 for r in rates)


def workers_of(client):
    """The worker processes of a client's LocalCluster (its children that run Python)."""
    return [c for c in psutil.Process(client.pid).children(recursive=True) if "python" in c.name()]


def midway(tmp_path, cli, episodes, committed):
    """A campaign run started and seen with `committed` rows in its database, still running."""
    file, db = campaign_file(tmp_path, episodes=episodes), str(tmp_path / "c.db")
    p = start(cli, file, db)
    try:
        wait_rows(db, committed, p)
        assert p.poll() is None, "finished before the fault"
    except BaseException:
        kill_group(p)
        raise
    return file, db, p


def test_a_worker_killed_mid_campaign_loses_no_episode_and_repeats_none(tmp_path, cli):
    episodes = 16
    file, db, p = midway(tmp_path, cli, episodes, len(METHODS))
    try:
        workers = []
        while len(workers) < 2 and p.poll() is None:
            workers = workers_of(p)
        assert p.poll() is None and len(rows(db)) < episodes * len(METHODS), "finished before the kill"
        os.kill(workers[0].pid, signal.SIGKILL)
        out, err = p.communicate(timeout=600)
        assert p.returncode == 0, err
    finally:
        kill_group(p)
    each_once(db, episodes)


def test_a_client_killed_and_started_again_resumes(tmp_path, cli):
    episodes = 12
    file, db, p = midway(tmp_path, cli, episodes, 2 * len(METHODS))
    try:
        os.kill(p.pid, signal.SIGKILL)
    finally:
        kill_group(p)
    kept = rows(db)
    assert 0 < len(kept) < episodes * len(METHODS) and len(kept) % len(METHODS) == 0  # whole episodes only
    with sqlite3.connect(db) as c:
        before = list(c.execute("SELECT episode, method, metrics FROM results"))
    p = start(cli, file, db)
    out, err = p.communicate(timeout=600)
    kill_group(p)
    assert p.returncode == 0, err
    assert f"({len(kept) // len(METHODS)} were in the database)" in out, out
    each_once(db, episodes)
    with sqlite3.connect(db) as c:
        after = set(c.execute("SELECT episode, method, metrics FROM results"))
    assert set(before) <= after


def test_a_second_client_on_the_same_database_is_refused(tmp_path, cli):
    episodes = 8
    file, db, first = midway(tmp_path, cli, episodes, len(METHODS))
    try:
        second = start(cli, file, db)
        out, err = second.communicate(timeout=120)
        kill_group(second)
        assert second.returncode == 2 and err.count("\n") == 1, err
        assert err.startswith(f"irk: error: {db}: another irk campaign client is writing this database"), err
        out, err = first.communicate(timeout=600)
        assert first.returncode == 0, err
    finally:
        kill_group(first)
    each_once(db, episodes)


def test_ctrl_c_stops_cleanly_and_the_same_command_resumes(tmp_path, cli):
    """Ctrl-C (SIGINT to the client's process group, as a terminal sends it) mid-campaign: one line,
    exit 130 (no worker traceback), the database whole (integrity_check) with whole episodes only; the same
    command then runs the rest, none twice."""
    episodes = 12
    file, db, p = midway(tmp_path, cli, episodes, len(METHODS))
    try:
        os.killpg(p.pid, signal.SIGINT)
        out, err = p.communicate(timeout=120)
        assert p.returncode == 130, (p.returncode, err)
        assert err.endswith("irk: interrupted: the batches committed are kept; the same command resumes\n"), err
        assert err.count("\n") == 1, err
    finally:
        kill_group(p)
    with sqlite3.connect(db) as c:
        assert c.execute("PRAGMA integrity_check").fetchone() == ("ok",)
    kept = rows(db)
    assert len(kept) % len(METHODS) == 0 and len(kept) < episodes * len(METHODS)
    p = start(cli, file, db)
    out, err = p.communicate(timeout=600)
    kill_group(p)
    assert p.returncode == 0, err
    each_once(db, episodes)


def test_the_local_clusters_workers_start_without_the_nannys_malloc_trim_threshold():
    """Dask's nanny gives its workers MALLOC_TRIM_THRESHOLD_=65536, with which an episode took 1.7
    times the CPU it takes in one process; the campaign's local cluster starts them without it."""
    from irk.campaign import runner

    client, cluster = runner._client(1, None)
    try:
        names = ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS")
        environments = client.run(lambda: {n: os.environ.get(n) for n in names})
    finally:
        client.close()
        cluster.close()
    assert len(environments) == 1
    for environment in environments.values():
        assert environment["MALLOC_TRIM_THRESHOLD_"] is None
        assert environment["OMP_NUM_THREADS"] == "1"  # the rest of the nanny's environment is kept
