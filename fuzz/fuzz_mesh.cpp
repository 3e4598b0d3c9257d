// Mesh files as a URDF or a scenario names them (STL, OBJ, PLY, COLLADA, glTF): the first byte
// picks the extension, the rest is the file. Bad files must end in InputError, within the fuzzer's
// time and memory limits (assimp's readers trust headers and indices: loadMesh checks them); a
// mesh that reads holds finite vertices and triangles whose indices lie within them.

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/shapes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irk::fuzz::Input in(data, size);
  static const char* const kExtensions[] = {".stl", ".obj", ".ply", ".dae", ".gltf"};
  const std::string path = irk::fuzz::scratchDir() + "/mesh" + kExtensions[in.byte() % 5];
  irk::fuzz::writeFile(path, in.rest());
  try {
    const irk::geometry::Mesh mesh = irk::geometry::loadMesh(path);
    const auto n = static_cast<long>(mesh.vertices.size());
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if (!v.allFinite()) {
        std::fprintf(stderr, "a non-finite vertex was kept\n");
        std::abort();
      }
    }
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        if (t[k] < 0 || t[k] >= n) {
          std::fprintf(stderr, "a triangle index %d is outside the %ld vertices\n", static_cast<int>(t[k]), n);
          std::abort();
        }
      }
    }
  } catch (const irk::InputError&) {
  }
  return 0;
}
