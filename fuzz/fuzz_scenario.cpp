// Scenario files (YAML), read the way `irk run` reads them: relative paths resolve against the
// file, which sits in a scratch copy of the project's layout (robots/ and data/ linked in), so the
// shipped scenarios are valid seeds. Bad input must end in InputError; nothing else may escape.

#include <cstdint>
#include <filesystem>

#include "fuzz_input.hpp"
#include "irk/errors.hpp"
#include "irk/scenario/scenario.hpp"

#ifndef IRK_PROJECT_DIR
#error "IRK_PROJECT_DIR must name the source tree"
#endif

namespace {
std::string scenarioPath() {
  namespace fs = std::filesystem;
  static const std::string path = [] {
    const fs::path root = irk::fuzz::scratchDir();
    std::error_code ec;
    fs::create_directories(root / "data" / "scenarios");
    fs::create_directory_symlink(fs::path(IRK_PROJECT_DIR) / "robots", root / "robots", ec);
    fs::create_directory_symlink(fs::path(IRK_PROJECT_DIR) / "data" / "meshes", root / "data" / "meshes", ec);
    fs::create_directory_symlink(fs::path(IRK_PROJECT_DIR) / "data" / "pointclouds", root / "data" / "pointclouds", ec);
    return (root / "data" / "scenarios" / "input.yaml").string();
  }();
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scenarioPath();
  irk::fuzz::writeFile(path, std::string(reinterpret_cast<const char*>(data), size));
  try {
    irk::Scenario s = irk::readScenario(path);
    irk::overrideScenario(s, "", std::nullopt);
  } catch (const irk::InputError&) {
  }
  return 0;
}
