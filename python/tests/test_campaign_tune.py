"""irk tune's safety constraint (the campaigns' tuning must never buy tracking with safety): the
shelf case, whose clearance was one soft term among five and ended at 48.4 mm against d_S = 50 mm
(59.1 mm before), ends no closer than min(d_S, before) and no further beyond a limit."""

import pytest

import irk


def test_tune_never_ends_closer_than_the_safety_distance_or_the_start(project):
    scenario = str(project / "data/scenarios/irk7_shelf.yaml")
    d_s = irk.Scenario.load(scenario).simulation.safety_distance
    result = irk.tune([scenario], iterations=3, progress=False)
    assert result["objective_after"] < result["objective_before"]  # the fit did fit
    for row in result["rows"]:
        before, after = row["before"], row["after"]
        assert after["min_clearance"] >= min(d_s, before["min_clearance"]) - 1e-6, (before, after)
        assert after["limit_excess"] <= before["limit_excess"] + 1e-9, (before, after)
    assert result["unsafe_steps"] >= 0 and result["unsafe_held_out"] == ""


def test_tune_on_a_campaigns_episodes_runs_the_rates_on_a_cluster_and_keeps_the_bound(tmp_path):
    import irk.campaign
    from campaign_support import campaign_file

    import yaml
    from irk.campaign import tuning

    file = campaign_file(tmp_path, episodes=4)
    out = tmp_path / "p.yaml"
    fit = dict(iterations=2, params="position_gain,sigma_s", progress=False)  # a fit that moves, in a second
    result = irk.campaign.tune(file, str(out), train=2, held_out=1, workers=2, **fit)
    assert open(out).read().startswith("# written by irk tune")
    assert result["cluster_workers"] == 2  # the rates' runs were tasks of a real LocalCluster
    assert set(result["rates"]) == {"train", "held out"}
    assert set(result["rates"]["train"]) == {"before", "after"}
    # the cluster's runs are the runs of this process: the held-out episode after the fit, here
    c = irk.campaign.load(file)
    held = dict(irk.campaign.episode.scenario(c, 2), methods=["irk"])
    held = yaml.safe_dump(held, sort_keys=False)
    here = tuning.run_task(held, open(out).read(), c.tracking_tolerance)
    assert {f: float(here[f]) for f in here} == {f: result["rates"]["held out"]["after"][f][0] for f in here}
    # the fit's own runs were tasks on the cluster too, and it is the fit this process's threads make
    assert result["cluster_runs"] >= 2 * (2 * len(result["parameters"]) + 1)  # a Jacobian's runs, at least
    folder = tmp_path / "episodes"
    folder.mkdir()
    local = irk.tune(tuning._episode_files(c, range(2), str(folder)), held_out=tuning._episode_files(c, range(2, 3), str(folder)),
                     **fit)
    assert any(v != local["start"][k] for k, v in local["fitted"].items())  # it moved: the comparison says something
    assert result["fitted"] == pytest.approx(local["fitted"], rel=1e-12)
    for mine, theirs in zip(result["rows"], local["rows"]):
        for when in ("before", "after"):
            assert mine[when] == pytest.approx(theirs[when], rel=1e-12, abs=1e-15), (when, mine, theirs)
    assert (result["objective_after"], result["unsafe_steps"]) == (pytest.approx(local["objective_after"], rel=1e-12),
                                                                   local["unsafe_steps"])
    d_s = 0.05
    for row in result["rows"]:
        safe = (row["after"]["min_clearance"] >= min(d_s, row["before"]["min_clearance"]) - 1e-6
                and row["after"]["limit_excess"] <= row["before"]["limit_excess"] + 1e-9)
        # a training run is always kept safe; a held-out one that is not makes the start's values the result
        assert safe or (row["role"] == "held out" and result["unsafe_held_out"] == row["scenario"]), row


def test_tune_runs_its_evaluations_through_the_evaluate_hook_and_stops_on_its_error(project, tmp_path):
    scenario = str(project / "data/scenarios/irk7_moving_sphere.yaml")
    options = dict(params="sigma2,position_gain", iterations=2, duration=0.4, progress=False)
    read = irk.Scenario.load(scenario)
    seen = []

    def here(runs):  # what a cluster's worker runs, in this process
        seen.extend(runs)
        return [irk.tune_run_terms(read, r) for r in runs]

    local = irk.tune(scenario, **options)
    hooked = irk.tune(scenario, evaluate=here, **options)
    assert len(seen) >= 5 and {r["scenario"] for r in seen} == {0} and all("sigma2" in r["values"] for r in seen)
    assert any(v != local["start"][k] for k, v in local["fitted"].items())
    assert hooked["fitted"] == local["fitted"] and hooked["objective_after"] == local["objective_after"]
    # a hook that answers fewer runs than asked, or raises, stops the fit; nothing is written
    out = tmp_path / "p.yaml"
    with pytest.raises(RuntimeError, match=r"tune: the evaluation hook returned 0 runs' terms for 5 runs"):
        irk.tune(scenario, evaluate=lambda runs: [], output=out, **options)

    class NoCluster(Exception):
        pass

    def lost(runs):
        raise NoCluster("the scheduler is gone")

    with pytest.raises(NoCluster, match="the scheduler is gone"):
        irk.tune(scenario, evaluate=lost, output=out, **options)
    # a NaN clearance would pass the safety check as clear: refused; so is a hook that is no callable
    nan = [dict(irk.tune_run_terms(read, seen[0]), min_clearance=float("nan"))]
    with pytest.raises(RuntimeError, match="tune: the evaluation hook's min_clearance is nan"):
        irk.tune(scenario, evaluate=lambda runs: nan * len(runs), output=out, **options)
    # a run no fit makes is refused by the worker's side, naming the key
    with pytest.raises(irk.InputError, match=r"tune run: jerk_reference: expected a finite value > 0, got 0"):
        irk.tune_run_terms(read, dict(seen[0], jerk_reference=0.0))
    with pytest.raises(irk.InputError, match=r"run: scenario: expected the index of a training scenario \(>= 0\), got -1"):
        irk.tune_run_terms(read, dict(seen[0], scenario=-1))
    inf = [dict(nan[0], min_clearance=float("inf"), smoothness=float("inf"))]
    with pytest.raises(RuntimeError, match="tune: the evaluation hook's smoothness is inf"):
        irk.tune(scenario, evaluate=lambda runs: inf * len(runs), output=out, **options)
    with pytest.raises(TypeError, match="evaluate: expected a callable .* got int"):
        irk.tune(scenario, evaluate=5, output=out, **options)
    assert not out.exists()


def test_ctrl_c_while_the_cluster_runs_the_fit_says_one_line_and_writes_nothing(tmp_path, cli):
    """SIGINT to the client's process group (as a terminal sends it) once the fit's evaluations are
    tasks on the cluster: exit 130, tune's own line (not campaign run's), no Dask or asyncio noise, no file."""
    import os
    import signal
    import subprocess

    from campaign_support import campaign_env, campaign_file, kill_group

    file = campaign_file(tmp_path, episodes=4)
    out = tmp_path / "p.yaml"
    p = subprocess.Popen([cli, "campaign", "tune", file, "-o", str(out), "--train", "3", "--held-out", "1",
                          "--iterations", "3", "--workers", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, start_new_session=True, env=campaign_env(),
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # as a terminal's shell
    try:
        for line in p.stdout:
            if line.startswith("iteration 0"):  # the next evaluations' runs are the cluster's tasks
                break
        os.killpg(p.pid, signal.SIGINT)
        _, err = p.communicate(timeout=120)
        assert (p.returncode, err) == (130, "irk: interrupted: nothing written\n")
    finally:
        kill_group(p)
    assert not out.exists()
