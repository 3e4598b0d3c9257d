#include "scenes.hpp"

namespace irk::reference {

namespace {
Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << x, y, z;
  return X;
}
}  // namespace

Eigen::VectorXd irk7SampleQ() {
  Eigen::VectorXd q(7);
  q << 0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1;
  return q;
}

std::vector<geometry::Obstacle> benchPrimitives() {
  using geometry::Motion;
  using geometry::Obstacle;
  return {Obstacle::sphere("s1", 0.08, Motion::fixed(at(-0.3, 0.0, 0.6))),
          Obstacle::sphere("s2", 0.05, Motion::constantVelocity(at(-0.6, -0.4, 0.4), {0.1, 0, 0}, {0, 0, 0})),
          Obstacle::sphere("s3", 0.1, Motion::fixed(at(0.2, 0.4, 0.9))),
          Obstacle::capsule("c1", 0.04, 0.3, Motion::fixed(at(-0.5, 0.2, 0.5))),
          Obstacle::capsule("c2", 0.03, 0.5, Motion::fixed(at(0.3, -0.3, 0.3))),
          Obstacle::capsule("c3", 0.05, 0.2, Motion::fixed(at(-0.2, -0.5, 0.8))),
          Obstacle::box("b1", {0.6, 0.6, 0.02}, Motion::fixed(at(-0.3, 0.0, 0.05))),
          Obstacle::box("b2", {0.1, 0.4, 0.3}, Motion::fixed(at(-0.8, 0.0, 0.5)))};
}

std::shared_ptr<geometry::OccupancyMap> benchCloud(float table_z) {
  geometry::PointCloud cloud;
  for (int i = 0; i < 70; ++i)
    for (int j = 0; j < 70; ++j) cloud.points.emplace_back(-0.9f, -0.69f + 0.02f * i, 0.11f + 0.02f * j);
  for (int i = 0; i < 70; ++i)
    for (int j = 0; j < 73; ++j) cloud.points.emplace_back(-0.87f + 0.02f * j, -0.69f + 0.02f * i, table_z);
  return occupiedMap(cloud, 0.02);
}

std::shared_ptr<geometry::OccupancyMap> occupiedMap(const geometry::PointCloud& cloud, double resolution) {
  geometry::OccupancyMapOptions o;
  o.resolution = resolution;
  o.mode = geometry::InsertMode::kOccupiedOnly;
  auto map = std::make_shared<geometry::OccupancyMap>(o);
  map->insert(cloud);
  return map;
}

}  // namespace irk::reference
