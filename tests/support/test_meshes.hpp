#pragma once
// Meshes made in code for the tests of the link shapes.

#include <Eigen/Core>
#include <cmath>

#include "irk/geometry/shapes.hpp"

namespace irk::test {

using geometry::Mesh;

// A tube bent through a quarter circle (radius 0.15 about the z axis, tube radius 0.03): curved
// and concave; `along` and `around` steps; its ends closed by fans about their centres.
inline Mesh bentTube(int along, int around = 16) {
  Mesh m;
  for (int i = 0; i <= along; ++i) {
    const double a = 0.5 * M_PI * i / along;
    const Eigen::Vector3d centre(0.15 * std::cos(a), 0.15 * std::sin(a), 0.0), radial = centre.normalized();
    for (int j = 0; j < around; ++j) {
      const double b = 2 * M_PI * j / around;
      m.vertices.push_back(centre + 0.03 * (std::cos(b) * radial + std::sin(b) * Eigen::Vector3d::UnitZ()));
    }
  }
  for (int i = 0; i < along; ++i) {
    for (int j = 0; j < around; ++j) {
      const int a = i * around + j, b = i * around + (j + 1) % around;
      m.triangles.emplace_back(a, b, b + around);
      m.triangles.emplace_back(a, b + around, a + around);
    }
  }
  for (const int ring : {0, along}) {  // the ends: fans about a centre vertex
    const double a = 0.5 * M_PI * ring / along;
    m.vertices.emplace_back(0.15 * std::cos(a), 0.15 * std::sin(a), 0.0);
    const int c = static_cast<int>(m.vertices.size()) - 1;
    for (int j = 0; j < around; ++j) m.triangles.emplace_back(c, ring * around + (j + 1) % around, ring * around + j);
  }
  return m;
}

}  // namespace irk::test
