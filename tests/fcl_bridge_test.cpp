// The bridge to FCL: a link capsule against FCL shapes agrees with the closed forms, FCL's swapped
// nearest points against meshes are put back in order, penetration gives a depth and a unit
// normal, and the pairs FCL measures are known before a run.

#include "fcl_bridge.hpp"

#include <gtest/gtest.h>

#include <random>

#include "closest_points.hpp"
#include "irk/geometry/shapes.hpp"
#include "support/test_support.hpp"

namespace irk::geometry::detail {
namespace {

using Eigen::Vector3d;
using test::CompareMatrices;

// A box as a mesh obstacle (12 triangles), to compare FCL's mesh path with the closed form.
Obstacle boxMesh(const Vector3d& size) {
  auto mesh = std::make_shared<Mesh>();
  for (int i = 0; i < 8; ++i) {
    mesh->vertices.push_back({(i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z()});
  }
  const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                            {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  for (const auto& f : faces) mesh->triangles.emplace_back(f[0], f[1], f[2]);
  return Obstacle::fromMesh("m", mesh, Motion::fixed(Eigen::Isometry3d::Identity()));
}

TEST(FclBridge, CapsuleAgainstABoxAndAMeshBoxAgreesWithTheClosedForm) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3d size(0.4, 0.3, 0.2);
  const auto box = obstacleGeometry(Obstacle::box("b", size, Motion::fixed(Eigen::Isometry3d::Identity())));
  const auto mesh = obstacleGeometry(boxMesh(size));
  const double r = 0.03;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(u(rng), Vector3d(u(rng), u(rng), 1.0).normalized()).toRotationMatrix();
    X.translation() = Vector3d(u(rng), u(rng), u(rng)) * 0.1;
    Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    a *= 1.5, b *= 1.5;
    double s;
    Vector3d on_box;
    const double closed = segmentToBox(X.inverse() * a, X.inverse() * b, 0.5 * size, s, on_box) - r;
    if (closed < 0.01) continue;  // apart only: penetration is the next test's
    const auto capsule = capsuleGeometry(r, (b - a).norm());
    for (const auto& shape : {box, mesh}) {
      Witness w;
      ASSERT_TRUE(fclWitness(*capsule, capsulePose(a, b), *shape, X, a, b, r, *makeFclContacts(), w));
      EXPECT_NEAR(w.distance, closed, 1e-6) << trial;
      // The link's point on the capsule's surface, the obstacle's on the box (not swapped).
      EXPECT_NEAR((Capsule{a, b, r}.distance(w.p_link_W)), 0.0, 1e-6) << trial;
      EXPECT_NEAR((w.p_link_W - w.p_obstacle_W).norm(), w.distance, 1e-6);
      EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-12);
      EXPECT_GT(w.normal_W.dot(w.p_link_W - w.p_obstacle_W), 0.0);
    }
  }
}

// The capsule a–b of radius r against the 0.4 m cube at the origin, the capsule moved by `shift`.
Witness capsuleInCube(const Vector3d& a, const Vector3d& b, double r, const Vector3d& shift = Vector3d::Zero()) {
  const auto cube = obstacleGeometry(Obstacle::box("b", Vector3d(0.4, 0.4, 0.4), Motion::fixed(Eigen::Isometry3d::Identity())));
  Witness w;
  EXPECT_TRUE(fclWitness(*capsuleGeometry(r, (b - a).norm()), capsulePose(a + shift, b + shift), *cube,
                         Eigen::Isometry3d::Identity(), a + shift, b + shift, r, *makeFclContacts(), w));
  return w;
}

TEST(FclBridge, PenetrationGivesTheDepthAndTheNormalThatPushesTheLinkOut) {
  // A capsule along x under the cube's top face (z = 0.2), its axis at z: it leaves the cube
  // fastest upward, by the depth 0.2 − z + r (the other faces are 0.08 m or more farther).
  const double r = 0.02;
  for (const double z : {0.15, 0.17, 0.19, 0.205, 0.215}) {
    const Vector3d a(-0.1, 0.03, z), b(0.1, 0.03, z);
    const Witness w = capsuleInCube(a, b, r);
    const double depth = 0.2 - z + r;
    EXPECT_NEAR(w.distance, -depth, 1e-6) << "z " << z;
    EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-12);
    EXPECT_GT(w.normal_W.z(), 0.999) << "z " << z << ": normal " << w.normal_W.transpose();
    // Moved a little along the normal, the link is less deep by as much; moved against it, deeper.
    const double e = 1e-3;
    EXPECT_NEAR(capsuleInCube(a, b, r, e * w.normal_W).distance - w.distance, e, 1e-6) << "z " << z;
    EXPECT_NEAR(capsuleInCube(a, b, r, -e * w.normal_W).distance - w.distance, -e, 1e-6) << "z " << z;
  }
}

TEST(FclBridge, ThePairsFclMeasuresAreKnownBeforeARun) {
  const auto capsule = capsuleGeometry(0.02, 0.3);
  EXPECT_TRUE(fclSupportsPair(*capsule, *obstacleGeometry(boxMesh(Vector3d(0.1, 0.1, 0.1)))));
  EXPECT_TRUE(fclSupportsPair(*capsule, *obstacleGeometry(Obstacle::box("b", Vector3d(0.1, 0.2, 0.3),
                                                                          Motion::fixed(Eigen::Isometry3d::Identity())))));
  EXPECT_TRUE(fclSupportsPair(*capsuleGeometry(0.02, 0.0), *obstacleGeometry(boxMesh(Vector3d(0.1, 0.1, 0.1)))));
  // (The pair FCL does not measure: fcl_support_test, which links FCL itself.)
}

TEST(FclBridge, ASphereLinkAgainstAMeshGetsWorldPoints) {
  // A link whose capsule has no length is an FCL sphere; FCL 0.7 answers a sphere against a mesh
  // in each object's own frame.
  const auto mesh = obstacleGeometry(boxMesh(Vector3d(0.2, 0.1, 0.3)));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.6, Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  X.translation() = Vector3d(0.3, -0.2, 0.1);
  const Vector3d c(0.7, 0.1, 0.3);
  const double r = 0.04;
  Witness w;
  ASSERT_TRUE(fclWitness(*capsuleGeometry(r, 0.0), capsulePose(c, c), *mesh, X, c, c, r, *makeFclContacts(), w));
  double s;
  Vector3d on_box;
  const double closed = segmentToBox(X.inverse() * c, X.inverse() * c, Vector3d(0.1, 0.05, 0.15), s, on_box) - r;
  EXPECT_NEAR(w.distance, closed, 1e-9);
  EXPECT_TRUE(CompareMatrices(w.p_obstacle_W, X * on_box, 1e-9));
  EXPECT_NEAR((w.p_link_W - c).norm(), r, 1e-9);
  EXPECT_NEAR((w.p_link_W - w.p_obstacle_W).norm(), w.distance, 1e-9);
  EXPECT_TRUE(CompareMatrices(w.normal_W, (w.p_link_W - w.p_obstacle_W).normalized(), 1e-9));
}


}  // namespace
}  // namespace irk::geometry::detail
