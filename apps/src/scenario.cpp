#include "scenario.hpp"

#include "irk/kinematics.hpp"

#include "params.hpp"

#include <filesystem>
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
    out = std::make_unique<CircleTrajectory>(centre, radius, period, normal, x_axis, start_angle,
                                             direction == "ccw", start.linear(), duration);
  } else if (type == "line") {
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

geometry::Obstacle readObstacle(const YamlMap& o) {
  const std::string name = o.text("name");
  const std::string shape =
      o.choice("shape", "", {"sphere", "box", "cylinder", "capsule", "mesh", "point_cloud"});
  const Eigen::Isometry3d pose = o.has("pose") ? readPose(o.map("pose")) : Eigen::Isometry3d::Identity();
  const geometry::Motion motion = readMotion(o, pose);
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
    out = geometry::Obstacle::fromMesh(name, std::make_shared<geometry::Mesh>(geometry::loadMesh(file, scale)), motion);
  } else {
    geometry::OccupancyMapOptions mo;
    mo.resolution = o.number("resolution", 0.02, 1e-3, 1.0);
    mo.mode = o.choice("insert", "occupied_only", {"occupied_only", "ray_casting"}) == "ray_casting"
                  ? geometry::InsertMode::kRayCasting
                  : geometry::InsertMode::kOccupiedOnly;
    const std::string file = o.path("file");
    std::shared_ptr<geometry::OccupancyMap> map;
    const std::string ext = std::filesystem::path(file).extension().string();
    if (ext == ".bt" || ext == ".ot") {
      map = std::make_shared<geometry::OccupancyMap>(geometry::OccupancyMap::load(file));
    } else {
      map = std::make_shared<geometry::OccupancyMap>(mo);
      // The cloud's frame sits at `pose`; the obstacle frame is the world (the cloud is static).
      map->insert(geometry::readPointCloud(file), pose);
    }
    out = geometry::Obstacle::fromCloud(name, map, geometry::Motion::fixed(Eigen::Isometry3d::Identity()));
  }
  o.rejectUnknown();
  return out;
}

}  // namespace

namespace {
Scenario readScenarioFile(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const YamlMap top(root, path, "");
  Scenario s;
  s.file = path;
  s.name = top.text("name", std::filesystem::path(path).stem().string());
  s.description = top.text("description", "");

  const YamlMap robot = top.map("robot");
  ModelOptions mo;
  s.urdf = robot.path("urdf");
  mo.base_link = robot.text("base", "");
  mo.tip_link = robot.text("tip", "");
  if (robot.has("joint_limits")) readJointLimitsFile(robot.path("joint_limits"), mo);
  s.model = std::make_unique<RobotModel>(RobotModel::fromUrdfFile(s.urdf, mo));
  const int m = s.model->numJoints();
  s.initial_q = robot.vector("initial_q", s.model->neutralConfiguration(), m);
  // A start outside the limits is allowed: the joint bounds bring it back and say so.
  robot.rejectUnknown();

  const YamlMap c = top.map("controller");
  ControllerOptions& o = s.controller;
  o.dt = c.number("dt", 0.001, 1e-5, 0.1);
  s.simulation.dt = o.dt;
  const double duration = c.number("duration", 0.0, 1e-3, 3600.0);
  s.simulation.duration = duration;
  s.simulation.settle_time = c.number("settle_time", 0.0, 0.0, 3600.0);
  o.vpcm.enabled = c.boolean("vpcm", true);
  o.vpcm.safety_distance = c.number("safety_distance", o.vpcm.safety_distance, 0.0, 10.0);
  o.vpcm.sigma1 = c.number("sigma1", o.vpcm.sigma1, 1e-6, 10.0);
  o.vpcm.sigma2 = c.number("sigma2", 2.0 * o.vpcm.sigma1, 1e-6, 10.0);
  const std::string law = c.choice("smoothing", "paper", {"paper", "velocity_damper", "paper_with_recovery"});
  o.vpcm.law = law == "paper" ? SmoothingLaw::kPaper
               : law == "velocity_damper" ? SmoothingLaw::kVelocityDamper
                                          : SmoothingLaw::kPaperWithRecovery;
  o.vpcm.damper_speed = c.number("damper_speed", o.vpcm.damper_speed, 1e-6, 100.0);
  o.vpcm.recovery_gain = c.number("recovery_gain", o.vpcm.recovery_gain, 1e-6, 1e4);
  o.otmm.enabled = c.boolean("otmm", true);
  o.otmm.sigma_s = c.number("sigma_s", o.otmm.sigma_s, 1e-9, 100.0);
  o.otmm.kappa = c.number("kappa", o.otmm.kappa, 1e-3, 100.0);
  o.otmm.characteristic_length = c.number("characteristic_length", 1.0, 1e-6, 1e3);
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
  for (const std::string& a : axes) joined += (joined.empty() ? "" : ",") + a;
  try {
    o.task.axes = TaskAxes::parse(joined);
  } catch (const InputError& e) {
    task.fail("axes", e.what());
  }
  o.task.position_gain = task.number("position_gain", 10.0, 0.0, 1e6);
  o.task.orientation_gain = task.number("orientation_gain", o.task.position_gain, 0.0, 1e6);
  const std::string form = task.choice("velocity", "feedforward_gain", {"feedforward_gain", "paper"});
  if (form == "paper") {
    s.simulation.form = TaskVelocityForm::kPaperFiniteDifference;
    paperTaskGains(o.task, o.dt);
  }
  s.trajectory = readTrajectory(task.map("trajectory"), *s.model, s.initial_q, duration);
  task.rejectUnknown();

  if (top.has("obstacles")) {
    for (const YamlMap& ob : top.maps("obstacles")) s.obstacles.push_back(readObstacle(ob));
  }
  s.proximity.query_distance = o.vpcm.safety_distance + o.vpcm.sigma2;
  s.proximity.self_collision = top.boolean("self_collision", false);
  s.simulation.safety_distance = o.vpcm.safety_distance;

  s.methods = top.has("methods") ? top.texts("methods") : std::vector<std::string>{"irk"};
  s.baseline.dt = o.dt;
  s.baseline.task = o.task;
  s.baseline.bounds = o.bounds;
  s.baseline.influence_distance = s.proximity.query_distance;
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


void overrideScenario(Scenario& s, const std::string& methods, double duration, const std::string& params_file) {
  if (!params_file.empty()) applyParameters(s, readParameterFile(params_file), params_file);
  if (!methods.empty()) {
    s.methods.clear();
    std::stringstream list(methods);
    std::string name;
    while (std::getline(list, name, ',')) {
      makeController(*s.model, name, s.controller, s.baseline);  // validates the name
      s.methods.push_back(name);
    }
  }
  if (duration > 0.0) s.simulation.duration = duration;
}

}  // namespace irk::apps
