# Acceleration limits (rad/s^2) of the paper's planar arm; URDF has no acceleration limits.
# Format: MoveIt joint_limits.yaml.
joint_limits:
  joint1:
    has_acceleration_limits: true
    max_acceleration: 6
  joint2:
    has_acceleration_limits: true
    max_acceleration: 7
  joint3:
    has_acceleration_limits: true
    max_acceleration: 8
  joint4:
    has_acceleration_limits: true
    max_acceleration: 9
