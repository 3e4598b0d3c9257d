// Every obstacle shape against every link shape (capsule, capsules, convex, mesh, convex_parts): each witness's
// points lie on the link and on the obstacle, the distance apart, its normal is the unit vector
// from the obstacle's point to the link's, and the distance is the brute force's over sampled
// surface points. (FCL 0.7 answers a sphere against a mesh in each object's own frame: a
// witness there had its points decimetres off both shapes.) And a ball pressed into a link's
// face: the depth and the way out.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include <unistd.h>

#include "closest_points.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/rotation.hpp"
#include "support/test_support.hpp"

namespace irk::geometry {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using detail::closestOnTriangle;

Eigen::Isometry3d at(const Vector3d& p, const Vector3d& rotation) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = expSO3(rotation);
  X.translation() = p;
  return X;
}

struct Triangles {
  std::vector<Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
};

// A convex frustum (its hull is itself): a 0.1 × 0.06 base, a 0.06 × 0.04 top, 0.3 high, centred.
Triangles frustum() {
  Triangles t;
  for (int i = 0; i < 8; ++i) {
    const bool top = i & 4;
    t.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * (top ? 0.06 : 0.1), (i & 2 ? 0.5 : -0.5) * (top ? 0.04 : 0.06),
                            top ? 0.15 : -0.15);
  }
  t.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return t;
}

// A one-joint robot whose moving link is the frustum as an OBJ mesh, placed off its link origin.
struct FrustumRobot {
  fs::path dir = fs::temp_directory_path() / ("irk_proximity_witness_" + std::to_string(::getpid()));
  Eigen::Isometry3d X_link_mesh = at({0.01, -0.02, 0.2}, {0.3, -0.2, 0.5});
  RobotModel model;

  FrustumRobot() : model(load()) {}
  RobotModel load() {
    fs::create_directories(dir);
    std::ofstream obj(dir / "frustum.obj");
    const Triangles t = frustum();
    for (const Vector3d& v : t.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const Eigen::Vector3i& f : t.faces) obj << "f " << f.x() + 1 << " " << f.y() + 1 << " " << f.z() + 1 << "\n";
    obj.close();
    const Vector3d rpy = X_link_mesh.linear().eulerAngles(2, 1, 0).reverse();  // URDF: R = Rz(y) Ry(p) Rx(r)
    std::ostringstream urdf;
    urdf << R"(<robot name="frustum"><link name="base"/>
      <joint name="j" type="prismatic"><parent link="base"/><child link="bar"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <link name="bar"><collision><origin xyz=")"
         << X_link_mesh.translation().transpose() << R"(" rpy=")" << rpy.transpose() << R"("/>
        <geometry><mesh filename=")"
         << (dir / "frustum.obj").string() << R"("/></geometry></collision></link></robot>)";
    return RobotModel::fromUrdfString(urdf.str());
  }
  ~FrustumRobot() { fs::remove_all(dir); }
  // The link's triangles in the world as the model read them (the joint at 0: the link frame is
  // the world's).
  Triangles world() const {
    const CollisionElement& e = model.links()[model.requireLink("bar")].collisions.at(0);
    const Mesh mesh = loadMesh(e.mesh_path, e.mesh_scale);
    Triangles t{mesh.vertices, mesh.triangles};
    for (Vector3d& v : t.vertices) v = e.X_link_geometry * v;
    return t;
  }
};

double toTriangles(const Triangles& t, const Vector3d& p) {
  double best = 1e9;
  for (const Eigen::Vector3i& f : t.faces) {
    best = std::min(best, (closestOnTriangle(p, t.vertices[f.x()], t.vertices[f.y()], t.vertices[f.z()]) - p).norm());
  }
  return best;
}

// Points on every triangle, `n` steps along each edge; returns the longest step (the spacing).
double sampleTriangles(const Triangles& t, int n, std::vector<Vector3d>& out) {
  double spacing = 0.0;
  for (const Eigen::Vector3i& f : t.faces) {
    const Vector3d &a = t.vertices[f.x()], &b = t.vertices[f.y()], &c = t.vertices[f.z()];
    spacing = std::max({spacing, (b - a).norm() / n, (c - a).norm() / n, (c - b).norm() / n});
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) out.push_back(a + (b - a) * i / n + (c - a) * j / n);
    }
  }
  return spacing;
}

Triangles boxTriangles(const Vector3d& size, const Eigen::Isometry3d& X) {
  Triangles t;
  for (int i = 0; i < 8; ++i) {
    t.vertices.push_back(X * Vector3d((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z()));
  }
  t.faces = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
             {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  return t;
}

// An obstacle for the brute force: balls (samples with a radius, exact when the spacing is 0) or
// surface points, and the distance of a point to its surface.
struct Target {
  Obstacle obstacle;
  std::vector<Vector3d> samples;
  double radius = 0.0, spacing = 0.0;
  std::function<double(const Vector3d&)> surface;
};

double segmentDistance(const Vector3d& a, const Vector3d& b, const Vector3d& p) {
  const double u = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + u * (b - a) - p).norm();
}

Target sphereTarget(const Eigen::Isometry3d& X) {
  Target t{Obstacle::sphere("sphere", 0.04, Motion::fixed(X)), {X.translation()}, 0.04, 0.0, {}};
  t.surface = [c = X.translation()](const Vector3d& p) { return std::abs((p - c).norm() - 0.04); };
  return t;
}

Target boxTarget(const Eigen::Isometry3d& X) {
  const Vector3d size(0.12, 0.07, 0.05);
  Target t{Obstacle::box("box", size, Motion::fixed(X)), {}, 0.0, 0.0, {}};
  const Triangles tri = boxTriangles(size, X);
  t.spacing = sampleTriangles(tri, 30, t.samples);
  t.surface = [tri](const Vector3d& p) { return toTriangles(tri, p); };
  return t;
}

Target cylinderTarget(const Eigen::Isometry3d& X) {
  const double r = 0.03, h = 0.1;
  Target t{Obstacle::cylinder("cylinder", r, h, Motion::fixed(X)), {}, 0.0, 0.0, {}};
  const int n = 120, m = 60;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * M_PI * i / n;
    for (int j = 0; j <= m; ++j) {
      t.samples.push_back(X * Vector3d(r * std::cos(phi), r * std::sin(phi), -0.5 * h + h * j / m));
      for (const double z : {-0.5 * h, 0.5 * h}) t.samples.push_back(X * Vector3d(r * j / m * std::cos(phi), r * j / m * std::sin(phi), z));
    }
  }
  t.spacing = std::max(2 * M_PI * r / n, h / m);
  t.surface = [X, r, h](const Vector3d& p) {
    const Vector3d l = X.inverse() * p;
    const double dr = std::hypot(l.x(), l.y()) - r, dz = std::abs(l.z()) - 0.5 * h;
    return dr > 0 || dz > 0 ? std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) : -std::max(dr, dz);
  };
  return t;
}

Target capsuleTarget(const Eigen::Isometry3d& X) {
  const double r = 0.025, length = 0.12;
  Target t{Obstacle::capsule("capsule", r, length, Motion::fixed(X)), {}, r, length / 400, {}};
  const Vector3d a = X * Vector3d(0, 0, -0.5 * length), b = X * Vector3d(0, 0, 0.5 * length);
  for (int i = 0; i <= 400; ++i) t.samples.push_back(a + (b - a) * i / 400.0);
  t.surface = [a, b, r](const Vector3d& p) { return std::abs(segmentDistance(a, b, p) - r); };
  return t;
}

Target meshTarget(const Eigen::Isometry3d& X) {
  auto mesh = std::make_shared<Mesh>();
  const Triangles tetra{{{0, 0, 0}, {0.1, 0, 0}, {0, 0.08, 0}, {0.01, 0.02, 0.09}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
  mesh->vertices = tetra.vertices;
  mesh->triangles = tetra.faces;
  Triangles world = tetra;
  for (Vector3d& v : world.vertices) v = X * v;
  Target t{Obstacle::fromMesh("mesh", mesh, Motion::fixed(X)), {}, 0.0, 0.0, {}};
  t.spacing = sampleTriangles(world, 40, t.samples);
  t.surface = [world](const Vector3d& p) { return toTriangles(world, p); };
  return t;
}

// A 3 × 3 patch of 2 cm voxels. The voxel index (capsule, capsules, convex) measures each voxel as
// the ball of half the resolution about its centre; FCL's octree (mesh) as its cube.
Target cloudTarget(const Eigen::Isometry3d& X, bool cubes) {
  PointCloud cloud;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) cloud.points.emplace_back(0.011f + 0.02f * i, 0.011f + 0.02f * j, 0.011f + 0.004f * i * j);
  }
  OccupancyMapOptions o;
  o.resolution = 0.02;
  o.mode = InsertMode::kOccupiedOnly;
  auto map = std::make_shared<OccupancyMap>(o);
  map->insert(cloud);
  std::vector<Vector3d> centres = map->occupiedCentres();
  for (Vector3d& c : centres) c = X * c;
  Target t{Obstacle::fromCloud("cloud", map, Motion::fixed(X)), {}, 0.0, 0.0, {}};
  if (!cubes) {
    t.samples = centres;
    t.radius = 0.01;
    t.surface = [centres](const Vector3d& p) {
      double best = 1e9;
      for (const Vector3d& c : centres) best = std::min(best, std::abs((p - c).norm() - 0.01));
      return best;
    };
    return t;
  }
  std::vector<Triangles> boxes;
  for (const Vector3d& c : centres) {
    Eigen::Isometry3d cube = X;  // the cube of a voxel: axis-aligned in the cloud's frame
    cube.translation() = c;
    boxes.push_back(boxTriangles(Vector3d::Constant(0.02), cube));
    t.spacing = sampleTriangles(boxes.back(), 20, t.samples);
  }
  t.surface = [boxes](const Vector3d& p) {  // a point on the union's surface lies on some cube's
    double best = 1e9;
    for (const Triangles& b : boxes) best = std::min(best, toTriangles(b, p));
    return best;
  };
  return t;
}

// The distance from p to the surface of the nearest convex part of the model's links (brute force
// over the parts' triangles); `inside_negative`: −1 inside a part.
double toParts(const std::vector<LinkParts>& parts, const Vector3d& p, bool inside_negative) {
  double best = 1e9;
  for (const LinkParts& link : parts) {
    for (const ConvexPart& part : link.parts) {
      const Triangles t{part.hull.vertices, part.hull.triangles};
      bool inside = true;
      for (const Eigen::Vector3i& f : t.faces) {
        const Vector3d& a = t.vertices[f.x()];
        inside = inside && (t.vertices[f.y()] - a).cross(t.vertices[f.z()] - a).dot(p - a) < 0.0;
      }
      if (inside && inside_negative) return -1.0;
      best = std::min(best, toTriangles(t, p));
    }
  }
  return best;
}

// Every obstacle shape, placed around `centre` at random, against the link of `model` as `kind`
// measures it: its capsules, or (convex, mesh) `link_triangles`, a convex mesh that is its own hull.
// Clouds through `cloud_query` (FCL's octree measures voxels as cubes).
void expectWitnessesOfEveryShape(const RobotModel& model, const Vector3d& centre, LinkGeometry kind,
                                 const Triangles& link_triangles, CloudQuery cloud_query = CloudQuery::kVoxelIndex) {
  ProximityOptions options;
  options.link_geometry = kind;
  options.cloud_query = cloud_query;
  options.self_collision = false;
  options.query_distance = 1.0;
  KinematicsData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(1));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::map<std::string, int> checked;
  const std::vector<LinkParts> parts = kind == LinkGeometry::kConvexParts ? linkConvexParts(model) : std::vector<LinkParts>{};
  for (int trial = 0; trial < 8; ++trial) {
    const Vector3d direction = Vector3d(U(rng), U(rng), 0.6 * U(rng)).normalized();
    const Eigen::Isometry3d X = at(centre + (0.16 + 0.06 * U(rng)) * direction, {2 * U(rng), 2 * U(rng), 2 * U(rng)});
    for (const Target& target : {sphereTarget(X), boxTarget(X), cylinderTarget(X), capsuleTarget(X), meshTarget(X),
                                 cloudTarget(X, kind == LinkGeometry::kExactMeshes || cloud_query == CloudQuery::kFclOctree)}) {
      const std::string what = std::string(to_string(kind)) + " x " + target.obstacle.name + ", trial " + std::to_string(trial);
      if (kind == LinkGeometry::kExactMeshes && target.obstacle.shape == ObstacleShape::kPointCloud) {
        // FCL's octree against link meshes: hundreds of ms a query, refused before any run.
        EXPECT_THROW(Proximity refused(model, {target.obstacle}, options), InputError) << what;
        continue;
      }
      Proximity proximity(model, {target.obstacle}, options);
      std::vector<Witness> ws;
      proximity.compute(data, 0.0, ws);
      // The link as measured: its capsules, its convex parts' triangles, or its triangles (its hull
      // is itself).
      const bool round = kind == LinkGeometry::kCapsule || kind == LinkGeometry::kCapsules;
      auto toLink = [&](const Vector3d& p) {
        if (kind == LinkGeometry::kConvexParts) return toParts(parts, p, true);
        if (!round) return toTriangles(link_triangles, p);
        double best = 1e9;
        for (const LinkCapsule& c : proximity.capsules()) best = std::min(best, c.capsule.distance(p));
        return best;
      };
      auto onLink = [&](const Vector3d& p) {
        if (kind == LinkGeometry::kConvexParts) return toParts(parts, p, false);
        if (!round) return toTriangles(link_triangles, p);
        double best = 1e9;
        for (const LinkCapsule& c : proximity.capsules()) best = std::min(best, std::abs(c.capsule.distance(p)));
        return best;
      };
      double brute = 1e9;
      for (const Vector3d& s : target.samples) brute = std::min(brute, toLink(s) - target.radius);
      if (brute < 0.01) continue;  // apart only
      ASSERT_FALSE(ws.empty()) << what;
      double nearest = 1e9;
      for (const Witness& w : ws) {
        nearest = std::min(nearest, w.distance);
        ASSERT_GT(w.distance, 0.0) << what;
        const Vector3d between = w.p_link_W - w.p_obstacle_W;
        EXPECT_NEAR(between.norm(), w.distance, 1e-6) << what;
        EXPECT_TRUE(test::CompareMatrices(w.normal_W, between.normalized(), 1e-6)) << what;
        EXPECT_LE(onLink(w.p_link_W), 1e-6) << what << ": the link's point is off the link";
        EXPECT_LE(target.surface(w.p_obstacle_W), 1e-6) << what << ": the obstacle's point is off the obstacle";
      }
      // The exact distance is at most the sampled one, and less by no more than the samples' spacing.
      EXPECT_LE(nearest, brute + 1e-6) << what;
      EXPECT_GE(nearest, brute - target.spacing - 1e-6) << what;
      ++checked[target.obstacle.name];
    }
  }
  for (const char* name : {"sphere", "box", "cylinder", "capsule", "mesh", "cloud"}) {
    if (kind == LinkGeometry::kExactMeshes && std::string(name) == "cloud") continue;  // refused (above)
    EXPECT_GE(checked[name], 5) << name;
  }
}

class WitnessOfEveryPair : public ::testing::TestWithParam<LinkGeometry> {};

TEST_P(WitnessOfEveryPair, LiesOnBothShapesTheDistanceApartAndMatchesTheBruteForce) {
  const FrustumRobot robot;
  expectWitnessesOfEveryShape(robot.model, robot.X_link_mesh.translation(), GetParam(), robot.world());
}

TEST(Proximity, TheFclOctreeReferenceForCloudsHasTheWitnessesOfEveryShape) {
  const FrustumRobot robot;
  for (const LinkGeometry kind : {LinkGeometry::kCapsule, LinkGeometry::kCapsules, LinkGeometry::kConvex}) {
    SCOPED_TRACE(to_string(kind));
    expectWitnessesOfEveryShape(robot.model, robot.X_link_mesh.translation(), kind, robot.world(), CloudQuery::kFclOctree);
  }
}

TEST(Proximity, ABallLinkWhoseCapsuleIsASphereHasTheWitnessesOfEveryShape) {
  // A link of one sphere: its capsule has no length, an FCL sphere against meshes.
  const RobotModel ball = RobotModel::fromUrdfString(R"(<robot name="ball"><link name="base"/>
      <joint name="j" type="prismatic"><parent link="base"/><child link="bar"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <link name="bar"><collision><origin xyz="0.01 -0.02 0.2"/><geometry><sphere radius="0.05"/></geometry></collision></link></robot>)");
  for (const LinkGeometry kind : {LinkGeometry::kCapsule, LinkGeometry::kCapsules}) {
    SCOPED_TRACE(to_string(kind));
    expectWitnessesOfEveryShape(ball, Vector3d(0.01, -0.02, 0.2), kind, {});
  }
}

TEST(Proximity, AnLShapedLinkInConvexPartsHasTheWitnessesOfEveryShapeOnEachPart) {
  // A concave link: several parts, each a row of its own; its points on a part, the distance the
  // brute force's over the parts' triangles.
  const fs::path dir = fs::temp_directory_path() / ("irk_proximity_parts_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream obj(dir / "l.obj");
    const double xy[6][2] = {{0, 0}, {0.2, 0}, {0.2, 0.06}, {0.06, 0.06}, {0.06, 0.2}, {0, 0.2}};
    for (const double z : {0.0, 0.05}) {
      for (const auto& v : xy) obj << "v " << v[0] << " " << v[1] << " " << z << "\n";
    }
    for (int k = 0; k < 6; ++k) {
      const int a = k + 1, b = (k + 1) % 6 + 1;
      obj << "f " << a << " " << b << " " << b + 6 << "\nf " << a << " " << b + 6 << " " << a + 6 << "\n";
    }
    for (int k = 1; k < 5; ++k) {  // the caps: fans from the inner corner (vertex 4)
      const int a = (3 + k) % 6 + 1, b = (3 + k + 1) % 6 + 1;
      obj << "f 4 " << b << " " << a << "\nf 10 " << a + 6 << " " << b + 6 << "\n";
    }
  }
  const RobotModel model = RobotModel::fromUrdfString(R"(<robot name="l"><link name="base"/>
      <joint name="j" type="prismatic"><parent link="base"/><child link="bar"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <link name="bar"><collision><origin xyz="-0.05 -0.05 0.2" rpy="0.3 0.2 0.1"/><geometry><mesh filename=")" +
                                                      (dir / "l.obj").string() + R"("/></geometry></collision></link></robot>)");
  ASSERT_GE(linkConvexParts(model).at(0).parts.size(), 2u);
  expectWitnessesOfEveryShape(model, Vector3d(0.0, 0.0, 0.2), LinkGeometry::kConvexParts, {});
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Proximity, WitnessOfEveryPair,
                         ::testing::Values(LinkGeometry::kCapsule, LinkGeometry::kCapsules, LinkGeometry::kConvex,
                                           LinkGeometry::kExactMeshes, LinkGeometry::kConvexParts),
                         [](const ::testing::TestParamInfo<LinkGeometry>& info) { return std::string(to_string(info.param)); });

TEST(Proximity, ASpherePressedIntoAFaceOfAMeshOrHullGivesItsDepthAndThePushOut) {
  // A ball pressed 2 or 5 mm into the middle of each face's first triangle (5 mm: its contact
  // patch crosses the face's diagonal, into the other triangle): distance −depth, normal the face's
  // inward direction (the way the link leaves the ball). A mesh gives FCL's contact per triangle;
  // the first found is not the deepest.
  const FrustumRobot robot;
  KinematicsData data(robot.model);
  forwardKinematics(robot.model, data, Eigen::VectorXd::Zero(1));
  const Triangles link = robot.world();
  const double R = 0.02;
  for (const LinkGeometry kind : {LinkGeometry::kExactMeshes, LinkGeometry::kConvex, LinkGeometry::kConvexParts}) {
    ProximityOptions options;
    options.link_geometry = kind;
    options.self_collision = false;
    for (std::size_t f = 0; f < link.faces.size(); f += 2) {
      const Vector3d &a = link.vertices[link.faces[f].x()], &b = link.vertices[link.faces[f].y()],
                     &c = link.vertices[link.faces[f].z()];
      const Vector3d centre = (a + b + c) / 3;
      Vector3d out = (b - a).cross(c - a).normalized();
      if (out.dot(centre - robot.X_link_mesh.translation()) < 0) out = -out;
      for (const double depth : {0.002, 0.005}) {
        const std::string what = std::string(to_string(kind)) + " face " + std::to_string(f) + " depth " + std::to_string(depth);
        Proximity proximity(robot.model, {Obstacle::sphere("s", R, Motion::fixed(at(centre + (R - depth) * out, Vector3d::Zero())))},
                            options);
        std::vector<Witness> ws;
        proximity.compute(data, 0.0, ws);
        ASSERT_EQ(ws.size(), 1u) << what;
        EXPECT_NEAR(ws[0].distance, -depth, 1e-6) << what;
        EXPECT_TRUE(test::CompareMatrices(ws[0].normal_W, -out, 1e-6)) << what;
      }
    }
  }
}

// A moving obstacle at a time that is not finite is nowhere: the query refuses the time, naming it,
// for every door (the distances were NaN).
TEST(Proximity, ATimeThatIsNotFiniteIsAnInputErrorNamingIt) {
  const FrustumRobot robot;
  KinematicsData data(robot.model);
  forwardKinematics(robot.model, data, Eigen::VectorXd::Zero(1));
  ProximityOptions options;
  options.query_distance = 100.0;
  Proximity proximity(robot.model,
                      {Obstacle::sphere("s", 0.05, Motion::constantVelocity(at(Vector3d(1, 0, 0), Vector3d::Zero()),
                                                                            Vector3d(0.1, 0, 0), Vector3d::Zero()))},
                      options);
  std::vector<Witness> ws;
  proximity.compute(data, 1.0, ws);
  ASSERT_FALSE(ws.empty());
  for (const double t : {NAN, INFINITY, -INFINITY}) {
    try {
      proximity.compute(data, t, ws);
      ADD_FAILURE() << "t = " << t << " was taken";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "t: expected a finite time (s), got " + formatNumber(t));
    }
  }
}

}  // namespace
}  // namespace irk::geometry
