#include "irk/scenario/mjcf_output.hpp"

#include <filesystem>
#include <memory>

#include "irk/plant/mjcf.hpp"
#include "irk/scenario/output.hpp"

namespace irk {

std::vector<std::string> writeMjcfModel(const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles,
                                        const std::string& path, const std::string& option, bool force,
                                        const std::vector<std::string>& inputs) {
  const std::filesystem::path target(path);
  // The meshes are named in the MJCF relative to it: MuJoCo looks for them in the model's folder.
  const plant::Mjcf mjcf = plant::buildMjcf(model, obstacles, {}, target.filename().string() + ".");
  std::vector<std::unique_ptr<OutputFile>> files;
  files.push_back(std::make_unique<OutputFile>(path, option, "<!-- irk MuJoCo model", force, inputs));
  for (const auto& [name, contents] : mjcf.files) {
    (void)contents;
    files.push_back(std::make_unique<OutputFile>((target.parent_path() / name).string(), option,
                                                 "# irk mesh for MuJoCo", force, inputs));
  }
  std::vector<std::string> written;
  for (std::size_t k = 1; k < files.size(); ++k) {
    files[k]->write(mjcf.files[k - 1].second);
    written.push_back(files[k]->target().string());
  }
  files[0]->write(mjcf.xml);
  written.insert(written.begin(), files[0]->target().string());
  return written;
}

}  // namespace irk
