// The convex_parts link shape in the queries: primitive elements measured as themselves (exact),
// one row a part whose normal turns continuously as a ball sweeps along a bent link (no row jumps
// from part to part), and self pairs measured on the run's shape (two end-to-end cylinders 3 cm
// apart read 3 cm, not the capsules' overlap).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <random>
#include <sstream>

#include <unistd.h>

#include "irk/geometry/proximity.hpp"
#include "support/test_meshes.hpp"

namespace irk::geometry {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

Eigen::Isometry3d at(const Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

std::vector<Witness> rows(const RobotModel& model, const std::vector<Obstacle>& obstacles, LinkGeometry kind,
                          const Eigen::VectorXd& q, bool self = false) {
  ProximityOptions options;
  options.link_geometry = kind;
  options.self_collision = self;
  options.generate_disabled_pairs = false;
  options.query_distance = 0.5;
  Proximity proximity(model, obstacles, options);
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  std::vector<Witness> out;
  proximity.compute(data, 0.0, out);
  return out;
}

// A link of a box, a cylinder and a sphere (placed and turned in it).
const char* const kPrimitives = R"(<robot name="p"><link name="base"/>
  <joint name="j" type="prismatic"><parent link="base"/><child link="bar"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="bar">
    <collision><origin xyz="0 0 0.1" rpy="0.3 0 0.2"/><geometry><box size="0.1 0.06 0.2"/></geometry></collision>
    <collision><origin xyz="0.1 0 0.3" rpy="0 0.4 0"/><geometry><cylinder radius="0.04" length="0.2"/></geometry></collision>
    <collision><origin xyz="-0.05 0.02 0.45"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link></robot>)";

// The exact signed distance to the primitives of kPrimitives (their union, outside them).
double toPrimitives(const Vector3d& p) {
  auto local = [&](const Vector3d& xyz, const Vector3d& rpy) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
                                  .toRotationMatrix();
    return Vector3d(R.transpose() * (p - xyz));
  };
  const Vector3d b = local({0, 0, 0.1}, {0.3, 0, 0.2});
  const Vector3d over = b.cwiseAbs() - Vector3d(0.05, 0.03, 0.1);
  const double box = over.cwiseMax(0.0).norm() + std::min(over.maxCoeff(), 0.0);
  const Vector3d c = local({0.1, 0, 0.3}, {0, 0.4, 0});
  const double dr = std::hypot(c.x(), c.y()) - 0.04, dz = std::abs(c.z()) - 0.1;
  const double cylinder = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
  const double sphere = (p - Vector3d(-0.05, 0.02, 0.45)).norm() - 0.05;
  return std::min({box, cylinder, sphere});
}

TEST(ConvexPartsProximity, PrimitiveElementsAreTheirOwnPartsMeasuredExactly) {
  // The convex hull of a cylinder's or sphere's polygons reaches up to 0.9 % and 2.9 % of its radius
  // past it (the `convex` shape); a part of convex_parts is the primitive itself.
  const RobotModel model = RobotModel::fromUrdfString(kPrimitives);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Vector3d centre = Vector3d(0.02, 0.0, 0.25) + Vector3d(0.25 * U(rng), 0.25 * U(rng), 0.3 * U(rng));
    const double radius = 0.02;
    const double exact = toPrimitives(centre) - radius;
    if (exact < 0.005) continue;
    const std::vector<Witness> ws =
        rows(model, {Obstacle::sphere("s", radius, Motion::fixed(at(centre)))}, LinkGeometry::kConvexParts, Eigen::VectorXd::Zero(1));
    ASSERT_FALSE(ws.empty()) << trial;
    double nearest = 1e9;
    for (const Witness& w : ws) {
      nearest = std::min(nearest, w.distance);
      EXPECT_NEAR((w.p_link_W - w.p_obstacle_W).norm(), w.distance, 1e-9);
      EXPECT_NEAR(w.normal_W.dot((w.p_link_W - w.p_obstacle_W).normalized()), 1.0, 1e-9);
      EXPECT_NEAR(std::abs((w.p_obstacle_W - centre).norm() - radius), 0.0, 1e-9);
    }
    EXPECT_NEAR(nearest, exact, 1e-9) << "trial " << trial;
    // Each row's point lies on the surface of the primitives or inside another of them.
    for (const Witness& w : ws) EXPECT_LE(toPrimitives(w.p_link_W), 1e-9);
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

// The bent tube of test_meshes.hpp as an OBJ.
std::string bentTubeObj() {
  const Mesh m = test::bentTube(32);
  std::ostringstream obj;
  for (const Vector3d& v : m.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Eigen::Vector3i& t : m.triangles) obj << "f " << t.x() + 1 << " " << t.y() + 1 << " " << t.z() + 1 << "\n";
  return obj.str();
}

TEST(ConvexPartsProximity, ABallSweepingAlongABentLinkSeesEachRowsNormalTurnContinuously) {
  // One row a part, each part convex: the normal of each row (one pair id) turns by at most the
  // step over the distance as the ball moves (the nearest point of a convex set moves no faster than
  // the ball); the nearest row's distance changes by at most the step. A row that stood for the
  // nearest part of the link would jump from part to part.
  const fs::path dir = fs::temp_directory_path() / ("irk_parts_sweep_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "tube.obj") << bentTubeObj();
  // The link turns about z under a fixed ball: the ball sweeps along it.
  const RobotModel model = RobotModel::fromUrdfString(R"(<robot name="t"><link name="base"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="bar"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
      <link name="bar"><collision><geometry><mesh filename=")" + (dir / "tube.obj").string() +
                                                      R"("/></geometry></collision></link></robot>)");
  const double radius = 0.02, step = 0.001;
  ProximityOptions options;
  options.link_geometry = LinkGeometry::kConvexParts;
  options.self_collision = false;
  options.query_distance = 0.5;
  KinematicsData data(model);
  for (const double path : {0.15 + 0.03 + 0.03 + radius, 0.15 - 0.03 - 0.02 - radius}) {  // outside and inside the bend
    Proximity proximity(model, {Obstacle::sphere("s", radius, Motion::fixed(at(Vector3d(path, 0.0, 0.01))))}, options);
    std::map<std::int64_t, Vector3d> last;
    std::set<std::int64_t> ids;
    double last_nearest = -1.0;
    const int steps = static_cast<int>(0.5 * M_PI * path / step);
    std::vector<Witness> ws;
    for (int s = 0; s <= steps; ++s) {
      forwardKinematics(model, data, Eigen::VectorXd::Constant(1, -0.5 * M_PI * s / steps));
      ws.clear();
      proximity.compute(data, 0.0, ws);
      ASSERT_FALSE(ws.empty());
      double nearest = 1e9;
      std::map<std::int64_t, Vector3d> now;
      for (const Witness& w : ws) {
        nearest = std::min(nearest, w.distance);
        now[w.pair_id] = w.normal_W;
        ids.insert(w.pair_id);
        if (last.count(w.pair_id)) {
          const double turn = std::acos(std::clamp(last[w.pair_id].dot(w.normal_W), -1.0, 1.0));
          ASSERT_LE(turn, 2.0 * step / std::max(w.distance, 0.005) + 1e-9)
              << "path " << path << ", step " << s << ": row " << w.pair_id << " turned " << turn << " rad";
        }
      }
      if (last_nearest >= 0.0) EXPECT_LE(std::abs(nearest - last_nearest), 1.01 * step) << "path " << path << ", step " << s;
      last_nearest = nearest;
      last = now;
    }
    EXPECT_GE(ids.size(), 3u) << "the sweep passes several parts";
  }
  fs::remove_all(dir);
}

// base – link_1 (a cylinder, z 0..0.2) – link_2 (none) – link_3 (a cylinder, z 0.23..0.43): two
// joints apart, end to end, 3 cm between their flat ends.
const char* const kEndToEnd = R"(<robot name="e"><link name="base"/>
  <joint name="j0" type="revolute"><parent link="base"/><child link="link_1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="link_1"><collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="link_1"/><child link="link_2"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="link_2"/>
  <joint name="j2" type="revolute"><parent link="link_2"/><child link="link_3"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="link_3"><collision><origin xyz="0 0 0.13"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision></link>
</robot>)";

TEST(ConvexPartsProximity, SelfPairsAreMeasuredOnTheRunsShape) {
  const RobotModel model = RobotModel::fromUrdfString(kEndToEnd);
  const Eigen::VectorXd q = Eigen::Vector3d(0.1, -0.3, 0.2);
  for (const LinkGeometry kind : {LinkGeometry::kConvex, LinkGeometry::kConvexParts, LinkGeometry::kCapsule}) {
    const std::vector<Witness> ws = rows(model, {}, kind, q, true);
    ASSERT_EQ(ws.size(), 1u) << to_string(kind);
    const Witness& w = ws[0];
    EXPECT_EQ(model.links()[w.link].name, "link_1");
    EXPECT_EQ(model.links()[w.other_link].name, "link_3");
    if (kind == LinkGeometry::kCapsule) {
      EXPECT_LT(w.distance, 0.03 - 2 * 0.05 + 1e-3);  // each capsule sticks out past its ends by its radius
      continue;
    }
    EXPECT_NEAR(w.distance, 0.03, 1e-6) << to_string(kind);
    EXPECT_NEAR(w.normal_W.z(), -1.0, 1e-6) << to_string(kind);  // link_1 leaves downward
    EXPECT_NEAR((w.p_link_W - w.p_obstacle_W).norm(), w.distance, 1e-9) << to_string(kind);
  }
}

}  // namespace
}  // namespace irk::geometry
