// The convex_parts link shape in the queries: primitive elements measured as themselves (exact),
// one row a part whose normal turns continuously as a ball or a box sweeps along a bent link (no
// row jumps from part to part), the parts' GJK against brute force, clouds part by part on the
// voxel tree as on the index, and self pairs measured on the run's shape (two end-to-end cylinders
// 3 cm apart read 3 cm, not the capsules' overlap).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <random>
#include <sstream>

#include <unistd.h>

#include "irk/geometry/convex_parts.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/proximity.hpp"
#include "scenes.hpp"
#include "support/test_meshes.hpp"
#include "closest_points.hpp"
#include "support_gjk.hpp"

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

// The convex_parts rows of a one-joint model at 0 against a fixed ball.
std::vector<Witness> ballRows(const RobotModel& model, const Vector3d& centre, double radius) {
  return rows(model, {Obstacle::sphere("s", radius, Motion::fixed(at(centre)))}, LinkGeometry::kConvexParts, Eigen::VectorXd::Zero(1));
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
    const std::vector<Witness> ws = ballRows(model, centre, radius);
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
  obj.precision(17);  // the mesh to the bit (the brute forces measure it)
  for (const Vector3d& v : m.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Eigen::Vector3i& t : m.triangles) obj << "f " << t.x() + 1 << " " << t.y() + 1 << " " << t.z() + 1 << "\n";
  return obj.str();
}

// A link of the bent tube (written to `dir`) turning about z.
RobotModel tubeLink(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "tube.obj") << bentTubeObj();
  return RobotModel::fromUrdfString(R"(<robot name="t"><link name="base"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="bar"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
      <link name="bar"><collision><geometry><mesh filename=")" + (dir / "tube.obj").string() +
                                    R"("/></geometry></collision></link></robot>)");
}

TEST(ConvexPartsProximity, ABallSweepingAlongABentLinkSeesEachRowsNormalTurnContinuously) {
  // One row a part, each part convex: the normal of each row (one pair id) turns by at most the
  // step over the distance as the ball moves (the nearest point of a convex set moves no faster than
  // the ball); the nearest row's distance changes by at most the step. A row that stood for the
  // nearest part of the link would jump from part to part.
  const fs::path dir = fs::temp_directory_path() / ("irk_parts_sweep_" + std::to_string(::getpid()));
  // The link turns about z under a fixed ball: the ball sweeps along it.
  const RobotModel model = tubeLink(dir);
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

TEST(ConvexPartsProximity, ABallAgainstMeshPartsMatchesTheBruteForceOverTheirHullsTriangles) {
  // Balls about the bent tube's parts, near and far and on both sides of the bend: each row is a
  // ball's distance to one part's hull (brute force over the hull's triangles) and the nearest row
  // the nearest part's; the witness on the link lies on that hull, the normal along the pair.
  const fs::path dir = fs::temp_directory_path() / ("irk_parts_ball_" + std::to_string(::getpid()));
  const RobotModel model = tubeLink(dir);
  const std::vector<LinkParts> parts = linkConvexParts(model);
  ASSERT_EQ(parts.size(), 1u);
  // The distance from p to the hull's triangles, negative when p is on the vertices' mean's side
  // of every triangle's plane (inside).
  auto toHull = [](const ConvexHull& h, const Vector3d& p) {
    Vector3d mean = Vector3d::Zero();
    for (const Vector3d& v : h.vertices) mean += v / static_cast<double>(h.vertices.size());
    double d = 1e9;
    bool inside = true;
    for (const Eigen::Vector3i& t : h.triangles) {
      const Vector3d &a = h.vertices[t[0]], &b = h.vertices[t[1]], &c = h.vertices[t[2]];
      d = std::min(d, (p - detail::closestOnTriangle(p, a, b, c)).norm());
      const Vector3d n = (b - a).cross(c - a);
      if (n.norm() > 1e-15 && n.dot(p - a) * n.dot(mean - a) < 0.0) inside = false;
    }
    return inside ? -d : d;
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Vector3d centre(0.15 + 0.12 * U(rng), 0.15 + 0.12 * U(rng), 0.01 + 0.08 * U(rng));
    const double radius = 0.015;
    double exact = 1e9;
    for (const ConvexPart& part : parts[0].parts) exact = std::min(exact, toHull(part.hull, centre));
    if (std::abs(exact) < 0.002) continue;  // at a hull's surface
    const std::vector<Witness> ws = ballRows(model, centre, radius);
    ASSERT_FALSE(ws.empty()) << trial;
    double nearest = 1e9;
    for (const Witness& w : ws) {
      nearest = std::min(nearest, w.distance);
      double on_hull = 1e9;  // the witness lies on some part's hull, as far from the centre as that hull
      for (const ConvexPart& part : parts[0].parts) on_hull = std::min(on_hull, std::abs(toHull(part.hull, w.p_link_W)));
      EXPECT_LT(on_hull, 1e-7) << trial;
      const double sign = w.distance + radius >= 0.0 ? 1.0 : -1.0;  // the centre inside: out the other way
      EXPECT_NEAR(sign * (w.p_link_W - centre).norm() - radius, w.distance, 1e-9);
      EXPECT_NEAR(w.normal_W.dot(sign * (w.p_link_W - centre).normalized()), 1.0, 1e-9);
    }
    EXPECT_NEAR(nearest, exact - radius, 1e-7) << "trial " << trial;
    ++checked;
  }
  EXPECT_GE(checked, 20);
  fs::remove_all(dir);
}

// Brute force over a core's surface: points of a box's faces or a cylinder's mantle and caps on a
// fine grid.
std::vector<Vector3d> surfaceSamples(const detail::SupportShape& s, int n) {
  std::vector<Vector3d> out;
  using Kind = detail::SupportShape::Kind;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double u = -1.0 + 2.0 * i / n, v = -1.0 + 2.0 * j / n;
      if (s.kind == Kind::kBox) {
        for (int axis = 0; axis < 3; ++axis) {
          for (const double side : {-1.0, 1.0}) {
            Vector3d p;
            p[axis] = side;
            p[(axis + 1) % 3] = u;
            p[(axis + 2) % 3] = v;
            out.push_back(s.X * Vector3d(p.cwiseProduct(s.half)));
          }
        }
      } else if (s.kind == Kind::kCylinder) {
        const double a = M_PI * u, r = s.half.x(), h = s.half.y();
        out.push_back(s.X * Vector3d(r * std::cos(a), r * std::sin(a), h * v));
        for (const double side : {-1.0, 1.0}) out.push_back(s.X * Vector3d(r * 0.5 * (v + 1) * std::cos(a), r * 0.5 * (v + 1) * std::sin(a), side * h));
      }
    }
  }
  return out;
}

// The distance from p to a box or a cylinder (0 inside): closed forms.
double toSolid(const detail::SupportShape& s, const Vector3d& p) {
  const Vector3d q = s.X.inverse() * p;
  if (s.kind == detail::SupportShape::Kind::kBox) return (q.cwiseAbs() - s.half).cwiseMax(0.0).norm();
  return std::hypot(std::max(std::hypot(q.x(), q.y()) - s.half.x(), 0.0), std::max(std::abs(q.z()) - s.half.y(), 0.0));
}

TEST(ConvexPartsGjk, CoresApartMatchTheBruteForceWithWitnessesOnBothSurfaces) {
  // Boxes and cylinders turned at random against each other: the distance is the brute force's
  // (one's surface on a grid against the other's closed form: within the grid's spacing, and never
  // more), the witnesses lie on the two surfaces that
  // distance apart, and the answer does not depend on the warm start.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  using Kind = detail::SupportShape::Kind;
  auto shape = [&](Kind kind) {
    detail::SupportShape s;
    s.kind = kind;
    s.X = Eigen::Translation3d(0.3 * U(rng), 0.3 * U(rng), 0.3 * U(rng)) *
          Eigen::AngleAxisd(M_PI * U(rng), Vector3d(U(rng), U(rng), U(rng)).normalized());
    s.half = kind == Kind::kBox ? Vector3d(0.06 + 0.05 * U(rng), 0.06 + 0.05 * U(rng), 0.06 + 0.05 * U(rng))
                                : Vector3d(0.05 + 0.03 * U(rng), 0.08 + 0.05 * U(rng), 0.0);
    return s;
  };
  int apart = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const detail::SupportShape a = shape(trial % 2 ? Kind::kBox : Kind::kCylinder), b = shape(trial % 3 ? Kind::kCylinder : Kind::kBox);
    detail::CoreDistance d, warm;
    if (!detail::coreDistance(a, b, Vector3d::Zero(), d)) continue;
    ++apart;
    const int n = 80;
    double brute = 1e9;
    for (const Vector3d& p : surfaceSamples(a, n)) brute = std::min(brute, toSolid(b, p));
    const double spacing = 2.0 * 0.2 * M_PI / n;  // the grid's spacing on the largest of these shapes
    EXPECT_LE(d.distance, brute + 1e-9) << trial;
    EXPECT_GE(d.distance, brute - 2.0 * spacing) << trial;
    EXPECT_NEAR((d.on_a - d.on_b).norm(), d.distance, 1e-12) << trial;
    // On the surfaces: the support along the normal reaches the witness (it is extreme along it).
    const Vector3d n_ab = (d.on_a - d.on_b) / d.distance;
    EXPECT_NEAR(n_ab.dot(d.on_b), n_ab.dot(b.support(n_ab)), 1e-8) << trial;
    EXPECT_NEAR(n_ab.dot(d.on_a), n_ab.dot(a.support(-n_ab)), 1e-8) << trial;
    ASSERT_TRUE(detail::coreDistance(a, b, Vector3d(U(rng), U(rng), U(rng)), warm)) << trial;
    EXPECT_NEAR(warm.distance, d.distance, 1e-8) << trial;
  }
  EXPECT_GE(apart, 50);
}

TEST(ConvexPartsProximity, ABoxPassingABentLinkSeesEachRowsNormalTurnContinuouslyWithinTheTolerance) {
  // GJK on the tube's parts against a box: each row (part) moves continuously, the nearest row lies
  // within the tolerance of the mesh's own distance (brute force over its triangles, which the
  // parts contain), and the witnesses lie on the box and that distance apart.
  const fs::path dir = fs::temp_directory_path() / ("irk_parts_box_" + std::to_string(::getpid()));
  const RobotModel model = tubeLink(dir);
  const Mesh tube = test::bentTube(32);
  ProximityOptions options;
  options.link_geometry = LinkGeometry::kConvexParts;
  options.self_collision = false;
  options.query_distance = 0.5;
  const Vector3d half(0.02, 0.05, 0.04);
  Eigen::Isometry3d X_box = at(Vector3d(0.26, 0.0, 0.01));
  X_box.linear() = Eigen::AngleAxisd(0.3, Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  Proximity proximity(model, {Obstacle::box("b", 2.0 * half, Motion::fixed(X_box))}, options);
  KinematicsData data(model);
  const double step = 0.002;
  std::map<std::int64_t, Vector3d> last;
  std::set<std::int64_t> ids;
  std::vector<Witness> ws;
  for (int s = 0; s <= 400; ++s) {
    const double angle = -0.5 * M_PI * s / 400;
    forwardKinematics(model, data, Eigen::VectorXd::Constant(1, angle));
    ws.clear();
    proximity.compute(data, 0.0, ws);
    ASSERT_FALSE(ws.empty());
    std::map<std::int64_t, Vector3d> now;
    double nearest = 1e9;
    for (const Witness& w : ws) {
      nearest = std::min(nearest, w.distance);
      now[w.pair_id] = w.normal_W;
      ids.insert(w.pair_id);
      EXPECT_NEAR((w.p_link_W - w.p_obstacle_W).norm(), std::abs(w.distance), 1e-9);
      const Vector3d on_box = X_box.inverse() * w.p_obstacle_W;
      EXPECT_NEAR((on_box.cwiseAbs() - half).maxCoeff(), 0.0, 1e-9) << "the obstacle's point is off the box";
      if (last.count(w.pair_id)) {
        const double turn = std::acos(std::clamp(last[w.pair_id].dot(w.normal_W), -1.0, 1.0));
        ASSERT_LE(turn, 0.35) << "step " << s << ": row " << w.pair_id << " turned " << turn << " rad";
      }
    }
    // The mesh's distance by brute force: its vertices and its triangles' points, in the box's frame.
    const Eigen::Isometry3d to_box = X_box.inverse() * linkPose(data, model.linkIndex("bar"));
    double mesh = 1e9;
    for (const Eigen::Vector3i& t : tube.triangles) {
      for (int i = 0; i <= 4; ++i) {
        for (int j = 0; i + j <= 4; ++j) {
          const Vector3d p = to_box * ((1.0 - 0.25 * (i + j)) * tube.vertices[t[0]] + 0.25 * i * tube.vertices[t[1]] + 0.25 * j * tube.vertices[t[2]]);
          mesh = std::min(mesh, (p.cwiseAbs() - half).cwiseMax(0.0).norm());
        }
      }
    }
    // (Qhull's merge of nearly coplanar facets leaves a mesh vertex up to a few nm outside its part.)
    EXPECT_LE(nearest, mesh + 1e-8) << "step " << s << ": the parts contain the mesh, over by " << nearest - mesh;
    EXPECT_GE(nearest, mesh - 0.005 - 0.01) << "step " << s << ": within the tolerance (and the samples' spacing)";
    last = now;
  }
  EXPECT_GE(ids.size(), 3u) << "the sweep passes several parts";
  fs::remove_all(dir);
}

TEST(ConvexPartsProximity, CloudsAreMeasuredPartByPartOnTheVoxelTreeAsOnTheIndexASphereAsItself) {
  // The primitives' link over a small cloud: the voxel tree (the default query) gives what the voxel
  // index gives, part for part, and the sphere part's row is the ball's exact distance to the
  // nearest voxel ball (brute force), not its polygon hull's.
  const RobotModel model = RobotModel::fromUrdfString(kPrimitives);
  PointCloud cloud;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) cloud.points.emplace_back(-0.3f + 0.02f * i, -0.3f + 0.02f * j, 0.55f + 0.004f * i);
  }
  for (int i = 0; i < 20; ++i) cloud.points.emplace_back(0.2f, -0.2f + 0.02f * i, 0.3f);
  OccupancyMapOptions o;
  o.resolution = 0.02;
  o.mode = InsertMode::kOccupiedOnly;
  auto map = std::make_shared<OccupancyMap>(o);
  map->insert(cloud);
  std::map<CloudQuery, std::vector<Witness>> by_query;
  for (const CloudQuery query : {CloudQuery::kVoxelTree, CloudQuery::kVoxelIndex}) {
    ProximityOptions options;
    options.link_geometry = LinkGeometry::kConvexParts;
    options.self_collision = false;
    options.query_distance = 0.3;
    options.cloud_query = query;
    Proximity proximity(model, {Obstacle::fromCloud("c", map, Motion::fixed(Eigen::Isometry3d::Identity()))}, options);
    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(1));
    proximity.compute(data, 0.0, by_query[query]);
  }
  const std::vector<Witness>&tree = by_query[CloudQuery::kVoxelTree], &index = by_query[CloudQuery::kVoxelIndex];
  ASSERT_EQ(tree.size(), 3u) << "one row a part";
  ASSERT_EQ(index.size(), tree.size());
  for (std::size_t k = 0; k < tree.size(); ++k) {
    EXPECT_EQ(tree[k].pair_id, index[k].pair_id);
    EXPECT_NEAR(tree[k].distance, index[k].distance, 1e-9);
    EXPECT_TRUE(tree[k].p_link_W.isApprox(index[k].p_link_W, 1e-9));
    EXPECT_TRUE(tree[k].normal_W.isApprox(index[k].normal_W, 1e-9));
  }
  const Vector3d centre(-0.05, 0.02, 0.45);
  double brute = 1e9;
  for (const Vector3d& v : map->occupiedCentres()) brute = std::min(brute, (v - centre).norm() - 0.05 - 0.01);
  int on_sphere = 0;
  for (const Witness& w : tree) {
    if (std::abs((w.p_link_W - centre).norm() - 0.05) > 1e-9) continue;
    ++on_sphere;
    EXPECT_NEAR(w.distance, brute, 1e-6) << "the sphere part's row";
  }
  EXPECT_EQ(on_sphere, 1);
}

TEST(ConvexPartsProximity, CloudRowsOfABoxAndACylinderPartAreTheirExactDistances) {
  // Clouds beside, over and across the cylinder's rim and the box: each part's row against the
  // cloud is the primitive's exact distance to the nearest voxel ball (brute force over the voxels),
  // not that of the hull of its polygons (which reaches up to 0.9 % of the cylinder's radius past it).
  const RobotModel model = RobotModel::fromUrdfString(kPrimitives);
  const Eigen::Isometry3d X_cylinder = Eigen::Translation3d(0.1, 0, 0.3) * Eigen::AngleAxisd(0.4, Vector3d::UnitY());
  const Eigen::Isometry3d X_box = Eigen::Translation3d(0, 0, 0.1) * Eigen::AngleAxisd(0.2, Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.3, Vector3d::UnitX());
  auto toCylinder = [&](const Vector3d& p) {
    const Vector3d c = X_cylinder.inverse() * p;
    const double dr = std::hypot(c.x(), c.y()) - 0.04, dz = std::abs(c.z()) - 0.1;
    return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
  };
  auto toBox = [&](const Vector3d& p) {
    const Vector3d over = (X_box.inverse() * p).cwiseAbs() - Vector3d(0.05, 0.03, 0.1);
    return over.cwiseMax(0.0).norm() + std::min(over.maxCoeff(), 0.0);
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int cylinders = 0, boxes = 0;
  for (int trial = 0; trial < 12; ++trial) {
    // A small patch of points a few cm off the cylinder (its mantle, its caps, its rims).
    const Vector3d dir = Vector3d(U(rng), U(rng), U(rng)).normalized();
    const Vector3d centre = X_cylinder * Vector3d(0.09 * dir.x(), 0.09 * dir.y(), 0.16 * dir.z());
    PointCloud cloud;
    for (int i = 0; i < 40; ++i) cloud.points.push_back((centre + 0.02 * Vector3d(U(rng), U(rng), U(rng))).cast<float>());
    const auto map = reference::occupiedMap(cloud, 0.01);
    ProximityOptions options;
    options.link_geometry = LinkGeometry::kConvexParts;
    options.self_collision = false;
    options.query_distance = 0.4;
    Proximity proximity(model, {Obstacle::fromCloud("c", map, Motion::fixed(Eigen::Isometry3d::Identity()))}, options);
    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(1));
    std::vector<Witness> out;
    proximity.compute(data, 0.0, out);
    double cylinder = 1e9, box = 1e9;
    for (const Vector3d& v : map->occupiedCentres()) {
      cylinder = std::min(cylinder, toCylinder(v) - 0.005);
      box = std::min(box, toBox(v) - 0.005);
    }
    for (const Witness& w : out) {
      EXPECT_NEAR((w.p_link_W - w.p_obstacle_W).norm(), std::abs(w.distance), 1e-9);
      if (std::abs(toCylinder(w.p_link_W)) < 1e-9 ) {
        EXPECT_NEAR(w.distance, cylinder, 1e-6) << "trial " << trial << ": the cylinder part's row";
        ++cylinders;
      } else if (std::abs(toBox(w.p_link_W)) < 1e-9 ) {
        EXPECT_NEAR(w.distance, box, 1e-6) << "trial " << trial << ": the box part's row";
        ++boxes;
      }
    }
  }
  EXPECT_GE(cylinders, 10);
  EXPECT_GE(boxes, 5);
}

TEST(ConvexPartsProximity, PartsTouchingOrInsideAnObstacleGetFiniteRowsOfTheirDepth) {
  // The sphere part's centre on the box's face, then inside it, then on a capsule's axis; a flat box
  // part (one size 0) on a box: the cores touch or overlap, where GJK has no direction and FCL's
  // contact measures. Each row finite, of unit normal, as deep as the closed form says.
  const RobotModel model = RobotModel::fromUrdfString(kPrimitives);
  const Vector3d centre(-0.05, 0.02, 0.45);  // the sphere's (radius 0.05)
  struct Case {
    const char* what;
    Obstacle obstacle;
    double depth;  // of the sphere part
  };
  const std::vector<Case> cases = {
      {"centre on the face", Obstacle::box("b", {0.2, 0.2, 0.2}, Motion::fixed(at(centre + Vector3d(0, 0, 0.1)))), -0.05},
      {"centre 1 cm inside", Obstacle::box("b", {0.2, 0.2, 0.2}, Motion::fixed(at(centre + Vector3d(0, 0, 0.09)))), -0.06},
      {"centre on a capsule's axis", Obstacle::capsule("c", 0.01, 0.2, Motion::fixed(at(centre))), -0.06},
  };
  for (const Case& c : cases) {
    const std::vector<Witness> ws = rows(model, {c.obstacle}, LinkGeometry::kConvexParts, Eigen::VectorXd::Zero(1));
    ASSERT_FALSE(ws.empty()) << c.what;
    double deepest = 1e9;
    for (const Witness& w : ws) {
      ASSERT_TRUE(std::isfinite(w.distance) && w.normal_W.allFinite() && w.p_link_W.allFinite()) << c.what;
      EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-9) << c.what;
      if ((w.p_link_W - centre).norm() < 0.05 + 1e-6) deepest = std::min(deepest, w.distance);
    }
    EXPECT_NEAR(deepest, c.depth, 1e-6) << c.what;
  }
  const RobotModel flat = RobotModel::fromUrdfString(R"(<robot name="f"><link name="base"/>
    <joint name="j" type="prismatic"><parent link="base"/><child link="plate"/><axis xyz="1 0 0"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <link name="plate"><collision><geometry><box size="0.1 0.1 0"/></geometry></collision></link></robot>)");
  for (const double gap : {0.02, 0.0, -0.01}) {
    const std::vector<Witness> ws =
        rows(flat, {Obstacle::box("b", {0.2, 0.2, 0.2}, Motion::fixed(at(Vector3d(0, 0, -0.1 - gap))))}, LinkGeometry::kConvexParts,
             Eigen::VectorXd::Zero(1));
    ASSERT_EQ(ws.size(), 1u) << gap;
    EXPECT_NEAR(ws[0].distance, gap, 1e-6) << gap;
    EXPECT_NEAR(ws[0].normal_W.z(), 1.0, 1e-6) << gap;
  }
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
