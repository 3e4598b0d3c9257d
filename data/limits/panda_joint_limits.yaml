# Franka Emika Panda (FR3's predecessor): the acceleration and jerk limits of its joints as Franka's
# documentation ("Robot and interface specifications", Limits for Panda) states them, in MoveIt's
# joint_limits.yaml format. The URDF carries the position and velocity limits. rad/s^2 and rad/s^3.
joint_limits:
  panda_joint1: {has_acceleration_limits: true, max_acceleration: 15, has_jerk_limits: true, max_jerk: 7500}
  panda_joint2: {has_acceleration_limits: true, max_acceleration: 7.5, has_jerk_limits: true, max_jerk: 3750}
  panda_joint3: {has_acceleration_limits: true, max_acceleration: 10, has_jerk_limits: true, max_jerk: 5000}
  panda_joint4: {has_acceleration_limits: true, max_acceleration: 12.5, has_jerk_limits: true, max_jerk: 6250}
  panda_joint5: {has_acceleration_limits: true, max_acceleration: 15, has_jerk_limits: true, max_jerk: 7500}
  panda_joint6: {has_acceleration_limits: true, max_acceleration: 20, has_jerk_limits: true, max_jerk: 10000}
  panda_joint7: {has_acceleration_limits: true, max_acceleration: 20, has_jerk_limits: true, max_jerk: 10000}
