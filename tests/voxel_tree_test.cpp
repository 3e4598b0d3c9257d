// The voxel tree of point-cloud obstacles: per section of a link part's axis, the voxel brute force
// over every voxel picks (the same float kernel, ties to the first voxel of the index's order), with
// the same witness points and distances as the voxel index, for capsules and convex hulls, on random
// and real clouds; empty clouds, one voxel, an axis through a voxel, voxels beyond the reach.

#include "voxel_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>

#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/point_cloud.hpp"
#include "irk/geometry/shapes.hpp"
#include "octomap_access.hpp"
#include "voxel_index.hpp"

namespace irk::geometry::detail {

std::vector<std::pair<std::array<int, 9>, int>> canonicalKeys(const std::vector<Eigen::Vector3d>& raw,
                                                               double resolution);

namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

OccupancyMap mapOf(const std::vector<Eigen::Vector3f>& points, double resolution = 0.02) {
  OccupancyMapOptions options;
  options.resolution = resolution;
  options.mode = InsertMode::kOccupiedOnly;
  OccupancyMap map(options);
  PointCloud cloud;
  cloud.points = points;
  map.insert(cloud);
  return map;
}

OccupancyMap randomMap(std::mt19937& rng, int points) {
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < points; ++i) p.emplace_back(u(rng), u(rng), 0.3f * u(rng));
  return mapOf(p);
}

// Brute force over every voxel in the index's order: per section, the voxel of the least float
// squared distance to the axis (the first of equals), measured as the structures measure it.
template <class Measure>
int bruteForce(const OccupancyMap& map, const Vector3d& a_W, const Vector3d& b_W, const Isometry3d& X, double reach,
               int sections, double thinning, const Measure& measure, SectionWitness* out) {
  const std::vector<Vector3d> raw = map.occupiedCentres();
  const Isometry3d Xinv = X.inverse();
  const Vector3d a = Xinv * a_W, ab = Xinv * b_W - a;
  const AxisFloats axis(a, ab, sections);
  SectionBest best[16];
  float best_core2[16];
  std::fill(best_core2, best_core2 + 16, std::numeric_limits<float>::infinity());
  for (const auto& key : canonicalKeys(raw, map.resolution())) {
    const Eigen::Vector3f c = raw[static_cast<std::size_t>(key.second)].cast<float>();
    float core2;
    int section;
    axisCore2(axis, &c.x(), &c.y(), &c.z(), 1, sections, &core2, &section);
    if (core2 < best_core2[section]) measure(c, core2, best[section], best_core2[section]);
  }
  return keepSections(best, sections, reach, thinning, X, out);
}

void expectSame(const SectionWitness* x, int nx, const SectionWitness* y, int ny, double tolerance,
                const std::string& what) {
  ASSERT_EQ(nx, ny) << what;
  for (int k = 0; k < nx; ++k) {
    EXPECT_EQ(x[k].section, y[k].section) << what << " witness " << k;
    EXPECT_NEAR(x[k].distance, y[k].distance, tolerance) << what << " witness " << k;
    EXPECT_LE((x[k].voxel_W - y[k].voxel_W).norm(), tolerance) << what << " witness " << k;
    EXPECT_LE((x[k].on_link_W - y[k].on_link_W).norm(), tolerance) << what << " witness " << k;
  }
}

Isometry3d randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(u(rng), Vector3d(u(rng), u(rng), 1.0).normalized()).toRotationMatrix();
  X.translation() = Vector3d(u(rng), u(rng), u(rng)) * 0.2;
  return X;
}

VoxelTree binaryTree(const OccupancyMap& map) {
  VoxelTree tree;
  tree.walk = VoxelTree::Walk::kBinary;
  tree.build(map);
  return tree;
}

// Capsules of every kind (long, short, a point) at random poses against `map`: the tree's witnesses
// (either walk) are brute force's and the index's, to the last bit.
void expectCapsulesAsBruteForce(const OccupancyMap& map, std::mt19937& rng, int trials, double spread,
                                const Vector3d& centre, int least_found) {
  VoxelTree tree;
  tree.build(map);
  const VoxelTree binary = binaryTree(map);
  VoxelIndex index;
  index.build(map);
  std::uniform_real_distribution<double> u(-spread, spread);
  const double half = 0.5 * map.resolution();
  int found = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Isometry3d X = trial % 2 ? randomPose(rng) : Isometry3d::Identity();
    const Vector3d a = centre + Vector3d(u(rng), u(rng), u(rng));
    const Vector3d b = trial % 7 == 0 ? a : Vector3d(a + 0.5 * Vector3d(u(rng), u(rng), u(rng)));
    const double radius = trial % 3 == 0 ? 0.0 : 0.04, reach = trial % 5 == 0 ? 0.05 : 0.4;
    for (const int sections : {1, 3, 16}) {
      SectionWitness t[16], i[16], f[16], w[16];
      int visited_tree = 0, visited_index = 0, visited_binary = 0;
      const int nt = querySections(tree, a, b, radius, X, reach, sections, 2 * map.resolution(), t, visited_tree);
      const int nw = querySections(binary, a, b, radius, X, reach, sections, 2 * map.resolution(), w, visited_binary);
      const int ni = querySections(index, a, b, radius, X, reach, sections, 2 * map.resolution(), i, visited_index);
      const Vector3d a_C = X.inverse() * a;
      const int nf = bruteForce(map, a, b, X, reach, sections, 2 * map.resolution(),
                                CapsuleMeasure(a_C, X.inverse() * b - a_C, radius, half), f);
      const std::string what = "trial " + std::to_string(trial) + ", " + std::to_string(sections) + " sections";
      expectSame(t, nt, f, nf, 0.0, what + " (brute force)");
      expectSame(t, nt, i, ni, 0.0, what + " (index)");
      expectSame(w, nw, f, nf, 0.0, what + " (binary walk)");
      EXPECT_LE(visited_tree, map.numOccupied());
      found += nt;
    }
  }
  EXPECT_GE(found, least_found);  // the comparison is not of empty answers
}

// Every leaf of the binary tree is a leaf of the eight-child copy once, and each float box of the
// copy holds every voxel centre below it (rounded outward: a box that cut off a voxel by a float
// step would hide it from the query).
void expectWideBoxesHoldTheirVoxels(const VoxelTree& tree) {
  ASSERT_FALSE(tree.wide.empty());
  std::vector<int> seen(tree.nodes.size(), 0);
  for (const VoxelTree::Wide& w : tree.wide) {
    for (int j = 0; j < VoxelTree::kWidth; ++j) {
      if (w.child[j] == VoxelTree::kNone) continue;
      // The voxels below: a leaf's run, or those of the wide node's first and last boxes' span.
      int begin = 0, end = 0;
      if (w.child[j] < 0) {
        const VoxelTree::Node& leaf = tree.nodes[static_cast<std::size_t>(-1 - w.child[j])];
        ++seen[static_cast<std::size_t>(-1 - w.child[j])];
        begin = leaf.begin;
        end = leaf.end;
      } else {
        begin = tree.size();
        std::vector<int> stack = {w.child[j]};
        while (!stack.empty()) {
          const VoxelTree::Wide& below = tree.wide[static_cast<std::size_t>(stack.back())];
          stack.pop_back();
          for (int c = 0; c < VoxelTree::kWidth; ++c) {
            if (below.child[c] == VoxelTree::kNone) continue;
            if (below.child[c] >= 0) {
              stack.push_back(below.child[c]);
              continue;
            }
            const VoxelTree::Node& leaf = tree.nodes[static_cast<std::size_t>(-1 - below.child[c])];
            begin = std::min(begin, leaf.begin);
            end = std::max(end, leaf.end);
          }
        }
      }
      for (int v = begin; v < end; ++v) {
        const Eigen::Vector3d p = tree.centre(v).cast<double>() - tree.origin;
        EXPECT_LE(std::abs(p.x() - w.cx[j]), w.ex[j]) << "voxel " << v;
        EXPECT_LE(std::abs(p.y() - w.cy[j]), w.ey[j]) << "voxel " << v;
        EXPECT_LE(std::abs(p.z() - w.cz[j]), w.ez[j]) << "voxel " << v;
      }
    }
  }
  for (std::size_t n = 0; n < tree.nodes.size(); ++n) EXPECT_EQ(seen[n], tree.nodes[n].right < 0 ? 1 : 0) << "node " << n;
}

TEST(VoxelTree, CapsulesGetBruteForcesWitnessesOnRandomClouds) {
  std::mt19937 rng(3);
  for (const int points : {1, 7, 400, 5000}) {
    expectCapsulesAsBruteForce(randomMap(rng, points), rng, 60, 0.6, Vector3d::Zero(), points < 100 ? 10 : 60);
  }
}

// A regular grid and axes along it: many voxels at exactly the same distance; the first in the
// index's order wins in every structure.
TEST(VoxelTree, TiesOnAGridGoToTheFirstVoxelOfTheIndexOrder) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) points.emplace_back(-0.29f + 0.02f * i, -0.29f + 0.02f * j, 0.01f);
  const OccupancyMap map = mapOf(points);
  VoxelTree tree;
  tree.build(map);
  const VoxelTree binary = binaryTree(map);
  VoxelIndex index;
  index.build(map);
  int trials = 0;
  for (const double y : {0.0, 0.02, -0.04}) {
    for (const double z : {0.05, 0.2}) {
      // Between two rows of voxel centres, parallel to the grid: two voxels at each distance.
      const Vector3d a(-0.2, y, z), b(0.2, y, z);
      for (const int sections : {1, 3, 4}) {
        SectionWitness t[16], i[16], f[16], w[16];
        int visited = 0;
        const int nt = querySections(tree, a, b, 0.01, Isometry3d::Identity(), 0.4, sections, 0.0, t, visited);
        const int nw = querySections(binary, a, b, 0.01, Isometry3d::Identity(), 0.4, sections, 0.0, w, visited);
        const int ni = querySections(index, a, b, 0.01, Isometry3d::Identity(), 0.4, sections, 0.0, i, visited);
        const int nf = bruteForce(map, a, b, Isometry3d::Identity(), 0.4, sections, 0.0,
                                  CapsuleMeasure(a, b - a, 0.01, 0.01), f);
        expectSame(t, nt, f, nf, 0.0, "grid tie");
        expectSame(t, nt, i, ni, 0.0, "grid tie (index)");
        expectSame(w, nw, f, nf, 0.0, "grid tie (binary walk)");
        ++trials;
      }
    }
  }
  EXPECT_EQ(trials, 18);
}

TEST(VoxelTree, AnEmptyCloudOneVoxelAnAxisThroughAVoxelAndVoxelsBeyondReach) {
  SectionWitness out[16];
  int visited = 0;
  // Empty: no witness, nothing measured.
  const OccupancyMap empty = mapOf({});
  VoxelTree tree;
  tree.build(empty);
  EXPECT_TRUE(tree.nodes.empty());
  EXPECT_EQ(querySections(tree, Vector3d::Zero(), Vector3d::UnitX(), 0.05, Isometry3d::Identity(), 0.4, 3, 0.04, out,
                          visited),
            0);
  EXPECT_EQ(visited, 0);
  // One voxel (centre 0.01 0.01 0.01): its distance, the witness on the axis.
  tree.build(mapOf({{0.01f, 0.01f, 0.01f}}));
  ASSERT_EQ(tree.size(), 1);
  int n = querySections(tree, Vector3d(-0.1, 0.01, 0.11), Vector3d(0.1, 0.01, 0.11), 0.02, Isometry3d::Identity(), 0.4,
                        3, 0.04, out, visited);
  ASSERT_EQ(n, 1);
  EXPECT_EQ(out[0].section, 1);
  EXPECT_NEAR(out[0].distance, 0.1 - 0.02 - 0.01, 1e-7);
  EXPECT_LT((out[0].on_link_W - Vector3d(0.01, 0.01, 0.11)).norm(), 1e-7);
  EXPECT_LT((out[0].voxel_W - Vector3d(0.01, 0.01, 0.01)).norm(), 1e-7);
  // The axis through the voxel's centre: inside by the capsule's radius and half a voxel.
  n = querySections(tree, Vector3d(0.01, 0.01, -0.1), Vector3d(0.01, 0.01, 0.1), 0.02, Isometry3d::Identity(), 0.4, 3,
                    0.04, out, visited);
  ASSERT_EQ(n, 1);
  EXPECT_NEAR(out[0].distance, -0.03, 1e-7);
  // Beyond the reach: nothing, however many sections.
  for (const int sections : {1, 3, 16}) {
    EXPECT_EQ(querySections(tree, Vector3d(0.5, 0, 0), Vector3d(0.7, 0, 0), 0.02, Isometry3d::Identity(), 0.4, sections,
                            0.04, out, visited),
              0);
  }
}

// A convex hull inside its capsule: the tree's section voxels and witness points on the hull are
// brute force's (the hull's exact distance; equidistant voxels may come in another order, so the
// distances are compared, and the points where the voxel is the same).
TEST(VoxelTree, ConvexHullsGetBruteForcesWitnesses) {
  std::mt19937 rng(5);
  const OccupancyMap map = randomMap(rng, 3000);
  VoxelTree tree;
  tree.build(map);
  const VoxelTree binary = binaryTree(map);
  VoxelIndex index;
  index.build(map);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int found = 0;
  for (int trial = 0; trial < 80; ++trial) {
    // A box of random sides along the capsule's axis (the link frame's z), the capsule about it.
    const Vector3d half_sides(0.02 + 0.05 * std::abs(u(rng)), 0.02 + 0.05 * std::abs(u(rng)), 0.05 + 0.1 * std::abs(u(rng)));
    std::vector<Vector3d> corners;
    for (int c = 0; c < 8; ++c) {
      corners.emplace_back(c & 1 ? half_sides.x() : -half_sides.x(), c & 2 ? half_sides.y() : -half_sides.y(),
                           c & 4 ? half_sides.z() : -half_sides.z());
    }
    const HullDistance hull(convexHull(corners));
    const Isometry3d X_link = randomPose(rng) * Eigen::Translation3d(u(rng), u(rng), 0.2 * u(rng));
    const Vector3d a = X_link * Vector3d(0, 0, -half_sides.z()), b = X_link * Vector3d(0, 0, half_sides.z());
    const double radius = half_sides.head<2>().norm() + 1e-9;
    const Isometry3d X = trial % 2 ? randomPose(rng) : Isometry3d::Identity();
    for (const int sections : {1, 3}) {
      SectionWitness t[16], i[16], f[16], w[16];
      int visited = 0;
      const int nt = querySectionsHull(tree, hull, X_link, a, b, radius, X, 0.4, sections, 0.04, t, visited);
      const int nw = querySectionsHull(binary, hull, X_link, a, b, radius, X, 0.4, sections, 0.04, w, visited);
      const int ni = querySectionsHull(index, hull, X_link, a, b, radius, X, 0.4, sections, 0.04, i, visited);
      const int nf = bruteForce(map, a, b, X, 0.4, sections, 0.04,
                                HullMeasure(hull, X_link.inverse() * X, radius, 0.5 * map.resolution()), f);
      ASSERT_EQ(nt, nf) << trial;
      ASSERT_EQ(nt, ni) << trial;
      ASSERT_EQ(nw, nf) << trial;
      for (int k = 0; k < nw; ++k) EXPECT_NEAR(w[k].distance, f[k].distance, 1e-9) << trial;
      for (int k = 0; k < nt; ++k) {
        EXPECT_NEAR(t[k].distance, f[k].distance, 1e-9) << trial;
        EXPECT_NEAR(t[k].distance, i[k].distance, 1e-9) << trial;
        if ((t[k].voxel_W - f[k].voxel_W).norm() < 1e-9) EXPECT_LT((t[k].on_link_W - f[k].on_link_W).norm(), 1e-9);
        // The witness on the hull: the voxel's distance to it is the reported one plus half a voxel.
        EXPECT_NEAR((t[k].on_link_W - t[k].voxel_W).norm(), std::abs(t[k].distance + 0.01), 1e-9) << trial;
      }
      found += nt;
    }
  }
  EXPECT_GT(found, 40);
}

// The shared folder's real capture (a floor, a laptop and a box at 2 cm): the same as brute force.
TEST(VoxelTree, CapsulesGetBruteForcesWitnessesOnARealCapture) {
  const char* env = std::getenv("IRK_SHARED_DIR");
  const std::string shared = env && *env ? env : IRK_SHARED_DIR_DEFAULT;
  const std::string path = shared + "/pointclouds/pcl_grabber_sequence/frame_20121214T142255.814212.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const PointCloud cloud = readPcd(path);
  OccupancyMapOptions options;
  options.resolution = 0.02;
  options.mode = InsertMode::kOccupiedOnly;
  options.max_range = 3.0;
  OccupancyMap map(options);
  map.insert(cloud);
  ASSERT_GT(map.numOccupied(), 3000u);
  std::mt19937 rng(7);
  expectCapsulesAsBruteForce(map, rng, 40, 0.4, Vector3d(0.0, 0.0, 1.1), 40);  // the camera frame: the scene ahead
}

// The finest voxels of octomap's own leaf iterator, in its order (what occupiedCentres read before
// its walk of the tree's nodes).
std::vector<Vector3d> iteratorCentres(const OccupancyMap& map) {
  const std::shared_ptr<const octomap::OcTree> tree = OccupancyMapAccess::tree(map);
  const double res = tree->getResolution();
  std::vector<Vector3d> out;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const octomap::point3d c = it.getCoordinate();
    const int n = static_cast<int>(std::lround(size / res));
    const double start = -0.5 * size + 0.5 * res;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) out.emplace_back(c.x() + start + i * res, c.y() + start + j * res, c.z() + start + k * res);
  }
  return out;
}

TEST(VoxelTree, TheMapsOccupiedVoxelsAreOctomapsLeavesInTheirOrder) {
  // A random map (no pruning) and the real OctoMap file (pruned leaves of up to 8³ voxels).
  std::mt19937 rng(3);
  std::vector<OccupancyMap> maps;
  maps.push_back(randomMap(rng, 3000));
  const char* env = std::getenv("IRK_SHARED_DIR");
  const std::string shared = env && *env ? env : IRK_SHARED_DIR_DEFAULT;
  const std::string path = shared + "/pointclouds/octomap_fr079/geb079.bt";
  if (std::filesystem::exists(path)) maps.push_back(OccupancyMap::load(path));
  for (const OccupancyMap& map : maps) {
    const std::vector<Vector3d> walked = map.occupiedCentres(), iterated = iteratorCentres(map);
    ASSERT_EQ(walked.size(), iterated.size());
    for (std::size_t i = 0; i < walked.size(); ++i) ASSERT_EQ(walked[i], iterated[i]) << "voxel " << i;
  }
  OccupancyMap empty(OccupancyMapOptions{});
  EXPECT_TRUE(empty.occupiedCentres().empty());
  if (maps.size() == 1) GTEST_SKIP() << "no " << path << ": checked on the random map only";
}

TEST(VoxelTree, TheIndexOrderIsTheSortOfTheNineKeys) {
  // canonicalKeys sorts a packed word when the blocks span fewer than 2^17 a side: the same order as
  // the nine numbers sorted, on random centres around the origin (negative keys), far from it, and
  // spread too wide for the word (its fallback); a voxel given twice keeps its order.
  const double res = 0.02;
  std::mt19937 rng(9);
  for (const double spread : {0.5, 3000.0, 200000.0}) {
    std::uniform_int_distribution<int> key(-static_cast<int>(spread / res), static_cast<int>(spread / res));
    std::vector<Vector3d> raw;
    for (int i = 0; i < 5000; ++i) raw.push_back((Vector3d(key(rng), key(rng), key(rng)).array() + 0.5) * res);
    raw.push_back(raw[17]);
    raw.push_back(raw[3]);
    std::vector<std::pair<std::array<int, 9>, int>> expected = canonicalKeys(raw, res);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(canonicalKeys(raw, res), expected) << "spread " << spread;
  }
}

// A large cloud: the tree holds every voxel once, in fewer than 4n / kLeaf nodes (median splits
// leave kLeaf / 2 to kLeaf voxels a leaf), in at most 40 bytes a voxel with its eight-child copy and
// the query's scratch, and answers as brute force.
TEST(VoxelTree, ALargeCloudKeepsItsMemoryBoundAndItsAnswers) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);  // a 2 m cube of 2 cm voxels, one in ten occupied
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 110000; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  const OccupancyMap map = mapOf(points);
  VoxelTree tree;
  tree.build(map);
  const int n = static_cast<int>(map.numOccupied());
  ASSERT_GT(n, 90000);
  EXPECT_EQ(tree.size(), n);
  EXPECT_LT(static_cast<int>(tree.nodes.size()), 4 * n / VoxelTree::kLeaf);
  const double bytes = static_cast<double>(tree.xs.size() + tree.ys.size() + tree.zs.size()) * sizeof(float) +
                       static_cast<double>(tree.rank.size()) * sizeof(int) +
                       static_cast<double>(tree.nodes.capacity()) * sizeof(VoxelTree::Node) +
                       static_cast<double>(tree.wide.capacity()) * sizeof(VoxelTree::Wide) +
                       static_cast<double>(tree.heap.size()) * sizeof(VoxelTree::Bound);
  EXPECT_LE(bytes, 40.0 * n);
  std::vector<int> seen(static_cast<std::size_t>(n), 0);
  for (int v = 0; v < n; ++v) ++seen[static_cast<std::size_t>(tree.rank[static_cast<std::size_t>(v)])];
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int k) { return k == 1; }));
  for (const VoxelTree::Node& node : tree.nodes) {
    EXPECT_LE(node.end - node.begin, node.right < 0 ? VoxelTree::kLeaf : n);
  }
  expectWideBoxesHoldTheirVoxels(tree);
  expectCapsulesAsBruteForce(map, rng, 4, 0.5, Vector3d::Zero(), 4);
}

// Far from the map's origin (500 m: a float's step is 30 µm there) and on a line of voxels (boxes
// flat in two directions): still brute force's voxels, to the bit.
TEST(VoxelTree, FarFromTheOriginAndOnALineTheAnswersAreBruteForces) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(-0.4f, 0.4f);
  std::vector<Eigen::Vector3f> far, line;
  for (int i = 0; i < 3000; ++i) far.emplace_back(500.0f + u(rng), -300.0f + u(rng), 200.0f + 0.2f * u(rng));
  for (int i = 0; i < 40; ++i) line.emplace_back(-0.39f + 0.02f * i, 0.01f, 0.01f);
  expectCapsulesAsBruteForce(mapOf(far), rng, 60, 0.5, Vector3d(500.0, -300.0, 200.0), 60);
  VoxelTree tree;
  tree.build(mapOf(far));
  expectWideBoxesHoldTheirVoxels(tree);
  expectCapsulesAsBruteForce(mapOf(line), rng, 60, 0.5, Vector3d::Zero(), 60);
}

}  // namespace
}  // namespace irk::geometry::detail
