# A ball thrown at the tool of the project's 7-joint arm at 1 m/s, which holds its tool still: irk
# must move the arm out of the ball's way as fast as it comes. The scene where latency matters
# (README, "Physics: latency and servo gain"): the constraint rows assume the measured state is the
# arm's state now, and with L cycles of command latency the arm keeps closing on the ball for L·dt
# after irk told it to back off. 500 Hz control (a UR-style rate), MuJoCo's velocity servo.
name: irk7_headon
description: irk7 holds its tool while a ball comes at it head-on at 1 m/s
robot:
  urdf: ../../robots/irk7/irk7.urdf
  tip: irk7_tool0
  joint_limits: ../../robots/irk7/joint_limits.yaml
  initial_q: [0.279547, -0.522095, 0.192923, 1.570280, -0.329540, 0.863955, 0.1]  # the tool at the held point
task:
  axes: [x, y, z]
  position_gain: 10
  trajectory:
    type: waypoints
    points:
      - {time: 0, position: [-0.6, -0.3, 0.57], rpy: [0, 0, 0]}
      - {time: 2, position: [-0.6, -0.3, 0.57], rpy: [0, 0, 0]}
obstacles:
  - name: ball
    shape: sphere
    radius: 0.05
    pose: {position: [-0.6, 0.3, 0.57]}
    motion:  # still for 0.5 s, then 0.5 m along -y in 0.5 s (1 m/s), stopping 0.1 m from the held point
      type: waypoints
      points:
        - {time: 0, position: [-0.6, 0.3, 0.57]}
        - {time: 0.5, position: [-0.6, 0.3, 0.57]}
        - {time: 1.0, position: [-0.6, -0.2, 0.57]}
controller:
  dt: 0.002
  duration: 2
  settle_time: 0.5
  safety_distance: 0.05
  sigma1: 0.05
  sigma2: 0.1
plant:
  actuation: velocity
methods: [irk, irk_plain, dls, gpm_obstacle]
