// The convex parts of a link mesh (convex_parts.hpp): every vertex of the mesh inside a part, and
// no point of a part's surface farther outside the mesh than the tolerance (and than the part's
// stated outward distance), by brute force over the mesh's triangles; a convex mesh is one part;
// a primitive is its own part; the vendor meshes fit in few parts.

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "irk/errors.hpp"
#include "irk/geometry/convex_parts.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "support/test_meshes.hpp"
#include "support/test_support.hpp"

namespace irk::geometry {
namespace {

using Eigen::Vector3d;

// A prism of the polygon `outline` (counter-clockwise, xy) from z = 0 to z = height, its caps a fan
// from outline[fan] (which must see every other vertex): a closed mesh.
Mesh prism(const std::vector<Eigen::Vector2d>& outline, int fan, double height) {
  Mesh m;
  const int n = static_cast<int>(outline.size());
  for (const double z : {0.0, height}) {
    for (const Eigen::Vector2d& p : outline) m.vertices.emplace_back(p.x(), p.y(), z);
  }
  for (int k = 0; k < n; ++k) {
    const int a = k, b = (k + 1) % n;
    m.triangles.emplace_back(a, b, b + n);
    m.triangles.emplace_back(a, b + n, a + n);
  }
  for (int k = 1; k + 1 < n; ++k) {
    const int a = (fan + k) % n, b = (fan + k + 1) % n;
    m.triangles.emplace_back(fan, b, a);
    m.triangles.emplace_back(fan + n, a + n, b + n);
  }
  return m;
}

// An L of two 0.2 × 0.06 arms, 0.05 thick: its hull reaches 0.1 m outside it.
Mesh lShape() {
  return prism({{0, 0}, {0.2, 0}, {0.2, 0.06}, {0.06, 0.06}, {0.06, 0.2}, {0, 0.2}}, 3, 0.05);
}

// The signed distance of p to a hull by its face planes (≤ 0 inside).
double toHullPlanes(const ConvexHull& h, const Vector3d& p) {
  double d = -1e9;
  for (const Eigen::Vector3i& t : h.triangles) {
    const Vector3d& a = h.vertices[t[0]];
    const Vector3d n = (h.vertices[t[1]] - a).cross(h.vertices[t[2]] - a);
    if (n.norm() > 1e-15) d = std::max(d, n.normalized().dot(p - a));
  }
  return d;
}

// Every vertex in a part; every sampled point of every part's surface within the part's stated
// outward distance of the mesh (inside the closed mesh: 0), and that within the tolerance.
void expectTightCover(const Mesh& mesh, const MeshParts& parts, double tolerance, const std::string& what) {
  ASSERT_EQ(parts.hulls.size(), parts.outward.size()) << what;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    double best = 1e9;
    for (const ConvexHull& h : parts.hulls) best = std::min(best, toHullPlanes(h, mesh.vertices[v]));
    ASSERT_LE(best, 1e-9) << what << ": vertex " << v << " lies outside every part";
  }
  const bool closed = isClosedMesh(mesh);
  double worst = 0.0;
  for (std::size_t k = 0; k < parts.hulls.size(); ++k) {
    const ConvexHull& h = parts.hulls[k];
    double found = 0.0;
    for (const Eigen::Vector3i& t : h.triangles) {
      const int n = 5;
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          const Vector3d p = h.vertices[t[0]] + (h.vertices[t[1]] - h.vertices[t[0]]) * i / n +
                             (h.vertices[t[2]] - h.vertices[t[0]]) * j / n;
          const double out = closed && insideClosedMesh(mesh, p) ? 0.0 : bruteForceDistance(mesh, p);
          worst = std::max(worst, out);
          ASSERT_LE(out, parts.outward[k] + 1e-9) << what << ": part " << k << " reaches past its stated distance";
          found = std::max(found, out);
        }
      }
    }
    EXPECT_LE(parts.outward[k], tolerance + 1e-12) << what << ": part " << k;
    // The distance stated as found is one the brute force finds too (its samples are coarser).
    EXPECT_LE(parts.found[k], parts.outward[k]) << what << ": part " << k;
    EXPECT_GE(parts.found[k] + 0.25 * tolerance, found) << what << ": part " << k;
  }
  EXPECT_GT(worst, 0.0) << what;  // the check saw the parts reach out (the mesh is curved or concave)
}

TEST(ConvexParts, AnLShapeIsCutIntoPartsThatContainItAndReachNoFartherOutThanTheTolerance) {
  const Mesh mesh = lShape();
  for (const double tolerance : {0.005, 0.02}) {
    const MeshParts parts = decomposeMesh(mesh, tolerance);
    EXPECT_GE(parts.hulls.size(), 2u);
    EXPECT_LE(parts.hulls.size(), 8u);
    double volume = 0.0;
    for (const ConvexHull& h : parts.hulls) volume += h.volume;
    EXPECT_LT(volume, 1.3 * (0.2 * 0.06 + 0.14 * 0.06) * 0.05);  // the hull's is 1.7 times the L's
    // A plane cut of an L is exact: nothing reaches outside (the check still asks for some reach).
    for (const double d : parts.outward) EXPECT_LE(d, tolerance);
  }
}

TEST(ConvexParts, ABentTubeIsCoveredWithinTheTolerance) {
  const Mesh mesh = test::bentTube(24);
  for (const double tolerance : {0.002, 0.005, 0.01}) {
    const MeshParts parts = decomposeMesh(mesh, tolerance);
    EXPECT_GE(parts.hulls.size(), 2u) << tolerance;
    expectTightCover(mesh, parts, tolerance, "tolerance " + std::to_string(tolerance));
  }
}

TEST(ConvexParts, AConvexMeshIsOnePart) {
  const Mesh mesh = prism({{0, 0}, {0.1, 0}, {0.12, 0.05}, {0.05, 0.09}, {-0.02, 0.05}}, 0, 0.2);
  const MeshParts parts = decomposeMesh(mesh, 0.005);
  ASSERT_EQ(parts.hulls.size(), 1u);
  EXPECT_LE(parts.found[0], 1e-9);  // its hull is itself
  EXPECT_LE(parts.outward[0], 0.005);
}

TEST(ConvexParts, AToleranceOutOfRangeIsAnInputErrorNamingIt) {
  for (const double t : {0.0, -0.01, 1e-5, 0.2, double(NAN), double(INFINITY)}) {
    try {
      decomposeMesh(lShape(), t);
      ADD_FAILURE() << t;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "part_tolerance: expected a distance in [0.0001, 0.1] m, got " + formatNumber(t));
    }
  }
}

TEST(ConvexParts, AVendorMeshIsCoveredWithinTheTolerance) {
  if (test::sharedDir().empty()) GTEST_SKIP() << "no ../shared";
  const std::filesystem::path file = std::filesystem::path(test::sharedDir()) / "robots/panda/meshes/collision/link1.stl";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is not here";
  const Mesh mesh = loadMesh(file.string());
  const MeshParts parts = decomposeMesh(mesh, 0.005);
  EXPECT_LE(parts.hulls.size(), static_cast<std::size_t>(kMaxPartsPerMesh));
  expectTightCover(mesh, parts, 0.005, file.string());
}

}  // namespace
}  // namespace irk::geometry
