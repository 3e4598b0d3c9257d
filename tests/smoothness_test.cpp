// Smooth commands on every shipped obstacle scenario: no acceleration reversal with irk's default
// jerk limit (none given in the files), and, with jerk limits, every command within them while the
// safety distance and every other limit hold.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "irk/baselines.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/scenario.hpp"
#include "support/log_smoothness.hpp"
#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk::apps {
namespace {

namespace fs = std::filesystem;

// The shipped scenarios with obstacles (the shared-robot ones only where ../shared is present).
std::vector<std::string> obstacleScenarios() {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(test::projectDir() + "/data/scenarios")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".yaml" || name.find("replay") != std::string::npos) continue;
    if (name.rfind("shared_", 0) == 0 && test::sharedDir().empty()) continue;
    if (readScenario(entry.path().string()).obstacles.empty()) continue;
    out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The clearance irk must keep: d_S, or the start's clearance when the scene starts inside d_S
// (paper_example2); none without VPCM (the *_no_avoidance scenarios).
double clearanceToKeep(const Scenario& s) {
  if (!s.controller.vpcm.enabled) return -1e9;
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  KinematicsData data(*s.model);
  forwardKinematics(*s.model, data, s.initial_q);
  std::vector<Witness> w;
  proximity.compute(data, 0.0, w);
  double start = 1e9;
  for (const Witness& x : w) start = std::min(start, x.distance);
  return std::min(s.controller.vpcm.safety_distance, start) - 1e-3;
}

// The run's own counters against the same measures recomputed from its per-step commands (the
// q̇ the CSV holds): a counter that missed reversals or mismeasured the jerk would pass the checks
// below on its word alone.
void expectCountersMatchTheLog(const SimulationResult& run, const RobotModel& model, double dt, double settle_time,
                               const std::string& what) {
  std::vector<Eigen::VectorXd> qdot;
  std::vector<unsigned> binding;
  for (const LogRow& row : run.log) qdot.push_back(row.qdot), binding.push_back(row.binding);
  const test::LogSmoothness log = test::smoothnessOf(qdot, binding, model, dt, settle_time);
  const Metrics& m = run.metrics;
  EXPECT_EQ(m.acceleration_reversals, log.reversals) << what;
  EXPECT_EQ(m.acceleration_reversals_unforced, log.reversals_unforced) << what;
  EXPECT_NEAR(m.first_reversal_time, log.first_reversal_time, 1e-12) << what;
  EXPECT_NEAR(m.max_jerk_ratio, log.max_jerk_ratio, 1e-9 * std::max(1.0, log.max_jerk_ratio)) << what;
  EXPECT_NEAR(m.jerk_max_after_settle, log.jerk_max_after_settle, 1e-9 * std::max(1.0, log.jerk_max_after_settle)) << what;
}

Metrics runIrk(const Scenario& s, const RobotModel& model, const ControllerOptions& controller) {
  geometry::Proximity proximity(model, s.obstacles, s.proximity);
  const WitnessProvider witnesses = [&](double t, const RobotModel&, const KinematicsData& data,
                                        std::vector<Witness>& w) { proximity.compute(data, t, w); };
  auto irk = makeController(model, "irk", controller, s.baseline);
  SimulationOptions options = s.simulation;
  options.keep_log = true;
  const SimulationResult run = simulate(model, *irk, *s.trajectory, witnesses, s.initial_q, options);
  EXPECT_EQ(static_cast<std::int64_t>(run.log.size()), run.metrics.steps) << s.name;
  expectCountersMatchTheLog(run, model, options.dt, options.settle_time, s.name);
  return run.metrics;
}
Metrics runIrk(const Scenario& s, const RobotModel& model) { return runIrk(s, model, s.controller); }

TEST(Smoothness, NoShippedObstacleScenarioHasAnAccelerationReversal) {
  // A reversal: q̈ of two consecutive steps of opposite signs, both above 50 % of the limit. None
  // of the files gives a jerk limit (the Panda's joint_limits.yaml has its own): irk's default one
  // lets a joint's acceleration change by half its limit a step, so no step can reverse it. Before
  // it, irk7_shelf had 14 and the table-top capture (shared_irk7_table_mug) 26, 9 of them
  // unforced: a voxel of the mug that is the nearest of no section of a link for a few steps has
  // no row, the arm accelerates toward it at the limit, and when its row is back the acceleration
  // box cannot undo the approach in one step (docs/method.md, "Smooth commands and jerk limits").
  const std::vector<std::string> files = obstacleScenarios();
  ASSERT_GE(files.size(), 5u);
  for (const std::string& file : files) {
    const Scenario s = readScenario(file);
    ASSERT_TRUE(s.controller.default_jerk_limit) << file;
    const Metrics m = runIrk(s, *s.model);
    EXPECT_EQ(m.acceleration_reversals, 0) << file << " first at t = " << m.first_reversal_time;
    EXPECT_GE(m.min_clearance, clearanceToKeep(s)) << file;
    EXPECT_LE(m.max_acceleration_excess, 1e-6) << file;
    EXPECT_EQ(m.steps_per_rung[static_cast<int>(Rung::kBrake)], 0) << file;
  }
  IRK_SKIPPED_WITHOUT_SHARED("the shared_ scenarios (among them the table-top capture)");
}

TEST(Smoothness, InThePhysicsTooNoShippedArmScenarioHasAReversalOrATorqueSpike) {
  // The same files run in MuJoCo (plant: mujoco; each its own plant section where it has one): the
  // commands irk sends the servos have no acceleration reversal, and no joint's torque rises faster
  // than its effort in 10 ms (PhysicsMetrics::torque_spike_steps), with no jerk limit given.
  int ran = 0;
  for (const std::string& file : obstacleScenarios()) {
    const std::string name = fs::path(file).filename().string();
    if (name.rfind("irk7_", 0) != 0 && name.rfind("shared_", 0) != 0) continue;  // the paper's planar arms: no inertias
    Scenario s = readScenario(file);
    s.plant = "mujoco";
    s.methods = {"irk"};
    geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
    const WitnessProvider witnesses = [&](double t, const RobotModel&, const KinematicsData& data,
                                          std::vector<Witness>& w) { proximity.compute(data, t, w); };
    const ScenarioRun run = runScenarioMethods(s, witnesses);
    const nlohmann::json& irk = run.summary.at("methods").at("irk");
    // null: the robot has no acceleration limits, against which a reversal is counted.
    if (!irk.at("acceleration_reversals").is_null()) EXPECT_EQ(irk.at("acceleration_reversals").get<int>(), 0) << name;
    EXPECT_EQ(irk.at("physics").at("torque_spike_steps").get<int>(), 0) << name;
    EXPECT_LE(irk.at("physics").at("max_torque_rate_ratio").get<double>(), 1.0) << name;
    EXPECT_EQ(irk.at("physics").at("contacts").get<int>(), 0) << name;
    ++ran;
  }
  EXPECT_GE(ran, 5);
  IRK_SKIPPED_WITHOUT_SHARED("the shared_ scenarios (Panda's real inertias among them)");
}

TEST(Smoothness, WithoutTheDefaultJerkLimitTheShelfAndTheTableTopReverseAgain) {
  // default_jerk_limit: false is the method as it was before the default (its CSVs bit for bit):
  // the reversals it removes are there again, and the run's counters are those of its commands.
  std::vector<std::string> files = {test::projectDir() + "/data/scenarios/irk7_shelf.yaml"};
  if (!test::sharedDir().empty()) files.push_back(test::projectDir() + "/data/scenarios/shared_irk7_table_mug.yaml");
  for (const std::string& file : files) {
    const Scenario s = readScenario(file);
    ControllerOptions off = s.controller;
    off.default_jerk_limit = false;
    const Metrics m = runIrk(s, *s.model, off);
    EXPECT_GE(m.acceleration_reversals, 10) << file;  // measured: shelf 14, table top 26
    EXPECT_GE(m.min_clearance, clearanceToKeep(s)) << file;
  }
  IRK_SKIPPED_WITHOUT_SHARED("the table-top capture");
}

// The scenario's robot again, with a jerk limit on every joint: `per_acceleration` times its
// acceleration limit (rad/s³ per rad/s²), or `fallback` where it has none.
RobotModel withJerkLimits(const Scenario& s, double per_acceleration, double fallback) {
  ModelOptions options = chainAndLimitOptions(*s.model);
  for (const Joint& j : s.model->joints()) {
    options.jerk_limits[j.name] =
        std::isfinite(j.limits.acceleration) ? per_acceleration * j.limits.acceleration : fallback;
  }
  return RobotModel::fromUrdfFile(s.urdf, options);
}

TEST(Smoothness, WithJerkLimitsEveryCommandKeepsThemAndEveryOtherLimitAndTheSafetyDistance) {
  for (const std::string& file : obstacleScenarios()) {
    const Scenario s = readScenario(file);
    for (const double per_acceleration : {100.0, 500.0}) {
      const RobotModel model = withJerkLimits(s, per_acceleration, 2000.0);
      const Metrics m = runIrk(s, model);
      const std::string what = file + " jerk " + std::to_string(per_acceleration) + " q̈_max";
      EXPECT_LE(m.max_jerk_ratio, 1.0 + 1e-6) << what;
      EXPECT_EQ(m.acceleration_reversals, 0) << what;  // a reversal needs a jerk of q̈_max/Δt
      EXPECT_LE(m.max_velocity_excess, 1e-9) << what;
      EXPECT_LE(m.max_acceleration_excess, 1e-6) << what;
      EXPECT_LE(m.max_position_violation, 1e-9) << what;
      EXPECT_GE(m.min_clearance, clearanceToKeep(s)) << what;
      EXPECT_EQ(m.invalid_input_steps, 0) << what;
      EXPECT_EQ(m.steps_per_rung[static_cast<int>(Rung::kBrake)], 0) << what;
    }
  }
  IRK_SKIPPED_WITHOUT_SHARED("the shared_ scenarios");
}

TEST(LinkShapes, OnTheShelfCloudTheConvexHullsGiveWayLessThanOneCapsulePerLink) {
  // irk7_shelf: the goal lies inside d_S of the shelf, so the arm stops short of it; how short
  // depends on how loosely its link shapes enclose the links.
  Scenario s = readScenario(test::projectDir() + "/data/scenarios/irk7_shelf.yaml");
  std::map<geometry::LinkGeometry, double> give_way;
  for (const auto kind : {geometry::LinkGeometry::kCapsule, geometry::LinkGeometry::kCapsules, geometry::LinkGeometry::kConvex}) {
    s.proximity.link_geometry = kind;
    const Metrics m = runIrk(s, *s.model);
    give_way[kind] = m.position_error_max;
    EXPECT_GE(m.min_clearance, s.controller.vpcm.safety_distance - 1e-3) << geometry::to_string(kind);
    EXPECT_EQ(m.steps_per_rung[static_cast<int>(Rung::kBrake)], 0) << geometry::to_string(kind);
  }
  // Measured: capsule 85 mm, convex 55 mm.
  EXPECT_LT(give_way[geometry::LinkGeometry::kConvex], give_way[geometry::LinkGeometry::kCapsule] - 0.01);
  EXPECT_LT(give_way[geometry::LinkGeometry::kCapsules], give_way[geometry::LinkGeometry::kCapsule] + 1e-3);
}

// The binding bits of a CSV `binding` cell ("none", "velocity+obstacle", ...: README).
unsigned bindingOf(const std::string& cell) {
  static const char* names[] = {"position", "velocity", "acceleration", "obstacle", "escape", "jerk"};
  unsigned bits = 0;
  std::stringstream parts(cell);
  for (std::string part; std::getline(parts, part, '+');) {
    for (unsigned k = 0; k < 6; ++k) bits |= part == names[k] ? 1u << k : 0u;
  }
  return bits;
}

// irk7_shelf.yaml with `default_jerk_limit: false` (and its paths made absolute), written to `dir`.
std::string shelfWithoutTheDefaultJerkLimit(const fs::path& dir) {
  std::ifstream in(test::projectDir() + "/data/scenarios/irk7_shelf.yaml");
  std::stringstream text;
  for (std::string line; std::getline(in, line);) {
    for (const auto& [relative, absolute] : {std::pair<std::string, std::string>{"../../robots/", "/robots/"},
                                             {"../pointclouds/", "/data/pointclouds/"}}) {
      if (const auto at = line.find(relative); at != std::string::npos) {
        line.replace(at, relative.size(), test::projectDir() + absolute);
      }
    }
    text << line << "\n";
    if (line == "controller:") text << "  default_jerk_limit: false\n";
  }
  fs::create_directories(dir);
  const fs::path file = dir / "irk7_shelf_no_default_jerk.yaml";
  std::ofstream(file) << text.str();
  return file.string();
}

TEST(Smoothness, TheSummaryCountersAreThoseOfTheCsvCommands) {
  // irk run on the shelf without the default jerk limit (it reverses then): summary.json's jerk
  // and reversal figures against the CSV's q̇ and binding columns.
  const fs::path out = fs::temp_directory_path() / ("irk_smoothness_" + std::to_string(::getpid()));
  const fs::path inputs = out.string() + "_in";
  const std::string file = shelfWithoutTheDefaultJerkLimit(inputs);
  const Scenario s = readScenario(file);
  ASSERT_FALSE(s.controller.default_jerk_limit);
  const auto r = test::irk({"run", file, "-o", out.string(), "--methods", "irk", "--force"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(out / "irk.csv");
  std::string line, cell;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const int m = s.model->numJoints();
  std::vector<Eigen::VectorXd> qdot;
  std::vector<unsigned> binding;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    for (std::stringstream row(line); std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), header.size());
    Eigen::VectorXd v(m);
    for (int i = 0; i < m; ++i) v[i] = std::stod(cells.at(column("qdot" + std::to_string(i))));
    qdot.push_back(v);
    binding.push_back(bindingOf(cells.at(column("binding"))));
  }
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out / "summary.json"))["methods"]["irk"];
  const test::LogSmoothness log = test::smoothnessOf(qdot, binding, *s.model, s.controller.dt, s.simulation.settle_time);
  EXPECT_EQ(summary["steps"].get<std::size_t>(), qdot.size());
  EXPECT_GT(log.reversals, 0);
  EXPECT_EQ(summary["acceleration_reversals"].get<std::int64_t>(), log.reversals);
  EXPECT_EQ(summary["acceleration_reversals_unforced"].get<std::int64_t>(), log.reversals_unforced);
  EXPECT_NEAR(summary["first_reversal_time"].get<double>(), log.first_reversal_time, 1e-12);
  EXPECT_NEAR(summary["jerk_max_after_settle"].get<double>(), log.jerk_max_after_settle, 1e-9 * log.jerk_max_after_settle);
  EXPECT_TRUE(summary["max_jerk_ratio"].is_null());  // irk7 has no jerk limits
  fs::remove_all(out);
  fs::remove_all(inputs);
}

}  // namespace
}  // namespace irk::apps
