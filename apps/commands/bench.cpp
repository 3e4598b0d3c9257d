#include "bench.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <map>

#include "irk/controller.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/cloud_frames.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/plant/depth_camera.hpp"
#include "irk/plant/mujoco_plant.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "kdl_chain.hpp"
#include "scenes.hpp"
#include "irk/scenario/text.hpp"

namespace irk::apps {

using Clock = std::chrono::steady_clock;

double medianNs(const std::function<void()>& call, double seconds) {
  // Calibrate the batch size.
  long n = 1;
  while (true) {
    const auto t0 = Clock::now();
    for (long i = 0; i < n; ++i) call();
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    if (dt > seconds / 10 || n > (1L << 26)) {
      n = std::max(1L, static_cast<long>(n * seconds / std::max(dt, 1e-9)));
      break;
    }
    n *= 4;
  }
  std::vector<double> batches;
  for (int b = 0; b < 7; ++b) {
    const auto t0 = Clock::now();
    for (long i = 0; i < n; ++i) call();
    batches.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / n);
  }
  std::sort(batches.begin(), batches.end());
  return batches[3];
}

void checkBenchSeconds(const BenchArgs& args) {
  if (!(args.seconds > 0.0 && args.seconds <= 10.0)) {
    throw InputError("--seconds: expected a value in (0, 10], got " + formatNumber(args.seconds));
  }
}

namespace {
std::string robotsDir(const BenchArgs& args) {
  return args.robots_dir.empty() ? std::string(IRK_PROJECT_DIR) + "/robots" : args.robots_dir;
}
}  // namespace

RobotModel benchIrk7(const BenchArgs& args) {
  const std::string dir = robotsDir(args);
  ModelOptions mo;
  mo.tip_link = "irk7_tool0";
  readJointLimitsFile(dir + "/irk7/joint_limits.yaml", mo);
  return RobotModel::fromUrdfFile(dir + "/irk7/irk7.urdf", mo);
}

ControllerOptions benchControllerOptions() {
  ControllerOptions co;
  co.vpcm.safety_distance = 0.0;
  co.vpcm.sigma1 = 0.1;
  co.vpcm.sigma2 = 0.25;
  co.vpcm.law = SmoothingLaw::kVelocityDamper;
  return co;
}

Vector6d benchTwist() {
  Vector6d twist;
  twist << 0.05, -0.02, 0.03, 0.1, 0.0, -0.05;
  return twist;
}

// A depth camera frame as a run with perception: camera takes it: 160x120 rays (mj_ray) cast in the
// MuJoCo scene of irk7 among the 8 primitives, seen from beside the arm; then those points through
// the replay's path (self-filter, a fresh 2 cm map, its index).
void measureCamera(const RobotModel& model, const Eigen::VectorXd& q, const KinematicsData& data,
                   const geometry::ProximityOptions& po, double dt,
                   const std::function<void(const std::string&, const std::function<void()>&)>& measure) {
  plant::MujocoPlant physics(model, reference::benchPrimitives());
  physics.reset(q, dt);
  DepthCameraOptions co;
  co.position = Eigen::Vector3d(1.2, -1.2, 1.0);
  co.look_at = Eigen::Vector3d(0.0, 0.0, 0.4);
  DepthCamera camera(co);
  geometry::PointCloud cloud;
  measure("camera frame: 160x120 rays (mj_ray), 8 primitives", [&] { camera.capture(physics.scene(), 0.0, cloud.points); });
  const std::vector<Eigen::Vector3f> frame = cloud.points;
  geometry::OccupancyMapOptions mo;
  mo.resolution = 0.02;
  mo.mode = geometry::InsertMode::kOccupiedOnly;
  geometry::Proximity seen(model, {geometry::Obstacle::fromCloud("camera", std::make_shared<geometry::OccupancyMap>(mo),
                                                                 geometry::Motion::fixed(Eigen::Isometry3d::Identity()))},
                           po);
  geometry::CloudFrames frames(seen, 0, mo, geometry::SelfFilter(model, {}));
  measure("camera frame into the map: self-filter, 2 cm map, index", [&] {
    cloud.points = frame;
    frames.addPoints(cloud, Eigen::Isometry3d::Identity(), data, 0.0, false, "the bench's camera frame");
  });
}

// One control cycle of the MuJoCo plant as a run with plant: mujoco takes it (the default velocity
// servo, 1 ms of physics a 1 ms cycle, the clearance measured to the 8 primitives), holding irk7 at q.
void measurePhysics(const RobotModel& model, const Eigen::VectorXd& q, double dt,
                    const std::function<void(const std::string&, const std::function<void()>&)>& measure) {
  plant::MujocoPlant physics(model, reference::benchPrimitives());
  physics.reset(q, dt);
  const Eigen::VectorXd hold = Eigen::VectorXd::Zero(q.size());
  double t = 0.0;
  measure("physics: one control cycle (MuJoCo, velocity servo)", [&] {
    physics.apply(hold, t);
    t += dt;
  });
}

void runBench(const BenchArgs& args, std::ostream& out) {
  checkBenchSeconds(args);
  const std::string urdf = robotsDir(args) + "/irk7/irk7.urdf";
  const RobotModel model = benchIrk7(args);
  const Eigen::VectorXd q = reference::irk7SampleQ();
  // A scene the arm is clear of (every witness beyond d_S), so the step stays on the hard rung.
  const ControllerOptions co = benchControllerOptions();
  geometry::ProximityOptions po;
  po.query_distance = co.vpcm.reach();
  po.self_collision = false;
  geometry::Proximity primitives(model, reference::benchPrimitives(), po);
  const auto map = reference::benchCloud(0.05f);  // below the arm, which stays clear of it
  // The cloud through each query and link shape (the voxel tree with capsules: the one of the step).
  auto cloudProximity = [&](geometry::CloudQuery query, geometry::LinkGeometry shape) {
    geometry::ProximityOptions o = po;
    o.cloud_query = query;
    o.link_geometry = shape;
    return geometry::Proximity(model, {geometry::Obstacle::fromCloud("cloud", map, geometry::Motion::fixed(Eigen::Isometry3d::Identity()))}, o);
  };
  geometry::Proximity cloud = cloudProximity(geometry::CloudQuery::kVoxelTree, geometry::LinkGeometry::kCapsule);
  geometry::Proximity index = cloudProximity(geometry::CloudQuery::kVoxelIndex, geometry::LinkGeometry::kCapsule);
  geometry::Proximity binary = cloudProximity(geometry::CloudQuery::kVoxelTreeBinary, geometry::LinkGeometry::kCapsule);
  geometry::Proximity convex_tree = cloudProximity(geometry::CloudQuery::kVoxelTree, geometry::LinkGeometry::kConvex);
  geometry::Proximity convex_index = cloudProximity(geometry::CloudQuery::kVoxelIndex, geometry::LinkGeometry::kConvex);
  geometry::Proximity parts_tree = cloudProximity(geometry::CloudQuery::kVoxelTree, geometry::LinkGeometry::kConvexParts);
  geometry::Proximity fcl = cloudProximity(geometry::CloudQuery::kFclOctree, geometry::LinkGeometry::kCapsule);

  KinematicsData data(model);
  forwardKinematics(model, data, q);
  TaskReference ref;
  ref.pose = linkPose(data, model.tipLink());
  ref.twist = benchTwist();
  std::vector<Witness> witnesses;
  witnesses.reserve(512);
  Eigen::MatrixXd J(6, 7);
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(7);

  std::map<std::string, double> ns;
  std::map<std::string, std::string> rungs;
  auto measure = [&](const std::string& name, const std::function<void()>& call) {
    ns[name] = medianNs(call, args.seconds);
  };
  measure("kinematics: FK + tip Jacobian", [&] {
    forwardKinematics(model, data, q);
    frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
  });
  measure("proximity: 8 primitives", [&] {
    witnesses.clear();
    primitives.compute(data, 0.0, witnesses);
  });
  // The same query on each other link shape (the line above is capsule's).
  for (const geometry::LinkGeometry shape : {geometry::LinkGeometry::kCapsules, geometry::LinkGeometry::kConvex,
                                             geometry::LinkGeometry::kConvexParts, geometry::LinkGeometry::kExactMeshes}) {
    geometry::ProximityOptions so = po;
    so.link_geometry = shape;
    geometry::Proximity shaped(model, reference::benchPrimitives(), so);
    measure(std::string("proximity: 8 primitives, ") + geometry::to_string(shape), [&] {
      witnesses.clear();
      shaped.compute(data, 0.0, witnesses);
    });
  }
  for (auto [name, proximity] : {std::pair<const char*, geometry::Proximity*>{"proximity: 10k voxels, voxel tree", &cloud},
                                 {"proximity: 10k voxels, voxel index", &index},
                                 {"proximity: 10k voxels, voxel tree (binary walk)", &binary},
                                 {"proximity: 10k voxels, convex, voxel tree", &convex_tree},
                                 {"proximity: 10k voxels, convex, voxel index", &convex_index},
                                 {"proximity: 10k voxels, convex_parts, voxel tree", &parts_tree}}) {
    measure(name, [&, proximity = proximity] {
      witnesses.clear();
      proximity->compute(data, 0.0, witnesses);
    });
  }
  measure("proximity: 10k voxels, FCL octree", [&] {
    witnesses.clear();
    fcl.compute(data, 0.0, witnesses);
  });
  measurePhysics(model, q, co.dt, measure);
  measureCamera(model, q, data, po, co.dt, measure);
  Otmm otmm;
  Eigen::MatrixXd Jt = J;
  const bool angular[6] = {false, false, false, true, true, true};
  Eigen::VectorXd xr(6);
  const Eigen::VectorXd xd = ref.twist;
  measure("OTMM (6x7)", [&] { otmm.modify(co.otmm, Jt, angular, xd, xr); });

  auto stepWith = [&](geometry::Proximity& proximity, const char* name) {
    Controller controller(model, co);
    witnesses.clear();
    proximity.compute(data, 0.0, witnesses);
    for (int k = 0; k < 50; ++k) qdot = controller.step(q, qdot, ref, witnesses).qdot;
    const StepResult* last = nullptr;
    measure(std::string("controller step, ") + name, [&] {
      last = &controller.step(q, qdot, ref, witnesses);
      qdot = last->qdot;
    });
    measure(std::string("full cycle (proximity + step), ") + name, [&] {
      witnesses.clear();
      proximity.compute(data, 0.0, witnesses);
      qdot = controller.step(q, qdot, ref, witnesses).qdot;
    });
    rungs[name] = last ? to_string(last->rung) : "none";
    return last ? last->obstacle_rows : 0;
  };
  const int rows_primitives = stepWith(primitives, "8 primitives");
  const int rows_cloud = stepWith(cloud, "10k voxels");
  std::string qp_status;
  // The QP alone: the hard rung's problem of the step (8 primitives), solved again, warm-started.
  {
    Controller controller(model, co);
    witnesses.clear();
    primitives.compute(data, 0.0, witnesses);
    for (int k = 0; k < 50; ++k) qdot = controller.step(q, qdot, ref, witnesses).qdot;
    const QpProblem problem = controller.hardProblem();
    QpSolver solver(problem.dimensions(), co.qp);
    qp_status = to_string(solver.solve(problem, false).status);
    measure("QP: hard rung, 8 primitives (warm start)", [&] { solver.solve(problem, true); });
  }

  const KDL::Chain chain = reference::kdlChainFromUrdf(urdf, "irk7_link0", "irk7_tool0");
  KDL::ChainIkSolverVel_pinv pinv(chain);
  KDL::ChainIkSolverVel_wdls wdls(chain);
  KDL::JntArray kq(7), kqdot(7);
  kq.data = q;
  const Vector6d v = benchTwist();
  const KDL::Twist twist(KDL::Vector(v[0], v[1], v[2]), KDL::Vector(v[3], v[4], v[5]));
  measure("KDL ChainIkSolverVel_pinv (unconstrained)", [&] { pinv.CartToJnt(kq, twist, kqdot); });
  measure("KDL ChainIkSolverVel_wdls (unconstrained)", [&] { wdls.CartToJnt(kq, twist, kqdot); });

  const double step8 = ns["controller step, 8 primitives"];
  const double kdl_pinv = ns["KDL ChainIkSolverVel_pinv (unconstrained)"];
  const double kdl_wdls = ns["KDL ChainIkSolverVel_wdls (unconstrained)"];
  const double fast = ns["proximity: 10k voxels, voxel tree"], reference = ns["proximity: 10k voxels, FCL octree"];
  const double index_ns = ns["proximity: 10k voxels, voxel index"];
  const double binary_ns = ns["proximity: 10k voxels, voxel tree (binary walk)"];
  if (args.json) {
    nlohmann::json j;
    j["robot"] = "irk7";
    j["median_ns"] = ns;
    j["obstacle_rows"] = {{"8 primitives", rows_primitives}, {"10k voxels", rows_cloud}};
    j["rung"] = rungs;
    j["qp_status"] = qp_status;
    j["ratios"] = {{"step_8_primitives / kdl_pinv", step8 / kdl_pinv},
                   {"step_8_primitives / kdl_wdls", step8 / kdl_wdls},
                   {"voxel_tree / fcl_octree", fast / reference},
                   {"voxel_tree / voxel_index", fast / index_ns},
                   {"voxel_tree / binary_walk", fast / binary_ns}};
    out << j.dump(2) << "\n";
    return;
  }
  out << "irk bench: irk7 (7 joints, 6-D task), medians of 7 batches\n\n";
  for (const auto& [name, value] : ns) {
    out << "  " << padRight(name, 50) << fixed(value / 1000.0, 3, 10) << " us\n";
  }
  out << "\n  obstacle rows in the step: " << rows_primitives << " (8 primitives), " << rows_cloud
      << " (10k voxels); rung: " << rungs["8 primitives"] << " / " << rungs["10k voxels"]
      << "; hard-rung QP: " << qp_status << "\n";
  out << "  controller step / KDL pinv: " << fixed(step8 / kdl_pinv, 2) << "   / KDL wdls: "
      << fixed(step8 / kdl_wdls, 2) << "\n";
  out << "  voxel tree / FCL octree:    " << fixed(fast / reference, 4) << "   / voxel index: " << fixed(fast / index_ns, 2)
      << "   / binary walk: " << fixed(fast / binary_ns, 2) << "\n";
}

}  // namespace irk::apps
