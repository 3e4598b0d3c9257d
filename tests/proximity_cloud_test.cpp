// Proximity against point clouds (voxel index, FCL's octree as the reference, brute force over
// voxel centres), self-collision pairs, and a real robot against a real cloud.

#include "irk/geometry/proximity.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "closest_points.hpp"
#include "hull_distance.hpp"
#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "robots.hpp"
#include "support/proximity_support.hpp"

namespace irk::geometry {
namespace {

using ::testing::HasSubstr;
using test::CompareMatrices;

// A synthetic cloud: a wall of points near a robot's elbow, and a second patch.
std::shared_ptr<OccupancyMap> wallMap(const Eigen::Vector3d& centre, int n, double spacing, double resolution) {
  PointCloud cloud;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      cloud.points.emplace_back((centre + Eigen::Vector3d(0.0, i * spacing, j * spacing)).cast<float>());
    }
  OccupancyMapOptions o;
  o.resolution = resolution;
  o.mode = InsertMode::kOccupiedOnly;
  auto map = std::make_shared<OccupancyMap>(o);
  map->insert(cloud);
  return map;
}

TEST(Proximity, VoxelIndexAgreesWithFclOctreeAndBruteForceWithinTheResolution) {
  const RobotModel model = test::loadIrk7();
  KinematicsData data(model);
  forwardKinematics(model, data, test::irk7SampleQ());
  const Eigen::Vector3d elbow = linkPose(data, model.requireLink("irk7_link4")).translation();
  const double res = 0.02;
  auto map = wallMap(elbow + Eigen::Vector3d(0.25, 0.0, 0.0), 15, 0.01, res);
  ProximityOptions o;
  o.self_collision = false;
  o.query_distance = 0.4;
  Proximity fast(model, {Obstacle::fromCloud("wall", map, Motion::fixed(Eigen::Isometry3d::Identity()))}, o);
  o.cloud_query = CloudQuery::kFclOctree;
  Proximity reference(model, {Obstacle::fromCloud("wall", map, Motion::fixed(Eigen::Isometry3d::Identity()))}, o);
  std::vector<Witness> wf, wr;
  fast.compute(data, 0.0, wf);
  reference.compute(data, 0.0, wr);
  ASSERT_FALSE(wr.empty());
  const std::vector<Eigen::Vector3d> centres = map->occupiedCentres();
  int links_compared = 0;
  for (const LinkCapsule& lc : fast.capsules()) {
    double fast_min = 1e9, ref_min = 1e9;
    for (const Witness& w : wf) if (w.link == lc.link) fast_min = std::min(fast_min, w.distance);
    for (const Witness& w : wr) if (w.link == lc.link) ref_min = std::min(ref_min, w.distance);
    // Brute force over the voxel centres.
    const Eigen::Isometry3d& X = linkPose(data, lc.link);
    Capsule world{X * lc.capsule.a, X * lc.capsule.b, lc.capsule.radius};
    double brute = 1e9;
    for (const Eigen::Vector3d& c : centres) brute = std::min(brute, world.distance(c) - 0.5 * res);
    if (model.links()[lc.link].body < 0) {  // fixed to the base: never reported
      EXPECT_EQ(fast_min, 1e9);
      continue;
    }
    if (brute > o.query_distance) {
      EXPECT_EQ(fast_min, 1e9) << model.links()[lc.link].name;
      continue;
    }
    ++links_compared;
    EXPECT_NEAR(fast_min, brute, 1e-9) << model.links()[lc.link].name;
    EXPECT_NEAR(fast_min, ref_min, res) << model.links()[lc.link].name;
  }
  EXPECT_GE(links_compared, 3);
  for (const Witness& w : wf) expectConsistent(w);
}

TEST(Proximity, SeveralThinnedWitnessesPerLinkWithStablePairIds) {
  const RobotModel model = stick();
  // Two patches, one near each end of the bar.
  PointCloud cloud;
  for (int i = -3; i <= 3; ++i) {
    cloud.points.emplace_back(0.15f, 0.01f * i, 0.02f);
    cloud.points.emplace_back(0.15f, 0.01f * i, 0.38f);
  }
  OccupancyMapOptions mo;
  mo.resolution = 0.01;
  mo.mode = InsertMode::kOccupiedOnly;
  auto map = std::make_shared<OccupancyMap>(mo);
  map->insert(cloud);
  ProximityOptions o;
  o.cloud_sections = 3;
  const auto ws = witnessesAt(model, {Obstacle::fromCloud("c", map, Motion::fixed(Eigen::Isometry3d::Identity()))}, 0.0, o);
  ASSERT_EQ(ws.size(), 2u);  // the middle section's nearest voxel sits in one of the end patches
  EXPECT_NE(ws[0].pair_id, ws[1].pair_id);
  EXPECT_GT(std::abs(ws[0].p_obstacle_W.z() - ws[1].p_obstacle_W.z()), 0.3);
}

// The Panda of ../shared, to its hand.
RobotModel sharedPanda() {
  ModelOptions mo;
  mo.tip_link = "panda_hand";
  return RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", mo);
}

TEST(Proximity, SelfPairsSkipAdjacentLinksAndHonourTheSrdf) {
  IRK_REQUIRE_SHARED();
  const RobotModel panda = sharedPanda();
  const auto disabled = readSrdfDisabledPairs(test::sharedDir() + "/robots/panda/srdf/panda.srdf");
  EXPECT_EQ(disabled.size(), 35u);
  ProximityOptions with;
  with.disabled_pairs = disabled;
  ProximityOptions without;
  Proximity a(panda, {}, without), b(panda, {}, with);
  auto has = [&](const Proximity& p, const char* x, const char* y) {
    for (const auto& [i, j] : p.selfPairs()) {
      const std::string n1 = panda.links()[p.capsules()[i].link].name, n2 = panda.links()[p.capsules()[j].link].name;
      if ((n1 == x && n2 == y) || (n1 == y && n2 == x)) return true;
    }
    return false;
  };
  EXPECT_FALSE(has(a, "panda_link3", "panda_link4"));  // adjacent
  EXPECT_TRUE(has(a, "panda_link1", "panda_link7"));
  EXPECT_LT(b.selfPairs().size(), a.selfPairs().size());
  // At the SRDF's "ready" pose nothing that is enabled touches.
  KinematicsData data(panda);
  Eigen::VectorXd ready(7);
  ready << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  forwardKinematics(panda, data, ready);
  std::vector<Witness> out;
  b.compute(data, 0.0, out);
  for (const Witness& w : out) {
    EXPECT_GE(w.other_link, 0);
    EXPECT_GT(w.distance, 0.0) << panda.links()[w.link].name << " / " << panda.links()[w.other_link].name;
  }
  ProximityOptions bad;
  bad.disabled_pairs = {{"panda_link1", "nope"}};
  EXPECT_THROW(Proximity(panda, {}, bad), InputError);
  EXPECT_THROW(readSrdfDisabledPairs("/no/such.srdf"), InputError);
}

TEST(Proximity, RealRobotAgainstARealCloudGivesWitnessesThatBruteForceConfirms) {
  IRK_REQUIRE_SHARED();
  const RobotModel panda = sharedPanda();
  const PointCloud cloud = readPcd(test::sharedDir() + "/pointclouds/pcl_grabber_sequence/frame_20121214T142255.814212.pcd");
  // The sensor 1.2 m in front of the robot, looking back at it (camera z toward −x of the robot).
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  X_WS.translation() << 1.9, 0.0, 0.5;
  OccupancyMapOptions o;
  o.resolution = 0.02;
  o.mode = InsertMode::kOccupiedOnly;
  auto map = std::make_shared<OccupancyMap>(o);
  map->insert(cloud, X_WS);
  ProximityOptions po;
  po.query_distance = 0.5;
  po.self_collision = false;
  Proximity proximity(panda, {Obstacle::fromCloud("scene", map, Motion::fixed(Eigen::Isometry3d::Identity()))}, po);
  KinematicsData data(panda);
  Eigen::VectorXd q(7);
  q << 0.0, 0.6, 0.0, -1.2, 0.0, 1.8, 0.8;
  forwardKinematics(panda, data, q);
  std::vector<Witness> out;
  proximity.compute(data, 0.0, out);
  const std::vector<Eigen::Vector3d> centres = map->occupiedCentres();
  if (out.empty()) {
    double nearest = 1e9;
    for (const LinkCapsule& lc : proximity.capsules()) {
      const Eigen::Isometry3d& X = linkPose(data, lc.link);
      const Capsule world{X * lc.capsule.a, X * lc.capsule.b, lc.capsule.radius};
      for (const Eigen::Vector3d& c : centres) nearest = std::min(nearest, world.distance(c));
    }
    FAIL() << "no witness; nearest voxel at " << nearest;
  }
  // Each voxel is a ball of half the resolution about its centre, the model the index measures
  // (distance = capsule to centre − half), so the brute force below is the same quantity and must
  // agree both ways: the only slack is the index's float copy of the centres (|x| < 4 m: under
  // 5e-7 m). A witness that overstates the clearance (the unsafe direction) fails as surely as
  // one that understates it.
  const double half = 0.5 * map->resolution(), tol = 1e-6;
  int links_compared = 0;
  for (const LinkCapsule& lc : proximity.capsules()) {
    const Eigen::Isometry3d& X = linkPose(data, lc.link);
    const Capsule world{X * lc.capsule.a, X * lc.capsule.b, lc.capsule.radius};
    double brute = 1e9;
    for (const Eigen::Vector3d& c : centres) brute = std::min(brute, world.distance(c) - half);
    double reported = 1e9;
    for (const Witness& w : out) {
      if (w.link != lc.link) continue;
      reported = std::min(reported, w.distance);
      expectConsistent(w);
      // The link's point on its capsule, the obstacle's on the ball of an occupied voxel whose
      // distance is the witness's, the two the distance apart.
      EXPECT_NEAR(world.distance(w.p_link_W), 0.0, tol) << panda.links()[lc.link].name;
      double ball = 1e9, voxel_distance = 1e9;
      for (const Eigen::Vector3d& c : centres) {
        const double off = std::abs((w.p_obstacle_W - c).norm() - half);
        if (off < ball) ball = off, voxel_distance = world.distance(c) - half;
      }
      EXPECT_LE(ball, tol) << panda.links()[lc.link].name << ": the obstacle point lies on no voxel";
      EXPECT_NEAR(w.distance, voxel_distance, tol) << panda.links()[lc.link].name;
      EXPECT_NEAR((w.p_link_W - w.p_obstacle_W).norm(), std::abs(w.distance), tol) << panda.links()[lc.link].name;
    }
    if (panda.links()[lc.link].body < 0 || brute > po.query_distance) {  // never reported, or out of reach
      EXPECT_EQ(reported, 1e9) << panda.links()[lc.link].name;
      continue;
    }
    ++links_compared;
    EXPECT_NEAR(reported, brute, tol) << panda.links()[lc.link].name;
  }
  EXPECT_GE(links_compared, 3);
}

}  // namespace
}  // namespace irk::geometry
