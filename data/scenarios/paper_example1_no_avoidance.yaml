# The paper's first example (Section 5): the 4-link planar arm tracks a circle of radius 0.6 m about
# (1.8, 0) counter-clockwise in 12 s while a disc of radius 0.1 m moves from (3.1, -0.65) toward
# (0.7, -0.65) at 0.175 m/s. d_S = 0.2, sigma1 = 0.2, sigma_s = 0.05.
# The paper's initial configuration puts the tip at (2.0, 0), which is not on the stated circle (it
# starts at (2.4, 0)): we keep the stated values and let the closed loop converge.
# The links are the capsules of their 2 cm collision cylinders; the disc is a sphere in the plane.
name: paper_example1_no_avoidance
description: example 1 without VPCM and OTMM (the paper's Fig. 2)
robot:
  urdf: ../../robots/planar4/planar4.urdf
  tip: tip
  joint_limits: ../../robots/planar4/joint_limits.yaml
  initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]
task:
  axes: [x, y]
  position_gain: 5
  trajectory:
    type: circle
    center: [1.8, 0, 0]
    radius: 0.6
    period: 12
    start_angle: 0
    direction: ccw
obstacles:
  - name: disc
    shape: sphere
    radius: 0.1
    pose: {position: [3.1, -0.65, 0]}
    motion: {type: constant_velocity, linear: [-0.175, 0, 0]}
controller:
  dt: 0.001
  duration: 12
  settle_time: 2
  safety_distance: 0.2
  sigma1: 0.2
  sigma2: 0.4
  sigma_s: 0.05
  vpcm: false
  otmm: false
methods: [irk]
