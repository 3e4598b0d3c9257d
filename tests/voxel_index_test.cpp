// The voxel index of point-cloud obstacles: its grouping holds every occupied voxel once, and its
// section query finds the voxel nearest to a capsule's axis, as brute force over every voxel does.

#include "voxel_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/point_cloud.hpp"

namespace irk::geometry::detail {
namespace {

using Eigen::Vector3d;

OccupancyMap randomMap(std::mt19937& rng, int points, double resolution) {
  OccupancyMapOptions options;
  options.resolution = resolution;
  options.mode = InsertMode::kOccupiedOnly;
  OccupancyMap map(options);
  PointCloud cloud;
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int i = 0; i < points; ++i) cloud.points.emplace_back(u(rng), u(rng), 0.3f * u(rng));
  map.insert(cloud);
  return map;
}

double segmentDistance(const Vector3d& a, const Vector3d& b, const Vector3d& p) {
  const Vector3d ab = b - a;
  const double u = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

TEST(VoxelIndex, HoldsEveryOccupiedVoxelOnceInCellsThatBoundThem) {
  std::mt19937 rng(1);
  const OccupancyMap map = randomMap(rng, 3000, 0.02);
  VoxelIndex index;
  index.build(map);
  ASSERT_EQ(index.xs.size(), map.numOccupied());
  std::vector<Vector3d> expected = map.occupiedCentres(), got;
  for (int v = 0; v < index.size(); ++v) got.push_back(index.centre(v).cast<double>());
  auto order = [](const Vector3d& x, const Vector3d& y) {
    return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
  };
  std::sort(expected.begin(), expected.end(), order);
  std::sort(got.begin(), got.end(), order);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_LT((got[i] - expected[i]).norm(), 1e-6);
  // Cells partition the voxels; blocks partition the cells; every voxel within its cell's radius.
  int voxels = 0, cells = 0;
  for (const auto& block : index.blocks) {
    cells += block.end - block.begin;
    for (int j = block.begin; j < block.end; ++j) {
      const auto& cell = index.cells[static_cast<std::size_t>(j)];
      voxels += cell.end - cell.begin;
      for (int v = cell.begin; v < cell.end; ++v) {
        EXPECT_LE((index.centre(v).cast<double>() - cell.centre).norm(), cell.radius + 1e-9);
      }
    }
  }
  EXPECT_EQ(cells, static_cast<int>(index.cells.size()));
  EXPECT_EQ(voxels, index.size());
}

TEST(VoxelIndex, TheNearestSectionIsTheBruteForceNearestVoxelAndKeptVoxelsAreThinned) {
  std::mt19937 rng(2);
  const double resolution = 0.02;
  const OccupancyMap map = randomMap(rng, 400, resolution);
  const std::vector<Vector3d> voxels = map.occupiedCentres();
  VoxelIndex index;
  index.build(map);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int trial = 0; trial < 200; ++trial) {
    // The cloud placed by a pose; the capsule in the world.
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(u(rng), Vector3d(u(rng), u(rng), 1.0).normalized()).toRotationMatrix();
    X.translation() = Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    const Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const double radius = 0.03, reach = 0.4, thinning = 2 * resolution;
    double brute = 1e300;
    for (const Vector3d& v : voxels) brute = std::min(brute, segmentDistance(a, b, X * v) - radius - 0.5 * resolution);
    for (const int sections : {1, 3}) {
      SectionWitness out[16];
      int visited = 0;
      const int n = querySections(index, a, b, radius, X, reach, sections, thinning, out, visited);
      if (brute > reach + 1e-6) {
        EXPECT_EQ(n, 0) << trial;
        continue;
      }
      if (brute > reach - 1e-6) continue;  // at the edge of the reach, either way
      ASSERT_GE(n, 1) << trial;
      EXPECT_NEAR(out[0].distance, brute, 1e-6) << trial << " sections " << sections;
      EXPECT_NEAR(segmentDistance(a, b, out[0].voxel_W) - radius - 0.5 * resolution, out[0].distance, 1e-6);
      for (int s = 1; s < n; ++s) {
        EXPECT_GE(out[s].distance, out[0].distance);
        EXPECT_LE(out[s].distance, reach);
        for (int k = 0; k < s; ++k) EXPECT_GE((out[s].voxel_W - out[k].voxel_W).norm(), thinning - 1e-9);
      }
      EXPECT_GT(visited, 0);
    }
  }
}

// Of voxels at the same distance, a section takes the first in the index's order, whatever the
// order the cells are visited in. Two voxels mirror each other across the axis (the same squared
// distance to the last bit) in two cells; the cell of the later one also holds a voxel right under
// the axis (in the next section), so it is visited first.
TEST(VoxelIndex, TiesGoToTheFirstVoxelInTheIndexWhateverTheOrderOfCells) {
  OccupancyMapOptions options;
  options.resolution = 0.02;
  options.mode = InsertMode::kOccupiedOnly;
  OccupancyMap map(options);
  PointCloud cloud;
  cloud.points = {{-0.13f, -0.05f, 0.01f}, {-0.13f, 0.05f, 0.01f}, {-0.11f, 0.01f, 0.01f}};
  map.insert(cloud);
  VoxelIndex index;
  index.build(map);
  ASSERT_EQ(index.xs.size(), 3u);
  const Vector3d a(-0.25, 0.0, 0.2), b(0.27, 0.0, 0.2);
  SectionWitness out[16];
  int visited = 0;
  const int n = querySections(index, a, b, 0.0, Eigen::Isometry3d::Identity(), 0.3, 4, 0.0, out, visited);
  ASSERT_EQ(n, 2);
  // The voxel of section 0 is the first of the mirrored pair in the index.
  int first = -1;
  for (int v = 0; v < 3 && first < 0; ++v) {
    if (std::abs(index.centre(v).x() + 0.13f) < 1e-6f) first = v;
  }
  ASSERT_GE(first, 0);
  EXPECT_LT(index.centre(first).y(), 0.0f);  // its cell sorts before the other's
  for (int k = 0; k < n; ++k) {
    if (out[k].section != 0) continue;
    EXPECT_LT((out[k].voxel_W - index.centre(first).cast<double>()).norm(), 1e-9)
        << "took " << out[k].voxel_W.transpose();
  }
}

}  // namespace
}  // namespace irk::geometry::detail
