"""irk from Python: the Panda follows a 10 cm circle while a ball crosses its path, in your own loop.
The real robot and its meshes come from ../shared/robots (or IRK_SHARED_DIR). examples/cpp/follow_circle.cpp
is the same loop in C++."""
import os, pathlib
import numpy as np
import irk

root = pathlib.Path(__file__).resolve().parents[2]
panda = pathlib.Path(os.environ.get("IRK_SHARED_DIR", root.parent / "shared")) / "robots/panda"
model = irk.RobotModel.from_urdf(panda / "panda.urdf", tip="panda_hand_tcp", joint_limits=root / "data/limits/panda_joint_limits.yaml")
q = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])          # the Panda's "ready" pose
start = model.link_pose(q, "panda_hand_tcp")
circle = irk.CircleTrajectory(start[:3, 3] - [0, 0.1, 0], 0.1, 4.0, x_axis=[0, 1, 0], orientation=start[:3, :3])
ball = irk.Obstacle.sphere("ball", 0.05, irk.Motion.constant_velocity(irk.pose([0.45, 0.5, 0.45]), [0, -0.15, 0]))
options = irk.ControllerOptions(dt=0.001)
options.vpcm.safety_distance, options.vpcm.sigma1, options.vpcm.sigma2 = 0.05, 0.05, 0.1
controller = irk.Controller(model, options)
proximity = irk.Proximity(model, [ball], irk.ProximityOptions(      # the ball and the arm's own links
    query_distance=options.vpcm.reach(), disabled_pairs=irk.read_srdf_disabled_pairs(panda / "srdf/panda.srdf")))
qdot, witnesses, errors, clearance, rungs = np.zeros(7), irk.WitnessList(), [], np.inf, {}
for k in range(8000):                                               # 8 s at 1 kHz
    t = k * options.dt
    proximity.compute(q, t, out=witnesses)                           # witnesses at q and t
    result = controller.step(q, qdot, circle.sample(t), witnesses)
    errors.append(result.position_error)
    clearance = min(clearance, result.min_distance)
    rungs[result.rung.name] = rungs.get(result.rung.name, 0) + 1
    qdot = result.qdot
    q = q + qdot * options.dt                                       # a perfect velocity-controlled robot
print(f"tracking error: rms {np.sqrt(np.mean(np.square(errors))) * 1000:.2f} mm, max {max(errors) * 1000:.2f} mm")
print(f"closest approach to the ball: {clearance * 1000:.1f} mm (safety distance {options.vpcm.safety_distance * 1000:.0f} mm)")
print("steps per rung:", rungs)
