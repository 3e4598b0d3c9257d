// The full control step of irk (7-joint arm, 6-D task, joint bounds, 8 obstacle rows) beside Orocos
// KDL's unconstrained velocity solvers ChainIkSolverVel_pinv and ChainIkSolverVel_wdls, in one run.
//
//   build/bench/controller_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>

#include "irk/controller.hpp"
#include "kdl_chain.hpp"
#include "scenes.hpp"

namespace {

const std::string kUrdf = std::string(IRK_PROJECT_DIR) + "/robots/irk7/irk7.urdf";

irk::RobotModel loadModel() {
  irk::ModelOptions options;
  options.tip_link = "irk7_tool0";
  for (int i = 1; i <= 7; ++i) options.acceleration_limits["irk7_joint" + std::to_string(i)] = 10.0;
  return irk::RobotModel::fromUrdfFile(kUrdf, options);
}

Eigen::VectorXd sampleQ() { return irk::reference::irk7SampleQ(); }

// Eight witnesses on different links at distances inside d_S + σ2, pointing away from obstacles.
std::vector<irk::Witness> eightWitnesses(const irk::RobotModel& model, const irk::KinematicsData& data) {
  std::vector<irk::Witness> out;
  const char* links[8] = {"irk7_link2", "irk7_link3", "irk7_link4", "irk7_link4",
                          "irk7_link5", "irk7_link6", "irk7_link7", "irk7_tool0"};
  for (int k = 0; k < 8; ++k) {
    irk::Witness w;
    w.link = model.requireLink(links[k]);
    w.p_link_W = irk::linkPose(data, w.link) * Eigen::Vector3d(0.0, 0.05, 0.05);
    w.normal_W = Eigen::Vector3d(std::cos(k), std::sin(k), 0.3).normalized();
    w.distance = 0.06 + 0.02 * k;
    w.p_obstacle_W = w.p_link_W - w.distance * w.normal_W;
    w.pair_id = k;
    out.push_back(w);
  }
  return out;
}

void BM_irk_ControlStep(benchmark::State& state) {
  const irk::RobotModel model = loadModel();
  irk::ControllerOptions options;
  options.vpcm.safety_distance = 0.05;
  options.vpcm.sigma1 = 0.1;
  options.vpcm.sigma2 = 0.2;
  options.vpcm.law = irk::SmoothingLaw::kVelocityDamper;
  irk::Controller controller(model, options);
  irk::KinematicsData data(model);
  const Eigen::VectorXd q = sampleQ();
  irk::forwardKinematics(model, data, q);
  const std::vector<irk::Witness> witnesses = eightWitnesses(model, data);
  irk::TaskReference ref;
  ref.pose = irk::linkPose(data, model.tipLink());
  ref.twist << 0.05, -0.02, 0.03, 0.1, 0.0, -0.05;
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(7);
  int rows = 0;
  for (int k = 0; k < 50; ++k) qdot = controller.step(q, qdot, ref, witnesses).qdot;
  for (auto _ : state) {
    const irk::StepResult& r = controller.step(q, qdot, ref, witnesses);
    qdot = r.qdot;
    rows = r.obstacle_rows;
    benchmark::DoNotOptimize(qdot.data());
  }
  state.counters["obstacle_rows"] = rows;
  state.SetLabel(std::string("rung ") + irk::to_string(controller.step(q, qdot, ref, witnesses).rung));
}

template <typename Solver>
void kdlVelocityIk(benchmark::State& state) {
  const KDL::Chain chain = irk::reference::kdlChainFromUrdf(kUrdf, "irk7_link0", "irk7_tool0");
  Solver solver(chain);
  KDL::JntArray q(7), qdot(7);
  q.data = sampleQ();
  const KDL::Twist twist(KDL::Vector(0.05, -0.02, 0.03), KDL::Vector(0.1, 0.0, -0.05));
  for (auto _ : state) {
    solver.CartToJnt(q, twist, qdot);
    benchmark::DoNotOptimize(qdot.data.data());
  }
}

void BM_kdl_ChainIkSolverVel_pinv(benchmark::State& state) { kdlVelocityIk<KDL::ChainIkSolverVel_pinv>(state); }
void BM_kdl_ChainIkSolverVel_wdls(benchmark::State& state) { kdlVelocityIk<KDL::ChainIkSolverVel_wdls>(state); }

BENCHMARK(BM_irk_ControlStep);
BENCHMARK(BM_kdl_ChainIkSolverVel_pinv);
BENCHMARK(BM_kdl_ChainIkSolverVel_wdls);

}  // namespace

BENCHMARK_MAIN();
