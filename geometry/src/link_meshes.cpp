// Link collision meshes read once per process (link_meshes.hpp): a cache by file, scale, size and
// time of change, and what stands for a large mesh in each link shape.

#include "irk/geometry/link_meshes.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <filesystem>
#include <iterator>
#include <map>

#include "irk/errors.hpp"
#include "progress.hpp"

namespace irk::geometry {

LinkMesh::LinkMesh(const std::string& path, Mesh original) : path_(path), original_(std::move(original)) {
  if (original_.triangles.size() <= kLinkMeshTriangleBudget) {
    bounding_ = original_.vertices;
    return;
  }
  const detail::Progress progress("the convex hull of " + path_ + " (" + std::to_string(original_.vertices.size()) +
                                  " vertices)");
  bounding_ = convexHull(original_.vertices).vertices;
  if (bounding_.size() <= kLinkHullVertexBudget) return;
  // Each hull vertex's grid cell, by its eight corners: their hull contains the mesh's, within a
  // cell's diagonal of it. The cell grows until that hull is small enough.
  Eigen::Vector3d lo = bounding_[0], hi = lo;
  for (const Eigen::Vector3d& v : bounding_) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  for (double cell = (hi - lo).maxCoeff() / 100.0;; cell *= 1.5) {
    std::set<std::array<long, 3>> cells;
    for (const Eigen::Vector3d& v : bounding_) {
      const Eigen::Vector3d c = ((v - lo) / cell).array().floor();
      cells.insert({static_cast<long>(c.x()), static_cast<long>(c.y()), static_cast<long>(c.z())});
    }
    std::vector<Eigen::Vector3d> corners;
    for (const auto& c : cells) {
      for (int k = 0; k < 8; ++k) {
        corners.push_back(lo + cell * Eigen::Vector3d(c[0] + (k & 1), c[1] + (k >> 1 & 1), c[2] + (k >> 2 & 1)));
      }
    }
    std::vector<Eigen::Vector3d> hull = convexHull(corners).vertices;
    if (hull.size() <= kLinkHullVertexBudget) {
      bounding_ = std::move(hull);
      bounding_error_ = cell * std::sqrt(3.0);
      return;
    }
  }
}

const SimplifiedMesh& LinkMesh::collision() const {
  std::call_once(simplified_once_, [this] {
    try {
      simplified_ = simplifyMesh(original_, kLinkMeshTriangleBudget);
    } catch (const InputError& e) {
      throw InputError(path_ + ": " + e.what());
    }
  });
  return simplified_;
}

std::shared_ptr<const LinkMesh> linkMesh(const std::string& path, const Eigen::Vector3d& scale) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const LinkMesh>> cache;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto changed = std::filesystem::last_write_time(path, ec).time_since_epoch().count();
  char key_scale[96];
  std::snprintf(key_scale, sizeof key_scale, "%a %a %a", scale.x(), scale.y(), scale.z());
  const std::string file = path + "|" + key_scale + "|";
  const std::string key = file + std::to_string(size) + "|" + std::to_string(changed);
  const std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  std::shared_ptr<const LinkMesh> made;
  {
    const bool big = size > (8u << 20);
    const detail::Progress progress("reading " + path + " (" + std::to_string(size >> 20) + " MB)", big);
    made = std::make_shared<const LinkMesh>(path, loadMesh(path, scale));
  }
  for (auto it = cache.begin(); it != cache.end();) {  // an older version of the file goes
    it = it->first.rfind(file, 0) == 0 ? cache.erase(it) : std::next(it);
  }
  cache[key] = made;
  return made;
}

std::vector<std::string> linkMeshWarnings(const RobotModel& model) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const Link& link : model.links()) {
    for (std::size_t k = 0; k < link.collisions.size(); ++k) {
      const CollisionElement& e = link.collisions[k];
      if (e.type != GeometryType::kMesh || e.mesh_path.empty()) continue;
      std::shared_ptr<const LinkMesh> mesh;
      try {
        mesh = linkMesh(e.mesh_path, e.mesh_scale);
      } catch (const InputError& error) {
        throw InputError(collisionElementName(model, link, k) + ": " + error.what());
      }
      for (const std::string& warning : mesh->original().warnings) {
        if (seen.insert(warning).second) out.push_back("link '" + link.name + "': " + warning);
      }
    }
  }
  return out;
}

}  // namespace irk::geometry
