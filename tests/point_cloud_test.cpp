// Point-cloud readers and the occupancy map, on the real captures in ../shared and on files we write.

#include "irk/geometry/point_cloud.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>

#include <random>

#include <set>

#include <filesystem>
#include <fstream>

#include "irk/errors.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/shapes.hpp"
#include "support/test_support.hpp"

namespace irk::geometry {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string sequence(const std::string& name) {
  return test::sharedDir() + "/pointclouds/pcl_grabber_sequence/" + name;
}

std::string errorOf(const std::string& path) {
  try {
    readPointCloud(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

class TempDir : public test::TempFolder {
 public:
  TempDir() : TempFolder("irk_cloud_test") {}
};

TEST(PointCloud, RealCompressedAndUncompressedFramesAgree) {
  IRK_REQUIRE_SHARED();
  const PointCloud lzf = readPcd(sequence("frame_20121214T142255.814212.pcd"));
  const PointCloud raw = readPcd(sequence("frame_20121214T142255.814212.uncompressed_binary.pcd"));
  EXPECT_EQ(lzf.width, 640u);
  EXPECT_EQ(lzf.height, 480u);
  EXPECT_TRUE(lzf.organized());
  EXPECT_EQ(lzf.points.size() + lzf.dropped, 307200u);
  EXPECT_GT(lzf.points.size(), 260000u);  // PROVENANCE.md: about 271.4 k finite points
  EXPECT_LT(lzf.points.size(), 280000u);
  ASSERT_EQ(lzf.points.size(), raw.points.size());
  for (std::size_t i = 0; i < lzf.points.size(); i += 97) ASSERT_EQ(lzf.points[i], raw.points[i]);
  // The bounding box PROVENANCE.md gives: x [-0.92, 0.62], y [-0.73, 0.32], z [0.67, 1.73] m.
  Eigen::Vector3f lo = lzf.points[0], hi = lo;
  for (const Eigen::Vector3f& p : lzf.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(lo.z(), 0.67, 0.02);
  EXPECT_NEAR(hi.z(), 1.73, 0.02);
  EXPECT_NEAR(lo.x(), -0.92, 0.02);
  EXPECT_NEAR(hi.y(), 0.32, 0.02);
  const PointCloud table = readPointCloud(test::sharedDir() +
                                          "/pointclouds/pcl_table_scene_mug_stereo/table_scene_mug_stereo_textured.pcd");
  EXPECT_GT(table.points.size(), 100000u);
}

TEST(PointCloud, AsciiPcdPlyAndXyzRoundTrip) {
  TempDir dir;
  const std::string pcd = dir.write("a.pcd",
                                    "# comment\nVERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                                    "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 1 2 3 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                                    "0.1 0.2 0.3 9\nnan nan nan 0\n1 2 3 5\n");
  const PointCloud a = readPointCloud(pcd);
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.dropped, 1u);
  EXPECT_TRUE(a.points[1].isApprox(Eigen::Vector3f(1, 2, 3)));
  EXPECT_TRUE(a.sensor_origin.isApprox(Eigen::Vector3d(1, 2, 3)));
  const std::string ply = dir.write("b.ply",
                                    "ply\nformat ascii 1.0\ncomment made by irk\nelement vertex 2\nproperty float x\n"
                                    "property float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\n"
                                    "end_header\n1 2 3\n4 5 6\n");
  EXPECT_TRUE(readPointCloud(ply).points[1].isApprox(Eigen::Vector3f(4, 5, 6)));
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                       "property double z\nproperty uchar red\nend_header\n";
  for (double v : {1.5, -2.0, 3.25}) binary.append(reinterpret_cast<const char*>(&v), 8);
  binary.push_back('\x7f');
  for (double v : {0.0, 0.5, -1.0}) binary.append(reinterpret_cast<const char*>(&v), 8);
  binary.push_back('\x01');
  const PointCloud b = readPointCloud(dir.write("c.ply", binary));
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_TRUE(b.points[0].isApprox(Eigen::Vector3f(1.5, -2.0, 3.25)));
  EXPECT_TRUE(b.points[1].isApprox(Eigen::Vector3f(0.0, 0.5, -1.0)));
  const PointCloud x = readPointCloud(dir.write("d.xyz", "# x y z\n0 0 1\n\n1,2,3 extra\n"));
  ASSERT_EQ(x.points.size(), 2u);
}

TEST(PointCloud, BadFilesNameTheFileAndWhatIsWrong) {
  TempDir dir;
  EXPECT_THAT(errorOf("/no/such.pcd"), HasSubstr("no such file"));
  EXPECT_THAT(errorOf(dir.write("x.las", "")), HasSubstr("unknown point-cloud extension"));
  EXPECT_THAT(errorOf(dir.write("h.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n")),
              HasSubstr("no x, y and z"));
  EXPECT_THAT(errorOf(dir.write("m.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n")),
              HasSubstr("as many entries"));
  EXPECT_THAT(errorOf(dir.write("t.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n")),
              HasSubstr("truncated: 1 of 3"));
  EXPECT_THAT(errorOf(dir.write("v.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 two 3\n")),
              HasSubstr("'two'"));
  EXPECT_THAT(errorOf(dir.write("b.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA binary\n123")),
              HasSubstr("truncated"));
  EXPECT_THAT(errorOf(dir.write("w.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n")),
              HasSubstr("does not match POINTS"));
  EXPECT_THAT(errorOf(dir.write("k.pcd", "FIELDS x y z\nBOGUS 1\nDATA ascii\n")), HasSubstr("BOGUS"));
  std::string corrupt = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4\nPOINTS 4\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {12, 48};
  corrupt.append(reinterpret_cast<const char*>(sizes), 8);
  corrupt.append("\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff");
  EXPECT_THAT(errorOf(dir.write("c.pcd", corrupt)), HasSubstr("LZF data is corrupt"));
  EXPECT_THAT(errorOf(dir.write("p.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                         "property float z\nend_header\n1 2 3\n")),
              HasSubstr("truncated: 1 of 3"));
  EXPECT_THAT(errorOf(dir.write("q.ply", "not a ply\n")), HasSubstr("expected 'ply'"));
  EXPECT_THAT(errorOf(dir.write("r.xyz", "1 2\n")), HasSubstr("line 1"));
  // Found by fuzz_point_cloud: a 2-byte float field was read as 8 bytes (uninitialised memory).
  EXPECT_THAT(errorOf(dir.write("h2.pcd", "FIELDS x y z\nSIZE 2 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary\n0123456789")),
              AllOf(HasSubstr("field 'x'"), HasSubstr("SIZE 2"), HasSubstr("4 or 8")));
}

// Found by fuzz_point_cloud: headers that promise more points than the file holds made the readers
// reserve that much memory up front (an allocation failure, not an error naming the file).
TEST(PointCloud, HugeCountsInAHeaderAreTruncatedFilesNotHugeAllocations) {
  TempDir dir;
  EXPECT_THAT(errorOf(dir.write("n.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999999999\nproperty float x\n"
                                         "property float y\nproperty float z\nend_header\n1 2 3\n")),
              HasSubstr("truncated"));
  EXPECT_THAT(errorOf(dir.write("n.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 99999999999999\nPOINTS 99999999999999\n"
                                         "DATA binary\n0123456789ab")),
              HasSubstr("truncated"));
  std::string lzf = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 300000000\nPOINTS 300000000\nDATA binary_compressed\n";
  const std::uint32_t claim[2] = {4, 3600000000u};
  lzf.append(reinterpret_cast<const char*>(claim), 8);
  lzf.append("\x01\x02\x03\x04");
  EXPECT_THAT(errorOf(dir.write("z.pcd", lzf)), HasSubstr("corrupt"));
}

// Found by fuzz_point_cloud: a finite double beyond the float range became inf in the cloud.
TEST(PointCloud, ValuesBeyondTheFloatRangeAreDroppedLikeNaN) {
  TempDir dir;
  const PointCloud c = readPointCloud(dir.write("big.xyz", "1e300 0 0\n1 2 3\n-4e38 0 0\n"));
  ASSERT_EQ(c.points.size(), 1u);
  EXPECT_EQ(c.dropped, 2u);
  for (const Eigen::Vector3f& p : c.points) EXPECT_TRUE(p.allFinite());
}

// Mesh files go to assimp, whose readers trust a file's header and indices: each of these took
// gigabytes or minutes, or handed back a face index past the vertices, before loadMesh checked.
TEST(MeshFile, HostileFilesAreErrorsNotGigabytesOrMinutes) {
  TempDir dir;
  const auto meshError = [](const std::string& path) {
    try {
      loadMesh(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string header = "element vertex 250000000\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  // 3 GB (ascii) and 12 GB (binary) of RSS for a 200-byte file, in assimp.
  EXPECT_THAT(meshError(dir.write("a.ply", "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")),
              HasSubstr("a.ply: header: element 'vertex' promises 250000000 items, at least 6 bytes each, but the data hold 26 bytes"));
  EXPECT_THAT(meshError(dir.write("b.ply", "ply\nformat binary_little_endian 1.0\n" + header + std::string(36, '\0') +
                                               "\x03" + std::string(12, '\0'))),
              HasSubstr("b.ply: header: element 'vertex' promises 250000000 items, at least 12 bytes each"));
  // A face index past the vertices: assimp's PLY reader keeps it.
  EXPECT_THAT(meshError(dir.write("c.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                           "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")),
              HasSubstr("out of range"));
  // One polygon of 20 001 corners: assimp's triangulation is quadratic in them (200 000: 25 s).
  std::string polygon = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (int i = 0; i < 20001; ++i) polygon += i % 2 ? " 2" : " 1";
  EXPECT_THAT(meshError(dir.write("d.obj", polygon + " 3\n")), HasSubstr("too large to triangulate"));
  // assimp tries its other readers on a file its name's reader turns down: a PLY named .gltf
  // reached the PLY reader, which hung on this header (found by fuzz_mesh); one that starts with
  // white space and "PLY" is taken by that reader too.
  EXPECT_THAT(meshError(dir.write("h.gltf", "ply\nformat ascii 1/0\nelement vertex 3\nproheader\n0 0 0\n")),
              HasSubstr("h.gltf: header line 4: unknown line 'proheader'"));
  EXPECT_THAT(meshError(dir.write("i.glb", "\n PLY\nformat ascii 1.0\n" + header + "0 0 0\n")),
              HasSubstr("i.glb: line 1: expected 'ply'"));
  // A face with no corners (a vertical tab for a line break): assimp validates it, then its
  // triangulation aborts the process (found by fuzz_mesh).
  EXPECT_THAT(meshError(dir.write("k.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                           "end_header\n0 0 0\n1 0 0\n0 1 0\v3 0 1 2\n")),
              HasSubstr("k.ply: mesh 0, face 0: a face with no corners"));
  // OFF (sized by its header, as PLY) and the other formats of assimp are not read.
  EXPECT_THAT(meshError(dir.write("e.off", "OFF\n250000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")),
              HasSubstr("mesh format '.off' is not one irk reads"));
  EXPECT_THAT(meshError(dir.write("f.3ds", "x")), HasSubstr("'.3ds'"));
  // The same files, well formed, are read; an upper-case extension too.
  const Mesh ply = loadMesh(dir.write("g.PLY", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                               "property float y\nproperty float z\nelement face 1\nproperty list "
                                               "uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2"));
  EXPECT_EQ(ply.triangles.size(), 1u);
  const Mesh quad = loadMesh(dir.write("j.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  EXPECT_EQ(quad.triangles.size(), 2u);
}

TEST(OccupancyMap, LoadsTheRealOctoMapFiles) {
  IRK_REQUIRE_SHARED();
  const std::string dir = test::sharedDir() + "/pointclouds/octomap_fr079/";
  const OccupancyMap bt = OccupancyMap::load(dir + "geb079.bt");
  EXPECT_DOUBLE_EQ(bt.resolution(), 0.08);
  // PROVENANCE.md: 143,729 occupied leaves; pruned leaves expand to more finest voxels.
  EXPECT_GE(bt.numOccupied(), 143729u);
  const OccupancyMap ot = OccupancyMap::load(dir + "geb079.converted.ot");
  EXPECT_EQ(ot.numOccupied(), bt.numOccupied());
  EXPECT_THROW(OccupancyMap::load(dir + "PROVENANCE.md"), InputError);
  EXPECT_THROW(OccupancyMap::load("/no/such.bt"), InputError);
}

TEST(OccupancyMap, RayCastingFreesWhatTheSensorSeesThrough) {
  PointCloud wall;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) wall.points.emplace_back(0.02f * i, 0.02f * j, 1.0f);
  OccupancyMapOptions o;
  o.resolution = 0.02;
  OccupancyMap map(o);
  map.insert(wall);
  EXPECT_TRUE(map.isOccupied({0.0, 0.0, 1.0}));
  EXPECT_FALSE(map.isOccupied({0.0, 0.0, 0.5}));  // on the rays: free
  EXPECT_GT(map.numOccupied(), 300u);
  // The wall moves away: the old cells are freed by the new rays.
  PointCloud far = wall;
  for (Eigen::Vector3f& p : far.points) p.z() = 1.5f;
  for (int k = 0; k < 3; ++k) map.insert(far);
  EXPECT_FALSE(map.isOccupied({0.0, 0.0, 1.0}));
  EXPECT_TRUE(map.isOccupied({0.0, 0.0, 1.5}));
  // Occupied-only insertion frees nothing; the sensor pose places the cloud.
  o.mode = InsertMode::kOccupiedOnly;
  OccupancyMap occupied(o);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 1, 0, 0;
  occupied.insert(wall, X);
  EXPECT_TRUE(occupied.isOccupied({1.0, 0.0, 1.0}));
}

// The map reaches 2^15 voxels from the origin along each axis. A point beyond is left out and
// counted, in both modes (also one at the float range, which OctoMap's int cast cannot take); a
// ray cast from beyond the reach is an error; the points within are inserted as before.
TEST(OccupancyMap, PointsBeyondTheReachAreLeftOutAndCounted) {
  for (const InsertMode mode : {InsertMode::kOccupiedOnly, InsertMode::kRayCasting}) {
    OccupancyMapOptions o;
    o.resolution = 0.02;
    o.mode = mode;
    OccupancyMap map(o);
    const double reach = map.reach();
    EXPECT_DOUBLE_EQ(reach, 0.02 * 32768);
    EXPECT_TRUE(map.reaches({-reach, 0, 0}));
    EXPECT_TRUE(map.reaches({reach - 1e-6, 0, 0}));
    EXPECT_FALSE(map.reaches({reach, 0, 0}));
    EXPECT_FALSE(map.reaches({0, -reach - 0.02, 0}));
    EXPECT_FALSE(map.reaches({0, 0, 1e300}));
    PointCloud cloud;
    cloud.points = {{0.5f, 0, 1}, {700.0f, 0, 1}, {0, -3.0e38f, 1}, {0.55f, 0, 1}, {0, 0, -656.0f}};
    EXPECT_EQ(map.insert(cloud), 3u) << static_cast<int>(mode);
    EXPECT_TRUE(map.isOccupied({0.5, 0, 1}));
    EXPECT_TRUE(map.isOccupied({0.55, 0, 1}));
    EXPECT_FALSE(map.isOccupied({700, 0, 1}));  // beyond: not occupied, and no undefined cast
    EXPECT_EQ(map.numOccupied(), 2u);
    // Placed by the pose: the same cloud shifted by 600 m leaves one more point out.
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() << -600, 0, 0;
    EXPECT_EQ(map.insert(cloud, X), 2u);  // 700 - 600 is within; 0.5 - 600 too; the float range and -656 m are not
  }
  OccupancyMapOptions o;
  o.mode = InsertMode::kRayCasting;
  OccupancyMap map(o);
  PointCloud cloud;
  cloud.points = {{0.5f, 0, 1}};
  cloud.sensor_origin << 0, 0, 800;
  try {
    map.insert(cloud);
    ADD_FAILURE() << "a sensor origin beyond the reach was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the sensor origin (0, 0, 800) m lies beyond the map's reach"));
  }
  EXPECT_EQ(map.numOccupied(), 0u);
}

// Both insertions occupy exactly the voxels that hold a point, whatever the order and repetition
// of the points (brute force: each point's voxel by floor division); the random cloud repeats
// voxels many times, in runs and scattered, as a camera frame does.
TEST(OccupancyMap, AFreshMapOccupiesExactlyTheVoxelsThatHoldAPoint) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-0.3f, 0.3f);
  PointCloud cloud;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3f p(U(rng), U(rng), 1.0f + 0.2f * U(rng));
    for (int r = 0; r < 1 + i % 3; ++r) cloud.points.push_back(p);  // runs of the same point
  }
  for (int i = 0; i < 500; ++i) cloud.points.push_back(cloud.points[(i * 7919) % cloud.points.size()]);
  const double res = 0.02;
  std::set<std::array<long, 3>> expected;
  for (const Eigen::Vector3f& p : cloud.points) {
    expected.insert({std::lround(std::floor(p.x() / res)), std::lround(std::floor(p.y() / res)),
                     std::lround(std::floor(p.z() / res))});
  }
  for (const InsertMode mode : {InsertMode::kOccupiedOnly, InsertMode::kRayCasting}) {
    OccupancyMapOptions o;
    o.resolution = res;
    o.mode = mode;
    OccupancyMap map(o);
    map.insert(cloud);
    std::set<std::array<long, 3>> got;
    for (const Eigen::Vector3d& c : map.occupiedCentres()) {
      got.insert({std::lround(std::floor(c.x() / res)), std::lround(std::floor(c.y() / res)),
                  std::lround(std::floor(c.z() / res))});
    }
    // A ray to a far point may cross a near point's voxel: occupied wins within one frame.
    EXPECT_EQ(got, expected) << (mode == InsertMode::kOccupiedOnly ? "occupied only" : "ray casting");
  }
}

}  // namespace
}  // namespace irk::geometry
