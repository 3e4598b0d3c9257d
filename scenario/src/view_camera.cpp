#include "irk/scenario/view_camera.hpp"

#include <algorithm>

#include "view_encoding.hpp"

namespace irk {

using nlohmann::json;

std::size_t cameraFrameStride(const std::vector<std::optional<CameraFrameLog>>& logs) {
  // Every k-th frame of n (the first included) is ⌈n / k⌉ of them: the least k that fits, tried
  // upwards from the one the total's share gives.
  auto cost = [&](std::size_t every) {
    std::size_t points = 0;
    for (const std::optional<CameraFrameLog>& log : logs) {
      if (!log) continue;
      for (std::size_t f = 0; f < log->frames.size(); f += every) {
        points += log->frames[f].kept + log->frames[f].filtered + kViewCameraFrameCost;
      }
    }
    return points;
  };
  std::size_t every = std::max<std::size_t>(1, cost(1) / kMaxViewCameraPoints);
  while (cost(every) > kMaxViewCameraPoints) ++every;
  return every;
}

json cameraViewData(const CameraFrameLog& log, std::size_t every) {
  every = std::max<std::size_t>(every, 1);
  std::vector<double> times;
  std::vector<std::uint8_t> used;
  std::vector<float> poses, points;
  std::vector<std::uint32_t> counts, offsets{0}, kept;
  for (std::size_t f = 0; f < log.frames.size(); f += every) {
    const CameraFrameLog::Entry& e = log.frames[f];
    times.push_back(e.t);
    used.push_back(e.used ? 1 : 0);
    detail::appendPose(e.X_W_camera, poses);
    for (std::size_t n : {e.update.points, e.update.filtered, e.update.beyond})
      counts.push_back(static_cast<std::uint32_t>(n));
    for (std::size_t p = e.begin; p < e.begin + e.kept + e.filtered; ++p) {
      for (int i = 0; i < 3; ++i) points.push_back(log.points[p][i]);
    }
    offsets.push_back(static_cast<std::uint32_t>(points.size() / 3));
    kept.push_back(static_cast<std::uint32_t>(e.kept));
  }
  const DepthCameraOptions& c = log.camera;
  return {{"width", c.width},
          {"height", c.height},
          {"horizontal_fov", c.horizontal_fov},
          {"min_range", c.min_range},
          {"max_range", c.max_range},
          {"frame_stride", every},
          {"times", detail::base64(times)},
          {"used", detail::base64(used)},
          {"poses", detail::base64(poses)},
          {"counts", detail::base64(counts)},
          {"offsets", detail::base64(offsets)},
          {"kept", detail::base64(kept)},
          {"points", detail::base64(points)}};
}

}  // namespace irk
