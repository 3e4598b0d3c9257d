#pragma once
/// @file
/// Writing the MuJoCo model irk builds (irk/plant/mjcf.hpp) to disk, under irk's output rules: the
/// MJCF file and its meshes beside it (NAME.meshK.stl), so that MuJoCo's own tools open it.

#include <memory>
#include <string>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/model.hpp"
#include "irk/plant/mjcf.hpp"

namespace irk {

class OutputFile;

/// The model of `model` among `obstacles`, to be written to `path` with its meshes beside it. The
/// constructor builds it and checks every file before any is written: one that exists is replaced
/// only with `force` when irk wrote it (its mark: the MJCF's first-line comment, the STL's header),
/// none may be an input.
class MjcfOutput {
 public:
  /// @throws InputError naming `option` and the path when a check fails (nothing written then).
  MjcfOutput(const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles, const std::string& path,
             const std::string& option, bool force, const std::vector<std::string>& inputs);
  ~MjcfOutput();
  /// Writes the meshes, then the MJCF. @returns the files written, the MJCF first.
  std::vector<std::string> write() const;

 private:
  plant::Mjcf mjcf_;
  std::vector<std::unique_ptr<OutputFile>> files_;  ///< The MJCF's, then one a mesh.
};

}  // namespace irk
