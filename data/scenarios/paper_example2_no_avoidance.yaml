# The paper's second example (Section 5): the 6-link planar arm starts at the singular q = 0
# (stretched along x) and follows the straight line from (6, 0) to (0, -3) in 12 s with a bell-shaped
# velocity profile (minimum jerk), past a point and a triangle. d_S = 0.2, sigma1 = 0.2, sigma_s = 0.06.
# The paper gives no obstacle positions: ours are a point at (1.5, 0.4) (a sphere of 1 cm) and the
# triangle (2.75, 0.2), (3.25, 0.2), (3.0, 0.65) (data/meshes/triangle_prism.obj), both where the
# unconstrained arm sweeps. With the paper's kappa = 3 the first ~0.4 s use the TaskRelaxed rung (see
# the README); kappa: 1 keeps the hard rung throughout.
name: paper_example2_no_avoidance
description: example 2 without VPCM and OTMM (the minimum-norm QP with joint limits only)
robot:
  urdf: ../../robots/planar6/planar6.urdf
  tip: tip
  joint_limits: ../../robots/planar6/joint_limits.yaml
  initial_q: [0, 0, 0, 0, 0, 0]
task:
  axes: [x, y]
  position_gain: 5
  trajectory: {type: line, from: [6, 0, 0], to: [0, -3, 0]}
obstacles:
  - {name: point, shape: sphere, radius: 0.01, pose: {position: [1.5, 0.4, 0]}}
  - {name: triangle, shape: mesh, file: ../meshes/triangle_prism.obj}
controller:
  dt: 0.001
  duration: 12
  settle_time: 1
  safety_distance: 0.2
  sigma1: 0.2
  sigma2: 0.4
  sigma_s: 0.06
  vpcm: false
  otmm: false
methods: [irk]
