#include "fcl_bridge.hpp"

#include <fcl/geometry/shape/convex.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "closest_points.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "irk/geometry/shapes.hpp"
#include "octomap_access.hpp"

namespace irk::geometry::detail {

namespace {

// The triangles of one collision element, in its link's frame (primitives tessellated finely).
void appendTriangles(const CollisionElement& e, std::vector<Eigen::Vector3d>& vertices,
                     std::vector<fcl::Triangle>& triangles, double& error) {
  const int base = static_cast<int>(vertices.size());
  auto add = [&](const Eigen::Vector3d& p) { vertices.push_back(e.X_link_geometry * p); };
  const int n = 32;
  if (!hasSurface(e)) return;  // a point or a line (URDF sizes of 0): no triangles to measure
  switch (e.type) {
    case GeometryType::kMesh: {
      const std::shared_ptr<const LinkMesh> link_mesh = linkMesh(e.mesh_path, e.mesh_scale);
      const SimplifiedMesh& simplified = link_mesh->collision();  // the original within the budget
      error = std::max(error, simplified.error);
      const Mesh& mesh = simplified.mesh;
      for (const Eigen::Vector3d& v : mesh.vertices) add(v);
      for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(base + t.x(), base + t.y(), base + t.z());
      return;
    }
    case GeometryType::kBox: {
      for (int i = 0; i < 8; ++i) {
        add({(i & 1 ? 0.5 : -0.5) * e.size.x(), (i & 2 ? 0.5 : -0.5) * e.size.y(), (i & 4 ? 0.5 : -0.5) * e.size.z()});
      }
      const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
      for (const auto& f : faces) triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
      return;
    }
    case GeometryType::kCylinder: {
      const double r = e.size.x(), h = 0.5 * e.size.y();
      for (int i = 0; i < n; ++i) {
        const double phi = 2 * M_PI * i / n;
        add({r * std::cos(phi), r * std::sin(phi), -h});
        add({r * std::cos(phi), r * std::sin(phi), h});
      }
      add({0, 0, -h});
      add({0, 0, h});
      const int bottom = base + 2 * n, top = bottom + 1;
      for (int i = 0; i < n; ++i) {
        const int a0 = base + 2 * i, a1 = a0 + 1, b0 = base + 2 * ((i + 1) % n), b1 = b0 + 1;
        triangles.emplace_back(a0, b0, b1);
        triangles.emplace_back(a0, b1, a1);
        triangles.emplace_back(bottom, b0, a0);
        triangles.emplace_back(top, a1, b1);
      }
      return;
    }
    case GeometryType::kSphere: {
      const double r = e.size.x();
      const int rings = 16;
      add({0, 0, r});
      for (int i = 1; i < rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j < n; ++j) {
          const double phi = 2 * M_PI * j / n;
          add({r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta)});
        }
      }
      add({0, 0, -r});
      const int south = base + 1 + (rings - 1) * n;
      auto ring = [&](int i, int j) { return base + 1 + (i - 1) * n + (j % n); };
      for (int j = 0; j < n; ++j) {
        triangles.emplace_back(base, ring(1, j), ring(1, j + 1));
        triangles.emplace_back(south, ring(rings - 1, j + 1), ring(rings - 1, j));
        for (int i = 1; i + 1 < rings; ++i) {
          triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
          triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
        }
      }
      return;
    }
  }
}

// The triangles of one element (from first_vertex and first_triangle on) as a mesh of its own:
// one of the link's closed surfaces, or one more open one.
void addSurface(const std::vector<Eigen::Vector3d>& vertices, const std::vector<fcl::Triangle>& triangles,
                std::size_t first_vertex, std::size_t first_triangle, LinkSurfaces& surfaces) {
  Mesh mesh;
  mesh.vertices.assign(vertices.begin() + static_cast<std::ptrdiff_t>(first_vertex), vertices.end());
  const int base = static_cast<int>(first_vertex);
  for (std::size_t t = first_triangle; t < triangles.size(); ++t) {
    mesh.triangles.emplace_back(static_cast<int>(triangles[t][0]) - base, static_cast<int>(triangles[t][1]) - base,
                                static_cast<int>(triangles[t][2]) - base);
  }
  if (isClosedMesh(mesh)) {
    surfaces.closed.emplace_back(std::move(mesh));
  } else {
    ++surfaces.open;
  }
}

}  // namespace

bool LinkSurfaces::contains(const Eigen::Vector3d& p) const {
  return std::any_of(closed.begin(), closed.end(), [&](const ClosedSurface& s) { return s.contains(p); });
}

fcl::Transform3d toFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

// Pose of an FCL capsule (centred, along z) for the segment [a, b].
fcl::Transform3d capsulePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() > 1e-12) {
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  }
  T.translation() = 0.5 * (a + b);
  return T;
}

std::shared_ptr<fcl::CollisionGeometryd> capsuleGeometry(double radius, double length) {
  return length > 1e-9 ? std::shared_ptr<fcl::CollisionGeometryd>(new fcl::Capsuled(radius, length))
                       : std::shared_ptr<fcl::CollisionGeometryd>(new fcl::Sphered(radius));
}

std::shared_ptr<fcl::CollisionGeometryd> linkMeshGeometry(const Link& link, double* simplification_error,
                                                          LinkSurfaces* surfaces) {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  double error = 0.0;
  for (const CollisionElement& e : link.collisions) {
    const std::size_t first_vertex = vertices.size(), first_triangle = triangles.size();
    appendTriangles(e, vertices, triangles, error);
    if (surfaces && triangles.size() > first_triangle) {
      addSurface(vertices, triangles, first_vertex, first_triangle, *surfaces);
    }
  }
  if (simplification_error) *simplification_error = error;
  if (triangles.empty()) return nullptr;
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  bvh->beginModel();
  bvh->addSubModel(vertices, triangles);
  bvh->endModel();
  return bvh;
}

std::shared_ptr<fcl::CollisionGeometryd> linkHullGeometry(const ConvexHull& hull) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * hull.triangles.size());
  for (const Eigen::Vector3i& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
}

std::shared_ptr<fcl::CollisionGeometryd> obstacleGeometry(const Obstacle& o) {
  switch (o.shape) {
    case ObstacleShape::kBox:
      return std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z());
    case ObstacleShape::kCylinder:
      return std::make_shared<fcl::Cylinderd>(o.size.x(), o.size.y());
    case ObstacleShape::kMesh: {
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Triangle> triangles;
      for (const Eigen::Vector3i& t : o.mesh->triangles) triangles.emplace_back(t.x(), t.y(), t.z());
      bvh->beginModel();
      bvh->addSubModel(o.mesh->vertices, triangles);
      bvh->endModel();
      return bvh;
    }
    case ObstacleShape::kPointCloud:
      return std::make_shared<fcl::OcTreed>(OccupancyMapAccess::tree(*o.cloud));
    case ObstacleShape::kSphere:
      return std::make_shared<fcl::Sphered>(o.size.x());  // closed forms for capsules
    case ObstacleShape::kCapsule:
      return std::make_shared<fcl::Capsuled>(o.size.x(), o.size.y());
  }
  return nullptr;  // not reached: the switch names every shape
}

bool fclSupportsPair(const fcl::CollisionGeometryd& link_geometry, const fcl::CollisionGeometryd& shape) {
  fcl::Transform3d far = fcl::Transform3d::Identity();
  far.translation() = Eigen::Vector3d(1e4, 0.0, 0.0);
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd result;
  fcl::distance(&link_geometry, fcl::Transform3d::Identity(), &shape, far, request, result);
  // An unsupported pair leaves the distance at its largest double (no error, no -1).
  return result.min_distance > 0.0 && result.min_distance < 2e4;
}

namespace {

// FCL 0.7 measures a sphere against a mesh (BVH), in either order, with its own sphere–triangle
// routine, which leaves the nearest points in each object's own frame, the mesh's point first;
// every other pair answers in the world.
bool sphereAgainstMesh(const fcl::CollisionGeometryd& x, const fcl::CollisionGeometryd& y) {
  auto sphere = [](const fcl::CollisionGeometryd& g) { return g.getNodeType() == fcl::GEOM_SPHERE; };
  auto mesh = [](const fcl::CollisionGeometryd& g) { return g.getObjectType() == fcl::OT_BVH; };
  return (sphere(x) && mesh(y)) || (mesh(x) && sphere(y));
}

// The world's witness points of a sphere and a mesh from the mesh's point in its own frame: that
// point through the mesh's pose, and the sphere's surface point toward it.
void sphereMeshPoints(const fcl::CollisionGeometryd& link_geometry, const fcl::Transform3d& Tc,
                      const fcl::CollisionGeometryd& shape, const fcl::Transform3d& To,
                      const Eigen::Vector3d& on_mesh_local, Witness& w) {
  const bool link_is_mesh = link_geometry.getObjectType() == fcl::OT_BVH;
  const Eigen::Vector3d on_mesh = (link_is_mesh ? Tc : To) * on_mesh_local;
  const Eigen::Vector3d centre = (link_is_mesh ? To : Tc).translation();
  const double radius = static_cast<const fcl::Sphered&>(link_is_mesh ? shape : link_geometry).radius;
  const Eigen::Vector3d on_sphere = centre + radius * (on_mesh - centre).normalized();
  w.p_link_W = link_is_mesh ? on_mesh : on_sphere;
  w.p_obstacle_W = link_is_mesh ? on_sphere : on_mesh;
}

}  // namespace

struct FclContacts {
  fcl::CollisionResultd result;
};

std::unique_ptr<FclContacts, void (*)(FclContacts*)> makeFclContacts() {
  return {new FclContacts, [](FclContacts* c) { delete c; }};
}

bool fclWitness(const fcl::CollisionGeometryd& link_geometry, const fcl::Transform3d& Tc,
                const fcl::CollisionGeometryd& shape, const Eigen::Isometry3d& X, const Eigen::Vector3d& a,
                const Eigen::Vector3d& b, double r, FclContacts& contacts, Witness& w) {
  const fcl::Transform3d To = toFcl(X);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.gjk_solver_type = fcl::GST_INDEP;
  // FCL's GJK stops at 1e-6 by default: the distances come out several µm long. Tighter.
  request.distance_tolerance = 1e-10;
  fcl::DistanceResultd result;
  fcl::distance(&link_geometry, Tc, &shape, To, request, result);
  if (result.min_distance > 1e-9) {
    w.distance = result.min_distance;
    if (sphereAgainstMesh(link_geometry, shape)) {
      sphereMeshPoints(link_geometry, Tc, shape, To, result.nearest_points[0], w);
    } else {
      w.p_link_W = result.nearest_points[0];
      w.p_obstacle_W = result.nearest_points[1];
      // FCL 0.7 measures a shape against a mesh (BVH) as the mesh against the shape and hands the
      // nearest points back in that order (fcl::distance swaps its arguments for exactly that pair
      // of object types and not its answer): by type, not by which point lies deeper in the link's
      // capsule, since an obstacle inside a link mesh lies deeper than the link's own surface.
      // Against an octree (whose order differs by pair) the link's point is the one in its capsule.
      const Capsule world_capsule{a, b, r};
      const bool swapped = shape.getObjectType() == fcl::OT_OCTREE
                               ? world_capsule.distance(w.p_link_W) > world_capsule.distance(w.p_obstacle_W)
                               : link_geometry.getObjectType() == fcl::OT_GEOM && shape.getObjectType() == fcl::OT_BVH;
      if (swapped) std::swap(w.p_link_W, w.p_obstacle_W);
    }
    const Eigen::Vector3d n = w.p_link_W - w.p_obstacle_W;
    w.normal_W = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : anyPerpendicular(b - a);
    return std::isfinite(w.distance) && w.normal_W.allFinite() && w.p_link_W.allFinite();
  }
  // Touching or penetrating: the deepest contact gives depth and direction. (A pair FCL does not
  // support answers −1 with no contact; Proximity refuses those pairs when it is built.)
  // A mesh (BVH) gives a contact per triangle it crosses, each with that triangle's depth: the
  // deepest of them, not the first found.
  fcl::CollisionRequestd creq(32, true);
  creq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd& cres = contacts.result;
  cres.clear();  // keeps the list's memory for the next call
  fcl::collide(&link_geometry, Tc, &shape, To, creq, cres);
  Eigen::Vector3d normal = 0.5 * (a + b) - X.translation();  // fallback: away from the obstacle centre
  double depth = 0.0;
  Eigen::Vector3d point = 0.5 * (a + b);
  std::size_t deepest = 0;
  for (std::size_t k = 1; k < cres.numContacts(); ++k) {
    const double d = std::abs(cres.getContact(k).penetration_depth);
    if (std::isfinite(d) && d > std::abs(cres.getContact(deepest).penetration_depth)) deepest = k;
  }
  if (cres.numContacts() > 0) {
    const fcl::Contactd& contact = cres.getContact(deepest);
    // FCL's normal points from o1 (the link) to o2 (the obstacle).
    if (contact.normal.allFinite() && contact.normal.norm() > 1e-12) normal = -contact.normal;
    if (std::isfinite(contact.penetration_depth)) depth = contact.penetration_depth;
    if (contact.pos.allFinite()) point = contact.pos;
  }
  if (!(normal.norm() > 1e-12)) normal = anyPerpendicular(b - a);
  w.normal_W = normal.normalized();
  w.distance = -std::abs(depth);
  w.p_link_W = point;
  w.p_obstacle_W = point;
  return true;
}

}  // namespace irk::geometry::detail
