// The convex parts of the link meshes (convex_parts.hpp): recursive clipping along principal axes
// until each piece's hull lies within the tolerance of its mesh, measured by branch and bound.

#include "irk/geometry/convex_parts.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "irk/errors.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "mesh_grid.hpp"
#include "mesh_solid.hpp"

namespace irk::geometry {

namespace {

using Triangle = std::array<Eigen::Vector3d, 3>;

// A piece of the mesh: its triangles clipped to the piece's region.
struct Piece {
  std::vector<Triangle> triangles;
  int depth = 0;
};

std::vector<Eigen::Vector3d> pointsOf(const Piece& piece) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(3 * piece.triangles.size());
  for (const Triangle& t : piece.triangles) points.insert(points.end(), t.begin(), t.end());
  // Each once (a vertex is a corner of some six triangles): Qhull's work is by its points.
  auto before = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(points.begin(), points.end(), before);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

// The polygon of t on the side of the plane n·x = c where sign·(n·x − c) ≥ 0, as a fan of triangles.
void clipTo(const Triangle& t, const Eigen::Vector3d& n, double c, double sign, std::vector<Triangle>& out) {
  Eigen::Vector3d polygon[4];
  int m = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& p = t[k];
    const Eigen::Vector3d& q = t[(k + 1) % 3];
    const double sp = sign * (n.dot(p) - c), sq = sign * (n.dot(q) - c);
    if (sp >= 0.0) polygon[m++] = p;
    if ((sp > 0.0 && sq < 0.0) || (sp < 0.0 && sq > 0.0)) polygon[m++] = p + sp / (sp - sq) * (q - p);
  }
  for (int k = 1; k + 1 < m; ++k) out.push_back({polygon[0], polygon[k], polygon[k + 1]});
}

// The piece's triangles each side of the plane n·x = c (one on it goes to both).
std::pair<Piece, Piece> split(const Piece& piece, const Eigen::Vector3d& n, double c) {
  std::pair<Piece, Piece> halves;
  halves.first.depth = halves.second.depth = piece.depth + 1;
  for (const Triangle& t : piece.triangles) {
    clipTo(t, n, c, -1.0, halves.first.triangles);
    clipTo(t, n, c, 1.0, halves.second.triangles);
  }
  return halves;
}

// The hull of a piece, or none when its points have no hull (a sliver on one line: its points
// lie on the hulls of the pieces beside it, which share its cut).
bool hullOf(const Piece& piece, ConvexHull& hull) {
  if (piece.triangles.empty()) return false;
  try {
    hull = convexHull(pointsOf(piece));
    return true;
  } catch (const InputError&) {
    return false;
  }
}

double extentOf(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = points.front(), hi = lo;
  for (const Eigen::Vector3d& v : points) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  return (hi - lo).maxCoeff();
}

// A piece with its hull and how far the hull reaches outside the mesh.
struct Part {
  Piece piece;
  ConvexHull hull;
  detail::OutwardBound fit;
  bool final = false;  // no cut divides it
};

// The planes a piece may be cut along (unit normal, offset): those through the segment from the
// point of its hull farthest outside the mesh to the mesh's nearest point (they divide the
// concavity there), at eight turns about it; the plane across that segment through the mesh's
// point (it cuts the concavity's wall off); and the planes through the points' mean across their
// principal axes (halving a piece whose hull is near the mesh everywhere).
std::vector<std::pair<Eigen::Vector3d, double>> candidatePlanes(const Part& part, const std::vector<Eigen::Vector3d>& points) {
  std::vector<std::pair<Eigen::Vector3d, double>> planes;
  const Eigen::Vector3d bridge = part.fit.witness - part.fit.nearest;
  if (bridge.norm() > 0.0) {
    const Eigen::Vector3d u = bridge.normalized(), a = u.unitOrthogonal(), b = u.cross(a);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d n = std::cos(M_PI * k / 8) * a + std::sin(M_PI * k / 8) * b;
      planes.emplace_back(n, n.dot(part.fit.nearest));
    }
    planes.emplace_back(u, u.dot(part.fit.nearest));
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  for (int k = 2; k >= 0; --k) {
    const Eigen::Vector3d n = eig.eigenvectors().col(k).normalized();
    planes.emplace_back(n, n.dot(mean));
  }
  return planes;
}

// What a piece's hull is measured against: the mesh's triangles on a grid, its inside where it
// closes (then a part is measured over its solid hull, otherwise over its surface).
struct Fit {
  const detail::TriangleGrid& grid;
  const detail::ClosedSurface* solid;
  double tolerance;
  // The part's bound, or (false) that it reaches farther out than `fail`.
  bool measure(Part& part, double fail) const {
    const double precision = 0.1 * tolerance;
    part.fit = solid ? detail::outwardOfSolid(part.hull, grid, *solid, tolerance, fail, precision)
                     : detail::outwardDistance(part.hull, grid, nullptr, tolerance, fail, precision);
    part.final = part.fit.upper <= tolerance || extentOf(part.hull.vertices) <= tolerance;
    return part.fit.upper <= fail;
  }
};

// How many of the planes with the least volume each side are measured for the farthest reach.
constexpr std::size_t kMeasuredPlanes = 3;

// The halves of the part across a candidate plane (a half without a hull is dropped: its points
// lie on the other's cut), with the sum of their hulls' volumes; none when the plane misses it.
std::vector<Part> halvesAcross(const Part& part, const Eigen::Vector3d& n, double c, double& volume) {
  std::pair<Piece, Piece> halves = split(part.piece, n, c);
  std::vector<Part> parts;
  volume = 0.0;
  if (halves.first.triangles.empty() || halves.second.triangles.empty()) return parts;
  for (Piece* half : {&halves.first, &halves.second}) {
    Part p;
    if (!hullOf(*half, p.hull)) continue;
    p.piece = std::move(*half);
    volume += p.hull.volume;
    parts.push_back(std::move(p));
  }
  return parts;
}

// The halves, measured, of the candidate plane whose farther half reaches least far out, of the
// kMeasuredPlanes whose halves' hulls have the least volume; none when no plane divides the part.
std::vector<Part> bestSplit(const Part& part, const Fit& fit) {
  std::vector<std::pair<double, std::vector<Part>>> cuts;
  for (const auto& [n, c] : candidatePlanes(part, pointsOf(part.piece))) {
    double volume = 0.0;
    std::vector<Part> halves = halvesAcross(part, n, c, volume);
    if (!halves.empty()) cuts.emplace_back(volume, std::move(halves));
  }
  std::sort(cuts.begin(), cuts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Part> best;
  double best_reach = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < cuts.size() && k < kMeasuredPlanes; ++k) {
    std::vector<Part>& halves = cuts[k].second;
    double reach = 0.0;
    bool within = true;
    for (Part& half : halves) {
      within = within && fit.measure(half, best_reach);
      reach = std::max(reach, half.fit.upper);
    }
    if (within && (best.empty() || reach < best_reach)) {
      best_reach = reach;
      best = std::move(halves);
    }
  }
  return best;
}

}  // namespace

std::string partToleranceProblem(double tolerance) {
  if (tolerance >= kMinPartTolerance && tolerance <= kMaxPartTolerance) return "";
  return "expected a distance in [" + formatNumber(kMinPartTolerance) + ", " + formatNumber(kMaxPartTolerance) +
         "] m, got " + formatNumber(tolerance);
}

void checkPartTolerance(double tolerance) {
  if (const std::string problem = partToleranceProblem(tolerance); !problem.empty()) {
    throw InputError("part_tolerance: " + problem);
  }
}

MeshParts decomposeMesh(const Mesh& mesh, double tolerance) {
  checkMesh(mesh);
  checkPartTolerance(tolerance);
  const detail::TriangleGrid grid(mesh, tolerance);
  std::unique_ptr<detail::ClosedSurface> solid;
  if (isClosedMesh(mesh)) solid = std::make_unique<detail::ClosedSurface>(mesh);
  const Fit fit{grid, solid.get(), tolerance};
  std::vector<Part> parts(1);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    parts[0].piece.triangles.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  }
  if (!hullOf(parts[0].piece, parts[0].hull)) parts.clear();
  for (Part& part : parts) fit.measure(part, std::numeric_limits<double>::infinity());
  // The part reaching farthest out is cut first, until every part passes or the budget is spent.
  while (static_cast<int>(parts.size()) < kMaxPartsPerMesh) {
    auto worst = parts.end();
    for (auto p = parts.begin(); p != parts.end(); ++p) {
      if (!p->final && (worst == parts.end() || p->fit.upper > worst->fit.upper)) worst = p;
    }
    if (worst == parts.end()) break;
    std::vector<Part> halves = bestSplit(*worst, fit);
    if (halves.empty()) {
      worst->final = true;
      continue;
    }
    *worst = std::move(halves.front());
    if (halves.size() > 1) parts.push_back(std::move(halves.back()));
  }
  MeshParts out;
  for (Part& part : parts) {
    out.hulls.push_back(std::move(part.hull));
    out.outward.push_back(part.fit.upper);
    out.found.push_back(part.fit.lower);
  }
  return out;
}

namespace {

// The decomposition of a link mesh file at a tolerance, made once per process.
const MeshParts& meshParts(const std::shared_ptr<const LinkMesh>& mesh, double tolerance) {
  static std::mutex mutex;
  static std::map<std::pair<std::shared_ptr<const LinkMesh>, double>, std::shared_ptr<const MeshParts>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<const MeshParts>& parts = cache[{mesh, tolerance}];
  if (!parts) {
    try {
      parts = std::make_shared<const MeshParts>(decomposeMesh(mesh->collision().mesh, tolerance));
    } catch (const InputError& e) {
      throw InputError(mesh->path() + ": " + e.what());
    }
  }
  return *parts;
}

double primitiveVolume(const CollisionElement& e) {
  switch (e.type) {
    case GeometryType::kBox:
      return e.size.x() * e.size.y() * e.size.z();
    case GeometryType::kCylinder:
      return M_PI * e.size.x() * e.size.x() * e.size.y();
    case GeometryType::kSphere:
      return 4.0 / 3.0 * M_PI * std::pow(e.size.x(), 3);
    case GeometryType::kMesh:
      break;
  }
  return 0.0;
}

// The bounding sphere of a part: about the middle of its hull's box.
void bound(ConvexPart& part) {
  Eigen::Vector3d lo = part.hull.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : part.hull.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  part.centre = 0.5 * (lo + hi);
  part.radius = 0.0;
  for (const Eigen::Vector3d& v : part.hull.vertices) part.radius = std::max(part.radius, (v - part.centre).norm());
}

// The parts of one collision element, in the link frame.
void appendParts(const CollisionElement& e, int element, double tolerance, std::vector<ConvexPart>& out) {
  if (!hasSurface(e)) return;
  if (e.type != GeometryType::kMesh) {
    ConvexPart part;
    part.type = e.type;
    part.hull = convexHull(boundingPoints(e, kHullSegments));
    part.X_link_part = e.X_link_geometry;
    part.size = e.size;
    part.element = element;
    part.volume = primitiveVolume(e);
    bound(part);
    out.push_back(std::move(part));
    return;
  }
  const MeshParts& parts = meshParts(linkMesh(e.mesh_path, e.mesh_scale), tolerance);
  for (std::size_t k = 0; k < parts.hulls.size(); ++k) {
    ConvexPart part;
    part.hull = parts.hulls[k];
    for (Eigen::Vector3d& v : part.hull.vertices) v = e.X_link_geometry * v;
    part.element = element;
    part.outward = parts.outward[k];
    part.found = parts.found[k];
    part.volume = parts.hulls[k].volume;
    bound(part);
    out.push_back(std::move(part));
  }
}

}  // namespace

std::vector<LinkParts> linkConvexParts(const RobotModel& model, double tolerance) {
  checkPartTolerance(tolerance);
  std::vector<LinkParts> out;
  for (int k = 0; k < static_cast<int>(model.links().size()); ++k) {
    const Link& link = model.links()[static_cast<std::size_t>(k)];
    if (std::none_of(link.collisions.begin(), link.collisions.end(), hasSurface)) continue;
    LinkParts lp;
    lp.link = k;
    for (std::size_t e = 0; e < link.collisions.size(); ++e) {
      try {
        appendParts(link.collisions[e], static_cast<int>(e), tolerance, lp.parts);
      } catch (const InputError& error) {
        throw InputError(collisionElementName(model, link, e) + ": " + error.what());
      }
    }
    for (const ConvexPart& p : lp.parts) {
      lp.outward = std::max(lp.outward, p.outward);
      lp.found = std::max(lp.found, p.found);
      lp.volume += p.volume;
    }
    lp.hull_volume = convexHullVolume(linkBoundingPoints(model, k));
    out.push_back(std::move(lp));
  }
  return out;
}

std::vector<std::string> partToleranceWarnings(const RobotModel& model, const std::vector<LinkParts>& parts,
                                               double tolerance) {
  auto mm = [](double metres) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", 1e3 * metres);
    return std::string(text);
  };
  std::vector<std::string> out;
  for (const LinkParts& link : parts) {
    if (link.outward <= tolerance) continue;
    out.push_back("link '" + model.links()[static_cast<std::size_t>(link.link)].name + "': " +
                  std::to_string(link.parts.size()) + " convex parts reach up to " + mm(link.outward) +
                  " mm outside its mesh, more than part_tolerance " + mm(tolerance) +
                  " mm (the mesh needs more than " + std::to_string(kMaxPartsPerMesh) + " parts)");
  }
  return out;
}

}  // namespace irk::geometry
