#include "voxel_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace irk::geometry::detail {

// voxel_index.cpp: the index's (block, cell, voxel) keys of `raw`, sorted (its order of voxels).
std::vector<std::pair<std::array<int, 9>, int>> canonicalKeys(const std::vector<Eigen::Vector3d>& raw,
                                                               double resolution);

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Node bounds are computed in double, voxels chosen by the float kernel: a node is pruned only when
// it is this much (m) beyond the bound, so that float rounding never hides the kernel's choice.
constexpr double kSlack = 1e-4;

// The voxels order[begin, end) under a new node (which it appends), split at the median of the
// bounding box's longest side until a leaf holds at most kLeaf.
int buildNode(VoxelTree& tree, const std::vector<Eigen::Vector3f>& centres, std::vector<int>& order, int begin,
              int end) {
  const int n = static_cast<int>(tree.nodes.size());
  tree.nodes.emplace_back();
  Eigen::Vector3f lo = centres[order[begin]], hi = lo;
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(centres[order[i]]);
    hi = hi.cwiseMax(centres[order[i]]);
  }
  VoxelTree::Node& node = tree.nodes[static_cast<std::size_t>(n)];
  node.centre = 0.5 * (lo.cast<double>() + hi.cast<double>());
  node.half = 0.5 * (hi.cast<double>() - lo.cast<double>());
  node.begin = begin;
  node.end = end;
  if (end - begin <= VoxelTree::kLeaf) return n;
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  // By the coordinate, then the index's order: the same tree for the same occupied set.
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end, [&](int x, int y) {
    return centres[x][axis] < centres[y][axis] || (centres[x][axis] == centres[y][axis] && x < y);
  });
  buildNode(tree, centres, order, begin, middle);  // node n + 1
  const int right = buildNode(tree, centres, order, middle, end);
  tree.nodes[static_cast<std::size_t>(n)].right = right;
  return n;
}

}  // namespace

void VoxelTree::build(const OccupancyMap& map) {
  resolution = map.resolution();
  const std::vector<Eigen::Vector3d> raw = map.occupiedCentres();
  const auto keyed = canonicalKeys(raw, resolution);
  std::vector<Eigen::Vector3f> centres(keyed.size());  // in the index's order
  for (std::size_t i = 0; i < keyed.size(); ++i) centres[i] = raw[static_cast<std::size_t>(keyed[i].second)].cast<float>();
  std::vector<int> order(centres.size());
  std::iota(order.begin(), order.end(), 0);
  nodes.clear();
  nodes.reserve(4 * centres.size() / kLeaf + 2);  // median splits leave kLeaf / 2 to kLeaf voxels a leaf
  if (!centres.empty()) buildNode(*this, centres, order, 0, static_cast<int>(centres.size()));
  xs.resize(order.size());
  ys.resize(order.size());
  zs.resize(order.size());
  rank.resize(order.size());
  heap.resize(nodes.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Eigen::Vector3f& c = centres[static_cast<std::size_t>(order[i])];
    xs[i] = c.x();
    ys[i] = c.y();
    zs[i] = c.z();
    rank[i] = order[i];
  }
}

template <class Measure>
void nearestSections(const VoxelTree& tree, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                     double reach, int sections, const Measure& measure, SectionBest* best, int& voxels_visited) {
  if (tree.nodes.empty()) return;
  const double half = 0.5 * tree.resolution;
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double inv_len2 = len2 > 0 ? 1.0 / len2 : 0.0;
  const AxisFloats axis(a, ab, sections);
  float best_core2[16];
  int best_rank[16];
  std::fill(best_core2, best_core2 + 16, std::numeric_limits<float>::infinity());
  std::fill(best_rank, best_rank + 16, std::numeric_limits<int>::max());
  // A lower bound of the distance from the axis to a node's box (centre c, half sides e): the gap
  // between their projections on the direction from the axis point nearest to c toward c (a box as
  // flat as a patch of surface gives nearly its true distance).
  auto gap = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& e, double u_c) {
    const Eigen::Vector3d d = c - (a + std::clamp(u_c, 0.0, 1.0) * ab);
    const double norm = d.norm();
    if (!(norm > 0.0)) return 0.0;
    // In terms of d, divided once (d / |d| is the direction).
    const double along = std::max(d.dot(a), d.dot(b));
    return std::max(0.0, (d.dot(c) - d.cwiseAbs().dot(e) - along) / norm);
  };
  // A node's lower bound (its box's distance to the capsule) and the sections it projects onto
  // (widened by a little, for the float kernel's rounding of u).
  using Bound = VoxelTree::Bound;
  auto bound = [&](int n) {
    const VoxelTree::Node& node = tree.nodes[static_cast<std::size_t>(n)];
    const double u_c = len2 > 0 ? (node.centre - a).dot(ab) * inv_len2 : 0.0;
    const double du = len2 > 0 ? ab.cwiseAbs().dot(node.half) * inv_len2 + 1e-5 : 1.0;
    return Bound{n, gap(node.centre, node.half, u_c) - radius - half,
                 std::clamp(static_cast<int>((u_c - du) * sections), 0, sections - 1),
                 std::clamp(static_cast<int>((u_c + du) * sections), 0, sections - 1)};
  };
  // Whether no voxel under the node can beat a section it projects onto, or lie within reach.
  auto pruned = [&](const Bound& x) {
    double worst = -kInf;
    for (int s = x.s_lo; s <= x.s_hi; ++s) worst = std::max(worst, best[s].distance);
    return x.lower > std::min(worst, reach) + kSlack;
  };
  // Best first: the node of the least bound next (a binary heap, at most one entry a node).
  Bound* heap = tree.heap.data();
  int size = 0;
  auto later = [](const Bound& x, const Bound& y) { return x.lower > y.lower; };
  auto push = [&](const Bound& x) {
    heap[size++] = x;
    std::push_heap(heap, heap + size, later);
  };
  push(bound(0));
  float core2_of[VoxelTree::kLeaf];
  int section_of[VoxelTree::kLeaf];
  while (size > 0) {
    std::pop_heap(heap, heap + size, later);
    const Bound x = heap[--size];
    double worst = -kInf;  // once the least bound is beyond every section, so is every other
    for (int s = 0; s < sections; ++s) worst = std::max(worst, best[s].distance);
    if (x.lower > std::min(worst, reach) + kSlack) break;
    if (pruned(x)) continue;
    const VoxelTree::Node& node = tree.nodes[static_cast<std::size_t>(x.node)];
    if (node.right >= 0) {
      push(bound(x.node + 1));
      push(bound(node.right));
      continue;
    }
    const int begin = node.begin, length = node.end - begin;
    voxels_visited += length;
    axisCore2(axis, tree.xs.data() + begin, tree.ys.data() + begin, tree.zs.data() + begin, length, sections, core2_of,
              section_of);
    for (int v = 0; v < length; ++v) {
      const int s = section_of[v], rank = tree.rank[static_cast<std::size_t>(begin + v)];
      if (core2_of[v] < best_core2[s] || (core2_of[v] == best_core2[s] && rank < best_rank[s])) {
        measure(tree.centre(begin + v), core2_of[v], best[s], best_core2[s]);
        best_rank[s] = rank;
      }
    }
  }
}

template void nearestSections(const VoxelTree&, const Eigen::Vector3d&, const Eigen::Vector3d&, double, double, int,
                              const CapsuleMeasure&, SectionBest*, int&);
template void nearestSections(const VoxelTree&, const Eigen::Vector3d&, const Eigen::Vector3d&, double, double, int,
                              const HullMeasure&, SectionBest*, int&);

int querySections(const VoxelTree& tree, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                  const Eigen::Isometry3d& X, double reach, int sections, double thinning, SectionWitness* out,
                  int& voxels_visited) {
  const Eigen::Isometry3d Xinv = X.inverse();
  const Eigen::Vector3d a = Xinv * a_W, b = Xinv * b_W;
  SectionBest best[16];
  nearestSections(tree, a, b, radius, reach, sections, CapsuleMeasure(a, b - a, radius, 0.5 * tree.resolution), best,
                  voxels_visited);
  return keepSections(best, sections, reach, thinning, X, out);
}

int querySectionsHull(const VoxelTree& tree, const HullDistance& hull, const Eigen::Isometry3d& X_link,
                      const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius, const Eigen::Isometry3d& X,
                      double reach, int sections, double thinning, SectionWitness* out, int& voxels_visited) {
  const Eigen::Isometry3d Xinv = X.inverse();
  const Eigen::Vector3d a = Xinv * a_W, b = Xinv * b_W;
  SectionBest best[16];
  nearestSections(tree, a, b, radius, reach, sections, HullMeasure(hull, X_link.inverse() * X, radius, 0.5 * tree.resolution),
                  best, voxels_visited);
  return keepSections(best, sections, reach, thinning, X, out);
}

}  // namespace irk::geometry::detail
