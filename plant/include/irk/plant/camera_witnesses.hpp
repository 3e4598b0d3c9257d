#pragma once
/// @file
/// The witnesses of a run that knows the world only through a simulated depth camera: the camera's
/// frames go through the one per-frame function of recorded frames (geometry::CloudFrames:
/// self-filter, map, index), then the proximity measures the arm against the map.

#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <vector>

#include "irk/geometry/cloud_frames.hpp"
#include "irk/plant/depth_camera.hpp"
#include "irk/sim.hpp"

namespace irk {

/// The most points of each kind (kept, removed by the self-filter) a logged frame holds: a frame
/// of more keeps every k-th, k = ⌈n / this⌉, in the camera's pixel order (row by row).
inline constexpr std::size_t kCameraLogPoints = 1024;

/// What the camera gave, frame by frame (for a run's summary and its viewer).
struct CameraFrameLog {
  struct Entry {
    double t = 0.0;
    geometry::FrameUpdate update;  ///< points seen, removed by the self-filter, beyond the map
    bool used = true;              ///< false: the frame gave no map (the last good one kept)
    Eigen::Isometry3d X_W_camera = Eigen::Isometry3d::Identity();  ///< The camera's pose at the frame.
    /// The frame's share of `points`: first the kept ones (after the self-filter; at most
    /// kCameraLogPoints), then those the self-filter removed (as many at most).
    std::size_t begin = 0, kept = 0, filtered = 0;
  };
  std::vector<Entry> frames;
  /// Every frame's sampled points in W, frame after frame (Entry::begin, kept, filtered).
  std::vector<Eigen::Vector3f> points;
  /// The camera that took them (its resolution, field of view and range), as of the last frame.
  DepthCameraOptions camera;

  /// Memory for `frames` frames, so that logging them allocates nothing.
  void reserve(std::size_t frames);
};

/// A witness provider for simulate(): at the first step of each camera frame (camera.frameAt(t)
/// advancing; t == 0 starts again with an empty map, as a new method's run does) the camera casts
/// its rays in `scene` as its data stands, and the points go through `frames` with the arm at the
/// step's configuration; then `proximity` (the one `frames` feeds) gives the witnesses. The scene's
/// data is the caller's to keep current (the plant steps it). `log` (optional) receives each frame,
/// its points sampled (kCameraLogPoints); its memory grows by a frame's entry and points unless
/// reserved. Every reference must outlive the provider.
WitnessProvider cameraWitnessProvider(DepthCamera& camera, const MujocoScene& scene, geometry::CloudFrames& frames,
                                      geometry::Proximity& proximity, CameraFrameLog* log = nullptr);

}  // namespace irk
