#include "irk/scenario/scenario.hpp"

#include "irk/kinematics.hpp"

#include "irk/scenario/params.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/geometry/convex_parts.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "irk/rotation.hpp"
#include "irk/scenario/checks.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "scenario_plant.hpp"
#include "scenario_perception.hpp"
#include "yaml_reader.hpp"

namespace irk {

namespace {

// A value read from map key `key`, with a check of checks.hpp (the one every door runs): its
// problem, if any, is the key's error.
template <class T, class Check>
T checked(const YamlMap& map, const std::string& key, T value, Check check) {
  if (const std::string problem = check(value); !problem.empty()) map.fail(key, problem);
  return value;
}

// Roll, pitch and yaw in radians (rpyProblem: a value beyond ±2π was almost surely in degrees).
Eigen::Matrix3d readRpy(const YamlMap& m, const std::string& key) {
  return rotationFromRpy(checked(m, key, m.vector(key, Eigen::Vector3d::Zero(), 3), rpyProblem));
}

Eigen::Isometry3d readPose(const YamlMap& m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = m.vector("position", Eigen::Vector3d::Zero(), 3);
  X.linear() = readRpy(m, "rpy");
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
    const double radius = t.number(ranges::kCircleRadius, 0.0);
    const double period = t.number(ranges::kCirclePeriod, 0.0);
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
    // hold: the last part of the run at `to` (the line takes duration − hold).
    const double hold = t.number("hold", 0.0, 0.0, kMaxDuration);
    if (hold >= duration) {
      t.fail("hold", "is " + formatNumber(hold) + " s, not shorter than controller.duration (" + formatNumber(duration) + " s)");
    }
    std::vector<double> times{0.0, duration - hold};
    std::vector<Eigen::Isometry3d> poses{A, B};
    if (hold > 0.0) {
      times.push_back(duration);
      poses.push_back(B);
    }
    out = std::make_unique<WaypointTrajectory>(times, poses);
  } else {
    std::vector<double> times;
    std::vector<Eigen::Isometry3d> poses;
    for (const YamlMap& w : t.maps("points")) {
      times.push_back(w.number("time"));
      Eigen::Isometry3d X = start;
      X.translation() = w.vector("position", 3);
      if (w.has("rpy")) X.linear() = readRpy(w, "rpy");
      w.rejectUnknown();
      poses.push_back(X);
    }
    // hold: the last point's pose for this long after its time.
    const double hold = t.number("hold", 0.0, 0.0, kMaxDuration);
    if (hold > 0.0 && !times.empty()) {
      times.push_back(times.back() + hold);
      poses.push_back(poses.back());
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
  // A radius or a length: required, and checked as every door checks it (checks.hpp).
  const auto size = [&](const char* key) { return checked(o, key, o.number(key), obstacleSizeProblem); };
  geometry::Obstacle out;
  if (shape == "sphere") {
    out = geometry::Obstacle::sphere(name, size("radius"), motion);
  } else if (shape == "box") {
    const Eigen::Vector3d box = o.vector("size", 3);
    if (const std::string problem = boxSizeProblem(box); !problem.empty()) o.fail("size", problem);
    out = geometry::Obstacle::box(name, box, motion);
  } else if (shape == "cylinder" || shape == "capsule") {
    const double r = size("radius"), l = size("length");
    out = shape == "cylinder" ? geometry::Obstacle::cylinder(name, r, l, motion)
                              : geometry::Obstacle::capsule(name, r, l, motion);
  } else if (shape == "mesh") {
    const std::string file = o.path("file");
    const Eigen::Vector3d scale = o.vector("scale", Eigen::Vector3d::Ones(), 3);
    // The one check of a mesh's scale (loadMesh, Python's Mesh.load), by axis: the key is said once.
    if (const std::string problem = geometry::meshScaleProblem(scale); !problem.empty()) o.fail("scale", problem);
    auto mesh = fromFile("file", [&] { return std::make_shared<geometry::Mesh>(geometry::loadMesh(file, scale)); });
    out = geometry::Obstacle::fromMesh(name, std::move(mesh), motion);
  } else {
    const std::string file = o.path("file");
    if (geometry::OccupancyMap::isMapFile(file)) {
      // An OctoMap file is a map in its own frame, at its own resolution: `pose` (and `motion`)
      // place it; there are no points to insert.
      for (const char* key : {"resolution", "insert"}) {
        if (o.has(key)) {
          o.fail(key, "an OctoMap file (" + std::filesystem::path(file).extension().string() +
                          ") fixes its own resolution and has no points to insert: remove this key");
        }
      }
      auto map = fromFile("file", [&] { return std::make_shared<geometry::OccupancyMap>(geometry::OccupancyMap::load(file)); });
      out = geometry::Obstacle::fromCloud(name, std::move(map), motion);
    } else {
      geometry::OccupancyMapOptions mo;
      mo.resolution = o.number(ranges::kCloudResolution, 0.02);
      mo.mode = o.choice("insert", "occupied_only", {"occupied_only", "ray_casting"}) == "ray_casting"
                    ? geometry::InsertMode::kRayCasting
                    : geometry::InsertMode::kOccupiedOnly;
      const geometry::PointCloud cloud = fromFile("file", [&] { return geometry::readPointCloud(file); });
      out = fromFile("file", [&] {
        try {
          return geometry::Obstacle::fromPoints(name, cloud, mo, pose, o.has("motion") ? &motion : nullptr);
        } catch (const InputError& e) {
          throw InputError(file + ": " + e.what());
        }
      });
    }
    if (out.cloud->numOccupied() == 0) {
      o.fail("file", file + ": no valid point (the cloud is empty, or every point is NaN or infinite)");
    }
  }
  o.rejectUnknown();
  return out;
}

}  // namespace

namespace {

std::string fixedText(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

// The baselines' parameters (BaselineOptions), each in its range.
void readBaselines(const YamlMap& b, BaselineOptions& o) {
  o.damping = b.number(ranges::kDamping, o.damping);
  o.max_damping = b.number(ranges::kMaxDamping, o.max_damping);
  o.sigma_s = b.number(ranges::kBaselineSigmaS, o.sigma_s);
  o.pinv_tolerance = b.number(ranges::kPinvTolerance, o.pinv_tolerance);
  o.gpm_gain = b.number(ranges::kGpmGain, o.gpm_gain);
  o.influence_distance = b.number(ranges::kInfluenceDistance, o.influence_distance);
  o.task_weight = b.number(ranges::kTaskWeight, o.task_weight);
  o.velocity_weight = b.number(ranges::kVelocityWeight, o.velocity_weight);
  o.obstacle_weight = b.number(ranges::kObstacleWeight, o.obstacle_weight);
  o.clip_to_bounds = b.boolean("clip_to_bounds", o.clip_to_bounds);
  b.rejectUnknown();
  try {
    o.validate();
  } catch (const InputError& e) {
    throw InputError(b.file() + ": baselines: " + e.what());
  }
}

// The error of the tip against the trajectory's first pose on the controlled axes: distance (m)
// and angle (rad).
std::pair<double, double> startError(const Scenario& s, const Eigen::VectorXd& q) {
  KinematicsData data(*s.model);
  forwardKinematics(*s.model, data, q);
  const int tip = s.controller.task.tip_link < 0 ? s.model->tipLink() : s.controller.task.tip_link;
  Eigen::Isometry3d X = linkPose(data, tip);
  X.translation() = X * s.controller.task.tip_offset;
  const Vector6d e = poseError(s.trajectory->sample(0.0).pose, X);
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), r = Eigen::Vector3d::Zero();
  const TaskAxes& axes = s.controller.task.axes;
  for (int k = 0; k < 3; ++k) {
    if (axes.enabled[k]) p[k] = e[k];
    if (axes.enabled[k + 3]) r[k] = e[k + 3];
  }
  return {p.norm(), r.norm()};
}

// initial_q given: a start off the trajectory's first pose is allowed (the closed loop converges)
// but said.
void startWarning(Scenario& s) {
  const auto [distance, angle] = startError(s, s.initial_q);
  if (distance > 1e-3 || angle > 1e-2) {
    s.warnings.push_back(s.file + ": robot.initial_q puts the tip " + fixedText(distance, 3) + " m and " +
                         fixedText(angle * 180.0 / M_PI, 1) +
                         " deg from the trajectory's first pose (the run starts by closing that gap; "
                         "initial_q: auto starts on it)");
  }
}

// initial_q: auto: a configuration inside the limits with the tip on the trajectory's first pose,
// found by the method itself (its QP with the joint bounds, no obstacles) holding the first pose
// until the error is below 1e-6 m and 1e-6 rad: from the neutral configuration turned by 0.1 rad
// (off its singularities: a stretched arm cannot shorten), then from seeded random configurations
// in the middle of the ranges, up to 8 tries of 20 s of simulated time.
Eigen::VectorXd solveStart(const Scenario& s, const YamlMap& robot) {
  ControllerOptions o = s.controller;
  o.vpcm.enabled = false;
  Controller controller(*s.model, o);
  const int m = s.model->numJoints();
  TaskReference reference = s.trajectory->sample(0.0);
  reference.twist.setZero();
  const std::vector<Witness> none;
  const auto steps = static_cast<long>(std::ceil(20.0 / o.dt));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  double best_distance = std::numeric_limits<double>::infinity(), best_angle = 0.0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    Eigen::VectorXd q = s.model->neutralConfiguration(), qdot = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < m; ++i) {
      const JointLimits& l = s.model->joints()[i].limits;
      const bool limited = s.model->joints()[i].hasPositionLimits();
      if (attempt == 0) {
        q[i] = limited ? std::clamp(q[i] + 0.1, l.lower + 0.25 * (l.upper - l.lower), l.upper - 0.25 * (l.upper - l.lower))
                       : q[i] + 0.1;
      } else {
        q[i] = limited ? 0.5 * (l.lower + l.upper) + U(rng) * (l.upper - l.lower) : U(rng) * M_PI;
      }
    }
    controller.reset();
    for (long k = 0; k < steps; ++k) {
      const StepResult& r = controller.step(q, qdot, reference, none);
      qdot = r.qdot;
      q += o.dt * qdot;
      if (k % 100 == 99) {
        const auto [distance, angle] = startError(s, q);
        if (distance < 1e-6 && angle < 1e-6 && qdot.norm() < 1e-6 && s.model->jointsOutsideLimits(q).empty()) return q;
      }
    }
    const auto [distance, angle] = startError(s, q);
    if (distance < best_distance) best_distance = distance, best_angle = angle;
  }
  robot.fail("initial_q", "auto: no start found within the joint limits in 8 tries: the tip stays " +
                              fixedText(best_distance, 4) + " m and " + fixedText(best_angle * 180.0 / M_PI, 2) +
                              " deg from the trajectory's first pose at best (out of reach?)");
}

// What reading the robot's collision meshes and the obstacles' mesh files let pass with a word.
void meshWarnings(Scenario& s) {
  for (const std::string& warning : geometry::linkMeshWarnings(*s.model)) s.warnings.push_back(warning);
  if (s.proximity.link_geometry == geometry::LinkGeometry::kConvexParts) {  // the parts are made once a process
    const double tolerance = s.proximity.part_tolerance;
    const std::vector<geometry::LinkParts> parts = geometry::linkConvexParts(*s.model, tolerance);
    for (std::string& warning : geometry::partToleranceWarnings(*s.model, parts, tolerance)) s.warnings.push_back(std::move(warning));
  }
  for (const geometry::Obstacle& o : s.obstacles) {
    if (!o.mesh) continue;
    for (const std::string& warning : o.mesh->warnings) s.warnings.push_back("obstacle '" + o.name + "': " + warning);
  }
}

// robot.initial_q as a list: a list of numbers goes through the check every door runs on a start
// (initialQProblem: its size, a NaN or an infinity named with its joint, a joint far outside its
// limits); anything else through the list's own reading.
Eigen::VectorXd readInitialQ(const YamlMap& robot, const RobotModel& model) {
  if (!robot.has("initial_q")) return model.neutralConfiguration();
  const YAML::Node list = robot.node("initial_q");
  if (list.IsSequence()) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(list.size()));
    bool numbers = true;
    for (std::size_t i = 0; i < list.size() && numbers; ++i) {
      numbers = list[i].IsScalar() && YAML::convert<double>::decode(list[i], q[static_cast<Eigen::Index>(i)]);
    }
    if (numbers) {
      return checked(robot, "initial_q", q, [&](const Eigen::VectorXd& v) { return initialQProblem(model, v); });
    }
  }
  return robot.vector("initial_q", model.numJoints());
}

// The self-collision pairs to skip: robot.srdf's, or those generateDisabledPairs computes (and
// the lines that say how many and why).
void readSelfPairs(Scenario& s, const YamlMap& robot, const std::string& srdf) {
  if (!srdf.empty() && !s.proximity.self_collision) {
    robot.fail("srdf", "'" + srdf + "' is only read with self_collision: true (its disabled pairs are for self-collision)");
  }
  s.proximity.default_configuration = s.initial_q;  // a pair inside d_S at the start would hold the task all run
  if (!s.proximity.self_collision) return;  // pairs computed by the Proximity if Python turns it on
  s.proximity.generate_disabled_pairs = false;
  if (!srdf.empty()) {
    try {
      s.proximity.disabled_pairs = geometry::readSrdfDisabledPairs(srdf, *s.model);
    } catch (const InputError& e) {
      robot.fail("srdf", e.what());
    }
    return;
  }
  s.disabled_pairs = geometry::generateDisabledPairs(*s.model, s.proximity);
  s.proximity.disabled_pairs = geometry::pairNames(s.disabled_pairs);
  s.notes = geometry::disabledPairsReport(*s.model, s.disabled_pairs, s.proximity.self_collision_distance);
}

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
  if (robot.has("joint_limits")) {
    for (std::string& note : readJointLimitsFile(robot.path("joint_limits"), mo)) s.warnings.push_back(std::move(note));
  }
  s.model = std::make_unique<RobotModel>(RobotModel::fromUrdfFile(s.urdf, mo));
  for (const std::string& mesh : meshFiles(*s.model)) s.inputs.push_back(mesh);  // the viewer reads the visual ones
  const int m = s.model->numJoints();
  const std::string link_geometry =
      robot.choice("link_geometry", "capsule", {"capsule", "capsules", "convex", "convex_parts", "mesh"});
  s.proximity.link_geometry = geometry::linkGeometryFromString(link_geometry);
  if (robot.has("part_tolerance")) {
    if (s.proximity.link_geometry != geometry::LinkGeometry::kConvexParts) {
      robot.fail("part_tolerance", "only link_geometry: convex_parts has a tolerance (link_geometry is " + link_geometry + ")");
    }
    s.proximity.part_tolerance =
        checked(robot, "part_tolerance", robot.number("part_tolerance"), geometry::partToleranceProblem);
  }
  const bool auto_start = robot.has("initial_q") && robot.node("initial_q").IsScalar() &&
                          robot.node("initial_q").Scalar() == "auto";
  if (!auto_start && robot.has("initial_q") && robot.node("initial_q").IsScalar()) {
    robot.fail("initial_q", "expected a list of " + std::to_string(m) + " numbers or auto, got '" +
                                robot.node("initial_q").Scalar() + "'");
  }
  s.initial_q = auto_start ? s.model->neutralConfiguration() : readInitialQ(robot, *s.model);
  const std::string srdf = robot.has("srdf") ? robot.path("srdf") : "";
  // A start outside the limits is allowed: the joint bounds bring it back and say so.
  if (const std::string note = initialQOutsideNote(*s.model, s.initial_q); !note.empty()) {
    s.warnings.push_back(path + ": robot.initial_q: " + note);
  }
  robot.rejectUnknown();

  const YamlMap c = top.map("controller");
  ControllerOptions& o = s.controller;
  o.dt = c.number(ranges::kDt, 0.001);
  s.simulation.dt = o.dt;
  const double duration = c.has("duration") ? checked(c, "duration", c.number("duration"), durationProblem) : 0.0;
  s.simulation.duration = duration;
  s.simulation.settle_time = c.number("settle_time", 0.0);  // checked against the run's duration below
  o.vpcm.enabled = c.boolean("vpcm", true);
  o.vpcm.safety_distance = c.number(ranges::kSafetyDistance, o.vpcm.safety_distance);
  o.vpcm.sigma1 = c.number(ranges::kSigma1, o.vpcm.sigma1);
  o.vpcm.sigma2 = c.number(ranges::kSigma2, VpcmOptions::kDefaultSigma2PerSigma1 * o.vpcm.sigma1);
  const std::string law = c.choice("smoothing", "paper", {"paper", "velocity_damper", "paper_with_recovery"});
  o.vpcm.law = law == "paper" ? SmoothingLaw::kPaper
               : law == "velocity_damper" ? SmoothingLaw::kVelocityDamper
                                          : SmoothingLaw::kPaperWithRecovery;
  o.vpcm.damper_speed = c.number(ranges::kDamperSpeed, o.vpcm.damper_speed);
  o.vpcm.recovery_gain = c.number(ranges::kRecoveryGain, o.vpcm.recovery_gain);
  o.otmm.enabled = c.boolean("otmm", true);
  o.otmm.sigma_s = c.number(ranges::kOtmmSigmaS, o.otmm.sigma_s);
  o.otmm.kappa = c.number(ranges::kKappa, o.otmm.kappa);
  o.otmm.characteristic_length = c.number(ranges::kCharacteristicLength, 1.0);
  o.bounds.position_factor_lower = c.number(ranges::kPositionFactorLower, 1.0);
  o.bounds.position_factor_upper = c.number(ranges::kPositionFactorUpper, 1.0);
  o.bounds.velocity_factor = c.number(ranges::kVelocityFactor, 1.0);
  o.bounds.acceleration_factor = c.number(ranges::kAccelerationFactor, 1.0);
  o.default_jerk_limit = c.boolean("default_jerk_limit", true);
  o.joint_centering_gain = c.number(ranges::kJointCenteringGain, 0.0);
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
  o.task.position_gain = task.number(ranges::kPositionGain, 10.0);
  o.task.orientation_gain = task.number(ranges::kOrientationGain, o.task.position_gain);
  const std::string form = task.choice("velocity", "feedforward_gain", {"feedforward_gain", "paper"});
  if (form == "paper") {
    s.simulation.form = TaskVelocityForm::kPaperFiniteDifference;
    paperTaskGains(o.task, o.dt);
  }
  s.trajectory = readTrajectory(task.map("trajectory"), *s.model, s.initial_q, duration);
  task.rejectUnknown();
  if (auto_start) {
    s.initial_q = solveStart(s, robot);
  } else {
    startWarning(s);
  }
  if (!s.model->accelerationLimits().array().isFinite().any()) {
    s.warnings.push_back(s.file + ": no joint of " + s.model->name() +
                         " has an acceleration limit (URDF has none): the commands may change by any amount "
                         "from one step to the next; give them in robot.joint_limits");
  }

  // The effective duration: the controller's, or the trajectory's own (waypoints).
  if (const std::string problem = settleTimeProblem(s.simulation.settle_time, runDuration(s)); !problem.empty()) {
    c.fail("settle_time", problem);
  }

  if (top.has("obstacles")) {
    const std::vector<YamlMap> items = top.maps("obstacles");
    if (const std::string problem = obstacleCountProblem(items.size()); !problem.empty()) top.fail("obstacles", problem);
    for (const YamlMap& ob : items) {
      s.obstacles.push_back(readObstacle(ob));
      if (const std::string problem = obstacleNameProblem(s.obstacles, s.obstacles.size() - 1); !problem.empty()) {
        ob.fail("name", problem);
      }
    }
  }
  s.proximity.query_distance = o.vpcm.reach();
  s.proximity.self_collision = top.boolean("self_collision", false);
  s.proximity.self_collision_distance = o.vpcm.safety_distance;
  readSelfPairs(s, robot, srdf);
  s.simulation.safety_distance = o.vpcm.safety_distance;

  if (top.has("baselines")) readBaselines(top.map("baselines"), s.baseline);
  detail::readPlant(top, s);
  detail::readPerception(top, s);
  s.plant_options.self_collision = s.proximity.self_collision;

  s.methods = top.has("methods") ? top.texts("methods") : std::vector<std::string>{"irk"};
  if (const std::string problem = methodsProblem(s.methods); !problem.empty()) top.fail("methods", problem);
  top.rejectUnknown();
  // An obstacle inside a link at the start: the scene is wrong, say where.
  if (const std::string problem = startInsideProblem(s); !problem.empty()) throw InputError(path + ": " + problem);
  meshWarnings(s);
  if (const std::string unseen = unseenObstaclesWarning(s); !unseen.empty()) s.warnings.push_back(path + ": " + unseen);
  if (const std::string unseen = unmodelledGeometryWarning(s); !unseen.empty()) s.warnings.push_back(path + ": " + unseen);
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
    for (const std::string& name : splitNames(methods, "--methods")) {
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

}  // namespace irk
