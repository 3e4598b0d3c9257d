#include "log_smoothness.hpp"

#include <algorithm>
#include <cmath>

#include "irk/controller.hpp"

namespace irk::test {

LogSmoothness smoothnessOf(const std::vector<Eigen::VectorXd>& qdot, const std::vector<unsigned>& binding,
                           const RobotModel& model, double dt, double settle_time) {
  LogSmoothness out;
  const int m = model.numJoints();
  auto command = [&](long k) { return k < 0 ? Eigen::VectorXd(Eigen::VectorXd::Zero(m)) : qdot[k]; };
  for (long k = 0; k < static_cast<long>(qdot.size()); ++k) {
    const Eigen::VectorXd a = (command(k) - command(k - 1)) / dt;
    const Eigen::VectorXd a_before = (command(k - 1) - command(k - 2)) / dt;
    const Eigen::VectorXd jerk = (command(k) - 2 * command(k - 1) + command(k - 2)).cwiseAbs() / (dt * dt);
    bool reversal = false;
    for (int i = 0; i < m; ++i) {
      const JointLimits& l = model.joints()[i].limits;
      if (k >= 1 && std::isfinite(l.acceleration)) {
        const double half = 0.5 * l.acceleration;
        reversal |= (a[i] > half && a_before[i] < -half) || (a[i] < -half && a_before[i] > half);
      }
      if (k >= 2 && std::isfinite(l.jerk)) out.max_jerk_ratio = std::max(out.max_jerk_ratio, jerk[i] / l.jerk);
      if (k >= 2 && k * dt >= settle_time) out.jerk_max_after_settle = std::max(out.jerk_max_after_settle, jerk[i]);
    }
    if (!reversal) continue;
    if (out.reversals++ == 0) out.first_reversal_time = k * dt;
    if (!(binding[k] & (kBindPosition | kBindObstacle | kBindEscape))) ++out.reversals_unforced;
  }
  return out;
}

}  // namespace irk::test
