// Link collision meshes that are not solids (a point, a line, a plate) and that are large (a CAD
// export of a million triangles): each is refused naming the URDF, the link and the element, or used
// in a way whose distances are right, against brute force. A closed link mesh is a solid: an
// obstacle inside it is penetrating, as deep as brute force says; an open one is a surface.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <utility>

#include "irk/errors.hpp"
#include "irk/kinematics.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"
#include "support/big_mesh.hpp"
#include "support/collada_file.hpp"
#include "support/test_support.hpp"

namespace {

using namespace irk;
using namespace irk::geometry;
using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

class Folder : public test::TempFolder {
 public:
  Folder() : TempFolder("irk_link_mesh_test") {}

  // A one-joint arm whose link "arm" has `collision` (URDF text) as its collision element, and
  // whose base has `base` (none when empty).
  RobotModel arm(const std::string& collision, const std::string& base = "") const {
    const std::string base_link =
        base.empty() ? "<link name=\"base\"/>" : "<link name=\"base\"><collision><geometry>" + base + "</geometry></collision></link>";
    const std::string urdf = write("arm.urdf", R"(<robot name="a">)" + base_link + R"(
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
<link name="arm"><collision><geometry>)" + collision + R"(</geometry></collision></link>
<joint name="t" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0.6 0 0"/></joint>
<link name="tip"/></robot>)");
    ModelOptions options;
    options.tip_link = "tip";
    return RobotModel::fromUrdfFile(urdf, options);
  }
};

std::string proximityError(const RobotModel& model, LinkGeometry kind) {
  ProximityOptions options;
  options.link_geometry = kind;
  try {
    Proximity p(model, {Obstacle::sphere("s", 0.05, Motion::fixed(Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.3, 0))))}, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The least distance of a link's witnesses to a sphere at `centre` (radius 0.05).
double sphereClearance(const RobotModel& model, LinkGeometry kind, const Eigen::Vector3d& centre) {
  ProximityOptions options;
  options.link_geometry = kind;
  options.query_distance = 10.0;
  Proximity p(model, {Obstacle::sphere("s", 0.05, Motion::fixed(Eigen::Isometry3d(Eigen::Translation3d(centre))))}, options);
  KinematicsData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(1));
  std::vector<Witness> out;
  p.compute(data, 0.0, out);
  double least = INFINITY;
  for (const Witness& w : out) least = std::min(least, w.distance);
  return least;
}

const LinkGeometry kKinds[] = {LinkGeometry::kCapsule, LinkGeometry::kCapsules, LinkGeometry::kConvex,
                               LinkGeometry::kExactMeshes, LinkGeometry::kConvexParts};

// All vertices at one point gave clearance −0 on every step (mesh) or "convexHull: expected at
// least 4 points" naming nothing (convex); collinear ones a penetration of 0.1 m. Every link shape
// now refuses them, naming the URDF, the link, the element and the mesh file.
TEST(LinkMesh, AMeshWithNoSurfaceIsRefusedNamingTheUrdfLinkAndElement) {
  Folder folder;
  folder.write("point.obj", "v 0.3 0 0\nv 0.3 0 0\nv 0.3 0 0\nf 1 2 3\n");
  folder.write("line.obj", "v 0 0 0\nv 0.3 0 0\nv 0.6 0 0\nf 1 2 3\n");
  for (const std::string& name : {"point.obj", "line.obj"}) {
    const RobotModel model = folder.arm("<mesh filename=\"" + name + "\"/>");
    for (const LinkGeometry kind : kKinds) {
      EXPECT_THAT(proximityError(model, kind),
                  AllOf(HasSubstr("arm.urdf"), HasSubstr("link 'arm'"), HasSubstr("<collision> #1"), HasSubstr(name),
                        HasSubstr("no surface")))
          << to_string(kind);
    }
  }
}

// Primitives of size 0 (URDF allows them) are a point or a line: a moving link made only of them has
// nothing for the convex and mesh shapes to measure (mesh gave −0), and is refused naming it; a
// link fixed to the base may be one (the Jaco 2's base is a sphere of radius 0): it gets no
// obstacle rows, and every shape builds.
TEST(LinkMesh, APrimitiveWithNoSurfaceIsRefusedOnAMovingLinkOnly) {
  Folder folder;
  for (const std::string& geometry : {"<box size=\"0 0 0.2\"/>", "<sphere radius=\"0\"/>", "<cylinder radius=\"0\" length=\"0.5\"/>"}) {
    for (const LinkGeometry kind : {LinkGeometry::kConvex, LinkGeometry::kExactMeshes, LinkGeometry::kConvexParts}) {
      EXPECT_THAT(proximityError(folder.arm(geometry), kind),
                  AllOf(HasSubstr("arm.urdf: link 'arm'"), HasSubstr("none of its collision elements has a surface")))
          << geometry;
    }
  }
  const RobotModel jaco_like = folder.arm("<box size=\"0.6 0.05 0.05\"/>", "<sphere radius=\"0\"/>");
  for (const LinkGeometry kind : kKinds) EXPECT_EQ(proximityError(jaco_like, kind), "no error") << to_string(kind);
}

// A plate (one triangle) is a surface: every link shape measures it, and the distances match the
// brute-force distance to the triangle (the convex hull is a plate 2 µm thick; the capsules contain
// it, so they may only be nearer).
TEST(LinkMesh, AFlatMeshIsMeasuredByEveryLinkShape) {
  Folder folder;
  folder.write("plate.obj", "v 0 -0.05 0\nv 0.6 -0.05 0\nv 0.3 0.05 0\nf 1 2 3\n");
  const RobotModel model = folder.arm("<mesh filename=\"plate.obj\"/>");
  Mesh plate;
  plate.vertices = {{0, -0.05, 0}, {0.6, -0.05, 0}, {0.3, 0.05, 0}};
  plate.triangles = {{0, 1, 2}};
  for (const Eigen::Vector3d& centre : {Eigen::Vector3d(0.3, 0.0, 0.2), Eigen::Vector3d(0.3, 0.3, 0.0),
                                        Eigen::Vector3d(-0.2, -0.1, 0.05)}) {
    const double truth = bruteForceDistance(plate, centre) - 0.05;
    EXPECT_NEAR(sphereClearance(model, LinkGeometry::kExactMeshes, centre), truth, 1e-6) << centre.transpose();
    EXPECT_NEAR(sphereClearance(model, LinkGeometry::kConvex, centre), truth, 2e-6) << centre.transpose();
    EXPECT_NEAR(sphereClearance(model, LinkGeometry::kConvexParts, centre), truth, 2e-6) << centre.transpose();
    EXPECT_LE(sphereClearance(model, LinkGeometry::kCapsule, centre), truth + 1e-9) << centre.transpose();
  }
}

// Every door to a mesh runs the one check: a file, an obstacle made from a Mesh, a scale.
// A vertex 1e10 m out (a box at scale 1e10) passed: FCL's distances there missed an arm that
// started inside the obstacle, and qhull and FCL printed "too many iterations" on stderr.
TEST(LinkMesh, AVertexFarPastAnyRobotCellIsRefused) {
  Mesh mesh;
  mesh.vertices = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  mesh.triangles = {Eigen::Vector3i(0, 1, 2)};
  EXPECT_NO_THROW(checkMesh(mesh));
  mesh.vertices[1].x() = 2 * kMaxMeshCoordinate;
  try {
    checkMesh(mesh);
    ADD_FAILURE() << "a vertex at 2e5 m was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("vertex 1 (of 3"), HasSubstr("within 100000 m"), HasSubstr("scale")));
  }
  Folder folder;
  const std::string file = folder.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NO_THROW(loadMesh(file, Eigen::Vector3d::Constant(1e4)));
  EXPECT_THROW(loadMesh(file, Eigen::Vector3d::Constant(1e10)), InputError);
}

TEST(LinkMesh, NonFiniteVerticesAndBadScalesAreRefusedAtEveryDoor) {
  Folder folder;
  Mesh nan;
  nan.vertices = {{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}};
  nan.triangles = {{0, 1, 2}};
  EXPECT_THAT([&] { Obstacle::fromMesh("m", std::make_shared<Mesh>(nan), Motion::fixed(Eigen::Isometry3d::Identity())); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("obstacle 'm': mesh: vertex 2 (of 3, counting from 0): expected finite coordinates, got (0, nan, 0)")));
  Mesh past = nan;
  past.vertices[2].y() = 1.0;
  past.triangles = {{0, 1, 3}};
  EXPECT_THAT([&] { checkMesh(past); }, ::testing::ThrowsMessage<InputError>(HasSubstr("vertex index 3 is not one of the 3")));
  const std::string file = folder.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  for (const Eigen::Vector3d& scale : {Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(1, -1, 1), Eigen::Vector3d(1, 1, INFINITY)}) {
    EXPECT_THAT([&] { loadMesh(file, scale); }, ::testing::ThrowsMessage<InputError>(
                                                    AllOf(HasSubstr("t.obj: scale "), HasSubstr("expected a finite value > 0"))));
  }
  // Coordinates near the double's range are far past any robot cell: refused by name.
  Mesh far = nan;
  far.vertices = {{0, 0, 0}, {1e300, 0, 0}, {0, 1e300, 0}};
  EXPECT_THAT([&] { checkMesh(far); }, ::testing::ThrowsMessage<InputError>(HasSubstr("within 100000 m")));
  // A finite scale that overflows a coordinate.
  const std::string huge = folder.write("h.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_THAT([&] { loadMesh(huge, Eigen::Vector3d(1e300, 1, 1)); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("expected finite coordinates")));
}

// The simplified mesh's bound holds: sample points of the original surface, each no farther from
// the simplified surface (brute force over all its triangles) than the reported error; and the
// bound is a useful one, below 2 % of the part's size.
TEST(LinkMesh, TheSimplifiedMeshsErrorBoundHoldsAgainstBruteForce) {
  Folder folder;
  const Mesh original = loadMesh(test::writeBumpyEllipsoidStl(folder.path("e.stl"), 200));  // 80 000 triangles
  const SimplifiedMesh simplified = simplifyMesh(original, 5000);
  ASSERT_TRUE(simplified.simplified());
  EXPECT_LE(simplified.mesh.triangles.size(), 5000u);
  EXPECT_GT(simplified.mesh.triangles.size(), 1000u);
  EXPECT_NO_THROW(checkMesh(simplified.mesh));
  EXPECT_GT(simplified.error, 0.0);
  EXPECT_LT(simplified.error, 0.02 * 0.2);  // the ellipsoid is 0.2 m long
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3i& t = original.triangles[random() % original.triangles.size()];
    double u = unit(random), v = unit(random);
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
    const Eigen::Vector3d& a = original.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d p = a + u * (original.vertices[static_cast<std::size_t>(t[1])] - a) +
                              v * (original.vertices[static_cast<std::size_t>(t[2])] - a);
    worst = std::max(worst, bruteForceDistance(simplified.mesh, p));
  }
  EXPECT_LE(worst, simplified.error);
  EXPECT_TRUE(isClosedMesh(original));  // its seam and poles welded within 1e-9 of its size
  // A mesh within the budget is kept as it is.
  const SimplifiedMesh kept = simplifyMesh(simplified.mesh, 5000);
  EXPECT_FALSE(kept.simplified());
  EXPECT_EQ(kept.error, 0.0);
  EXPECT_EQ(kept.mesh.triangles.size(), simplified.mesh.triangles.size());
}

// A 1 M-triangle link (a CAD export): read once however many shapes and checks use it, its hull's
// vertices bound it (not its 500 000 vertices), the `mesh` shape measures at most the budget of
// triangles, and its distances are never more than the original's (the error is taken off).
TEST(LinkMesh, AMillionTriangleLinkIsSimplifiedWithinTheBudget) {
  Folder folder;
  test::writeBumpyEllipsoidStl(folder.path("big.stl"), 708);
  const RobotModel model = folder.arm("<mesh filename=\"big.stl\"/>");
  const std::shared_ptr<const LinkMesh> mesh = linkMesh(folder.path("big.stl"), Eigen::Vector3d::Ones());
  ASSERT_GT(mesh->original().triangles.size(), 1000000u);
  EXPECT_EQ(linkMesh(folder.path("big.stl"), Eigen::Vector3d::Ones()).get(), mesh.get());  // read once
  EXPECT_LE(mesh->boundingPoints().size(), kLinkHullVertexBudget);
  EXPECT_GT(mesh->boundingError(), 0.0);
  EXPECT_LT(mesh->boundingError(), 0.01);
  const SimplifiedMesh& simplified = mesh->collision();
  EXPECT_LE(simplified.mesh.triangles.size(), kLinkMeshTriangleBudget);
  EXPECT_GT(simplified.error, 0.0);
  const ConvexHull hull = convexHull(mesh->original().vertices);
  Mesh own_hull;
  own_hull.vertices = hull.vertices;
  own_hull.triangles = hull.triangles;
  for (const Eigen::Vector3d& centre : {Eigen::Vector3d(0.3, 0.0, 0.15), Eigen::Vector3d(0.5, 0.1, 0.0)}) {
    const double truth = bruteForceDistance(mesh->original(), centre) - 0.05;
    const double measured = sphereClearance(model, LinkGeometry::kExactMeshes, centre);
    EXPECT_LE(measured, truth + 1e-9);
    EXPECT_GE(measured, truth - 2.0 * simplified.error - 1e-9);
    // The convex shape's hull contains the mesh's hull: never farther than it, at most the bound nearer.
    const double convex = sphereClearance(model, LinkGeometry::kConvex, centre);
    const double to_hull = bruteForceDistance(own_hull, centre) - 0.05;
    EXPECT_LE(convex, to_hull + 1e-9);
    EXPECT_GE(convex, to_hull - mesh->boundingError() - 1e-6);
  }
}


// ROS (RViz, MoveIt's geometric_shapes) reads a COLLADA file in its own axes whatever its <up_axis>,
// and vendors' URDF origins compensate for a Y_UP file: the world-frame vertices are the URDF's
// origin applied to the file's coordinates (times its <unit>, as RViz). irk turned the Y_UP file by
// 90° first, so the robot's own obstacle model stood rotated against every other tool's.
TEST(LinkMesh, AYUpColladaFileIsPlacedAsRosPlacesItByTheUrdfOrigin) {
  Folder folder;
  folder.write("part.dae", test::collada::file("Y_UP", "0.01", test::collada::kTetrahedron));  // centimetres
  const std::string urdf = folder.write("arm.urdf", R"(<robot name="a"><link name="base"/>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
<link name="arm"><collision><origin xyz="0.1 0 0" rpy="1.5707963267948966 0 0"/>
<geometry><mesh filename="part.dae"/></geometry></collision></link></robot>)");
  const RobotModel model = RobotModel::fromUrdfFile(urdf);
  const Link& arm = model.links()[static_cast<std::size_t>(model.linkIndex("arm"))];
  ASSERT_EQ(arm.collisions.size(), 1u);
  const Mesh& mesh = linkMesh(arm.collisions[0].mesh_path, arm.collisions[0].mesh_scale)->original();
  KinematicsData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(1));
  const Eigen::Isometry3d X_WG = linkPose(data, model.linkIndex("arm")) * arm.collisions[0].X_link_geometry;
  std::vector<Eigen::Vector3d> world;
  for (const Eigen::Vector3d& v : mesh.vertices) world.push_back(X_WG * v);
  // The file's (x, y, z) cm, y up, turned up by the origin's roll: (x, −z, y) m, then moved.
  // (Within 1e-6: assimp reads floats.)
  for (const Eigen::Vector3d& file : test::collada::kTetrahedron) {
    const Eigen::Vector3d expected = Eigen::Vector3d(0.1, 0, 0.5) + 0.01 * Eigen::Vector3d(file.x(), -file.z(), file.y());
    EXPECT_TRUE(std::any_of(world.begin(), world.end(), [&](const Eigen::Vector3d& w) { return (w - expected).norm() < 1e-6; }))
        << "no vertex at " << expected.transpose();
  }
  EXPECT_EQ(world.size(), 4u);
  EXPECT_TRUE(mesh.warnings.empty());
  // A Z_UP file and an X_UP one are read as written too.
  for (const char* up : {"Z_UP", "X_UP"}) {
    const Mesh other = loadMesh(folder.write(std::string(up) + ".dae", test::collada::file(up, "1", test::collada::kTetrahedron)));
    for (const Eigen::Vector3d& v : test::collada::kTetrahedron) {
      EXPECT_TRUE(std::any_of(other.vertices.begin(), other.vertices.end(), [&](const Eigen::Vector3d& w) { return (w - v).norm() < 1e-6; }))
          << up << ": no vertex at " << v.transpose();
    }
  }
}

// A COLLADA <unit meter> that is not a length > 0 is refused naming the file and the value: assimp
// put every vertex at one point for 0, mirrored the part for −1, and took 1 for "abc" (and for
// " 0.0254 ") without a word.
TEST(LinkMesh, AColladaUnitThatIsNotALengthIsRefused) {
  Folder folder;
  for (const std::string& meter : {"0", "-1", "abc", "nan", "", " 0.0254 "}) {
    const std::string path = folder.write("unit.dae", test::collada::file("Z_UP", meter, test::collada::kTetrahedron));
    try {
      loadMesh(path);
      ADD_FAILURE() << "meter=\"" << meter << "\" was read";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path + ": <unit meter=\"" + meter + "\">: expected the length of the file's unit in metres"));
    }
  }
  const Mesh inches = loadMesh(folder.write("inches.dae", test::collada::file("Z_UP", "0.0254", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}})));
  double extent = 0.0;
  for (const Eigen::Vector3d& v : inches.vertices) extent = std::max(extent, v.norm());
  EXPECT_NEAR(extent, 0.0254, 1e-7);
}

// assimp's validation refused a vendor's DAE for two cameras of one name, which have nothing to do
// with the geometry: the meshes are read, with one warning naming the file. A defect of the
// geometry (a face index past the vertices) stays an error naming the file.
TEST(LinkMesh, ACameraDefectIsAWarningAndAGeometryDefectAnError) {
  Folder folder;
  const std::string cameras = folder.write("cameras.dae", test::collada::file("Z_UP", "1", test::collada::kTetrahedron, 2));
  const Mesh mesh = loadMesh(cameras);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  ASSERT_EQ(mesh.warnings.size(), 1u);
  EXPECT_THAT(mesh.warnings[0], AllOf(HasSubstr(cameras + ": assimp refused what is not its geometry"), HasSubstr("mCameras"),
                                      HasSubstr("the meshes are read")));
  EXPECT_EQ(mesh.warnings[0].find('\n'), std::string::npos);
  const std::string urdf = folder.write("cam.urdf", R"(<robot name="a"><link name="base"/>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
<link name="arm"><collision><geometry><mesh filename="cameras.dae"/></geometry></collision></link></robot>)");
  const std::vector<std::string> warnings = linkMeshWarnings(RobotModel::fromUrdfFile(urdf));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("link 'arm': "), HasSubstr(cameras)));

  const std::string broken = folder.write("broken.dae", test::collada::file("Z_UP", "1", test::collada::kTetrahedron, 2, "0 2 1 0 1 3 0 3 2 1 2 9"));
  try {
    loadMesh(broken);
    ADD_FAILURE() << "a face index past the vertices was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(broken + ": "));
  }
}

// OBJ text of a mesh (1-based faces).
std::string objText(const Mesh& mesh) {
  std::ostringstream s;
  s.precision(17);
  for (const Eigen::Vector3d& v : mesh.vertices) s << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Eigen::Vector3i& t : mesh.triangles) s << "f " << t.x() + 1 << " " << t.y() + 1 << " " << t.z() + 1 << "\n";
  return s.str();
}

// A closed box from lo to hi (12 triangles, welded).
Mesh boxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                            {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]);
  return m;
}

// A closed polyhedral sphere about `centre` (rings of latitude, welded poles), with every
// triangle's corners its own vertices as an STL has them (rotated `turn` about z, so that no face
// is aligned with an axis).
Mesh sphereMesh(const Eigen::Vector3d& centre, double r, double turn) {
  Mesh welded;
  const int rings = 10, n = 14;
  welded.vertices.emplace_back(0, 0, r);
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < n; ++j) {
      const double theta = M_PI * i / rings, phi = 2 * M_PI * j / n + turn;
      welded.vertices.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta));
    }
  }
  welded.vertices.emplace_back(0, 0, -r);
  const int south = 1 + (rings - 1) * n;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * n + (j % n); };
  for (int j = 0; j < n; ++j) {
    welded.triangles.emplace_back(0, ring(1, j), ring(1, j + 1));
    welded.triangles.emplace_back(south, ring(rings - 1, j + 1), ring(rings - 1, j));
    for (int i = 1; i + 1 < rings; ++i) {
      welded.triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      welded.triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  Mesh apart;
  for (const Eigen::Vector3i& t : welded.triangles) {
    const int base = static_cast<int>(apart.vertices.size());
    for (int c = 0; c < 3; ++c) apart.vertices.push_back(centre + welded.vertices[static_cast<std::size_t>(t[c])]);
    apart.triangles.emplace_back(base, base + 1, base + 2);
  }
  return apart;
}

// Inside a convex closed mesh, by brute force: on the centroid's side of every face's plane.
bool insideConvex(const Mesh& mesh, const Eigen::Vector3d& p) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : mesh.vertices) centroid += v / static_cast<double>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (mesh.vertices[static_cast<std::size_t>(t[1])] - a).cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a);
    if (n.norm() < 1e-15) continue;
    if (n.dot(p - a) * n.dot(centroid - a) < 0.0) return false;
  }
  return true;
}

// The distance of link "arm" (at q = 0, the world's frame) to each ball of radius r with the
// `mesh` link shape: its witness's distance, or nothing when there is none.
std::vector<double> meshShapeDistances(const RobotModel& model, const std::vector<Eigen::Vector3d>& centres, double r) {
  ProximityOptions options;
  options.link_geometry = LinkGeometry::kExactMeshes;
  options.self_collision = false;
  options.query_distance = 10.0;
  KinematicsData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(model.numJoints()));
  std::vector<double> out;
  for (const Eigen::Vector3d& c : centres) {
    Proximity p(model, {Obstacle::sphere("ball", r, Motion::fixed(Eigen::Isometry3d(Eigen::Translation3d(c))))}, options);
    std::vector<Witness> w;
    p.compute(data, 0.0, w);
    out.push_back(w.size() == 1 ? w[0].distance : NAN);
  }
  return out;
}

// A ball wholly inside a closed link mesh (a box, and a polyhedral sphere written as an STL writes
// it, every triangle with its own corners) is penetrating, as deep as its centre's distance to the
// surface and its radius; outside, the distance is the surface's less the radius: brute force over
// the triangles and the face planes. (FCL measured the surface only: the ball inside was apart.)
TEST(LinkMesh, ABallInsideAClosedLinkMeshIsPenetratingAsDeepAsBruteForceSays) {
  Folder folder;
  const Mesh box = boxMesh({0.1, -0.06, -0.05}, {0.5, 0.06, 0.05});
  const Mesh sphere = sphereMesh({0.3, 0.0, 0.0}, 0.12, 0.1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const auto& [name, mesh] : {std::pair<std::string, Mesh>{"box.obj", box}, {"sphere.obj", sphere}}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(isClosedMesh(mesh));
    folder.write(name, objText(mesh));
    const RobotModel model = folder.arm("<mesh filename=\"" + name + "\"/>");
    const double r = 0.01;
    std::vector<Eigen::Vector3d> centres;
    for (int k = 0; k < 60; ++k) centres.push_back(Eigen::Vector3d(0.3, 0.0, 0.0) + Eigen::Vector3d(0.25 * U(rng), 0.1 * U(rng), 0.1 * U(rng)));
    const std::vector<double> reported = meshShapeDistances(model, centres, r);
    int inside = 0, outside = 0;
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double surface = bruteForceDistance(mesh, centres[k]);
      if (surface < r + 1e-3) continue;  // the ball crosses the surface: FCL's contact, not this test's
      const bool in = insideConvex(mesh, centres[k]);
      (in ? inside : outside) += 1;
      EXPECT_NEAR(reported[k], in ? -(surface + r) : surface - r, 1e-6) << (in ? "inside" : "outside") << " at " << centres[k].transpose();
    }
    EXPECT_GE(inside, 5);
    EXPECT_GE(outside, 5);
  }
}

// Two closed elements of one link that overlap: a ball in the overlap is inside the link (the
// parity of one surface of both would say outside), and so is one in either alone.
TEST(LinkMesh, ABallInsideOverlappingClosedElementsIsInsideTheLink) {
  Folder folder;
  folder.write("a.obj", objText(boxMesh({0.1, -0.05, -0.05}, {0.4, 0.05, 0.05})));
  folder.write("b.obj", objText(boxMesh({0.3, -0.05, -0.05}, {0.6, 0.05, 0.05})));
  const RobotModel model = folder.arm(R"(<mesh filename="a.obj"/></geometry></collision><collision><geometry><mesh filename="b.obj"/>)");
  ASSERT_EQ(model.links()[static_cast<std::size_t>(model.requireLink("arm"))].collisions.size(), 2u);
  const std::vector<double> d = meshShapeDistances(model, {{0.2, 0.0, 0.01}, {0.35, 0.01, 0.0}, {0.5, 0.0, -0.01}, {0.35, 0.2, 0.0}}, 0.01);
  EXPECT_NEAR(d[0], -0.05, 1e-6);  // 0.04 from the sides, and the radius
  EXPECT_LT(d[1], -0.03);          // in both boxes
  EXPECT_NEAR(d[2], -0.05, 1e-6);
  EXPECT_NEAR(d[3], 0.14, 1e-6);   // outside, 0.15 beside them
}

// A box with a face missing is open: a surface, not a solid. A ball inside it is apart from it (the
// README says so, and inspect says "open"); the same box closed holds it.
TEST(LinkMesh, AnOpenLinkMeshIsASurfaceAndSaysSo) {
  Folder folder;
  Mesh open = boxMesh({0.1, -0.05, -0.05}, {0.5, 0.05, 0.05});
  open.triangles.resize(10);  // no face at x = 0.5
  EXPECT_FALSE(isClosedMesh(open));
  EXPECT_TRUE(isClosedMesh(boxMesh({0.1, -0.05, -0.05}, {0.5, 0.05, 0.05})));
  EXPECT_FALSE(insideClosedMesh(boxMesh({0.1, -0.05, -0.05}, {0.5, 0.05, 0.05}), {0.6, 0.0, 0.0}));
  EXPECT_TRUE(insideClosedMesh(boxMesh({0.1, -0.05, -0.05}, {0.5, 0.05, 0.05}), {0.3, 0.0, 0.0}));
  folder.write("open.obj", objText(open));
  const std::vector<double> d = meshShapeDistances(folder.arm(R"(<mesh filename="open.obj"/>)"), {{0.3, 0.0, 0.0}}, 0.01);
  EXPECT_NEAR(d[0], 0.04, 1e-6);  // to the nearest side, less the radius
}

// The Panda's elbow (../shared): a ball of radius 0.01 inside panda_link3 at the start of
// data/scenarios/shared_panda_circle.yaml is penetrating with the `mesh` shape, as deep as its
// centre's distance to link3's triangles and its radius.
TEST(LinkMesh, ABallInsideThePandasElbowIsAsDeepAsBruteForceSays) {
  IRK_REQUIRE_SHARED();
  ModelOptions mo;
  mo.tip_link = "panda_hand_tcp";
  const RobotModel panda = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", mo);
  Eigen::VectorXd q(7);
  q << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  KinematicsData data(panda);
  forwardKinematics(panda, data, q);
  const Eigen::Vector3d centre(-0.165, 0.0, 0.6148);
  ProximityOptions options;
  options.link_geometry = LinkGeometry::kExactMeshes;
  options.self_collision = false;
  Proximity p(panda, {Obstacle::sphere("ball", 0.01, Motion::fixed(Eigen::Isometry3d(Eigen::Translation3d(centre))))}, options);
  std::vector<Witness> w;
  p.compute(data, 0.0, w);
  const int link3 = panda.requireLink("panda_link3");
  const CollisionElement& element = panda.links()[static_cast<std::size_t>(link3)].collisions.at(0);
  Mesh mesh = loadMesh(element.mesh_path, element.mesh_scale);
  const Eigen::Isometry3d X = linkPose(data, link3) * element.X_link_geometry;
  for (Eigen::Vector3d& v : mesh.vertices) v = X * v;
  ASSERT_TRUE(isClosedMesh(mesh));
  ASSERT_TRUE(insideClosedMesh(mesh, centre));
  const auto it = std::find_if(w.begin(), w.end(), [&](const Witness& x) { return x.link == link3; });
  ASSERT_NE(it, w.end());
  EXPECT_NEAR(it->distance, -(bruteForceDistance(mesh, centre) + 0.01), 1e-6);
  EXPECT_GT(it->normal_W.dot(centre - it->p_link_W), 0.0);  // the link moves from its surface toward the ball
}

}  // namespace
