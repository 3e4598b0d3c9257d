#include "irk/geometry/self_filter.hpp"

#include <algorithm>
#include <cmath>

#include "irk/errors.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/option_ranges.hpp"

namespace irk::geometry {
namespace {

using Body = SelfFilter::Body;

// A mesh element as its convex hull, each face plane moved out by the padding.
Body hullBody(const RobotModel& model, const Link& link, std::size_t e, double padding) {
  const CollisionElement& element = link.collisions[e];
  std::vector<Eigen::Vector3d> points;
  try {
    points = boundingPoints(element);
  } catch (const InputError& error) {
    throw InputError(collisionElementName(model, link, e) + ": " + error.what());
  }
  const ConvexHull hull = convexHull(points);
  Body body;
  body.kind = Body::Kind::kHull;
  Eigen::Vector3d lo = hull.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : hull.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  body.center = 0.5 * (lo + hi);
  for (const Eigen::Vector3d& v : hull.vertices) body.bound = std::max(body.bound, (v - body.center).norm());
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;  // a sliver: its neighbours bound the hull
    const Eigen::Vector3d u = n.normalized();
    body.planes.emplace_back(u.x(), u.y(), u.z(), u.dot(a) + padding);
  }
  // Moving the face planes out moves a sharp corner out by more than the padding (1/sin of half
  // its angle): the padded hull is also cut by the sphere 4 paddings around the hull's bounding
  // sphere, so that a thin spike of a mesh does not grow far past its padding.
  body.bound = body.bound + 4.0 * padding;
  return body;
}

Body primitiveBody(const CollisionElement& element, double padding) {
  Body body;
  const Eigen::Vector3d& s = element.size;
  switch (element.type) {
    case GeometryType::kSphere:
      body.kind = Body::Kind::kSphere;
      body.half = Eigen::Vector3d(s.x() + padding, 0.0, 0.0);
      body.bound = body.half.x();
      break;
    case GeometryType::kBox:
      body.kind = Body::Kind::kBox;
      body.half = 0.5 * s + Eigen::Vector3d::Constant(padding);
      body.bound = body.half.norm();
      break;
    default:  // cylinder
      body.kind = Body::Kind::kCylinder;
      body.half = Eigen::Vector3d(s.x() + padding, 0.5 * s.y() + padding, 0.0);
      body.bound = std::hypot(body.half.x(), body.half.y());
      break;
  }
  return body;
}

}  // namespace

void SelfFilterOptions::validate() const { ranges::kSelfFilterPadding.check(padding); }

bool insideBody(const Body& body, const Eigen::Vector3d& p) {
  switch (body.kind) {
    case Body::Kind::kSphere:
      return p.squaredNorm() <= body.half.x() * body.half.x();
    case Body::Kind::kBox:
      return std::abs(p.x()) <= body.half.x() && std::abs(p.y()) <= body.half.y() && std::abs(p.z()) <= body.half.z();
    case Body::Kind::kCylinder:
      return std::abs(p.z()) <= body.half.y() && p.head<2>().squaredNorm() <= body.half.x() * body.half.x();
    case Body::Kind::kHull:
      if ((p - body.center).squaredNorm() > body.bound * body.bound) return false;
      for (const Eigen::Vector4d& plane : body.planes) {
        if (plane.head<3>().dot(p) > plane.w()) return false;
      }
      return true;
  }
  return false;
}

SelfFilter::SelfFilter(const RobotModel& model, const SelfFilterOptions& options) : options_(options) {
  options_.validate();
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    for (std::size_t e = 0; e < link.collisions.size(); ++e) {
      const CollisionElement& element = link.collisions[e];
      Body body = element.type == GeometryType::kMesh ? hullBody(model, link, e, options_.padding)
                                                      : primitiveBody(element, options_.padding);
      body.link = static_cast<int>(l);
      // A hull's points are in the link's frame already (boundingPoints places them).
      if (body.kind != Body::Kind::kHull) body.X_link_body = element.X_link_geometry;
      bodies_.push_back(std::move(body));
    }
  }
  X_body_W_.resize(bodies_.size());
  center_W_.resize(bodies_.size());
}

void SelfFilter::placeBodies(const KinematicsData& data) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Eigen::Isometry3d X_W_body = linkPose(data, bodies_[k].link) * bodies_[k].X_link_body;
    X_body_W_[k] = X_W_body.inverse();
    center_W_[k] = X_W_body * bodies_[k].center;
  }
}

bool SelfFilter::inside(const Eigen::Vector3d& p_W) const {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    if ((p_W - center_W_[k]).squaredNorm() > bodies_[k].bound * bodies_[k].bound) continue;
    if (insideBody(bodies_[k], X_body_W_[k] * p_W)) return true;
  }
  return false;
}

bool SelfFilter::contains(const KinematicsData& data, const Eigen::Vector3d& p_W) {
  placeBodies(data);
  return inside(p_W);
}

std::size_t SelfFilter::apply(const KinematicsData& data, std::vector<Eigen::Vector3f>& points,
                              const Eigen::Isometry3d& X_WC) {
  if (bodies_.empty()) return 0;
  placeBodies(data);
  const auto on_arm = [&](const Eigen::Vector3f& p) { return inside(X_WC * p.cast<double>()); };
  const auto kept = std::remove_if(points.begin(), points.end(), on_arm);
  const auto removed = static_cast<std::size_t>(points.end() - kept);
  points.erase(kept, points.end());
  return removed;
}

}  // namespace irk::geometry
