#pragma once
// How the viewer's page holds numbers: typed arrays as base64 of their bytes, poses as position
// and quaternion.

#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace irk::detail {

/// RFC 4648 base64 of raw bytes: typed arrays travel inside the page's JSON this way.
std::string base64(const void* data, std::size_t size);

template <class T>
std::string base64(const std::vector<T>& values) {
  return base64(values.data(), values.size() * sizeof(T));
}

/// Position and quaternion (x, y, z, qx, qy, qz, qw) of a pose, as the page reads it.
void appendPose(const Eigen::Isometry3d& X, std::vector<float>& out);

}  // namespace irk::detail
