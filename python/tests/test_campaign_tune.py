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
    result = irk.campaign.tune(file, str(out), train=2, held_out=1, iterations=1, progress=False, workers=2)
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
                     iterations=1, progress=False)
    assert local["fitted"] != local["start"]  # the fit moved, so the comparison says something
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
