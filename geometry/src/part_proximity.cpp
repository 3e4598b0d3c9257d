// The convex parts as measured (part_proximity.hpp): FCL geometries, closed-form point distances
// of the primitives, and the witnesses of a part.

#include "part_proximity.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <cmath>
#include <limits>

#include "closest_points.hpp"

namespace irk::geometry::detail {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> geometryOf(const ConvexPart& part) {
  switch (part.type) {
    case GeometryType::kBox:
      return std::make_shared<fcl::Boxd>(part.size.x(), part.size.y(), part.size.z());
    case GeometryType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(part.size.x(), part.size.y());
    case GeometryType::kSphere:
      return std::make_shared<fcl::Sphered>(part.size.x());
    case GeometryType::kMesh:
      break;
  }
  return linkHullGeometry(part.hull);
}

// Signed distance from q (the box's frame, half extents h) to the box's surface, and its nearest point.
double toBox(const Eigen::Vector3d& q, const Eigen::Vector3d& h, Eigen::Vector3d& nearest) {
  const Eigen::Vector3d over = q.cwiseAbs() - h;
  if ((over.array() > 0.0).any()) {
    nearest = q.cwiseMax(-h).cwiseMin(h);
    return (q - nearest).norm();
  }
  Eigen::Index k = 0;
  const double depth = over.maxCoeff(&k);  // the nearest face
  nearest = q;
  nearest[k] = q[k] < 0.0 ? -h[k] : h[k];
  return depth;
}

// The same for a cylinder along z (radius r, half length h).
double toCylinder(const Eigen::Vector3d& q, double r, double h, Eigen::Vector3d& nearest) {
  const double rho = std::hypot(q.x(), q.y());
  if (rho > r || std::abs(q.z()) > h) {
    nearest = nearestOnCylinder(q, r, h);
    return (q - nearest).norm();
  }
  const double to_mantle = rho - r, to_cap = std::abs(q.z()) - h;
  nearest = q;
  if (to_cap >= to_mantle) {
    nearest.z() = q.z() < 0.0 ? -h : h;
    return to_cap;
  }
  const Eigen::Vector2d radial = rho > 0.0 ? Eigen::Vector2d(q.x() / rho, q.y() / rho) : Eigen::Vector2d(1.0, 0.0);
  nearest.x() = r * radial.x();
  nearest.y() = r * radial.y();
  return to_mantle;
}

}  // namespace

MeasuredPart::MeasuredPart(const ConvexPart& p)
    : part(p), geometry(geometryOf(p)), X_link_geometry(p.type == GeometryType::kMesh ? Eigen::Isometry3d::Identity() : p.X_link_part),
      hull(p.hull), capsule(fitCapsule(p.hull.vertices)) {}

std::vector<std::vector<MeasuredPart>> measuredParts(const std::vector<LinkParts>& parts) {
  std::vector<std::vector<MeasuredPart>> out;
  for (const LinkParts& link : parts) {
    out.emplace_back();
    for (const ConvexPart& p : link.parts) out.back().emplace_back(p);
  }
  return out;
}

double partDistance(const MeasuredPart& m, const Eigen::Vector3d& p, Eigen::Vector3d& nearest) {
  const ConvexPart& part = m.part;
  if (part.type == GeometryType::kMesh) return m.hull.distance(p, std::numeric_limits<double>::infinity(), nearest);
  const Eigen::Vector3d q = part.X_link_part.inverse() * p;
  Eigen::Vector3d local;
  double d = 0.0;
  switch (part.type) {
    case GeometryType::kBox:
      d = toBox(q, 0.5 * part.size, local);
      break;
    case GeometryType::kCylinder:
      d = toCylinder(q, part.size.x(), 0.5 * part.size.y(), local);
      break;
    default: {  // a sphere
      const double n = q.norm();
      local = part.size.x() * (n > 0.0 ? Eigen::Vector3d(q / n) : Eigen::Vector3d::UnitZ());
      d = n - part.size.x();
    }
  }
  nearest = part.X_link_part * local;
  return d;
}

void ballWitness(const Eigen::Vector3d& on_link, const Eigen::Vector3d& centre, double radius, double distance,
                 Witness& w) {
  const Eigen::Vector3d d = on_link - centre;  // from the obstacle to the link
  const double norm = d.norm();
  const double sign = distance + radius >= 0.0 ? 1.0 : -1.0;  // the centre outside, or inside
  w.normal_W = norm > 1e-12 ? Eigen::Vector3d(sign * d / norm) : Eigen::Vector3d::UnitZ();
  w.p_link_W = on_link;
  w.p_obstacle_W = centre + radius * w.normal_W;
  w.distance = distance;
}

void partBallWitness(const MeasuredPart& part, const Eigen::Isometry3d& X_link, const Eigen::Vector3d& centre,
                     double radius, Witness& w) {
  Eigen::Vector3d on_part;
  const double d = partDistance(part, X_link.inverse() * centre, on_part) - radius;
  ballWitness(X_link * on_part, centre, radius, d, w);
}

bool partShapeWitness(const MeasuredPart& part, const Eigen::Isometry3d& X_link, const fcl::CollisionGeometryd& shape,
                      const Eigen::Isometry3d& X, FclContacts& contacts, Witness& w) {
  const Eigen::Vector3d a = X_link * part.capsule.a, b = X_link * part.capsule.b;
  return fclWitness(*part.geometry, toFcl(X_link * part.X_link_geometry), shape, X, a, b, part.capsule.radius, contacts, w);
}

}  // namespace irk::geometry::detail
