#pragma once
/// @file
/// Obstacle avoidance as inequality rows on q̇ (VPCM, paper eq. 17–19; the witnesses of eq. 14–16
/// come from the geometry layer). Knows no geometry library:
/// the geometry layer fills Witness structs.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "irk/kinematics.hpp"

namespace irk {

/// The nearest points of one (link shape, obstacle) pair, in the world frame.
struct Witness {
  int link = -1;                                             ///< Index into RobotModel::links().
  Eigen::Vector3d p_link_W = Eigen::Vector3d::Zero();        ///< Witness point on the link.
  Eigen::Vector3d p_obstacle_W = Eigen::Vector3d::Zero();    ///< Witness point on the obstacle.
  /// Unit direction from the obstacle to the link, r = (p_c − p_o)/|p_c − p_o|; in penetration the
  /// direction that separates them.
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitX();
  double distance = 0.0;                                     ///< Signed: < 0 in penetration.
  Eigen::Vector3d obstacle_velocity_W = Eigen::Vector3d::Zero();  ///< v_o at p_o.
  /// Identifies the pair (link shape, obstacle, and the part of a cloud) across cycles, so that the
  /// paper's latched P_C follows it.
  std::int64_t pair_id = 0;
  /// For self-collision: the other link (−1 for an obstacle). Its point p_obstacle_W moves with q̇,
  /// so the row is rᵀ (J_link(p_link) − J_other(p_obstacle)) q̇ ≥ t.
  int other_link = -1;
};

/// How the bound t on the distance rate ḋ ≥ t depends on the distance d.
enum class SmoothingLaw {
  /// Paper eq. 18: free (tracked) for d_S+σ1 < d ≤ d_S+σ2; t = ρ(d)·min(P_C, 0) for
  /// d_S < d ≤ d_S+σ1 with P_C latched when the pair crosses d_S+σ1 (a pair first seen inside
  /// the ramp: at least vpcmStartLatch); t = 0 for d ≤ d_S.
  kPaper,
  /// Faverjon–Tournassoud velocity damper, stateless: t = −ξ (d − d_S)/σ2 for d ≤ d_S+σ2.
  kVelocityDamper,
  /// kPaper, and t = k_rec (d_S − d) > 0 inside d_S so that the arm moves out again.
  kPaperWithRecovery,
};
const char* to_string(SmoothingLaw law);

struct VpcmOptions {
  bool enabled = true;
  double safety_distance = 0.2;  ///< d_S ≥ 0 (m).
  /// σ2's default where σ1 is given and σ2 is not (scenario files): σ2 = 2 σ1.
  static constexpr double kDefaultSigma2PerSigma1 = 2.0;
  double sigma1 = 0.2;           ///< σ1 > 0: buffer in which the bound ramps to 0.
  double sigma2 = kDefaultSigma2PerSigma1 * 0.2;  ///< σ2 > σ1: pairs beyond d_S+σ2 are ignored.
  SmoothingLaw law = SmoothingLaw::kPaper;
  /// ξ > 0 (m/s), kVelocityDamper; under the paper's laws, the start latch (vpcmStartLatch).
  double damper_speed = 0.3;
  double recovery_gain = 2.0;    ///< k_rec > 0 (1/s), kPaperWithRecovery.
  int max_rows = 32;             ///< Most obstacle rows per step (nearest first).
  /// The reach d_S + σ2: pairs farther apart get no row (and need not be queried).
  double reach() const { return safety_distance + sigma2; }
  /// @throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// ρ(s) on s = (d − d_S)/σ1 ∈ [0, 1]: the quintic smoothstep, 0 at 0 and 1 at 1, flat at both.
double vpcmRamp(double s);

/// The latch P_C (≤ 0, m/s) of a pair first seen at distance d inside the ramp, d_S < d ≤ d_S+σ1,
/// where eq. 18's P_C (the rate at d = d_S+σ1) is undefined: the fastest approach whose ramp
/// ρ((x − d_S)/σ1)·P_C admits nowhere a faster approach than the velocity damper's
/// −ξ (x − d_S)/σ2 at any x in (d_S, d], so that the ramp from there is as safe as the damper,
/// with ξ at most σ2/(2Δt) (a step of Δt at the bound covers at most half the way left to d_S).
/// Such a pair latches min(P, this). 0 for d ≤ d_S.
double vpcmStartLatch(const VpcmOptions& options, double d, double dt);

/// Builds VPCM rows rᵀ J(p_c) q̇ ≥ t + rᵀ v_o and keeps the latched P_C per pair.
class Vpcm {
 public:
  /// dt > 0: the control period, for the start latch (vpcmStartLatch).
  Vpcm(const RobotModel& model, const VpcmOptions& options, double dt);

  /// Forgets every latched pair.
  void reset();

  /// Writes one row per witness within d_S+σ2 (nearest first, at most max_rows) into
  /// rows (max_rows×m) and rhs; returns the number of rows. q̇_prev gives the measured P.
  /// @pre forwardKinematics(model, data, q).
  /// @throws InputError on a witness with a bad link index.
  int buildRows(const RobotModel& model, const KinematicsData& data,
                const std::vector<Witness>& witnesses,
                const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, Eigen::Ref<Eigen::MatrixXd> rows,
                Eigen::Ref<Eigen::VectorXd> rhs);

  /// The witness behind row k of the last buildRows.
  int witnessOfRow(int k) const { return row_witness_[k]; }
  const VpcmOptions& options() const { return options_; }

 private:
  struct PairState {
    std::int64_t id = 0;
    double latched = 0.0;
    bool has_latch = false;
    bool tracked = false;  ///< Seen beyond d_S+σ1 since it appeared: it crosses into the ramp.
    bool seen = false;
  };
  PairState* findOrAdd(std::int64_t id);

  VpcmOptions options_;
  double dt_;
  std::vector<PairState> pairs_;  // fixed capacity
  int num_pairs_ = 0;
  std::vector<int> order_, row_witness_;
  Eigen::MatrixXd J_point_, J_other_;  // 3×m
};

}  // namespace irk
