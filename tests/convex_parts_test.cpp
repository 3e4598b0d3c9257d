// The convex parts of a link mesh (convex_parts.hpp): every vertex of the mesh inside a part, and
// no point of a part's surface farther outside the mesh than the tolerance (and than the part's
// stated outward distance), by brute force over the mesh's triangles; a convex mesh is one part;
// a primitive is its own part; the vendor meshes fit in few parts.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "irk/errors.hpp"
#include "irk/geometry/convex_parts.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "support/test_meshes.hpp"
#include "support/test_support.hpp"

namespace irk::geometry {
namespace {

using Eigen::Vector3d;
namespace fs = std::filesystem;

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

// A prism of the polygon `outline` (counter-clockwise, xy) from z = 0 to z = height, its caps made
// of the quads `caps` (counter-clockwise corners of outline): a closed mesh.
Mesh prismOfQuads(const std::vector<Eigen::Vector2d>& outline, const std::vector<Eigen::Vector4i>& caps, double height) {
  Mesh m = prism(outline, 0, height);
  m.triangles.resize(2 * outline.size());  // the walls only
  const int n = static_cast<int>(outline.size());
  for (const Eigen::Vector4i& q : caps) {
    m.triangles.emplace_back(q[0], q[2], q[1]);
    m.triangles.emplace_back(q[0], q[3], q[2]);
    m.triangles.emplace_back(q[0] + n, q[1] + n, q[2] + n);
    m.triangles.emplace_back(q[0] + n, q[2] + n, q[3] + n);
  }
  return m;
}

// A U: a 0.2 × 0.05 base with two 0.05 × 0.1 arms, 0.04 thick; its hull reaches 0.05 m outside it
// (the gap between the arms).
Mesh uShape() {
  return prismOfQuads({{0, 0}, {0.05, 0}, {0.15, 0}, {0.2, 0}, {0.2, 0.05}, {0.2, 0.15}, {0.15, 0.15}, {0.15, 0.05},
                       {0.05, 0.05}, {0.05, 0.15}, {0, 0.15}, {0, 0.05}},
                      {{0, 1, 8, 11}, {1, 2, 7, 8}, {2, 3, 4, 7}, {7, 4, 5, 6}, {11, 8, 9, 10}}, 0.04);
}

// A 0.1 m cube with a 0.06 m cube of nothing at its middle (its inner faces turned inward): its
// hull's surface is its own, but the hull holds the hollow, 0.03 m from the mesh at its centre.
Mesh hollowCube() {
  Mesh m;
  for (const double half : {0.05, 0.03}) {
    const bool inner = half < 0.04;
    const int base = static_cast<int>(m.vertices.size());
    for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1 ? half : -half, k & 2 ? half : -half, k & 4 ? half : -half);
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
      Eigen::Vector3i a(base + f[0], base + f[1], base + f[2]), b(base + f[0], base + f[2], base + f[3]);
      if (inner) std::swap(a[1], a[2]), std::swap(b[1], b[2]);
      m.triangles.push_back(a);
      m.triangles.push_back(b);
    }
  }
  return m;
}

// An L of two 0.2 × 0.06 arms, 0.05 thick: its hull reaches 0.1 m outside it.
Mesh lShape() {
  return prism({{0, 0}, {0.2, 0}, {0.2, 0.06}, {0.06, 0.06}, {0.06, 0.2}, {0, 0.2}}, 3, 0.05);
}

// The signed distance of p to a hull by its face planes (≤ 0 inside). A face of next to no area
// whose normal is rounding error (some vertex lies beyond its plane) has no plane.
double toHullPlanes(const ConvexHull& h, const Vector3d& p) {
  double d = -1e9;
  for (const Eigen::Vector3i& t : h.triangles) {
    const Vector3d& a = h.vertices[t[0]];
    const Vector3d n = (h.vertices[t[1]] - a).cross(h.vertices[t[2]] - a);
    if (!(n.norm() > 0.0)) continue;
    const Vector3d u = n.normalized();
    if (std::any_of(h.vertices.begin(), h.vertices.end(), [&](const Vector3d& v) { return u.dot(v - a) > 1e-12; })) continue;
    d = std::max(d, u.dot(p - a));
  }
  return d;
}

// Every vertex in a part; every sampled point of every part's surface within the part's stated
// outward distance of the mesh (inside the closed mesh: 0), and that within the tolerance.
// The brute force: how far p lies outside the mesh (inside a closed one: 0).
double outsideBy(const Mesh& mesh, bool closed, const Vector3d& p) {
  return closed && insideClosedMesh(mesh, p) ? 0.0 : bruteForceDistance(mesh, p);
}

// The largest outward distance at points of the hull's inside: a grid of `n`³ over its box, those
// within its face planes.
double insideSamples(const Mesh& mesh, const ConvexHull& h, int n) {
  Vector3d lo = h.vertices.front(), hi = lo;
  for (const Vector3d& v : h.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const bool closed = isClosedMesh(mesh);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const Vector3d p = lo + (hi - lo).cwiseProduct(Vector3d(i + 0.5, j + 0.5, k + 0.5) / n);
        if (toHullPlanes(h, p) <= 0.0) worst = std::max(worst, outsideBy(mesh, closed, p));
      }
    }
  }
  return worst;
}

void expectTightCover(const Mesh& mesh, const MeshParts& parts, double tolerance, const std::string& what, int n = 5) {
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
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          const Vector3d p = h.vertices[t[0]] + (h.vertices[t[1]] - h.vertices[t[0]]) * i / n +
                             (h.vertices[t[2]] - h.vertices[t[0]]) * j / n;
          const double out = outsideBy(mesh, closed, p);
          worst = std::max(worst, out);
          ASSERT_LE(out, parts.outward[k] + 1e-9) << what << ": part " << k << " reaches past its stated distance";
          found = std::max(found, out);
        }
      }
    }
    const double inside = insideSamples(mesh, h, 2 * n);
    EXPECT_LE(inside, parts.outward[k] + 1e-9) << what << ": part " << k << " holds a point farther out than stated";
    found = std::max(found, inside);
    EXPECT_LE(parts.outward[k], tolerance + 1e-12) << what << ": part " << k;
    // The bound is not loose: within the tolerance, or near what the brute force finds.
    EXPECT_LE(parts.found[k], parts.outward[k]) << what << ": part " << k;
    EXPECT_LE(parts.outward[k], std::max(tolerance, found + 0.25 * tolerance)) << what << ": part " << k;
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

TEST(ConvexParts, AUShapeIsCutAtItsInnerCornersWithinTheTolerance) {
  const Mesh mesh = uShape();
  ASSERT_TRUE(isClosedMesh(mesh));
  for (const double tolerance : {0.005, 0.01}) {
    const MeshParts parts = decomposeMesh(mesh, tolerance);
    EXPECT_GE(parts.hulls.size(), 3u) << tolerance;
    EXPECT_LE(parts.hulls.size(), 12u) << tolerance;  // a U is three boxes (the cuts take its corners diagonally)
    expectTightCover(mesh, parts, tolerance, "U, tolerance " + std::to_string(tolerance), 8);
  }
}

TEST(ConvexParts, AHollowInsideTheHullCountsAsOutside) {
  // The hull of the whole cube has the mesh's outer faces for its surface: measured on its surface
  // only it would pass as one part; its inside holds the hollow, 30 mm from the mesh at the centre.
  const Mesh mesh = hollowCube();
  ASSERT_TRUE(isClosedMesh(mesh));
  const MeshParts parts = decomposeMesh(mesh, 0.005);
  EXPECT_GE(parts.hulls.size(), 2u);
  for (std::size_t k = 0; k < parts.hulls.size(); ++k) {
    const double inside = insideSamples(mesh, parts.hulls[k], 12);
    EXPECT_LE(inside, parts.outward[k] + 1e-9) << "part " << k << " holds a point of the hollow farther out than stated";
  }
}

// A comb of `teeth` teeth 0.01 wide and 0.03 long, 0.02 apart, on a back 0.01 deep, 0.01 thick: it
// needs a part a tooth and one for the back.
Mesh comb(int teeth) {
  std::vector<Eigen::Vector2d> outline;
  const auto x = [](int edge) { return 0.03 * (edge / 2) + 0.01 * (edge % 2); };  // tooth edge → x
  for (int e = 0; e < 2 * teeth; ++e) outline.emplace_back(x(e), 0.0);
  for (int e = 2 * teeth - 1; e >= 0; --e) {
    const bool right = e % 2 == 1;  // up a tooth's right edge, down its left
    outline.emplace_back(x(e), right ? 0.01 : 0.04);
    outline.emplace_back(x(e), right ? 0.04 : 0.01);
  }
  const int n = 2 * teeth;
  auto top = [&](int e, bool tip) {  // the index of tooth edge e's point on the back's top or the tip
    const int k = n + 2 * (n - 1 - e);
    return (e % 2 == 1) == tip ? k + 1 : k;
  };
  std::vector<Eigen::Vector4i> caps;
  for (int e = 0; e + 1 < n; ++e) caps.emplace_back(e, e + 1, top(e + 1, false), top(e, false));  // the back
  for (int t = 0; t < teeth; ++t) caps.emplace_back(top(2 * t, false), top(2 * t + 1, false), top(2 * t + 1, true), top(2 * t, true));
  return prismOfQuads(outline, caps, 0.01);
}

TEST(ConvexParts, APartBudgetSpentIsSaidPerLink) {
  // A comb of 40 teeth needs 41 parts: the 32 of the budget reach past the tolerance, and the
  // warning names the link, the count, the reach and the tolerance.
  const Mesh mesh = comb(40);
  ASSERT_TRUE(isClosedMesh(mesh));
  const MeshParts alone = decomposeMesh(mesh, 0.005);
  EXPECT_EQ(static_cast<int>(alone.hulls.size()), kMaxPartsPerMesh);
  const fs::path dir = fs::temp_directory_path() / ("irk_parts_comb_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream obj(dir / "comb.obj");
    obj.precision(17);
    for (const Vector3d& v : mesh.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const Eigen::Vector3i& t : mesh.triangles) obj << "f " << t.x() + 1 << " " << t.y() + 1 << " " << t.z() + 1 << "\n";
  }
  const RobotModel model = RobotModel::fromUrdfString(R"(<robot name="c"><link name="base"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="comb"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
      <link name="comb"><collision><geometry><mesh filename=")" + (dir / "comb.obj").string() +
                                                      R"("/></geometry></collision></link></robot>)");
  const std::vector<LinkParts> parts = linkConvexParts(model, 0.005);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_GT(parts[0].outward, 0.005);
  const std::vector<std::string> warnings = partToleranceWarnings(model, parts, 0.005);
  ASSERT_EQ(warnings.size(), 1u);
  char reach[32];
  std::snprintf(reach, sizeof reach, "%.2f", 1e3 * parts[0].outward);
  EXPECT_EQ(warnings[0], "link 'comb': 32 convex parts reach up to " + std::string(reach) +
                             " mm outside its mesh, more than part_tolerance 5.00 mm (the mesh needs more than 32 parts)");
  EXPECT_TRUE(partToleranceWarnings(model, parts, 0.1).empty()) << "within a tolerance it meets, nothing said";
  fs::remove_all(dir);
}

TEST(ConvexParts, AConvexMeshIsOnePart) {
  const Mesh mesh = prism({{0, 0}, {0.1, 0}, {0.12, 0.05}, {0.05, 0.09}, {-0.02, 0.05}}, 0, 0.2);
  const MeshParts parts = decomposeMesh(mesh, 0.005);
  ASSERT_EQ(parts.hulls.size(), 1u);
  EXPECT_LE(parts.found[0], 1e-9);  // its hull is itself
  EXPECT_LE(parts.outward[0], 0.005);
}

TEST(ConvexParts, AToleranceOutOfRangeIsAnInputErrorNamingIt) {
  for (const double t : {0.0, -0.01, 1e-5, 5e-4, 0.2, double(NAN), double(INFINITY)}) {
    try {
      decomposeMesh(lShape(), t);
      ADD_FAILURE() << t;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "part_tolerance: expected a distance in [0.001, 0.1] m, got " + formatNumber(t));
    }
  }
}

TEST(ConvexParts, TheUr5sConcaveLinksAreCoveredWithinTheTolerance) {
  // base, upper arm and forearm: 12.75, 9.06 and 6.07 mm out at 32 parts with cuts across the
  // principal axes.
  if (test::sharedDir().empty()) GTEST_SKIP() << "no ../shared: the UR5's meshes are not here";
  for (const char* name : {"base", "upperarm", "forearm"}) {
    const std::filesystem::path file = std::filesystem::path(test::sharedDir()) / "robots/ur5/meshes/collision" / (std::string(name) + ".stl");
    if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is not here";
    const Mesh mesh = loadMesh(file.string());
    const MeshParts parts = decomposeMesh(mesh, 0.005);
    EXPECT_LE(parts.hulls.size(), static_cast<std::size_t>(kMaxPartsPerMesh));
    expectTightCover(mesh, parts, 0.005, file.string(), 3);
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
