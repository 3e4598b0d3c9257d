"""Bad input from Python: every error the C++ library raises is an irk.InputError (a ValueError)
with exactly the text the irk tool prints; wrong shapes and dtypes name the argument and the size
expected; nothing crashes the interpreter."""

import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import irk
from conftest import IRK7_Q, run_cli


def cli_error(cli, *args):
    code, out, err = run_cli(cli, *args)
    assert code == 2, (out, err)
    assert err.startswith("irk: error: ") and err.count("\n") == 1, err
    return err[len("irk: error: "):].rstrip("\n")


def scenario_text(project, body):
    base = (project / "data/scenarios/paper_example1.yaml").read_text()
    return base.replace("../../robots/", str(project / "robots") + "/") + body


def make_bad_scenarios(project, tmp_path):
    good = scenario_text(project, "")
    cases = {
        "unknown_key": good + "extra_key: 1\n",
        "duplicate_key": good + "name: twice\n",
        "nan": good.replace("sigma1: 0.2", "sigma1: .nan"),
        "wrong_type": good.replace("radius: 0.6", "radius: [1, 2]"),
        "contradicting": good.replace("sigma2: 0.4", "sigma2: 0.1"),
        "bad_method": good.replace("methods: [irk, irk_plain, dls, weighted_sum]", "methods: [irk, nope]"),
        "missing_urdf": good.replace(str(project / "robots") + "/planar4/planar4.urdf", "/nonexistent/robot.urdf"),
        "not_yaml": "robot: [unclosed\n",
        "empty": "",
        "bytes": None,
    }
    paths = {}
    for name, text in cases.items():
        path = tmp_path / f"{name}.yaml"
        if text is None:
            path.write_bytes(b"\xff\xfe\x00bad\x00")
        else:
            path.write_text(text)
        paths[name] = path
    return paths


def test_scenario_errors_carry_the_cli_text(project, cli, tmp_path):
    for name, path in make_bad_scenarios(project, tmp_path).items():
        expected = cli_error(cli, "run", path, "-o", tmp_path / f"out_{name}")
        with pytest.raises(irk.InputError) as caught:
            irk.run_scenario(path)
        assert str(caught.value) == expected, name
        assert isinstance(caught.value, ValueError)


def test_model_and_cloud_errors_carry_the_cli_text(project, cli, tmp_path):
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>")
    mesh = tmp_path / "mesh.urdf"
    text = (project / "robots/planar4/planar4.urdf").read_text()
    at = text.index("<collision>")
    mesh.write_text(text[:at] + text[at:].replace('<cylinder radius="0.02" length="1"/>', "<mesh filename='missing.stl'/>", 1))
    for path in (broken, tmp_path / "absent.urdf", mesh):
        expected = cli_error(cli, "inspect", path)
        with pytest.raises(irk.InputError) as caught:
            irk.RobotModel.from_urdf(path)
        assert str(caught.value) == expected
    with pytest.raises(irk.InputError) as caught:
        irk.RobotModel.from_urdf(project / "robots/irk7/irk7.urdf", tip="no_such_link")
    assert str(caught.value) == cli_error(cli, "inspect", project / "robots/irk7/irk7.urdf", "--tip", "no_such_link")
    bad_pcd = tmp_path / "bad.pcd"
    bad_pcd.write_text("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA ascii\n1 2 3\n")
    with pytest.raises(irk.InputError, match="bad.pcd"):
        irk.read_point_cloud(bad_pcd)
    with pytest.raises(irk.InputError, match="extension"):
        irk.read_point_cloud(tmp_path / "cloud.las")


def test_wrong_shapes_and_dtypes_name_the_argument(irk7):
    c = irk.Controller(irk7)
    ref = irk.TaskReference(irk7.link_pose(IRK7_Q, -1))
    cases = [
        (lambda: c.step(np.zeros(6), np.zeros(7), ref), "q: expected an array of 7 numbers, got shape (6,)"),
        (lambda: c.step(IRK7_Q, np.zeros((7, 1)), ref), "qdot_prev: expected an array of 7 numbers, got shape (7, 1)"),
        (lambda: c.step(IRK7_Q.astype(complex), np.zeros(7), ref), "q: expected an array of real numbers (float64), got dtype complex128"),
        (lambda: c.step(np.array(["a"] * 7), np.zeros(7), ref), "q: expected an array of real numbers"),
        (lambda: c.step(None, np.zeros(7), ref), "q: expected an array of real numbers"),
        (lambda: irk7.link_pose(IRK7_Q, 99), "link: expected a link index in [-9, 9), got 99"),
        (lambda: irk7.link_pose(IRK7_Q, "nope"), "nope"),
        (lambda: irk7.link_pose(IRK7_Q, 1.5), "link: expected a link name or index, got float"),
        (lambda: irk.TaskReference(np.eye(3)), "pose: expected an array of shape (4, 4), got shape (3, 3)"),
        (lambda: irk.TaskReference(np.diag([1.0, 2.0, 1.0, 1.0])), "pose: the rotation"),
        (lambda: irk.TaskReference(np.full((4, 4), np.nan)), "pose: expected finite numbers"),
        (lambda: irk.TaskReference(twist=[1, 2]), "twist: expected an array of 6 numbers, got shape (2,)"),
        (lambda: irk.Obstacle.sphere("s", -1.0), "s"),
        (lambda: irk.Obstacle.sphere("s", math.nan), "s"),
        (lambda: irk.Motion.waypoints([0, 0], [np.eye(4), np.eye(4)]), "increase"),
        (lambda: irk.Obstacle.point_cloud("p", np.zeros((5, 2))), "cloud: expected an array of shape (N, 3), got shape (5, 2)"),
        (lambda: irk.Mesh(np.zeros((3, 3)), np.array([[0, 1, 5]])), "triangles[0]: expected vertex indices in [0, 3), got 5"),
        (lambda: irk.RobotModel.from_urdf("x.urdf", acceleration_limits={"j": "fast"}), "acceleration_limits['j']: expected a number"),
        (lambda: irk.OccupancyMap(resolution=0.0), "resolution"),
        (lambda: irk.Kinematics(irk7).link_pose(0), "update(q) first"),
        (lambda: irk.CircleTrajectory([0, 0, 0], 0.1, 1.0).sample(float("nan")), "t: expected a finite time, got nan"),
        (lambda: irk.WaypointTrajectory([0, 1], [np.eye(4)]), "2 times and 1 poses"),
    ]
    for call, text in cases:
        with pytest.raises(irk.InputError) as caught:
            call()
        assert text in str(caught.value), (text, str(caught.value))
    # A witness naming a link the model does not have is refused by the step, not a crash.
    w = irk.Witness(link=42, distance=0.01, p_link_W=np.zeros(3), p_obstacle_W=np.ones(3))
    r = c.step(IRK7_Q, np.zeros(7), ref, [w])
    assert (r.status, r.invalid_input, r.invalid_index) == (irk.StepStatus.INVALID_INPUT, irk.StepInput.WITNESS_LINK, 0)


def test_nothing_crashes_the_interpreter(project):
    """The calls most likely to crash a binding, in a child interpreter: it must end normally."""
    code = f"""
import numpy as np, irk
m = irk.RobotModel.from_urdf({str(project / 'robots/irk7/irk7.urdf')!r}, tip='irk7_tool0')
c = irk.Controller(m)
del m          # the controller keeps its model alive
import gc; gc.collect()
r = c.step(np.zeros(7), np.zeros(7), irk.TaskReference())
q = r.qdot
del c, r; gc.collect()
print(q.sum() * 0)
s = irk.Scenario.load({str(project / 'data/scenarios/paper_example1.yaml')!r})
model = s.model
del s; gc.collect()
print(model.num_joints)
for bad in (np.zeros(0), np.zeros((0, 3)), np.zeros(10**6), np.full(7, np.inf), [1e308] * 7):
    try:
        irk.Controller(model).step(bad, np.zeros(4), irk.TaskReference())
    except irk.InputError:
        pass
w = irk.WitnessList([irk.Witness(link=-5)])
try:
    irk.Controller(model).step(np.zeros(4), np.zeros(4), irk.TaskReference(), w)
except irk.InputError:
    pass
print('done')
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["0.0", "4", "done"]
