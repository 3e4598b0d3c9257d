#pragma once
/// @file
/// Baselines behind the VelocityController interface, to measure the method against on the same
/// scenario: pseudoinverse, damped least squares (fixed and adaptive), gradient projection, and the
/// weighted-sum QP that the paper argues against.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "irk/controller.hpp"

namespace irk {

enum class BaselineKind {
  kPseudoinverse,       ///< q̇ = J⁺ ẋ.
  kDampedLeastSquares,  ///< q̇ = Jᵀ (J Jᵀ + μ I)⁻¹ ẋ, fixed μ (eq. 22).
  kAdaptiveDls,         ///< DLS with μ = μ_max (1 − (σ_min/σ_s)²) below σ_s.
  kGradientProjection,  ///< q̇ = J⁺ ẋ + k (I − J⁺J) ∇H.
  kWeightedSumQp,       ///< One QP whose cost blends task error, velocity and obstacle criteria.
};
const char* to_string(BaselineKind kind);

/// The criterion H of gradient projection.
enum class GpmCriterion {
  kObstacleDistance,  ///< Increase the distances to obstacles within the influence distance.
  kManipulability,    ///< Increase sqrt(det(J Jᵀ)) (gradient by central differences).
};

/// What only the baselines have; Δt, the task and the joint bounds are the method's own
/// (ControllerOptions), so that every method runs the same task under the same limits.
struct BaselineOptions {
  /// Clip the command into the joint box, as a robot driver would (the box of limits.hpp).
  bool clip_to_bounds = true;
  double pinv_tolerance = 1e-6;   ///< Singular values below this (relative) are dropped by J⁺.
  double damping = 0.01;          ///< μ of fixed DLS (> 0).
  double max_damping = 0.05;      ///< μ_max of adaptive DLS (> 0).
  double sigma_s = 0.05;          ///< σ_s of adaptive DLS (> 0), on the unscaled J.
  GpmCriterion gpm_criterion = GpmCriterion::kObstacleDistance;
  double gpm_gain = 1.0;            ///< k ≥ 0.
  /// Obstacles farther than this do not count (m); 0: the method's reach d_S + σ2.
  double influence_distance = 0.0;
  double task_weight = 100.0;       ///< Weighted-sum QP: ½ w_t |J q̇ − ẋ|².
  double velocity_weight = 1.0;     ///< Weighted-sum QP: ½ w_q |q̇|².
  double obstacle_weight = 10.0;    ///< Weighted-sum QP: −w_o Σ φ(d) ḋ, φ rising as d falls.
  /// @throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// A baseline method. `model` must outlive the controller (it is kept by reference).
class BaselineController : public VelocityController {
 public:
  /// Δt, the task and the joint bounds come from `common` (the method's options).
  /// @throws InputError when `common` or `options` do not validate.
  BaselineController(const RobotModel& model, BaselineKind kind, const ControllerOptions& common,
                     const BaselineOptions& options = {});
  ~BaselineController() override;
  BaselineController(BaselineController&&) noexcept;

  const StepResult& step(const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                         const TaskReference& reference,
                         const std::vector<Witness>& witnesses) override;
  void reset() override;  ///< Forgets the previous command (for the jerk limits).
  std::string name() const override;
  const KinematicsData& kinematics() const override;

 private:
  struct Impl;  // the formulas' workspaces, sized once (baselines.cpp)
  std::unique_ptr<Impl> impl_;
};

/// The names makeController takes, in that order.
const std::vector<std::string>& methodNames();

/// Makes the method or a baseline by name: "irk", "irk_plain" (the method without OTMM and VPCM),
/// "pinv", "dls", "adaptive_dls", "gpm_obstacle", "gpm_manipulability", "weighted_sum".
/// `model` must outlive what it returns. @throws InputError listing the names for another one.
std::unique_ptr<VelocityController> makeController(const RobotModel& model, const std::string& name,
                                                   const ControllerOptions& options,
                                                   const BaselineOptions& baseline_options);

}  // namespace irk
