#include "irk/vpcm.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"

namespace irk {

const char* to_string(SmoothingLaw law) {
  switch (law) {
    case SmoothingLaw::kPaper:
      return "paper";
    case SmoothingLaw::kVelocityDamper:
      return "velocity_damper";
    case SmoothingLaw::kPaperWithRecovery:
      return "paper_with_recovery";
  }
  return "unknown";
}

void VpcmOptions::validate() const {
  auto fail = [](const char* field, const std::string& what, double value) {
    throw InputError(std::string("VpcmOptions.") + field + ": expected " + what + ", got " +
                     formatNumber(value));
  };
  ranges::kSafetyDistance.check(safety_distance);
  ranges::kSigma1.check(sigma1);
  ranges::kSigma2.check(sigma2);
  if (!(sigma2 > sigma1)) fail("sigma2", "a value > sigma1 (" + formatNumber(sigma1) + ")", sigma2);
  ranges::kDamperSpeed.check(damper_speed);
  ranges::kRecoveryGain.check(recovery_gain);
  if (max_rows < 1 || max_rows > 4096) fail("max_rows", "1..4096", max_rows);
}

double vpcmRamp(double s) {
  if (s <= 0.0) return 0.0;
  if (s >= 1.0) return 1.0;
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

double vpcmStartLatch(const VpcmOptions& options, double d, double dt) {
  const double s = (d - options.safety_distance) / options.sigma1;
  if (!(s > 0.0)) return 0.0;
  // ξ at most σ2/(2Δt): a step at the bound then covers at most half of what is left to d_S.
  const double speed = std::min(options.damper_speed, options.sigma2 / (2.0 * dt));
  // g(x) = ρ(x)/x rises to its maximum at x* (the root of g' = x (20 − 45 x + 24 x²)) and falls
  // after it; G = max of g over (0, s]. Below 1e-6 of σ1, G(1e-6) > g keeps the latch finite.
  static const double kPeak = (45.0 - std::sqrt(105.0)) / 48.0;
  const double x = std::clamp(s, 1e-6, kPeak);
  const double G = vpcmRamp(x) / x;
  return -speed * options.sigma1 / (options.sigma2 * G);
}

Vpcm::Vpcm(const RobotModel& model, const VpcmOptions& options, double dt)
    : options_(options),
      dt_(dt),
      pairs_(static_cast<std::size_t>(4 * options.max_rows + 16)),
      order_(),
      row_witness_(static_cast<std::size_t>(options.max_rows), -1),
      J_point_(3, model.numJoints()),
      J_other_(3, model.numJoints()) {
  options.validate();
  requirePositive(dt, "Vpcm dt");
  order_.reserve(pairs_.size());
}

void Vpcm::reset() { num_pairs_ = 0; }

Vpcm::PairState* Vpcm::findOrAdd(std::int64_t id) {
  for (int k = 0; k < num_pairs_; ++k) {
    if (pairs_[k].id == id) return &pairs_[k];
  }
  if (num_pairs_ >= static_cast<int>(pairs_.size())) return nullptr;  // table full: stateless
  PairState& p = pairs_[num_pairs_++];
  p = PairState{};
  p.id = id;
  return &p;
}

int Vpcm::buildRows(const RobotModel& model, const KinematicsData& data,
                    const std::vector<Witness>& witnesses,
                    const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                    Eigen::Ref<Eigen::MatrixXd> rows, Eigen::Ref<Eigen::VectorXd> rhs) {
  const double d_s = options_.safety_distance;
  const double reach = options_.reach();
  const double ramp_end = d_s + options_.sigma1;
  const int num_links = static_cast<int>(model.links().size());
  for (int k = 0; k < num_pairs_; ++k) pairs_[k].seen = false;

  // Witnesses within reach, nearest first.
  order_.clear();
  for (int w = 0; w < static_cast<int>(witnesses.size()); ++w) {
    const Witness& witness = witnesses[w];
    if (witness.link < 0 || witness.link >= num_links) {
      throw InputError("Witness.link: expected 0.." + std::to_string(num_links - 1) + ", got " +
                       std::to_string(witness.link));
    }
    if (witness.other_link < -1 || witness.other_link >= num_links) {
      throw InputError("Witness.other_link: expected -1.." + std::to_string(num_links - 1) +
                       ", got " + std::to_string(witness.other_link));
    }
    if (witness.distance <= reach && order_.size() < order_.capacity()) order_.push_back(w);
  }
  std::sort(order_.begin(), order_.end(),
            [&](int a, int b) { return witnesses[a].distance < witnesses[b].distance; });

  int count = 0;
  for (int w : order_) {
    const Witness& witness = witnesses[w];
    const double d = witness.distance;
    pointJacobianWorld(model, data, witness.link, witness.p_link_W, J_point_);
    if (witness.other_link >= 0) {
      pointJacobianWorld(model, data, witness.other_link, witness.p_obstacle_W, J_other_);
      J_point_ -= J_other_;
    }
    const Eigen::Vector3d& r = witness.normal_W;
    // eq. 17: P = rᵀ (J_O q̇_prev − v_o), the measured rate of the distance.
    const double r_v = r.dot(witness.obstacle_velocity_W);
    Eigen::Vector3d v_link = Eigen::Vector3d::Zero();  // J_O q̇_prev, a column at a time (3 rows)
    for (int j = 0; j < J_point_.cols(); ++j) v_link += J_point_.col(j).head<3>() * qdot_prev[j];
    const double P = r.dot(v_link) - r_v;

    // eq. 18: the smoothing t (and two laws beyond the paper).
    bool has_row = true;
    double t = 0.0;
    switch (options_.law) {
      case SmoothingLaw::kVelocityDamper:
        t = -options_.damper_speed * (d - d_s) / options_.sigma2;
        break;
      case SmoothingLaw::kPaper:
      case SmoothingLaw::kPaperWithRecovery: {
        PairState* pair = findOrAdd(witness.pair_id);
        if (pair) pair->seen = true;
        if (d > ramp_end) {
          has_row = false;  // tracked, not binding
          if (pair) {
            pair->has_latch = false;
            pair->tracked = true;
          }
          break;
        }
        double latched = P;
        if (pair) {
          if (!pair->has_latch) {
            // A pair first seen inside the ramp never crossed d_S+σ1: it latches at least the
            // admissible approach for its distance (docs/method.md, "A pair that starts near").
            const bool starts_inside = !pair->tracked && d > d_s;
            pair->latched = starts_inside ? std::min(P, vpcmStartLatch(options_, d, dt_)) : P;
            pair->has_latch = true;
          }
          latched = pair->latched;
        }
        if (d > d_s) {
          t = vpcmRamp((d - d_s) / options_.sigma1) * std::min(latched, 0.0);
        } else {
          t = options_.law == SmoothingLaw::kPaperWithRecovery
                  ? options_.recovery_gain * (d_s - d)
                  : 0.0;
        }
        break;
      }
    }
    if (!has_row || count >= options_.max_rows) continue;
    // eq. 19: rᵀ J_O q̇ ≥ t + rᵀ v_o, one row per witness.
    for (int j = 0; j < J_point_.cols(); ++j) rows(count, j) = r.dot(J_point_.col(j).head<3>());
    rhs[count] = t + r_v;
    row_witness_[count] = w;
    ++count;
  }
  // Pairs not seen this cycle are forgotten (compact the table).
  int kept = 0;
  for (int k = 0; k < num_pairs_; ++k) {
    if (pairs_[k].seen) pairs_[kept++] = pairs_[k];
  }
  num_pairs_ = kept;
  return count;
}

}  // namespace irk
