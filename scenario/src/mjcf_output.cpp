#include "irk/scenario/mjcf_output.hpp"

#include <filesystem>

#include "irk/scenario/output.hpp"

namespace irk {

MjcfOutput::MjcfOutput(const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles,
                       const std::string& path, const std::string& option, bool force,
                       const std::vector<std::string>& inputs) {
  const std::filesystem::path target(path);
  // The meshes are named in the MJCF relative to it: MuJoCo looks for them in the model's folder.
  mjcf_ = plant::buildMjcf(model, obstacles, {}, target.filename().string() + ".");
  files_.push_back(std::make_unique<OutputFile>(path, option, "<!-- irk MuJoCo model", force, inputs));
  for (const auto& file : mjcf_.files) {
    files_.push_back(std::make_unique<OutputFile>((target.parent_path() / file.first).string(), option,
                                                  "# irk mesh for MuJoCo", force, inputs));
  }
}

MjcfOutput::~MjcfOutput() = default;

std::vector<std::string> MjcfOutput::write() const {
  std::vector<std::string> written{files_[0]->target().string()};
  for (std::size_t k = 1; k < files_.size(); ++k) {
    files_[k]->write(mjcf_.files[k - 1].second);
    written.push_back(files_[k]->target().string());
  }
  files_[0]->write(mjcf_.xml);
  return written;
}

}  // namespace irk
