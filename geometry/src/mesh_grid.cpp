// A mesh's triangles binned on a grid, and the branch and bound of how far a hull reaches outside
// the mesh (mesh_grid.hpp).

#include "mesh_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "closest_points.hpp"
#include "hull_distance.hpp"

namespace irk::geometry::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TriangleGrid::TriangleGrid(const Mesh& mesh, double cell) : mesh_(mesh) {
  Eigen::Vector3d hi = mesh.vertices.at(0);
  lo_ = hi;
  for (const Eigen::Vector3d& v : mesh.vertices) lo_ = lo_.cwiseMin(v), hi = hi.cwiseMax(v);
  cell_ = std::max({cell, (hi - lo_).maxCoeff() / 64.0, 1e-9});
  for (int k = 0; k < 3; ++k) n_[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo_[k]) / cell_ + 1e-9)));
  cells_.resize(static_cast<std::size_t>(n_.x()) * n_.y() * n_.z());
  stamp_.assign(mesh.triangles.size(), -1);
  const double half_diagonal = 0.5 * std::sqrt(3.0) * cell_;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d& a = mesh.vertices[mesh.triangles[t][0]];
    const Eigen::Vector3d& b = mesh.vertices[mesh.triangles[t][1]];
    const Eigen::Vector3d& c = mesh.vertices[mesh.triangles[t][2]];
    const Eigen::Vector3d tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
    Eigen::Vector3i i0, i1;
    for (int k = 0; k < 3; ++k) {
      i0[k] = std::clamp(static_cast<int>(std::floor((tlo[k] - lo_[k]) / cell_)), 0, n_[k] - 1);
      i1[k] = std::clamp(static_cast<int>(std::floor((thi[k] - lo_[k]) / cell_)), 0, n_[k] - 1);
    }
    const bool small = i0 == i1;
    for (int x = i0.x(); x <= i1.x(); ++x) {
      for (int y = i0.y(); y <= i1.y(); ++y) {
        for (int z = i0.z(); z <= i1.z(); ++z) {
          const Eigen::Vector3d centre = lo_ + cell_ * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
          // A cell the triangle's box overlaps but the triangle passes by.
          if (!small && (closestOnTriangle(centre, a, b, c) - centre).norm() > half_diagonal) continue;
          cells_[(static_cast<std::size_t>(x) * n_.y() + y) * n_.z() + z].push_back(static_cast<int>(t));
        }
      }
    }
  }
}

double TriangleGrid::distance(const Eigen::Vector3d& p, double limit, double enough, Eigen::Vector3d* nearest) const {
  if (++query_ == std::numeric_limits<int>::max()) {
    std::fill(stamp_.begin(), stamp_.end(), -1);
    query_ = 0;
  }
  // Rings of cells about p's (clamped into the grid), nearest first. A point of ring r lies at
  // least r − 1 cells from p's clamped position, and p's distance to the grid's box from it (the
  // projection onto a box moves no two points apart).
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo_[k]) / cell_)), 0, n_[k] - 1);
  const Eigen::Vector3d clamped = p.cwiseMax(lo_).cwiseMin(lo_ + cell_ * n_.cast<double>());
  const double outside = (p - clamped).norm();  // p's distance to the grid's box
  double best = kInf;
  const int rings = n_.maxCoeff();
  for (int r = 0; r <= rings; ++r) {
    const double reach = std::max(outside, (r - 1) * cell_);
    if (reach >= std::min(best, limit) || best <= enough) break;
    for (int x = c.x() - r; x <= c.x() + r; ++x) {
      if (x < 0 || x >= n_.x()) continue;
      for (int y = c.y() - r; y <= c.y() + r; ++y) {
        if (y < 0 || y >= n_.y()) continue;
        const bool side = std::abs(x - c.x()) == r || std::abs(y - c.y()) == r;
        for (int z = c.z() - r; z <= c.z() + r; z += (side ? 1 : std::max(1, 2 * r))) {
          if (z < 0 || z >= n_.z()) continue;
          for (const int t : cells_[(static_cast<std::size_t>(x) * n_.y() + y) * n_.z() + z]) {
            if (stamp_[static_cast<std::size_t>(t)] == query_) continue;
            stamp_[static_cast<std::size_t>(t)] = query_;
            const Eigen::Vector3i& tri = mesh_.triangles[static_cast<std::size_t>(t)];
            const Eigen::Vector3d q = closestOnTriangle(p, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]], mesh_.vertices[tri[2]]);
            const double d = (q - p).norm();
            if (d < best) {
              best = d;
              if (nearest) *nearest = q;
            }
          }
        }
      }
    }
  }
  return std::min(best, limit);
}

namespace {

// A piece of a hull triangle, its centre's outward distance and its bound over the piece.
struct Piece {
  Eigen::Vector3d a, b, c;
  double at_centre = 0.0, bound = 0.0;
  bool operator<(const Piece& o) const { return bound < o.bound; }
};

}  // namespace

OutwardBound outwardDistance(const ConvexHull& hull, const TriangleGrid& grid, const ClosedSurface* solid, double pass,
                             double fail, double precision) {
  const double limit = 2.0 * fail + precision;
  OutwardBound out;
  out.witness = out.nearest = hull.vertices.at(0);
  auto make = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    Piece piece{a, b, c, 0.0, 0.0};
    const Eigen::Vector3d m = (a + b + c) / 3.0;
    Eigen::Vector3d q = m;
    const double d = grid.distance(m, limit, 0.0, &q);
    piece.at_centre = d > 0.0 && solid && solid->contains(m) ? 0.0 : d;
    piece.bound = piece.at_centre + std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()});
    if (piece.at_centre > out.lower) out.lower = piece.at_centre, out.witness = m, out.nearest = q;
    return piece;
  };
  std::priority_queue<Piece> queue;
  for (const Eigen::Vector3i& t : hull.triangles) queue.push(make(hull.vertices[t[0]], hull.vertices[t[1]], hull.vertices[t[2]]));
  while (!queue.empty()) {
    const Piece top = queue.top();
    if (out.lower > fail) return {out.lower, kInf, out.witness, out.nearest};
    // The largest bound left: done when it is within the precision of the largest found, or passes.
    if (top.bound <= std::max(out.lower + precision, pass)) {
      out.upper = std::max(out.lower, top.bound);
      return out;
    }
    queue.pop();
    const Eigen::Vector3d ab = 0.5 * (top.a + top.b), bc = 0.5 * (top.b + top.c), ca = 0.5 * (top.c + top.a);
    for (const Piece& p : {make(top.a, ab, ca), make(ab, top.b, bc), make(ca, bc, top.c), make(ab, bc, ca)}) queue.push(p);
  }
  out.upper = out.lower;
  return out;
}

namespace {

// A cube of the solid branch and bound: its centre's distance to the mesh's surface, whether the
// centre lies inside the mesh, and the bound of the outward distance over the cube.
struct Cube {
  Eigen::Vector3d centre;
  double half = 0.0;  // half its side
  double distance = 0.0, bound = 0.0;
  bool inside = false;
  double height = 0.0;  // its centre's largest face-plane value of the hull (or a bound above it)
  bool operator<(const Cube& o) const { return bound < o.bound; }
};

}  // namespace

OutwardBound outwardOfSolid(const ConvexHull& hull, const TriangleGrid& grid, const ClosedSurface& solid, double pass,
                            double fail, double precision) {
  const HullDistance planes(hull);
  const double limit = 2.0 * fail + precision;
  OutwardBound out;
  out.witness = out.nearest = hull.vertices.at(0);
  double settled = 0.0;  // the largest bound of the cubes not split further
  std::priority_queue<Cube> queue;
  // A cube's bound, or none (false) when it lies beyond a face plane of the hull or its bound
  // passes; `known`: whether the cube's inside test is its parent's (then `inside` holds it).
  auto measure = [&](Cube& cube, bool known) {
    const double reach = std::sqrt(3.0) * cube.half;
    // Its largest face-plane value, or (a cube whose parent lies inside the hull) a bound above.
    Eigen::Vector3d scratch;
    if (cube.height > -reach) cube.height = planes.distance(cube.centre, 0.0, scratch);
    const double height = cube.height;
    if (height > reach) return false;
    Eigen::Vector3d q = cube.centre;
    cube.distance = grid.distance(cube.centre, std::max(limit, reach), pass - reach, &q);
    if (cube.distance + reach <= pass) {  // within the tolerance whichever side of the surface
      settled = std::max(settled, cube.distance + reach);
      return false;
    }
    if (!known) cube.inside = solid.contains(cube.centre);
    cube.bound = cube.inside ? reach - cube.distance : cube.distance + reach;
    if (!cube.inside && height <= 0.0 && cube.distance > out.lower) {
      out.lower = cube.distance, out.witness = cube.centre, out.nearest = q;
    }
    // A cube too small to split further keeps its bound (precision / 4 keeps the bound's slack
    // within the precision).
    if (cube.bound <= pass || reach <= 0.25 * precision) {
      settled = std::max(settled, cube.bound);
      return false;
    }
    return true;
  };
  Eigen::Vector3d lo = hull.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : hull.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  Cube root{0.5 * (lo + hi), 0.5 * (hi - lo).maxCoeff()};
  root.height = std::numeric_limits<double>::infinity();
  if (measure(root, false)) queue.push(root);
  while (!queue.empty()) {
    const Cube top = queue.top();
    if (out.lower > fail) return {out.lower, kInf, out.witness, out.nearest};
    if (top.bound <= std::max(out.lower + precision, pass)) break;
    queue.pop();
    // A child's centre lies half the parent's reach from the parent's: on the parent's side of the
    // surface when the parent's centre lies farther from it.
    const bool known = top.distance > 0.5 * std::sqrt(3.0) * top.half;
    for (int k = 0; k < 8; ++k) {
      // Its centre's plane values differ from the parent's by at most the child's reach.
      Cube child{top.centre, 0.5 * top.half, 0.0, 0.0, top.inside, top.height + 0.5 * std::sqrt(3.0) * top.half};
      for (int axis = 0; axis < 3; ++axis) child.centre[axis] += (k >> axis & 1 ? 0.5 : -0.5) * top.half;
      if (measure(child, known)) queue.push(child);
    }
  }
  out.upper = std::max({out.lower, settled, queue.empty() ? 0.0 : queue.top().bound});
  return out;
}

}  // namespace irk::geometry::detail
