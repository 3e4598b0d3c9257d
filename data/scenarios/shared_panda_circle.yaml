# A real robot from ../shared/robots: its tool draws a circle of 8 cm while a sphere passes by.
# Needs the shared folder beside the repository (the tests skip this file without it).
name: shared_panda_circle
description: panda from ../shared, circle, passing sphere
robot:
  urdf: ../../../shared/robots/panda/panda.urdf
  tip: panda_hand_tcp
  joint_limits: ../limits/panda_joint_limits.yaml
  initial_q: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
task:
  axes: [x, y, z, rx, ry, rz]
  position_gain: 10
  trajectory: {type: circle, center: [0.227, 0.0, 0.487], radius: 0.08, period: 4}
obstacles:
  - name: ball
    shape: sphere
    radius: 0.05
    pose: {position: [0.6, -0.5, 0.4]}
    motion: {type: constant_velocity, linear: [0, 0.2, 0.05]}
controller:
  dt: 0.001
  duration: 4
  settle_time: 0.5
  safety_distance: 0.05
  sigma1: 0.05
  sigma2: 0.1
methods: [irk, dls]
