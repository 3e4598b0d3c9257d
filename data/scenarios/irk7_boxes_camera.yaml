# irk7_boxes in the physics and through a depth camera: MuJoCo simulates the arm under a position
# servo whose commands arrive 2 ms late (command_latency 2: two control cycles at dt = 1 ms), and
# the controller knows the two boxes (and the arm) only from a depth camera's frames, self-filtered
# and mapped into 2 cm voxels. The plain QP, DLS and the gradient baseline touch a box in the
# physics; irk makes no contact and keeps the clearance MuJoCo measures at or above d_S − B
# (README, "Physics in the loop", derives B; tests/camera_run_test.cpp checks it).
name: irk7_boxes_camera
description: irk7 pose waypoints between two boxes, in MuJoCo, seen through a depth camera
robot:
  urdf: ../../robots/irk7/irk7.urdf
  tip: irk7_tool0
  joint_limits: ../../robots/irk7/joint_limits.yaml
  initial_q: [0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1]
task:
  axes: [x, y, z, rx, ry, rz]
  position_gain: 10
  trajectory:
    type: waypoints
    points:
      - {time: 0, position: [-0.638, -0.322, 0.590], rpy: [0.186, -1.192, 0.451]}
      - {time: 2, position: [-0.55, -0.10, 0.55], rpy: [0.186, -1.192, 0.9]}
      - {time: 4, position: [-0.60, 0.15, 0.62], rpy: [0.0, -1.3, 1.2]}
obstacles:
  - {name: left_box, shape: box, size: [0.2, 0.1, 0.5], pose: {position: [-0.5, -0.52, 0.3]}}
  - {name: right_box, shape: box, size: [0.2, 0.1, 0.4], pose: {position: [-0.5, 0.35, 0.35], rpy: [0, 0, 0.3]}}
controller:
  dt: 0.001
  duration: 4
  settle_time: 0.5
  safety_distance: 0.05
  sigma1: 0.05
  sigma2: 0.1
plant:
  kind: mujoco
  actuation: position
  command_latency: 2        # control cycles: 2 ms at controller.dt = 1 ms
perception: camera
camera:
  position: [-1.5, -0.05, 0.9]  # in front of the arm, between the boxes, seeing their inner faces
  look_at: [-0.5, -0.05, 0.4]
  width: 160
  height: 120
  horizontal_fov: 1.0472
  rate: 30
  max_range: 3
  noise: 0.002              # m, σ along each ray
  resolution: 0.02
self_filter: {padding: 0.015}
methods: [irk, irk_plain, dls, gpm_obstacle]
