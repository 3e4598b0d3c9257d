// FK + tip Jacobian: irk against Orocos KDL (ChainFkSolverPos_recursive + ChainJntToJacSolver),
// on the project's 7-joint arm and the Panda, in one run.
//
//   build/bench/kinematics_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "irk/kinematics.hpp"
#include "kdl_chain.hpp"

namespace {

struct Robot {
  std::string urdf, base, tip;
};

Robot robot(int which) {
  const char* env = std::getenv("IRK_SHARED_DIR");
  const std::string shared = env && *env ? env : IRK_SHARED_DIR_DEFAULT;
  if (which == 0) return {std::string(IRK_PROJECT_DIR) + "/robots/irk7/irk7.urdf", "irk7_link0", "irk7_tool0"};
  return {shared + "/robots/panda/panda.urdf", "panda_link0", "panda_hand_tcp"};
}

const char* kNames[] = {"irk7", "panda"};

Eigen::VectorXd sampleQ(int m) {
  Eigen::VectorXd q(m);
  for (int i = 0; i < m; ++i) q[i] = 0.3 + 0.1 * i;
  return q;
}

void BM_irk_FkAndTipJacobian(benchmark::State& state) {
  const Robot r = robot(static_cast<int>(state.range(0)));
  if (!std::filesystem::exists(r.urdf)) {
    state.SkipWithError(("missing " + r.urdf).c_str());
    return;
  }
  irk::ModelOptions options;
  options.base_link = r.base;
  options.tip_link = r.tip;
  const irk::RobotModel model = irk::RobotModel::fromUrdfFile(r.urdf, options);
  irk::KinematicsData data(model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.numJoints());
  Eigen::VectorXd q = sampleQ(model.numJoints());
  for (auto _ : state) {
    q[0] += 1e-9;  // keep the input changing
    irk::forwardKinematics(model, data, q);
    irk::frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(kNames[state.range(0)]);
}

void BM_kdl_FkAndTipJacobian(benchmark::State& state) {
  const Robot r = robot(static_cast<int>(state.range(0)));
  if (!std::filesystem::exists(r.urdf)) {
    state.SkipWithError(("missing " + r.urdf).c_str());
    return;
  }
  const KDL::Chain chain = irk::reference::kdlChainFromUrdf(r.urdf, r.base, r.tip);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::JntArray q(chain.getNrOfJoints());
  q.data = sampleQ(static_cast<int>(chain.getNrOfJoints()));
  KDL::Frame frame;
  KDL::Jacobian J(chain.getNrOfJoints());
  for (auto _ : state) {
    q(0) += 1e-9;
    fk.JntToCart(q, frame);
    jac.JntToJac(q, J);
    benchmark::DoNotOptimize(J.data.data());
    benchmark::DoNotOptimize(&frame);
    benchmark::ClobberMemory();
  }
  state.SetLabel(kNames[state.range(0)]);
}

BENCHMARK(BM_irk_FkAndTipJacobian)->Arg(0)->Arg(1);
BENCHMARK(BM_kdl_FkAndTipJacobian)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
