# irk7 moves its tool along pose waypoints (position and orientation) between two boxes.
name: irk7_boxes
description: irk7 pose waypoints between two boxes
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
  safety_distance: 0.03
  sigma1: 0.05
  sigma2: 0.1
methods: [irk, irk_plain, gpm_obstacle]
