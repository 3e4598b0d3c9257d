#pragma once
/// @file
/// The witnesses of a run that knows the world only through a simulated depth camera: the camera's
/// frames go through the one per-frame function of recorded frames (geometry::CloudFrames:
/// self-filter, map, index), then the proximity measures the arm against the map.

#include <memory>
#include <vector>

#include "irk/geometry/cloud_frames.hpp"
#include "irk/plant/depth_camera.hpp"
#include "irk/sim.hpp"

namespace irk {

/// What the camera gave, frame by frame (for a run's summary).
struct CameraFrameLog {
  struct Entry {
    double t = 0.0;
    geometry::FrameUpdate update;  ///< points seen, removed by the self-filter, beyond the map
    bool used = true;              ///< false: the frame gave no map (the last good one kept)
  };
  std::vector<Entry> frames;
};

/// A witness provider for simulate(): at the first step of each camera frame (camera.frameAt(t)
/// advancing; t == 0 starts again with an empty map, as a new method's run does) the camera casts
/// its rays in `scene` as its data stands, and the points go through `frames` with the arm at the
/// step's configuration; then `proximity` (the one `frames` feeds) gives the witnesses. The scene's
/// data is the caller's to keep current (the plant steps it). `log` (optional) receives each frame.
/// Every reference must outlive the provider.
WitnessProvider cameraWitnessProvider(DepthCamera& camera, const MujocoScene& scene, geometry::CloudFrames& frames,
                                      geometry::Proximity& proximity, CameraFrameLog* log = nullptr);

}  // namespace irk
