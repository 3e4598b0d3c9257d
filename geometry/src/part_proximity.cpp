// The convex parts as measured (part_proximity.hpp): FCL geometries, closed-form point distances
// of the primitives, and the witnesses of a part.

#include "part_proximity.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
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

}  // namespace

MeasuredPart::MeasuredPart(const ConvexPart& p)
    : part(p), geometry(geometryOf(p)), X_link_geometry(p.type == GeometryType::kMesh ? Eigen::Isometry3d::Identity() : p.X_link_part),
      hull(p.hull), capsule(fitCapsule(p.hull.vertices)) {
  hull.measurePrimitive(p.type, p.X_link_part, p.size);  // a box's or a cylinder's own distance
}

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
  if (part.type != GeometryType::kSphere) return m.hull.distance(p, std::numeric_limits<double>::infinity(), nearest);
  const Eigen::Vector3d q = part.X_link_part.inverse() * p;
  const double n = q.norm();
  nearest = part.X_link_part * Eigen::Vector3d(part.size.x() * (n > 0.0 ? Eigen::Vector3d(q / n) : Eigen::Vector3d::UnitZ()));
  return n - part.size.x();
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

SupportShape partSupport(const MeasuredPart& m, const Eigen::Isometry3d& X_link) {
  const ConvexPart& part = m.part;
  SupportShape s;
  s.X = X_link * part.X_link_part;
  switch (part.type) {
    case GeometryType::kBox:
      s.kind = SupportShape::Kind::kBox;
      s.half = 0.5 * part.size;
      break;
    case GeometryType::kCylinder:
      s.kind = SupportShape::Kind::kCylinder;
      s.half = {part.size.x(), 0.5 * part.size.y(), 0.0};
      break;
    case GeometryType::kSphere:
      s.kind = SupportShape::Kind::kPoint;
      s.a = s.X.translation();
      s.margin = part.size.x();
      break;
    case GeometryType::kMesh:
      s.kind = SupportShape::Kind::kVertices;
      s.X = X_link;  // a mesh part's hull is in the link frame
      s.vertices = &part.hull.vertices;
      break;
  }
  return s;
}

bool obstacleSupport(const Obstacle& o, const Eigen::Isometry3d& X, SupportShape& out) {
  out = SupportShape{};
  out.X = X;
  switch (o.shape) {
    case ObstacleShape::kSphere:
      out.a = X.translation();
      out.margin = o.size.x();
      return true;
    case ObstacleShape::kBox:
      out.kind = SupportShape::Kind::kBox;
      out.half = 0.5 * o.size;
      return true;
    case ObstacleShape::kCylinder:
      out.kind = SupportShape::Kind::kCylinder;
      out.half = {o.size.x(), 0.5 * o.size.y(), 0.0};
      return true;
    case ObstacleShape::kCapsule:
      out.kind = SupportShape::Kind::kSegment;
      out.a = X * Eigen::Vector3d(0.0, 0.0, -0.5 * o.size.y());
      out.b = X * Eigen::Vector3d(0.0, 0.0, 0.5 * o.size.y());
      out.margin = o.size.x();
      return true;
    case ObstacleShape::kMesh:
    case ObstacleShape::kPointCloud:
      break;
  }
  return false;
}

namespace {

// The signed distance from p to a core (negative inside a box or a cylinder) and the core's nearest
// point: the closed forms.
double toCore(const SupportShape& core, const Eigen::Vector3d& p, Eigen::Vector3d& nearest) {
  switch (core.kind) {
    case SupportShape::Kind::kPoint:
      nearest = core.a;
      return (p - nearest).norm();
    case SupportShape::Kind::kSegment: {
      const Eigen::Vector3d ab = core.b - core.a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - core.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      nearest = core.a + t * ab;
      return (p - nearest).norm();
    }
    case SupportShape::Kind::kBox:
    case SupportShape::Kind::kCylinder: {
      const Eigen::Vector3d q = core.X.inverse() * p;
      Eigen::Vector3d local;
      const double d = core.kind == SupportShape::Kind::kBox ? signedToBox(q, core.half, local) : signedToCylinder(q, core.half.x(), core.half.y(), local);
      nearest = core.X * local;
      return d;
    }
    case SupportShape::Kind::kVertices:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

bool beyondReach(const SupportShape& core, const Eigen::Vector3d& centre, double radius, double reach) {
  Eigen::Vector3d nearest;
  const double d = toCore(core, centre, nearest);  // NaN for a hull's vertices: not skipped
  return d - radius - core.margin > reach;
}

bool supportWitness(const SupportShape& link, const SupportShape& other, const Eigen::Vector3d& guess, Witness& w) {
  if (link.kind == SupportShape::Kind::kPoint && other.kind != SupportShape::Kind::kVertices) {
    // A ball of the link against a core with a closed form: out from the core's nearest point.
    Eigen::Vector3d nearest = link.a;
    const double s = toCore(other, link.a, nearest);
    const Eigen::Vector3d out = s > 0.0 ? Eigen::Vector3d(link.a - nearest) : Eigen::Vector3d(nearest - link.a);
    const double length = out.norm();
    if (!(length > 1e-9)) return false;  // on the core's surface: FCL's contact
    w.normal_W = out / length;
    w.p_link_W = link.a - link.margin * w.normal_W;
    w.p_obstacle_W = nearest + other.margin * w.normal_W;
    w.distance = s - link.margin - other.margin;
    return true;
  }
  CoreDistance d;
  if (!coreDistance(link, other, guess, d)) return false;
  const Eigen::Vector3d n = (d.on_a - d.on_b) / d.distance;  // from the other to the link
  w.normal_W = n;
  w.p_link_W = d.on_a - link.margin * n;
  w.p_obstacle_W = d.on_b + other.margin * n;
  w.distance = d.distance - link.margin - other.margin;
  return true;
}

bool warmWitness(const SupportShape& part, const SupportShape& other, Eigen::Vector3d& guess, Witness& w) {
  if (!supportWitness(part, other, guess, w)) {
    guess.setZero();
    return false;
  }
  guess = w.normal_W;
  return true;
}

bool partCloudWitness(const MeasuredPart& part, const Eigen::Isometry3d& X_link, const VoxelTree* tree, VoxelIndex* index,
                      const Eigen::Isometry3d& X_cloud, double resolution, double reach, double thinning, int& visited,
                      Witness& w) {
  const double half = 0.5 * resolution;
  const bool ball = part.part.type == GeometryType::kSphere;
  const Eigen::Vector3d a = ball ? Eigen::Vector3d(X_link * part.part.X_link_part.translation()) : X_link * part.capsule.a;
  const Eigen::Vector3d b = ball ? a : Eigen::Vector3d(X_link * part.capsule.b);
  const double radius = ball ? part.part.size.x() : part.capsule.radius;
  SectionWitness found;
  int n = 0;
  if (tree) {
    n = ball ? querySections(*tree, a, b, radius, X_cloud, reach, 1, thinning, &found, visited)
             : querySectionsHull(*tree, part.hull, X_link, a, b, radius, X_cloud, reach, 1, thinning, &found, visited);
  } else {
    n = ball ? querySections(*index, a, b, radius, X_cloud, reach, 1, thinning, &found, visited)
             : querySectionsHull(*index, part.hull, X_link, a, b, radius, X_cloud, reach, 1, thinning, &found, visited);
  }
  if (n == 0) return false;
  if (ball) {
    roundWitness(found.on_link_W, radius, found.voxel_W, half, Eigen::Vector3d::UnitZ(), w);
  } else {
    ballWitness(found.on_link_W, found.voxel_W, half, found.distance, w);
  }
  return true;
}

}  // namespace irk::geometry::detail
