"""Self-collision pairs from Python: a scenario file without robot.srdf, a Proximity without
disabled_pairs and generate_disabled_pairs() skip the same pairs (one C++ function), and an SRDF
the file names replaces them."""

import irk


def scenario_text(project, extra_robot=""):
    irk7 = project / "robots/irk7"
    return f"""robot:
  urdf: {irk7 / 'irk7.urdf'}
  tip: irk7_tool0
  joint_limits: {irk7 / 'joint_limits.yaml'}
{extra_robot}task:
  axes: [x, y, z]
  trajectory: {{type: circle, center: [0.3, 0.0, 0.9], radius: 0.05, period: 4}}
controller:
  duration: 0.01
  safety_distance: 0.05
self_collision: true
"""


def test_the_file_the_proximity_and_the_function_skip_the_same_pairs(project, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(scenario_text(project))
    s = irk.Scenario.load(path)
    assert s.notes and "link pairs of" in s.notes[0] and len(s.notes) == 5
    options = irk.ProximityOptions()
    options.self_collision_distance = 0.05
    generated = irk.generate_disabled_pairs(s.model, options)
    assert [(a, b) for a, b, _ in generated] == s.proximity.disabled_pairs
    assert {r for _, _, r in generated} <= {"Adjacent", "Default", "Always", "Never"}
    assert irk.Proximity(s.model, [], options).disabled_pairs == s.proximity.disabled_pairs
    # A scenario built in Python computes them with its controller's d_S, as the file does.
    controller = irk.ControllerOptions()
    controller.vpcm.safety_distance = 0.05
    built = irk.Scenario(s.model, s.trajectory, controller=controller)
    assert built.proximity.self_collision_distance == 0.05
    assert list(built.proximity.default_configuration) == list(built.initial_q)


def test_a_named_srdf_replaces_the_computed_pairs(project, tmp_path):
    (tmp_path / "irk7.srdf").write_text('<robot name="irk7"><disable_collisions link1="irk7_link1" link2="irk7_link3"/></robot>')
    path = tmp_path / "s.yaml"
    path.write_text(scenario_text(project, "  srdf: irk7.srdf\n"))
    s = irk.Scenario.load(path)
    assert s.proximity.disabled_pairs == [("irk7_link1", "irk7_link3")]
    assert not s.notes


def test_a_file_without_self_collision_turned_on_in_python_computes_them_as_the_file_would(project, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(scenario_text(project).replace("self_collision: true", "self_collision: false"))
    s = irk.Scenario.load(path)
    assert not s.notes and s.proximity.disabled_pairs == []
    s.proximity.self_collision = True
    on = tmp_path / "on.yaml"
    on.write_text(scenario_text(project))
    assert irk.Proximity(s.model, [], s.proximity).disabled_pairs == irk.Scenario.load(on).proximity.disabled_pairs


def test_a_default_configuration_of_another_size_is_refused_naming_it(irk7):
    options = irk.ProximityOptions()
    options.default_configuration = [0.0] * 3
    try:
        irk.Proximity(irk7, [], options)
    except irk.InputError as e:
        assert "ProximityOptions.default_configuration" in str(e)
    else:
        raise AssertionError("accepted")
