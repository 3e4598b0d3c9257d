#pragma once
// Closed-form and one-dimensional-search kernels of the distance queries (internal to geometry):
// closest points of segments, segment–box, segment–convex set, and the depth of a segment inside
// a box or a cylinder. Frames: every input and output is in the frame the caller gives, except
// where a transform X is passed (then the outputs are in the world through X).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>

#include "irk/vpcm.hpp"

namespace irk::geometry::detail {

/// Closest points of segments [p1, q1] and [p2, q2]: the parameters s, t ∈ [0, 1] of the points
/// p1 + s (q1 − p1) and p2 + t (q2 − p2). Degenerate segments (points) and parallel ones are
/// handled (for parallel segments s = 0 unless the ends decide otherwise).
void segmentSegment(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                    const Eigen::Vector3d& q2, double& s, double& t);

/// The parameter u ∈ [0, 1] of the point of segment a + u (b − a) nearest to p (0 for a point):
/// the paper's critical point O_C of a link for an obstacle point (eq. 14–15 and its three cases).
inline double closestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  return len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
}

/// The point of the triangle abc nearest to p (by the Voronoi regions of its vertices, edges and face).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c);

/// A unit vector perpendicular to v (v ≠ 0), for touching shapes with no defined direction.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& v);

/// Fills a witness from the nearest points of two round shapes (sphere-swept cores): the cores'
/// closest points q_link, q_obs and the radii to subtract. Coincident cores take a normal
/// perpendicular to `fallback_axis`.
void roundWitness(const Eigen::Vector3d& q_link, double r_link, const Eigen::Vector3d& q_obs, double r_obs,
                  const Eigen::Vector3d& fallback_axis, Witness& w);

/// The minimiser over [0, 1] of a convex (unimodal) f by golden-section search, to `tolerance` or
/// after `iterations`; the ends are the caller's to check (f may be flat there).
template <typename F>
double goldenSectionArgmin(F f, int iterations, double tolerance) {
  constexpr double g = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < iterations && hi - lo > tolerance; ++k) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  return 0.5 * (lo + hi);
}

/// Where the deepest point of a segment (direction d) sits on the crease of two pieces of a
/// solid's signed distance, with outward normals n_i and n_j: when the pieces slope oppositely
/// along the segment, the crease moves with λ n_i + (1 − λ) n_j, λ si + (1 − λ) sj = 0
/// (normalised); otherwise n_i alone.
Eigen::Vector3d creaseNormal(const Eigen::Vector3d& n_i, const Eigen::Vector3d& n_j, const Eigen::Vector3d& d);

/// A segment a–b (box frame) that enters the box of half extents h: the point of the segment
/// deepest inside, by the signed distance to the box surface sd(p) = max_i (|p_i| − h_i), convex
/// along the segment. Writes the witness of a capsule of radius r (distance sd − r) with the normal
/// along which that depth changes: the nearest face's outward normal, or on the crease between
/// two faces their combination (creaseNormal). Outputs in the world through X.
void deepestInBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& h, double r,
                  const Eigen::Isometry3d& X, Witness& w);

/// The same for a solid cylinder (axis z, radius R, half length H): sd(p) = max(ρ(p) − R, |p_z| − H).
/// The pieces are the mantle (normal radial; where the segment crosses the axis, the common
/// perpendicular of the two) and the nearer cap.
void deepestInCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double R, double H, double r,
                       const Eigen::Isometry3d& X, Witness& w);

/// Exact distance from segment a + u (b − a), u ∈ [0, 1], to the box |x_i| ≤ h_i (box frame): the
/// squared distance is a convex piecewise quadratic in u with at most six breakpoints. Returns the
/// distance, the minimising u and the nearest point of the box.
double segmentToBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& h, double& u_best,
                    Eigen::Vector3d& on_box);

/// Nearest point of a solid cylinder (radius r, half length h, along z, centred) to p.
Eigen::Vector3d nearestOnCylinder(const Eigen::Vector3d& p, double r, double h);

/// Signed distance from q (the box's frame, half extents h) to the box's surface (negative
/// inside), and its nearest point.
double signedToBox(const Eigen::Vector3d& q, const Eigen::Vector3d& h, Eigen::Vector3d& nearest);

/// The same for a cylinder along z (radius r, half length h).
double signedToCylinder(const Eigen::Vector3d& q, double r, double h, Eigen::Vector3d& nearest);

/// min over the segment [a, b] of the distance to a convex set given by its nearest-point map: the
/// distance along a segment is convex in the parameter, so a golden-section search finds it.
template <typename Nearest>
double segmentToConvex(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Nearest nearest, double& u_best,
                       Eigen::Vector3d& on_set) {
  auto f = [&](double u) {
    const Eigen::Vector3d p = a + u * (b - a);
    return (p - nearest(p)).squaredNorm();
  };
  u_best = goldenSectionArgmin(f, 60, 1e-13);
  for (double end : {0.0, 1.0}) {  // the minimum may sit at an end where f is flat
    if (f(end) < f(u_best)) u_best = end;
  }
  const Eigen::Vector3d p = a + u_best * (b - a);
  on_set = nearest(p);
  return (p - on_set).norm();
}

}  // namespace irk::geometry::detail
