# Acceleration limits (rad/s^2) of irk7, our choice (URDF has none). Format: MoveIt joint_limits.yaml.
joint_limits:
  irk7_joint1:
    has_acceleration_limits: true
    max_acceleration: 8
  irk7_joint2:
    has_acceleration_limits: true
    max_acceleration: 8
  irk7_joint3:
    has_acceleration_limits: true
    max_acceleration: 9
  irk7_joint4:
    has_acceleration_limits: true
    max_acceleration: 9
  irk7_joint5:
    has_acceleration_limits: true
    max_acceleration: 12
  irk7_joint6:
    has_acceleration_limits: true
    max_acceleration: 14
  irk7_joint7:
    has_acceleration_limits: true
    max_acceleration: 14
