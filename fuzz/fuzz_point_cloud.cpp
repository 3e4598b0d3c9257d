// Point-cloud files (PCD ascii / binary / binary_compressed, PLY ascii / binary, xyz): the first
// byte picks the extension, the rest is the file. Bad files must end in InputError; a cloud that
// reads holds only finite points, as the readers promise.

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irk::fuzz::Input in(data, size);
  static const char* const kExtensions[] = {".pcd", ".ply", ".xyz"};
  const std::string path = irk::fuzz::scratchDir() + "/cloud" + kExtensions[in.byte() % 3];
  irk::fuzz::writeFile(path, in.rest());
  try {
    const irk::geometry::PointCloud cloud = irk::geometry::readPointCloud(path);
    for (const Eigen::Vector3f& p : cloud.points) {
      if (!p.allFinite()) {
        std::fprintf(stderr, "a non-finite point was kept\n");
        std::abort();
      }
    }
  } catch (const irk::InputError&) {
  }
  return 0;
}
