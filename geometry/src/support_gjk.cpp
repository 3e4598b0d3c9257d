// GJK on support functions (support_gjk.hpp): the simplex of the cores' difference A − B closest
// to the origin, by the regions of its features (Ericson, Real-Time Collision Detection, 5.1).

#include "support_gjk.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

namespace irk::geometry::detail {

Eigen::Vector3d SupportShape::support(const Eigen::Vector3d& d) const {
  switch (kind) {
    case Kind::kPoint:
      return a;
    case Kind::kSegment:
      return d.dot(b - a) > 0.0 ? b : a;
    case Kind::kBox: {
      const Eigen::Vector3d l = X.linear().transpose() * d;
      return X * Eigen::Vector3d(l.x() >= 0.0 ? half.x() : -half.x(), l.y() >= 0.0 ? half.y() : -half.y(),
                                 l.z() >= 0.0 ? half.z() : -half.z());
    }
    case Kind::kCylinder: {
      const Eigen::Vector3d l = X.linear().transpose() * d;
      const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
      const double s = rho > 1e-300 ? half.x() / rho : 0.0;
      return X * Eigen::Vector3d(s * l.x(), s * l.y(), l.z() >= 0.0 ? half.y() : -half.y());
    }
    case Kind::kVertices: {
      const Eigen::Vector3d l = X.linear().transpose() * d;
      const std::vector<Eigen::Vector3d>& v = *vertices;
      std::size_t best = 0;
      double most = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double s = v[k].dot(l);
        if (s > most) most = s, best = k;
      }
      return X * v[best];
    }
  }
  return a;
}

namespace {

// A vertex of the simplex: a point of A − B and the points of A and B it is the difference of.
struct Vertex {
  Eigen::Vector3d w, pa, pb;
};

struct Simplex {
  Vertex v[4];
  double lambda[4] = {0, 0, 0, 0};
  int n = 0;
  // Keeps the vertices listed (their weights given), in that order.
  void keep(std::initializer_list<std::pair<int, double>> kept) {
    Vertex next[4];
    double weights[4];
    int m = 0;
    for (const auto& [k, l] : kept) next[m] = v[k], weights[m++] = l;
    for (int k = 0; k < m; ++k) v[k] = next[k], lambda[k] = weights[k];
    n = m;
  }
};

// The closest point to the origin of the segment v0–v1: the simplex reduced to its feature.
void closestOnSegment(Simplex& s, int i, int j) {
  const Eigen::Vector3d &a = s.v[i].w, &b = s.v[j].w;
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? -a.dot(ab) / len2 : 0.0;
  if (t <= 0.0) {
    s.keep({{i, 1.0}});
  } else if (t >= 1.0) {
    s.keep({{j, 1.0}});
  } else {
    s.keep({{i, 1.0 - t}, {j, t}});
  }
}

// The squared distance of the origin to the closest point of the triangle (i, j, k) of s, its
// feature's vertices and weights written to (ids, weights, count).
double closestOnTriangle(const Simplex& s, int i, int j, int k, int* ids, double* weights, int& count) {
  const Eigen::Vector3d &a = s.v[i].w, &b = s.v[j].w, &c = s.v[k].w;
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = -a;
  auto one = [&](int id, const Eigen::Vector3d& p) {
    ids[0] = id, weights[0] = 1.0, count = 1;
    return p.squaredNorm();
  };
  auto two = [&](int id0, int id1, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double t) {
    ids[0] = id0, ids[1] = id1, weights[0] = 1.0 - t, weights[1] = t, count = 2;
    return (p0 + t * (p1 - p0)).squaredNorm();
  };
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return one(i, a);
  const Eigen::Vector3d bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return one(j, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return two(i, j, a, b, d1 / (d1 - d3));
  const Eigen::Vector3d cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return one(k, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return two(i, k, a, c, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return two(j, k, b, c, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) {  // a degenerate triangle: its best edge
    int best_ids[2];
    double best_w[2], best = std::numeric_limits<double>::infinity();
    int best_count = 0;
    const int edges[3][2] = {{i, j}, {j, k}, {i, k}};
    for (const auto& e : edges) {
      const Eigen::Vector3d &p = s.v[e[0]].w, &q = s.v[e[1]].w;
      const double len2 = (q - p).squaredNorm();
      const double t = len2 > 0.0 ? std::clamp(-p.dot(q - p) / len2, 0.0, 1.0) : 0.0;
      const double d = (p + t * (q - p)).squaredNorm();
      if (d < best) best = d, best_ids[0] = e[0], best_ids[1] = e[1], best_w[0] = 1.0 - t, best_w[1] = t, best_count = 2;
    }
    for (int m = 0; m < best_count; ++m) ids[m] = best_ids[m], weights[m] = best_w[m];
    count = best_count;
    return best;
  }
  const double v = vb / denom, w = vc / denom;
  ids[0] = i, ids[1] = j, ids[2] = k;
  weights[0] = 1.0 - v - w, weights[1] = v, weights[2] = w;
  count = 3;
  return (a + v * ab + w * ac).squaredNorm();
}

void reduceTriangle(Simplex& s, int i, int j, int k) {
  int ids[3];
  double weights[3];
  int count = 0;
  closestOnTriangle(s, i, j, k, ids, weights, count);
  if (count == 1) s.keep({{ids[0], weights[0]}});
  if (count == 2) s.keep({{ids[0], weights[0]}, {ids[1], weights[1]}});
  if (count == 3) s.keep({{ids[0], weights[0]}, {ids[1], weights[1]}, {ids[2], weights[2]}});
}

// Whether the origin and the point d lie on opposite sides of the plane (a, b, c) (or d on it).
bool originOutside(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double so = -a.dot(n), sd = (d - a).dot(n);
  return so * sd <= 0.0;
}

// The tetrahedron: the closest of its faces that face the origin; false when it contains the origin.
bool reduceTetrahedron(Simplex& s) {
  const int faces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
  double best = std::numeric_limits<double>::infinity();
  int best_ids[3], best_count = 0;
  double best_w[3];
  for (const auto& f : faces) {
    if (!originOutside(s.v[f[0]].w, s.v[f[1]].w, s.v[f[2]].w, s.v[f[3]].w)) continue;
    int ids[3];
    double weights[3];
    int count = 0;
    const double d = closestOnTriangle(s, f[0], f[1], f[2], ids, weights, count);
    if (d < best) {
      best = d, best_count = count;
      for (int m = 0; m < count; ++m) best_ids[m] = ids[m], best_w[m] = weights[m];
    }
  }
  if (best_count == 0) return false;
  if (best_count == 1) s.keep({{best_ids[0], best_w[0]}});
  if (best_count == 2) s.keep({{best_ids[0], best_w[0]}, {best_ids[1], best_w[1]}});
  if (best_count == 3) s.keep({{best_ids[0], best_w[0]}, {best_ids[1], best_w[1]}, {best_ids[2], best_w[2]}});
  return true;
}

// The simplex's closest point to the origin, and its feature kept; false: the origin is inside.
bool reduce(Simplex& s) {
  switch (s.n) {
    case 1:
      s.lambda[0] = 1.0;
      return true;
    case 2:
      closestOnSegment(s, 0, 1);
      return true;
    case 3:
      reduceTriangle(s, 0, 1, 2);
      return true;
    default:
      return reduceTetrahedron(s);
  }
}

Eigen::Vector3d pointOf(const Simplex& s) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < s.n; ++k) p += s.lambda[k] * s.v[k].w;
  return p;
}

}  // namespace

bool coreDistance(const SupportShape& A, const SupportShape& B, const Eigen::Vector3d& guess, CoreDistance& out) {
  constexpr double kTouching = 1e-9;
  constexpr int kIterations = 64;
  constexpr double kGap = 1e-10;  // m: a smooth core's witness within ~sqrt(kGap · radius) (2 µm at 5 cm)
  Simplex s;
  Eigen::Vector3d d = guess.squaredNorm() > 0.0 ? guess : Eigen::Vector3d(A.support(Eigen::Vector3d::UnitX()) - B.support(-Eigen::Vector3d::UnitX()));
  if (!(d.squaredNorm() > 0.0)) d = Eigen::Vector3d::UnitX();
  // v: the simplex's closest point to the origin (A − B), so that −v points from it to the origin.
  s.v[0].pa = A.support(-d);
  s.v[0].pb = B.support(d);
  s.v[0].w = s.v[0].pa - s.v[0].pb;
  s.lambda[0] = 1.0;
  s.n = 1;
  Eigen::Vector3d v = s.v[0].w;
  double best = v.squaredNorm();
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    if (best <= kTouching * kTouching) return false;
    Vertex next;
    next.pa = A.support(-v);
    next.pb = B.support(v);
    next.w = next.pa - next.pb;
    // No point of A − B nearer the origin along v than the simplex's: v is the closest (to round-off).
    // The gap between the distance's upper bound |v| and its lower bound v·w/|v|, at most kGap.
    if (best - v.dot(next.w) <= kGap * std::sqrt(best)) break;
    bool known = false;
    for (int k = 0; k < s.n; ++k) known = known || (s.v[k].w - next.w).squaredNorm() <= 1e-24;
    if (known) break;
    const Simplex kept = s;
    s.v[s.n++] = next;
    if (!reduce(s)) return false;  // the origin inside: the cores overlap
    const Eigen::Vector3d nearer = pointOf(s);
    const double squared = nearer.squaredNorm();
    if (squared >= best) {  // no progress (round-off): the last simplex is the answer
      s = kept;
      break;
    }
    v = nearer, best = squared;
  }
  if (best <= kTouching * kTouching) return false;
  out.on_a.setZero();
  out.on_b.setZero();
  for (int k = 0; k < s.n; ++k) out.on_a += s.lambda[k] * s.v[k].pa, out.on_b += s.lambda[k] * s.v[k].pb;
  out.distance = (out.on_a - out.on_b).norm();
  return out.distance > kTouching;
}

}  // namespace irk::geometry::detail
