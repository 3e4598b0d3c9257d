#pragma once
// A large link mesh made at run time (never committed): a bumpy ellipsoid as a binary STL with
// three vertices a triangle, as CAD exports write them. For the link-mesh test and benchmark.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

namespace irk::test {

/// The ellipsoid's surface at (θ, φ): 0.1 × 0.05 × 0.05 m half-axes about (0.3, 0, 0), bumps of 5 %.
inline Eigen::Vector3d bumpyEllipsoid(double theta, double phi) {
  const double r = 0.05 * (1.0 + 0.05 * std::sin(7.0 * theta) * std::cos(5.0 * phi));
  return {0.3 + 2.0 * r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta)};
}

/// Writes the ellipsoid on an n × n grid of (θ, φ): 2 n² triangles (n = 708: 1 002 528). Returns `path`.
inline std::string writeBumpyEllipsoidStl(const std::string& path, int n) {
  std::ofstream out(path, std::ios::binary);
  const char header[80] = "irk test: bumpy ellipsoid";
  out.write(header, sizeof header);
  const std::uint32_t count = 2u * static_cast<std::uint32_t>(n) * static_cast<std::uint32_t>(n);
  out.write(reinterpret_cast<const char*>(&count), 4);
  auto corner = [&](int i, int j) { return bumpyEllipsoid(M_PI * i / n, 2.0 * M_PI * j / n); };
  auto triangle = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    float record[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) record[3 + k] = static_cast<float>(a[k]), record[6 + k] = static_cast<float>(b[k]),
                                record[9 + k] = static_cast<float>(c[k]);
    out.write(reinterpret_cast<const char*>(record), sizeof record);
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      triangle(corner(i, j), corner(i + 1, j), corner(i + 1, j + 1));
      triangle(corner(i, j), corner(i + 1, j + 1), corner(i, j + 1));
    }
  }
  return path;
}

}  // namespace irk::test
