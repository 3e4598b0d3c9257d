#pragma once
/// @file
/// A sensor's frames into one point-cloud obstacle of a Proximity, one code for every source (irk
/// replay's recorded files, the simulated depth camera): each frame's points self-filtered (when a
/// filter is given), inserted into a fresh map, indexed; and the stale-data state (the time of the
/// frame the map came from).

#include <Eigen/Geometry>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "irk/errors.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/point_cloud.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/geometry/self_filter.hpp"

namespace irk::geometry {

/// A frame that gave no map; the last good map is kept. kind: "beyond_reach" (every point beyond
/// the map's reach) or "empty" (no valid point).
class FrameError : public InputError {
 public:
  FrameError(const char* kind, const std::string& what) : InputError(what), kind_(kind) {}
  const char* kind() const { return kind_; }

 private:
  const char* kind_;
};

/// What one frame of points gave.
struct FrameUpdate {
  std::size_t points = 0;    ///< In the frame.
  std::size_t filtered = 0;  ///< Removed by the self-filter (on the arm's padded links).
  std::size_t beyond = 0;    ///< Left out: beyond the map's reach.
};

class CloudFrames {
 public:
  /// Frames go to point-cloud obstacle `cloud_index` of `proximity`, as maps of `map_options`;
  /// `self_filter` (none: every point is kept) is applied at the arm's configuration of each frame.
  CloudFrames(Proximity& proximity, int cloud_index, const OccupancyMapOptions& map_options,
              std::optional<SelfFilter> self_filter = std::nullopt);

  /// Starts again (a new method's run): an empty map, no good frame yet.
  void restart();

  /// One frame of points (in the sensor's frame, which X_WC places in W) taken at `time` with the
  /// arm at `arm` (forwardKinematics at the configuration of that time). `final`: the recording's
  /// last frame, whose map is held (never stale). The cloud's points are filtered in place.
  /// @throws FrameError, naming `source`, for a frame that gives no map (the last good map kept):
  ///         no point ("empty"), or every point beyond the map's reach ("beyond_reach"). A frame
  ///         whose every point was the arm's gives an empty map: the world in view is empty.
  FrameUpdate addPoints(PointCloud& cloud, const Eigen::Isometry3d& X_WC, const KinematicsData& arm, double time,
                        bool final, const std::string& source);
  /// A frame in which the sensor saw nothing (a camera whose rays all missed): an empty map.
  void addNothing(double time, bool final);
  /// One frame that is a map already (a .bt/.ot file): nothing to filter.
  /// @throws FrameError("empty") for a map with no occupied voxel.
  void addMap(std::shared_ptr<OccupancyMap> map, double time, bool final, const std::string& source);

  /// Whether the map is older than `limit` at time t (not when it came from the final frame).
  bool staleAt(double t, double limit) const { return t - last_good_ > limit && !last_good_is_final_; }
  /// The map the proximity has now.
  const std::shared_ptr<const OccupancyMap>& map() const { return map_; }
  const std::optional<SelfFilter>& selfFilter() const { return self_filter_; }

 private:
  void use(std::shared_ptr<OccupancyMap> map, double time, bool final);

  Proximity& proximity_;
  int cloud_index_;
  OccupancyMapOptions map_options_;
  std::optional<SelfFilter> self_filter_;
  std::shared_ptr<const OccupancyMap> map_;
  double last_good_ = -std::numeric_limits<double>::infinity();
  bool last_good_is_final_ = false;
};

}  // namespace irk::geometry
