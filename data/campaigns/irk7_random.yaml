# irk and every baseline on the project's 7-joint arm, over random scenes: short reaching moves
# between random configurations, crossed by obstacles of every shape (moving or still) or near the
# shelf's point cloud placed at random, every scene starting d_S clear of the arm. The README's
# campaign table is this file's report.
name: irk7_random
description: irk7, random reaches crossed by random obstacles, every method
seed: 2026
episodes: 1000
batch: 25
plant: kinematic
robots:
  - name: irk7
    urdf: ../../robots/irk7/irk7.urdf
    tip: irk7_tool0
    joint_limits: ../../robots/irk7/joint_limits.yaml
families:
  - name: crossing
    trajectory: {length: [0.1, 0.25], speed: [0.15, 0.3], hold: 0.2}
    obstacles:
      count: [1, 3]
      shapes: [sphere, box, cylinder, capsule, mesh]
      mesh: tetrahedron.obj
      size: [0.02, 0.05]
      speed: [0.15, 0.3]
      offset: [0.0, 0.08]
  - name: clutter
    trajectory: {length: [0.1, 0.25], speed: [0.15, 0.35], hold: 0.2}
    obstacles: {count: [2, 4], size: [0.02, 0.05], speed: 0, offset: [0.08, 0.15]}
  - name: shelf
    trajectory: {length: [0.1, 0.25], speed: [0.15, 0.35], hold: 0.2}
    cloud: {files: [../pointclouds/shelf.ply], resolution: 0.04}
    obstacles: {offset: [0.0, 0.1]}
methods: [irk, irk_plain, pinv, dls, adaptive_dls, gpm_obstacle, gpm_manipulability, weighted_sum]
controller:
  dt: 0.002
  settle_time: 0.3
  safety_distance: 0.05
  sigma1: 0.1
  sigma2: 0.2
  smoothing: velocity_damper
report:
  tracking_tolerance: 0.01
