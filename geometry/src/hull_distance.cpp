#include "hull_distance.hpp"

#include <cmath>
#include <limits>

#include "closest_points.hpp"

namespace irk::geometry::detail {

HullDistance::HullDistance(const ConvexHull& hull) : hull_(hull) {
  box_lo_ = box_hi_ = hull_.vertices.empty() ? Eigen::Vector3d::Zero() : hull_.vertices.front();
  for (const Eigen::Vector3d& v : hull_.vertices) {
    box_lo_ = box_lo_.cwiseMin(v);
    box_hi_ = box_hi_.cwiseMax(v);
  }
  const auto faces = static_cast<Eigen::Index>(hull_.triangles.size());
  normals_.setZero(faces, 3);
  offsets_.setZero(faces);
  heights_.setZero(faces);
  for (Eigen::Index f = 0; f < faces; ++f) {
    const Eigen::Vector3i& t = hull_.triangles[static_cast<std::size_t>(f)];
    const Eigen::Vector3d& a = hull_.vertices[t[0]];
    const Eigen::Vector3d n = (hull_.vertices[t[1]] - a).cross(hull_.vertices[t[2]] - a);
    const double norm = n.norm();
    if (!(norm > 0.0)) {  // a sliver: no plane, and never the largest height (inside, 0 would be)
      offsets_[f] = std::numeric_limits<double>::infinity();
      continue;
    }
    normals_.row(f) = (n / norm).transpose();
    offsets_[f] = normals_.row(f).dot(a);
  }
  dropFalsePlanes();
}

void HullDistance::dropFalsePlanes() {
  // A triangle of almost no area (Qhull's triangulation of a facet with points on its edge) has a
  // normal of rounding error: its plane may cut through the hull. Dropped like a sliver: the
  // hull's other faces bound it, and a point's nearest surface point lies on a face it sees.
  const double slack = 1e-9 * std::max((box_hi_ - box_lo_).norm(), 1e-300);
  for (Eigen::Index f = 0; f < offsets_.size(); ++f) {
    if (!std::isfinite(offsets_[f])) continue;
    for (const Eigen::Vector3d& v : hull_.vertices) {
      if (normals_.row(f).dot(v) - offsets_[f] > slack) {
        normals_.row(f).setZero();
        offsets_[f] = std::numeric_limits<double>::infinity();
        break;
      }
    }
  }
}

void HullDistance::measurePrimitive(GeometryType type, const Eigen::Isometry3d& X, const Eigen::Vector3d& size) {
  if (type != GeometryType::kBox && type != GeometryType::kCylinder) return;
  primitive_ = type;
  X_primitive_ = X;
  X_primitive_inv_ = X.inverse();
  half_ = type == GeometryType::kBox ? Eigen::Vector3d(0.5 * size) : Eigen::Vector3d(size.x(), 0.5 * size.y(), 0.0);
}

double HullDistance::distance(const Eigen::Vector3d& p, double upper, Eigen::Vector3d& nearest) const {
  if (primitive_ != GeometryType::kMesh) {
    const Eigen::Vector3d q = X_primitive_inv_ * p;
    Eigen::Vector3d local;
    const double d = primitive_ == GeometryType::kBox ? signedToBox(q, half_, local)
                                                       : signedToCylinder(q, half_.x(), half_.y(), local);
    nearest = X_primitive_ * local;
    return d;
  }
  // Every face's plane value at p (one matrix-vector product). Inside (all ≤ 0): the nearest
  // face's plane. Outside: the nearest point of the faces p sees (value > 0); a face's value
  // bounds its distance below, so the face of the largest value is measured first and bounds
  // the rest.
  heights_.noalias() = normals_ * p;
  heights_ -= offsets_;
  Eigen::Index top = 0;
  const double deepest = heights_.maxCoeff(&top);
  if (deepest <= 0.0 || deepest >= upper) {
    nearest = p - deepest * normals_.row(top).transpose();
    return deepest;
  }
  auto measure = [&](Eigen::Index f, double& best) {
    const Eigen::Vector3i& t = hull_.triangles[static_cast<std::size_t>(f)];
    const Eigen::Vector3d q = closestOnTriangle(p, hull_.vertices[t[0]], hull_.vertices[t[1]], hull_.vertices[t[2]]);
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      nearest = q;
    }
  };
  double best = std::numeric_limits<double>::infinity();
  measure(top, best);
  for (Eigen::Index f = 0; f < heights_.size(); ++f) {
    if (f != top && heights_[f] > 0.0 && heights_[f] < best) measure(f, best);
  }
  return best;
}

}  // namespace irk::geometry::detail
