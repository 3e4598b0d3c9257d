# The project's 7-joint arm draws a horizontal circle while a sphere crosses its workspace: the
# plain QP and DLS run into the sphere, irk keeps d_S = 5 cm and lets the task give way meanwhile.
name: irk7_moving_sphere
description: irk7 circle with a sphere moving across the path
robot:
  urdf: ../../robots/irk7/irk7.urdf
  tip: irk7_tool0
  joint_limits: ../../robots/irk7/joint_limits.yaml
  initial_q: [0.279547, -0.522095, 0.192923, 1.570280, -0.329540, 0.863955, 0.1]  # the tip on the circle's first point
task:
  axes: [x, y, z, rx, ry, rz]
  position_gain: 10
  trajectory:
    type: circle
    center: [-0.7, -0.3, 0.57]
    radius: 0.1
    period: 6
    start_angle: 0
obstacles:
  - name: ball
    shape: sphere
    radius: 0.08
    pose: {position: [0.2, -0.22, 0.7]}
    motion: {type: constant_velocity, linear: [-0.15, 0, 0]}
  - name: table
    shape: box
    size: [1.2, 1.2, 0.04]
    pose: {position: [-0.4, 0, 0.0]}
controller:
  dt: 0.001
  duration: 6
  settle_time: 1
  safety_distance: 0.05
  sigma1: 0.1
  sigma2: 0.2
  smoothing: velocity_damper
methods: [irk, irk_plain, dls]
