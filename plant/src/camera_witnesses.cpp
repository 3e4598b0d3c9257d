#include "irk/plant/camera_witnesses.hpp"

#include <cstdint>
#include <limits>
#include <string>

namespace irk {

WitnessProvider cameraWitnessProvider(DepthCamera& camera, const MujocoScene& scene, geometry::CloudFrames& frames,
                                      geometry::Proximity& proximity, CameraFrameLog* log) {
  struct State {
    geometry::PointCloud cloud;  // the frame's points, in W (memory kept from frame to frame)
    std::int64_t last_frame = std::numeric_limits<std::int64_t>::min();
  };
  auto state = std::make_shared<State>();
  state->cloud.source = "the depth camera";
  return [&camera, &scene, &frames, &proximity, log, state](double t, const RobotModel&, const KinematicsData& data,
                                                            std::vector<Witness>& out) {
    if (t == 0.0) {
      frames.restart();
      state->last_frame = std::numeric_limits<std::int64_t>::min();
      if (log) log->frames.clear();
    }
    const std::int64_t frame = camera.frameAt(t);
    if (frame != state->last_frame) {
      state->last_frame = frame;
      camera.capture(scene, t, state->cloud.points);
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
      if (log) log->frames.push_back(entry);
    }
    proximity.compute(data, t, out);
  };
}

}  // namespace irk
