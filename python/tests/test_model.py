"""RobotModel and kinematics from Python: equal to the C++ library's on the real robots (to 1e-12),
Jacobians equal to finite differences of the poses, joints and links as Python values."""

import json
import subprocess

import numpy as np
import pytest

import irk

REAL_ROBOTS = [
    ("panda/panda.urdf", "panda_hand_tcp"),
    ("ur5/ur5_robot.urdf", "tool0"),
    ("kinova_jaco2_j2s7s300/j2s7s300_arm.urdf", "j2s7s300_link_7"),
]


def sample_q(model, seed):
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(model.lower_position_limits), model.lower_position_limits, -np.pi)
    hi = np.where(np.isfinite(model.upper_position_limits), model.upper_position_limits, np.pi)
    return lo + (hi - lo) * rng.uniform(0.05, 0.95, model.num_joints)


@pytest.mark.parametrize("urdf,tip", REAL_ROBOTS)
def test_poses_and_jacobians_equal_the_cpp_library_on_real_robots(shared, reference_program, urdf, tip):
    model = irk.RobotModel.from_urdf(shared / "robots" / urdf, tip=tip)
    for seed in range(3):
        q = sample_q(model, seed)
        text = subprocess.run([reference_program, str(shared / "robots" / urdf), tip,
                               ",".join(repr(float(v)) for v in q)], capture_output=True, text=True, check=True).stdout
        reference = json.loads(text)
        assert set(reference) == set(model.link_names)
        poses = model.link_poses(q)
        kin = irk.Kinematics(model)
        kin.update(q)
        for index, name in enumerate(model.link_names):
            np.testing.assert_allclose(poses[index], reference[name]["pose"], rtol=0, atol=1e-12)
            np.testing.assert_allclose(model.link_pose(q, name), reference[name]["pose"], rtol=0, atol=1e-12)
            np.testing.assert_allclose(model.frame_jacobian(q, name), reference[name]["jacobian"], rtol=0, atol=1e-12)
            np.testing.assert_allclose(kin.frame_jacobian(index), reference[name]["jacobian"], rtol=0, atol=1e-12)


@pytest.mark.parametrize("urdf,tip", REAL_ROBOTS)
def test_jacobian_is_the_derivative_of_the_pose(shared, urdf, tip):
    model = irk.RobotModel.from_urdf(shared / "robots" / urdf, tip=tip)
    q = sample_q(model, 7)
    offset = np.array([0.01, -0.02, 0.05])
    J = model.frame_jacobian(q, tip, offset)
    Jp = model.point_jacobian(q, tip, offset)
    np.testing.assert_allclose(J[:3], Jp, atol=1e-14)
    h = 1e-6
    for i in range(model.num_joints):
        dq = np.zeros(model.num_joints)
        dq[i] = h
        Xp, Xm = model.link_pose(q + dq, tip), model.link_pose(q - dq, tip)
        p = lambda X: X[:3, :3] @ offset + X[:3, 3]
        np.testing.assert_allclose((p(Xp) - p(Xm)) / (2 * h), J[:3, i], atol=1e-8)
        dR = (Xp[:3, :3] - Xm[:3, :3]) / (2 * h) @ model.link_pose(q, tip)[:3, :3].T
        omega = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
        np.testing.assert_allclose(omega, J[3:, i], atol=1e-8)


def test_joints_links_and_limits_are_python_values(shared, project):
    limits = {"panda_joint1": 15.0, "panda_joint4": 12.5}
    model = irk.RobotModel.from_urdf(shared / "robots/panda/panda.urdf", tip="panda_hand_tcp",
                                     acceleration_limits=limits, jerk_limits={"panda_joint1": 7500.0})
    assert model.num_joints == 7
    assert model.joint_names[0] == "panda_joint1"
    j1 = model.joints[0]
    assert j1.type == irk.JointType.REVOLUTE
    assert j1.limits.acceleration == 15.0 and j1.limits.jerk == 7500.0
    assert np.isinf(model.joints[1].limits.acceleration)
    assert model.acceleration_limits[3] == 12.5
    assert j1.X_parent_joint.shape == (4, 4)
    link = model.links[model.link_index("panda_link1")]
    assert link.collisions and link.collisions[0].type == irk.GeometryType.MESH
    assert link.collisions[0].mesh_path.endswith(".stl")
    assert model.links[model.tip_link].name == "panda_hand_tcp"
    # A joint_limits.yaml adds its limits as scenario files do.
    m2 = irk.RobotModel.from_urdf(shared / "robots/panda/panda.urdf", tip="panda_hand_tcp",
                                  joint_limits=project / "data/limits/panda_joint_limits.yaml")
    assert np.all(np.isfinite(m2.acceleration_limits)) and np.all(np.isfinite(m2.jerk_limits))


def test_model_from_string_and_neutral_configuration(project):
    xml = (project / "robots/planar4/planar4.urdf").read_text()
    model = irk.RobotModel.from_urdf_string(xml, tip="tip", source_name="mine.urdf",
                                            mesh_base_dir=project / "robots/planar4")
    assert model.source == "mine.urdf" and model.num_joints == 4
    q = model.neutral_configuration()
    assert q.shape == (4,) and model.joints_outside_limits(q) == []
    assert model.joints_outside_limits(q + 100.0) != []


def test_a_setup_assistant_joint_limits_file_warns_what_irk_does_not_apply(project, tmp_path):
    limits = tmp_path / "joint_limits.yaml"
    limits.write_text("default_velocity_scaling_factor: 0.1\njoint_limits:\n  joint1:\n"
                      "    has_velocity_limits: true\n    max_velocity: 0.5\n    has_acceleration_limits: false\n"
                      "    max_acceleration: 0\n")
    with pytest.warns(UserWarning, match=r"default_velocity_scaling_factor \(line 1\): 0.1 is not applied"):
        model = irk.RobotModel.from_urdf(project / "robots/planar4/planar4.urdf", tip="tip", joint_limits=limits)
    assert model.joints[0].limits.velocity == 0.5
