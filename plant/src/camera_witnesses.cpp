#include "irk/plant/camera_witnesses.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

namespace irk {
namespace {

// Appends every k-th point of `from` to `to`, k the least that keeps at most kCameraLogPoints.
// @returns how many it appended.
std::size_t appendSampled(const std::vector<Eigen::Vector3f>& from, std::vector<Eigen::Vector3f>& to) {
  const std::size_t step = std::max<std::size_t>(1, (from.size() + kCameraLogPoints - 1) / kCameraLogPoints);
  std::size_t n = 0;
  for (std::size_t i = 0; i < from.size(); i += step, ++n) to.push_back(from[i]);
  return n;
}

// The points of `seen` that are not in `kept`, which holds the others in the same order (the
// self-filter keeps the order of what it keeps).
void removedPoints(const std::vector<Eigen::Vector3f>& seen, const std::vector<Eigen::Vector3f>& kept,
                   std::vector<Eigen::Vector3f>& removed) {
  removed.clear();
  std::size_t j = 0;
  for (const Eigen::Vector3f& p : seen) {
    if (j < kept.size() && kept[j] == p) ++j;
    else removed.push_back(p);
  }
}

}  // namespace

void CameraFrameLog::reserve(std::size_t n) {
  frames.reserve(n);
  points.reserve(2 * kCameraLogPoints * n);
}

WitnessProvider cameraWitnessProvider(DepthCamera& camera, const MujocoScene& scene, geometry::CloudFrames& frames,
                                      geometry::Proximity& proximity, CameraFrameLog* log) {
  struct State {
    geometry::PointCloud cloud;  // the frame's points, in W (memory kept from frame to frame)
    std::vector<Eigen::Vector3f> seen, removed;  // for the log: before the self-filter, and what it took
    std::int64_t last_frame = std::numeric_limits<std::int64_t>::min();
  };
  auto state = std::make_shared<State>();
  state->cloud.source = "the depth camera";
  if (log) {
    const auto pixels =
        static_cast<std::size_t>(camera.options().width) * static_cast<std::size_t>(camera.options().height);
    state->seen.reserve(pixels);
    state->removed.reserve(pixels);
  }
  return [&camera, &scene, &frames, &proximity, log, state](double t, const RobotModel&, const KinematicsData& data,
                                                            std::vector<Witness>& out) {
    if (t == 0.0) {
      frames.restart();
      state->last_frame = std::numeric_limits<std::int64_t>::min();
      if (log) {
        log->frames.clear();
        log->points.clear();
      }
    }
    const std::int64_t frame = camera.frameAt(t);
    if (frame != state->last_frame) {
      state->last_frame = frame;
      camera.capture(scene, t, state->cloud.points);
      const bool filtering = log && frames.selfFilter();
      if (filtering) state->seen.assign(state->cloud.points.begin(), state->cloud.points.end());
      CameraFrameLog::Entry entry;
      entry.t = t;
      try {
        // The points are in W already; rays (when the map casts them) start at the camera.
        state->cloud.sensor_origin = camera.pose().translation();
        if (state->cloud.points.empty()) {
          frames.addNothing(t, false);  // every ray missed: nothing is in view
        } else {
          entry.update = frames.addPoints(state->cloud, Eigen::Isometry3d::Identity(), data, t, false,
                                          "camera frame " + std::to_string(frame));
        }
      } catch (const geometry::FrameError&) {
        entry.used = false;  // every point beyond the map's reach: the last good map is kept
      }
      if (log) {
        entry.X_W_camera = camera.pose();
        entry.begin = log->points.size();
        entry.kept = appendSampled(state->cloud.points, log->points);
        if (filtering) {
          removedPoints(state->seen, state->cloud.points, state->removed);
          entry.filtered = appendSampled(state->removed, log->points);
        }
        log->camera = camera.options();
        log->frames.push_back(entry);
      }
    }
    proximity.compute(data, t, out);
  };
}

}  // namespace irk
