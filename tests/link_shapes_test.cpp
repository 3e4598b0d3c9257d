// The link shapes besides the capsule: exact link meshes (brute force over their triangles, an
// obstacle inside a closed one), convex hulls (dense samples, gradients) and several capsules.

#include "irk/geometry/proximity.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "closest_points.hpp"
#include "hull_distance.hpp"
#include "mesh_solid.hpp"
#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "robots.hpp"
#include "support/big_mesh.hpp"
#include "support/proximity_support.hpp"

namespace irk::geometry {
namespace {

using detail::closestOnTriangle;  // tested against sampling in closest_points_test

TEST(Proximity, ExactLinkMeshesAgreeWithBruteForceOverTheirTrianglesAndLieOutsideNoCapsule) {
  IRK_REQUIRE_SHARED();
  ModelOptions mo;
  mo.tip_link = "tool0";
  const RobotModel ur5 = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/ur5/ur5_robot.urdf", mo);
  KinematicsData data(ur5);
  Eigen::VectorXd q(6);
  q << 0.3, -1.0, 1.2, -0.5, 0.4, 0.0;
  forwardKinematics(ur5, data, q);
  const int upper = ur5.requireLink("upper_arm_link");
  const Eigen::Vector3d mid = linkPose(data, upper) * Eigen::Vector3d(0.0, 0.0, 0.25);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // The upper arm's collision mesh, in the world, for the brute force.
  const CollisionElement& element = ur5.links()[upper].collisions.at(0);
  const Mesh mesh = loadMesh(element.mesh_path, element.mesh_scale);
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3d centre = mid + 0.3 * Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
    const double R = 0.03;
    const std::vector<Obstacle> obstacles = {Obstacle::sphere("s", R, Motion::fixed(at(centre)))};
    ProximityOptions exact, capsule;
    exact.link_geometry = LinkGeometry::kExactMeshes;
    exact.self_collision = capsule.self_collision = false;
    Proximity pe(ur5, obstacles, exact), pc(ur5, obstacles, capsule);
    std::vector<Witness> we, wc;
    pe.compute(data, 0.0, we);
    pc.compute(data, 0.0, wc);
    auto of = [&](const std::vector<Witness>& ws) {
      for (const Witness& w : ws) if (w.link == upper) return w.distance;
      return 1e9;
    };
    const double d_exact = of(we), d_capsule = of(wc);
    const Eigen::Isometry3d X = linkPose(data, upper) * element.X_link_geometry;
    double brute = 1e9;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Eigen::Vector3d a = X * mesh.vertices[t.x()], b = X * mesh.vertices[t.y()], c = X * mesh.vertices[t.z()];
      brute = std::min(brute, (closestOnTriangle(centre, a, b, c) - centre).norm() - R);
    }
    if (d_exact > 1e8 || d_exact <= 0.0) continue;
    ++compared;
    EXPECT_NEAR(d_exact, brute, 1e-6);
    EXPECT_GE(d_exact, d_capsule - 1e-9);  // the capsule contains the mesh
  }
  EXPECT_GT(compared, 10);
}


// The nearest of dense samples of every hull triangle: within the sample spacing of the exact
// distance, an independent check of HullDistance (outside points).
double sampledHullDistance(const ConvexHull& hull, const Eigen::Vector3d& p, double& spacing) {
  double best = 1e9;
  spacing = 0.0;
  constexpr int n = 24;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    spacing = std::max({spacing, (b - a).norm() / n, (c - a).norm() / n, (c - b).norm() / n});
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) best = std::min(best, (a + (b - a) * i / n + (c - a) * j / n - p).norm());
    }
  }
  return best;
}

TEST(LinkShapes, HullDistanceAgreesWithDenseSamplesOfTheHullAndIsNegativeInside) {
  const RobotModel model = test::loadIrk7();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int outside = 0, inside = 0;
  for (const LinkCapsule& lc : linkCapsules(model)) {
    const ConvexHull hull = convexHull(linkBoundingPoints(model, lc.link));
    EXPECT_NEAR(hull.volume, lc.hull_volume, 1e-6 * lc.hull_volume + 1e-12) << model.links()[lc.link].name;
    const detail::HullDistance distance(hull);
    const Eigen::Vector3d centre = 0.5 * (lc.capsule.a + lc.capsule.b);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d p = centre + (trial % 2 ? 0.25 : 0.03) * Eigen::Vector3d(U(rng), U(rng), U(rng));
      Eigen::Vector3d nearest;
      const double d = distance.distance(p, 1e9, nearest);
      double spacing = 0;
      const double sampled = sampledHullDistance(hull, p, spacing);
      if (d > 0) {
        ++outside;
        EXPECT_LE(d, sampled + 1e-12);
        EXPECT_GE(d, sampled - spacing);
        EXPECT_NEAR((nearest - p).norm(), d, 1e-12);
        EXPECT_GE(d, lc.capsule.distance(p) - 1e-9);  // the capsule contains the hull
      } else {
        ++inside;
        EXPECT_NEAR(-d, sampled, spacing + 1e-12);  // inside: the nearest face's distance
        EXPECT_LE(lc.capsule.distance(p), 1e-9);
      }
    }
  }
  EXPECT_GT(outside, 20);
  EXPECT_GT(inside, 5);
}

// Points on the convex hull's surface: its vertices and points along every hull edge.
std::vector<Eigen::Vector3d> hullSurfaceSamples(const ConvexHull& hull) {
  std::vector<Eigen::Vector3d> out = hull.vertices;
  for (const Eigen::Vector3i& t : hull.triangles) {
    for (int e = 0; e < 3; ++e) {
      for (int k = 1; k < 16; ++k) out.push_back(hull.vertices[t[e]] + (hull.vertices[t[(e + 1) % 3]] - hull.vertices[t[e]]) * k / 16.0);
    }
  }
  return out;
}

TEST(LinkShapes, SeveralCapsulesPerLinkContainTheHullAndAreTighterThanOne) {
  std::vector<RobotModel> robots;
  robots.push_back(test::loadIrk7());
  if (!test::sharedDir().empty()) {
    ModelOptions panda;
    panda.tip_link = "panda_hand";
    robots.push_back(RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", panda));
    ModelOptions ur5;
    ur5.tip_link = "tool0";
    robots.push_back(RobotModel::fromUrdfFile(test::sharedDir() + "/robots/ur5/ur5_robot.urdf", ur5));
  }
  int split = 0;
  for (const RobotModel& model : robots) {
    const std::vector<LinkCapsule> one = linkCapsules(model);
    const std::vector<LinkCapsule> parts = linkCapsuleParts(model, kMaxCapsulesPerLink, 1.3);
    for (const LinkCapsule& single : one) {
      double total = 0.0;
      std::vector<const LinkCapsule*> mine;
      for (const LinkCapsule& p : parts) {
        if (p.link != single.link) continue;
        mine.push_back(&p);
        total += p.capsule_volume;
      }
      ASSERT_FALSE(mine.empty());
      for (std::size_t k = 0; k < mine.size(); ++k) {  // numbered 0..parts−1, each knowing the count
        EXPECT_EQ(mine[k]->parts, static_cast<int>(mine.size()));
        EXPECT_EQ(mine[k]->part, static_cast<int>(k));
      }
      ASSERT_LE(mine.size(), static_cast<std::size_t>(kMaxCapsulesPerLink));
      EXPECT_LE(total, single.capsule_volume * (1.0 + 1e-12)) << model.links()[single.link].name;
      split += mine.size() > 1;
      // Every point of the hull's surface (so every vertex of the geometry) in some capsule.
      const ConvexHull hull = convexHull(linkBoundingPoints(model, single.link));
      for (const Eigen::Vector3d& x : hullSurfaceSamples(hull)) {
        double inside = 1e9;
        for (const LinkCapsule* p : mine) inside = std::min(inside, p->capsule.distance(x));
        ASSERT_LE(inside, 1e-9) << model.name() << " " << model.links()[single.link].name;
      }
    }
  }
  IRK_SKIPPED_WITHOUT_SHARED("the real robots");  // irk7's links need no split: the count is of the real robots'
  EXPECT_GT(split, 2);
}

TEST(LinkShapes, ConvexWitnessesMatchBruteForceAndTheirNormalsAreTheDistanceGradient) {
  // Link hull vs a sphere (FCL's GJK) and vs a cloud (the voxel index): the distance is the
  // brute-force one over the hull, and moving the link along the normal by e adds e.
  const RobotModel model = test::loadIrk7();
  KinematicsData data(model);
  forwardKinematics(model, data, test::irk7SampleQ());
  const int link = model.requireLink("irk7_link4");
  const Eigen::Isometry3d X_link = linkPose(data, link);
  const ConvexHull hull = convexHull(linkBoundingPoints(model, link, kHullSegments));  // as Proximity's
  const detail::HullDistance distance(hull);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  ProximityOptions convex;
  convex.link_geometry = LinkGeometry::kConvex;
  convex.self_collision = false;
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d centre = X_link * Eigen::Vector3d(0, 0, 0.15) + 0.2 * Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
    const double R = 0.02;
    PointCloud one;
    one.points.emplace_back(centre.cast<float>());
    OccupancyMapOptions mo;
    mo.resolution = 0.01;
    mo.mode = InsertMode::kOccupiedOnly;
    auto map = std::make_shared<OccupancyMap>(mo);
    map->insert(one);
    for (const bool cloud : {false, true}) {
      const Obstacle o = cloud ? Obstacle::fromCloud("c", map, Motion::fixed(Eigen::Isometry3d::Identity()))
                               : Obstacle::sphere("s", R, Motion::fixed(at(centre)));
      Proximity proximity(model, {o}, convex);
      std::vector<Witness> ws;
      proximity.compute(data, 0.0, ws);
      const Witness* w = nullptr;
      for (const Witness& x : ws) if (x.link == link) w = &x;
      if (w == nullptr) continue;
      expectConsistent(*w);
      const Eigen::Vector3d voxel = cloud ? map->occupiedCentres().at(0) : centre;
      const double radius = cloud ? 0.005 : R;
      Eigen::Vector3d nearest;
      const double brute = distance.distance(X_link.inverse() * voxel, 1e9, nearest) - radius;
      double spacing = 0;
      const double sampled = sampledHullDistance(hull, X_link.inverse() * voxel, spacing) - radius;
      if (brute <= 0) continue;
      ++compared;
      EXPECT_NEAR(w->distance, brute, 1e-6) << (cloud ? "cloud" : "sphere");
      EXPECT_NEAR(w->distance, sampled, spacing + 1e-6);
      // The normal is the gradient of the distance in the link's position.
      const double e = 1e-5;
      Eigen::Isometry3d moved = X_link;
      moved.translation() += e * w->normal_W;
      const double after = distance.distance(moved.inverse() * voxel, 1e9, nearest) - radius;
      EXPECT_NEAR(after - brute, e, 1e-7) << (cloud ? "cloud" : "sphere");
    }
  }
  EXPECT_GT(compared, 20);
}


// The control loop's inside test of a closed link surface (each ray against the triangles binned
// under it) answers as the parity over every triangle, for points all over a closed bumpy
// ellipsoid's box, on its grid's cell edges and at its vertices.
TEST(LinkShapes, AClosedSurfacesBinnedInsideTestAgreesWithTheParityOverEveryTriangle) {
  const test::TempFolder folder("irk_link_shapes_test");
  const Mesh mesh = loadMesh(test::writeBumpyEllipsoidStl(folder.path("e.stl"), 60));  // 7 200 triangles
  ASSERT_TRUE(isClosedMesh(mesh));
  const detail::ClosedSurface surface(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int inside = 0, compared = 0;
  for (int k = 0; k < 3000; ++k) {
    Eigen::Vector3d p = Eigen::Vector3d(0.3, 0.0, 0.0) + Eigen::Vector3d(0.11 * U(rng), 0.055 * U(rng), 0.055 * U(rng));
    if (k % 10 == 0) p = mesh.vertices[static_cast<std::size_t>(rng() % mesh.vertices.size())];
    const bool brute = insideClosedMesh(mesh, p);
    EXPECT_EQ(surface.contains(p), brute) << p.transpose();
    inside += brute;
    ++compared;
  }
  EXPECT_GT(inside, 300);
  EXPECT_LT(inside, compared - 300);
}

}  // namespace
}  // namespace irk::geometry
