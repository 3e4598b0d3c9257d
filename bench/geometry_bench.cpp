// Proximity of the project's 7-joint arm (link capsules): against 8 primitive obstacles, and against
// a 10k-voxel cloud through FCL's octree query and through the voxel index, side by side; and the
// octree update from a 640×480 frame.
//
//   build/bench/geometry_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "irk/geometry/proximity.hpp"

namespace {

using namespace irk;
using namespace irk::geometry;

RobotModel loadModel() {
  ModelOptions options;
  options.tip_link = "irk7_tool0";
  return RobotModel::fromUrdfFile(std::string(IRK_PROJECT_DIR) + "/robots/irk7/irk7.urdf", options);
}

Eigen::VectorXd sampleQ() {
  Eigen::VectorXd q(7);
  q << 0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1;
  return q;
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << x, y, z;
  return X;
}

// Eight obstacles around the arm: spheres, capsules and boxes (cylinders through FCL too).
std::vector<Obstacle> eightPrimitives() {
  return {Obstacle::sphere("s1", 0.08, Motion::fixed(at(-0.3, 0.0, 0.6))),
          Obstacle::sphere("s2", 0.05, Motion::constantVelocity(at(-0.6, -0.4, 0.4), {0.1, 0, 0}, {0, 0, 0})),
          Obstacle::sphere("s3", 0.1, Motion::fixed(at(0.2, 0.4, 0.9))),
          Obstacle::capsule("c1", 0.04, 0.3, Motion::fixed(at(-0.5, 0.2, 0.5))),
          Obstacle::capsule("c2", 0.03, 0.5, Motion::fixed(at(0.3, -0.3, 0.3))),
          Obstacle::capsule("c3", 0.05, 0.2, Motion::fixed(at(-0.2, -0.5, 0.8))),
          Obstacle::box("b1", {0.6, 0.6, 0.02}, Motion::fixed(at(-0.3, 0.0, 0.05))),
          Obstacle::box("b2", {0.1, 0.4, 0.3}, Motion::fixed(at(-0.8, 0.0, 0.5)))};
}

// A 10k-voxel cloud: a wall and a table top near the arm.
std::shared_ptr<OccupancyMap> tenThousandVoxels() {
  PointCloud cloud;
  for (int i = 0; i < 70; ++i)
    for (int j = 0; j < 70; ++j) cloud.points.emplace_back(-0.9f, -0.69f + 0.02f * i, 0.11f + 0.02f * j);
  for (int i = 0; i < 70; ++i)
    for (int j = 0; j < 73; ++j) cloud.points.emplace_back(-0.87f + 0.02f * j, -0.69f + 0.02f * i, 0.31f);
  OccupancyMapOptions o;
  o.resolution = 0.02;
  o.mode = InsertMode::kOccupiedOnly;
  auto map = std::make_shared<OccupancyMap>(o);
  map->insert(cloud);
  return map;
}

void runProximity(benchmark::State& state, std::vector<Obstacle> obstacles, CloudQuery query) {
  const RobotModel model = loadModel();
  ProximityOptions options;
  options.query_distance = 0.4;
  options.self_collision = false;
  options.cloud_query = query;
  Proximity proximity(model, std::move(obstacles), options);
  KinematicsData data(model);
  forwardKinematics(model, data, sampleQ());
  std::vector<Witness> out;
  out.reserve(256);
  double t = 0;
  for (auto _ : state) {
    out.clear();
    proximity.compute(data, t, out);
    t += 1e-3;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["witnesses"] = static_cast<double>(out.size());
  state.counters["links"] = static_cast<double>(proximity.capsules().size());
  state.counters["voxels_visited"] = proximity.stats().voxels_visited;
}

void BM_EightPrimitives(benchmark::State& state) { runProximity(state, eightPrimitives(), CloudQuery::kVoxelIndex); }

void BM_Cloud10k_VoxelIndex(benchmark::State& state) {
  auto map = tenThousandVoxels();
  state.counters["voxels"] = static_cast<double>(map->numOccupied());
  runProximity(state, {Obstacle::fromCloud("cloud", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               CloudQuery::kVoxelIndex);
}

void BM_Cloud10k_FclOctree(benchmark::State& state) {
  auto map = tenThousandVoxels();
  state.counters["voxels"] = static_cast<double>(map->numOccupied());
  runProximity(state, {Obstacle::fromCloud("cloud", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               CloudQuery::kFclOctree);
}

// A new 640×480 frame into the map (ray casting) and the voxel index rebuilt for it.
void BM_FrameUpdate640x480(benchmark::State& state) {
  const char* env = std::getenv("IRK_SHARED_DIR");
  const std::string shared = env && *env ? env : IRK_SHARED_DIR_DEFAULT;
  const std::string path = shared + "/pointclouds/pcl_grabber_sequence/frame_20121214T142255.814212.pcd";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path).c_str());
    return;
  }
  const PointCloud cloud = readPcd(path);
  const RobotModel model = loadModel();
  ProximityOptions options;
  options.self_collision = false;
  OccupancyMapOptions mo;
  mo.resolution = 0.02;
  mo.max_range = 3.0;
  mo.mode = static_cast<InsertMode>(state.range(0));
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  X_WC.translation() << 1.9, 0.0, 0.5;
  Proximity proximity(model, {Obstacle::fromCloud("scene", std::make_shared<OccupancyMap>(mo), Motion::fixed(Eigen::Isometry3d::Identity()))}, options);
  for (auto _ : state) {
    auto map = std::make_shared<OccupancyMap>(mo);
    map->insert(cloud, X_WC);
    proximity.setCloud(0, map);
  }
  state.counters["points"] = static_cast<double>(cloud.points.size());
  state.SetLabel(state.range(0) == 0 ? "ray casting" : "occupied only");
}

BENCHMARK(BM_EightPrimitives);
BENCHMARK(BM_Cloud10k_VoxelIndex);
BENCHMARK(BM_Cloud10k_FclOctree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameUpdate640x480)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
