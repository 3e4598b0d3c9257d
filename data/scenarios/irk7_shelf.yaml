# irk7 reaches toward a shelf given as a point cloud (data/pointclouds/shelf.ply, made by
# make_shelf.py), placed in front of the arm with its open side toward it (turned by yaw = pi). The
# goal is inside the safety margin of the shelf: irk stops short (the rung says so), the plain QP
# reaches it and touches the shelf.
name: irk7_shelf
description: irk7 reaching past a shelf from a point cloud
robot:
  urdf: ../../robots/irk7/irk7.urdf
  tip: irk7_tool0
  joint_limits: ../../robots/irk7/joint_limits.yaml
  initial_q: [0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1]
task:
  axes: [x, y, z]
  position_gain: 10
  trajectory: {type: line, from: [-0.638, -0.322, 0.590], to: [-0.76, 0.2, 0.5]}
obstacles:
  - name: shelf
    shape: point_cloud
    file: ../pointclouds/shelf.ply
    resolution: 0.02
    insert: occupied_only
    pose: {position: [-0.82, 0.0, 0.1], rpy: [0, 0, 3.141592653589793]}
controller:
  dt: 0.001
  duration: 3
  settle_time: 0.5
  safety_distance: 0.05
  sigma1: 0.1
  sigma2: 0.2
  smoothing: velocity_damper
methods: [irk, irk_plain]
