#include "irk/geometry/proximity.hpp"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <array>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "octomap_access.hpp"

namespace irk::geometry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A link capsule in the world at the current configuration.
struct WorldCapsule {
  Eigen::Vector3d a, b;
  double radius;
  Eigen::Vector3d centre;
  double bound;  // radius of a sphere about centre containing the capsule
};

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

// The minimiser over [0, 1] of a convex (unimodal) f by golden-section search, to `tolerance` or
// after `iterations`; the ends are the caller's to check (f may be flat there).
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

fcl::Transform3d toFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

// Pose of an FCL capsule (centred, along z) for the segment [a, b].
fcl::Transform3d capsulePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() > 1e-12) {
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  }
  T.translation() = 0.5 * (a + b);
  return T;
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
  double best = kInf;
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

// min over the segment [a, b] of the distance to a convex set given by its nearest-point map: the
// distance along a segment is convex in the parameter, so a golden-section search finds it.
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

// Voxel centres grouped in cubic cells, cells grouped in blocks of 4×4×4 cells (in the obstacle
// frame). A query bounds the blocks, then the cells of the near blocks, then visits the voxels of
// the promising cells, nearest cells first.
struct VoxelIndex {
  struct Group {
    Eigen::Vector3d centre;
    int begin, end;      // cells of a block, or voxels of a cell
    double radius = 0;   // of a sphere about centre holding every voxel centre of the group
  };
  double cell = 0.08, resolution = 0.02;
  std::vector<Eigen::Vector3f> centres;  // float: half the memory traffic of the inner loop
  std::vector<Group> cells, blocks;
  std::vector<std::pair<double, int>> candidates, ordered;  // scratch for queries, sized at build
  std::vector<int> bands;
  void build(const OccupancyMap& map) {
    resolution = map.resolution();
    cell = 4.0 * resolution;
    const std::vector<Eigen::Vector3d> raw = map.occupiedCentres();
    // (block, cell, voxel) keys, sorted so that each block's cells and each cell's voxels are runs.
    std::vector<std::pair<std::array<int, 6>, int>> keyed;
    keyed.reserve(raw.size());
    auto floorDiv = [](int x, int d) { return x >= 0 ? x / d : -((-x + d - 1) / d); };
    for (int i = 0; i < static_cast<int>(raw.size()); ++i) {
      const Eigen::Vector3i c = (raw[i] / cell).array().floor().cast<int>();
      keyed.push_back({{floorDiv(c.x(), 4), floorDiv(c.y(), 4), floorDiv(c.z(), 4), c.x(), c.y(), c.z()}, i});
    }
    std::sort(keyed.begin(), keyed.end());
    centres.clear();
    cells.clear();
    blocks.clear();
    centres.reserve(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      const auto& k = keyed[i].first;
      const bool new_block = i == 0 || !std::equal(k.begin(), k.begin() + 3, keyed[i - 1].first.begin());
      const bool new_cell = new_block || !std::equal(k.begin() + 3, k.end(), keyed[i - 1].first.begin() + 3);
      if (new_block) {
        blocks.push_back({(Eigen::Vector3d(k[0], k[1], k[2]).array() + 0.5) * 4.0 * cell,
                          static_cast<int>(cells.size()), static_cast<int>(cells.size())});
      }
      if (new_cell) {
        cells.push_back({(Eigen::Vector3d(k[3], k[4], k[5]).array() + 0.5) * cell, static_cast<int>(i),
                         static_cast<int>(i)});
        blocks.back().end = static_cast<int>(cells.size());
      }
      centres.push_back(raw[keyed[i].second].cast<float>());
      cells.back().end = static_cast<int>(i + 1);
    }
    candidates.clear();
    // Tight spheres: the centroid of each cell's voxels and the farthest of them.
    for (Group& g : cells) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int v = g.begin; v < g.end; ++v) mean += centres[v].cast<double>();
      g.centre = mean / static_cast<double>(g.end - g.begin);
      for (int v = g.begin; v < g.end; ++v) g.radius = std::max(g.radius, (centres[v].cast<double>() - g.centre).norm());
    }
    candidates.reserve(cells.size());
    ordered.resize(cells.size());
    bands.resize(cells.size());
  }
};

// The triangles of one collision element, in its link's frame (primitives tessellated finely).
void appendTriangles(const CollisionElement& e, std::vector<Eigen::Vector3d>& vertices,
                     std::vector<fcl::Triangle>& triangles) {
  const int base = static_cast<int>(vertices.size());
  auto add = [&](const Eigen::Vector3d& p) { vertices.push_back(e.X_link_geometry * p); };
  const int n = 32;
  switch (e.type) {
    case GeometryType::kMesh: {
      const Mesh mesh = loadMesh(e.mesh_path, e.mesh_scale);
      for (const Eigen::Vector3d& v : mesh.vertices) add(v);
      for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(base + t.x(), base + t.y(), base + t.z());
      return;
    }
    case GeometryType::kBox: {
      for (int i = 0; i < 8; ++i) {
        add({(i & 1 ? 0.5 : -0.5) * e.size.x(), (i & 2 ? 0.5 : -0.5) * e.size.y(), (i & 4 ? 0.5 : -0.5) * e.size.z()});
      }
      const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
      for (const auto& f : faces) triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
      return;
    }
    case GeometryType::kCylinder: {
      const double r = e.size.x(), h = 0.5 * e.size.y();
      for (int i = 0; i < n; ++i) {
        const double phi = 2 * M_PI * i / n;
        add({r * std::cos(phi), r * std::sin(phi), -h});
        add({r * std::cos(phi), r * std::sin(phi), h});
      }
      add({0, 0, -h});
      add({0, 0, h});
      const int bottom = base + 2 * n, top = bottom + 1;
      for (int i = 0; i < n; ++i) {
        const int a0 = base + 2 * i, a1 = a0 + 1, b0 = base + 2 * ((i + 1) % n), b1 = b0 + 1;
        triangles.emplace_back(a0, b0, b1);
        triangles.emplace_back(a0, b1, a1);
        triangles.emplace_back(bottom, b0, a0);
        triangles.emplace_back(top, a1, b1);
      }
      return;
    }
    case GeometryType::kSphere: {
      const double r = e.size.x();
      const int rings = 16;
      add({0, 0, r});
      for (int i = 1; i < rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j < n; ++j) {
          const double phi = 2 * M_PI * j / n;
          add({r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta)});
        }
      }
      add({0, 0, -r});
      const int south = base + 1 + (rings - 1) * n;
      auto ring = [&](int i, int j) { return base + 1 + (i - 1) * n + (j % n); };
      for (int j = 0; j < n; ++j) {
        triangles.emplace_back(base, ring(1, j), ring(1, j + 1));
        triangles.emplace_back(south, ring(rings - 1, j + 1), ring(rings - 1, j));
        for (int i = 1; i + 1 < rings; ++i) {
          triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
          triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
        }
      }
      return;
    }
  }
}

}  // namespace

void ProximityOptions::validate() const {
  requirePositive(query_distance, "ProximityOptions.query_distance");
  if (cloud_sections < 1 || cloud_sections > 16) {
    throw InputError("ProximityOptions.cloud_sections: expected 1..16, got " + std::to_string(cloud_sections));
  }
}

std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::string& path) {
  const std::string text = readFileText(path, FileLimits::kUrdf, "an SRDF");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path + ": malformed XML: " + std::string(doc.ErrorStr() ? doc.ErrorStr() : "unknown error"));
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(path + ": expected a <robot> root element (SRDF)");
  std::vector<std::pair<std::string, std::string>> pairs;
  int index = 0;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    ++index;
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    if (!a || !b) {
      throw InputError(path + ": <disable_collisions> #" + std::to_string(index) + " (line " +
                       std::to_string(e->GetLineNum()) + "): expected attributes link1 and link2");
    }
    pairs.emplace_back(a, b);
  }
  return pairs;
}

struct Proximity::Impl {
  const RobotModel& model;
  ProximityOptions options;
  std::vector<Obstacle> obstacles;
  std::vector<LinkCapsule> capsules;
  std::vector<WorldCapsule> world;
  std::vector<std::pair<int, int>> self_pairs;  // indices into capsules
  std::vector<VoxelIndex> indices;              // per obstacle (clouds only)
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_shapes;  // per obstacle
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_capsules;  // per link capsule
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> link_meshes;   // per link, kExactMeshes
  std::vector<Eigen::Isometry3d> link_poses;                           // per link, this query
  ProximityStats stats;
  std::vector<Eigen::Isometry3d> poses;  // of the obstacles at the time of the query
  std::vector<Eigen::Vector3d> linear, angular;  // their twists then
  std::vector<double> bounds;            // bounding radius of each obstacle about its origin

  Impl(const RobotModel& m, std::vector<Obstacle> obs, const ProximityOptions& o)
      : model(m), options(o), obstacles(std::move(obs)) {
    options.validate();
    capsules = linkCapsules(model);
    world.resize(capsules.size());
    for (const LinkCapsule& c : capsules) {
      const double length = (c.capsule.b - c.capsule.a).norm();
      fcl_capsules.push_back(length > 1e-9 ? std::shared_ptr<fcl::CollisionGeometryd>(new fcl::Capsuled(c.capsule.radius, length))
                                           : std::shared_ptr<fcl::CollisionGeometryd>(new fcl::Sphered(c.capsule.radius)));
    }
    if (options.link_geometry == LinkGeometry::kExactMeshes) {
      for (const LinkCapsule& c : capsules) {
        const Link& link = model.links()[c.link];
        std::vector<Eigen::Vector3d> vertices;
        std::vector<fcl::Triangle> triangles;
        for (const CollisionElement& e : link.collisions) appendTriangles(e, vertices, triangles);
        auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        bvh->beginModel();
        bvh->addSubModel(vertices, triangles);
        bvh->endModel();
        link_meshes.push_back(bvh);
      }
    }
    for (const Obstacle& o : obstacles) o.validate();
    indices.resize(obstacles.size());
    fcl_shapes.resize(obstacles.size());
    for (std::size_t k = 0; k < obstacles.size(); ++k) buildObstacle(static_cast<int>(k));
    // Self pairs: bodies more than one joint apart, and not disabled.
    for (const auto& [a, b] : options.disabled_pairs) {
      for (const std::string& name : {a, b}) {
        if (model.linkIndex(name) < 0 &&
            std::find(model.unmodelledLinks().begin(), model.unmodelledLinks().end(), name) ==
                model.unmodelledLinks().end()) {
          throw InputError("disabled collision pair (" + a + ", " + b + "): no link '" + name + "' in " + model.source());
        }
      }
    }
    if (options.self_collision) {
      for (std::size_t i = 0; i < capsules.size(); ++i) {
        for (std::size_t j = i + 1; j < capsules.size(); ++j) {
          const Link& li = model.links()[capsules[i].link];
          const Link& lj = model.links()[capsules[j].link];
          if (std::abs(li.body - lj.body) <= 1) continue;  // includes two links on the base
          bool disabled = false;
          for (const auto& [a, b] : options.disabled_pairs) {
            if ((a == li.name && b == lj.name) || (a == lj.name && b == li.name)) disabled = true;
          }
          if (!disabled) self_pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
        }
      }
    }
  }

  void buildObstacle(int k) {
    const Obstacle& o = obstacles[k];
    bounds.resize(obstacles.size());
    double& bound = bounds[k];
    switch (o.shape) {
      case ObstacleShape::kSphere:
        bound = o.size.x();
        break;
      case ObstacleShape::kBox:
        bound = 0.5 * o.size.norm();
        break;
      case ObstacleShape::kCylinder:
        bound = std::hypot(o.size.x(), 0.5 * o.size.y());
        break;
      case ObstacleShape::kCapsule:
        bound = 0.5 * o.size.y() + o.size.x();
        break;
      case ObstacleShape::kMesh:
        bound = 0.0;
        for (const Eigen::Vector3d& v : o.mesh->vertices) bound = std::max(bound, v.norm());
        break;
      case ObstacleShape::kPointCloud:
        bound = kInf;
        break;
    }
    switch (o.shape) {
      case ObstacleShape::kBox:
        fcl_shapes[k] = std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z());
        break;
      case ObstacleShape::kCylinder:
        fcl_shapes[k] = std::make_shared<fcl::Cylinderd>(o.size.x(), o.size.y());
        break;
      case ObstacleShape::kMesh: {
        auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        std::vector<fcl::Triangle> triangles;
        for (const Eigen::Vector3i& t : o.mesh->triangles) triangles.emplace_back(t.x(), t.y(), t.z());
        bvh->beginModel();
        bvh->addSubModel(o.mesh->vertices, triangles);
        bvh->endModel();
        fcl_shapes[k] = bvh;
        break;
      }
      case ObstacleShape::kPointCloud:
        indices[k].build(*o.cloud);
        fcl_shapes[k] = std::make_shared<fcl::OcTreed>(OccupancyMapAccess::tree(*o.cloud));
        break;
      case ObstacleShape::kSphere:
        fcl_shapes[k] = std::make_shared<fcl::Sphered>(o.size.x());  // closed forms for capsules
        break;
      case ObstacleShape::kCapsule:
        fcl_shapes[k] = std::make_shared<fcl::Capsuled>(o.size.x(), o.size.y());
        break;
    }
  }

  // Capsule (link i) vs an FCL shape at pose X: nearest points, or the penetration from a contact.
  bool fclWitness(int i, const fcl::CollisionGeometryd& shape, const Eigen::Isometry3d& X, Witness& w) {
    const WorldCapsule& c = world[i];
    const bool exact = options.link_geometry == LinkGeometry::kExactMeshes;
    const fcl::CollisionGeometryd* link_geometry = exact ? link_meshes[i].get() : fcl_capsules[i].get();
    const fcl::Transform3d Tc = exact ? toFcl(link_poses[i]) : capsulePose(c.a, c.b), To = toFcl(X);
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    request.gjk_solver_type = fcl::GST_INDEP;
    // FCL's GJK stops at 1e-6 by default: the distances come out several µm long. Tighter.
    request.distance_tolerance = 1e-10;
    fcl::DistanceResultd result;
    fcl::distance(link_geometry, Tc, &shape, To, request, result);
    if (result.min_distance > 1e-9) {
      w.distance = result.min_distance;
      w.p_link_W = result.nearest_points[0];
      w.p_obstacle_W = result.nearest_points[1];
      // FCL 0.7 hands back the nearest points of a shape against a mesh (BVH) swapped. The point on
      // the link lies in its capsule (which contains all of the link); put them back in order.
      const Capsule world_capsule{c.a, c.b, c.radius};
      if (world_capsule.distance(w.p_link_W) > world_capsule.distance(w.p_obstacle_W)) {
        std::swap(w.p_link_W, w.p_obstacle_W);
      }
      const Eigen::Vector3d n = w.p_link_W - w.p_obstacle_W;
      w.normal_W = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : anyPerpendicular(c.b - c.a);
      return std::isfinite(w.distance) && w.normal_W.allFinite() && w.p_link_W.allFinite();
    }
    // Touching or penetrating: the deepest contact gives depth and direction.
    fcl::CollisionRequestd creq(1, true);
    creq.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::CollisionResultd cres;
    fcl::collide(link_geometry, Tc, &shape, To, creq, cres);
    if (result.min_distance < 0.0 && cres.numContacts() == 0) {
      // FCL's answer for a pair it does not support (it prints and returns −1): not a penetration.
      throw InputError("FCL cannot measure link '" + model.links()[capsules[i].link].name +
                       "' against this obstacle shape");
    }
    Eigen::Vector3d normal = c.centre - X.translation();  // fallback: away from the obstacle centre
    double depth = 0.0;
    Eigen::Vector3d point = 0.5 * (c.a + c.b);
    if (cres.numContacts() > 0) {
      const fcl::Contactd& contact = cres.getContact(0);
      // FCL's normal points from o1 (the link) to o2 (the obstacle).
      if (contact.normal.allFinite() && contact.normal.norm() > 1e-12) normal = -contact.normal;
      if (std::isfinite(contact.penetration_depth)) depth = contact.penetration_depth;
      if (contact.pos.allFinite()) point = contact.pos;
    }
    if (!(normal.norm() > 1e-12)) normal = anyPerpendicular(c.b - c.a);
    w.normal_W = normal.normalized();
    w.distance = -std::abs(depth);
    w.p_link_W = point;
    w.p_obstacle_W = point;
    return true;
  }

  void cloudWitnesses(int i, int k, std::vector<Witness>& out) {
    const WorldCapsule& c = world[i];
    const Eigen::Isometry3d& X = poses[k];
    const Eigen::Isometry3d Xinv = X.inverse();
    const Eigen::Vector3d a = Xinv * c.a, b = Xinv * c.b;  // the capsule in the cloud's frame
    const VoxelIndex& index = indices[k];
    const double half = 0.5 * index.resolution;
    const int sections = options.cloud_sections;
    struct Best {
      double distance = kInf;
      Eigen::Vector3d voxel, on_axis;
    };
    Best best[16];
    float best_core2[16];
    std::fill(best_core2, best_core2 + 16, std::numeric_limits<float>::infinity());
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double inv_len2 = len2 > 0 ? 1.0 / len2 : 0.0;
    const Eigen::Vector3f a_f = a.cast<float>(), ab_f = ab.cast<float>();
    const float inv_len2_f = static_cast<float>(inv_len2);
    auto closest = [&](const Eigen::Vector3d& p, double& u) {
      u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      return a + u * ab;
    };
    // Cells that may hold a voxel within reach, nearest first.
    const double cell_half_diagonal = 0.5 * std::sqrt(3.0) * index.cell;
    const double block_half_diagonal = 4.0 * cell_half_diagonal;
    auto& candidates = indices[k].candidates;
    candidates.clear();
    for (const VoxelIndex::Group& block : index.blocks) {
      double u;
      if ((block.centre - closest(block.centre, u)).norm() - block_half_diagonal - c.radius - half >
          options.query_distance) {
        continue;
      }
      // Cells by the lower bound of their voxels' distances (centre distance − their radius).
      for (int j = block.begin; j < block.end; ++j) {
        const Eigen::Vector3d& centre = index.cells[j].centre;
        const double u_c = len2 > 0 ? std::clamp((centre - a).dot(ab) * inv_len2, 0.0, 1.0) : 0.0;
        const double lower = (centre - (a + u_c * ab)).norm() - index.cells[j].radius - c.radius - half;
        if (lower <= options.query_distance) candidates.emplace_back(lower, j);
      }
    }
    // Nearest first, by a counting sort into distance bands (cheaper than sorting: the order only
    // needs to be good enough for the bounds below to stop early).
    constexpr int kBands = 32;
    int band_start[kBands + 1] = {0};
    // Bands of the lower bound over [−(reach of a cell), query distance].
    const double low_end = -(cell_half_diagonal + c.radius + half);
    const double band_width = (options.query_distance - low_end) / kBands;
    auto bandOf = [&](double lower) {
      return std::clamp(static_cast<int>((lower - low_end) / band_width), 0, kBands - 1);
    };
    auto& bands = indices[k].bands;
    for (std::size_t n = 0; n < candidates.size(); ++n) {
      bands[n] = bandOf(candidates[n].first);
      ++band_start[bands[n] + 1];
    }
    for (int b = 0; b < kBands; ++b) band_start[b + 1] += band_start[b];
    auto& ordered = indices[k].ordered;
    {
      int fill[kBands];
      std::copy(band_start, band_start + kBands, fill);
      for (std::size_t n = 0; n < candidates.size(); ++n) ordered[fill[bands[n]]++] = candidates[n];
    }
    const double inv_length = len2 > 0 ? 1.0 / std::sqrt(len2) : 0.0;
    int band = 0;
    for (int n = 0; n < static_cast<int>(candidates.size()); ++n) {
      const auto& [lower, j] = ordered[n];
      while (n >= band_start[band + 1]) ++band;
      double worst = -kInf;
      for (int s = 0; s < sections; ++s) worst = std::max(worst, best[s].distance);
      // Cells come in bands: once a whole band starts beyond every best, no later cell can improve.
      const double band_lower = low_end + band * band_width;
      if (band_lower > std::min(worst, options.query_distance)) break;
      if (lower > std::min(worst, options.query_distance)) continue;
      // Only the sections this cell projects onto can improve.
      double u_c;
      closest(index.cells[j].centre, u_c);
      // Its voxels lie within its radius of its centre, so their u within this of u_c.
      const double du = len2 > 0 ? index.cells[j].radius * inv_length : 1.0;
      const int s_lo = std::clamp(static_cast<int>((u_c - du) * sections), 0, sections - 1);
      const int s_hi = std::clamp(static_cast<int>((u_c + du) * sections), 0, sections - 1);
      double local = -kInf;
      for (int s = s_lo; s <= s_hi; ++s) local = std::max(local, best[s].distance);
      if (lower > std::min(local, options.query_distance)) continue;
      // Squared core distances here; a section's best is kept as its squared core distance too.
      stats.voxels_visited += index.cells[j].end - index.cells[j].begin;
      for (int v = index.cells[j].begin; v < index.cells[j].end; ++v) {
        const Eigen::Vector3f pa = index.centres[v] - a_f;
        const float u = std::clamp(pa.dot(ab_f) * inv_len2_f, 0.0f, 1.0f);
        const float core2 = (pa - u * ab_f).squaredNorm();
        const int s = std::min(sections - 1, static_cast<int>(u * static_cast<float>(sections)));
        if (core2 < best_core2[s]) {
          // Recomputed in double for the witness.
          const Eigen::Vector3d p = index.centres[v].cast<double>();
          double u_d;
          const Eigen::Vector3d q = closest(p, u_d);
          best_core2[s] = core2;
          best[s].voxel = p;
          best[s].on_axis = q;
          best[s].distance = (p - q).norm() - c.radius - half;
        }
      }
    }
    const double thinning = options.cloud_thinning >= 0 ? options.cloud_thinning : 2.0 * index.resolution;
    // Nearest section first; later sections whose voxel is close to a kept one are dropped.
    int order[16];
    for (int s = 0; s < sections; ++s) order[s] = s;
    std::sort(order, order + sections, [&](int x, int y) { return best[x].distance < best[y].distance; });
    Eigen::Vector3d kept[16];
    int num_kept = 0;
    for (int r = 0; r < sections; ++r) {
      const Best& bs = best[order[r]];
      if (bs.distance > options.query_distance) break;
      bool near = false;
      for (int j = 0; j < num_kept; ++j) near |= (kept[j] - bs.voxel).norm() < thinning;
      if (near) continue;
      kept[num_kept++] = bs.voxel;
      Witness w;
      w.link = capsules[i].link;
      w.pair_id = (static_cast<std::int64_t>(capsules[i].link) + 1) * 1000000 + (k + 1) * 100 + order[r];
      roundWitness(X * bs.on_axis, c.radius, X * bs.voxel, half, c.b - c.a, w);
      w.obstacle_velocity_W = linear[k] + angular[k].cross(w.p_obstacle_W - X.translation());
      out.push_back(w);
    }
  }

  void compute(const KinematicsData& data, double t, std::vector<Witness>& out) {
    stats = {};
    link_poses.resize(capsules.size());
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      const Eigen::Isometry3d& X = linkPose(data, capsules[i].link);
      link_poses[i] = X;
      WorldCapsule& c = world[i];
      c.a = X * capsules[i].capsule.a;
      c.b = X * capsules[i].capsule.b;
      c.radius = capsules[i].capsule.radius;
      c.centre = 0.5 * (c.a + c.b);
      c.bound = 0.5 * (c.b - c.a).norm() + c.radius;
    }
    poses.resize(obstacles.size());
    linear.resize(obstacles.size());
    angular.resize(obstacles.size());
    for (std::size_t k = 0; k < obstacles.size(); ++k) obstacles[k].motion.state(t, poses[k], linear[k], angular[k]);
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      const WorldCapsule& c = world[i];
      // A link fixed to the base cannot move away: no obstacle rows for it.
      if (model.links()[capsules[i].link].body < 0) continue;
      for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const Obstacle& o = obstacles[k];
        const Eigen::Isometry3d& X = poses[k];
        // Broad phase: bounding spheres (clouds use their voxel index instead).
        if ((c.centre - X.translation()).norm() - c.bound - bounds[k] > options.query_distance) {
          ++stats.pairs_culled;
          continue;
        }
        ++stats.pairs_tested;
        Witness w;
        w.link = capsules[i].link;
        w.pair_id = (static_cast<std::int64_t>(capsules[i].link) + 1) * 1000000 + (k + 1) * 100;
        bool ok = true;
        if (options.link_geometry == LinkGeometry::kExactMeshes) {
          ok = fclWitness(static_cast<int>(i), *fcl_shapes[k], X, w);
          if (!ok || w.distance > options.query_distance) continue;
          w.obstacle_velocity_W = linear[k] + angular[k].cross(w.p_obstacle_W - X.translation());
          out.push_back(w);
          continue;
        }
        switch (o.shape) {
          case ObstacleShape::kBox:
          case ObstacleShape::kCylinder: {
            // Segment vs the solid in its frame; touching or inside goes to FCL's contact.
            const Eigen::Isometry3d Xi = X.inverse();
            const Eigen::Vector3d a = Xi * c.a, b = Xi * c.b;
            const Eigen::Vector3d half = 0.5 * o.size;
            double u;
            Eigen::Vector3d on_set;
            const double core =
                o.shape == ObstacleShape::kBox
                    ? segmentToBox(a, b, half, u, on_set)
                    : segmentToConvex(a, b, [&](const Eigen::Vector3d& p) { return nearestOnCylinder(p, o.size.x(), 0.5 * o.size.y()); }, u, on_set);
            if (core > 1e-9) {
              // Apart, or the capsule's surface overlaps while its axis stays outside: exact.
              roundWitness(X * (a + u * (b - a)), c.radius, X * on_set, 0.0, c.b - c.a, w);
            } else if (o.shape == ObstacleShape::kBox) {
              deepestInBox(a, b, half, c.radius, X, w);  // the axis enters the solid
            } else {
              deepestInCylinder(a, b, o.size.x(), 0.5 * o.size.y(), c.radius, X, w);
            }
            break;
          }
          case ObstacleShape::kSphere: {
            const Eigen::Vector3d centre = X.translation();
            const Eigen::Vector3d ab = c.b - c.a;
            const double len2 = ab.squaredNorm();
            const double u = len2 > 0 ? std::clamp((centre - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
            roundWitness(c.a + u * ab, c.radius, centre, o.size.x(), ab, w);
            break;
          }
          case ObstacleShape::kCapsule: {
            const Eigen::Vector3d oa = X * Eigen::Vector3d(0, 0, -0.5 * o.size.y());
            const Eigen::Vector3d ob = X * Eigen::Vector3d(0, 0, 0.5 * o.size.y());
            double s, u;
            segmentSegment(c.a, c.b, oa, ob, s, u);
            roundWitness(c.a + s * (c.b - c.a), c.radius, oa + u * (ob - oa), o.size.x(),
                         (c.b - c.a).cross(ob - oa).norm() > 0 ? Eigen::Vector3d((c.b - c.a).cross(ob - oa)) : Eigen::Vector3d(c.b - c.a), w);
            break;
          }
          case ObstacleShape::kPointCloud:
            if (options.cloud_query == CloudQuery::kVoxelIndex) {
              cloudWitnesses(static_cast<int>(i), static_cast<int>(k), out);
              continue;
            }
            ok = fclWitness(static_cast<int>(i), *fcl_shapes[k], X, w);
            break;
          default:
            ok = fclWitness(static_cast<int>(i), *fcl_shapes[k], X, w);
            break;
        }
        if (!ok || w.distance > options.query_distance) continue;
        w.obstacle_velocity_W = linear[k] + angular[k].cross(w.p_obstacle_W - X.translation());
        out.push_back(w);
      }
    }
    for (auto [i, j] : self_pairs) {
      // The witness's own link is the one that moves (a base-fixed link is only ever the other).
      if (model.links()[capsules[i].link].body < 0) std::swap(i, j);
      const WorldCapsule& ci = world[i];
      const WorldCapsule& cj = world[j];
      if ((ci.centre - cj.centre).norm() - ci.bound - cj.bound > options.query_distance) {
        ++stats.pairs_culled;
        continue;
      }
      ++stats.pairs_tested;
      double s, u;
      segmentSegment(ci.a, ci.b, cj.a, cj.b, s, u);
      Witness w;
      w.link = capsules[i].link;
      w.other_link = capsules[j].link;
      w.pair_id = -((static_cast<std::int64_t>(capsules[i].link) + 1) * 1000 + capsules[j].link + 1);
      roundWitness(ci.a + s * (ci.b - ci.a), ci.radius, cj.a + u * (cj.b - cj.a), cj.radius, ci.b - ci.a, w);
      if (w.distance > options.query_distance) continue;
      out.push_back(w);
    }
  }
};

Proximity::Proximity(const RobotModel& model, std::vector<Obstacle> obstacles, const ProximityOptions& options)
    : impl_(new Impl(model, std::move(obstacles), options)) {}
Proximity::~Proximity() = default;
Proximity::Proximity(Proximity&&) noexcept = default;

void Proximity::compute(const KinematicsData& data, double t, std::vector<Witness>& out) { impl_->compute(data, t, out); }

void Proximity::setCloud(int index, std::shared_ptr<const OccupancyMap> map) {
  if (index < 0 || index >= static_cast<int>(impl_->obstacles.size()) ||
      impl_->obstacles[index].shape != ObstacleShape::kPointCloud) {
    throw InputError("Proximity::setCloud: obstacle " + std::to_string(index) + " is not a point cloud");
  }
  if (!map) throw InputError("Proximity::setCloud: expected a map, got none");
  impl_->obstacles[index].cloud = std::move(map);
  impl_->buildObstacle(index);
}

const std::vector<LinkCapsule>& Proximity::capsules() const { return impl_->capsules; }
const std::vector<Obstacle>& Proximity::obstacles() const { return impl_->obstacles; }
const std::vector<std::pair<int, int>>& Proximity::selfPairs() const { return impl_->self_pairs; }
const ProximityStats& Proximity::stats() const { return impl_->stats; }

}  // namespace irk::geometry
