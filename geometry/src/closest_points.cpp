#include "closest_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace irk::geometry::detail {

// Closest points of segments [p1, q1] and [p2, q2]: parameters s, t in [0, 1].
void segmentSegment(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                    const Eigen::Vector3d& q2, double& s, double& t) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double tiny = 1e-18;
  if (a <= tiny && e <= tiny) {
    s = t = 0.0;
    return;
  }
  if (a <= tiny) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= tiny) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > tiny * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

// A unit vector perpendicular to v (v ≠ 0), for touching shapes with no defined direction.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& v) {
  const Eigen::Vector3d c = std::abs(v.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d p = v.cross(c);
  return p.norm() > 0 ? Eigen::Vector3d(p.normalized()) : Eigen::Vector3d::UnitZ();
}

// eq. 16: the witness direction r = (p_c − p_o)/|p_c − p_o| (here of the cores' closest points).
// Fills a witness from the nearest points of two round shapes: the cores' closest points q_link,
// q_obs and the radii to subtract.
void roundWitness(const Eigen::Vector3d& q_link, double r_link, const Eigen::Vector3d& q_obs, double r_obs,
                  const Eigen::Vector3d& fallback_axis, Witness& w) {
  Eigen::Vector3d n = q_link - q_obs;
  const double core = n.norm();
  n = core > 1e-12 ? Eigen::Vector3d(n / core) : anyPerpendicular(fallback_axis);
  w.distance = core - r_link - r_obs;
  w.normal_W = n;
  w.p_link_W = q_link - r_link * n;
  w.p_obstacle_W = q_obs + r_obs * n;
}

// Where the deepest point of a segment (direction d) sits on the crease of two pieces of a
// solid's signed distance, with outward normals n_i and n_j: when the pieces slope oppositely
// along the segment, the crease moves with λ n_i + (1 − λ) n_j, λ si + (1 − λ) sj = 0 (normalised);
// otherwise n_i alone.
Eigen::Vector3d creaseNormal(const Eigen::Vector3d& n_i, const Eigen::Vector3d& n_j, const Eigen::Vector3d& d) {
  const double si = n_i.dot(d), sj = n_j.dot(d);  // slopes of the two pieces
  if (!(si * sj < 0.0)) return n_i;
  const double lambda = sj / (sj - si);
  return (lambda * n_i + (1.0 - lambda) * n_j).normalized();
}

// A segment a–b (box frame) that enters the box of half extents h: the point of the segment
// deepest inside, by the signed distance to the box surface sd(p) = max_i (|p_i| − h_i), which is
// convex along the segment (golden-section search). Writes the witness of a capsule of radius r
// (distance sd − r) with the normal along which that depth changes: the nearest face's outward
// normal, or, where the deepest point sits on the crease between two faces (the two pieces
// cross there, one rising and one falling along the segment), the combination of the two normals
// that the crease moves with (normalised). In the world through X.
void deepestInBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& h, double r,
                  const Eigen::Isometry3d& X, Witness& w) {
  const Eigen::Vector3d d = b - a;
  auto sd = [&](double u) { return ((a + u * d).cwiseAbs() - h).maxCoeff(); };
  double u = goldenSectionArgmin(sd, 80, 1e-14);
  for (double end : {0.0, 1.0}) u = sd(end) <= sd(u) ? end : u;
  const Eigen::Vector3d p = a + u * d;
  const Eigen::Vector3d f = p.cwiseAbs() - h;
  int i = 0;
  f.maxCoeff(&i);
  auto faceNormal = [&](int axis) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = p[axis] >= 0.0 ? 1.0 : -1.0;
    return n;
  };
  Eigen::Vector3d n = faceNormal(i);
  // A crease: another face within rounding of the deepest, with the opposite slope along the segment.
  const double tie = 1e-9 * std::max(1.0, d.norm());
  if (u > 0.0 && u < 1.0) {
    for (int j = 0; j < 3; ++j) {
      if (j == i || f[i] - f[j] > tie) continue;
      n = creaseNormal(faceNormal(i), faceNormal(j), d);
      break;
    }
  }
  Eigen::Vector3d face = p;
  face[i] = (p[i] >= 0.0 ? 1.0 : -1.0) * h[i];
  w.distance = sd(u) - r;
  w.normal_W = X.linear() * n;
  w.p_link_W = X * p;
  w.p_obstacle_W = X * face;
}

// The same for a solid cylinder (axis z, radius R, half length H): sd(p) = max(ρ(p) − R, |p_z| − H)
// with ρ the distance from the axis, convex along the segment. The pieces are the mantle (normal
// radial; where the segment crosses the axis, the common perpendicular of the two) and the nearer
// cap; at their crease the normal combines both as the crease moves.
void deepestInCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double R, double H, double r,
                       const Eigen::Isometry3d& X, Witness& w) {
  const Eigen::Vector3d d = b - a;
  auto mantle = [&](const Eigen::Vector3d& p) { return std::hypot(p.x(), p.y()) - R; };
  auto cap = [&](const Eigen::Vector3d& p) { return std::abs(p.z()) - H; };
  auto sd = [&](double u) {
    const Eigen::Vector3d p = a + u * d;
    return std::max(mantle(p), cap(p));
  };
  double u = goldenSectionArgmin(sd, 80, 1e-14);
  for (double end : {0.0, 1.0}) u = sd(end) <= sd(u) ? end : u;
  const Eigen::Vector3d p = a + u * d;
  const double rho = std::hypot(p.x(), p.y());
  Eigen::Vector3d n_mantle;
  if (rho > 1e-12) {
    n_mantle = Eigen::Vector3d(p.x() / rho, p.y() / rho, 0.0);
  } else {
    const Eigen::Vector3d across(d.y(), -d.x(), 0.0);  // d × z
    n_mantle = across.norm() > 1e-12 ? Eigen::Vector3d(across.normalized()) : Eigen::Vector3d::UnitX();
  }
  const Eigen::Vector3d n_cap(0.0, 0.0, p.z() >= 0.0 ? 1.0 : -1.0);
  const double fm = mantle(p), fc = cap(p);
  const bool on_mantle = fm >= fc;
  Eigen::Vector3d n = on_mantle ? n_mantle : n_cap;
  const double tie = 1e-9 * std::max(1.0, d.norm());
  if (u > 0.0 && u < 1.0 && std::abs(fm - fc) <= tie) n = creaseNormal(n_mantle, n_cap, d);
  Eigen::Vector3d surface = p;
  if (on_mantle) {
    surface.head<2>() = R * n_mantle.head<2>();
  } else {
    surface.z() = n_cap.z() * H;
  }
  w.distance = sd(u) - r;
  w.normal_W = X.linear() * n;
  w.p_link_W = X * p;
  w.p_obstacle_W = X * surface;
}

// Exact distance from segment a + u (b − a), u ∈ [0, 1], to the box |x_i| ≤ h_i: the squared
// distance is a convex piecewise quadratic in u with at most six breakpoints.
double segmentToBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& h, double& u_best,
                    Eigen::Vector3d& on_box) {
  const Eigen::Vector3d d = b - a;
  double breaks[8];
  int n = 0;
  breaks[n++] = 0.0;
  breaks[n++] = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (double side : {-h[i], h[i]}) {
      const double u = (side - a[i]) / d[i];
      if (u > 0.0 && u < 1.0) breaks[n++] = u;
    }
  }
  for (int i = 1; i < n; ++i) {  // insertion sort: at most eight values
    for (int j = i; j > 0 && breaks[j] < breaks[j - 1]; --j) std::swap(breaks[j], breaks[j - 1]);
  }
  double best = std::numeric_limits<double>::infinity();
  u_best = 0.0;
  auto value = [&](double u) {
    const Eigen::Vector3d p = a + u * d;
    return (p - p.cwiseMax(-h).cwiseMin(h)).squaredNorm();
  };
  for (int k = 0; k + 1 < n; ++k) {
    const double mid = 0.5 * (breaks[k] + breaks[k + 1]);
    const Eigen::Vector3d p = a + mid * d;
    // On this piece each axis is inside, or outside on a fixed side: a plain quadratic.
    double num = 0.0, den = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (p[i] > h[i]) {
        num += (a[i] - h[i]) * d[i];
        den += d[i] * d[i];
      } else if (p[i] < -h[i]) {
        num += (a[i] + h[i]) * d[i];
        den += d[i] * d[i];
      }
    }
    const double u = den > 0 ? std::clamp(-num / den, breaks[k], breaks[k + 1]) : mid;
    const double f = value(u);
    if (f < best) {
      best = f;
      u_best = u;
    }
  }
  for (double end : {0.0, 1.0}) {
    if (value(end) < best) {
      best = value(end);
      u_best = end;
    }
  }
  const Eigen::Vector3d p = a + u_best * d;
  on_box = p.cwiseMax(-h).cwiseMin(h);
  return std::sqrt(best);
}

// Nearest point of a solid cylinder (radius r, half length h, along z, centred) to p.
Eigen::Vector3d nearestOnCylinder(const Eigen::Vector3d& p, double r, double h) {
  Eigen::Vector3d q = p;
  const double rho = std::hypot(p.x(), p.y());
  if (rho > r) {
    q.x() *= r / rho;
    q.y() *= r / rho;
  }
  q.z() = std::clamp(p.z(), -h, h);
  return q;
}

Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  // Barycentric coordinates from the dot products of p − a, p − b, p − c with the edges: each sign
  // test decides whether p projects beyond a vertex, onto an edge, or into the face.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = va + vb + vc;
  if (!(std::abs(denominator) > 0.0)) return a;  // a degenerate triangle: its first vertex
  const double v = vb / denominator, w = vc / denominator;
  return a + v * ab + w * ac;
}

double signedToBox(const Eigen::Vector3d& q, const Eigen::Vector3d& h, Eigen::Vector3d& nearest) {
  const Eigen::Vector3d over = q.cwiseAbs() - h;
  if ((over.array() > 0.0).any()) {
    nearest = q.cwiseMax(-h).cwiseMin(h);
    return (q - nearest).norm();
  }
  Eigen::Index k = 0;
  const double depth = over.maxCoeff(&k);  // the nearest face
  nearest = q;
  nearest[k] = q[k] < 0.0 ? -h[k] : h[k];
  return depth;
}

double signedToCylinder(const Eigen::Vector3d& q, double r, double h, Eigen::Vector3d& nearest) {
  const double rho = std::hypot(q.x(), q.y());
  if (rho > r || std::abs(q.z()) > h) {
    nearest = nearestOnCylinder(q, r, h);
    return (q - nearest).norm();
  }
  const double to_mantle = rho - r, to_cap = std::abs(q.z()) - h;
  nearest = q;
  if (to_cap >= to_mantle) {
    nearest.z() = q.z() < 0.0 ? -h : h;
    return to_cap;
  }
  const Eigen::Vector2d radial = rho > 0.0 ? Eigen::Vector2d(q.x() / rho, q.y() / rho) : Eigen::Vector2d(1.0, 0.0);
  nearest.x() = r * radial.x();
  nearest.y() = r * radial.y();
  return to_mantle;
}

}  // namespace irk::geometry::detail
