#pragma once
// What the two cloud structures (voxel_index, voxel_tree) share (internal to geometry): the float
// kernel that gives voxels their squared distance to a capsule's axis and their section, the
// per-section nearest voxel so far, and the sections kept at the end (nearest first, thinned).
// Both structures run the same kernel on the same voxels, so that they pick the same voxel.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hull_distance.hpp"
#include "voxel_index.hpp"

namespace irk::geometry::detail {

/// One section's nearest voxel so far: the voxel (cloud frame), the witness point on the link
/// (cloud frame) and their distance less the radii.
struct SectionBest {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d voxel, on_link;
};

/// A capsule's axis a–b in the cloud frame, in the float terms of the kernel.
struct AxisFloats {
  Eigen::Vector3f a, ab;
  float inv_len2 = 0.0f, sections = 1.0f;
  AxisFloats(const Eigen::Vector3d& a_C, const Eigen::Vector3d& ab_C, int num_sections) {
    const double len2 = ab_C.squaredNorm();
    a = a_C.cast<float>();
    ab = ab_C.cast<float>();
    inv_len2 = static_cast<float>(len2 > 0 ? 1.0 / len2 : 0.0);
    sections = static_cast<float>(num_sections);
  }
};

/// The squared distances (float) of `length` (≤ 64) voxels to the axis and their sections (0..n−1).
inline void axisCore2(const AxisFloats& f, const float* x, const float* y, const float* z, int length, int sections,
                      float* core2_of, int* section_of) {
  float u_of[64];
  using Floats = Eigen::Map<const Eigen::ArrayXf>;
  const Floats xs(x, length), ys(y, length), zs(z, length);
  Eigen::Map<Eigen::ArrayXf> core2(core2_of, length), u(u_of, length);
  u = (((xs - f.a.x()) * f.ab.x() + (ys - f.a.y()) * f.ab.y() + (zs - f.a.z()) * f.ab.z()) * f.inv_len2)
          .max(0.0f)
          .min(1.0f);
  core2 = (xs - f.a.x() - u * f.ab.x()).square() + (ys - f.a.y() - u * f.ab.y()).square() +
          (zs - f.a.z() - u * f.ab.z()).square();
  Eigen::Map<Eigen::ArrayXi>(section_of, length) = (u * f.sections).cast<int>().min(sections - 1);
}

/// The sections' nearest voxels into `out` (world), nearest first; a section beyond `reach` is
/// left out, and so is one whose voxel lies within `thinning` of a kept one. Returns their number.
inline int keepSections(const SectionBest* best, int sections, double reach, double thinning,
                        const Eigen::Isometry3d& X, SectionWitness* out) {
  int order[16];
  for (int s = 0; s < sections; ++s) order[s] = s;
  std::sort(order, order + sections, [&](int x, int y) { return best[x].distance < best[y].distance; });
  Eigen::Vector3d kept[16];
  int num_kept = 0;
  for (int r = 0; r < sections; ++r) {
    const SectionBest& bs = best[order[r]];
    if (bs.distance > reach) break;
    bool near = false;
    for (int j = 0; j < num_kept; ++j) near |= (kept[j] - bs.voxel).norm() < thinning;
    if (near) continue;
    out[num_kept] = {order[r], X * bs.on_link, X * bs.voxel, bs.distance};
    kept[num_kept++] = bs.voxel;
  }
  return num_kept;
}

/// The measure of a capsule (axis a–b in the cloud frame, radius): the voxel's distance to the
/// axis recomputed in double, less the radius and half a voxel (voxels are balls of half a
/// voxel about their centres). Called for a voxel whose float squared core distance `core2`
/// beats the section's.
struct CapsuleMeasure {
  Eigen::Vector3d a, ab;
  double len2, radius, half;
  CapsuleMeasure(const Eigen::Vector3d& a_C, const Eigen::Vector3d& ab_C, double r, double half_voxel)
      : a(a_C), ab(ab_C), len2(ab_C.squaredNorm()), radius(r), half(half_voxel) {}
  void operator()(const Eigen::Vector3f& centre, float core2, SectionBest& best, float& best_core2) const {
    const Eigen::Vector3d p = centre.cast<double>();
    const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d q = a + u * ab;
    best_core2 = core2;
    best.voxel = p;
    best.on_link = q;
    best.distance = (p - q).norm() - radius - half;
  }
};

/// The measure of a convex hull inside a capsule of `radius` (which bounds it below): the voxel
/// centre's exact distance to the hull less half a voxel, the witness on the hull's surface.
/// Leaves best_core2 alone: every voxel the capsule bound lets through is measured.
struct HullMeasure {
  const HullDistance& hull;
  Eigen::Isometry3d to_link, from_link;  // cloud frame to the link's, and back
  double radius, half;
  HullMeasure(const HullDistance& h, const Eigen::Isometry3d& cloud_to_link, double r, double half_voxel)
      : hull(h), to_link(cloud_to_link), from_link(cloud_to_link.inverse()), radius(r), half(half_voxel) {}
  void operator()(const Eigen::Vector3f& centre, float core2, SectionBest& best, float&) const {
    const double lower = std::sqrt(static_cast<double>(core2)) - radius - half;
    if (lower >= best.distance) return;
    const Eigen::Vector3d p = to_link * centre.cast<double>();
    // The box bounds the distance of a centre outside it (inside it, the centre may be deep in the hull).
    const double box = hull.boxLowerBound(p);
    if (box > 0.0 && box - half >= best.distance) return;
    Eigen::Vector3d on_hull;
    const double d = hull.distance(p, best.distance + half, on_hull) - half;
    if (d >= best.distance) return;
    best.distance = d;
    best.voxel = centre.cast<double>();
    best.on_link = from_link * on_hull;
  }
};

}  // namespace irk::geometry::detail
