#pragma once
/// @file
/// Writing the MuJoCo model irk builds (irk/plant/mjcf.hpp) to disk, under irk's output rules: the
/// MJCF file and its meshes beside it (NAME.meshK.stl), so that MuJoCo's own tools open it.

#include <string>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/model.hpp"

namespace irk {

/// Writes the model of `model` among `obstacles` to `path` and its meshes beside it. Every file is
/// checked before any is written: one that exists is replaced only with `force` when irk wrote it
/// (its mark: the MJCF's first-line comment, the STL's header), none may be an input.
/// @returns the files written, the MJCF first.
/// @throws InputError naming `option` and the path when a check fails (nothing written then).
std::vector<std::string> writeMjcfModel(const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles,
                                        const std::string& path, const std::string& option, bool force,
                                        const std::vector<std::string>& inputs);

}  // namespace irk
