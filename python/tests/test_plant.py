"""irk.MujocoPlant: the arm as MuJoCo simulates it, stepped from a Python loop."""
import threading

import numpy as np
import pytest

import irk


Q0 = np.array([0.0, -0.6, 0.0, 1.4, 0.0, 0.0, 0.0])


def test_a_constant_command_moves_the_physics_arm_by_its_integral(irk7):
    model = irk7
    plant = irk.MujocoPlant(model)
    q0 = np.array([0.0, -0.6, 0.0, 1.4, 0.0, 0.0, 0.0])
    plant.reset(q0, 0.001)
    command = np.full(7, 0.2)
    for k in range(500):
        plant.step(command, k * 0.001)
    np.testing.assert_allclose(plant.q, q0 + 0.1, atol=0.01)
    assert plant.metrics.steps == 500
    assert plant.contacts == 0


def test_a_sphere_on_the_arm_is_a_contact(irk7):
    model = irk7
    q0 = Q0
    plant = irk.MujocoPlant(model, [irk.Obstacle.sphere("ball", 0.05, model.link_pose(q0, model.tip_link))])
    plant.reset(q0, 0.001)
    plant.step(np.zeros(7))
    assert plant.contacts > 0
    assert plant.metrics.max_penetration > 0


def test_options_are_checked_at_assignment_in_the_words_of_the_file():
    o = irk.MujocoPlantOptions()
    with pytest.raises(irk.InputError, match=r"MujocoPlantOptions.kp: expected a value in \[0, 1e\+08\], got -1"):
        o.kp = -1
    with pytest.raises(irk.InputError, match="expected velocity, position or torque, got 'fast'"):
        o.actuation = "fast"
    with pytest.raises(irk.InputError, match="MujocoPlantOptions.command_latency"):
        o.command_latency = 5000


def test_two_threads_step_their_own_plants_at_once(irk7):
    model = irk7
    plants = [irk.MujocoPlant(model) for _ in range(2)]
    q0 = np.array([0.0, -0.6, 0.0, 1.4, 0.0, 0.0, 0.0])

    def run(p):
        p.reset(q0, 0.001)
        for _ in range(200):
            p.step(np.full(7, 0.1))

    threads = [threading.Thread(target=run, args=(p,)) for p in plants]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    np.testing.assert_allclose(plants[0].physics_q, plants[1].physics_q)


def test_run_scenario_honours_the_plant_section(project, tmp_path):
    text = (project / "data/scenarios/irk7_boxes.yaml").read_text()
    text = text.replace("../../robots", str(project / "robots"))
    text = text.replace("methods: [irk, irk_plain, gpm_obstacle]", "methods: [irk, irk_plain]\nplant: {kind: mujoco}")
    path = tmp_path / "s.yaml"
    path.write_text(text)
    summary = irk.run_scenario(path).summary
    assert summary["methods"]["irk"]["physics"]["contacts"] == 0
    assert summary["methods"]["irk_plain"]["physics"]["contact_steps"] > 0
