"""Scenarios from Python: the summary is summary.json's, the logs are keyed by the CSV's columns,
a folder run writes what `irk run` writes and refuses what irk run refuses, and a scenario built in
Python runs as the file it mirrors."""

import json

import numpy as np
import pytest

import irk
from conftest import run_cli

TIMINGS = {"solve_time_us"}


def without_timings(summary):
    out = json.loads(json.dumps(summary))
    for metrics in out["methods"].values():
        for key in TIMINGS:
            metrics.pop(key)
    return out


def test_the_summary_is_summary_json_and_the_logs_the_csv(project, cli, tmp_path):
    path = project / "data/scenarios/irk7_moving_sphere.yaml"
    code, _, err = run_cli(cli, "run", path, "-o", tmp_path / "cli", "--duration", "1.5")
    assert code == 0, err
    on_disk = json.loads((tmp_path / "cli/summary.json").read_text())
    run = irk.run_scenario(path, duration=1.5)
    assert without_timings(run.summary) == without_timings(on_disk)
    assert set(run.summary["methods"]["irk"]["solve_time_us"]) == {"p50", "p99", "max"}
    for method in run.methods:
        header = (tmp_path / "cli" / f"{method}.csv").read_text().split("\n", 1)[0].split(",")
        log = run.logs[method]
        assert list(log) == header
        csv = np.genfromtxt(tmp_path / "cli" / f"{method}.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
        assert len(log["t"]) == len(csv) == 1500
        for column in header:
            if column in ("rung", "binding", "status"):
                assert log[column].dtype.kind == "U"
                assert list(log[column]) == [str(v) for v in csv[column]]
            elif column != "solve_time_us":
                assert log[column].dtype == np.float64
                np.testing.assert_allclose(log[column], csv[column], rtol=2e-9, atol=1e-12)


def test_a_folder_run_writes_what_irk_run_writes_and_keeps_its_promises(project, tmp_path):
    path = project / "data/scenarios/paper_example1.yaml"
    out = tmp_path / "out"
    run = irk.run_scenario(path, out, methods="irk,dls", duration=0.5)
    assert run.folder == str(out) and not run.interrupted
    assert sorted(p.name for p in out.iterdir()) == sorted([".irk-output", "dls.csv", "irk.csv", "plots", "summary.json", "view.html"])
    assert run.figures and all((out / "plots" / f).is_file() for f in run.figures)
    assert run.view == str(out / "view.html") and '"format": "irk-view 1"' in (out / "view.html").read_text()
    assert json.loads((out / "summary.json").read_text())["methods"].keys() == {"irk", "dls"}
    # Again without force: refused, nothing changed.
    before = (out / "irk.csv").read_bytes()
    with pytest.raises(irk.InputError, match="force"):
        irk.run_scenario(path, out, methods="irk", duration=0.5)
    assert (out / "irk.csv").read_bytes() == before
    irk.run_scenario(path, out, methods="irk", duration=0.25, force=True)
    assert not (out / "dls.csv").exists()
    # A folder irk did not write is never replaced, force or not.
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    with pytest.raises(irk.InputError):
        irk.run_scenario(path, mine, force=True)
    assert (mine / "notes.txt").read_text() == "keep me"
    # The output may not be one of the scenario's inputs.
    with pytest.raises(irk.InputError):
        irk.run_scenario(path, project / "robots/planar4", force=True)


def test_a_folder_run_past_the_figures_row_store_keeps_whole_rows(project, tmp_path):
    # Past 32 768 steps the figures' row store keeps every k-th row; halving it moved row 0 onto
    # itself, which emptied its link clearances, and the log table of those rows crashed the process.
    path = project / "data/scenarios/paper_example1.yaml"
    run = irk.run_scenario(path, tmp_path / "long", methods="irk", duration=33.0)
    log = run.logs["irk"]
    lengths = {column: len(values) for column, values in log.items()}
    assert len(set(lengths.values())) == 1, lengths
    assert 16384 <= len(log["t"]) <= 32768
    assert log["t"][0] == 0.0 and np.all(np.diff(log["t"]) > 0)
    first = irk.run_scenario(path, methods="irk", duration=0.01).logs["irk"]
    assert any(c.startswith("clearance_") for c in log)
    for column in log:
        if column != "solve_time_us":
            assert log[column][0] == first[column][0], column


def test_an_empty_methods_or_params_text_is_an_error_as_on_the_command_line(project):
    path = project / "data/scenarios/paper_example1.yaml"
    with pytest.raises(irk.InputError, match="methods: expected a value, got an empty one"):
        irk.run_scenario(path, methods="", duration=0.01)
    with pytest.raises(irk.InputError, match="params: expected a value, got an empty one"):
        irk.run_scenario(path, params="", duration=0.01)
    assert irk.run_scenario(path, methods=None, duration=0.01).methods == irk.Scenario.load(path).methods


def test_a_scenario_built_in_python_runs_as_the_file(project):
    loaded = irk.Scenario.load(project / "data/scenarios/paper_example1.yaml")
    built = irk.Scenario(loaded.model, loaded.trajectory, initial_q=loaded.initial_q, methods=["irk"],
                         controller=loaded.controller, obstacles=loaded.obstacles, proximity=loaded.proximity,
                         name="mirror", settle_time=loaded.simulation.settle_time, form=loaded.simulation.form)
    loaded.methods = ["irk"]
    a, b = loaded.run(), built.run()
    assert b.summary["scenario"] == "mirror"
    np.testing.assert_array_equal(a.logs["irk"]["q0"], b.logs["irk"]["q0"])
    assert without_timings(a.summary)["methods"] == without_timings(b.summary)["methods"]
    np.testing.assert_array_equal(a.final_q["irk"], b.final_q["irk"])


def test_overrides_parameters_and_warnings(project, tmp_path):
    s = irk.Scenario.load(project / "data/scenarios/paper_example1.yaml")
    assert s.inputs[0].endswith("paper_example1.yaml")
    assert s.log_columns()[:3] == ["t", "q0", "q1"]
    params = s.current_parameters()
    assert params["sigma1"] == 0.2
    names = {p["name"] for p in irk.tunable_parameters()}
    assert set(params) <= names
    s.apply_parameters({"sigma1": 0.15})
    assert s.controller.vpcm.sigma1 == 0.15
    with pytest.raises(irk.InputError, match="sigma1"):
        s.apply_parameters({"sigma1": -1.0})
    with pytest.raises(irk.InputError, match="twice"):
        s.override(methods="irk,irk")
    with pytest.raises(irk.InputError, match="--duration"):
        s.override(duration=1e9)
    s.override(methods="dls", duration=0.1)
    assert s.methods == ["dls"]
    run = s.run()
    assert list(run.logs) == ["dls"] and len(run.logs["dls"]["t"]) == 100
    p = tmp_path / "p.yaml"
    p.write_text("controller:\n  sigma1: 0.1\n  sigma2: 0.3\n")
    assert irk.read_parameter_file(p) == {"sigma1": 0.1, "sigma2": 0.3}
    p.write_text("controller:\n  sigma9: 0.1\n")
    with pytest.raises(irk.InputError, match="sigma9"):
        irk.read_parameter_file(p)


def test_ctrl_c_stops_a_run_and_keeps_the_partial_folder(project, tmp_path):
    import os
    import signal
    import threading
    import time

    s = irk.Scenario.load(project / "data/scenarios/irk7_moving_sphere.yaml")
    s.override(duration=120)
    threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    out = tmp_path / "out"
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt, match="kept .*out.partial"):
        s.run(output=out)
    assert time.monotonic() - started < 60
    assert not out.exists()
    kept = tmp_path / "out.partial"
    assert (kept / "INCOMPLETE").exists() and (kept / "irk.csv").stat().st_size > 0
    assert json.loads((kept / "summary.json").read_text())["methods"]["irk"]["steps"] > 0
    # A scenario with no method to run is an error (when it is set), not an empty run.
    with pytest.raises(irk.InputError, match="methods: expected at least one method"):
        s.methods = []
    assert s.methods == ["irk", "irk_plain", "dls"]


def test_tune_fits_as_irk_tune_does(project, cli, tmp_path):
    scenario = project / "data/scenarios/paper_example1.yaml"
    args = ["--params", "sigma2", "--iterations", "2", "--duration", "1.5"]
    code, out, err = run_cli(cli, "tune", scenario, "-o", tmp_path / "cli.yaml", *args)
    assert code == 0, err
    result = irk.tune(scenario, params="sigma2", iterations=2, duration=1.5, output=tmp_path / "py.yaml",
                      progress=False)
    assert result["parameters"] == ["sigma2"]
    assert irk.read_parameter_file(tmp_path / "py.yaml") == irk.read_parameter_file(tmp_path / "cli.yaml")
    assert result["fitted"] == irk.read_parameter_file(tmp_path / "py.yaml")
    assert result["objective_after"] <= result["objective_before"]
    assert [r["role"] for r in result["rows"]] == ["train"]
    assert result["file"] == str(tmp_path / "py.yaml")
    # A file irk tune did not write is never replaced.
    mine = tmp_path / "mine.yaml"
    mine.write_text("controller:\n  sigma1: 0.1\n")
    with pytest.raises(irk.InputError):
        irk.tune(scenario, params="sigma2", iterations=1, duration=0.2, output=mine, force=True, progress=False)
    assert mine.read_text() == "controller:\n  sigma1: 0.1\n"
    with pytest.raises(irk.InputError, match="nope"):
        irk.tune(scenario, params="nope", progress=False)


def test_a_scene_slower_than_the_control_rate_warns_in_python(project):
    """The rate warning is timed on the run's own proximity at the run, whichever door made the
    scenario: Python's run warns (RuntimeWarning, the words of irk run's line), and the file reader
    no longer builds a proximity of its own for it. A scene that keeps the rate does not warn."""
    s = irk.Scenario.load(project / "data/scenarios/irk7_shelf.yaml")
    assert not any("one proximity query takes" in w for w in s.warnings)
    s.override(methods="irk", duration=0.001)
    s.run()  # the shelf's cloud by the voxel tree at dt 1 ms: no warning
    s = irk.Scenario.load(project / "data/scenarios/irk7_boxes.yaml")
    s.override(methods="irk", duration=0.001)
    s.proximity.link_geometry = irk.LinkGeometry.EXACT_MESHES  # the vendor meshes against the boxes through FCL
    c = s.controller
    c.dt = 1e-5
    s.controller = c
    with pytest.warns(RuntimeWarning, match=r"robot.link_geometry mesh with these obstacles: one proximity query takes .* ms at robot.initial_q, more than the control step \(controller.dt 0.01 ms\)"):
        s.run()


def test_mesh_against_a_cloud_is_refused_before_the_run_in_python(project):
    """`mesh` measures clouds through FCL's octree (hundreds of ms a query): the Python run refuses
    it as irk run does, with the measured cost, before anything runs."""
    s = irk.Scenario.load(project / "data/scenarios/irk7_shelf.yaml")
    s.override(methods="irk", duration=0.001)
    s.proximity.link_geometry = irk.LinkGeometry.EXACT_MESHES
    with pytest.raises(irk.InputError, match=r"link_geometry mesh against the point cloud obstacle 'shelf' \(\d+ voxels\): .*one proximity query took .* ms"):
        s.run()
