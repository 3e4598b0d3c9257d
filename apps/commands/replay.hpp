#pragma once
// `irk replay`: a timestamped sequence of point clouds replayed as an obstacle while the arm runs
// the scenario's task; the map is rebuilt frame by frame and the costs are reported.

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "run.hpp"

namespace irk::apps {

struct ReplayArgs {
  std::string scenario;
  std::string clouds;          ///< Folder of .pcd/.ply/.xyz/.txt (or .bt/.ot) frames.
  std::string output;
  std::string pose;            ///< "x,y,z,roll,pitch,yaw" of the clouds' frame in the world.
  double resolution = 0.02;    ///< Voxel size of the maps built from the frames (m).
  std::optional<double> rate;  ///< Frames per second when the names carry no timestamps; unset: 10.
  bool ray_casting = false;    ///< Build the maps by ray casting (default: occupied only).
  std::string methods;
  std::optional<double> duration;
  bool force = false;
  std::int64_t max_steps = kDefaultMaxSteps;
  std::string params;          ///< A parameter file (from `irk tune`) laid over the scenario.
  std::string figures = "png";  ///< "png", "svg" or "png,svg".
  std::optional<double> stale_after;  ///< Brake while the map is older (s); unset: four frame intervals, >= 0.5 s.
  std::optional<double> self_filter;  ///< Padding (m) of the self-filter of the arm's links; unset: no filter.
};

void runReplay(const ReplayArgs& args, std::ostream& out);

}  // namespace irk::apps
