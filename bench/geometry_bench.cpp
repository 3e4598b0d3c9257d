// Proximity of the project's 7-joint arm (link capsules): against 8 primitive obstacles, and against
// a 10k-voxel cloud through FCL's octree query and through the voxel index, side by side; and the
// octree update from a 640×480 frame.
//
//   build/bench/geometry_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <octomap/octomap.h>

#include <cstdlib>
#include <filesystem>

#include "irk/geometry/proximity.hpp"
#include "scenes.hpp"
#include "voxel_index.hpp"
#include "voxel_tree.hpp"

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

void BM_Cloud10k_VoxelTree(benchmark::State& state) {
  auto map = irk::reference::benchCloud(0.31f);  // the table top at the elbow: a harder scene
  state.counters["voxels"] = static_cast<double>(map->numOccupied());
  runProximity(state, {Obstacle::fromCloud("cloud", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               CloudQuery::kVoxelTree);
}

void BM_Cloud10k_FclOctree(benchmark::State& state) {
  auto map = irk::reference::benchCloud(0.31f);  // the table top at the elbow: a harder scene
  state.counters["voxels"] = static_cast<double>(map->numOccupied());
  runProximity(state, {Obstacle::fromCloud("cloud", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               CloudQuery::kFclOctree);
}

// The 640×480 frame of the shared captures (empty when absent) and where the camera sits.
std::string framePath() {
  const char* env = std::getenv("IRK_SHARED_DIR");
  const std::string shared = env && *env ? env : IRK_SHARED_DIR_DEFAULT;
  const std::string path = shared + "/pointclouds/pcl_grabber_sequence/frame_20121214T142255.814212.pcd";
  return std::filesystem::exists(path) ? path : std::string();
}
// Reads that frame into `cloud`, or says it is missing and skips the benchmark.
bool loadFrame(benchmark::State& state, PointCloud& cloud) {
  const std::string path = framePath();
  if (path.empty()) {
    state.SkipWithError("missing the shared folder's pointclouds/pcl_grabber_sequence");
    return false;
  }
  cloud = readPcd(path);
  return true;
}
Eigen::Isometry3d cameraPose() {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  X_WC.translation() << 1.9, 0.0, 0.5;
  return X_WC;
}
OccupancyMapOptions frameMapOptions(InsertMode mode) {
  OccupancyMapOptions mo;
  mo.resolution = 0.02;
  mo.max_range = 3.0;
  mo.mode = mode;
  return mo;
}

// A new 640×480 frame into the map (ray casting, or occupied only) and the voxel index rebuilt for it.
void BM_FrameUpdate640x480(benchmark::State& state) {
  PointCloud cloud;
  if (!loadFrame(state, cloud)) return;
  const RobotModel model = loadModel();
  ProximityOptions options;
  options.self_collision = false;
  const OccupancyMapOptions mo = frameMapOptions(static_cast<InsertMode>(state.range(0)));
  const Eigen::Isometry3d X_WC = cameraPose();
  Proximity proximity(model, {Obstacle::fromCloud("scene", std::make_shared<OccupancyMap>(mo), Motion::fixed(Eigen::Isometry3d::Identity()))}, options);
  for (auto _ : state) {
    auto map = std::make_shared<OccupancyMap>(mo);
    map->insert(cloud, X_WC);
    proximity.setCloud(0, map);
  }
  state.counters["points"] = static_cast<double>(cloud.points.size());
  state.SetLabel(state.range(0) == 0 ? "ray casting" : "occupied only");
}

// The reference: the same frame through OctoMap's own ray-casting insertion, one ray per point
// (OcTree::insertPointCloud with its defaults), without an index. Counts how the occupied voxels of
// irk's ray casting differ from OctoMap's.
void BM_FrameOctomapRays640x480(benchmark::State& state) {
  PointCloud cloud;
  if (!loadFrame(state, cloud)) return;
  const Eigen::Isometry3d X_WC = cameraPose();
  octomap::Pointcloud scan;
  for (const Eigen::Vector3f& p : cloud.points) {
    const Eigen::Vector3d w = X_WC * p.cast<double>();
    scan.push_back(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
  }
  const Eigen::Vector3d o = X_WC * cloud.sensor_origin;
  const octomap::point3d origin(o.x(), o.y(), o.z());
  for (auto _ : state) {
    octomap::OcTree tree(0.02);
    tree.insertPointCloud(scan, origin, 3.0);
    benchmark::DoNotOptimize(tree.size());
  }
  octomap::OcTree reference(0.02);
  reference.insertPointCloud(scan, origin, 3.0);
  reference.expand();
  octomap::KeySet theirs, ours;
  for (auto it = reference.begin_leafs(), end = reference.end_leafs(); it != end; ++it) {
    if (reference.isNodeOccupied(*it)) theirs.insert(it.getKey());
  }
  OccupancyMap map(frameMapOptions(InsertMode::kRayCasting));
  map.insert(cloud, X_WC);
  for (const Eigen::Vector3d& c : map.occupiedCentres()) ours.insert(reference.coordToKey(c.x(), c.y(), c.z()));
  std::size_t only_ours = 0, only_theirs = 0;
  for (const auto& k : ours) only_ours += theirs.count(k) == 0;
  for (const auto& k : theirs) only_theirs += ours.count(k) == 0;
  state.counters["occupied_octomap"] = static_cast<double>(theirs.size());
  state.counters["occupied_irk"] = static_cast<double>(ours.size());
  state.counters["only_irk"] = static_cast<double>(only_ours);
  state.counters["only_octomap"] = static_cast<double>(only_theirs);
}

// The same two scenes with each kind of link shape (Arg: 0 capsule, 1 capsules, 2 convex, 3 mesh),
// the clouds through the voxel tree (second Arg 0), the voxel index (1) or the voxel tree's binary
// walk (2: the tree before the eight-child walk, the "before" of README's table).
LinkGeometry kindOf(std::int64_t arg) {
  return arg == 0 ? LinkGeometry::kCapsule : arg == 1 ? LinkGeometry::kCapsules : arg == 2 ? LinkGeometry::kConvex : LinkGeometry::kExactMeshes;
}
CloudQuery queryOf(std::int64_t arg) {
  return arg == 0 ? CloudQuery::kVoxelTree : arg == 1 ? CloudQuery::kVoxelIndex : CloudQuery::kVoxelTreeBinary;
}
std::string labelOf(const benchmark::State& state) {
  const std::int64_t q = state.range(1);
  return std::string(to_string(kindOf(state.range(0)))) +
         (q == 0 ? ", voxel tree" : q == 1 ? ", voxel index" : ", voxel tree (binary walk)");
}
void BM_LinkShapes_EightPrimitives(benchmark::State& state) {
  state.SetLabel(to_string(kindOf(state.range(0))));
  runProximity(state, irk::reference::benchPrimitives(), CloudQuery::kVoxelIndex, kindOf(state.range(0)));
}
void BM_LinkShapes_Cloud10k(benchmark::State& state) {
  state.SetLabel(labelOf(state));
  auto map = irk::reference::benchCloud(0.31f);
  runProximity(state, {Obstacle::fromCloud("cloud", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               queryOf(state.range(1)), kindOf(state.range(0)));
}

// The real capture: the shared folder's first 640×480 frame at 2 cm (occupied only), seen by the
// camera of BM_FrameUpdate640x480 brought 0.8 m nearer, the arm within reach of its floor and boxes.
void BM_LinkShapes_RealFrame(benchmark::State& state) {
  PointCloud cloud;
  if (!loadFrame(state, cloud)) return;
  auto map = std::make_shared<OccupancyMap>(frameMapOptions(InsertMode::kOccupiedOnly));
  Eigen::Isometry3d X_WC = cameraPose();
  X_WC.translation().x() -= 0.8;
  map->insert(cloud, X_WC);
  state.SetLabel(labelOf(state));
  state.counters["voxels"] = static_cast<double>(map->numOccupied());
  runProximity(state, {Obstacle::fromCloud("frame", map, Motion::fixed(Eigen::Isometry3d::Identity()))},
               queryOf(state.range(1)), kindOf(state.range(0)));
}

// Rebuilding each structure for a changed map (Arg 0: the 10k voxels of the table top, 1: about
// 100k, one in ten voxels of a 2 m cube; Arg 1: 0 the voxel tree, 1 the index, 2 the tree for the
// binary walk).
std::shared_ptr<OccupancyMap> rebuildMap(std::int64_t arg) {
  if (arg == 0) return irk::reference::benchCloud(0.31f);
  PointCloud cloud;
  std::uint32_t state = 12345;  // a fixed LCG: the same map every run
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / static_cast<float>(1u << 24) * 2.0f - 1.0f;
  };
  for (int i = 0; i < 110000; ++i) cloud.points.emplace_back(next(), next(), next());
  return irk::reference::occupiedMap(cloud, 0.02);
}
void BM_Rebuild(benchmark::State& state) {
  const auto map = rebuildMap(state.range(0));
  detail::VoxelTree tree;
  if (state.range(1) == 2) tree.walk = detail::VoxelTree::Walk::kBinary;
  detail::VoxelIndex index;
  for (auto _ : state) {
    if (state.range(1) == 1) {
      index.build(*map);
    } else {
      tree.build(*map);
    }
  }
  state.SetLabel(state.range(1) == 0 ? "voxel tree" : state.range(1) == 1 ? "voxel index" : "voxel tree (binary walk)");
  state.counters["voxels"] = static_cast<double>(map->numOccupied());
}

BENCHMARK(BM_EightPrimitives);
BENCHMARK(BM_LinkShapes_EightPrimitives)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
// The mesh kind measures clouds through FCL's octree (milliseconds): 0-2 only here.
BENCHMARK(BM_LinkShapes_Cloud10k)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LinkShapes_RealFrame)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cloud10k_VoxelIndex);
BENCHMARK(BM_Cloud10k_VoxelTree);
BENCHMARK(BM_Rebuild)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cloud10k_FclOctree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameUpdate640x480)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameOctomapRays640x480)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
