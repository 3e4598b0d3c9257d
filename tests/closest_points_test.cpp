// The closed-form kernels of the distance queries, each against brute force: closest points of
// segments, segment-box, segment-cylinder, the depth of a segment inside a box or a cylinder, the
// crease normal and the round witness.

#include "closest_points.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace irk::geometry::detail {
namespace {

using Eigen::Vector3d;

Vector3d randomPoint(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// min over a grid of the distance between the points of two segments, and the grid's error bound.
double bruteSegmentSegment(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2, int n) {
  double best = 1e300;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const Vector3d a = p1 + (q1 - p1) * (static_cast<double>(i) / n);
      const Vector3d b = p2 + (q2 - p2) * (static_cast<double>(j) / n);
      best = std::min(best, (a - b).norm());
    }
  }
  return best;
}

TEST(ClosestPoints, SegmentSegmentMatchesBruteForceIncludingDegenerateAndParallelSegments) {
  std::mt19937 rng(3);
  const int n = 300;
  for (int trial = 0; trial < 300; ++trial) {
    Vector3d p1 = randomPoint(rng, 1.0), q1 = randomPoint(rng, 1.0), p2 = randomPoint(rng, 1.0), q2 = randomPoint(rng, 1.0);
    if (trial % 10 == 1) q1 = p1;                               // a point
    if (trial % 10 == 2) q2 = p2;                               // a point
    if (trial % 10 == 3) q1 = p1, q2 = p2;                      // two points
    if (trial % 10 == 4) q2 = p2 + (q1 - p1) * 0.7;             // parallel
    if (trial % 10 == 5) p2 = p1 + Vector3d(0, 0, 0.1), q2 = q1 + Vector3d(0, 0, 0.1);  // parallel, overlapping
    double s = -1, t = -1;
    segmentSegment(p1, q1, p2, q2, s, t);
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    ASSERT_GE(t, 0.0);
    ASSERT_LE(t, 1.0);
    const double exact = ((p1 + s * (q1 - p1)) - (p2 + t * (q2 - p2))).norm();
    const double brute = bruteSegmentSegment(p1, q1, p2, q2, n);
    EXPECT_LE(exact, brute + 1e-12) << trial;
    EXPECT_GE(exact, brute - ((q1 - p1).norm() + (q2 - p2).norm()) / n - 1e-12) << trial;
  }
}

TEST(ClosestPoints, ClosestOnSegmentIsTheNearestSample) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d a = randomPoint(rng, 1.0), b = trial % 7 == 0 ? a : randomPoint(rng, 1.0), p = randomPoint(rng, 2.0);
    const double u = closestOnSegment(a, b, p);
    ASSERT_GE(u, 0.0);
    ASSERT_LE(u, 1.0);
    const double exact = (a + u * (b - a) - p).norm();
    for (int k = 0; k <= 1000; ++k) EXPECT_LE(exact, (a + (b - a) * (k / 1000.0) - p).norm() + 1e-12);
  }
}

double boxDistance(const Vector3d& p, const Vector3d& h) { return (p - p.cwiseMax(-h).cwiseMin(h)).norm(); }

TEST(ClosestPoints, SegmentToBoxIsExactAgainstDenseSampling) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d h(0.3, 0.2, 0.1);
    Vector3d a = randomPoint(rng, 1.0), b = randomPoint(rng, 1.0);
    if (trial % 5 == 0) b = a + Vector3d(0.5, 0, 0);  // axis-parallel
    double u;
    Vector3d on_box;
    const double d = segmentToBox(a, b, h, u, on_box);
    EXPECT_TRUE((on_box.cwiseAbs().array() <= h.array() + 1e-15).all());
    EXPECT_NEAR(d, (a + u * (b - a) - on_box).norm(), 1e-12);
    double brute = 1e300;
    for (int k = 0; k <= 4000; ++k) brute = std::min(brute, boxDistance(a + (b - a) * (k / 4000.0), h));
    EXPECT_LE(d, brute + 1e-12) << trial;
    EXPECT_GE(d, brute - (b - a).norm() / 4000.0 - 1e-12) << trial;
  }
}

TEST(ClosestPoints, SegmentToACylinderThroughItsNearestPointMap) {
  std::mt19937 rng(11);
  const double R = 0.2, H = 0.3;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d a = randomPoint(rng, 1.0), b = randomPoint(rng, 1.0);
    double u;
    Vector3d on;
    const double d = segmentToConvex(a, b, [&](const Vector3d& p) { return nearestOnCylinder(p, R, H); }, u, on);
    EXPECT_LE(std::hypot(on.x(), on.y()), R + 1e-12);
    EXPECT_LE(std::abs(on.z()), H + 1e-12);
    double brute = 1e300;
    for (int k = 0; k <= 4000; ++k) {
      const Vector3d p = a + (b - a) * (k / 4000.0);
      brute = std::min(brute, (p - nearestOnCylinder(p, R, H)).norm());
    }
    EXPECT_LE(d, brute + 1e-9) << trial;
    EXPECT_GE(d, brute - (b - a).norm() / 4000.0 - 1e-9) << trial;
  }
}

// The signed distance of a segment's deepest point inside a solid, against dense sampling.
TEST(ClosestPoints, DeepestPointsInsideABoxAndACylinderAreTheDeepestSamples) {
  std::mt19937 rng(13);
  const Vector3d h(0.3, 0.2, 0.25);
  const double R = 0.25, H = 0.3, r = 0.02;
  const Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int trial = 0; trial < 200; ++trial) {
    // Through the middle, so that the axis enters both solids.
    const Vector3d dir = randomPoint(rng, 1.0).normalized();
    const Vector3d a = -0.6 * dir + randomPoint(rng, 0.05), b = 0.6 * dir + randomPoint(rng, 0.05);
    double box_brute = 1e300, cyl_brute = 1e300;
    for (int k = 0; k <= 4000; ++k) {
      const Vector3d p = a + (b - a) * (k / 4000.0);
      box_brute = std::min(box_brute, (p.cwiseAbs() - h).maxCoeff());
      cyl_brute = std::min(cyl_brute, std::max(std::hypot(p.x(), p.y()) - R, std::abs(p.z()) - H));
    }
    Witness w;
    deepestInBox(a, b, h, r, X, w);
    EXPECT_NEAR(w.distance, box_brute - r, 1.3 / 4000.0) << trial;
    EXPECT_LE(w.distance, box_brute - r + 1e-12);
    EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-12);
    EXPECT_TRUE((w.p_obstacle_W.cwiseAbs().array() <= h.array() + 1e-12).all());  // on the box
    deepestInCylinder(a, b, R, H, r, X, w);
    EXPECT_NEAR(w.distance, cyl_brute - r, 1.3 / 4000.0) << trial;
    EXPECT_LE(w.distance, cyl_brute - r + 1e-12);
    EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-12);
  }
}

TEST(ClosestPoints, CreaseNormalKeepsTheDepthConstantAlongTheSegment) {
  const Vector3d nx = Vector3d::UnitX(), ny = Vector3d::UnitY();
  // Opposite slopes along d: the crease normal is orthogonal to d (the depth does not change as
  // the deepest point slides along the crease).
  const Vector3d d = Vector3d(1.0, -2.0, 0.3);
  const Vector3d n = creaseNormal(nx, ny, d);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  EXPECT_NEAR(n.dot(d), 0.0, 1e-12);
  EXPECT_GT(n.dot(nx), 0.0);
  EXPECT_GT(n.dot(ny), 0.0);
  // Same slopes: the first piece's normal.
  EXPECT_EQ(creaseNormal(nx, ny, Vector3d(1.0, 1.0, 0.0)), nx);
}

TEST(ClosestPoints, RoundWitnessSubtractsTheRadiiAndHandlesCoincidentCores) {
  Witness w;
  roundWitness(Vector3d(1, 0, 0), 0.1, Vector3d(0, 0, 0), 0.2, Vector3d::UnitZ(), w);
  EXPECT_DOUBLE_EQ(w.distance, 0.7);
  EXPECT_TRUE(w.normal_W.isApprox(Vector3d::UnitX()));
  EXPECT_TRUE(w.p_link_W.isApprox(Vector3d(0.9, 0, 0)));
  EXPECT_TRUE(w.p_obstacle_W.isApprox(Vector3d(0.2, 0, 0)));
  roundWitness(Vector3d(0, 0, 0), 0.1, Vector3d(0, 0, 0), 0.2, Vector3d::UnitZ(), w);
  EXPECT_DOUBLE_EQ(w.distance, -0.30000000000000004);
  EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-15);
  EXPECT_NEAR(w.normal_W.dot(Vector3d::UnitZ()), 0.0, 1e-15);
}

TEST(ClosestPoints, GoldenSectionFindsTheMinimumOfAConvexFunction) {
  for (const double m : {0.0, 0.123, 0.5, 0.999}) {
    const double x = goldenSectionArgmin([&](double u) { return (u - m) * (u - m); }, 200, 1e-14);
    EXPECT_NEAR(x, m, 1e-7);
  }
}

}  // namespace
TEST(ClosestPoints, ClosestOnTriangleIsTheNearestOfDenseSamplesOfTheTriangle) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(U(rng), U(rng), U(rng)), b(U(rng), U(rng), U(rng));
    // Some slivers: c nearly on the line ab.
    const Eigen::Vector3d c = trial % 10 == 0 ? Eigen::Vector3d(0.5 * (a + b) + 1e-4 * Eigen::Vector3d(U(rng), U(rng), U(rng)))
                                              : Eigen::Vector3d(U(rng), U(rng), U(rng));
    const Eigen::Vector3d p = 2.0 * Eigen::Vector3d(U(rng), U(rng), U(rng));
    const Eigen::Vector3d q = closestOnTriangle(p, a, b, c);
    // q lies on the triangle: its barycentric coordinates are in [0, 1].
    constexpr int n = 200;
    double best = 1e9;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) best = std::min(best, (a + (b - a) * i / n + (c - a) * j / n - p).norm());
    }
    const double spacing = std::max({(b - a).norm(), (c - a).norm()}) / n;
    EXPECT_LE((q - p).norm(), best + 1e-12) << "trial " << trial;
    EXPECT_GE((q - p).norm(), best - spacing) << "trial " << trial;
  }
}

}  // namespace irk::geometry::detail
