// The simulated depth camera: rays cast in a real MuJoCo scene land on the analytic surfaces of what
// they hit, never behind an occluder; the arm it sees is taken out by the self-filter. Prints the
// cost of a frame (no timing is asserted).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/geometry/self_filter.hpp"
#include "irk/kinematics.hpp"
#include "irk/plant/camera_witnesses.hpp"
#include "irk/plant/depth_camera.hpp"
#include "irk/rotation.hpp"
#include "mujoco_scene.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

// A sphere of radius 0.2 at (0, 0, 0.5) in front of a box of half sizes 0.05 × 0.4 × 0.3 at
// (0.5, 0, 0.5): seen from (-2, 0, 0.5) along +x, the sphere hides the middle of the box's face.
constexpr double kRadius = 0.2;
const Eigen::Vector3d kSphere(0.0, 0.0, 0.5), kBox(0.5, 0.0, 0.5), kBoxHalf(0.05, 0.4, 0.3);
const char* kScene = R"(<mujoco><worldbody>
  <geom type="sphere" size="0.2" pos="0 0 0.5"/>
  <geom type="box" size="0.05 0.4 0.3" pos="0.5 0 0.5"/>
</worldbody></mujoco>)";

MujocoScene forwarded(const std::string& xml) {
  MujocoScene scene = MujocoScene::fromXml(xml);
  mj_forward(scene.model.get(), scene.data.get());
  return scene;
}

double boxDistance(const Eigen::Vector3d& p) {  // unsigned, to the box's surface, from outside or on it
  const Eigen::Vector3d q = (p - kBox).cwiseAbs() - kBoxHalf;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Whether the segment from a to b passes through the sphere's inside (deeper than 1e-6).
bool throughSphere(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double s = std::clamp((kSphere - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + s * d - kSphere).norm() < kRadius - 1e-6;
}

DepthCameraOptions lookingAlongX() {
  DepthCameraOptions o;
  o.position = Eigen::Vector3d(-2.0, 0.0, 0.5);
  o.look_at = Eigen::Vector3d(0.0, 0.0, 0.5);
  o.width = 160, o.height = 120;
  o.horizontal_fov = 0.6;
  return o;
}

TEST(DepthCamera, PointsLieOnTheSurfacesTheyHitAndNoneBehindAnOccluder) {
  const MujocoScene scene = forwarded(kScene);
  DepthCamera camera(lookingAlongX());
  std::vector<Eigen::Vector3f> points;
  ASSERT_GT(camera.capture(scene, 0.0, points), 0u);
  int on_sphere = 0, on_box = 0;
  for (const Eigen::Vector3f& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    const double to_sphere = std::abs((p - kSphere).norm() - kRadius), to_box = boxDistance(p);
    ASSERT_LT(std::min(to_sphere, to_box), 1e-6) << p.transpose();
    if (to_sphere < 1e-6) ++on_sphere;
    if (to_box < 1e-6) {
      ++on_box;
      EXPECT_FALSE(throughSphere(camera.pose().translation(), p)) << "seen through the sphere: " << p.transpose();
      EXPECT_LT(p.x(), kBox.x() - kBoxHalf.x() + 1e-6) << "the box's far side: " << p.transpose();
    }
  }
  EXPECT_GT(on_sphere, 100);
  EXPECT_GT(on_box, 100);
  // The rays that miss everything give no point (no background at max_range).
  EXPECT_LT(points.size(), 160u * 120u);
}

TEST(DepthCamera, RangeLimitsAndSeededNoise) {
  const MujocoScene scene = forwarded(kScene);
  DepthCameraOptions o = lookingAlongX();
  o.max_range = 2.3;  // the sphere's front is at 1.8 m, the box's face at 2.45 m
  DepthCamera near(o);
  std::vector<Eigen::Vector3f> points;
  near.capture(scene, 0.0, points);
  ASSERT_FALSE(points.empty());
  for (const Eigen::Vector3f& p : points) EXPECT_LE((p.cast<double>() - o.position).norm(), 2.3 + 1e-5);
  o.max_range = 5.0;
  o.noise = 0.01;
  DepthCamera noisy(o), again(o);
  std::vector<Eigen::Vector3f> a, b, c;
  noisy.capture(scene, 0.1, a);
  again.capture(scene, 0.1, b);
  noisy.capture(scene, 0.2, c);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a, b) << "the same seed and frame time give the same noise";
  EXPECT_NE(a, c) << "another frame, other noise";
  double sum2 = 0.0;
  for (const Eigen::Vector3f& p : a) {
    const Eigen::Vector3d q = p.cast<double>();
    const double e = std::min(std::abs((q - kSphere).norm() - kRadius), boxDistance(q));
    sum2 += e * e;
  }
  EXPECT_LT(std::sqrt(sum2 / a.size()), 0.02);  // about σ (a grazing ray's error is less)
}

TEST(DepthCamera, OptionsOutsideTheRangeTableAreRefusedByName) {
  const auto refused = [](DepthCameraOptions o, const std::string& words) {
    try {
      DepthCamera camera(o);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), words);
    }
  };
  DepthCameraOptions o;
  o.width = 0;
  refused(o, "DepthCameraOptions.width: expected a value in [1, 4096], got 0");
  o = {};
  o.horizontal_fov = 3.2;
  refused(o, "DepthCameraOptions.horizontal_fov: expected a value in [0.001, 3.1], got 3.2");
  o = {};
  o.min_range = 2.0, o.max_range = 1.0;
  refused(o, "DepthCameraOptions.max_range: expected more than min_range (2 m), got 1");
  o = {};
  o.rpy = Eigen::Vector3d(0.0, 90.0, 0.0);
  refused(o, "DepthCameraOptions.rpy: item 2: 90 is beyond ±2π rad (degrees? rpy is in radians)");
  o = {};
  o.look_at = o.position;
  refused(o, "DepthCameraOptions.look_at: (2, 0, 1) is the camera's own position, which gives no direction to look in");
  o = {};
  o.noise = std::nan("");
  refused(o, "DepthCameraOptions.noise: expected a finite number, got nan");
  o = {};
  o.position.y() = INFINITY;
  refused(o, "DepthCameraOptions.position: expected finite coordinates, got (2, inf, 1)");
  o = {};
  o.rate = 0.0;
  refused(o, "DepthCameraOptions.rate: expected a value in [0.001, 10000], got 0");
}

// Looking straight down or up (the view along the world's z, where "up" is the world's +x): a
// rotation, and the rays go where it looks.
TEST(DepthCamera, LookingStraightDownIsAPose) {
  for (const double dz : {-1.0, 1.0}) {
    DepthCameraOptions o;
    o.position = Eigen::Vector3d(0.0, 0.0, 1.0);
    o.look_at = Eigen::Vector3d(0.0, 0.0, 1.0 + dz);
    const Eigen::Isometry3d X = o.pose();
    EXPECT_TRUE(X.matrix().allFinite());
    EXPECT_NEAR((X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
    EXPECT_NEAR(X.linear().col(0).z(), dz, 1e-12);
  }
  const MujocoScene scene = forwarded("<mujoco><worldbody><geom type='plane' size='2 2 0.1'/></worldbody></mujoco>");
  DepthCameraOptions o;
  o.position = Eigen::Vector3d(0.3, -0.2, 1.0);
  o.look_at = Eigen::Vector3d(0.3, -0.2, 0.0);
  DepthCamera camera(o);
  std::vector<Eigen::Vector3f> points;
  EXPECT_EQ(camera.capture(scene, 0.0, points), 160u * 120u) << "every ray meets the floor";
  for (const Eigen::Vector3f& p : points) EXPECT_NEAR(p.z(), 0.0, 1e-6);
}

// irk7's collision primitives as static MuJoCo geoms at the link poses of q, and a sphere beside it.
std::string armScene(const RobotModel& model, const KinematicsData& data, const Eigen::Vector3d& ball, double r) {
  std::ostringstream xml;
  xml.precision(17);
  xml << "<mujoco><worldbody>\n";
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const CollisionElement& e : model.links()[l].collisions) {
      const Eigen::Isometry3d X = linkPose(data, static_cast<int>(l)) * e.X_link_geometry;
      const Eigen::Quaterniond quat(X.linear());
      xml << "<geom pos='" << X.translation().transpose() << "' quat='" << quat.w() << " " << quat.x() << " "
          << quat.y() << " " << quat.z() << "' ";
      if (e.type == GeometryType::kSphere) xml << "type='sphere' size='" << e.size.x() << "'/>\n";
      if (e.type == GeometryType::kBox) xml << "type='box' size='" << (0.5 * e.size).transpose() << "'/>\n";
      if (e.type == GeometryType::kCylinder) xml << "type='cylinder' size='" << e.size.x() << " " << 0.5 * e.size.y() << "'/>\n";
    }
  }
  xml << "<geom type='sphere' size='" << r << "' pos='" << ball.transpose() << "'/>\n</worldbody></mujoco>";
  return xml.str();
}

// irk7's links at the configuration the self-filter's camera sees (armCamera).
KinematicsData seenArm(const RobotModel& model) {
  KinematicsData data(model);
  Eigen::VectorXd q(model.numJoints());
  q << 0.3, -0.5, 0.2, 1.5, -0.3, 0.8, 0.1;
  forwardKinematics(model, data, q);
  return data;
}

DepthCameraOptions armCamera() {
  DepthCameraOptions o;
  o.position = Eigen::Vector3d(2.0, 1.5, 1.2);
  o.look_at = Eigen::Vector3d(0.0, 0.0, 0.5);
  o.horizontal_fov = 1.2;
  return o;
}

TEST(DepthCamera, TheSelfFilterTakesOutTheArmItSeesAndKeepsTheObstacle) {
  const RobotModel model = RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf");
  const KinematicsData data = seenArm(model);
  const Eigen::Vector3d ball(0.6, 0.6, 0.4);
  const double r = 0.1;
  const MujocoScene scene = forwarded(armScene(model, data, ball, r));
  DepthCamera camera(armCamera());
  std::vector<Eigen::Vector3f> points;
  camera.capture(scene, 0.0, points);
  std::size_t on_ball = 0;
  for (const Eigen::Vector3f& p : points) on_ball += std::abs((p.cast<double>() - ball).norm() - r) < 1e-5;
  ASSERT_GT(on_ball, 50u);
  ASSERT_GT(points.size() - on_ball, 200u) << "the camera sees the arm";
  geometry::SelfFilter filter(model, {});
  const std::size_t removed = filter.apply(data, points);
  EXPECT_GT(removed, 200u);
  EXPECT_EQ(points.size(), on_ball) << "every point of the arm removed, the ball's kept";
}

// The nearest obstacle witness (self-collision pairs left out); 1e9 when there is none.
double nearestObstacle(const std::vector<Witness>& w) {
  double d = 1e9;
  for (const Witness& x : w) {
    if (x.other_link < 0) d = std::min(d, x.distance);
  }
  return d;
}

// The camera as the run's only knowledge of the world: a sphere in the MuJoCo scene, seen from
// beside the arm, becomes witnesses whose distance is the arm's to the sphere within a voxel; the
// next step in the same frame casts no rays; a frame with the sphere gone empties the map.
TEST(DepthCamera, CameraWitnessesMeasureTheArmAgainstWhatTheCameraSees) {
  const RobotModel model = RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf");
  KinematicsData data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  const Eigen::Vector3d centre(0.45, 0.0, 0.6);
  const double r = 0.1;
  std::ostringstream xml;
  xml << "<mujoco><worldbody><body name='ball' mocap='true' pos='" << centre.transpose()
      << "'><geom type='sphere' size='" << r << "'/></body></worldbody></mujoco>";
  MujocoScene scene = forwarded(xml.str());
  geometry::ProximityOptions po;
  po.query_distance = 1.0;
  // The truth: the same arm against the exact sphere.
  geometry::Proximity exact(model, {geometry::Obstacle::sphere("ball", r, geometry::Motion::fixed([&] {
                                      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                                      X.translation() = centre;
                                      return X;
                                    }()))},
                            po);
  std::vector<Witness> w;
  exact.compute(data, 0.0, w);
  ASSERT_FALSE(w.empty());
  const double truth = nearestObstacle(w);

  geometry::OccupancyMapOptions mo;
  mo.resolution = 0.01;
  mo.mode = geometry::InsertMode::kOccupiedOnly;
  geometry::Proximity seen(model,
                           {geometry::Obstacle::fromCloud("camera", std::make_shared<geometry::OccupancyMap>(mo),
                                                          geometry::Motion::fixed(Eigen::Isometry3d::Identity()))},
                           po);
  geometry::CloudFrames frames(seen, 0, mo, geometry::SelfFilter(model, {}));
  DepthCameraOptions o;
  o.position = Eigen::Vector3d(0.0, -0.6, 0.6);  // beside the arm, seeing the sphere's side that faces it
  o.look_at = centre;
  o.rate = 10.0;
  DepthCamera camera(o);
  CameraFrameLog log;
  const WitnessProvider provider = cameraWitnessProvider(camera, scene, frames, seen, &log);
  w.clear();  // the proximity appends
  provider(0.0, model, data, w);
  ASSERT_EQ(log.frames.size(), 1u);
  EXPECT_GT(log.frames[0].update.points, 100u);
  const double measured = nearestObstacle(w);
  ASSERT_LT(truth, 0.3) << "the sphere is near the arm";
  EXPECT_NEAR(measured, truth, 0.01) << "within half a voxel's diagonal (1 cm voxels)";
  provider(0.05, model, data, w);
  EXPECT_EQ(log.frames.size(), 1u) << "the same frame: no rays";
  // The ball moves out of view: the next frame sees nothing, and the map is empty.
  scene.data->mocap_pos[0] = 50.0;
  mj_forward(scene.model.get(), scene.data.get());
  w.clear();
  provider(0.1, model, data, w);
  ASSERT_EQ(log.frames.size(), 2u);
  EXPECT_EQ(nearestObstacle(w), 1e9) << "nothing seen, nothing measured";
  EXPECT_EQ(log.frames[1].update.points, 0u);
  EXPECT_EQ(frames.map()->numOccupied(), 0u);
}

// What a camera run measures the arm against: a map of 2 cm voxels that the camera's frames
// feed, self-filtered (the frames go to `seen`'s one obstacle).
struct SeenMap {
  static geometry::OccupancyMapOptions mapOptions() {
    geometry::OccupancyMapOptions mo;
    mo.resolution = 0.02;
    mo.mode = geometry::InsertMode::kOccupiedOnly;
    return mo;
  }
  explicit SeenMap(const RobotModel& model)
      : seen(model,
             {geometry::Obstacle::fromCloud("camera", std::make_shared<geometry::OccupancyMap>(mapOptions()),
                                            geometry::Motion::fixed(Eigen::Isometry3d::Identity()))},
             {}),
        frames(seen, 0, mapOptions(), geometry::SelfFilter(model, {})) {}
  geometry::Proximity seen;
  geometry::CloudFrames frames;
};

// The log of a camera that sees the arm: each frame's kept points (after the self-filter) and the
// points the filter removed, each every k-th in the camera's order and at most kCameraLogPoints;
// the kept ones off the padded arm, the removed ones on it; frame after frame in one array, which
// a new run (t = 0) empties.
TEST(DepthCamera, TheLogHoldsEachFramesKeptAndSelfFilteredPointsCapped) {
  const RobotModel model = RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf");
  const KinematicsData data = seenArm(model);
  const MujocoScene scene = forwarded(armScene(model, data, Eigen::Vector3d(0.6, 0.6, 0.4), 0.1));
  SeenMap map(model);
  geometry::SelfFilter filter(model, {});
  for (const int width : {160, 480}) {
    SCOPED_TRACE(width);
    DepthCameraOptions o = armCamera();
    o.width = width, o.height = width * 3 / 4;
    DepthCamera camera(o);
    CameraFrameLog log;
    const WitnessProvider provider = cameraWitnessProvider(camera, scene, map.frames, map.seen, &log);
    std::vector<Witness> w;
    provider(0.0, model, data, w);
    provider(0.1, model, data, w);
    ASSERT_EQ(log.frames.size(), 2u);
    EXPECT_EQ(log.camera.width, width);
    for (const CameraFrameLog::Entry& e : log.frames) {
      const std::size_t kept = e.update.points - e.update.filtered;
      ASSERT_GT(e.update.filtered, 200u) << "the camera sees the arm";
      auto sampled = [](std::size_t n) {
        const std::size_t step = std::max<std::size_t>(1, (n + kCameraLogPoints - 1) / kCameraLogPoints);
        return (n + step - 1) / step;
      };
      EXPECT_EQ(e.kept, sampled(kept));
      EXPECT_EQ(e.filtered, sampled(e.update.filtered));
      EXPECT_LE(e.kept, kCameraLogPoints);
      EXPECT_LE(e.filtered, kCameraLogPoints);
      if (width == 480) EXPECT_GT(e.update.filtered, kCameraLogPoints) << "the cap binds";
      EXPECT_TRUE(e.X_W_camera.isApprox(camera.pose()));
      for (std::size_t p = e.begin; p < e.begin + e.kept; ++p)
        EXPECT_FALSE(filter.contains(data, log.points[p].cast<double>()));
      for (std::size_t p = e.begin + e.kept; p < e.begin + e.kept + e.filtered; ++p) {
        EXPECT_TRUE(filter.contains(data, log.points[p].cast<double>()));
      }
    }
    EXPECT_EQ(log.frames[1].begin, log.frames[0].kept + log.frames[0].filtered);
    EXPECT_EQ(log.points.size(), log.frames[1].begin + log.frames[1].kept + log.frames[1].filtered);
    provider(0.0, model, data, w);
    EXPECT_EQ(log.frames.size(), 1u);
    EXPECT_EQ(log.points.size(), log.frames[0].kept + log.frames[0].filtered);
  }
}

// A log reserved for its frames costs a frame no allocation: a frame allocates as much with the
// log (kept and self-filtered points sampled into it) as without one (the map it builds).
TEST(DepthCamera, AReservedLogAllocatesNothingInAFrame) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  const RobotModel model = RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf");
  const KinematicsData data = seenArm(model);
  const MujocoScene scene = forwarded(armScene(model, data, Eigen::Vector3d(0.6, 0.6, 0.4), 0.1));
  auto frameAllocations = [&](CameraFrameLog* log) {
    SeenMap map(model);
    DepthCamera camera(armCamera());
    const WitnessProvider provider = cameraWitnessProvider(camera, scene, map.frames, map.seen, log);
    std::vector<Witness> w;
    w.reserve(1000);
    provider(0.0, model, data, w);
    w.clear();
    test::beginCountingAllocations();
    provider(0.1, model, data, w);
    return test::endCountingAllocations();
  };
  CameraFrameLog log;
  log.reserve(2);
  const long with_log = frameAllocations(&log);
  ASSERT_EQ(log.frames.size(), 2u);
  ASSERT_GT(log.frames[1].kept + log.frames[1].filtered, 0u);
  EXPECT_EQ(with_log, frameAllocations(nullptr));
}

// After the first frame a capture allocates nothing (its points are written into the memory of the
// first), noise and all.
TEST(DepthCamera, ACaptureAfterTheFirstAllocatesNothing) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  const MujocoScene scene = forwarded(kScene);
  DepthCameraOptions o = lookingAlongX();
  o.noise = 0.001;
  DepthCamera camera(o);
  std::vector<Eigen::Vector3f> points;
  camera.capture(scene, 0.0, points);
  test::beginCountingAllocations();
  const std::size_t n = camera.capture(scene, 1.0 / 30.0, points);
  EXPECT_EQ(test::endCountingAllocations(), 0);
  EXPECT_GT(n, 0u);
}

// The cost of a frame (printed; not asserted): a table of spheres, boxes and capsules.
TEST(DepthCamera, CostOfAFrame) {
  std::ostringstream xml;
  xml << "<mujoco><worldbody><geom type='plane' size='5 5 0.1'/>";
  for (int k = 0; k < 20; ++k) {
    xml << "<geom type='" << (k % 3 == 0 ? "sphere" : k % 3 == 1 ? "box" : "capsule") << "' size='0.05 0.05 0.05' pos='"
        << 0.1 * (k % 5) << " " << 0.1 * (k / 5) << " 0.3'/>";
  }
  xml << "</worldbody></mujoco>";
  const MujocoScene scene = forwarded(xml.str());
  for (const auto& [w, h] : {std::pair{80, 60}, std::pair{160, 120}, std::pair{320, 240}}) {
    DepthCameraOptions o;
    o.position = Eigen::Vector3d(1.5, 1.5, 1.5);
    o.look_at = Eigen::Vector3d(0.2, 0.15, 0.3);
    o.width = w, o.height = h;
    DepthCamera camera(o);
    std::vector<Eigen::Vector3f> points;
    camera.capture(scene, 0.0, points);
    const int frames = 10;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < frames; ++k) camera.capture(scene, k / 30.0, points);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / frames;
    std::printf("depth camera %dx%d, %d geoms: %.0f us a frame (%zu points)\n", w, h, scene.model->ngeom, us, points.size());
  }
}

// The cost of a frame of meshes (printed): the Panda's eight collision meshes from ../shared in a
// row, as MuJoCo reads them (STL), in view of a 160 × 120 camera.
TEST(DepthCamera, CostOfAFrameOfMeshes) {
  IRK_REQUIRE_SHARED();
  std::vector<MujocoScene::MemoryFile> files;
  std::ostringstream xml;
  xml << "<mujoco><asset>";
  for (int k = 0; k < 8; ++k) {
    const std::string name = "link" + std::to_string(k) + ".stl";
    std::ifstream in(test::sharedDir() + "/robots/panda/meshes/collision/" + name, std::ios::binary);
    files.emplace_back(name, std::string(std::istreambuf_iterator<char>(in), {}));
    xml << "<mesh name='m" << k << "' file='" << name << "'/>";
  }
  xml << "</asset><worldbody>";
  for (int k = 0; k < 8; ++k) xml << "<geom type='mesh' mesh='m" << k << "' pos='0 " << 0.25 * k - 0.9 << " 0.3'/>";
  xml << "</worldbody></mujoco>";
  MujocoScene scene = MujocoScene::fromXml(xml.str(), files);
  mj_forward(scene.model.get(), scene.data.get());
  DepthCameraOptions o;
  o.position = Eigen::Vector3d(1.8, 0.0, 0.6);
  o.look_at = Eigen::Vector3d(0.0, 0.0, 0.4);
  DepthCamera camera(o);
  std::vector<Eigen::Vector3f> points;
  camera.capture(scene, 0.0, points);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 5; ++k) camera.capture(scene, k / 30.0, points);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / 5;
  std::printf("depth camera 160x120, %d Panda meshes (%d faces): %.0f us a frame (%zu points)\n", scene.model->nmesh,
              scene.model->nmeshface, us, points.size());
  EXPECT_GT(points.size(), 500u);
}

}  // namespace
}  // namespace irk
