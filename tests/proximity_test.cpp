// Link capsules and proximity witnesses against the primitive obstacles and meshes: closed forms,
// brute force over mesh triangles, penetration, culling and the obstacles' motion. Clouds, self
// pairs and real data: proximity_cloud_test; the other link shapes: link_shapes_test.

#include "irk/geometry/proximity.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <utility>

#include "closest_points.hpp"
#include "hull_distance.hpp"
#include "irk/controller.hpp"
#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "robots.hpp"
#include "support/proximity_support.hpp"

namespace irk::geometry {
namespace {

using ::testing::HasSubstr;
using test::CompareMatrices;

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

// The control step of a run, proximity and controller, with pairs in penetration: a plate (a mesh
// obstacle) into the side of the elbow, a box round its axis, and a ball inside the elbow. After its
// first cycles a step allocates no more in penetration than with the same obstacles 0.1 m away: the
// capsule shapes measure a capsule's axis clear of a mesh with FCL's distance and take the radius
// off (no contacts), the box's depth is a closed form, and the ball inside a closed link mesh is
// FCL's distance and the surface's inside test (the contact list, when FCL's collide is needed, is
// kept from call to call). Without FCL nothing is allocated at all; each FCL query of a mesh
// allocates the obstacle's bounding volume (FCL 0.7's computeBV for OBBRSS: getBoundVertices and
// fitn). FCL's collide, which convex and mesh need for the plate and the box in penetration,
// allocates its GJK objects on every call, so those pairs are not here (README, "Geometry").
TEST(Proximity, AControlStepWithPenetratingPairsAllocatesNoMoreThanApart) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  const RobotModel model = test::loadIrk7();
  const Eigen::VectorXd q = test::irk7SampleQ();
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  const int link4 = model.requireLink("irk7_link4");
  const std::vector<LinkCapsule> capsules = linkCapsules(model);
  const auto c4 = std::find_if(capsules.begin(), capsules.end(), [&](const LinkCapsule& c) { return c.link == link4; });
  ASSERT_NE(c4, capsules.end());
  // Points along link4's axis, in the world, and a direction across it.
  const Eigen::Isometry3d& X4 = linkPose(data, link4);
  auto along = [&](double u) { return Eigen::Vector3d(X4 * (c4->capsule.a + u * (c4->capsule.b - c4->capsule.a))); };
  const Eigen::Vector3d axis = (along(1.0) - along(0.0)).normalized();
  const Eigen::Vector3d across = axis.cross(std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).normalized();
  auto plate = std::make_shared<Mesh>();
  plate->vertices = {{-0.05, -0.05, 0}, {0.05, -0.05, 0}, {0.05, 0.05, 0}, {-0.05, 0.05, 0}};
  plate->triangles = {{0, 1, 2}, {0, 2, 3}};
  // The obstacles `away` across the link from where they penetrate it (the plate half the link's
  // radius from its axis).
  auto scene = [&](double away, bool ball_only) {
    Eigen::Isometry3d X_plate = Eigen::Isometry3d::Identity();
    X_plate.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), across).toRotationMatrix();
    X_plate.translation() = along(0.8) + (0.5 * c4->capsule.radius + away) * across;
    std::vector<Obstacle> obstacles = {Obstacle::sphere("ball", 0.002, Motion::fixed(at(along(0.5) + away * across)))};
    if (ball_only) return obstacles;
    obstacles.push_back(Obstacle::fromMesh("plate", plate, Motion::fixed(X_plate)));
    obstacles.push_back(Obstacle::box("box", {0.04, 0.04, 0.04}, Motion::fixed(at(along(0.2) + away * across))));
    return obstacles;
  };
  // The allocations of 50 control steps after 3, and how many of link4's witnesses penetrate.
  auto steps = [&](LinkGeometry kind, const std::vector<Obstacle>& obstacles, int& penetrating) {
    ProximityOptions po;
    po.link_geometry = kind;
    Proximity proximity(model, obstacles, po);
    ControllerOptions co;
    co.vpcm.safety_distance = 0.05;
    Controller controller(model, co);
    TaskReference ref;
    ref.pose = linkPose(data, model.tipLink());
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(model.numJoints());
    std::vector<Witness> witnesses;
    witnesses.reserve(256);
    auto cycle = [&](double t) {  // q stays: every pair stays as it is
      witnesses.clear();
      forwardKinematics(model, data, q);
      proximity.compute(data, t, witnesses);
      for (const Witness& w : witnesses) penetrating += w.link == link4 && w.distance < 0.0;
      qdot = controller.step(q, qdot, ref, witnesses).qdot;
    };
    for (int k = 0; k < 3; ++k) cycle(k * co.dt);
    penetrating = 0;
    test::beginCountingAllocations();
    for (int k = 3; k < 53; ++k) cycle(k * co.dt);
    return test::endCountingAllocations();
  };
  for (const LinkGeometry kind : {LinkGeometry::kCapsule, LinkGeometry::kCapsules, LinkGeometry::kConvex,
                                  LinkGeometry::kExactMeshes, LinkGeometry::kConvexParts}) {
    SCOPED_TRACE(to_string(kind));
    const bool parts = kind == LinkGeometry::kConvexParts;
    const bool ball_only = kind == LinkGeometry::kConvex || kind == LinkGeometry::kExactMeshes || parts;
    int penetrating = 0, apart = 0;
    const long in_penetration = steps(kind, scene(0.0, ball_only), penetrating);
    const long away = steps(kind, scene(0.1, ball_only), apart);
    if (parts) {  // a row a part: the ball may lie in two parts where they overlap
      EXPECT_GE(penetrating, 50);
    } else {
      EXPECT_EQ(penetrating, 50 * static_cast<int>(scene(0.0, ball_only).size()));
    }
    EXPECT_EQ(apart, 0);
    EXPECT_EQ(in_penetration, away);
    if (kind == LinkGeometry::kConvex || parts) EXPECT_EQ(in_penetration, 0);  // no FCL: closed forms only
  }
}

}  // namespace
}  // namespace irk::geometry
