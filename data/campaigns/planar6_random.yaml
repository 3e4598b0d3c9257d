# irk and every baseline on the project's 6-link planar arm (robots/planar6, the paper's, links
# 6 m in all, joints about z), over random scenes in the arm's plane: short reaching moves of the
# tip in z = 0 between random configurations, crossed by obstacles of every shape (moving or still)
# whose centres lie in that plane and move in it (plane: xy), every scene starting d_S clear of the
# arm. The README's campaign table shows this file's report beside irk7_random's.
name: planar6_random
description: planar6, random reaches in the arm's plane crossed by random obstacles in it, every method
seed: 2026
episodes: 1000
batch: 25
plant: kinematic
robots:
  - name: planar6
    urdf: ../../robots/planar6/planar6.urdf
    tip: tip
    joint_limits: ../../robots/planar6/joint_limits.yaml
families:
  - name: crossing
    plane: xy
    trajectory: {length: [0.4, 0.8], speed: [0.4, 0.8], hold: 0.2, axes: [x, y]}
    obstacles:
      count: [1, 3]
      shapes: [sphere, box, cylinder, capsule, mesh]
      mesh: tetrahedron.obj
      size: [0.05, 0.15]
      speed: [0.2, 0.5]
      offset: [0.0, 0.3]
  - name: clutter
    plane: xy
    trajectory: {length: [0.4, 0.8], speed: [0.4, 1.0], hold: 0.2, axes: [x, y]}
    obstacles: {count: [2, 4], size: [0.05, 0.15], speed: 0, offset: [0.3, 0.6]}
methods: [irk, irk_plain, pinv, dls, adaptive_dls, gpm_obstacle, gpm_manipulability, weighted_sum]
controller:
  dt: 0.002
  settle_time: 0.3
  safety_distance: 0.2
  sigma1: 0.2
  sigma2: 0.4
  sigma_s: 0.05
  smoothing: velocity_damper
report:
  tracking_tolerance: 0.04
