"""irk tune's safety constraint (the campaigns' tuning must never buy tracking with safety): the
shelf case, whose clearance was one soft term among five and ended at 48.4 mm against d_S = 50 mm
(59.1 mm before), ends no closer than min(d_S, before) and no further beyond a limit."""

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
