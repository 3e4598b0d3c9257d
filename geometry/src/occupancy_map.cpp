#include "irk/geometry/occupancy_map.hpp"

#include <octomap/OcTree.h>
#include <octomap/octomap.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "irk/option_ranges.hpp"
#include "octomap_access.hpp"

namespace irk::geometry {

namespace {
// Voxels from the origin to the tree's edge along each axis: OctoMap's keys have 16 bits.
constexpr double kVoxelsEachWay = 32768.0;

// The key of the voxel holding world point w, when w lies within the tree's reach. The bound is
// checked first: OctoMap casts the scaled coordinate to int, undefined beyond int's range.
bool keyOf(const octomap::OcTree& tree, const Eigen::Vector3d& w, octomap::OcTreeKey& key) {
  const double bound = 2.0 * kVoxelsEachWay * tree.getResolution();
  if (!(std::abs(w.x()) < bound && std::abs(w.y()) < bound && std::abs(w.z()) < bound)) return false;
  return tree.coordToKeyChecked(w.x(), w.y(), w.z(), key);
}
}  // namespace

struct OccupancyMap::Impl {
  std::shared_ptr<octomap::OcTree> tree;
  octomap::KeySet keys;  // scratch of insert(): a frame's voxels
};

std::shared_ptr<const octomap::OcTree> OccupancyMapAccess::tree(const OccupancyMap& map) {
  return map.impl_->tree;
}

void OccupancyMapOptions::validate() const {
  ranges::kCloudResolution.check(resolution);
}

OccupancyMap::OccupancyMap(const OccupancyMapOptions& options) : impl_(new Impl), options_(options) {
  options.validate();
  impl_->tree = std::make_shared<octomap::OcTree>(options.resolution);
}
OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

bool OccupancyMap::isMapFile(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".bt" || ext == ".ot";
}

OccupancyMap OccupancyMap::load(const std::string& path) {
  requireRegularFile(path, FileLimits::kData, "an OctoMap");
  const std::string ext = lowerExtension(path);
  OccupancyMap map;
  // OctoMap reports its progress on std::cout and std::cerr: keep our output clean while it reads.
  struct Quiet {
    std::ostringstream sink;
    std::streambuf* out = std::cout.rdbuf(sink.rdbuf());
    std::streambuf* err = std::cerr.rdbuf(sink.rdbuf());
    ~Quiet() {
      std::cout.rdbuf(out);
      std::cerr.rdbuf(err);
    }
  } quiet;
  if (ext == ".bt") {
    auto tree = std::make_shared<octomap::OcTree>(0.1);
    if (!tree->readBinary(path)) throw InputError(path + ": not a readable OctoMap binary (.bt) file");
    map.impl_->tree = std::move(tree);
  } else if (ext == ".ot") {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
    auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
    if (!tree) throw InputError(path + ": not a readable OctoMap OcTree (.ot) file");
    any.release();
    map.impl_->tree.reset(tree);
  } else {
    throw InputError(path + ": expected an OctoMap file (.bt or .ot), got extension '" + ext + "'");
  }
  map.options_.resolution = map.impl_->tree->getResolution();
  return map;
}

void OccupancyMap::save(const std::string& path) const {
  const std::string ext = lowerExtension(path);
  bool ok = false;
  if (ext == ".bt") {
    ok = impl_->tree->writeBinaryConst(path);
  } else if (ext == ".ot") {
    ok = impl_->tree->write(path);
  } else {
    throw InputError(path + ": expected an OctoMap file name (.bt or .ot), got extension '" + ext + "'");
  }
  if (!ok) throw InputError(path + ": cannot write the OctoMap file");
}

std::size_t OccupancyMap::insert(const PointCloud& cloud, const Eigen::Isometry3d& X_WC) {
  octomap::OcTree& tree = *impl_->tree;
  std::size_t beyond = 0;
  octomap::OcTreeKey key;
  if (options_.mode == InsertMode::kOccupiedOnly) {
    // One hit per voxel and frame, as OctoMap's own scan insertion counts them: the points' keys
    // first (many points share a voxel), then one update each.
    octomap::KeySet& keys = impl_->keys;
    keys.clear();
    octomap::OcTreeKey last;
    bool any = false;
    for (const Eigen::Vector3f& p : cloud.points) {
      const Eigen::Vector3d w = X_WC * p.cast<double>();
      if (!keyOf(tree, w, key)) {
        ++beyond;
        continue;
      }
      if (any && key == last) continue;  // neighbouring pixels often share a voxel: no hash then
      keys.insert(key);
      last = key;
      any = true;
    }
    for (const octomap::OcTreeKey& k : keys) tree.updateNode(k, true, true);
    tree.updateInnerOccupancy();
    return beyond;
  }
  const Eigen::Vector3d o = X_WC * cloud.sensor_origin;  // the rays start at the sensor
  if (!reaches(o)) {
    throw InputError("the sensor origin (" + formatNumber(o.x()) + ", " + formatNumber(o.y()) + ", " +
                     formatNumber(o.z()) + ") m lies beyond the map's reach (" + formatNumber(reach()) +
                     " m from the world origin along each axis at resolution " + formatNumber(resolution()) +
                     " m): no ray can be cast from it");
  }
  // The points beyond the reach are left out here: OctoMap would skip their rays with a warning
  // on std::cerr each. A ray between two points within the reach stays within it.
  octomap::Pointcloud scan;
  scan.reserve(cloud.points.size());
  for (const Eigen::Vector3f& p : cloud.points) {
    const Eigen::Vector3d w = X_WC * p.cast<double>();
    if (!keyOf(tree, w, key)) {
      ++beyond;
      continue;
    }
    scan.push_back(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
  }
  // discretize: one ray per end-point voxel (from the sensor to the voxel's centre), not per point.
  tree.insertPointCloud(scan, octomap::point3d(o.x(), o.y(), o.z()), options_.max_range, /*lazy_eval=*/false,
                        /*discretize=*/true);
  return beyond;
}

double OccupancyMap::reach() const { return impl_->tree->getResolution() * kVoxelsEachWay; }

bool OccupancyMap::reaches(const Eigen::Vector3d& p) const {
  octomap::OcTreeKey key;
  return keyOf(*impl_->tree, p, key);
}

void OccupancyMap::clear() { impl_->tree->clear(); }

double OccupancyMap::resolution() const { return impl_->tree->getResolution(); }

std::size_t OccupancyMap::numOccupied() const { return occupiedCentres().size(); }

namespace {

// The finest voxels' centres of the occupied leaves below `node` (key `key` at `depth`), in the
// order of octomap's leaf iterator (children 0 to 7, depth first) and with its coordinates
// (keyToCoord at the leaf's depth); a pruned leaf gives every finest voxel inside it.
void appendOccupied(const octomap::OcTree& tree, const octomap::OcTreeNode* node, const octomap::OcTreeKey& key,
                    unsigned depth, unsigned max_val, std::vector<Eigen::Vector3d>& out) {
  if (depth < tree.getTreeDepth() && tree.nodeHasChildren(node)) {
    const auto offset = static_cast<octomap::key_type>(max_val >> (depth + 1));
    octomap::OcTreeKey child;
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(node, i)) continue;
      octomap::computeChildKey(i, offset, key, child);
      appendOccupied(tree, tree.getNodeChild(node, i), child, depth + 1, max_val, out);
    }
    return;
  }
  if (!tree.isNodeOccupied(node)) return;
  const double res = tree.getResolution();
  const double size = tree.getNodeSize(depth);
  const octomap::point3d c = tree.keyToCoord(key, depth);
  if (size <= res * 1.5) {
    out.emplace_back(c.x(), c.y(), c.z());
    return;
  }
  const int n = static_cast<int>(std::lround(size / res));
  const double start = -0.5 * size + 0.5 * res;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) out.emplace_back(c.x() + start + i * res, c.y() + start + j * res, c.z() + start + k * res);
}

}  // namespace

std::vector<Eigen::Vector3d> OccupancyMap::occupiedCentres() const {
  std::vector<Eigen::Vector3d> out;
  const octomap::OcTree& tree = *impl_->tree;
  if (tree.getRoot() == nullptr) return out;
  out.reserve(tree.size());  // the nodes, more than the leaves unless pruned ones expand
  const octomap::key_type max_val = tree.coordToKey(0.0);  // the root's key on each axis
  appendOccupied(tree, tree.getRoot(), octomap::OcTreeKey(max_val, max_val, max_val), 0, max_val, out);
  return out;
}

bool OccupancyMap::isOccupied(const Eigen::Vector3d& p) const {
  if (!reaches(p)) return false;
  const octomap::OcTreeNode* node = impl_->tree->search(p.x(), p.y(), p.z());
  return node && impl_->tree->isNodeOccupied(node);
}


}  // namespace irk::geometry
