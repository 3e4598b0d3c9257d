# Acceleration limits (rad/s^2) of the paper's planar arm; URDF has no acceleration limits.
# Format: MoveIt joint_limits.yaml.
joint_limits:
  joint1:
    has_acceleration_limits: true
    max_acceleration: 6
  joint2:
    has_acceleration_limits: true
    max_acceleration: 6
  joint3:
    has_acceleration_limits: true
    max_acceleration: 8
  joint4:
    has_acceleration_limits: true
    max_acceleration: 10
  joint5:
    has_acceleration_limits: true
    max_acceleration: 12
  joint6:
    has_acceleration_limits: true
    max_acceleration: 12
