#include "scenario.hpp"

#include "irk/kinematics.hpp"

#include "params.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "joint_limits_file.hpp"
#include "yaml_reader.hpp"

namespace irk::apps {

namespace {

Eigen::Isometry3d readPose(const YamlMap& m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = m.vector("position", Eigen::Vector3d::Zero(), 3);
  X.linear() = rotationFromRpy(m.vector("rpy", Eigen::Vector3d::Zero(), 3));
  m.rejectUnknown();
  return X;
}

std::unique_ptr<Trajectory> readTrajectory(const YamlMap& t, const RobotModel& model,
                                           const Eigen::VectorXd& q0, double duration) {
  // The start pose (for orientation defaults): the tip at the initial configuration.
  KinematicsData data(model);
  forwardKinematics(model, data, q0);
  const Eigen::Isometry3d start = linkPose(data, model.tipLink());
  const std::string type = t.choice("type", "", {"circle", "line", "waypoints"});
  std::unique_ptr<Trajectory> out;
  if (type == "circle") {
    const Eigen::Vector3d centre = t.vector("center", 3);
    const double radius = t.number("radius", 0.0, 1e-6, 1e3);
    const double period = t.number("period", 0.0, 1e-3, 1e6);
    const Eigen::Vector3d normal = t.vector("normal", Eigen::Vector3d::UnitZ(), 3);
    const Eigen::Vector3d x_axis = t.vector("x_axis", Eigen::Vector3d::UnitX(), 3);
    const double start_angle = t.number("start_angle", 0.0);
    const std::string direction = t.choice("direction", "ccw", {"ccw", "cw"});
    if (!(normal.norm() > 1e-9)) t.fail("normal", "expected a direction, got the zero vector");
    if (!(x_axis.norm() > 1e-9)) t.fail("x_axis", "expected a direction, got the zero vector");
    if (x_axis.normalized().cross(normal.normalized()).norm() < 1e-6) {
      t.fail("x_axis", "is parallel to the normal: it must lie in the circle's plane");
    }
    if (!(duration > 0.0)) t.fail("type", "a circle needs controller.duration (how long to go round)");
    try {
      out = std::make_unique<CircleTrajectory>(centre, radius, period, normal, x_axis, start_angle,
                                               direction == "ccw", start.linear(), duration);
    } catch (const InputError& e) {
      t.fail("type", e.what());
    }
  } else if (type == "line") {
    if (!(duration > 0.0)) t.fail("type", "a line needs controller.duration (how long to go along it)");
    Eigen::Isometry3d A = start, B = start;
    A.translation() = t.vector("from", 3);
    B.translation() = t.vector("to", 3);
    out = std::make_unique<WaypointTrajectory>(std::vector<double>{0.0, duration},
                                               std::vector<Eigen::Isometry3d>{A, B});
  } else {
    std::vector<double> times;
    std::vector<Eigen::Isometry3d> poses;
    for (const YamlMap& w : t.maps("points")) {
      times.push_back(w.number("time"));
      Eigen::Isometry3d X = start;
      X.translation() = w.vector("position", 3);
      if (w.has("rpy")) X.linear() = rotationFromRpy(w.vector("rpy", 3));
      w.rejectUnknown();
      poses.push_back(X);
    }
    try {
      out = std::make_unique<WaypointTrajectory>(times, poses);
    } catch (const InputError& e) {
      t.fail("points", e.what());
    }
  }
  t.rejectUnknown();
  return out;
}

geometry::Motion readMotion(const YamlMap& o, const Eigen::Isometry3d& pose) {
  if (!o.has("motion")) return geometry::Motion::fixed(pose);
  const YamlMap m = o.map("motion");
  const std::string type = m.choice("type", "static", {"static", "constant_velocity", "waypoints"});
  geometry::Motion motion = geometry::Motion::fixed(pose);
  if (type == "constant_velocity") {
    motion = geometry::Motion::constantVelocity(pose, m.vector("linear", Eigen::Vector3d::Zero(), 3),
                                                m.vector("angular", Eigen::Vector3d::Zero(), 3));
  } else if (type == "waypoints") {
    std::vector<double> times;
    std::vector<Eigen::Isometry3d> poses;
    for (const YamlMap& w : m.maps("points")) {
      times.push_back(w.number("time"));
      poses.push_back(readPose(w));
    }
    try {
      motion = geometry::Motion::waypoints(times, poses);
    } catch (const InputError& e) {
      m.fail("points", e.what());
    }
  }
  m.rejectUnknown();
  return motion;
}

// The keys each shape takes besides name, shape, pose and motion.
const std::map<std::string, std::vector<std::string>>& shapeKeys() {
  static const std::map<std::string, std::vector<std::string>> keys = {
      {"sphere", {"radius"}},
      {"box", {"size"}},
      {"cylinder", {"radius", "length"}},
      {"capsule", {"radius", "length"}},
      {"mesh", {"file", "scale"}},
      {"point_cloud", {"file", "resolution", "insert"}},
  };
  return keys;
}

// A key of another shape is an error that says what this shape takes.
void rejectOtherShapesKeys(const YamlMap& o, const std::string& shape) {
  const std::vector<std::string>& mine = shapeKeys().at(shape);
  for (const auto& [other, keys] : shapeKeys()) {
    for (const std::string& key : keys) {
      if (!o.has(key) || std::find(mine.begin(), mine.end(), key) != mine.end()) continue;
      std::string list;
      for (std::size_t i = 0; i < mine.size(); ++i) list += (i == 0 ? "" : i + 1 == mine.size() ? " and " : ", ") + mine[i];
      o.fail(key, "a " + shape + " takes " + list + ", not " + key);
    }
  }
}

geometry::Obstacle readObstacle(const YamlMap& o) {
  const std::string name = o.text("name");
  const std::string shape =
      o.choice("shape", "", {"sphere", "box", "cylinder", "capsule", "mesh", "point_cloud"});
  rejectOtherShapesKeys(o, shape);
  const Eigen::Isometry3d pose = o.has("pose") ? readPose(o.map("pose")) : Eigen::Isometry3d::Identity();
  const geometry::Motion motion = readMotion(o, pose);
  // The files' own errors name the file; say which key of the scenario named it, and its line.
  const auto fromFile = [&](const std::string& key, const auto& load) {
    try {
      return load();
    } catch (const InputError& e) {
      o.fail(key, e.what());
    }
  };
  geometry::Obstacle out;
  if (shape == "sphere") {
    out = geometry::Obstacle::sphere(name, o.number("radius", 0.0, 1e-6, 1e3), motion);
  } else if (shape == "box") {
    const Eigen::Vector3d size = o.vector("size", 3);
    if ((size.array() <= 0.0).any()) o.fail("size", "expected three sizes > 0");
    out = geometry::Obstacle::box(name, size, motion);
  } else if (shape == "cylinder" || shape == "capsule") {
    const double r = o.number("radius", 0.0, 1e-6, 1e3), l = o.number("length", 0.0, 1e-6, 1e3);
    out = shape == "cylinder" ? geometry::Obstacle::cylinder(name, r, l, motion)
                              : geometry::Obstacle::capsule(name, r, l, motion);
  } else if (shape == "mesh") {
    const std::string file = o.path("file");
    const Eigen::Vector3d scale = o.vector("scale", Eigen::Vector3d::Ones(), 3);
    if ((scale.array() <= 0.0).any()) o.fail("scale", "expected three factors > 0");
    auto mesh = fromFile("file", [&] { return std::make_shared<geometry::Mesh>(geometry::loadMesh(file, scale)); });
    out = geometry::Obstacle::fromMesh(name, std::move(mesh), motion);
  } else {
    const std::string file = o.path("file");
    std::shared_ptr<geometry::OccupancyMap> map;
    geometry::Motion placed = motion;
    if (geometry::OccupancyMap::isMapFile(file)) {
      // An OctoMap file is a map in its own frame, at its own resolution: `pose` (and `motion`)
      // place it; there are no points to insert.
      for (const char* key : {"resolution", "insert"}) {
        if (o.has(key)) {
          o.fail(key, "an OctoMap file (" + std::filesystem::path(file).extension().string() +
                          ") fixes its own resolution and has no points to insert: remove this key");
        }
      }
      map = fromFile("file", [&] { return std::make_shared<geometry::OccupancyMap>(geometry::OccupancyMap::load(file)); });
    } else {
      geometry::OccupancyMapOptions mo;
      mo.resolution = o.number("resolution", 0.02, 1e-3, 1.0);
      mo.mode = o.choice("insert", "occupied_only", {"occupied_only", "ray_casting"}) == "ray_casting"
                    ? geometry::InsertMode::kRayCasting
                    : geometry::InsertMode::kOccupiedOnly;
      const geometry::PointCloud cloud = fromFile("file", [&] { return geometry::readPointCloud(file); });
      map = std::make_shared<geometry::OccupancyMap>(mo);
      if (o.has("motion")) {
        // A moving cloud is a rigid body: voxels in the cloud's own frame, carried by the motion.
        map->insert(cloud, Eigen::Isometry3d::Identity());
      } else {
        // A still cloud is voxelised in the world frame, where it stands at `pose`.
        map->insert(cloud, pose);
        placed = geometry::Motion::fixed(Eigen::Isometry3d::Identity());
      }
    }
    if (map->numOccupied() == 0) {
      o.fail("file", file + ": no valid point (the cloud is empty, or every point is NaN or infinite)");
    }
    out = geometry::Obstacle::fromCloud(name, map, placed);
  }
  o.rejectUnknown();
  return out;
}

}  // namespace

namespace {
Scenario readScenarioFile(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  YamlMap top(root, path, "");
  Scenario s;
  s.file = path;
  s.inputs.push_back(path);
  top.recordPathsInto(&s.inputs);
  s.name = top.text("name", std::filesystem::path(path).stem().string());
  s.description = top.text("description", "");

  const YamlMap robot = top.map("robot");
  ModelOptions mo;
  s.urdf = robot.path("urdf");
  mo.base_link = robot.text("base", "");
  mo.tip_link = robot.text("tip", "");
  if (robot.has("joint_limits")) readJointLimitsFile(robot.path("joint_limits"), mo);
  s.model = std::make_unique<RobotModel>(RobotModel::fromUrdfFile(s.urdf, mo));
  for (const Link& link : s.model->links()) {
    for (const CollisionElement& element : link.collisions) {
      if (!element.mesh_path.empty()) s.inputs.push_back(element.mesh_path);
    }
  }
  const int m = s.model->numJoints();
  const std::string link_geometry = robot.choice("link_geometry", "capsule", {"capsule", "capsules", "convex", "mesh"});
  s.proximity.link_geometry = geometry::linkGeometryFromString(link_geometry);
  s.initial_q = robot.vector("initial_q", s.model->neutralConfiguration(), m);
  // A start outside the limits is allowed: the joint bounds bring it back and say so.
  robot.rejectUnknown();

  const YamlMap c = top.map("controller");
  ControllerOptions& o = s.controller;
  o.dt = c.number("dt", 0.001, 1e-5, 0.1);
  s.simulation.dt = o.dt;
  const double duration = c.number("duration", 0.0, kMinDuration, kMaxDuration);
  s.simulation.duration = duration;
  s.simulation.settle_time = c.number("settle_time", 0.0, 0.0, 3600.0);
  o.vpcm.enabled = c.boolean("vpcm", true);
  o.vpcm.safety_distance = c.number("safety_distance", o.vpcm.safety_distance, 0.0, 10.0);
  // The tunable parameters take their ranges from the one table (params.cpp).
  const auto tunable = [](const YamlMap& map, const char* key, double fallback) {
    const TunableParameter& p = tunableParameter(key);
    return map.number(key, fallback, p.lo, p.hi);
  };
  o.vpcm.sigma1 = tunable(c, "sigma1", o.vpcm.sigma1);
  o.vpcm.sigma2 = tunable(c, "sigma2", VpcmOptions::kDefaultSigma2PerSigma1 * o.vpcm.sigma1);
  const std::string law = c.choice("smoothing", "paper", {"paper", "velocity_damper", "paper_with_recovery"});
  o.vpcm.law = law == "paper" ? SmoothingLaw::kPaper
               : law == "velocity_damper" ? SmoothingLaw::kVelocityDamper
                                          : SmoothingLaw::kPaperWithRecovery;
  o.vpcm.damper_speed = tunable(c, "damper_speed", o.vpcm.damper_speed);
  o.vpcm.recovery_gain = tunable(c, "recovery_gain", o.vpcm.recovery_gain);
  o.otmm.enabled = c.boolean("otmm", true);
  o.otmm.sigma_s = tunable(c, "sigma_s", o.otmm.sigma_s);
  o.otmm.kappa = tunable(c, "kappa", o.otmm.kappa);
  o.otmm.characteristic_length = tunable(c, "characteristic_length", 1.0);
  o.bounds.position_factor_lower = c.number("position_factor_lower", 1.0, 1e-6, 1.0);
  o.bounds.position_factor_upper = c.number("position_factor_upper", 1.0, 1e-6, 1.0);
  o.bounds.velocity_factor = c.number("velocity_factor", 1.0, 1e-6, 1.0);
  o.bounds.acceleration_factor = c.number("acceleration_factor", 1.0, 1e-6, 1.0);
  o.joint_centering_gain = c.number("joint_centering_gain", 0.0, 0.0, 1e6);
  if (c.has("weights")) o.weights = c.vector("weights", m);
  c.rejectUnknown();

  const YamlMap task = top.map("task");
  const std::vector<std::string> axes = task.texts("axes");
  std::string joined;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    // One axis an item: "x,y" in one item would otherwise pass as two.
    if (axes[i].empty() || axes[i].find_first_of(", \t") != std::string::npos) {
      task.fail("axes", "item " + std::to_string(i + 1) + ": expected one axis name (x, y, z, rx, ry, rz), got '" +
                            axes[i] + "'");
    }
    joined += (joined.empty() ? "" : ",") + axes[i];
  }
  try {
    o.task.axes = TaskAxes::parse(joined);
  } catch (const InputError& e) {
    task.fail("axes", e.what());
  }
  o.task.position_gain = tunable(task, "position_gain", 10.0);
  o.task.orientation_gain = tunable(task, "orientation_gain", o.task.position_gain);
  const std::string form = task.choice("velocity", "feedforward_gain", {"feedforward_gain", "paper"});
  if (form == "paper") {
    s.simulation.form = TaskVelocityForm::kPaperFiniteDifference;
    paperTaskGains(o.task, o.dt);
  }
  s.trajectory = readTrajectory(task.map("trajectory"), *s.model, s.initial_q, duration);
  task.rejectUnknown();

  // The effective duration: the controller's, or the trajectory's own (waypoints).
  const double run_duration = duration > 0.0 ? duration : s.trajectory->duration();
  if (s.simulation.settle_time > run_duration) {
    c.fail("settle_time", "is " + formatNumber(s.simulation.settle_time) + " s, longer than the run (" +
                              formatNumber(run_duration) + " s)");
  }

  if (top.has("obstacles")) {
    const std::vector<YamlMap> items = top.maps("obstacles");
    if (items.size() > kMaxObstacles) {
      top.fail("obstacles", std::to_string(items.size()) + " obstacles, more than the " +
                                std::to_string(kMaxObstacles) + " a scenario may have");
    }
    for (const YamlMap& ob : items) {
      s.obstacles.push_back(readObstacle(ob));
      for (std::size_t k = 0; k + 1 < s.obstacles.size(); ++k) {
        if (s.obstacles[k].name == s.obstacles.back().name) {
          ob.fail("name", "'" + s.obstacles.back().name + "' is the name of obstacles[" + std::to_string(k) + "] too");
        }
      }
    }
  }
  s.proximity.query_distance = o.vpcm.reach();
  s.proximity.self_collision = top.boolean("self_collision", false);
  s.simulation.safety_distance = o.vpcm.safety_distance;

  s.methods = top.has("methods") ? top.texts("methods") : std::vector<std::string>{"irk"};
  if (s.methods.empty()) top.fail("methods", "expected at least one method, got an empty list");
  for (std::size_t i = 0; i < s.methods.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (s.methods[k] == s.methods[i]) top.fail("methods", "'" + s.methods[i] + "' is listed twice");
    }
  }
  top.rejectUnknown();
  // An obstacle inside a link at the start cannot be undone by any method (and penetration
  // keeps every step on the softened rung): the scene is wrong, say where.
  if (s.initial_q.allFinite()) {
    KinematicsData start(*s.model);
    forwardKinematics(*s.model, start, s.initial_q);
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      geometry::ProximityOptions po = s.proximity;
      po.self_collision = false;
      geometry::Proximity one(*s.model, {s.obstacles[k]}, po);
      std::vector<Witness> w;
      one.compute(start, 0.0, w);
      for (const Witness& x : w) {
        if (x.distance < 0.0) {
          throw InputError(path + ": obstacles[" + std::to_string(k) + "] '" + s.obstacles[k].name + "' is inside link '" +
                           s.model->links()[static_cast<std::size_t>(x.link)].name + "' at robot.initial_q (depth " +
                           formatNumber(-x.distance) + " m): start the scene clear of the obstacles");
        }
      }
    }
  }
  try {
    o.validate(*s.model);
    for (const std::string& name : s.methods) makeController(*s.model, name, o, s.baseline);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return s;
}
}  // namespace

Scenario readScenario(const std::string& path) {
  return guardYaml(path, [&] { return readScenarioFile(path); });
}


void overrideScenario(Scenario& s, const std::string& methods, const std::optional<double>& duration,
                      const std::string& params_file) {
  if (!params_file.empty()) {
    applyParameters(s, readParameterFile(params_file), params_file);
    s.inputs.push_back(params_file);
  }
  if (!methods.empty()) {
    s.methods.clear();
    std::stringstream list(methods);
    std::string name;
    while (std::getline(list, name, ',')) {
      if (name.empty()) throw InputError("--methods '" + methods + "': an empty name in the list");
      if (std::find(s.methods.begin(), s.methods.end(), name) != s.methods.end()) {
        throw InputError("--methods '" + methods + "': '" + name + "' is listed twice");
      }
      makeController(*s.model, name, s.controller, s.baseline);  // validates the name
      s.methods.push_back(name);
    }
    if (s.methods.empty()) throw InputError("--methods: expected at least one method");
  }
  if (duration.has_value()) {
    if (!(*duration >= kMinDuration && *duration <= kMaxDuration)) {
      throw InputError("--duration " + formatNumber(*duration) + ": expected a time in [" + formatNumber(kMinDuration) +
                       ", " + formatNumber(kMaxDuration) + "] s");
    }
    // Shorter than settle_time is allowed here (a quick look at a scenario): the metrics "after
    // settle" are then null in summary.json, not 0.
    s.simulation.duration = *duration;
  }
}

}  // namespace irk::apps
