# A real robot from ../shared/robots: its tool draws a circle of 8 cm while a sphere passes by.
# Needs the shared folder beside the repository (the tests skip this file without it).
name: shared_ur5_circle
description: ur5 from ../shared, circle, passing sphere
robot:
  urdf: ../../../shared/robots/ur5/ur5_robot.urdf
  tip: tool0
  initial_q: [0, -1.2, 1.4, -1.8, -1.57, 0]
task:
  axes: [x, y, z, rx, ry, rz]
  position_gain: 10
  trajectory: {type: circle, center: [0.555, 0.109, 0.328], radius: 0.08, period: 4}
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
