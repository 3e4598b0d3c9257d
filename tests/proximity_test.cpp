// Link capsules and proximity witnesses: closed forms, brute force over mesh vertices and voxel
// centres, FCL's octree query as the reference, penetration, self-collision pairs, real data.

#include "irk/geometry/proximity.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "closest_points.hpp"
#include "hull_distance.hpp"
#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "robots.hpp"

namespace irk::geometry {
namespace {

using ::testing::HasSubstr;
using test::CompareMatrices;

// A one-link robot whose link is a capsule-like cylinder along z (r 0.05, 0.4 long), at the origin.
RobotModel stick() {
  return RobotModel::fromUrdfString(R"(<robot name="stick"><link name="base"/>
    <joint name="j" type="prismatic"><parent link="base"/><child link="bar"/><axis xyz="1 0 0"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <link name="bar"><collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision></link>
  </robot>)");
}

std::vector<Witness> witnessesAt(const RobotModel& model, std::vector<Obstacle> obstacles, double t = 0.0,
                                 ProximityOptions options = {}) {
  options.self_collision = false;
  Proximity proximity(model, std::move(obstacles), options);
  KinematicsData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(model.numJoints()));
  std::vector<Witness> out;
  proximity.compute(data, t, out);
  return out;
}

Eigen::Isometry3d at(const Eigen::Vector3d& p, const Eigen::Vector3d& rotation = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = expSO3(rotation);
  X.translation() = p;
  return X;
}

// Every witness must be consistent: unit normal, points the distance apart along it.
void expectConsistent(const Witness& w) {
  EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-9);
  if (w.distance > 1e-6) {
    EXPECT_TRUE(CompareMatrices(w.p_link_W - w.p_obstacle_W, w.distance * w.normal_W, 1e-6));
  }
}

TEST(LinkCapsules, ContainEveryCollisionPointOfEveryRobot) {
  for (const test::RobotCase& c : test::allRobots()) {
    SCOPED_TRACE(c.name);
    ModelOptions o;
    o.base_link = c.base;
    o.tip_link = c.tip;
    const RobotModel model = RobotModel::fromUrdfFile(c.urdf, o);
    for (const LinkCapsule& lc : linkCapsules(model)) {
      const Link& link = model.links()[lc.link];
      for (const CollisionElement& e : link.collisions) {
        for (const Eigen::Vector3d& p : boundingPoints(e)) ASSERT_LE(lc.capsule.distance(p), 1e-9) << link.name;
      }
      EXPECT_GE(lc.capsule_volume, lc.hull_volume * 0.999) << link.name;
    }
  }
  IRK_SKIPPED_WITHOUT_SHARED("the real robots");
}

TEST(LinkCapsules, CylinderFitsItsOwnCapsuleAndMeshesAreTakenInUrdfAxes) {
  const RobotModel model = stick();
  const std::vector<LinkCapsule> caps = linkCapsules(model);
  ASSERT_EQ(caps.size(), 1u);
  EXPECT_NEAR(caps[0].capsule.radius, 0.05, 1e-3);
  EXPECT_NEAR(std::abs(caps[0].capsule.b.z() - caps[0].capsule.a.z()), 0.4, 2e-3);
  EXPECT_NEAR(caps[0].hull_volume, M_PI * 0.05 * 0.05 * 0.4, 1e-4);
  IRK_REQUIRE_SHARED();
  // COLLADA (visual, Z_UP) and STL (collision) of the same UR5 part overlap; so do glTF and OBJ.
  const std::string ur5 = test::sharedDir() + "/robots/ur5/meshes/";
  const std::string jaco = test::sharedDir() + "/robots/kinova_jaco2_j2s7s300/meshes/";
  for (const auto& [a, b] : {std::pair<std::string, std::string>{ur5 + "visual/upperarm.dae", ur5 + "collision/upperarm.stl"},
                             {ur5 + "visual/wrist1.dae", ur5 + "collision/wrist1.stl"},
                             {jaco + "shoulder.gltf", jaco + "shoulder.obj"}}) {
    auto box = [](const Mesh& m) {
      Eigen::Vector3d lo = m.vertices[0], hi = lo;
      for (const Eigen::Vector3d& v : m.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      return std::make_pair(lo, hi);
    };
    const auto ba = box(loadMesh(a)), bb = box(loadMesh(b));
    EXPECT_TRUE(CompareMatrices(ba.first, bb.first, 2e-3)) << a;
    EXPECT_TRUE(CompareMatrices(ba.second, bb.second, 2e-3)) << a;
  }
  EXPECT_THROW(loadMesh("/no/such.stl"), InputError);
}

TEST(Proximity, SphereAndCapsuleObstaclesMatchClosedForms) {
  const RobotModel model = stick();
  const LinkCapsule cap = linkCapsules(model)[0];
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d c(U(rng), U(rng), 0.2 + U(rng));
    const double R = 0.02 + 0.1 * (U(rng) + 0.5);
    const auto ws = witnessesAt(model, {Obstacle::sphere("s", R, Motion::fixed(at(c)))});
    // Closed form: distance from c to the capsule axis segment, minus both radii.
    const double expected = cap.capsule.distance(c) - R;
    if (expected > 0.6) continue;
    ASSERT_EQ(ws.size(), 1u);
    EXPECT_NEAR(ws[0].distance, expected, 1e-12);
    expectConsistent(ws[0]);
  }
  // Capsule vs capsule against a dense sampling of both axes.
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d X = at({U(rng), U(rng), 0.2 + U(rng)}, {U(rng) * 6, U(rng) * 6, U(rng) * 6});
    const auto ws = witnessesAt(model, {Obstacle::capsule("c", 0.03, 0.3, Motion::fixed(X))});
    double brute = 1e9;
    for (int i = 0; i <= 400; ++i) {
      const Eigen::Vector3d p = cap.capsule.a + (i / 400.0) * (cap.capsule.b - cap.capsule.a);
      for (int j = 0; j <= 400; ++j) {
        brute = std::min(brute, (p - X * Eigen::Vector3d(0, 0, -0.15 + 0.3 * j / 400.0)).norm());
      }
    }
    brute -= cap.capsule.radius + 0.03;
    if (brute > 0.6) continue;
    ASSERT_EQ(ws.size(), 1u);
    EXPECT_NEAR(ws[0].distance, brute, 1e-3);
    EXPECT_LE(ws[0].distance, brute + 1e-9);
    expectConsistent(ws[0]);
  }
}

TEST(Proximity, BoxCylinderAndMeshAgreeWithBruteForce) {
  const RobotModel model = stick();
  const LinkCapsule cap = linkCapsules(model)[0];
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // A box as a mesh of its 12 triangles too, to check the mesh path against the box path.
  const Eigen::Vector3d size(0.2, 0.1, 0.3);
  auto boxMesh = std::make_shared<Mesh>();
  for (int i = 0; i < 8; ++i) {
    boxMesh->vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                   (i & 4 ? 0.5 : -0.5) * size.z());
  }
  for (const auto& t : std::vector<Eigen::Vector3i>{{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                                    {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}}) {
    boxMesh->triangles.push_back(t);
  }
  int checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d X = at({0.4 * U(rng), 0.4 * U(rng), 0.2 + 0.4 * U(rng)}, {3 * U(rng), 3 * U(rng), 3 * U(rng)});
    const auto box = witnessesAt(model, {Obstacle::box("b", size, Motion::fixed(X))});
    const auto mesh = witnessesAt(model, {Obstacle::fromMesh("m", boxMesh, Motion::fixed(X))});
    // Brute force: points on the box's surface grid vs the capsule.
    double brute = 1e9;
    const int n = 40;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (int f = 0; f < 6; ++f) {
          Eigen::Vector3d u(i / double(n) - 0.5, j / double(n) - 0.5, f % 2 ? 0.5 : -0.5);
          Eigen::Vector3d p;
          if (f < 2) p = u;
          else if (f < 4) p = {u.x(), u.z(), u.y()};
          else p = {u.z(), u.x(), u.y()};
          brute = std::min(brute, cap.capsule.distance(X * p.cwiseProduct(size)));
        }
    if (brute < 0.01 || brute > 0.6) continue;  // penetration is checked elsewhere
    ++checked;
    ASSERT_EQ(box.size(), 1u);
    ASSERT_EQ(mesh.size(), 1u);
    EXPECT_NEAR(box[0].distance, brute, 6e-3);
    EXPECT_LE(box[0].distance, brute + 1e-6);
    EXPECT_NEAR(mesh[0].distance, box[0].distance, 1e-6);
    expectConsistent(box[0]);
    expectConsistent(mesh[0]);
    EXPECT_TRUE(CompareMatrices(mesh[0].p_obstacle_W, box[0].p_obstacle_W, 1e-4));
    EXPECT_TRUE(CompareMatrices(mesh[0].normal_W, box[0].normal_W, 1e-3));
    // The witness point on the obstacle lies on the box surface.
    const Eigen::Vector3d local = X.inverse() * box[0].p_obstacle_W;
    EXPECT_NEAR(((local.cwiseAbs() - 0.5 * size).maxCoeff()), 0.0, 1e-6);
    // Cylinder: the brute force over its surface.
    const auto cyl = witnessesAt(model, {Obstacle::cylinder("c", 0.05, 0.3, Motion::fixed(X))});
    double cyl_brute = 1e9;
    for (int i = 0; i < 120; ++i)
      for (int j = 0; j <= 60; ++j) {
        const double phi = 2 * M_PI * i / 120.0;
        cyl_brute = std::min(cyl_brute, cap.capsule.distance(X * Eigen::Vector3d(0.05 * std::cos(phi), 0.05 * std::sin(phi), -0.15 + 0.3 * j / 60.0)));
        for (double z : {-0.15, 0.15}) {
          const double r = 0.05 * j / 60.0;
          cyl_brute = std::min(cyl_brute, cap.capsule.distance(X * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z)));
        }
      }
    if (cyl_brute > 0.01 && cyl_brute < 0.6) {
      ASSERT_EQ(cyl.size(), 1u);
      EXPECT_NEAR(cyl[0].distance, cyl_brute, 4e-3);
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(Proximity, PenetrationGivesAMeaningfulDirectionNeverNaN) {
  const RobotModel model = stick();
  for (const Obstacle& o : {Obstacle::sphere("s", 0.1, Motion::fixed(at({0.02, 0.0, 0.2}))),
                            Obstacle::box("b", {0.1, 0.1, 0.1}, Motion::fixed(at({0.03, 0.0, 0.2}))),
                            Obstacle::cylinder("c", 0.05, 0.2, Motion::fixed(at({0.0, 0.04, 0.2}, {1.5, 0, 0}))),
                            Obstacle::sphere("centre", 0.1, Motion::fixed(at({0.0, 0.0, 0.2})))}) {
    const auto ws = witnessesAt(model, {o});
    ASSERT_EQ(ws.size(), 1u) << o.name;
    EXPECT_LT(ws[0].distance, 0.0) << o.name;
    EXPECT_TRUE(ws[0].normal_W.allFinite()) << o.name;
    EXPECT_NEAR(ws[0].normal_W.norm(), 1.0, 1e-9) << o.name;
    EXPECT_TRUE(ws[0].p_link_W.allFinite() && ws[0].p_obstacle_W.allFinite()) << o.name;
  }
  // The sphere off-centre: the direction pushes the link away from the sphere's centre (−x).
  const auto ws = witnessesAt(model, {Obstacle::sphere("s", 0.1, Motion::fixed(at({0.02, 0.0, 0.2})))});
  EXPECT_LT(ws[0].normal_W.x(), -0.99);
}

// A link whose axis runs into a box or a cylinder: the witness's normal must say how the depth changes. The box
// slides at random velocities; the finite difference of the distance has the sign the witness
// predicts (−nᵀ v_o) and no larger a size (where the deepest point sits on a crease of two faces
// the normal is the normalised combination of both, which underestimates the rate; on one face
// it is exact, about a fifth of these cases). Found by the soak: with one face's normal at a crease, a row could hold while the
// link went deeper.
// The same inside a solid cylinder (mantle and caps; before, FCL's libccd contact, which the soak
// showed deepening while its row held).
class DepthInsideASolid : public ::testing::TestWithParam<ObstacleShape> {};

TEST_P(DepthInsideASolid, ChangesAsTheWitnessNormalSays) {
  const RobotModel model = stick();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0, exact = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const Eigen::Vector3d centre(0.04 * u(rng), 0.04 * u(rng), 0.2 + 0.25 * u(rng));
    const Eigen::Vector3d v(u(rng), u(rng), u(rng));
    const Motion motion = Motion::constantVelocity(at(centre, 0.8 * Eigen::Vector3d(u(rng), u(rng), u(rng))), v,
                                                   Eigen::Vector3d::Zero());
    const Obstacle box = GetParam() == ObstacleShape::kBox ? Obstacle::box("b", {0.1, 0.08, 0.12}, motion)
                                                           : Obstacle::cylinder("c", 0.05, 0.12, motion);
    const double h = 1e-7;
    const auto now = witnessesAt(model, {box}, 0.0), before = witnessesAt(model, {box}, -h), after = witnessesAt(model, {box}, h);
    if (now.size() != 1 || before.size() != 1 || after.size() != 1) continue;
    if (now[0].distance > -0.051) continue;  // the axis itself inside (radius 0.05)
    const double fd = (after[0].distance - before[0].distance) / (2 * h);
    const double predicted = -now[0].normal_W.dot(now[0].obstacle_velocity_W);
    ASSERT_NEAR(now[0].normal_W.norm(), 1.0, 1e-9);
    ++checked;
    if (std::abs(fd) > 1e-6) {
      EXPECT_GE(fd * predicted, 0.0) << "trial " << trial << ": fd " << fd << " predicted " << predicted;
    }
    EXPECT_LE(std::abs(fd), std::abs(predicted) + 1e-5) << "trial " << trial;
    exact += std::abs(fd - predicted) < 1e-5 ? 1 : 0;
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(exact, checked / 10);  // a share of the deepest points lie on one face
}

INSTANTIATE_TEST_SUITE_P(Proximity, DepthInsideASolid, ::testing::Values(ObstacleShape::kBox, ObstacleShape::kCylinder),
                         [](const ::testing::TestParamInfo<ObstacleShape>& info) {
                           return std::string(info.param == ObstacleShape::kBox ? "Box" : "Cylinder");
                         });

TEST(Proximity, FarObstaclesAreCulledAndMotionGivesTheExactPointVelocity) {
  const RobotModel model = stick();
  ProximityOptions o;
  o.self_collision = false;
  const Motion moving = Motion::constantVelocity(at({0.5, 0.0, 0.2}), {-0.1, 0.0, 0.0}, {0.0, 0.0, 0.5});
  Proximity proximity(model, {Obstacle::sphere("far", 0.1, Motion::fixed(at({5, 5, 5}))),
                              Obstacle::box("moving", {0.1, 0.1, 0.1}, moving)}, o);
  KinematicsData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(1));
  std::vector<Witness> out;
  proximity.compute(data, 1.0, out);
  EXPECT_EQ(proximity.stats().pairs_culled, 1);
  ASSERT_EQ(out.size(), 1u);
  // v(p) = v + ω × (p − origin(t)): against the finite difference of the moving point.
  const Eigen::Vector3d p = out[0].p_obstacle_W;
  const Eigen::Vector3d local = moving.pose(1.0).inverse() * p;
  const double h = 1e-6;
  const Eigen::Vector3d fd = (moving.pose(1.0 + h) * local - moving.pose(1.0 - h) * local) / (2 * h);
  EXPECT_TRUE(CompareMatrices(out[0].obstacle_velocity_W, fd, 1e-8));
  // Waypoint motion: constant twist per segment.
  const Motion path = Motion::waypoints({0.0, 2.0}, {at({0, 0, 0}), at({1, 0, 0}, {0, 0, 1})});
  const Eigen::Vector3d q(0.3, 0.2, 0.0);
  const Eigen::Vector3d qlocal = path.pose(1.0).inverse() * q;
  const Eigen::Vector3d fd2 = (path.pose(1.0 + h) * qlocal - path.pose(1.0 - h) * qlocal) / (2 * h);
  EXPECT_TRUE(CompareMatrices(path.pointVelocity(q, 1.0), fd2, 1e-7));
  EXPECT_THROW(Motion::waypoints({1.0, 0.5}, {at({0, 0, 0}), at({1, 0, 0})}), InputError);
  EXPECT_THROW(Obstacle::sphere("bad", -1, Motion::fixed(at({0, 0, 0}))), InputError);
}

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

TEST(Proximity, SelfPairsSkipAdjacentLinksAndHonourTheSrdf) {
  IRK_REQUIRE_SHARED();
  ModelOptions mo;
  mo.tip_link = "panda_hand";
  const RobotModel panda = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", mo);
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
  ModelOptions mo;
  mo.tip_link = "panda_hand";
  const RobotModel panda = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", mo);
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

namespace irk::geometry {
namespace {

using detail::closestOnTriangle;  // tested against sampling in closest_points_test

TEST(Proximity, ExactLinkMeshesAgreeWithBruteForceOverTheirTrianglesAndLieOutsideNoCapsule) {
  IRK_REQUIRE_SHARED();
  ModelOptions mo;
  mo.tip_link = "tool0";
  const RobotModel ur5 = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/ur5/ur5_robot.urdf", mo);
  KinematicsData data(ur5);
  Eigen::VectorXd q(6);
  q << 0.3, -1.0, 1.2, -0.5, 0.4, 0.0;
  forwardKinematics(ur5, data, q);
  const int upper = ur5.requireLink("upper_arm_link");
  const Eigen::Vector3d mid = linkPose(data, upper) * Eigen::Vector3d(0.0, 0.0, 0.25);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // The upper arm's collision mesh, in the world, for the brute force.
  const CollisionElement& element = ur5.links()[upper].collisions.at(0);
  const Mesh mesh = loadMesh(element.mesh_path, element.mesh_scale);
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3d centre = mid + 0.3 * Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
    const double R = 0.03;
    const std::vector<Obstacle> obstacles = {Obstacle::sphere("s", R, Motion::fixed(at(centre)))};
    ProximityOptions exact, capsule;
    exact.link_geometry = LinkGeometry::kExactMeshes;
    exact.self_collision = capsule.self_collision = false;
    Proximity pe(ur5, obstacles, exact), pc(ur5, obstacles, capsule);
    std::vector<Witness> we, wc;
    pe.compute(data, 0.0, we);
    pc.compute(data, 0.0, wc);
    auto of = [&](const std::vector<Witness>& ws) {
      for (const Witness& w : ws) if (w.link == upper) return w.distance;
      return 1e9;
    };
    const double d_exact = of(we), d_capsule = of(wc);
    const Eigen::Isometry3d X = linkPose(data, upper) * element.X_link_geometry;
    double brute = 1e9;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Eigen::Vector3d a = X * mesh.vertices[t.x()], b = X * mesh.vertices[t.y()], c = X * mesh.vertices[t.z()];
      brute = std::min(brute, (closestOnTriangle(centre, a, b, c) - centre).norm() - R);
    }
    if (d_exact > 1e8 || d_exact <= 0.0) continue;
    ++compared;
    EXPECT_NEAR(d_exact, brute, 1e-6);
    EXPECT_GE(d_exact, d_capsule - 1e-9);  // the capsule contains the mesh
  }
  EXPECT_GT(compared, 10);
}


// The nearest of dense samples of every hull triangle: within the sample spacing of the exact
// distance, an independent check of HullDistance (outside points).
double sampledHullDistance(const ConvexHull& hull, const Eigen::Vector3d& p, double& spacing) {
  double best = 1e9;
  spacing = 0.0;
  constexpr int n = 24;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    spacing = std::max({spacing, (b - a).norm() / n, (c - a).norm() / n, (c - b).norm() / n});
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) best = std::min(best, (a + (b - a) * i / n + (c - a) * j / n - p).norm());
    }
  }
  return best;
}

TEST(LinkShapes, HullDistanceAgreesWithDenseSamplesOfTheHullAndIsNegativeInside) {
  const RobotModel model = test::loadIrk7();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int outside = 0, inside = 0;
  for (const LinkCapsule& lc : linkCapsules(model)) {
    const ConvexHull hull = convexHull(linkBoundingPoints(model, lc.link));
    EXPECT_NEAR(hull.volume, lc.hull_volume, 1e-6 * lc.hull_volume + 1e-12) << model.links()[lc.link].name;
    const detail::HullDistance distance(hull);
    const Eigen::Vector3d centre = 0.5 * (lc.capsule.a + lc.capsule.b);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d p = centre + (trial % 2 ? 0.25 : 0.03) * Eigen::Vector3d(U(rng), U(rng), U(rng));
      Eigen::Vector3d nearest;
      const double d = distance.distance(p, 1e9, nearest);
      double spacing = 0;
      const double sampled = sampledHullDistance(hull, p, spacing);
      if (d > 0) {
        ++outside;
        EXPECT_LE(d, sampled + 1e-12);
        EXPECT_GE(d, sampled - spacing);
        EXPECT_NEAR((nearest - p).norm(), d, 1e-12);
        EXPECT_GE(d, lc.capsule.distance(p) - 1e-9);  // the capsule contains the hull
      } else {
        ++inside;
        EXPECT_NEAR(-d, sampled, spacing + 1e-12);  // inside: the nearest face's distance
        EXPECT_LE(lc.capsule.distance(p), 1e-9);
      }
    }
  }
  EXPECT_GT(outside, 20);
  EXPECT_GT(inside, 5);
}

// Points on the convex hull's surface: its vertices and points along every hull edge.
std::vector<Eigen::Vector3d> hullSurfaceSamples(const ConvexHull& hull) {
  std::vector<Eigen::Vector3d> out = hull.vertices;
  for (const Eigen::Vector3i& t : hull.triangles) {
    for (int e = 0; e < 3; ++e) {
      for (int k = 1; k < 16; ++k) out.push_back(hull.vertices[t[e]] + (hull.vertices[t[(e + 1) % 3]] - hull.vertices[t[e]]) * k / 16.0);
    }
  }
  return out;
}

TEST(LinkShapes, SeveralCapsulesPerLinkContainTheHullAndAreTighterThanOne) {
  std::vector<RobotModel> robots;
  robots.push_back(test::loadIrk7());
  if (!test::sharedDir().empty()) {
    ModelOptions panda;
    panda.tip_link = "panda_hand";
    robots.push_back(RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", panda));
    ModelOptions ur5;
    ur5.tip_link = "tool0";
    robots.push_back(RobotModel::fromUrdfFile(test::sharedDir() + "/robots/ur5/ur5_robot.urdf", ur5));
  }
  int split = 0;
  for (const RobotModel& model : robots) {
    const std::vector<LinkCapsule> one = linkCapsules(model);
    const std::vector<LinkCapsule> parts = linkCapsuleParts(model, kMaxCapsulesPerLink, 1.3);
    for (const LinkCapsule& single : one) {
      double total = 0.0;
      std::vector<const LinkCapsule*> mine;
      for (const LinkCapsule& p : parts) {
        if (p.link != single.link) continue;
        mine.push_back(&p);
        total += p.capsule_volume;
      }
      ASSERT_FALSE(mine.empty());
      for (std::size_t k = 0; k < mine.size(); ++k) {  // numbered 0..parts−1, each knowing the count
        EXPECT_EQ(mine[k]->parts, static_cast<int>(mine.size()));
        EXPECT_EQ(mine[k]->part, static_cast<int>(k));
      }
      ASSERT_LE(mine.size(), static_cast<std::size_t>(kMaxCapsulesPerLink));
      EXPECT_LE(total, single.capsule_volume * (1.0 + 1e-12)) << model.links()[single.link].name;
      split += mine.size() > 1;
      // Every point of the hull's surface (so every vertex of the geometry) in some capsule.
      const ConvexHull hull = convexHull(linkBoundingPoints(model, single.link));
      for (const Eigen::Vector3d& x : hullSurfaceSamples(hull)) {
        double inside = 1e9;
        for (const LinkCapsule* p : mine) inside = std::min(inside, p->capsule.distance(x));
        ASSERT_LE(inside, 1e-9) << model.name() << " " << model.links()[single.link].name;
      }
    }
  }
  IRK_SKIPPED_WITHOUT_SHARED("the real robots");  // irk7's links need no split: the count is of the real robots'
  EXPECT_GT(split, 2);
}

TEST(LinkShapes, ConvexWitnessesMatchBruteForceAndTheirNormalsAreTheDistanceGradient) {
  // Link hull vs a sphere (FCL's GJK) and vs a cloud (the voxel index): the distance is the
  // brute-force one over the hull, and moving the link along the normal by e adds e.
  const RobotModel model = test::loadIrk7();
  KinematicsData data(model);
  forwardKinematics(model, data, test::irk7SampleQ());
  const int link = model.requireLink("irk7_link4");
  const Eigen::Isometry3d X_link = linkPose(data, link);
  const ConvexHull hull = convexHull(linkBoundingPoints(model, link, kHullSegments));  // as Proximity's
  const detail::HullDistance distance(hull);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  ProximityOptions convex;
  convex.link_geometry = LinkGeometry::kConvex;
  convex.self_collision = false;
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d centre = X_link * Eigen::Vector3d(0, 0, 0.15) + 0.2 * Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
    const double R = 0.02;
    PointCloud one;
    one.points.emplace_back(centre.cast<float>());
    OccupancyMapOptions mo;
    mo.resolution = 0.01;
    mo.mode = InsertMode::kOccupiedOnly;
    auto map = std::make_shared<OccupancyMap>(mo);
    map->insert(one);
    for (const bool cloud : {false, true}) {
      const Obstacle o = cloud ? Obstacle::fromCloud("c", map, Motion::fixed(Eigen::Isometry3d::Identity()))
                               : Obstacle::sphere("s", R, Motion::fixed(at(centre)));
      Proximity proximity(model, {o}, convex);
      std::vector<Witness> ws;
      proximity.compute(data, 0.0, ws);
      const Witness* w = nullptr;
      for (const Witness& x : ws) if (x.link == link) w = &x;
      if (w == nullptr) continue;
      expectConsistent(*w);
      const Eigen::Vector3d voxel = cloud ? map->occupiedCentres().at(0) : centre;
      const double radius = cloud ? 0.005 : R;
      Eigen::Vector3d nearest;
      const double brute = distance.distance(X_link.inverse() * voxel, 1e9, nearest) - radius;
      double spacing = 0;
      const double sampled = sampledHullDistance(hull, X_link.inverse() * voxel, spacing) - radius;
      if (brute <= 0) continue;
      ++compared;
      EXPECT_NEAR(w->distance, brute, 1e-6) << (cloud ? "cloud" : "sphere");
      EXPECT_NEAR(w->distance, sampled, spacing + 1e-6);
      // The normal is the gradient of the distance in the link's position.
      const double e = 1e-5;
      Eigen::Isometry3d moved = X_link;
      moved.translation() += e * w->normal_W;
      const double after = distance.distance(moved.inverse() * voxel, 1e9, nearest) - radius;
      EXPECT_NEAR(after - brute, e, 1e-7) << (cloud ? "cloud" : "sphere");
    }
  }
  EXPECT_GT(compared, 20);
}

}  // namespace
}  // namespace irk::geometry
