#include "scenario_perception.hpp"

#include <algorithm>
#include <cmath>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "irk/rotation.hpp"
#include "irk/scenario/checks.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/text.hpp"
#include "irk/scenario/stale_guard.hpp"

namespace irk::detail {
namespace {

// A whole number within the table's range (the range first, so that every door says the same for
// a value outside it).
int wholeNumber(const YamlMap& c, const OptionRange& range, int fallback) {
  const double v = c.number(range, fallback);
  if (v != std::floor(v)) c.fail(range.key(), "expected a whole number, got " + formatNumber(v));
  return static_cast<int>(v);
}

// The camera's own validate() (the one check of every door), its complaint put at the key it names:
// "DepthCameraOptions.max_range: expected more than ..." is camera.max_range's error.
void validateAtKeys(const YamlMap& c, const DepthCameraOptions& o) {
  try {
    o.validate();
  } catch (const InputError& e) {
    const std::string what = e.what(), prefix = "DepthCameraOptions.";
    if (what.rfind(prefix, 0) != 0) throw;
    const std::size_t end = what.find_first_of(" :", prefix.size());
    const std::string field = what.substr(prefix.size(), end - prefix.size());
    std::string rest = what.substr(end);
    rest.erase(0, rest.find_first_not_of(": "));
    c.fail(field, rest);
  }
}

// camera.stale_after: as irk replay's --stale-after, (0, 3600] s and at least one control period.
void readStaleAfter(const YamlMap& c, Perception& p, double dt) {
  if (!c.has("stale_after")) return;
  const double v = c.number("stale_after");
  if (!(v > 0.0 && v <= 3600.0)) {
    c.fail("stale_after", "expected a time in (0, 3600] s (leave it out for the default, four frame intervals), got " +
                              formatNumber(v));
  }
  if (v < dt) {
    c.fail("stale_after", "shorter than one control period (controller.dt " + formatNumber(dt) +
                              " s), so every map would be stale: expected at least dt, got " + formatNumber(v));
  }
  p.stale_after = v;
}

void readCamera(const YamlMap& c, Perception& p, double dt) {
  DepthCameraOptions& o = p.camera;
  o.position = c.vector("position", o.position, 3);
  if (c.has("rpy") && c.has("look_at")) {
    c.fail("look_at", "the camera's pose is its position with rpy or with look_at, not both (rpy is given too)");
  }
  if (c.has("rpy")) {
    o.rpy = c.vector("rpy", 3);
    o.look_at.reset();
  } else {
    o.look_at = c.vector("look_at", Eigen::Vector3d::Zero(), 3);
  }
  o.width = wholeNumber(c, ranges::kCameraWidth, o.width);
  o.height = wholeNumber(c, ranges::kCameraHeight, o.height);
  o.horizontal_fov = c.number(ranges::kCameraFov, o.horizontal_fov);
  o.rate = c.number(ranges::kCameraRate, o.rate);
  o.min_range = c.number(ranges::kCameraMinRange, o.min_range);
  o.max_range = c.number(ranges::kCameraMaxRange, o.max_range);
  o.noise = c.number(ranges::kCameraNoise, o.noise);
  o.seed = static_cast<std::uint64_t>(c.integer("seed", 1, 0, 2147483647));
  p.resolution = c.number(ranges::kCloudResolution, p.resolution);
  p.ray_casting = c.boolean("ray_casting", p.ray_casting);
  readStaleAfter(c, p, dt);
  c.rejectUnknown();
  validateAtKeys(c, o);
}

void readSelfFilter(const YamlMap& top, Perception& p) {
  if (!top.has("self_filter")) return;
  if (top.node("self_filter").IsScalar()) {
    if (!top.boolean("self_filter", true)) p.self_filter.reset();
    return;
  }
  const YamlMap f = top.map("self_filter");
  p.self_filter->padding = f.number(ranges::kSelfFilterPadding, p.self_filter->padding);
  f.rejectUnknown();
}

// A camera whose rays alone would make the run much slower than real time: a warning with the
// estimate (a ray costs about 0.57 µs on primitives: irk bench's 11 ms for 160x120; meshes cost more).
void costWarning(Scenario& s) {
  constexpr double kSecondsPerRay = 0.57e-6, kWarnAbove = 10.0;
  const DepthCameraOptions& c = s.perception.camera;
  const double frames_per_second = std::min(c.rate, 1.0 / s.controller.dt);  // at most one a step
  const double rays = static_cast<double>(c.width) * c.height;
  const double slower = rays * frames_per_second * kSecondsPerRay;
  if (!(slower > kWarnAbove)) return;
  s.warnings.push_back(s.file + ": camera: " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                       " rays at " + formatNumber(frames_per_second) + " frames a second: the rays alone make the run "
                       "about " + fixed(slower, 0) + " times slower than real time (about 0.57 us a ray on primitives)");
}

// "is read only with perception: camera" for a camera key of an exact scenario.
void refuseWithoutCamera(const YamlMap& top, const std::string& key) {
  if (top.has(key)) top.fail(key, "is read only with perception: camera (perception is exact)");
}

}  // namespace

void readPerception(const YamlMap& top, Scenario& s) {
  Perception& p = s.perception;
  p.kind = top.choice("perception", "exact", {"exact", "camera"});
  if (!p.isCamera()) {
    refuseWithoutCamera(top, "camera");
    refuseWithoutCamera(top, "self_filter");
    return;
  }
  if (const std::string problem = perceptionPlantProblem(p, s.plant); !problem.empty()) {
    top.fail("perception", problem.substr(problem.find(' ') + 1));  // after "perception: "
  }
  if (top.has("camera")) readCamera(top.map("camera"), p, s.controller.dt);
  readSelfFilter(top, p);
  costWarning(s);
}

void checkPerception(const Scenario& s) {
  if (const std::string problem = perceptionPlantProblem(s.perception, s.plant); !problem.empty()) {
    throw InputError((s.file.empty() ? std::string("the scenario") : s.file) + ": " + problem);
  }
}

namespace {

geometry::OccupancyMapOptions mapOptions(const Perception& p) {
  geometry::OccupancyMapOptions o;
  o.resolution = p.resolution;
  o.mode = p.ray_casting ? geometry::InsertMode::kRayCasting : geometry::InsertMode::kOccupiedOnly;
  return o;
}

std::optional<geometry::SelfFilter> selfFilterOf(const Scenario& s) {
  if (!s.perception.self_filter) return std::nullopt;
  return geometry::SelfFilter(*s.model, *s.perception.self_filter);
}

// The camera's map as the one obstacle the controller knows.
std::vector<geometry::Obstacle> cameraObstacle(const geometry::OccupancyMapOptions& o) {
  return {geometry::Obstacle::fromCloud("camera", std::make_shared<geometry::OccupancyMap>(o),
                                        geometry::Motion::fixed(Eigen::Isometry3d::Identity()))};
}

// Mean and max of one count over the frames.
template <class Count>
nlohmann::json meanAndMax(const CameraFrameLog& log, Count count) {
  double sum = 0.0, most = 0.0;
  for (const CameraFrameLog::Entry& e : log.frames) {
    const auto v = static_cast<double>(count(e));
    sum += v;
    most = std::max(most, v);
  }
  const double n = static_cast<double>(log.frames.size());
  return {{"mean", n > 0 ? sum / n : 0.0}, {"max", most}};
}

}  // namespace

CameraRun::CameraRun(const Scenario& s, const plant::MujocoPlant& plant)
    : s_(s),
      camera_(s.perception.camera),
      map_options_(mapOptions(s.perception)),
      proximity_(*s.model, cameraObstacle(map_options_), s.proximity),
      frames_(proximity_, 0, map_options_, selfFilterOf(s)),
      plant_(plant) {
  // A frame a camera period over the run, each logged without allocating in the loop.
  log_.reserve(static_cast<std::size_t>(camera_.frameAt(runDuration(s))) + 1);
}

WitnessProvider CameraRun::witnesses() {
  const WitnessProvider seen = cameraWitnessProvider(camera_, plant_.scene(), frames_, proximity_, &log_);
  const double limit = s_.perception.staleLimit();
  return [this, seen, limit](double t, const RobotModel& model, const KinematicsData& data, std::vector<Witness>& w) {
    seen(t, model, data, w);
    stale_ = frames_.staleAt(t, limit);
  };
}

std::unique_ptr<VelocityController> CameraRun::guard(std::unique_ptr<VelocityController> inner) {
  return std::make_unique<StaleGuard>(std::move(inner), *s_.model, s_.controller, stale_, braking_);
}

nlohmann::json CameraRun::summary() const {
  const Perception& p = s_.perception;
  const auto unused = std::count_if(log_.frames.begin(), log_.frames.end(), [](const auto& e) { return !e.used; });
  int braked = 0;
  for (const auto& [method, steps] : braking_) braked += steps;
  return {{"kind", "camera"},
          {"frames", log_.frames.size()},
          {"frames_unused", unused},
          {"points_seen_per_frame", meanAndMax(log_, [](const auto& e) { return e.update.points; })},
          {"points_removed_by_self_filter_per_frame",
           p.self_filter ? meanAndMax(log_, [](const auto& e) { return e.update.filtered; }) : nlohmann::json(nullptr)},
          {"points_beyond_reach_per_frame", meanAndMax(log_, [](const auto& e) { return e.update.beyond; })},
          {"braking_steps", braked}};
}

nlohmann::json perceptionJson(const Perception& p) {
  const DepthCameraOptions& c = p.camera;
  const auto point = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json camera = {{"position", point(c.position)},
                           {"width", c.width},
                           {"height", c.height},
                           {"horizontal_fov", c.horizontal_fov},
                           {"rate", c.rate},
                           {"min_range", c.min_range},
                           {"max_range", c.max_range},
                           {"noise", c.noise},
                           {"seed", c.seed},
                           {"resolution", p.resolution},
                           {"ray_casting", p.ray_casting},
                           {"stale_after", p.staleLimit()}};
  if (c.look_at) camera["look_at"] = point(*c.look_at);
  else camera["rpy"] = point(c.rpy);
  return {{"kind", p.kind},
          {"camera", camera},
          {"self_filter", p.self_filter ? nlohmann::json{{"padding", p.self_filter->padding}} : nlohmann::json(nullptr)}};
}

}  // namespace irk::detail

namespace irk {

std::string perceptionPlantProblem(const Perception& perception, const std::string& plant) {
  if (!perception.isCamera() || plant == "mujoco") return {};
  return "perception: camera needs plant: mujoco (the camera casts its rays in the MuJoCo scene), got plant: " + plant;
}

std::string perceptionTable(const ScenarioRun& run) {
  const nlohmann::json& methods = run.summary["methods"];
  std::string table;
  for (const SimulationResult& r : run.results) {
    if (!methods.contains(r.method) || !methods[r.method].contains("perception")) continue;
    const nlohmann::json& p = methods[r.method]["perception"];
    if (table.empty()) {
      table = "\n" + padRight("perception (camera)", 20) + padRight("frames", 8) + padRight("unused", 8) +
              padRight("points mean / max", 20) + padRight("self-filtered mean / max", 26) + "braked steps\n";
    }
    const auto meanMax = [](const nlohmann::json& j) {
      return j.is_null() ? std::string("off")
                         : fixed(j["mean"].get<double>(), 0) + " / " + fixed(j["max"].get<double>(), 0);
    };
    table += padRight(r.method, 20) + padRight(std::to_string(p["frames"].get<long long>()), 8) +
             padRight(std::to_string(p["frames_unused"].get<long long>()), 8) +
             padRight(meanMax(p["points_seen_per_frame"]), 20) +
             padRight(meanMax(p["points_removed_by_self_filter_per_frame"]), 26) +
             std::to_string(p["braking_steps"].get<long long>()) + "\n";
  }
  return table;
}

}  // namespace irk
