"""The Python door has the scenario file's lock.

Every public constructor and setter of the module is driven with NaN, Inf, wrong sizes, zero vectors
and out-of-range values. Where a scenario file has the same key, the same bad value written into a
file gives the same words after the key (one check in C++, run by both doors). A per-step input
(a witness, the previous command) gives a step status that is not OK and names the input.

The tables are checked against the module itself: a constructor or a setter that has no row here
fails test_every_setter_and_constructor_has_a_row.
"""

import inspect
import math
import re
import sys

import numpy as np
import pytest

import irk
from conftest import IRK7_Q, PROJECT

NAN, INF = float("nan"), float("inf")
PLANAR_Q = [-1.2763, 1.1927, 0.7517, 0.4086]
ROBOTS = PROJECT / "robots"

# ---- the file door ----------------------------------------------------------------------------

TEMPLATE = """name: door
robot:
  urdf: {robots}/planar4/planar4.urdf
  tip: tip
  joint_limits: {robots}/planar4/joint_limits.yaml
  initial_q: {initial_q}
task:
  axes: [x, y]
  position_gain: 5
  trajectory:
    type: circle
    center: [1.8, 0, 0]
    radius: {radius}
    period: 12
    normal: {normal}
obstacles:
  - name: disc
    shape: sphere
    radius: {disc_radius}
    pose: {{position: [3.1, -0.65, 0]}}
  - name: {second_name}
    shape: sphere
    radius: 0.1
    pose: {{position: [3.1, 0.65, 0]}}
  - name: crate
    shape: box
    size: {box_size}
    pose: {{position: [3.1, 1.65, 0]}}
controller:
  duration: {duration}
  settle_time: {settle_time}
  sigma1: {sigma1}
methods: {methods}
"""
FILE_DEFAULTS = dict(initial_q=PLANAR_Q, radius=0.6, normal=[0, 0, 1], second_name="plate", disc_radius=0.1,
                     box_size=[0.1, 0.1, 0.1], duration=12.0,
                     settle_time=2.0, sigma1=0.2, methods=["irk", "dls"])


def yaml_value(value):
    """A Python value as YAML writes it (.nan, .inf, [a, b])."""
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(yaml_value(v) for v in value) + "]"
    if isinstance(value, float) and math.isnan(value):
        return ".nan"
    if isinstance(value, float) and math.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    return repr(value)


def file_words(tmp_path, key, value):
    """What the scenario file door says after 'FILE: KEY (line N): ' for one bad value."""
    fields = dict(FILE_DEFAULTS, **{key: value})
    path = tmp_path / f"door_{key}.yaml"
    path.write_text(TEMPLATE.format(robots=ROBOTS, **{k: yaml_value(v) for k, v in fields.items()}))
    with pytest.raises(irk.InputError) as caught:
        irk.Scenario.load(path)
    message = str(caught.value)
    found = re.match(r"^" + re.escape(str(path)) + r": [\w.\[\]]+ \(line \d+\): (.*)$", message, re.S)
    assert found, message
    # The file quotes the value as written ('.nan', '.inf'): Python's nan and inf.
    return re.sub(r"'(-?)\.(nan|inf)'", r"\1\2", found.group(1))


def python_words(call, argument):
    """What the Python door says after 'ARGUMENT: ' for one bad value."""
    with pytest.raises(irk.InputError) as caught:
        call()
    message = str(caught.value)
    assert message.startswith(argument + ": "), (argument, message)
    return message[len(argument) + 2:]


@pytest.fixture(scope="module")
def planar():
    return irk.RobotModel.from_urdf(ROBOTS / "planar4/planar4.urdf", tip="tip",
                                    joint_limits=ROBOTS / "planar4/joint_limits.yaml")


@pytest.fixture(scope="module")
def irk7m():
    return irk.RobotModel.from_urdf(PROJECT / "robots/irk7/irk7.urdf", tip="irk7_tool0",
                                    joint_limits=PROJECT / "robots/irk7/joint_limits.yaml")


def circle(**kw):
    args = dict(center=[1.8, 0, 0], radius=0.6, period=12.0, duration=12.0)
    args.update(kw)
    return irk.CircleTrajectory(**args)


def two_discs(second="plate"):
    return [irk.Obstacle.sphere("disc", 0.1, irk.pose([3.1, -0.65, 0])),
            irk.Obstacle.sphere(second, 0.1, irk.pose([3.1, 0.65, 0]))]


def scenario(model, **kw):
    args = dict(initial_q=PLANAR_Q, methods=["irk", "dls"], obstacles=two_discs(), duration=12.0, settle_time=2.0)
    args.update(kw)
    return irk.Scenario(model, circle(), **args)


# (file key, Python argument, bad values, the Python call for one value)
def file_door_cases():
    return [
        ("settle_time", "settle_time", [NAN, INF, -1.0, 1e9, 13.0],
         lambda m, v: scenario(m, settle_time=v)),
        ("duration", "duration", [NAN, -INF, -1.0, 1e9, 1e-4, 0.0],
         lambda m, v: scenario(m, duration=v, settle_time=0.0)),
        ("methods", "methods", [[], ["irk", "irk"], ["irk", "nope"], ["dls", "irk", "dls"]],
         lambda m, v: scenario(m, methods=v)),
        ("initial_q", "initial_q", [[NAN] * 4, [0.1, INF, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0] * 5, [0.0, 0.0, 0.0, -INF],
                                    [100.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1e300, 0.0], [0.0, -9.5, 0.0, 0.0]],
         lambda m, v: scenario(m, initial_q=v)),
        ("second_name", "obstacles[1].name", ["disc"],
         lambda m, v: scenario(m, obstacles=two_discs(v))),
        ("disc_radius", "obstacle 'disc': radius", [NAN, INF, 0.0, -1.0, 1e4],
         lambda m, v: irk.Obstacle.sphere("disc", v)),
        ("box_size", "obstacle 'crate': size", [[NAN, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, -INF], [-1.0, 1.0, 1.0]],
         lambda m, v: irk.Obstacle.box("crate", v)),
        ("normal", "circle normal", [[0, 0, 0], [0.0, 0.0, 1e-12]],
         lambda m, v: circle(normal=v)),
        ("sigma1", "apply_parameters: controller.sigma1", [NAN, INF, -1.0, 0.0, 1e9],
         lambda m, v: scenario(m).apply_parameters({"sigma1": v})),
    ]


@pytest.mark.parametrize("key,argument,bad,call", file_door_cases(), ids=[c[0] for c in file_door_cases()])
def test_the_python_door_says_what_the_file_says(planar, tmp_path, key, argument, bad, call):
    for value in bad:
        expected = file_words(tmp_path, key, value)
        assert python_words(lambda: call(planar, value), argument) == expected, (key, value)


def test_the_setters_of_a_scenario_say_what_the_file_says(planar, tmp_path):
    s = scenario(planar)
    before = (s.initial_q.copy(), list(s.methods), s.simulation.settle_time, s.simulation.duration)
    for value in [[NAN] * 4, [0.0] * 3, [0.0, 0.0, INF, 0.0], [0.0, 0.0, 0.0, 90.0]]:
        def set_q(v=value):
            s.initial_q = v
        assert python_words(set_q, "initial_q") == file_words(tmp_path, "initial_q", value)
    for value in [[], ["irk", "irk"], ["nope"]]:
        def set_methods(v=value):
            s.methods = v
        assert python_words(set_methods, "methods") == file_words(tmp_path, "methods", value)
    for value in [NAN, -1.0, 1e9]:
        def set_settle(v=value):
            s.simulation.settle_time = v
        assert python_words(set_settle, "simulation.settle_time") == file_words(tmp_path, "settle_time", value)
    for value in [NAN, INF, -2.0, 1e9, 0.0]:
        def set_duration(v=value):
            s.simulation.duration = v
        assert python_words(set_duration, "simulation.duration") == file_words(tmp_path, "duration", value)

    def set_obstacles():
        s.obstacles = two_discs("disc")
    assert python_words(set_obstacles, "obstacles[1].name") == file_words(tmp_path, "second_name", "disc")
    # A whole SimulationOptions whose settle time is beyond the run, as the file refuses it.
    sim = s.simulation
    sim_copy = irk.Scenario(planar, circle(), initial_q=PLANAR_Q).simulation  # a default one
    sim_copy.settle_time = 13.0

    def set_simulation():
        s.simulation = sim_copy
    assert python_words(set_simulation, "simulation.settle_time") == "is 13 s, longer than the run (12 s)"
    # Nothing was changed by a refused value.
    assert np.array_equal(s.initial_q, before[0]) and s.methods == before[1]
    assert (sim.settle_time, sim.duration) == before[2:]


def test_a_start_outside_the_limits_is_said_in_the_warnings_as_the_file_says_it(planar, tmp_path):
    """Outside the limits by less than their width: allowed (the bounds bring the joint back), and said."""
    start = [-3.1, 1.1927, 0.7517, 0.4086]
    words = ("joint 'joint1' starts at -3.1, outside its limits [-3, 3]: the joint bounds bring it back first "
             "(step status limits_recovering)")
    assert irk.Scenario(planar, circle(), initial_q=start).warnings == ["initial_q: " + words]
    s = irk.Scenario(planar, circle(), initial_q=PLANAR_Q)
    assert s.warnings == []
    s.initial_q = start
    assert s.warnings == ["initial_q: " + words]
    s.initial_q = start
    assert s.warnings == ["initial_q: " + words]  # said once
    s.initial_q = PLANAR_Q
    assert s.warnings == []
    path = tmp_path / "outside.yaml"
    path.write_text(TEMPLATE.format(robots=ROBOTS, **{k: yaml_value(v) for k, v in dict(FILE_DEFAULTS, initial_q=start).items()}))
    assert any(w.endswith(": robot.initial_q: " + words) for w in irk.Scenario.load(path).warnings)


def test_a_scenario_changed_in_place_is_checked_again_before_it_runs(planar):
    s = scenario(planar)
    # In place: no setter of the scenario sees it, and VpcmOptions' setter checks sigma1's range
    # only; beyond sigma2 (0.4) it breaks sigma1 < sigma2.
    s.controller.vpcm.sigma1 = 5.0
    with pytest.raises(irk.InputError, match="sigma2: expected a value > sigma1"):
        s.run()
    with pytest.raises(irk.InputError, match="sigma2: expected a value > sigma1"):
        irk.check_scenario(s)


def test_a_nan_configuration_raises_naming_the_joint(irk7m):
    names = irk7m.joint_names
    k = irk.Kinematics(irk7m)
    for i, value in [(0, NAN), (3, INF), (6, -INF)]:
        q = IRK7_Q.copy()
        q[i] = value
        shown = "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        expected = f"q: item {i + 1} (joint '{names[i]}'): expected a finite number, got {shown}"
        for call in (lambda: irk7m.link_pose(q, "irk7_tool0"), lambda: irk7m.link_poses(q),
                     lambda: irk7m.frame_jacobian(q, "irk7_tool0"), lambda: irk7m.point_jacobian(q, 3),
                     lambda: k.update(q)):
            with pytest.raises(irk.InputError) as caught:
                call()
            assert str(caught.value) == expected


# ---- per-step inputs: a status, not an exception -------------------------------------------------

def close_witness(model, q, **kw):
    k = irk.Kinematics(model)
    k.update(q)
    link = model.link_index("irk7_link4")
    p = k.link_pose(link)[:3, 3]
    w = irk.Witness(link=link, p_link_W=p, p_obstacle_W=p - [0.01, 0, 0], normal_W=[1, 0, 0], distance=0.01,
                    pair_id=3)
    for name, value in kw.items():
        setattr(w, name, value)
    return w


@pytest.mark.parametrize("method", ["irk", "irk_plain", "dls", "gpm_obstacle", "weighted_sum"])
def test_a_witness_the_step_cannot_use_is_refused_by_name(irk7m, method):
    c = irk.make_controller(irk7m, method)
    ref = irk.TaskReference()
    good = close_witness(irk7m, IRK7_Q)
    cases = [
        (dict(normal_W=[0, 0, 0]), irk.StepInput.WITNESS_NORMAL, "normal_W"),
        (dict(normal_W=[0.5, 0, 0]), irk.StepInput.WITNESS_NORMAL, "normal_W"),
        (dict(normal_W=[NAN, 0, 0]), irk.StepInput.WITNESS_NORMAL, "normal_W"),
        (dict(p_link_W=[0, INF, 0]), irk.StepInput.WITNESS_POINT, "p_link_W"),
        (dict(p_obstacle_W=[NAN, 0, 0]), irk.StepInput.WITNESS_POINT, "p_obstacle_W"),
        (dict(distance=NAN), irk.StepInput.WITNESS_DISTANCE, "distance"),
        (dict(distance=-INF), irk.StepInput.WITNESS_DISTANCE, "distance"),
        (dict(obstacle_velocity_W=[0, 0, INF]), irk.StepInput.WITNESS_VELOCITY, "obstacle_velocity_W"),
        (dict(other_link=irk7m.link_index("irk7_link4")), irk.StepInput.WITNESS_OTHER_LINK, "other_link"),
        (dict(other_link=len(irk7m.links)), irk.StepInput.WITNESS_OTHER_LINK, "other_link"),
        (dict(link=-1), irk.StepInput.WITNESS_LINK, "link"),
        (dict(link=len(irk7m.links)), irk.StepInput.WITNESS_LINK, "link"),
    ]
    for fields, which, word in cases:
        bad = close_witness(irk7m, IRK7_Q, pair_id=4, **fields)
        r = c.step(IRK7_Q, np.zeros(7), ref, [good, bad])
        assert r.status == irk.StepStatus.INVALID_INPUT, (method, fields)
        assert (r.invalid_input, r.invalid_index) == (which, 1), (method, fields)
        assert r.rung == irk.Rung.BRAKE and np.all(np.isfinite(r.qdot))
        assert r.invalid_input_text.startswith("witnesses[1].") and word in r.invalid_input_text
        assert "witnesses[1]" in repr(r)
    r = c.step(IRK7_Q, np.zeros(7), ref, [good])
    assert r.status == irk.StepStatus.OK and r.invalid_input == irk.StepInput.NONE and r.invalid_input_text == ""


def test_a_zero_normal_no_longer_lets_the_arm_drive_into_the_obstacle(irk7m):
    # The case: the witness says the obstacle is 1 cm away, its normal is zero; the task
    # pulls the link toward it. The old step answered OK with the task's velocity.
    c = irk.Controller(irk7m)
    k = irk.Kinematics(irk7m)
    k.update(IRK7_Q)
    target = k.link_pose("irk7_tool0")
    target[:3, 3] -= [0.05, 0, 0]
    w = close_witness(irk7m, IRK7_Q, normal_W=[0, 0, 0])
    r = c.step(IRK7_Q, np.zeros(7), irk.TaskReference(target), [w])
    assert r.status == irk.StepStatus.INVALID_INPUT and r.invalid_input == irk.StepInput.WITNESS_NORMAL


def test_a_previous_velocity_no_arm_has_is_refused_never_echoed(irk7m):
    limits = irk7m.velocity_limits
    for method in ["irk", "pinv", "dls", "weighted_sum"]:
        c = irk.make_controller(irk7m, method)
        for value in [1e308, -1e308, NAN, INF, (irk.MAX_VELOCITY_PER_LIMIT + 0.5) * limits[1]]:
            v = np.zeros(7)
            v[1] = value
            r = c.step(IRK7_Q, v, irk.TaskReference())
            assert r.status == irk.StepStatus.INVALID_INPUT, (method, value)
            assert (r.invalid_input, r.invalid_index) == (irk.StepInput.QDOT_PREV, 1)
            assert np.all(np.abs(r.qdot) <= limits + 1e-12), (method, value, r.qdot)
            assert r.invalid_input_text.startswith("qdot_prev[1]: ")
    # q, the reference: named too.
    c = irk.Controller(irk7m)
    q = IRK7_Q.copy()
    q[5] = NAN
    r = c.step(q, np.zeros(7), irk.TaskReference())
    assert (r.status, r.invalid_input, r.invalid_index) == (irk.StepStatus.INVALID_INPUT, irk.StepInput.Q, 5)
    ref = irk.TaskReference()
    ref.twist = [0, 0, 0, 0, INF, 0]
    r = c.step(IRK7_Q, np.zeros(7), ref)
    assert (r.invalid_input, r.invalid_index) == (irk.StepInput.REFERENCE_TWIST, 4)


# ---- every constructor and setter -------------------------------------------------------------

BAD_NUMBERS = [NAN, INF, -INF]


def past(lo, hi):
    """The numbers just outside [lo, hi] at both ends (below 0: the smallest normal)."""
    return [math.nextafter(lo, -INF) if lo else -sys.float_info.min, math.nextafter(hi, INF)]


BAD_VECTOR3 = [[NAN, 0, 0], [0, INF, 0], [0, 0], [0, 0, 0, 0], [[0, 0, 0]]]
BAD_POSE = [np.full((4, 4), NAN), np.eye(3), np.diag([1.0, 1.0, 2.0, 1.0]), np.zeros((4, 4))]

# Settable fields with no bad number: an enum, a bool, a name, or a field whose every value is
# valid by itself and is checked with the others (a list checked by validate()).
NO_BAD_VALUE = {
    ("MujocoPlantOptions", "seed"), ("MujocoPlantOptions", "finite_difference_velocity"),
    ("MujocoPlantOptions", "self_collision"),
    ("DepthCameraOptions", "seed"), ("Scenario", "self_filter"),
    ("BaselineOptions", "clip_to_bounds"), ("BaselineOptions", "gpm_criterion"),
    ("ControllerOptions", "task"), ("ControllerOptions", "bounds"), ("ControllerOptions", "otmm"),
    ("ControllerOptions", "vpcm"), ("ControllerOptions", "qp"), ("ControllerOptions", "warm_start"),
    ("ControllerOptions", "default_jerk_limit"),
    ("JointBoundOptions", "braking"), ("OtmmOptions", "enabled"), ("VpcmOptions", "enabled"), ("VpcmOptions", "law"),
    ("ProximityOptions", "link_geometry"), ("ProximityOptions", "cloud_query"), ("ProximityOptions", "self_collision"),
    ("ProximityOptions", "disabled_pairs"), ("ProximityOptions", "generate_disabled_pairs"),
    ("ProximityOptions", "default_configuration"), ("TaskOptions", "axes"), ("TaskAxes", "enabled"),
    ("Scenario", "name"), ("Scenario", "controller"), ("Scenario", "baseline"), ("Scenario", "proximity"),
    ("SimulationOptions", "form"), ("Witness", "pair_id"),
}

# class -> {field: bad values}; each is refused by the setter or, at the latest, by what uses the
# object (validate(), the controller's constructor, the step's status).
SETTER_BAD = {
    # The ranges are those of irk/option_ranges.hpp, written here again so that a change there shows.
    "BaselineOptions": {f: BAD_NUMBERS + [-1.0] + past(lo, hi) for f, lo, hi in [
        ("pinv_tolerance", 1e-15, 1.0), ("damping", 1e-9, 1e3), ("max_damping", 1e-9, 1e3), ("sigma_s", 1e-9, 1e3),
        ("gpm_gain", 0.0, 1e6), ("influence_distance", 0.0, 100.0), ("task_weight", 1e-9, 1e12),
        ("velocity_weight", 1e-9, 1e12), ("obstacle_weight", 0.0, 1e12)]},
    "ControllerOptions": {
        "dt": BAD_NUMBERS + [0.0, -1e-3, 10.0] + past(1e-5, 0.1), "weights": [[1.0] * 6, [1.0] * 6 + [NAN], [1.0] * 6 + [0.0], [1.0] * 8],
        "linear_cost": [[0.0] * 6 + [INF], [0.0] * 3], "joint_centering_gain": BAD_NUMBERS + [-1.0] + past(0.0, 1e6),
        "escapable_singularities": [[[0.0] * 3], [[0.0, NAN, 0.0, 0.0]]], "escape_radius": BAD_NUMBERS + [0.0, -1.0],
        "task_relaxation_weight": BAD_NUMBERS + [1.0, -1.0], "obstacle_softening_weight": BAD_NUMBERS + [1.0]},
    "JointBoundOptions": {**{f: BAD_NUMBERS + [0.0, 1.5] + past(1e-6, 1.0) for f in [
                              "position_factor_lower", "position_factor_upper", "velocity_factor", "acceleration_factor"]},
                          "recovery_time": BAD_NUMBERS + [0.0, -1.0]},
    "OtmmOptions": {"sigma_s": BAD_NUMBERS + [0.0, -1.0] + past(1e-9, 100.0),
                    "kappa": BAD_NUMBERS + [-1.0, 1e300] + past(1e-3, 100.0),
                    "characteristic_length": BAD_NUMBERS + [0.0] + past(1e-6, 1e3)},
    "VpcmOptions": {"safety_distance": BAD_NUMBERS + [-1.0, 1e300] + past(0.0, 10.0),
                    "sigma1": BAD_NUMBERS + [0.0, -1.0] + past(1e-6, 10.0), "sigma2": BAD_NUMBERS + [0.0] + past(2e-6, 20.0),
                    "damper_speed": BAD_NUMBERS + [-1.0] + past(1e-6, 100.0),
                    "recovery_gain": BAD_NUMBERS + [-1.0] + past(1e-6, 1e4), "max_rows": [0, -3, 10**6]},
    "QpSettings": {"feasibility_tolerance": BAD_NUMBERS + [0.0, -1.0], "dependency_tolerance": BAD_NUMBERS + [0.0],
                   "max_iterations": [-1]},  # 0: the solver's own limit
    "TaskOptions": {"tip_link": [-2, 99], "tip_offset": BAD_VECTOR3, "position_gain": BAD_NUMBERS + [-1.0] + past(0.0, 1e6),
                    "orientation_gain": BAD_NUMBERS + [-1.0] + past(0.0, 1e6)},
    "ProximityOptions": {"max_capsules_per_link": [0, -1], "capsules_volume_ratio": BAD_NUMBERS + [0.0, -1.0],
                         "query_distance": [NAN, -1.0], "cloud_sections": [0, -1],
                         "cloud_thinning": BAD_NUMBERS + [2.0], "self_collision_distance": BAD_NUMBERS + [-1.0, 11.0],
                         "part_tolerance": BAD_NUMBERS + [0.0, -1.0] + past(1e-3, 0.1)},
    "TaskReference": {"pose": BAD_POSE, "twist": [[NAN] + [0] * 5, [0] * 5 + [INF], [0] * 5, [0] * 7]},
    "Witness": {"link": [-1, 99], "other_link": [-2, 99], "p_link_W": BAD_VECTOR3, "p_obstacle_W": BAD_VECTOR3,
                "normal_W": BAD_VECTOR3 + [[0, 0, 0], [0.5, 0, 0]], "distance": BAD_NUMBERS,
                "obstacle_velocity_W": BAD_VECTOR3},
    "Scenario": {"initial_q": [[NAN] * 4, [0.0] * 3, [[0.0] * 4]], "methods": [[], ["irk", "irk"], ["x"]],
                 "simulation": ["settle_beyond_run"], "obstacles": ["duplicate_names"]},
    "SimulationOptions": {"duration": BAD_NUMBERS + [-1.0, 1e9, 0.0], "settle_time": BAD_NUMBERS + [-1.0, 1e9]},
    "MujocoPlantOptions": {"actuation": ["fast"], "timestep": BAD_NUMBERS + past(1e-5, 1e-3),
                           "velocity_gain": BAD_NUMBERS + past(1e-3, 1e5), "kp": BAD_NUMBERS + past(0.0, 1e8),
                           "kv": BAD_NUMBERS + past(0.0, 1e5), "encoder_noise": BAD_NUMBERS + past(0.0, 1.0),
                           "clearance_reach": BAD_NUMBERS + past(1e-4, 10.0),
                           "command_latency": [NAN, -1, 1.5, 1001], "measurement_latency": [NAN, -1, 1.5, 1001]},
    "DepthCameraOptions": {"width": BAD_NUMBERS + past(1.0, 4096.0) + [10.5],
                           "height": BAD_NUMBERS + past(1.0, 4096.0) + [10.5],
                           "horizontal_fov": BAD_NUMBERS + past(1e-3, 3.1), "rate": BAD_NUMBERS + past(1e-3, 1e4),
                           "min_range": BAD_NUMBERS + past(0.0, 100.0), "max_range": BAD_NUMBERS + past(1e-3, 1e3),
                           "noise": BAD_NUMBERS + past(0.0, 1.0), "position": BAD_VECTOR3,
                           "rpy": BAD_VECTOR3 + [[0, 90, 0]], "look_at": BAD_VECTOR3 + [[2, 0, 1]]},
    "SelfFilterOptions": {"padding": BAD_NUMBERS + past(0.0, 1.0)},
}
# A camera that looks at its own position: each field valid, the whole not (Scenario.camera's setter
# validates it).
SETTER_BAD["Scenario"]["camera"] = [irk.DepthCameraOptions(position=[1, 1, 1], look_at=[1, 1, 1]), 3.0]

OPTIONS_OWNER = {  # an options class -> how a ControllerOptions (or a proximity) holding it is used
    "TaskOptions": "task", "JointBoundOptions": "bounds", "OtmmOptions": "otmm", "VpcmOptions": "vpcm", "QpSettings": "qp",
}


def settable(cls):
    return sorted(name for name, v in vars(cls).items() if isinstance(v, property) and v.fset is not None)


def constructible(cls):
    doc = (cls.__init__.__doc__ or "")
    return not doc.startswith("Initialize self.") and not hasattr(cls, "__members__")


def public_classes():
    return {name: c for name, c in vars(irk._irk).items() if inspect.isclass(c) and not name.startswith("_")
            and c is not irk.InputError}


def test_every_setter_and_constructor_has_a_row():
    rows = {(c, f) for c, fields in SETTER_BAD.items() for f in fields} | NO_BAD_VALUE
    fields = {(name, f) for name, c in public_classes().items() for f in settable(c)}
    assert fields - rows == set(), "setters without a row here"
    assert rows - fields == set(), "rows for setters the module does not have"
    made = {name for name, c in public_classes().items() if constructible(c)}
    statics = {f"{name}.{s}" for name, c in public_classes().items() for s, v in vars(c).items()
               if isinstance(v, staticmethod)}
    covered = set(CONSTRUCTOR_BAD) | CONSTRUCTORS_ELSEWHERE
    assert (made | statics) - covered == set(), "constructors without a row here"


def refused(model, cls_name, field, value):
    """Sets one bad value; returns how it was refused ('setter', 'use' or 'step'), or None."""
    obj = make_default(model, cls_name)
    try:
        if cls_name == "Scenario" and value == "settle_beyond_run":
            sim = obj.simulation
            other = make_default(model, "SimulationOptions")
            other.settle_time = 13.0
            value = other
            assert sim.settle_time == 0.0
        if cls_name == "Scenario" and value == "duplicate_names":
            value = two_discs("disc")
        setattr(obj, field, value)
    except (irk.InputError, TypeError):
        return "setter"
    return refused_on_use(model, cls_name, obj)


def make_default(model, cls_name):
    if cls_name == "Scenario":
        return irk.Scenario(model, circle(), initial_q=PLANAR_Q, duration=12.0)
    if cls_name == "SimulationOptions":
        return irk.Scenario(model, circle(), initial_q=PLANAR_Q, duration=12.0).simulation
    if cls_name == "Witness":
        return irk.Witness(link=3, normal_W=[1, 0, 0], distance=0.5)
    return getattr(irk, cls_name)()


def refused_on_use(model, cls_name, obj):
    try:
        if cls_name in OPTIONS_OWNER:
            irk.Controller(model, irk.ControllerOptions(**{OPTIONS_OWNER[cls_name]: obj}))
        elif cls_name == "ControllerOptions":
            irk.Controller(model, obj)
        elif cls_name == "BaselineOptions":
            irk.BaselineController(model, irk.BaselineKind.DAMPED_LEAST_SQUARES, baseline_options=obj)
        elif cls_name == "ProximityOptions":
            irk.Proximity(model, [irk.Obstacle.sphere("s", 0.1, irk.pose([5, 5, 5]))], obj)
        elif cls_name in ("TaskReference", "Witness"):
            ref, witnesses = (obj, []) if cls_name == "TaskReference" else (irk.TaskReference(), [obj])
            r = irk.Controller(model).step(np.array(PLANAR_Q), np.zeros(4), ref, witnesses)
            return "step" if r.status == irk.StepStatus.INVALID_INPUT else None
        elif cls_name in ("DepthCameraOptions", "SelfFilterOptions"):
            obj.validate()
        elif cls_name == "SimulationOptions":
            return None
        else:
            return None
    except irk.InputError:
        return "use"
    return None


@pytest.mark.parametrize("cls_name", sorted(SETTER_BAD))
def test_every_setter_refuses_its_bad_values(planar, cls_name):
    for field, values in SETTER_BAD[cls_name].items():
        for value in values:
            assert refused(planar, cls_name, field, value), f"{cls_name}.{field} = {value!r} was taken"


# constructor -> calls with one bad argument each; every one must raise InputError (or TypeError for
# a value of the wrong type, which pybind11 refuses before irk sees it).
CONSTRUCTOR_BAD = {
    # The options' keyword constructors set the fields through the setters above; an unknown field
    # or a value of the wrong type is refused here.
    **{name: [lambda m, n=name: getattr(irk, n)(no_such_field=1.0)] for name in [
        "BaselineOptions", "ControllerOptions", "JointBoundOptions", "OtmmOptions", "ProximityOptions", "QpSettings",
        "TaskOptions", "VpcmOptions", "MujocoPlantOptions", "DepthCameraOptions", "SelfFilterOptions"]},
    "MujocoPlant": [lambda m: irk.MujocoPlant(m, [], irk.MujocoPlantOptions()).reset(np.zeros(3), 0.001),
                    lambda m: irk.MujocoPlant(m, [], irk.MujocoPlantOptions(timestep=0.0007)).reset(np.zeros(4), 0.001)],
    "DepthCamera": [lambda m: irk.DepthCamera(irk.DepthCameraOptions(min_range=2.0, max_range=1.0)),
                    lambda m: irk.DepthCamera(irk.DepthCameraOptions(position=[1, 1, 1], look_at=[1, 1, 1])),
                    lambda m: irk.DepthCamera("x")],
    "BaselineController": [lambda m: irk.BaselineController(m, irk.BaselineKind.PSEUDOINVERSE, irk.ControllerOptions(dt=NAN))],
    "Controller": [lambda m: irk.Controller(m, irk.ControllerOptions(dt=-1.0)),
                   lambda m: irk.Controller(m, irk.ControllerOptions(weights=[1.0, NAN, 1.0, 1.0]))],
    "CircleTrajectory": [lambda m: circle(center=[NAN, 0, 0]), lambda m: circle(radius=NAN), lambda m: circle(radius=0.0),
                         lambda m: circle(radius=-1.0), lambda m: circle(period=INF), lambda m: circle(period=0.0),
                         lambda m: circle(normal=[0, 0, 0]), lambda m: circle(normal=[NAN, 0, 1]),
                         lambda m: circle(x_axis=[0, 0, 0]), lambda m: circle(x_axis=[0, 0, 1]),
                         lambda m: circle(start_angle=NAN), lambda m: circle(orientation=np.full((3, 3), NAN)),
                         lambda m: circle(orientation=2 * np.eye(3)), lambda m: circle(orientation=np.eye(4)),
                         lambda m: circle(duration=NAN), lambda m: circle(duration=0.0), lambda m: circle(center=[0, 0]),
                         *[lambda m, v=v: circle(radius=v) for v in past(1e-6, 1e3)],
                         *[lambda m, v=v: circle(period=v) for v in past(1e-3, 1e6)]],
    "WaypointTrajectory": [lambda m: irk.WaypointTrajectory([0, NAN], [np.eye(4)] * 2),
                           lambda m: irk.WaypointTrajectory([0, 1], [np.eye(4), np.full((4, 4), NAN)]),
                           lambda m: irk.WaypointTrajectory([0, 1, 1], [np.eye(4)] * 3),
                           lambda m: irk.WaypointTrajectory([1, 2], [np.eye(4)] * 2),
                           lambda m: irk.WaypointTrajectory([0], [np.eye(4)])],
    "TaskReference": [lambda m: irk.TaskReference(np.full((4, 4), NAN)), lambda m: irk.TaskReference(twist=[0] * 5)],
    "TaskAxes": [lambda m: irk.TaskAxes(""), lambda m: irk.TaskAxes("x,w")],
    "Witness": [lambda m: irk.Witness(normal_W=[0, 0]), lambda m: irk.Witness(nope=1)],
    "Kinematics": [lambda m: irk.Kinematics(None)],
    "Scenario": [lambda m: scenario(m, settle_time=NAN), lambda m: scenario(m, initial_q=[NAN] * 4),
                 lambda m: scenario(m, methods=["irk", "irk"]), lambda m: scenario(m, duration=-1.0),
                 lambda m: scenario(m, controller=irk.ControllerOptions(dt=NAN)),
                 lambda m: scenario(m, obstacles=two_discs("disc")),
                 lambda m: scenario(m, obstacles=[irk.Obstacle.sphere(f"s{k}", 0.01, irk.pose([10.0 + k, 10, 0]))
                                                  for k in range(1001)]),
                 lambda m: scenario(m, obstacles=[irk.Obstacle.sphere("in", 0.05, m.link_poses(PLANAR_Q)[3])])],
    "Scenario.load": [lambda m: irk.Scenario.load(PROJECT / "no/such.yaml")],
    "Obstacle.sphere": [lambda m, v=v: irk.Obstacle.sphere("s", v) for v in [NAN, INF, 0.0, -1.0, 1e4]],
    "Obstacle.box": [lambda m, v=v: irk.Obstacle.box("b", v) for v in [[NAN, 1, 1], [0, 1, 1], [-1, 1, 1], [1, 1]]],
    "Obstacle.cylinder": [lambda m, r=r, l=l: irk.Obstacle.cylinder("c", r, l)
                          for r, l in [(NAN, 1), (1, INF), (0, 1), (1, -1), (1, 1e9)]],
    "Obstacle.capsule": [lambda m, r=r, l=l: irk.Obstacle.capsule("c", r, l) for r, l in [(NAN, 1), (1, INF), (-1, 1), (1, 0)]],
    "Obstacle.point_cloud": [lambda m: irk.Obstacle.point_cloud("p", np.full((5, 3), NAN)),
                             lambda m: irk.Obstacle.point_cloud("p", np.zeros((5, 2))),
                             lambda m: irk.Obstacle.point_cloud("p", np.zeros((5, 3)), resolution=NAN),
                             lambda m: irk.Obstacle.point_cloud("p", np.zeros((5, 3)), resolution=0.0),
                             lambda m: irk.Obstacle.point_cloud("p", np.zeros((5, 3)), resolution=2.0)],
    "Obstacle.from_file": [lambda m: irk.Obstacle.from_file("f", PROJECT / "no/such.pcd")],
    "Motion.fixed": [lambda m, p=p: irk.Motion.fixed(p) for p in BAD_POSE],
    "Motion.constant_velocity": [lambda m: irk.Motion.constant_velocity(np.eye(4), [NAN, 0, 0]),
                                 lambda m: irk.Motion.constant_velocity(np.eye(4), [0, 0, 0], [0, INF, 0]),
                                 lambda m: irk.Motion.constant_velocity(np.full((4, 4), NAN), [0, 0, 0])],
    "Motion.waypoints": [lambda m: irk.Motion.waypoints([0, NAN], [np.eye(4)] * 2),
                         lambda m: irk.Motion.waypoints([0, 1], [np.eye(4), np.full((4, 4), INF)])],
    "OccupancyMap": [lambda m, v=v: irk.OccupancyMap(resolution=v) for v in [NAN, INF, 0.0, -1.0, 1e300] + past(1e-3, 1.0)],
    "OccupancyMap.load": [lambda m: irk.OccupancyMap.load(PROJECT / "no/such.bt")],
    "PointCloud": [lambda m: irk.PointCloud(np.zeros((4, 2))), lambda m: irk.PointCloud(np.zeros(3))],
    "Proximity": [lambda m: irk.Proximity(m, [], irk.ProximityOptions(query_distance=NAN)),
                  lambda m: irk.Proximity(m, [], irk.ProximityOptions(capsules_volume_ratio=NAN))],
    "RobotModel.from_urdf": [lambda m: irk.RobotModel.from_urdf(ROBOTS / "planar4/planar4.urdf", tip="tip",
                                                                acceleration_limits={"j1": NAN}),
                             lambda m: irk.RobotModel.from_urdf(ROBOTS / "planar4/planar4.urdf", tip="tip",
                                                                velocity_limits={"j1": -1.0}),
                             lambda m: irk.RobotModel.from_urdf(ROBOTS / "planar4/planar4.urdf", tip="tip",
                                                                jerk_limits={"j1": INF})],
    "RobotModel.from_urdf_string": [lambda m: irk.RobotModel.from_urdf_string(
        (ROBOTS / "planar4/planar4.urdf").read_text(), tip="tip", acceleration_limits={"j1": 0.0})],
}
# Constructors another file drives with bad values (irk.Mesh and Mesh.load: test_mesh_input.py),
# and a list type whose items are Witness (driven above through the step).
CONSTRUCTORS_ELSEWHERE = {"Mesh", "Mesh.load", "Obstacle.mesh", "WitnessList"}


@pytest.mark.parametrize("name", sorted(CONSTRUCTOR_BAD))
def test_every_constructor_refuses_its_bad_arguments(planar, name):
    for k, call in enumerate(CONSTRUCTOR_BAD[name]):
        with pytest.raises((irk.InputError, TypeError)) as caught:
            call(planar)
        assert str(caught.value), (name, k)


def test_a_nan_point_of_a_jacobian_raises_naming_it(irk7m):
    k = irk.Kinematics(irk7m)
    k.update(IRK7_Q)
    for call, name in [(lambda p: irk7m.frame_jacobian(IRK7_Q, 3, p), "offset"),
                       (lambda p: irk7m.point_jacobian(IRK7_Q, 3, p), "point"),
                       (lambda p: k.frame_jacobian(3, p), "offset"), (lambda p: k.point_jacobian(3, p), "point"),
                       (lambda p: k.point_jacobian_world(3, p), "point")]:
        for bad in ([NAN, 0, 0], [0, 0, -INF]):
            with pytest.raises(irk.InputError, match=f"^{name}: expected a finite point, got "):
                call(bad)


def test_wrong_sizes_are_input_errors_naming_the_field():
    w = irk.Witness()
    for field in ["p_link_W", "p_obstacle_W", "normal_W", "obstacle_velocity_W"]:
        with pytest.raises(irk.InputError, match=f"^{field}: expected an array of 3 numbers, got shape \\(2,\\)$"):
            setattr(w, field, [0.0, 1.0])
    with pytest.raises(irk.InputError, match=r"^TaskOptions.tip_offset: expected an array of 3 numbers"):
        irk.TaskOptions(tip_offset=[0.0] * 4)


def test_none_is_the_trajectory_s_duration_and_0_is_refused_as_the_file_refuses_it(planar, tmp_path):
    s = scenario(planar, duration=None, settle_time=0.0)
    assert s.simulation.duration is None  # the circle's own 12 s
    s.simulation.duration = 3.0
    assert s.simulation.duration == 3.0
    s.simulation.duration = None
    assert s.simulation.duration is None
    assert python_words(lambda: scenario(planar, duration=0.0, settle_time=0.0), "duration") == \
        file_words(tmp_path, "duration", 0.0) == "expected a value in [0.001, 3600], got 0"


def test_a_time_that_is_not_finite_is_refused_by_proximity(planar):
    moving = irk.Obstacle.sphere("s", 0.1, irk.Motion.constant_velocity(irk.pose([3.1, -0.65, 0]), [0.1, 0, 0]))
    p = irk.Proximity(planar, [moving], irk.ProximityOptions(query_distance=10.0))
    assert len(p.compute(PLANAR_Q, 1.0)) > 0
    for t in (NAN, INF, -INF):
        with pytest.raises(irk.InputError, match=r"^t: expected a finite time \(s\), got "):
            p.compute(PLANAR_Q, t)
