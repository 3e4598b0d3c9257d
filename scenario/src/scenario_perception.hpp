#pragma once
// What the controller knows of the world: a scenario's `perception:`, `camera:` and `self_filter:`
// read, and the machinery of one method's run with the camera (the camera in the MuJoCo plant's
// scene, the replay's per-frame path, the stale-data guard) with what it gave as JSON.

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "irk/geometry/cloud_frames.hpp"
#include "irk/plant/camera_witnesses.hpp"
#include "irk/plant/mujoco_plant.hpp"
#include "irk/scenario/scenario.hpp"
#include "yaml_reader.hpp"

namespace irk::detail {

/// Reads `perception: exact | camera`, the `camera:` section and `self_filter:` (true, false or a
/// section with padding). The camera's keys are refused without perception: camera, and
/// perception: camera without plant: mujoco. Call after readPlant.
void readPerception(const YamlMap& top, Scenario& s);

/// @throws InputError naming perception when the scenario's perception is the camera and its plant
///         is not MuJoCo's (a --plant kinematic over a camera scenario).
void checkPerception(const Scenario& s);

/// summary.json's top-level `perception` object: the camera and the map as the run applied them.
nlohmann::json perceptionJson(const Perception& p);

/// One method's run with the camera: its own camera, map and proximity (so methods may run on
/// threads of their own), fed each frame from the plant's scene. Not movable: the provider refers
/// to its members.
class CameraRun {
 public:
  CameraRun(const Scenario& s, const plant::MujocoPlant& plant);
  CameraRun(const CameraRun&) = delete;
  CameraRun& operator=(const CameraRun&) = delete;

  /// The witnesses of the run: the camera's frames, then the proximity to their map; it sets the
  /// stale flag the guard reads.
  WitnessProvider witnesses();
  /// `inner` under the stale-data policy (brakes while the map is older than the limit).
  std::unique_ptr<VelocityController> guard(std::unique_ptr<VelocityController> inner);
  const CameraFrameLog& log() const { return log_; }
  /// summary.json's `perception` object of the method.
  nlohmann::json summary() const;

 private:
  const Scenario& s_;
  DepthCamera camera_;
  geometry::OccupancyMapOptions map_options_;
  geometry::Proximity proximity_;
  geometry::CloudFrames frames_;
  const plant::MujocoPlant& plant_;
  CameraFrameLog log_;
  bool stale_ = false;
  std::map<std::string, int> braking_;
};

}  // namespace irk::detail
