#pragma once
// The voxel tree of a point-cloud obstacle (internal to geometry): a bounding-box hierarchy over
// the occupied voxel centres (obstacle frame), leaves of at most sixteen voxels stored as float
// coordinate arrays, and the section queries of a link part against it, nearest subtrees first,
// pruned by the query distance and by each section's nearest voxel so far. The query walks a
// shallow copy of the binary tree, eight children a node, whose boxes are bounded together
// (coordinate arrays: one vectorised pass); the binary tree's leaves are its leaves.
//
// It answers what the voxel index (voxel_index.hpp) answers, voxel for voxel: the same voxel model
// (balls of half a voxel about the centres), the same float kernel choosing a section's voxel and
// the same order between equidistant voxels (the index's); only fewer voxels are measured.
//
// A link shape of several parts queries it part by part: each part is a capsule bounding it (a
// sphere: a capsule of zero length) and a measure (CapsuleMeasure, HullMeasure in
// voxel_sections.hpp, or one of the same signature) through querySectionsWith.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "hull_distance.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "voxel_index.hpp"
#include "voxel_sections.hpp"

namespace irk::geometry::detail {

struct VoxelTree {
  static constexpr int kLeaf = 32;   // voxels of a leaf at most (the wide walk's leaves)
  static constexpr int kBinaryLeaf = 16;  // the binary walk's (as before the wide walk)
  struct Node {
    Eigen::Vector3d centre, half;  // the box of the voxel centres below: its centre, its half sides
    int begin = 0, end = 0;  // the voxels below, a run of xs/ys/zs
    int right = -1;       // the second child (the first is the next node); -1: a leaf
  };
  /// Eight children's boxes as float coordinate arrays (centres less `origin`, half sides rounded
  /// up to hold the box whatever the centre's rounding), and what each is: a wide node (≥ 0), a
  /// leaf (−1 − its index in nodes) or no child (kNone).
  static constexpr int kWidth = 8;
  static constexpr int kNone = std::numeric_limits<int>::min();
  struct Wide {
    float cx[kWidth], cy[kWidth], cz[kWidth], ex[kWidth], ey[kWidth], ez[kWidth];
    int child[kWidth];
  };
  /// A subtree's lower bound in a query (float: the heap's entries in 12 bytes), what it is (a
  /// wide node or, on the binary walk, a node ≥ 0; a leaf: −1 − its node) and the sections it
  /// projects onto.
  struct Bound {
    float lower;
    int child;
    std::int16_t s_lo, s_hi;
  };
  double resolution = 0.02;
  std::vector<float> xs, ys, zs;  // voxel centres in tree order (each leaf's a run)
  std::vector<int> rank;           // each voxel's place in the voxel index's order (ties)
  std::vector<Node> nodes;         // nodes[0]: the root (none for an empty cloud)
  std::vector<Wide> wide;          // wide[0]: the root's eight-child copy (none when the root is a leaf)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // of the wide boxes' centres: the root box's
  /// How queries walk it: eight children a node (the fast path), or two (the walk before it, kept
  /// as the reference the benchmarks and tests measure it against). The same answers.
  enum class Walk { kWide, kBinary };
  Walk walk = Walk::kWide;  // set before build()
  /// The voxels of a leaf at most: kLeaf, or kBinaryLeaf for the binary walk.
  int leafSize() const { return walk == Walk::kWide ? kLeaf : kBinaryLeaf; }
  /// The queries' scratch, sized at build (a node at most once): not for concurrent queries.
  mutable std::vector<Bound> heap;
  int size() const { return static_cast<int>(xs.size()); }
  Eigen::Vector3f centre(int v) const { return {xs[v], ys[v], zs[v]}; }
  /// Indexes the occupied leaves of `map`: O(n log n); at most 40 bytes a voxel with the scratch.
  void build(const OccupancyMap& map);
};

/// A part bounded by the capsule a–b (cloud frame C) of `radius` against the tree within `reach`:
/// per section of the axis (1..16), the voxel the part's `measure` finds nearest (SectionBest,
/// cloud frame) among the voxels whose nearest axis point lies in that section. Adds the voxels it
/// measured to voxels_visited. Allocates nothing. Instantiated in voxel_tree.cpp for the measures of
/// voxel_sections.hpp (a new part's measure: one more instantiation there).
template <class Measure>
void nearestSections(const VoxelTree& tree, const Eigen::Vector3d& a_C, const Eigen::Vector3d& b_C, double radius,
                     double reach, int sections, const Measure& measure, SectionBest* best, int& voxels_visited);

/// querySections (voxel_index.hpp) on the tree: the same witnesses.
int querySections(const VoxelTree& tree, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                  const Eigen::Isometry3d& X, double reach, int sections, double thinning, SectionWitness* out,
                  int& voxels_visited);

/// querySectionsHull (voxel_index.hpp) on the tree: the same witnesses (of two voxels at the same
/// distance to the hull, the one measured first, as there).
int querySectionsHull(const VoxelTree& tree, const HullDistance& hull, const Eigen::Isometry3d& X_link,
                      const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius, const Eigen::Isometry3d& X,
                      double reach, int sections, double thinning, SectionWitness* out, int& voxels_visited);

}  // namespace irk::geometry::detail
