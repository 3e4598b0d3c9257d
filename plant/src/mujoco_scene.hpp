#pragma once
/// @file
/// (Private to irk::plant.) A MuJoCo model and its data, owned together: what the plant steps and
/// the depth camera casts its rays in. The public headers see it only as a forward declaration.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

namespace irk {

struct MujocoScene {
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;

  /// A file named by files[i].first with contents files[i].second (a mesh the MJCF names, by the
  /// name it uses in its `file` attribute).
  using MemoryFile = std::pair<std::string, std::string>;

  /// Compiles MJCF text; `files` are the meshes it names, in memory (nothing is written to disk).
  /// `origin` names where the text came from, for the error.
  /// @throws InputError with MuJoCo's own message when the model does not compile.
  static MujocoScene fromXml(const std::string& xml, const std::vector<MemoryFile>& files = {},
                             const std::string& origin = "the MuJoCo model irk built");
  /// Compiles an MJCF file from disk (meshes relative to it, as MuJoCo resolves them).
  static MujocoScene fromFile(const std::string& path);
};

}  // namespace irk
