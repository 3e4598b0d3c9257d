#include "hull_distance.hpp"

#include <cmath>
#include <limits>

#include "closest_points.hpp"

namespace irk::geometry::detail {

HullDistance::HullDistance(const ConvexHull& hull) : hull_(hull) {
  for (const Eigen::Vector3i& t : hull_.triangles) {
    const Eigen::Vector3d& a = hull_.vertices[t[0]];
    Eigen::Vector3d n = (hull_.vertices[t[1]] - a).cross(hull_.vertices[t[2]] - a);
    const double norm = n.norm();
    n = norm > 0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::Zero();  // a sliver: no plane
    normals_.push_back(n);
    offsets_.push_back(n.dot(a));
  }
}

double HullDistance::distance(const Eigen::Vector3d& p, double upper, Eigen::Vector3d& nearest) const {
  // Inside (every plane value ≤ 0): the nearest face's plane. Outside: the nearest point of the
  // faces p sees (plane value > 0); a face's plane value bounds its distance below.
  double deepest = -std::numeric_limits<double>::infinity();
  std::size_t deepest_face = 0;
  for (std::size_t f = 0; f < normals_.size(); ++f) {
    const double h = normals_[f].dot(p) - offsets_[f];
    if (h > deepest) {
      deepest = h;
      deepest_face = f;
    }
  }
  if (deepest <= 0.0) {
    nearest = p - deepest * normals_[deepest_face];
    return deepest;
  }
  if (deepest >= upper) {
    nearest = p - deepest * normals_[deepest_face];
    return deepest;
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < normals_.size(); ++f) {
    const double h = normals_[f].dot(p) - offsets_[f];
    if (h <= 0.0 || h >= std::min(best, upper)) continue;
    const Eigen::Vector3i& t = hull_.triangles[f];
    const Eigen::Vector3d q = closestOnTriangle(p, hull_.vertices[t[0]], hull_.vertices[t[1]], hull_.vertices[t[2]]);
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      nearest = q;
    }
  }
  if (!std::isfinite(best)) {  // every seen face beyond `upper`
    nearest = p - deepest * normals_[deepest_face];
    return deepest;
  }
  return best;
}

}  // namespace irk::geometry::detail
