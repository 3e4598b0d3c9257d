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

// A voxel while the tree is built: its centre and its place in the index's order (ties).
struct Item {
  Eigen::Vector3f centre;
  int rank;
};

// The voxels items[begin, end) under a new node (which it appends), split at the median of the
// bounding box's longest side until a leaf holds at most tree.leafSize().
int buildNode(VoxelTree& tree, std::vector<Item>& items, int begin, int end) {
  const int n = static_cast<int>(tree.nodes.size());
  tree.nodes.emplace_back();
  Eigen::Vector3f lo = items[static_cast<std::size_t>(begin)].centre, hi = lo;
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(items[static_cast<std::size_t>(i)].centre);
    hi = hi.cwiseMax(items[static_cast<std::size_t>(i)].centre);
  }
  VoxelTree::Node& node = tree.nodes[static_cast<std::size_t>(n)];
  node.centre = 0.5 * (lo.cast<double>() + hi.cast<double>());
  node.half = 0.5 * (hi.cast<double>() - lo.cast<double>());
  node.begin = begin;
  node.end = end;
  if (end - begin <= tree.leafSize()) return n;
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  // By the coordinate, then the index's order: the same tree for the same occupied set.
  std::nth_element(items.begin() + begin, items.begin() + middle, items.begin() + end, [axis](const Item& x, const Item& y) {
    return x.centre[axis] < y.centre[axis] || (x.centre[axis] == y.centre[axis] && x.rank < y.rank);
  });
  buildNode(tree, items, begin, middle);  // node n + 1
  const int right = buildNode(tree, items, middle, end);
  tree.nodes[static_cast<std::size_t>(n)].right = right;
  return n;
}

// The eight-child copy of the binary subtree at internal node n (appended to tree.wide, its
// index returned): the frontier of n's descendants, split at its largest internal node until it
// holds kWidth nodes or only leaves, each internal one copied in turn.
int buildWide(VoxelTree& tree, int n) {
  const int w = static_cast<int>(tree.wide.size());
  tree.wide.emplace_back();
  int frontier[VoxelTree::kWidth] = {n};
  int count = 1;
  auto voxels = [&](int m) { return tree.nodes[static_cast<std::size_t>(m)].end - tree.nodes[static_cast<std::size_t>(m)].begin; };
  while (count < VoxelTree::kWidth) {
    int split = -1;
    for (int j = 0; j < count; ++j) {
      if (tree.nodes[static_cast<std::size_t>(frontier[j])].right >= 0 && (split < 0 || voxels(frontier[j]) > voxels(frontier[split]))) split = j;
    }
    if (split < 0) break;
    const int m = frontier[split];
    frontier[split] = m + 1;  // the first child follows its parent
    frontier[count++] = tree.nodes[static_cast<std::size_t>(m)].right;
  }
  for (int j = 0; j < VoxelTree::kWidth; ++j) {
    int code = VoxelTree::kNone;
    Eigen::Vector3f c = Eigen::Vector3f::Zero(), e = Eigen::Vector3f::Zero();
    if (j < count) {
      const VoxelTree::Node& node = tree.nodes[static_cast<std::size_t>(frontier[j])];
      const Eigen::Vector3d centre = node.centre - tree.origin;
      c = centre.cast<float>();
      // Up by the centre's rounding and a float step of the side: the float box holds the double one.
      const Eigen::Vector3d slop = (centre - c.cast<double>()).cwiseAbs();
      e = ((node.half + slop) * (1.0 + 1e-6)).cast<float>().array() + 1e-7f;
      code = node.right >= 0 ? buildWide(tree, frontier[j]) : -1 - frontier[j];
    }
    VoxelTree::Wide& wide = tree.wide[static_cast<std::size_t>(w)];
    wide.cx[j] = c.x();
    wide.cy[j] = c.y();
    wide.cz[j] = c.z();
    wide.ex[j] = e.x();
    wide.ey[j] = e.y();
    wide.ez[j] = e.z();
    wide.child[j] = code;
  }
  return w;
}

}  // namespace

void VoxelTree::build(const OccupancyMap& map) {
  resolution = map.resolution();
  const std::vector<Eigen::Vector3d> raw = map.occupiedCentres();
  const auto keyed = canonicalKeys(raw, resolution);
  std::vector<Item> items(keyed.size());  // in the index's order
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    items[i] = {raw[static_cast<std::size_t>(keyed[i].second)].cast<float>(), static_cast<int>(i)};
  }
  nodes.clear();
  nodes.reserve(4 * items.size() / static_cast<std::size_t>(leafSize()) + 2);  // median splits: half full to full leaves
  if (!items.empty()) buildNode(*this, items, 0, static_cast<int>(items.size()));
  xs.resize(items.size());
  ys.resize(items.size());
  zs.resize(items.size());
  rank.resize(items.size());
  wide.clear();
  wide.reserve(nodes.size() / 4 + 1);
  origin = nodes.empty() ? Eigen::Vector3d::Zero() : nodes[0].centre;
  if (walk == Walk::kWide && !nodes.empty() && nodes[0].right >= 0) buildWide(*this, 0);
  // Each entry pushed at most once: a wide node's children, or (the binary walk) a node.
  heap.resize(std::max(VoxelTree::kWidth * wide.size() + 1, nodes.size()));
  for (std::size_t i = 0; i < items.size(); ++i) {
    xs[i] = items[i].centre.x();
    ys[i] = items[i].centre.y();
    zs[i] = items[i].centre.z();
    rank[i] = items[i].rank;
  }
}

namespace {

// One query's search: the axis in the kernel's terms, each section's best so far, the heap of
// subtrees by their lower bound, and the two walks that fill it (two children a node, or eight).
template <class Measure>
struct Search {
  using Bound = VoxelTree::Bound;
  const VoxelTree& tree;
  Eigen::Vector3d a, b, ab;
  double radius, half, reach, len2, inv_len2;
  int sections;
  const Measure& measure;
  SectionBest* best;
  int& voxels_visited;
  AxisFloats axis;
  float best_core2[16];
  int best_rank[16];
  Bound* heap;
  int size = 0;
  float core2_of[VoxelTree::kLeaf];
  int section_of[VoxelTree::kLeaf];

  Search(const VoxelTree& t, const Eigen::Vector3d& a_C, const Eigen::Vector3d& b_C, double r, double within, int n,
         const Measure& m, SectionBest* out, int& visited)
      : tree(t), a(a_C), b(b_C), ab(b_C - a_C), radius(r), half(0.5 * t.resolution), reach(within),
        len2(ab.squaredNorm()), inv_len2(len2 > 0 ? 1.0 / len2 : 0.0), sections(n), measure(m), best(out),
        voxels_visited(visited), axis(a_C, b_C - a_C, n), heap(t.heap.data()) {
    std::fill(best_core2, best_core2 + 16, std::numeric_limits<float>::infinity());
    std::fill(best_rank, best_rank + 16, std::numeric_limits<int>::max());
  }

  std::int16_t sectionOf(double x) const {
    return static_cast<std::int16_t>(std::clamp(static_cast<int>(std::clamp(x, -1.0, 17.0)), 0, sections - 1));
  }
  // The farthest best within reach of the sections in [s_lo, s_hi].
  double worstOf(int s_lo, int s_hi) const {
    double worst = -kInf;
    for (int s = s_lo; s <= s_hi; ++s) worst = std::max(worst, best[s].distance);
    return std::min(worst, reach);
  }
  // Whether no voxel under x can lie within reach or beat a section it projects onto.
  bool pruned(const Bound& x) const { return x.lower > worstOf(x.s_lo, x.s_hi) + kSlack; }

  // The heap, sifted by hand with the entry held in registers (std::push_heap's reading back of
  // an entry just written field by field stalled the store buffer).
  void push(const Bound& x) {
    int i = size++;
    while (i > 0) {
      const int parent = (i - 1) / 2;
      if (!(heap[parent].lower > x.lower)) break;
      heap[i] = heap[parent];
      i = parent;
    }
    heap[i] = x;
  }
  Bound pop() {
    const Bound top = heap[0], last = heap[--size];
    int i = 0;
    while (true) {
      int child = 2 * i + 1;
      if (child >= size) break;
      if (child + 1 < size && heap[child + 1].lower < heap[child].lower) ++child;
      if (!(heap[child].lower < last.lower)) break;
      heap[i] = heap[child];
      i = child;
    }
    if (size > 0) heap[i] = last;
    return top;
  }

  // A leaf's voxels against the sections' best: the kernel's squared core distance, then the
  // measure where it beats the section's (or ties it and comes first in the index's order).
  void visitLeaf(int n) {
    const VoxelTree::Node& node = tree.nodes[static_cast<std::size_t>(n)];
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

  // Best first: the entry of the least bound next, expanded by `expand` (its children pushed) or
  // visited (a leaf, −1 − its node), until the least bound is beyond every section.
  template <class Expand>
  void walk(const Expand& expand) {
    while (size > 0) {
      const Bound x = pop();
      if (x.lower > worstOf(0, sections - 1) + kSlack) break;
      if (pruned(x)) continue;
      if (x.child >= 0) {
        expand(x.child);
      } else {
        visitLeaf(-1 - x.child);
      }
    }
  }

  // The binary walk's bound of node n: the gap between the projections of its box (centre c,
  // half sides e) and of the axis on the direction from the axis point nearest to c toward c (a
  // box as flat as a patch of surface gives nearly its true distance), less the radii; and the
  // sections it projects onto (widened by a little, for the float kernel's rounding of u).
  Bound binaryBound(int n) const {
    const VoxelTree::Node& node = tree.nodes[static_cast<std::size_t>(n)];
    const Eigen::Vector3d &c = node.centre, &e = node.half;
    const double u_c = len2 > 0 ? (c - a).dot(ab) * inv_len2 : 0.0;
    const double du = len2 > 0 ? ab.cwiseAbs().dot(e) * inv_len2 + 1e-5 : 1.0;
    const Eigen::Vector3d d = c - (a + std::clamp(u_c, 0.0, 1.0) * ab);
    const double norm = d.norm();
    // In terms of d, divided once (d / |d| is the direction).
    const double gap = norm > 0.0 ? std::max(0.0, (d.dot(c) - d.cwiseAbs().dot(e) - std::max(d.dot(a), d.dot(b))) / norm) : 0.0;
    const int code = node.right >= 0 ? n : -1 - n;
    return Bound{static_cast<float>(gap - radius - half), code, sectionOf((u_c - du) * sections),
                 sectionOf((u_c + du) * sections)};
  }
  void binaryWalk() {
    push(binaryBound(0));
    walk([&](int n) {
      push(binaryBound(n + 1));  // the first child follows its parent
      push(binaryBound(tree.nodes[static_cast<std::size_t>(n)].right));
    });
  }

  // The same bounds of a wide node's eight boxes in one vectorised pass, in float about the axis's
  // end a (the boxes' coordinates less a: micrometres of rounding at metres, well within kSlack;
  // the sections widened by u's rounding too).
  void wideBounds(const VoxelTree::Wide& w, float* lower_of, float* u_lo_of, float* u_hi_of) const {
    using Eight = Eigen::Array<float, VoxelTree::kWidth, 1>;
    using EightMap = Eigen::Map<const Eight>;
    const Eigen::Vector3f a_f = (a - tree.origin).cast<float>(), ab_f = ab.cast<float>(), abs_ab = ab_f.cwiseAbs();
    const float inv_len2_f = static_cast<float>(inv_len2);
    const EightMap ex(w.ex), ey(w.ey), ez(w.ez);
    const Eight cx = EightMap(w.cx) - a_f.x(), cy = EightMap(w.cy) - a_f.y(), cz = EightMap(w.cz) - a_f.z();
    const Eight u_c = (cx * ab_f.x() + cy * ab_f.y() + cz * ab_f.z()) * inv_len2_f;
    const Eight u = u_c.max(0.0f).min(1.0f);
    const Eight dx = cx - u * ab_f.x(), dy = cy - u * ab_f.y(), dz = cz - u * ab_f.z();
    const Eight norm = (dx * dx + dy * dy + dz * dz).sqrt();
    const Eight along = (dx * ab_f.x() + dy * ab_f.y() + dz * ab_f.z()).max(0.0f);  // a is 0 here
    const Eight spread = dx.abs() * ex + dy.abs() * ey + dz.abs() * ez;
    const Eight gap = ((dx * cx + dy * cy + dz * cz - spread - along) / norm).max(0.0f);
    Eigen::Map<Eight>(lower_of, VoxelTree::kWidth) = (norm > 0.0f).select(gap, 0.0f) - static_cast<float>(radius + half);
    const Eight rounding = 1e-6f * (cx.abs() + cy.abs() + cz.abs()) * (abs_ab.sum() * inv_len2_f);
    const Eight du = len2 > 0 ? Eight((ex * abs_ab.x() + ey * abs_ab.y() + ez * abs_ab.z()) * inv_len2_f + rounding + 1e-5f)
                              : Eight::Constant(1.0f);
    Eigen::Map<Eight>(u_lo_of, VoxelTree::kWidth) = (u_c - du) * static_cast<float>(sections);
    Eigen::Map<Eight>(u_hi_of, VoxelTree::kWidth) = (u_c + du) * static_cast<float>(sections);
  }
  // A wide node's children that may hold a voxel within reach or beat a section they project onto.
  void pushWide(int w) {
    const VoxelTree::Wide& wide = tree.wide[static_cast<std::size_t>(w)];
    float lower_of[VoxelTree::kWidth], u_lo_of[VoxelTree::kWidth], u_hi_of[VoxelTree::kWidth];
    wideBounds(wide, lower_of, u_lo_of, u_hi_of);
    for (int j = 0; j < VoxelTree::kWidth; ++j) {
      if (wide.child[j] == VoxelTree::kNone) continue;
      const Bound x{lower_of[j], wide.child[j], sectionOf(u_lo_of[j]), sectionOf(u_hi_of[j])};
      if (!pruned(x)) push(x);
    }
  }
  void wideWalk() {
    pushWide(0);
    walk([&](int w) { pushWide(w); });
  }
};

}  // namespace

template <class Measure>
void nearestSections(const VoxelTree& tree, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                     double reach, int sections, const Measure& measure, SectionBest* best, int& voxels_visited) {
  if (tree.nodes.empty()) return;
  Search<Measure> search(tree, a, b, radius, reach, sections, measure, best, voxels_visited);
  // The wide copy, when the tree was built for it and its root is not a leaf.
  if (tree.wide.empty()) {
    search.binaryWalk();
  } else {
    search.wideWalk();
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
