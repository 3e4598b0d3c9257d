#pragma once
/// @file
/// The stale-data policy of a run that knows the world through a sensor's frames (irk replay's
/// recorded frames, a scenario's depth camera): while the map is older than the limit, the method's
/// command is replaced by the brake command (each joint decelerates to rest within its acceleration
/// limit); the method itself keeps running, so that it resumes from the current state once a good
/// frame comes. Its rung is reported as brake.

#include <map>
#include <memory>
#include <string>

#include "irk/controller.hpp"

namespace irk {

class StaleGuard : public VelocityController {
 public:
  /// `stale` is read at each step (the witness provider sets it); `braking` counts the steps braked
  /// by method name. Both must outlive the guard.
  StaleGuard(std::unique_ptr<VelocityController> inner, const RobotModel& model, const ControllerOptions& options,
             const bool& stale, std::map<std::string, int>& braking);
  const StepResult& step(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                         const TaskReference& reference, const std::vector<Witness>& witnesses) override;
  void reset() override { inner_->reset(); }
  std::string name() const override { return inner_->name(); }
  const KinematicsData& kinematics() const override { return inner_->kinematics(); }

 private:
  std::unique_ptr<VelocityController> inner_;
  const RobotModel& model_;
  const ControllerOptions& options_;
  const bool& stale_;
  std::map<std::string, int>& braking_;
  StepResult result_;
};

}  // namespace irk
