// The one check of a triangle mesh and of its scale factors (shapes.hpp), for every door: mesh
// files, Python's irk.Mesh, mesh obstacles and link meshes.

#include <algorithm>
#include <cmath>
#include <string>

#include "irk/errors.hpp"
#include "irk/geometry/shapes.hpp"

namespace irk::geometry {

void checkMesh(const Mesh& mesh) {
  if (mesh.triangles.empty()) throw InputError("the mesh holds no triangles");
  const std::size_t n = mesh.vertices.size();
  for (std::size_t v = 0; v < n; ++v) {
    if (!mesh.vertices[v].allFinite()) {
      throw InputError("vertex " + std::to_string(v) + " (of " + std::to_string(n) +
                       ", counting from 0): expected finite coordinates, got " + formatPoint(mesh.vertices[v]));
    }
    // Far past any robot cell: FCL's and qhull's arithmetic fails there without an error (a start
    // inside such an obstacle went unseen).
    if (mesh.vertices[v].cwiseAbs().maxCoeff() > kMaxMeshCoordinate) {
      throw InputError("vertex " + std::to_string(v) + " (of " + std::to_string(n) + ", counting from 0) at " +
                       formatPoint(mesh.vertices[v]) + " m: expected coordinates within " + formatNumber(kMaxMeshCoordinate) +
                       " m of the mesh's origin (a scale or unit mix-up?)");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int i = mesh.triangles[t][c];
      if (i < 0 || static_cast<std::size_t>(i) >= n) {
        throw InputError("triangle " + std::to_string(t) + " (counting from 0): vertex index " + std::to_string(i) +
                         (n == 0 ? std::string(": the mesh has no vertices")
                                 : " is not one of the " + std::to_string(n) + " vertices (0 to " + std::to_string(n - 1) + ")"));
      }
    }
  }
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double extent = (hi - lo).norm();
  if (!(extent > 1e-9)) {
    throw InputError("its " + std::to_string(n) + (n == 1 ? " vertex lies" : " vertices all lie") + " at one point (within 1e-09 m of " +
                     formatPoint(lo) + "): the mesh has no surface to measure distances to");
  }
  // Twice a triangle's area with its edges divided by the bounding box's sides, so that the test
  // does not depend on the mesh's size (a zero area stays zero): 1e-12 is a sliver of 1e-12 rad.
  const Eigen::Vector3d box = (hi - lo).cwiseMax(1e-300);
  double largest = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d u = (mesh.vertices[static_cast<std::size_t>(t[1])] - a).cwiseQuotient(box);
    const Eigen::Vector3d v = (mesh.vertices[static_cast<std::size_t>(t[2])] - a).cwiseQuotient(box);
    largest = std::max(largest, u.cross(v).norm());
  }
  if (!(largest > 1e-12)) {
    const std::size_t m = mesh.triangles.size();
    throw InputError((m == 1 ? std::string("its one triangle has") : "every one of its " + std::to_string(m) + " triangles has") +
                     " its corners on one line (no area): the mesh has no surface to measure distances to");
  }
}

std::string meshScaleProblem(const Eigen::Vector3d& scale) {
  const char* const axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(scale[k]) && scale[k] > 0.0)) return std::string(axes[k]) + ": " + expectedPositive(scale[k]);
  }
  return {};
}

void checkMeshScale(const Eigen::Vector3d& scale) {
  if (const std::string problem = meshScaleProblem(scale); !problem.empty()) throw InputError("scale " + problem);
}

}  // namespace irk::geometry
