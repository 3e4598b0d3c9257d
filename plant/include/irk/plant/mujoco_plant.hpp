#pragma once
/// @file
/// The arm as MuJoCo simulates it: a Plant (irk/sim.hpp) whose commands drive joint servos on the
/// rigid-body model irk builds (irk/plant/mjcf.hpp), with the imperfections of a real arm, and what
/// the physics says accumulated in fixed memory step by step.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/model.hpp"
#include "irk/sim.hpp"

namespace irk {
struct MujocoScene;  // plant/src/mujoco_scene.hpp: MuJoCo's model and data, private to irk
}  // namespace irk

namespace irk::plant {

/// How the command reaches the joints. Gains are scaled by the joint-space inertia M(q) (so they are
/// rates, independent of the arm's size) and the drive compensates gravity and Coriolis forces.
enum class Actuation {
  /// Joint velocity servo: τ = bias + M·gain·(q̇_c − q̇), clipped to the URDF's effort.
  kVelocity,
  /// Joint position servo following the integrated command q_c (the Franka/UR style):
  /// τ = bias + M·(kp (q_c − q) + kv (q̇_c − q̇)), clipped to the effort.
  kPosition,
  /// MuJoCo's inverse dynamics (mj_inverse) of q̈_c + kp (q_c − q) + kv (q̇_c − q̇), q̈_c the command's
  /// difference over a cycle: feedforward plus PD, clipped to the effort.
  kTorque,
};

/// "velocity", "position" or "torque".
const char* to_string(Actuation actuation);
/// @throws InputError listing the three when `name` is none of them.
Actuation actuationFromString(const std::string& name);

/// The most control cycles a latency may be (a whole number in [0, this]).
inline constexpr int kMaxLatencyCycles = 1000;

/// "" when `cycles` is a latency; else "expected a whole number of control cycles in [0, 1000], got V".
std::string latencyProblem(double cycles);

struct MujocoPlantOptions {
  Actuation actuation = Actuation::kVelocity;
  double timestep = 0.001;        ///< Physics step (s); the control dt must be a whole multiple of it.
  double velocity_gain = 200.0;   ///< kVelocity's gain (1/s).
  double kp = 2500.0;             ///< kPosition's and kTorque's stiffness (1/s²).
  double kv = 100.0;              ///< kPosition's and kTorque's damping (1/s).
  int command_latency = 0;        ///< Control cycles between a command and the servo acting on it.
  int measurement_latency = 0;    ///< Control cycles between the state (q and q̇) and the controller seeing it.
  double encoder_noise = 0.0;     ///< Standard deviation of the noise on measured q (rad or m).
  std::uint64_t seed = 1;         ///< Of the encoder noise.
  /// The measured q̇ as the finite difference of the measured q over a cycle (else the physics' q̇).
  bool finite_difference_velocity = false;
  /// How far (m) the measured clearance reads: the exact distance of the nearest arm–obstacle pair
  /// within it (found by MuJoCo with this margin, in a query apart from the physics).
  double clearance_reach = 0.1;
  /// The links collide with each other in the physics (a scenario's self_collision); else they pass
  /// through each other, as irk's model lets them, and self_contact_steps stays 0.
  bool self_collision = false;
  /// @throws InputError naming the field ("MujocoPlantOptions.kp: expected a value in [...]").
  void validate() const;
};

/// The shortest time (s) in which a drive may raise a joint's torque by its whole effort: a faster
/// rise (|Δτ|/Δt > effort / this, between physics steps) is a spike a drive would reject.
inline constexpr double kTorqueRiseTime = 0.01;

/// What the physics said over a run (docs/method.md, "The plant").
struct PhysicsMetrics {
  std::int64_t steps = 0;                  ///< Control cycles.
  std::int64_t contacts = 0;               ///< Arm–obstacle contacts begun (a pair penetrating that did not the cycle before).
  std::int64_t contact_steps = 0;          ///< Control cycles with an arm–obstacle pair penetrating.
  double max_penetration = 0.0;            ///< Deepest arm–obstacle penetration (m, ≥ 0).
  /// Least arm–obstacle distance MuJoCo measured (m; negative when penetrating; +inf when no pair
  /// came within clearance_reach).
  double min_clearance = 0.0;
  std::int64_t self_contact_steps = 0;     ///< Cycles with two links of the arm penetrating.
  std::int64_t torque_saturation_steps = 0;  ///< Cycles in which some joint's torque was clipped to its effort.
  /// The steepest torque rise: max over the physics steps and joints of |Δτ_i|/Δt divided by
  /// effort_i / kTorqueRiseTime (> 1: a spike). The first step, from rest, is not counted.
  double max_torque_rate_ratio = 0.0;
  std::int64_t torque_spike_steps = 0;  ///< Cycles in which some joint's torque rose faster than that.
  /// Cycles whose clearance query found more near pairs than MuJoCo's contact buffer holds
  /// (kMjcfContactCapacity): the clearance of those may be less than min_clearance says.
  std::int64_t clearance_incomplete_steps = 0;
  /// max_i |q_c,i − q_i| (command-integrated q against the physics' q; rad or m), RMS over the cycles and max.
  double tracking_error_rms = 0.0, tracking_error_max = 0.0;
};

class MujocoPlant final : public Plant {
 public:
  /// Builds and compiles the MuJoCo model of `model` among `obstacles`.
  /// @throws InputError as buildMjcf and MuJoCo's compiler, or naming the option.
  MujocoPlant(const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles,
              const MujocoPlantOptions& options = {});
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  /// @throws InputError when dt is not a whole multiple of the timestep, or q0 has the wrong size.
  void reset(const Eigen::VectorXd& q0, double dt) override;
  /// @throws InputError when the command has the wrong size or is not finite.
  void apply(const Eigen::Ref<const Eigen::VectorXd>& qdot_command, double t) override;
  const Eigen::VectorXd& q() const override;
  const Eigen::VectorXd& qdot() const override;

  /// The physics' own q and q̇ now (no latency, no noise).
  Eigen::VectorXd physicsQ() const;
  Eigen::VectorXd physicsQdot() const;
  /// Arm–obstacle pairs penetrating after the last cycle, and the least arm–obstacle distance then
  /// (+inf when none within clearance_reach).
  int contactsNow() const;
  double clearanceNow() const;
  /// The run's metrics so far (since reset).
  PhysicsMetrics metrics() const;
  const MujocoPlantOptions& options() const;
  /// Physics steps per control cycle (after reset).
  int substeps() const;
  /// The MuJoCo model and data the plant steps (for irk's own use: the depth camera casts its rays
  /// in it, cameraWitnessProvider). The same object for the plant's life (reset recompiles it in
  /// place); its positions are those of the last physics step.
  const MujocoScene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace irk::plant
