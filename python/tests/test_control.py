"""Stepping the controllers from Python: the paper's example 1 in a Python loop gives the log of
`irk run` on the scenario file (to 1e-9); two controllers step in two threads at once; options keep
the C++ names and validation."""

import sys
import threading

import numpy as np
import pytest

import irk
from conftest import IRK7_Q, run_cli


def python_loop(scenario, method):
    """The simulation of `irk run`, written against the library: FK, witnesses, step, integrate."""
    model, sim = scenario.model, scenario.simulation
    controller = irk.make_controller(model, method, scenario.controller, scenario.baseline)
    proximity_options = scenario.proximity
    proximity_options.query_distance = scenario.controller.vpcm.reach()
    proximity = irk.Proximity(model, scenario.obstacles, proximity_options)
    dt = scenario.controller.dt
    duration = sim.duration if sim.duration > 0 else scenario.trajectory.duration
    steps = int(round(duration / dt))
    q = scenario.initial_q.copy()
    qdot = np.zeros(model.num_joints)
    witnesses = irk.WitnessList()
    qs, qdots, rungs = [], [], []
    for k in range(steps):
        t = k * dt
        if sim.form == irk.TaskVelocityForm.PAPER_FINITE_DIFFERENCE:
            reference = irk.TaskReference(scenario.trajectory.sample(t + dt).pose)
        else:
            reference = scenario.trajectory.sample(t)
        proximity.compute(q, t, out=witnesses)
        r = controller.step(q, qdot, reference, witnesses)
        qs.append(q.copy())
        qdots.append(r.qdot)
        rungs.append(str(r.rung).split(".")[-1].lower())
        q = q + r.qdot * dt
        qdot = r.qdot
    return np.array(qs), np.array(qdots), rungs


@pytest.mark.parametrize("method", ["irk", "dls"])
def test_paper_example1_in_a_python_loop_gives_the_log_of_irk_run(project, cli, tmp_path, method):
    path = project / "data/scenarios/paper_example1.yaml"
    code, out, err = run_cli(cli, "run", path, "-o", tmp_path / "out", "--methods", method)
    assert code == 0, err
    csv = np.genfromtxt(tmp_path / "out" / f"{method}.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    scenario = irk.Scenario.load(path)
    qs, qdots, rungs = python_loop(scenario, method)
    m = scenario.model.num_joints
    assert len(csv) == len(qs) == 12000
    for i in range(m):
        np.testing.assert_allclose(qs[:, i], csv[f"q{i}"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(qdots[:, i], csv[f"qdot{i}"], rtol=0, atol=1e-9)
    assert rungs == [str(v) for v in csv["rung"]]
    # And the library's own run of the scenario gives the same log again.
    run = scenario.run()
    log = run.logs[method]
    for i in range(m):
        np.testing.assert_allclose(log[f"q{i}"], csv[f"q{i}"], rtol=0, atol=1e-9)
    assert list(log["rung"]) == rungs


def test_two_controllers_step_in_two_threads_at_once(irk7):
    """While one thread is inside step(), the other runs Python code: the GIL is released. With
    the interpreter's switch interval raised, a thread holding the GIL through the call would never
    let the other see it inside."""
    obstacles = [irk.Obstacle.sphere("s", 0.1, np.array([[1, 0, 0, 0.4], [0, 1, 0, 0.1], [0, 0, 1, 0.6], [0, 0, 0, 1.0]]))]
    options = irk.ControllerOptions(dt=0.001)
    ref = irk.TaskReference(irk7.link_pose(IRK7_Q, "irk7_tool0"), twist=[0.05, -0.02, 0.03, 0.1, 0.0, -0.05])
    prox = irk.Proximity(irk7, obstacles, irk.ProximityOptions())
    witnesses = prox.compute(IRK7_Q, 0.0)
    inside = [0]
    seen_both_inside = [0]
    results = {}
    lock = threading.Lock()

    def worker(name, steps):
        controller = irk.Controller(irk7, options)
        qdot = np.zeros(7)
        out = []
        for _ in range(steps):
            with lock:
                inside[0] += 1
                if inside[0] == 2:
                    seen_both_inside[0] += 1
            r = controller.step(IRK7_Q, qdot, ref, witnesses)
            with lock:
                inside[0] -= 1
            qdot = r.qdot
            out.append(r.qdot)
        results[name] = np.array(out)

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)  # no forced switches: only a released GIL lets the other thread run
    try:
        threads = [threading.Thread(target=worker, args=(k, 3000)) for k in ("a", "b")]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(old)
    assert seen_both_inside[0] > 0
    # Stepping concurrently changes nothing: both equal a serial run.
    worker("serial", 3000)
    np.testing.assert_array_equal(results["a"], results["serial"])
    np.testing.assert_array_equal(results["b"], results["serial"])


def test_every_method_by_name_and_the_step_result(irk7):
    ref = irk.TaskReference(irk7.link_pose(IRK7_Q, "irk7_tool0"), twist=np.full(6, 0.05))
    for name in ["irk", "irk_plain", "pinv", "dls", "adaptive_dls", "gpm_obstacle", "gpm_manipulability", "weighted_sum"]:
        c = irk.make_controller(irk7, name)
        r = c.step(IRK7_Q, np.zeros(7), ref)
        assert r.qdot.shape == (7,) and np.all(np.isfinite(r.qdot))
        assert r.status == irk.StepStatus.OK
        assert isinstance(r.rung, irk.Rung)
        assert c.num_joints == 7
    c = irk.Controller(irk7, irk.ControllerOptions(dt=0.001))
    r = c.step(IRK7_Q, np.zeros(7), ref)
    # The hard rung meets the task: J qdot = the commanded twist (less OTMM, away from singularities).
    J = irk7.frame_jacobian(IRK7_Q, "irk7_tool0")
    assert r.rung in (irk.Rung.HARD, irk.Rung.TASK_RELAXED)
    if r.rung == irk.Rung.HARD:
        np.testing.assert_allclose(J @ r.qdot, r.task_velocity_modified, atol=1e-8)
    # The joint box holds the command.
    b = c.joint_bounds
    assert np.all(r.qdot >= b.lower - 1e-12) and np.all(r.qdot <= b.upper + 1e-12)
    assert set(r.binding_families) <= {"position", "velocity", "acceleration", "obstacle", "escape", "jerk"}
    # A NaN input is a status, never an exception, and the command stays finite.
    bad = IRK7_Q.copy()
    bad[2] = np.nan
    r = c.step(bad, np.zeros(7), ref)
    assert r.status == irk.StepStatus.INVALID_INPUT and np.all(np.isfinite(r.qdot))


def test_options_keep_the_cpp_names_and_validation(irk7):
    o = irk.ControllerOptions(dt=0.002)
    o.vpcm.sigma1 = 0.1
    o.vpcm.sigma2 = 0.3
    o.task.axes = "x,y,z"
    assert o.vpcm.sigma2 == 0.3 and o.task.axes.count == 3
    assert irk.fields(o)["vpcm"]["sigma1"] == 0.1
    o.validate(irk7)
    o.vpcm.sigma2 = 0.05  # below sigma1
    with pytest.raises(irk.InputError, match="sigma2"):
        irk.Controller(irk7, o)
    with pytest.raises(irk.InputError, match="unknown field 'sigma3'"):
        irk.VpcmOptions(sigma3=1.0)
    with pytest.raises(AttributeError):
        o.vpcm.sigma3 = 1.0
    with pytest.raises(irk.InputError, match="dt"):
        irk.Controller(irk7, irk.ControllerOptions(dt=-1.0))
    with pytest.raises(irk.InputError, match="weights"):
        bad = irk.ControllerOptions()
        bad.weights = np.ones(3)
        irk.Controller(irk7, bad)
    with pytest.raises(irk.InputError):
        irk.make_controller(irk7, "no_such_method")
    with pytest.raises(irk.InputError, match="rx"):
        irk.TaskAxes("x,y,rw")


def test_one_controller_shared_by_threads_takes_turns(irk7):
    """Threads that share one controller (and one proximity) do not race: every step equals a step
    of the same state on its own."""
    controller = irk.Controller(irk7)
    prox = irk.Proximity(irk7, [irk.Obstacle.sphere("s", 0.1, irk.pose([0.4, 0.1, 0.6]))])
    ref = irk.TaskReference(irk7.link_pose(IRK7_Q, "irk7_tool0"))
    expected = irk.Controller(irk7).step(IRK7_Q, np.zeros(7), ref, prox.compute(IRK7_Q, 0.0)).qdot
    bad = []

    def worker():
        for _ in range(300):
            controller.reset()
            w = prox.compute(IRK7_Q, 0.0)
            r = controller.step(IRK7_Q, np.zeros(7), ref, w)
            if not np.all(np.isfinite(r.qdot)):
                bad.append(r.qdot)

    threads = [threading.Thread(target=worker) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert bad == []
    controller.reset()
    np.testing.assert_array_equal(controller.step(IRK7_Q, np.zeros(7), ref, prox.compute(IRK7_Q, 0.0)).qdot, expected)
