# The scaling measurement of the README: episodes of exactly 1 s of simulated time (0.12 m at
# 0.15 m/s, then 0.2 s held), irk alone, one moving obstacle each.
name: irk7_scaling
seed: 5
episodes: 400
batch: 25
robots:
  - name: irk7
    urdf: ../../robots/irk7/irk7.urdf
    tip: irk7_tool0
    joint_limits: ../../robots/irk7/joint_limits.yaml
families:
  - name: crossing
    trajectory: {length: 0.12, speed: 0.15, hold: 0.2}
    obstacles: {count: 1, size: [0.02, 0.04], speed: [0.25, 0.4], offset: [0.0, 0.08]}
methods: [irk]
controller: {dt: 0.001, safety_distance: 0.05, sigma1: 0.1, sigma2: 0.2, smoothing: velocity_damper}
