// Proximity of the project's 7-joint arm (link capsules): against 8 primitive obstacles, and against
// a 10k-voxel cloud through FCL's octree query and through the voxel index, side by side; and the
// octree update from a 640×480 frame.
//
//   build/bench/geometry_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "scenes.hpp"
#include "irk/geometry/proximity.hpp"

namespace {

using namespace irk;
using namespace irk::geometry;

RobotModel loadModel() {
  ModelOptions options;
  options.tip_link = "irk7_tool0";
  return RobotModel::fromUrdfFile(std::string(IRK_PROJECT_DIR) + "/robots/irk7/irk7.urdf", options);
}

Eigen::VectorXd sampleQ() { return irk::reference::irk7SampleQ(); }

void runProximity(benchmark::State& state, std::vector<Obstacle> obstacles, CloudQuery query,
                  LinkGeometry link_geometry = LinkGeometry::kCapsule) {
  const RobotModel model = loadModel();
  ProximityOptions options;
  options.link_geometry = link_geometry;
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

void BM_EightPrimitives(benchmark::State& state) { runProximity(state, irk::reference::benchPrimitives(), CloudQuery::kVoxelIndex); }

void BM_Cloud10k_VoxelIndex(benchmark::State& state) {
  auto map = irk::reference::benchCloud(0.31f);  // the table top at the elbow: a harder scene
  state.counters["voxels"] = static_cast<double>(map->numOccupied());
  runProximity(state, {Obstacle::fromCloud("cloud", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               CloudQuery::kVoxelIndex);
}

void BM_Cloud10k_FclOctree(benchmark::State& state) {
  auto map = irk::reference::benchCloud(0.31f);  // the table top at the elbow: a harder scene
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

// The same two scenes with each kind of link shape (Arg: 0 capsule, 1 capsules, 2 convex, 3 mesh).
LinkGeometry kindOf(std::int64_t arg) {
  return arg == 0 ? LinkGeometry::kCapsule : arg == 1 ? LinkGeometry::kCapsules : arg == 2 ? LinkGeometry::kConvex : LinkGeometry::kExactMeshes;
}
void BM_LinkShapes_EightPrimitives(benchmark::State& state) {
  state.SetLabel(to_string(kindOf(state.range(0))));
  runProximity(state, irk::reference::benchPrimitives(), CloudQuery::kVoxelIndex, kindOf(state.range(0)));
}
void BM_LinkShapes_Cloud10k(benchmark::State& state) {
  state.SetLabel(to_string(kindOf(state.range(0))));
  auto map = irk::reference::benchCloud(0.31f);
  runProximity(state, {Obstacle::fromCloud("cloud", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               CloudQuery::kVoxelIndex, kindOf(state.range(0)));
}

BENCHMARK(BM_EightPrimitives);
BENCHMARK(BM_LinkShapes_EightPrimitives)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
// The mesh kind measures clouds through FCL's octree (milliseconds): 0-2 only here.
BENCHMARK(BM_LinkShapes_Cloud10k)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cloud10k_VoxelIndex);
BENCHMARK(BM_Cloud10k_FclOctree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameUpdate640x480)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
