// The bridge's check of the pairs FCL measures, against a pair it does not: a mesh of
// axis-aligned boxes against a mesh of OBBRSS volumes (irk's own), for which FCL 0.7 has no
// distance function and leaves the distance at its largest double. Its own binary: it makes an
// FCL geometry itself, so it links FCL, which the geometry kernels' test must not (see
// tests/CMakeLists.txt); it is not part of the sanitizer build.

#include <fcl/geometry/bvh/BVH_model.h>
#include <gtest/gtest.h>

#include "fcl_bridge.hpp"

namespace irk::geometry::detail {
namespace {

TEST(FclBridge, APairFclDoesNotMeasureIsKnownBeforeARun) {
  std::vector<Eigen::Vector3d> vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
  std::vector<fcl::Triangle> triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  fcl::BVHModel<fcl::AABBd> aabb;
  aabb.beginModel();
  aabb.addSubModel(vertices, triangles);
  aabb.endModel();
  auto mesh = std::make_shared<Mesh>();
  mesh->vertices = vertices;
  mesh->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const auto irk_mesh = obstacleGeometry(Obstacle::fromMesh("m", mesh, Motion::fixed(Eigen::Isometry3d::Identity())));
  EXPECT_FALSE(fclSupportsPair(aabb, *irk_mesh));
  EXPECT_TRUE(fclSupportsPair(*capsuleGeometry(0.02, 0.3), *irk_mesh));  // and one it does
}

}  // namespace
}  // namespace irk::geometry::detail
