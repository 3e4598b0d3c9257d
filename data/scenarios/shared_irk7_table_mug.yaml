# irk7 reaches down toward a mug on a table: a real stereo capture (PCL's
# table_scene_mug_stereo_textured.pcd from ../shared/pointclouds, 209 k points with stereo noise),
# turned so that the table's plane is horizontal at z = 0.1 m with the mug's top at about 0.24 m
# under the goal (the pose: the camera frame's plane normal to world +z, the view direction to
# world -x, the mug's centre to x = -0.6, y = 0). The goal, 1.4 cm above the mug's top, is inside
# d_S: irk gives way and stops short of it, the plain QP reaches it and goes into the mug.
# Needs the shared folder beside the repository (the tests skip this file without it).
name: shared_irk7_table_mug
description: irk7 reaching down to a mug on a real table-top capture
robot:
  urdf: ../../robots/irk7/irk7.urdf
  tip: irk7_tool0
  joint_limits: ../../robots/irk7/joint_limits.yaml
  initial_q: [0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1]
task:
  axes: [x, y, z]
  position_gain: 10
  trajectory: {type: line, from: [-0.638, -0.322, 0.590], to: [-0.60, 0.0, 0.25]}
obstacles:
  - name: table
    shape: point_cloud
    file: ../../../shared/pointclouds/pcl_table_scene_mug_stereo/table_scene_mug_stereo_textured.pcd
    resolution: 0.02
    pose: {position: [0.011049, -0.068485, 0.618309], rpy: [-2.134445, -0.010347, 1.577336]}
controller:
  dt: 0.001
  duration: 3
  settle_time: 0.5
  safety_distance: 0.05
  sigma1: 0.1
  sigma2: 0.2
  smoothing: velocity_damper
methods: [irk, irk_plain]
