#pragma once
// The PNG figures of `irk run`, in the manner of the paper's: joint velocities, tracking error,
// clearance per link, sigma_min and the rung used, every method overlaid; for planar arms also a
// stroboscopic drawing of the arm and the obstacles.

#include <filesystem>
#include <string>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/sim.hpp"
#include "irk/scenario/raster.hpp"

namespace irk {

/// Which files each figure is written as.
struct FigureFormats {
  bool png = true;
  bool svg = false;
  /// Parses "png", "svg" or "png,svg" (either order, each once). @throws InputError naming `option`.
  static FigureFormats parse(const std::string& text, const std::string& option);
};

struct FigureInput {
  const RobotModel* model = nullptr;
  const std::vector<SimulationResult>* results = nullptr;
  const std::vector<geometry::Obstacle>* obstacles = nullptr;  ///< For the stroboscopic drawing.
  double safety_distance = 0.0;                               ///< d_S, drawn on the clearance plots.
  std::string title;                                          ///< The scenario's name.
  FigureFormats formats;
};

/// The colour of the k-th method (irk first, as the scenario lists them).
Rgb methodColour(std::size_t k);

/// True when every joint turns about the world z axis and all joint origins share one z at q
/// (the paper's planar arms).
bool isPlanar(const RobotModel& model, const Eigen::VectorXd& q);

/// Writes the figures into `folder` (each as PNG and / or SVG) and returns their file names.
/// @throws InputError when a file cannot be written.
std::vector<std::string> writeFigures(const FigureInput& input, const std::filesystem::path& folder);

}  // namespace irk
