# For `irk replay`: irk7 draws a circle with no obstacle of its own; the replayed point clouds are
# the obstacle. With ../shared/pointclouds/pcl_grabber_sequence (a floor scene seen from above, about
# 1-1.7 m from the camera), put the camera 2 m above the arm looking down:
#   irk replay data/scenarios/irk7_replay.yaml --clouds ../shared/pointclouds/pcl_grabber_sequence \
#     --pose -0.5,0,2.0,3.14159265,0,0 -o build/runs/replay
name: irk7_replay
description: irk7 circle for replaying a recorded point-cloud sequence
robot:
  urdf: ../../robots/irk7/irk7.urdf
  tip: irk7_tool0
  joint_limits: ../../robots/irk7/joint_limits.yaml
  initial_q: [0.279547, -0.522095, 0.192923, 1.570280, -0.329540, 0.863955, 0.1]  # the tip on the circle's first point
task:
  axes: [x, y, z, rx, ry, rz]
  position_gain: 10
  trajectory: {type: circle, center: [-0.7, -0.3, 0.57], radius: 0.1, period: 3}
controller:
  dt: 0.001
  duration: 1.5
  settle_time: 0.5
  safety_distance: 0.05
  sigma1: 0.1
  sigma2: 0.2
  smoothing: velocity_damper
methods: [irk, irk_plain]
