#include "irk/geometry/cloud_frames.hpp"

namespace irk::geometry {

CloudFrames::CloudFrames(Proximity& proximity, int cloud_index, const OccupancyMapOptions& map_options,
                         std::optional<SelfFilter> self_filter)
    : proximity_(proximity), cloud_index_(cloud_index), map_options_(map_options), self_filter_(std::move(self_filter)) {}

void CloudFrames::restart() {
  last_good_ = -std::numeric_limits<double>::infinity();
  last_good_is_final_ = false;
  map_ = std::make_shared<OccupancyMap>(map_options_);
  proximity_.setCloud(cloud_index_, map_);
}

void CloudFrames::use(std::shared_ptr<OccupancyMap> map, double time, bool final) {
  proximity_.setCloud(cloud_index_, map);
  map_ = std::move(map);
  last_good_ = time;
  last_good_is_final_ = final;
}

FrameUpdate CloudFrames::addPoints(PointCloud& cloud, const Eigen::Isometry3d& X_WC, const KinematicsData& arm,
                                   double time, bool final, const std::string& source) {
  FrameUpdate update;
  update.points = cloud.points.size();
  if (cloud.points.empty()) throw FrameError("empty", source + ": no valid points");
  if (self_filter_) update.filtered = self_filter_->apply(arm, cloud.points, X_WC);
  auto map = std::make_shared<OccupancyMap>(map_options_);
  try {
    update.beyond = map->insert(cloud, X_WC);
  } catch (const InputError& e) {
    throw FrameError("beyond_reach", e.what());  // the sensor origin, when rays are cast
  }
  if (update.beyond > 0 && update.beyond == cloud.points.size()) {
    throw FrameError("beyond_reach", source + ": every point lies beyond the map's reach (" +
                                         formatNumber(map->reach()) + " m from the world origin along each axis)");
  }
  if (map->numOccupied() == 0 && update.filtered == 0) throw FrameError("empty", source + ": no valid points");
  use(std::move(map), time, final);
  return update;
}

void CloudFrames::addNothing(double time, bool final) {
  use(std::make_shared<OccupancyMap>(map_options_), time, final);
}

void CloudFrames::addMap(std::shared_ptr<OccupancyMap> map, double time, bool final, const std::string& source) {
  if (map->numOccupied() == 0) throw FrameError("empty", source + ": no valid points");
  use(std::move(map), time, final);
}

}  // namespace irk::geometry
