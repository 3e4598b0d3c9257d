// Where a 1 M-triangle link mesh spends its load: assimp's read, Qhull's hull, the capsule fit,
// FCL's BVH build, view.html's bytes, and irk's simplification of it (the mesh is made at run time
// in the temporary folder, a 50 MB binary STL, and left there for the next run).
//
//   build/bench/link_mesh_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <fcl/geometry/bvh/BVH_model.h>

#include <filesystem>
#include <memory>

#include "irk/geometry/link_meshes.hpp"
#include "irk/geometry/shapes.hpp"
#include "support/big_mesh.hpp"

namespace {

using namespace irk;
using namespace irk::geometry;

int gridOf(const benchmark::State& state) { return static_cast<int>(state.range(0)); }

const std::string& bigMesh(int n) {
  static std::string path;
  static int made = 0;
  if (made != n) {
    path = (std::filesystem::temp_directory_path() / ("irk_link_mesh_bench_" + std::to_string(n) + ".stl")).string();
    test::writeBumpyEllipsoidStl(path, n);
    made = n;
  }
  return path;
}

void BM_AssimpLoad(benchmark::State& state) {
  const std::string& path = bigMesh(gridOf(state));
  Mesh mesh;
  for (auto _ : state) mesh = loadMesh(path);
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["vertices"] = static_cast<double>(mesh.vertices.size());
}

void BM_QhullHull(benchmark::State& state) {
  const Mesh mesh = loadMesh(bigMesh(gridOf(state)));
  ConvexHull hull;
  for (auto _ : state) hull = convexHull(mesh.vertices);
  state.counters["hull_vertices"] = static_cast<double>(hull.vertices.size());
}

void BM_HullVolume(benchmark::State& state) {
  const Mesh mesh = loadMesh(bigMesh(gridOf(state)));
  for (auto _ : state) benchmark::DoNotOptimize(convexHullVolume(mesh.vertices));
}

void BM_FitCapsule(benchmark::State& state) {
  const Mesh mesh = loadMesh(bigMesh(gridOf(state)));
  for (auto _ : state) benchmark::DoNotOptimize(fitCapsule(mesh.vertices));
}

// FCL's OBBRSS tree over the mesh, as the `mesh` link shape built it before simplification.
void BM_FclBvhBuild(benchmark::State& state) {
  const Mesh mesh = loadMesh(bigMesh(gridOf(state)));
  std::vector<fcl::Triangle> triangles;
  for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(t.x(), t.y(), t.z());
  for (auto _ : state) {
    fcl::BVHModel<fcl::OBBRSSd> bvh;
    bvh.beginModel();
    bvh.addSubModel(mesh.vertices, triangles);
    bvh.endModel();
    state.counters["bv_nodes"] = bvh.getNumBVs();
  }
}

// The clustering to kLinkMeshTriangleBudget and its measured error bound.
void BM_Simplify(benchmark::State& state) {
  const Mesh mesh = loadMesh(bigMesh(gridOf(state)));
  SimplifiedMesh simplified;
  for (auto _ : state) simplified = simplifyMesh(mesh);
  state.counters["triangles"] = static_cast<double>(simplified.mesh.triangles.size());
  state.counters["error_mm"] = 1e3 * simplified.error;
  state.counters["cell_mm"] = 1e3 * simplified.cell;
}

// What one mesh costs view.html: float32 positions and uint32 indices, base64 (4/3); before and
// after the simplification (counters in MB; the time is the simplification's).
void BM_ViewBytes(benchmark::State& state) {
  const Mesh mesh = loadMesh(bigMesh(gridOf(state)));
  const auto bytes = [](const Mesh& m) { return 4.0 / 3.0 * 12.0 * static_cast<double>(m.vertices.size() + m.triangles.size()) / 1e6; };
  SimplifiedMesh simplified;
  for (auto _ : state) simplified = simplifyMesh(mesh);
  state.counters["original_MB"] = bytes(mesh);
  state.counters["simplified_MB"] = bytes(simplified.mesh);
}

// The first read of a link mesh file: assimp, the check, the hull and its bounded grid hull.
void BM_LinkMeshFirstRead(benchmark::State& state) {
  const std::string& path = bigMesh(gridOf(state));
  std::size_t bounding = 0;
  double error = 0.0;
  for (auto _ : state) {
    const LinkMesh mesh(path, loadMesh(path));
    bounding = mesh.boundingPoints().size();
    error = mesh.boundingError();
  }
  state.counters["bounding_points"] = static_cast<double>(bounding);
  state.counters["bound_mm"] = 1e3 * error;
}

}  // namespace

BENCHMARK(BM_AssimpLoad)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_QhullHull)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_HullVolume)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_FitCapsule)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_FclBvhBuild)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Simplify)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ViewBytes)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LinkMeshFirstRead)->Arg(708)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
