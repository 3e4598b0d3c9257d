#pragma once
// A run's page with a depth camera's frames made by hand (the run's camera wiring is tested where
// it is made): the viewer's C++ test reads it back and its browser test draws it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "irk/plant/camera_witnesses.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/view.hpp"

namespace irk::test {

struct CameraViewFixture {
  Scenario scenario;
  std::vector<std::optional<CameraFrameLog>> logs;  ///< Per method; the last method has none.
  ViewFile view;
};

/// Runs every method of `scenario_file` (kinematic) and writes its page to `page` with a camera log
/// for each method but the last: a frame every 0.1 s (at the first step of each), taken from a fixed
/// pose, whose kept points lie on the first obstacle (a sphere, at its pose at the frame's time;
/// 100 + 7 k points at frame k, at most kCameraLogPoints) and whose self-filtered points lie 2 cm
/// from each link frame's origin at the step's q (6 a link). Frame 5 is marked unused.
CameraViewFixture writeCameraViewFixture(const std::string& scenario_file, const std::filesystem::path& page);

}  // namespace irk::test
