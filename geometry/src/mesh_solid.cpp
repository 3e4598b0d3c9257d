// Whether a mesh closes around a solid, and whether a point lies inside it (shapes.hpp): FCL
// measures to a mesh's surface only, so an obstacle wholly inside a closed link mesh is "apart"
// to it.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "mesh_solid.hpp"

namespace irk::geometry {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

bool isClosedMesh(const Mesh& mesh) {
  if (mesh.vertices.empty()) return false;
  // Welded by their coordinates, to a billionth of the mesh's size: a mesh file often repeats a
  // vertex once per triangle (STL), and a generated one may close its seam with sin(2π) ≠ 0.
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double cell = std::max(1e-9 * (hi - lo).norm(), 1e-300);
  std::map<std::array<long long, 3>, int> ids;
  std::vector<int> weld(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d q = (mesh.vertices[v] - lo) / cell;
    const std::array<long long, 3> key = {std::llround(q.x()), std::llround(q.y()), std::llround(q.z())};
    weld[v] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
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

// The parity of the crossings of the ray from p along d with the triangles `ids` of `mesh`: 0 or 1,
// or -1 when the ray meets an edge or a vertex (or p lies on a triangle).
template <class Ids>
int rayParity(const Mesh& mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& d, double on_surface, const Ids& ids) {
  int crossings = 0;
  for (const int t : ids) {
    const Eigen::Vector3i& c = mesh.triangles[static_cast<std::size_t>(t)];
    const Crossing crossing = rayCrossing(p, d, mesh.vertices[static_cast<std::size_t>(c[0])],
                                          mesh.vertices[static_cast<std::size_t>(c[1])],
                                          mesh.vertices[static_cast<std::size_t>(c[2])], on_surface);
    if (crossing == Crossing::kAmbiguous) return -1;
    crossings += crossing == Crossing::kThrough;
  }
  return crossings % 2;
}

// The majority of the first three parities parity(k) of direction k that are not -1.
template <class Parity>
bool majority(const Parity& parity) {
  int counted = 0, odd = 0;
  for (std::size_t k = 0; k < rayDirections().size() && counted < 3; ++k) {
    const int result = parity(k);
    if (result < 0) continue;
    ++counted;
    odd += result;
  }
  return 2 * odd > counted;
}

// The indices 0 .. n − 1.
struct AllOf {
  int n;
  struct Iterator {
    int k;
    int operator*() const { return k; }
    Iterator& operator++() { return ++k, *this; }
    bool operator!=(const Iterator& other) const { return k != other.k; }
  };
  Iterator begin() const { return {0}; }
  Iterator end() const { return {n}; }
};

}  // namespace

bool insideClosedMesh(const Mesh& mesh, const Eigen::Vector3d& p) {
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) return false;
  const double on_surface = 1e-12 * (hi - lo).norm();
  const AllOf all{static_cast<int>(mesh.triangles.size())};
  return majority([&](std::size_t k) { return rayParity(mesh, p, rayDirections()[k], on_surface, all); });
}

namespace detail {

ClosedSurface::ClosedSurface(Mesh mesh) : mesh_(std::move(mesh)) {
  lo_ = hi_ = mesh_.vertices[0];
  for (const Eigen::Vector3d& v : mesh_.vertices) lo_ = lo_.cwiseMin(v), hi_ = hi_.cwiseMax(v);
  on_surface_ = 1e-12 * (hi_ - lo_).norm();
  const int n = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(mesh_.triangles.size()))), 1, 256);
  for (std::size_t k = 0; k < shadows_.size(); ++k) {
    Shadow& s = shadows_[k];
    const Eigen::Vector3d& d = rayDirections()[k];
    s.u = d.unitOrthogonal();
    s.v = d.cross(s.u);
    s.n = n;
    Eigen::Vector2d a(kInfinity, kInfinity), b = -a;
    for (const Eigen::Vector3d& x : mesh_.vertices) {
      const Eigen::Vector2d q(s.u.dot(x), s.v.dot(x));
      a = a.cwiseMin(q), b = b.cwiseMax(q);
    }
    s.origin = a;
    s.cell = std::max((b - a).maxCoeff() / n * (1.0 + 1e-9), 1e-300);
    // Each triangle in every cell its shadow's bounding box overlaps (counted, then filled).
    std::vector<std::array<int, 4>> boxes;
    boxes.reserve(mesh_.triangles.size());
    s.start.assign(static_cast<std::size_t>(n * n) + 1, 0);
    for (const Eigen::Vector3i& t : mesh_.triangles) {
      Eigen::Vector2d tl(kInfinity, kInfinity), th = -tl;
      for (int c = 0; c < 3; ++c) {
        const Eigen::Vector3d& x = mesh_.vertices[static_cast<std::size_t>(t[c])];
        const Eigen::Vector2d q(s.u.dot(x), s.v.dot(x));
        tl = tl.cwiseMin(q), th = th.cwiseMax(q);
      }
      const double margin = 1e-6 * s.cell;  // a ray on a cell's edge sees the triangles on both sides
      const std::array<int, 4> box = {s.index(tl.x() - s.origin.x() - margin), s.index(tl.y() - s.origin.y() - margin),
                                      s.index(th.x() - s.origin.x() + margin), s.index(th.y() - s.origin.y() + margin)};
      for (int i = box[0]; i <= box[2]; ++i)
        for (int j = box[1]; j <= box[3]; ++j) ++s.start[static_cast<std::size_t>(i * n + j) + 1];
      boxes.push_back(box);
    }
    for (std::size_t c = 1; c < s.start.size(); ++c) s.start[c] += s.start[c - 1];
    s.items.resize(static_cast<std::size_t>(s.start.back()));
    std::vector<int> fill(s.start.begin(), s.start.end() - 1);
    for (std::size_t t = 0; t < boxes.size(); ++t) {
      for (int i = boxes[t][0]; i <= boxes[t][2]; ++i)
        for (int j = boxes[t][1]; j <= boxes[t][3]; ++j) s.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(i * n + j)]++)] = static_cast<int>(t);
    }
  }
}

int ClosedSurface::Shadow::index(double offset) const {
  return std::clamp(static_cast<int>(std::floor(offset / cell)), 0, n - 1);
}

bool ClosedSurface::contains(const Eigen::Vector3d& p) const {
  if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
  return majority([&](std::size_t k) {
    const Shadow& s = shadows_[k];
    const int i = s.index(s.u.dot(p) - s.origin.x()), j = s.index(s.v.dot(p) - s.origin.y());
    const std::size_t cell = static_cast<std::size_t>(i * s.n + j);
    struct Range {
      const int* b;
      const int* e;
      const int* begin() const { return b; }
      const int* end() const { return e; }
    } const range{s.items.data() + s.start[cell], s.items.data() + s.start[cell + 1]};
    return rayParity(mesh_, p, rayDirections()[k], on_surface_, range);
  });
}

}  // namespace detail

}  // namespace irk::geometry
