#pragma once
/// @file
/// What a scenario's controller knows of the world (`perception:`): the obstacles exactly, or only
/// what a simulated depth camera in the MuJoCo scene sees, through the replay's per-frame path
/// (self-filter, map, index, stale-data policy). docs/scenario.md, "perception".

#include <algorithm>
#include <optional>
#include <string>

#include "irk/geometry/self_filter.hpp"
#include "irk/plant/depth_camera.hpp"

namespace irk {

struct Perception {
  /// "exact" (every obstacle's shape, pose and velocity) or "camera" (plant: mujoco only).
  std::string kind = "exact";
  DepthCameraOptions camera;
  /// The edge of the map's voxels (m; the range of a point-cloud obstacle's resolution).
  double resolution = 0.02;
  /// Free space along each ray cleared too (OctoMap's ray casting), else occupied voxels only.
  bool ray_casting = false;
  /// The stale-data policy: while the map is older than this (s), every method brakes. Unset:
  /// four frame intervals (4 / camera.rate), at least 0.5 s, as irk replay's default.
  std::optional<double> stale_after;
  /// The arm's own points removed before the map (on by default with the camera); none: off.
  std::optional<geometry::SelfFilterOptions> self_filter = geometry::SelfFilterOptions{};

  bool isCamera() const { return kind == "camera"; }
  /// The stale limit the run applies (s).
  double staleLimit() const { return stale_after ? *stale_after : std::max(0.5, 4.0 / camera.rate); }
};

/// "" when `perception` can run on `plant` ("kinematic" or "mujoco"); else "perception: camera needs
/// plant: mujoco (the camera casts its rays in the MuJoCo scene), got plant: kinematic".
std::string perceptionPlantProblem(const Perception& perception, const std::string& plant);

}  // namespace irk
