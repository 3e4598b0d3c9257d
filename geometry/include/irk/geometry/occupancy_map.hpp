#pragma once
/// @file
/// An occupancy map (OctoMap's OcTree, kept out of this header) built from point clouds or loaded
/// from .bt / .ot files, and updated frame to frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "irk/geometry/point_cloud.hpp"

namespace irk::geometry {

/// How a cloud enters the map.
enum class InsertMode {
  kRayCasting,    ///< Rays from the sensor origin: cells on the way are freed, end points occupied.
  kOccupiedOnly,  ///< End points occupied, nothing freed (faster; for static captures).
};

struct OccupancyMapOptions {
  double resolution = 0.02;   ///< Voxel edge (m) > 0.
  double max_range = -1.0;    ///< Rays longer than this are cut (m); < 0: no limit.
  InsertMode mode = InsertMode::kRayCasting;
  void validate() const;
};

class OccupancyMap {
 public:
  explicit OccupancyMap(const OccupancyMapOptions& options = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  /// True when `path` names an OctoMap file by its extension (.bt or .ot), the files load() reads.
  static bool isMapFile(const std::string& path);

  /// Loads a .bt (binary) or .ot (full) OctoMap file. @throws InputError naming the file.
  static OccupancyMap load(const std::string& path);

  /// Writes the map as a .bt (binary: occupancy only) or .ot (full) OctoMap file.
  /// @throws InputError naming the file when it cannot be written or the extension is neither.
  void save(const std::string& path) const;

  /// Inserts a cloud whose frame sits at X_WC in the world. Its points are in that frame (as PCD
  /// stores them); rays start from its sensor_origin (PCD VIEWPOINT), also in that frame.
  /// @returns the number of points left out because they lie beyond the map's reach (reaches()).
  /// @throws InputError when rays are cast and the sensor origin lies beyond the map's reach.
  std::size_t insert(const PointCloud& cloud, const Eigen::Isometry3d& X_WC = Eigen::Isometry3d::Identity());

  /// How far the map reaches from the world origin along each axis (m): 2^15 voxels (OctoMap's
  /// keys have 16 bits), 655.36 m at 2 cm.
  double reach() const;
  /// True when the world point p lies within the map's reach, each coordinate in [-reach(), reach()).
  bool reaches(const Eigen::Vector3d& p) const;

  /// Clears the map (for a replay that rebuilds each frame).
  void clear();

  double resolution() const;
  std::size_t numOccupied() const;
  /// Centres of the occupied leaves, each expanded to the finest resolution.
  std::vector<Eigen::Vector3d> occupiedCentres() const;
  /// True when the voxel at p is known and occupied.
  bool isOccupied(const Eigen::Vector3d& p) const;

 private:
  friend struct OccupancyMapAccess;  // the geometry layer's bridge to FCL (src/)
  struct Impl;
  std::unique_ptr<Impl> impl_;
  OccupancyMapOptions options_;
};

}  // namespace irk::geometry
