"""The depth camera from Python: irk.DepthCameraOptions and irk.SelfFilterOptions say what the
scenario file says for the same bad value (one C++ check), and a camera scenario run from Python
knows the world through the camera (its perception object) in MuJoCo's physics."""

import numpy as np
import pytest

import irk
from conftest import PROJECT
from test_door_validation import python_words


def test_the_camera_options_are_checked_as_the_file_checks_them():
    assert python_words(lambda: irk.DepthCameraOptions(width=10.5), "DepthCameraOptions.width") == \
        "expected a whole number, got 10.5"
    assert python_words(lambda: irk.DepthCameraOptions(horizontal_fov=60), "DepthCameraOptions.horizontal_fov") == \
        "expected a value in [0.001, 3.1], got 60"
    at_itself = irk.DepthCameraOptions(position=[1, 1, 1], look_at=[1, 1, 1])
    words = python_words(at_itself.validate, "DepthCameraOptions.look_at")
    assert words == "(1, 1, 1) is the camera's own position, which gives no direction to look in"
    backwards = irk.DepthCameraOptions(min_range=2.0, max_range=1.0)
    assert python_words(backwards.validate, "DepthCameraOptions.max_range") == \
        "expected more than min_range (2 m), got 1"
    assert python_words(lambda: irk.SelfFilterOptions(padding=2), "SelfFilterOptions.padding") == \
        "expected a value in [0, 1], got 2"


def test_a_camera_scenario_runs_through_the_camera_from_python():
    s = irk.Scenario.load(PROJECT / "data/scenarios/irk7_boxes_camera.yaml")
    assert s.perception == "camera"
    assert s.camera.width == 160 and s.self_filter.padding == pytest.approx(0.015)
    with pytest.raises(irk.InputError, match="DepthCameraOptions.look_at"):
        s.camera = irk.DepthCameraOptions(position=[0, 0, 1], look_at=[0, 0, 1])
    s.methods = ["irk"]
    s.simulation.settle_time = 0.0
    s.simulation.duration = 0.1
    s.self_filter = None
    summary = s.run().summary
    perception = summary["methods"]["irk"]["perception"]
    assert perception["frames"] == 3  # at 0, 1/30 and 2/30 s
    assert perception["points_removed_by_self_filter_per_frame"] is None
    assert summary["perception"]["self_filter"] is None
    assert "physics" in summary["methods"]["irk"]


def test_a_python_loop_steps_the_plant_and_reads_the_cameras_points(irk7):
    # The camera looks at the arm from the side: its points lie on the arm's links (within the
    # noise-free ray's rounding), and after a step the points follow the arm's new pose.
    plant = irk.MujocoPlant(irk7)
    q0 = np.array([0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1])
    plant.reset(q0, 0.001)
    camera = irk.DepthCamera(irk.DepthCameraOptions(position=[2.0, 0.0, 0.6], look_at=[0.0, 0.0, 0.4],
                                                    width=40, height=30))
    points = camera.capture(plant, 0.0)
    assert points.ndim == 2 and points.shape[1] == 3 and 0 < points.shape[0] <= 40 * 30
    assert np.all(np.isfinite(points))
    distances = np.linalg.norm(points - np.array([2.0, 0.0, 0.6]), axis=1)
    assert np.all(distances >= camera.options.min_range) and np.all(distances <= camera.options.max_range)
    for _ in range(200):
        plant.step(np.array([1.0, 0, 0, 0, 0, 0, 0]))
    moved = camera.capture(plant, 0.2)
    assert moved.shape != points.shape or not np.allclose(moved, points)
    with pytest.raises(irk.InputError, match="DepthCameraOptions.width"):
        irk.DepthCamera(irk.DepthCameraOptions(width=0))
