// Link collision meshes that are not solids (a point, a line, a plate) and that are large (a CAD
// export of a million triangles): each is refused naming the URDF, the link and the element, or used
// in a way whose distances are right, against brute force.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "irk/errors.hpp"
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
                               LinkGeometry::kExactMeshes};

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
    for (const LinkGeometry kind : {LinkGeometry::kConvex, LinkGeometry::kExactMeshes}) {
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

}  // namespace
