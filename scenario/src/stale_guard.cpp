#include "irk/scenario/stale_guard.hpp"

namespace irk {

StaleGuard::StaleGuard(std::unique_ptr<VelocityController> inner, const RobotModel& model,
                       const ControllerOptions& options, const bool& stale, std::map<std::string, int>& braking)
    : inner_(std::move(inner)), model_(model), options_(options), stale_(stale), braking_(braking) {}

const StepResult& StaleGuard::step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const TaskReference& reference,
                                   const std::vector<Witness>& witnesses) {
  const StepResult& r = inner_->step(q, qdot_prev, reference, witnesses);
  if (!stale_) return r;
  result_ = r;
  brakeCommand(model_, options_.bounds, options_.dt, qdot_prev, nullptr, result_.qdot);
  result_.rung = Rung::kBrake;
  ++braking_[inner_->name()];
  return result_;
}

}  // namespace irk
