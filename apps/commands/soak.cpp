#include "soak.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <unistd.h>

#include "irk/errors.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/output.hpp"
#include "run.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/text.hpp"
#include "soak_scene.hpp"

namespace irk::apps {
namespace {

// Every report irk soak writes holds this: only such a file may be replaced.
constexpr const char* kSoakMarker = "\"written_by\": \"irk soak\"";

constexpr double kInf = std::numeric_limits<double>::infinity();

double residentMiB() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace

bool clearanceDropIsReported(const StepResult& r, Rung previous_rung, double d, double previous_d) {
  // Holding or recovering (the clearance does not shrink, at what the joint limits allow) counts as
  // said: the step's result carries the clearance (min_distance) and its rows push outward. A dip
  // below 10 um in one cycle is the row's linearization error (curvature of the distance over one
  // step), not an approach.
  return (r.min_distance <= d + 1e-12) &&
         (r.rung == Rung::kObstaclesSoftened || r.rung == Rung::kBrake || previous_rung == Rung::kObstaclesSoftened ||
          previous_rung == Rung::kBrake || (r.binding & kBindObstacle) != 0 || d > previous_d - 1e-5);
}

bool SoakReport::passed() const {
  return nan_commands == 0 && max_position_excess <= 1e-9 && max_velocity_excess <= 1e-9 &&
         max_acceleration_excess <= 1e-9 && max_jerk_excess <= 1e-6 && steps_inside_safety_unreported == 0;
}

nlohmann::json SoakReport::toJson() const {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["robot"] = robot;
  j["cycles"] = cycles;
  j["seed"] = seed;
  j["simulated_s"] = simulated_s;
  j["wall_s"] = wall_s;
  j["targets"] = targets;
  j["acceleration_limit_added"] = acceleration_limit_added;
  j["nan_commands"] = nan_commands;
  j["max_position_excess"] = max_position_excess;
  j["max_velocity_excess"] = max_velocity_excess;
  j["max_acceleration_excess"] = max_acceleration_excess;
  j["jerk_limit_added"] = jerk_limit_added;
  j["max_jerk_excess"] = max_jerk_excess;
  j["jerk_rms"] = jerk_rms;
  j["jerk_max"] = jerk_max;
  j["acceleration_reversals"] = acceleration_reversals;
  j["acceleration_reversals_unforced"] = acceleration_reversals_unforced;
  j["min_clearance"] = std::isfinite(min_clearance) ? min_clearance : -1.0;
  j["safety_distance"] = safety_distance;
  j["obstacles_start_clearance"] = start_clearance;
  j["obstacle_reach"] = obstacle_reach;
  j["steps_inside_safety"] = steps_inside_safety;
  j["steps_inside_safety_reported"] = steps_inside_safety_reported;
  j["steps_inside_safety_unreported"] = steps_inside_safety_unreported;
  for (int k = 0; k < 4; ++k) j["steps_per_rung"][to_string(static_cast<Rung>(k))] = steps_per_rung[static_cast<std::size_t>(k)];
  j["resident_mib"] = {{"after_warmup", resident_mib_after_warmup},
                       {"max_after_warmup", resident_mib_max},
                       {"growth", resident_mib_max - resident_mib_after_warmup}};
  j["step_us"] = {{"median", step_us_median}, {"p99", step_us_p99}, {"max", step_us_max},
                  {"over_20x_median", steps_over_20x_median}};
  for (int k = 0; k < 4; ++k) {
    j["step_us"]["by_rung"][to_string(static_cast<Rung>(k))] = {
        {"median", step_us_median_by_rung[static_cast<std::size_t>(k)]},
        {"p99", step_us_p99_by_rung[static_cast<std::size_t>(k)]}};
  }
  j["cycle_us"] = {{"median", cycle_us_median}, {"p99", cycle_us_p99}, {"max", cycle_us_max}};
  j["passed"] = passed();
  return j;
}

void SoakReport::print(std::ostream& out) const {
  out << "soak " << scenario << " (" << robot << "): " << cycles << " cycles (" << fixed(simulated_s, 0)
      << " s simulated) in " << fixed(wall_s, 1) << " s, " << targets << " targets, seed " << seed << "\n"
      << "  NaN commands " << nan_commands << "; limit excess after integration: position " << max_position_excess
      << ", velocity " << max_velocity_excess << ", acceleration " << max_acceleration_excess << " (allowed 1e-9)"
      << ", jerk " << max_jerk_excess << " (allowed 1e-6)\n"
      << "  jerk rms " << fixed(jerk_rms, 0) << ", max " << fixed(jerk_max, 0) << "; acceleration reversals "
      << acceleration_reversals << " (" << acceleration_reversals_unforced << " neither a position bound nor a safety row forced)\n"
      << "  min clearance " << fixed(min_clearance, 4) << " m (d_S " << safety_distance
      << "); the moving obstacles start " << fixed(start_clearance, 3) << " m or more from the arm (d_S + sigma2 "
      << obstacle_reach << "); steps inside d_S by > 1 mm: " << steps_inside_safety << ", reported by the step "
      << steps_inside_safety_reported << ", unreported " << steps_inside_safety_unreported << "\n"
      << "  rungs hard/relaxed/softened/brake " << steps_per_rung[0] << "/" << steps_per_rung[1] << "/"
      << steps_per_rung[2] << "/" << steps_per_rung[3] << "\n"
      << "  resident memory after warm-up " << fixed(resident_mib_after_warmup, 1) << " MiB, max after "
      << fixed(resident_mib_max, 1) << " MiB\n"
      << "  step us: median " << fixed(step_us_median, 2) << ", p99 " << fixed(step_us_p99, 2) << ", max "
      << fixed(step_us_max, 1) << "; full cycle (proximity + step) median " << fixed(cycle_us_median, 2) << ", p99 "
      << fixed(cycle_us_p99, 2) << ", max " << fixed(cycle_us_max, 1) << "\n"
      << "  step us by rung, median / p99:";
  const char* separator = " ";
  for (std::size_t k = 0; k < 4; ++k) {
    if (steps_per_rung[k] == 0) continue;
    out << std::exchange(separator, ", ") << to_string(static_cast<Rung>(k)) << " " << fixed(step_us_median_by_rung[k], 2) << " / "
        << fixed(step_us_p99_by_rung[k], 2);
  }
  out << "; steps over 20x the median " << steps_over_20x_median << "\n"
      << (passed() ? "  passed\n" : "  FAILED\n");
}

SoakReport runSoak(const SoakArgs& args, std::ostream& out) {
  if (args.cycles < kMinSoakCycles || args.cycles > kMaxSoakCycles) {
    throw InputError("--cycles " + std::to_string(args.cycles) + ": expected a whole number from " +
                     std::to_string(kMinSoakCycles) + " to " + std::to_string(kMaxSoakCycles));
  }
  if (!(args.acceleration > 0.0 && std::isfinite(args.acceleration))) throw InputError("--acceleration: expected a value > 0");
  if (args.jerk && !(*args.jerk > 0.0 && std::isfinite(*args.jerk))) {
    throw InputError("--jerk " + formatNumber(*args.jerk) + ": " + expectedPositive(*args.jerk));
  }
  bool jerk_added = false;
  Scenario s = readScenario(args.scenario);
  // Checked before the cycles: a soak of minutes never ends in "cannot write" or replaces a user's file.
  std::optional<OutputFile> report;
  if (!args.json.empty()) report.emplace(args.json, "--json", kSoakMarker, args.force, s.inputs);
  // Joints without an acceleration limit get one, so that the acceleration check means something.
  bool acceleration_added = false;
  {
    ModelOptions mo = chainAndLimitOptions(*s.model);
    for (const Joint& j : s.model->joints()) {
      if (!std::isfinite(j.limits.acceleration)) {
        mo.acceleration_limits[j.name] = args.acceleration;
        acceleration_added = true;
      }
      if (!std::isfinite(j.limits.jerk) && args.jerk) {
        mo.jerk_limits[j.name] = *args.jerk;
        jerk_added = true;
      }
    }
    if (acceleration_added || jerk_added) s.model = std::make_unique<RobotModel>(RobotModel::fromUrdfFile(s.urdf, mo));
  }
  const RobotModel& model = *s.model;
  const int m = model.numJoints();
  const double dt = s.controller.dt;
  const double d_s = s.controller.vpcm.safety_distance;
  std::mt19937_64 rng(args.seed);

  KinematicsData probe(model);
  // The scene's scale: the reach from the first joint, and how far the arm extends at its start.
  forwardKinematics(model, probe, s.initial_q);
  const Eigen::Vector3d base = probe.jointOrigins().col(0);
  const double reach = tipReach(model, base, rng);
  SoakScene scene(model, s, base, reach, armExtent(model, s.initial_q, base),
                  static_cast<double>(args.cycles) * dt + 1.0, rng);
  RandomTargets targets(model, rng);
  const double start_clearance = scene.clearanceBound(probe, 0.0);

  auto controller = makeController(model, "irk", s.controller, s.baseline);
  Eigen::VectorXd q = s.initial_q, qdot_prev = Eigen::VectorXd::Zero(m);
  std::vector<Witness> witnesses;
  auto step_us = std::make_unique<TimeHistogram>(), cycle_us = std::make_unique<TimeHistogram>();
  auto step_us_by_rung = std::make_unique<std::array<TimeHistogram, 4>>();
  long nan_commands = 0, below_ds = 0, below_ds_reported = 0, below_ds_unreported = 0;
  // The metrics simulate() computes, from the same accumulator: rungs, clearance, limit use.
  MetricsAccumulator metrics(model, dt, d_s, 0.0);
  Eigen::VectorXd qdot_prev2 = qdot_prev;
  double rss_after_warmup = 0.0, rss_max = 0.0;
  const long warmup = std::max(1000L, args.cycles / 10);
  Rung previous_rung = Rung::kHard;
  double previous_d = kInf;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < args.cycles; ++k) {
    const double t = static_cast<double>(k) * dt;
    scene.update(t, q);
    const TaskReference reference = targets.at(t, q);
    const auto c0 = std::chrono::steady_clock::now();
    forwardKinematics(model, probe, q);
    witnesses.clear();
    scene.witnesses(probe, t, witnesses);
    const auto c1 = std::chrono::steady_clock::now();
    const StepResult& r = controller->step(q, qdot_prev, reference, witnesses);
    const auto c2 = std::chrono::steady_clock::now();
    const double step_time_us = std::chrono::duration<double, std::micro>(c2 - c1).count();
    step_us->add(step_time_us);
    (*step_us_by_rung)[static_cast<std::size_t>(r.rung)].add(step_time_us);
    cycle_us->add(std::chrono::duration<double, std::micro>(c2 - c0).count());

    if (!r.qdot.allFinite()) {
      ++nan_commands;
      break;
    }
    metrics.addCommand(r, qdot_prev, qdot_prev2, witnesses);
    double d = kInf;
    for (const Witness& w : witnesses) d = std::min(d, w.distance);
    if (d < d_s - 1e-3) {
      // Inside d_S by more than a millimetre: the step must say so (softened rows, brake, or an
      // active obstacle row moving the arm out), in this step or the one before.
      ++below_ds;
      (clearanceDropIsReported(r, previous_rung, d, previous_d) ? below_ds_reported : below_ds_unreported)++;
    }
    previous_rung = r.rung;
    previous_d = d;
    q += r.qdot * dt;
    qdot_prev2 = qdot_prev;
    qdot_prev = r.qdot;
    metrics.addState(q);
    if (k == warmup) rss_after_warmup = residentMiB();
    if (k > warmup && k % 1000 == 0) rss_max = std::max(rss_max, residentMiB());
    if (k > 0 && k % std::max(1L, args.cycles / 10) == 0) {
      out << "  " << k << " cycles, " << fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1)
          << " s, resident " << fixed(residentMiB(), 1) << " MiB\n" << std::flush;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rss_max = std::max(rss_max, residentMiB());

  SoakReport rep;
  rep.scenario = s.name;
  rep.robot = model.name();
  rep.cycles = static_cast<long>(step_us->count());
  rep.seed = args.seed;
  rep.simulated_s = static_cast<double>(step_us->count()) * dt;
  rep.wall_s = wall;
  rep.targets = targets.count();
  rep.acceleration_limit_added = acceleration_added;
  rep.jerk_limit_added = jerk_added;
  rep.nan_commands = nan_commands;
  const Metrics mt = metrics.finish();
  rep.max_position_excess = mt.max_position_violation;
  rep.max_velocity_excess = std::max(0.0, mt.max_velocity_excess);
  rep.max_acceleration_excess = std::max(0.0, mt.max_acceleration_excess);
  rep.max_jerk_excess = std::max(0.0, mt.max_jerk_excess);
  rep.jerk_rms = mt.jerk_rms;
  rep.jerk_max = mt.jerk_max_after_settle;
  rep.acceleration_reversals = static_cast<long>(mt.acceleration_reversals);
  rep.acceleration_reversals_unforced = static_cast<long>(mt.acceleration_reversals_unforced);
  rep.min_clearance = mt.min_clearance;
  rep.safety_distance = d_s;
  rep.obstacle_reach = s.controller.vpcm.reach();
  rep.start_clearance = start_clearance;
  rep.steps_inside_safety = below_ds;
  rep.steps_inside_safety_reported = below_ds_reported;
  rep.steps_inside_safety_unreported = below_ds_unreported;
  for (std::size_t k = 0; k < 4; ++k) rep.steps_per_rung[k] = static_cast<long>(mt.steps_per_rung[k]);
  rep.resident_mib_after_warmup = rss_after_warmup;
  rep.resident_mib_max = rss_max;
  rep.step_us_median = step_us->percentile(0.5), rep.step_us_p99 = step_us->percentile(0.99);
  rep.step_us_max = step_us->percentile(1.0);
  for (std::size_t k = 0; k < 4; ++k) {
    rep.step_us_median_by_rung[k] = (*step_us_by_rung)[k].percentile(0.5);
    rep.step_us_p99_by_rung[k] = (*step_us_by_rung)[k].percentile(0.99);
  }
  rep.steps_over_20x_median = static_cast<long>(step_us->countAbove(20.0 * rep.step_us_median));
  rep.cycle_us_median = cycle_us->percentile(0.5), rep.cycle_us_p99 = cycle_us->percentile(0.99);
  rep.cycle_us_max = cycle_us->percentile(1.0);
  rep.print(out);
  if (report) {
    nlohmann::json file = rep.toJson();
    file["written_by"] = "irk soak";
    report->write(jsonText(file));
  }
  return rep;
}

}  // namespace irk::apps
