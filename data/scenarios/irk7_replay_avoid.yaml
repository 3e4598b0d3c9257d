# For `irk replay`: the replay that makes the arm give way. irk7 draws the circle of
# irk7_replay.yaml; ../shared/pointclouds/pcl_grabber_sequence (a floor with a laptop and a box,
# seen by a Kinect-class camera) is laid level under the circle, turned so that the box's top
# (23 cm above the floor) stands under the circle's far half:
#   irk replay data/scenarios/irk7_replay_avoid.yaml --clouds ../shared/pointclouds/pcl_grabber_sequence \
#     --pose -0.07,0,0.93,-2.39,-0.0265,1.5708 --self-filter 0.03 -o build/runs/replay_avoid
# irk keeps d_S = 5 cm from the box and leaves the circle by up to 8 cm to do so; irk_plain (no
# VPCM) follows the circle into it (min clearance -1.1 cm). The self-filter removes what of the
# capture lies on the arm's padded links (here none: the recording holds no robot).
name: irk7_replay_avoid
description: irk7 circle over a replayed real capture that stands in its way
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
