// Whether a mesh closes around a solid, and whether a point lies inside it (shapes.hpp): FCL
// measures to a mesh's surface only, so an obstacle wholly inside a closed link mesh is "apart"
// to it.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "irk/geometry/shapes.hpp"

namespace irk::geometry {

bool isClosedMesh(const Mesh& mesh) {
  // Welded by their coordinates: a mesh file often repeats a vertex once per triangle (STL).
  std::map<std::array<double, 3>, int> ids;
  std::vector<int> weld(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    weld[v] = ids.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(ids.size())).first->second;
  }
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int c[3] = {weld[static_cast<std::size_t>(t[0])], weld[static_cast<std::size_t>(t[1])],
                      weld[static_cast<std::size_t>(t[2])]};
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;  // no area: crosses no ray
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(c[k], c[(k + 1) % 3]), std::max(c[k], c[(k + 1) % 3]));
  }
  if (edges.empty()) return false;
  // Closed when every edge bounds an even number of triangles (two, on a manifold): then every
  // ray from a point off the surface crosses it an odd number of times exactly when it starts inside.
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if ((j - i) % 2 != 0) return false;
    i = j;
  }
  return true;
}

namespace {

enum class Crossing { kNone, kThrough, kAmbiguous };

// Whether the ray p + t d (t > 0) crosses triangle abc inside it (Möller–Trumbore), or passes
// within `tolerance` (barycentric) of an edge or a vertex, or starts on the triangle: then its
// parity cannot be trusted.
Crossing rayCrossing(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b, const Eigen::Vector3d& c, double on_surface) {
  constexpr double tolerance = 1e-9;
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  const Eigen::Vector3d s = p - a;
  if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm()) {
    // Parallel to the plane: it meets the triangle only edge-on, from a point in its plane.
    const Eigen::Vector3d n = e1.cross(e2);
    return n.norm() > 0.0 && std::abs(s.dot(n)) <= on_surface * n.norm() ? Crossing::kAmbiguous : Crossing::kNone;
  }
  const double u = s.dot(h) / det;
  if (u < -tolerance || u > 1.0 + tolerance) return Crossing::kNone;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < -tolerance || u + v > 1.0 + tolerance) return Crossing::kNone;
  const double t = e2.dot(q) / det;
  if (t < -on_surface) return Crossing::kNone;
  if (t <= on_surface || u < tolerance || v < tolerance || u + v > 1.0 - tolerance) return Crossing::kAmbiguous;
  return Crossing::kThrough;
}

// Directions of no special kind (no axis, diagonal or simple slope), so that a ray seldom runs
// along a face or through an edge of a modelled part.
const std::array<Eigen::Vector3d, 7>& rayDirections() {
  static const std::array<Eigen::Vector3d, 7> directions = [] {
    std::array<Eigen::Vector3d, 7> d = {Eigen::Vector3d(1.0, 0.3247, 0.1419),  Eigen::Vector3d(-0.2718, 1.0, 0.4142),
                                        Eigen::Vector3d(0.1732, -0.6180, 1.0), Eigen::Vector3d(-1.0, -0.5772, 0.7071),
                                        Eigen::Vector3d(0.6931, 0.2236, -1.0), Eigen::Vector3d(-0.3819, -1.0, -0.8660),
                                        Eigen::Vector3d(0.9135, -0.4472, 0.2679)};
    for (Eigen::Vector3d& v : d) v.normalize();
    return d;
  }();
  return directions;
}

}  // namespace

bool insideClosedMesh(const Mesh& mesh, const Eigen::Vector3d& p) {
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) return false;
  const double on_surface = 1e-12 * (hi - lo).norm();
  // The parity of three rays that pass clear of every edge and vertex, by majority.
  int counted = 0, odd = 0;
  for (const Eigen::Vector3d& d : rayDirections()) {
    int crossings = 0;
    bool ambiguous = false;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Crossing c = rayCrossing(p, d, mesh.vertices[static_cast<std::size_t>(t[0])],
                                     mesh.vertices[static_cast<std::size_t>(t[1])],
                                     mesh.vertices[static_cast<std::size_t>(t[2])], on_surface);
      if (c == Crossing::kAmbiguous) {
        ambiguous = true;
        break;
      }
      crossings += c == Crossing::kThrough;
    }
    if (ambiguous) continue;
    ++counted;
    odd += crossings % 2;
    if (counted == 3) break;
  }
  return 2 * odd > counted;
}

}  // namespace irk::geometry
