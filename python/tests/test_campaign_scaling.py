"""irk campaign scaling on a real LocalCluster: the campaign run once per worker count, its numbers
(rates, Dask's overhead from the tasks' own clocks) consistent with each other; its options and its
output folder's rules."""

import glob
import json
import os
import signal
import subprocess
import time

import pytest

import irk
from campaign_support import campaign_env, campaign_file, kill_group, rows
from conftest import run_cli
from irk.campaign import episode, throughput

RUN_KEYS = {"workers", "episodes", "seconds", "cluster_seconds", "running_seconds", "episodes_per_second",
            "in_task_seconds", "in_task_cpu_seconds", "in_task_seconds_per_episode", "overhead_seconds_per_episode",
            "overhead_fraction", "drain_seconds_per_episode", "dask_seconds_per_episode", "dask_fraction",
            "simulated_seconds_per_episode", "load_average"}


def test_scaling_runs_each_worker_count_and_its_numbers_follow_from_the_tasks_clocks(tmp_path, cli, monkeypatch):
    # two parameter cells of two episodes each, the second at twice the Δt (half the steps)
    file = campaign_file(tmp_path, episodes=2, batch=2, methods=["irk"], cells={"grid": {"controller.dt": [0.002, 0.004]}})
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setenv("TMPDIR", str(scratch))  # where the runs' databases go
    code, out, err = run_cli(cli, "campaign", "scaling", file, "-o", tmp_path / "s", "--workers", "1,2")
    assert code == 0, err
    assert sorted(os.listdir(tmp_path / "s")) == [".irk-campaign-scaling", "scaling.json", "scaling.png"]
    assert open(tmp_path / "s" / "scaling.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    assert not [n for n in os.listdir(scratch) if n.startswith("irk-")]  # the runs' databases went with their folder
    data = json.load(open(tmp_path / "s" / "scaling.json"))
    assert [r["workers"] for r in data["runs"]] == [1, 2] and data["episodes"] == 4
    c = irk.campaign.load(file)
    simulated = sum(episode.scenario(c, e)["controller"]["duration"] for e in range(4)) / 4
    for r in data["runs"]:
        assert set(r) == RUN_KEYS and r["episodes"] == 4
        assert r["episodes_per_second"] > 0 and r["in_task_seconds"] > 0 and r["cluster_seconds"] > 0
        assert r["running_seconds"] == pytest.approx(r["seconds"] - r["cluster_seconds"])
        assert r["episodes_per_second"] == pytest.approx(4 / r["running_seconds"])
        assert r["in_task_seconds"] <= r["workers"] * r["running_seconds"]  # the tasks ran inside the run
        assert r["in_task_seconds_per_episode"] == pytest.approx(r["in_task_seconds"] / 4)
        assert r["overhead_seconds_per_episode"] == pytest.approx(
            (r["workers"] * r["running_seconds"] - r["in_task_seconds"]) / 4, rel=1e-6, abs=1e-9)
        assert r["overhead_fraction"] == pytest.approx(r["overhead_seconds_per_episode"] / r["in_task_seconds_per_episode"])
        assert r["drain_seconds_per_episode"] >= 0  # the workers' idle time at the end, from the results' arrivals
        assert r["dask_seconds_per_episode"] == pytest.approx(r["overhead_seconds_per_episode"] - r["drain_seconds_per_episode"])
        assert r["dask_fraction"] == pytest.approx(r["dask_seconds_per_episode"] / r["in_task_seconds_per_episode"])
        assert r["simulated_seconds_per_episode"] == pytest.approx(simulated, abs=0.004)
    two = data["runs"][1]
    assert data["cluster"]["episodes_per_second_per_worker"] == pytest.approx(two["episodes_per_second"] / 2)
    assert f"N x c x {two['episodes_per_second'] / 2:.2f} episodes/s" in data["cluster"]["text"]
    assert data["cluster"]["text"] in out


LIMIT = 4 * (os.cpu_count() or 1)  # a LocalCluster's most workers here


@pytest.mark.parametrize("workers, text", [
    ("1,x", f"--workers: expected whole numbers in [1, {LIMIT}] (4 a core of this machine's {os.cpu_count() or 1}) "
            "separated by commas, got 'x' in '1,x'"),
    ("0", "got '0' in '0'"), ("1,,2", "got '' in '1,,2'"), (str(LIMIT + 1), f"got '{LIMIT + 1}'"), ("1.5", "got '1.5'"),
    ("", "got '' in ''"), ("2,1,2", "--workers: 2 given twice in '2,1,2'"), ("-1", "got '-1'")])
def test_a_bad_worker_list_is_one_line_naming_it_and_nothing_is_made(tmp_path, cli, workers, text):
    file = campaign_file(tmp_path, episodes=2, methods=["irk"])
    code, out, err = run_cli(cli, "campaign", "scaling", file, "-o", tmp_path / "s", f"--workers={workers}")
    assert code == 2 and err.count("\n") == 1 and err.startswith("irk: error: ") and text in err, err
    assert not (tmp_path / "s").exists()


def test_the_python_door_gives_the_same_words():
    for bad, text in (([1, True], "got 'True' in '1,True'"), ([1.5], "got '1.5' in '1.5'"), ([2, 2], "2 given twice"),
                      (None, "got 'None' in 'None'"), ([], "got '' in ''")):
        with pytest.raises(irk.InputError) as e:
            throughput.worker_counts(bad)
        assert text in str(e.value), str(e.value)
    assert throughput.worker_counts([1, 2]) == throughput.worker_counts("1, 2") == [1, 2]


def test_a_folder_irk_did_not_write_is_never_replaced_and_its_own_only_with_force(tmp_path, cli):
    file = campaign_file(tmp_path, episodes=2, methods=["irk"])
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "scaling.json").write_text("mine")
    a_file = tmp_path / "a_file"
    a_file.write_text("mine")
    for target, force in ((mine, True), (a_file, True)):
        code, out, err = run_cli(cli, "campaign", "scaling", file, "-o", target, "--workers", "1", *(["--force"] if force else []))
        assert code == 2 and err.count("\n") == 1, err
        assert "irk campaign scaling did not write it, so it is never replaced" in err, err
    assert os.listdir(mine) == ["scaling.json"] and (mine / "scaling.json").read_text() == "mine"
    assert a_file.read_text() == "mine"
    ours = tmp_path / "ours"
    ours.mkdir()
    (ours / throughput.MARK).write_text(".irk-campaign-scaling\nscaling.json\nscaling.png\n")
    (ours / "scaling.json").write_text("{}")
    (ours / "notes.txt").write_text("a user's, not listed")
    code, out, err = run_cli(cli, "campaign", "scaling", file, "-o", ours, "--workers", "1")
    assert code == 2 and f"{ours}: exists; --force replaces it" in err, err
    irk.campaign.scaling(file, str(ours), workers=[1], force=True)
    assert sorted(os.listdir(ours)) == [".irk-campaign-scaling", "notes.txt", "scaling.json", "scaling.png"]
    assert (ours / "notes.txt").read_text() == "a user's, not listed"
    assert [r["workers"] for r in json.load(open(ours / "scaling.json"))["runs"]] == [1]


def test_ctrl_c_mid_run_says_one_line_and_leaves_no_folder_and_no_database(tmp_path, cli):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) once the first run has committed
    a batch: exit 130, one line, the folder it made gone again, the runs' databases with their folder."""
    file = campaign_file(tmp_path, episodes=24, batch=2)
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    p = subprocess.Popen([cli, "campaign", "scaling", file, "-o", str(tmp_path / "s"), "--workers", "1,2"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                         env=dict(campaign_env(), TMPDIR=str(scratch)))
    try:
        end = time.monotonic() + 300
        while time.monotonic() < end and p.poll() is None:
            if any(rows(db) for db in glob.glob(str(scratch / "irk-campaign-scaling-*" / "workers1.db"))):
                break
            time.sleep(0.05)
        assert p.poll() is None, p.communicate()
        os.killpg(p.pid, signal.SIGINT)
        out, err = p.communicate(timeout=120)
        assert p.returncode == 130 and err == "irk: interrupted: nothing written\n", (p.returncode, err)
    finally:
        kill_group(p)
    assert not (tmp_path / "s").exists()
    assert not glob.glob(str(scratch / "irk-campaign-scaling-*"))
