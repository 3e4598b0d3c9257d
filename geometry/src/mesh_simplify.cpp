// Vertex clustering of a large link mesh, and the measured one-sided bound of its error
// (link_meshes.hpp): how far any point of the original surface may lie from the simplified one.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "closest_points.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "progress.hpp"

namespace irk::geometry {

namespace {

using detail::closestOnTriangle;

// A uniform grid of cells of size `cell` from `lo`: cell coordinates packed into one key.
struct Grid {
  Eigen::Vector3d lo;
  double cell;
  Eigen::Vector3i index(const Eigen::Vector3d& p) const {
    return ((p - lo) / cell).array().floor().cast<int>().cwiseMax(0);
  }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(c.x()) & 0x1FFFFF) | (static_cast<std::uint64_t>(c.y()) & 0x1FFFFF) << 21 |
           (static_cast<std::uint64_t>(c.z()) & 0x1FFFFF) << 42;
  }
};

// The mesh clustered on `grid`: each occupied cell's vertices merged at their mean, the triangles
// whose three corners stay apart kept once.
Mesh cluster(const Mesh& mesh, const Grid& grid) {
  std::unordered_map<std::uint64_t, int> cluster_of_cell;
  std::vector<int> cluster(mesh.vertices.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const auto [it, added] = cluster_of_cell.emplace(Grid::key(grid.index(mesh.vertices[v])), static_cast<int>(sum.size()));
    if (added) sum.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
    cluster[v] = it->second;
    sum[static_cast<std::size_t>(it->second)] += mesh.vertices[v];
    ++count[static_cast<std::size_t>(it->second)];
  }
  Mesh out;
  out.vertices.resize(sum.size());
  for (std::size_t c = 0; c < sum.size(); ++c) out.vertices[c] = sum[c] / count[c];
  std::unordered_set<std::uint64_t> seen;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3i c(cluster[static_cast<std::size_t>(t[0])], cluster[static_cast<std::size_t>(t[1])],
                            cluster[static_cast<std::size_t>(t[2])]);
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    Eigen::Vector3i sorted = c;
    std::sort(sorted.data(), sorted.data() + 3);
    if (!seen.insert(Grid::key(sorted)).second) continue;  // the same three clusters: one triangle
    out.triangles.push_back(c);
  }
  return out;
}

// The simplified triangles binned by the cells their bounding boxes overlap, for upper bounds of a
// point's distance to the simplified surface.
class TriangleBins {
 public:
  TriangleBins(const Mesh& mesh, const Grid& grid) : mesh_(mesh), grid_(grid) {
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      Eigen::Vector3d lo = corner(t, 0), hi = lo;
      for (int k = 1; k < 3; ++k) lo = lo.cwiseMin(corner(t, k)), hi = hi.cwiseMax(corner(t, k));
      const Eigen::Vector3i a = grid.index(lo), b = grid.index(hi);
      for (int x = a.x(); x <= b.x(); ++x) {
        for (int y = a.y(); y <= b.y(); ++y) {
          for (int z = a.z(); z <= b.z(); ++z) bins_[Grid::key({x, y, z})].push_back(static_cast<int>(t));
        }
      }
    }
  }
  // The least distance from p to the triangles binned within `ring` cells of p's cell (infinity
  // when there are none): the distance to some triangle, so never below the true distance.
  double upperBound(const Eigen::Vector3d& p, int ring) const {
    const Eigen::Vector3i c = grid_.index(p);
    double best = std::numeric_limits<double>::infinity();
    for (int x = c.x() - ring; x <= c.x() + ring; ++x) {
      for (int y = c.y() - ring; y <= c.y() + ring; ++y) {
        for (int z = c.z() - ring; z <= c.z() + ring; ++z) {
          if (x < 0 || y < 0 || z < 0) continue;
          const auto it = bins_.find(Grid::key({x, y, z}));
          if (it == bins_.end()) continue;
          for (const int t : it->second) {
            const std::size_t u = static_cast<std::size_t>(t);
            best = std::min(best, (p - closestOnTriangle(p, corner(u, 0), corner(u, 1), corner(u, 2))).norm());
          }
        }
      }
    }
    return best;
  }

 private:
  const Eigen::Vector3d& corner(std::size_t t, int k) const {
    return mesh_.vertices[static_cast<std::size_t>(mesh_.triangles[t][k])];
  }
  const Mesh& mesh_;
  Grid grid_;
  std::unordered_map<std::uint64_t, std::vector<int>> bins_;
};

// An upper bound of p's distance to the simplified surface: the nearest binned triangles, the
// search widened until one is found, and every triangle when none is near.
double distanceBound(const TriangleBins& bins, const Mesh& simplified, const Eigen::Vector3d& p) {
  for (int ring = 1; ring <= 4; ring *= 2) {
    const double d = bins.upperBound(p, ring);
    if (std::isfinite(d)) return d;
  }
  return bruteForceDistance(simplified, p);
}

// The measured one-sided bound (SimplifiedMesh::error): each original triangle sampled on a
// barycentric grid of step h ≤ `spacing`, its samples' distance bounds, plus h.
double measureError(const Mesh& original, const Mesh& simplified, const Grid& grid, double spacing) {
  const TriangleBins bins(simplified, grid);
  std::vector<double> at_vertex(original.vertices.size(), -1.0);
  auto vertexBound = [&](int v) {
    double& d = at_vertex[static_cast<std::size_t>(v)];
    if (d < 0.0) d = distanceBound(bins, simplified, original.vertices[static_cast<std::size_t>(v)]);
    return d;
  };
  double error = 0.0;
  for (const Eigen::Vector3i& t : original.triangles) {
    const Eigen::Vector3d& a = original.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = original.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = original.vertices[static_cast<std::size_t>(t[2])];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    // n steps a side: every point of the triangle lies within longest / n of a sample (the
    // sub-triangles' diameter).
    const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
    double worst = std::max({vertexBound(t[0]), vertexBound(t[1]), vertexBound(t[2])});
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        if ((i == 0 && j == 0) || (i == n && j == 0) || (i == 0 && j == n)) continue;  // the corners
        const Eigen::Vector3d p = a + (static_cast<double>(i) / n) * (b - a) + (static_cast<double>(j) / n) * (c - a);
        worst = std::max(worst, distanceBound(bins, simplified, p));
      }
    }
    error = std::max(error, worst + longest / n);
  }
  return error;
}

double surfaceArea(const Mesh& mesh) {
  double area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    area += 0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - a).cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a).norm();
  }
  return area;
}

}  // namespace

double bruteForceDistance(const Mesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d q = closestOnTriangle(p, mesh.vertices[static_cast<std::size_t>(t[0])],
                                                mesh.vertices[static_cast<std::size_t>(t[1])],
                                                mesh.vertices[static_cast<std::size_t>(t[2])]);
    best = std::min(best, (p - q).norm());
  }
  return best;
}

SimplifiedMesh simplifyMesh(const Mesh& mesh, std::size_t max_triangles) {
  if (max_triangles < 4) {
    throw InputError("simplifyMesh: expected a budget of at least 4 triangles, got " + std::to_string(max_triangles));
  }
  checkMesh(mesh);
  SimplifiedMesh out;
  out.original_triangles = mesh.triangles.size();
  if (mesh.triangles.size() <= max_triangles) {
    out.mesh = mesh;
    return out;
  }
  const detail::Progress progress("simplifying a mesh of " + std::to_string(mesh.triangles.size()) + " triangles to at most " +
                                  std::to_string(max_triangles));
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  // A clustered surface of area A keeps about 2 A / cell² triangles: start there, grow the cell
  // until the budget holds (and at most 2^21 cells a side, the key's reach).
  const double extent = (hi - lo).maxCoeff();
  double cell = std::max(std::sqrt(2.0 * surfaceArea(mesh) / static_cast<double>(max_triangles)), extent / 2.0e6);
  Grid grid{lo, cell};
  Mesh clustered = cluster(mesh, grid);
  for (int k = 0; k < 60 && clustered.triangles.size() > max_triangles; ++k) {
    cell *= 1.15;
    grid = Grid{lo, cell};
    clustered = cluster(mesh, grid);
  }
  out.cell = cell;
  out.error = measureError(mesh, clustered, grid, 0.5 * cell);
  out.mesh = std::move(clustered);
  return out;
}

}  // namespace irk::geometry
