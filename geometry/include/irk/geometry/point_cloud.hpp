#pragma once
/// @file
/// Point clouds from files: PCD (ascii, binary, binary_compressed), PLY (ascii, binary) and plain
/// "x y z" text. Points that are not finite are dropped.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace irk::geometry {

/// A point cloud in the frame its file uses, with the acquisition viewpoint the file gives (PCD
/// VIEWPOINT: the sensor pose in that frame; identity otherwise). Points are not moved by it.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;  ///< Finite points only.
  std::size_t width = 0, height = 1;    ///< As in the file; organised when height > 1.
  std::size_t dropped = 0;              ///< Points dropped for NaN or Inf coordinates.
  Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();
  Eigen::Quaterniond sensor_orientation = Eigen::Quaterniond::Identity();
  std::string source;                   ///< File path.
  bool organized() const { return height > 1; }
};

/// Reads a PCD file (v0.7 and earlier headers; x, y, z of type F, size 4 or 8).
/// @throws InputError naming the file, the header line or the field, for anything malformed,
///         truncated or unsupported.
PointCloud readPcd(const std::string& path);

/// Reads the vertex element of a PLY file (ascii, binary_little_endian, binary_big_endian).
/// @throws InputError as readPcd.
PointCloud readPly(const std::string& path);

/// Reads "x y z" text, one point a line (further columns ignored, # starts a comment).
/// @throws InputError naming the file and line.
PointCloud readXyz(const std::string& path);

/// Reads a cloud by its extension: .pcd, .ply, .xyz or .txt.
/// @throws InputError for another extension or a bad file.
PointCloud readPointCloud(const std::string& path);

}  // namespace irk::geometry
