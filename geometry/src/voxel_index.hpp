#pragma once
// The voxel index of a point-cloud obstacle (internal to geometry): the occupied voxel centres of
// an occupancy map grouped in cubic cells, the cells in blocks of 4x4x4 cells (obstacle frame),
// and the query of a link capsule against it, one nearest voxel per section of the capsule's axis.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "hull_distance.hpp"
#include "irk/geometry/occupancy_map.hpp"

namespace irk::geometry::detail {

/// Voxel centres grouped in cubic cells, cells grouped in blocks of 4×4×4 cells (in the obstacle
/// frame). A query bounds the blocks, then the cells of the near blocks, then visits the voxels of
/// the promising cells, nearest cells first.
struct VoxelIndex {
  struct Group {
    Eigen::Vector3d centre;
    int begin, end;      // cells of a block, or voxels of a cell
    double radius = 0;   // of a sphere about centre holding every voxel centre of the group
  };
  double cell = 0.08, resolution = 0.02;
  // The voxel centres by coordinate (float: half the memory traffic of the inner loop; separate
  // arrays: the distances of a cell's voxels are computed four at a time).
  std::vector<float> xs, ys, zs;
  int size() const { return static_cast<int>(xs.size()); }
  Eigen::Vector3f centre(int v) const { return {xs[v], ys[v], zs[v]}; }
  std::vector<Group> cells, blocks;
  std::vector<std::pair<double, int>> candidates, ordered;  // scratch for queries, sized at build
  std::vector<int> bands;
  /// Indexes the occupied leaves of `map` (and sizes the query scratch: queries do not allocate).
  void build(const OccupancyMap& map);
};

/// The nearest voxel of one section of a capsule's axis: the voxel centre, the witness point on the
/// link (the point of the axis nearest to it, or of the hull) and their distance (less the capsule
/// radius, and half a voxel), in the world.
struct SectionWitness {
  int section = 0;
  Eigen::Vector3d on_link_W, voxel_W;
  double distance = 0.0;
};

/// The sections of the capsule a–b (world) of radius r against the cloud at pose X within
/// `reach`: the axis is cut in `sections` (1..16) equal parts, each gets its nearest voxel; the
/// nearest section first, and a later section whose voxel lies within `thinning` of a kept one is
/// dropped. Writes up to `sections` entries into out and returns their number; adds the voxels it
/// measured to voxels_visited.
int querySections(VoxelIndex& index, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                  const Eigen::Isometry3d& X, double reach, int sections, double thinning, SectionWitness* out,
                  int& voxels_visited);

/// querySections for a convex hull inside the capsule a–b of radius r (which bounds the search):
/// each section's voxel is the one nearest the hull (link frame X_link), the witness point on the
/// hull's surface (or, inside, the nearest face's point).
int querySectionsHull(VoxelIndex& index, const HullDistance& hull, const Eigen::Isometry3d& X_link,
                      const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius, const Eigen::Isometry3d& X,
                      double reach, int sections, double thinning, SectionWitness* out, int& voxels_visited);

}  // namespace irk::geometry::detail
