#include "irk/geometry/shapes.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "closest_points.hpp"
#include "irk/errors.hpp"
#include "irk/files.hpp"

namespace irk::geometry {

Mesh loadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  requireRegularFile(path, FileLimits::kData, "a mesh");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    throw InputError(path + ": cannot read mesh: " + std::string(importer.GetErrorString()));
  }
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  // assimp hands COLLADA back in y-up axes (after applying <up_axis> and <unit>); glTF is y-up by
  // specification. Both turn to z-up: (x, y, z) → (x, −z, y).
  const bool y_up = ext == ".dae" || ext == ".gltf" || ext == ".glb";
  Mesh mesh;
  for (unsigned int k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[k];
    if (!(m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned int v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D& p = m->mVertices[v];
      Eigen::Vector3d q(p.x, p.y, p.z);
      if (y_up) q = Eigen::Vector3d(q.x(), -q.z(), q.y());
      mesh.vertices.push_back(q.cwiseProduct(scale));
    }
    for (unsigned int f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) throw InputError(path + ": the mesh holds no triangles");
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) throw InputError(path + ": the mesh has a vertex that is not finite");
  }
  return mesh;
}

double Capsule::volume() const {
  const double length = (b - a).norm();
  return M_PI * radius * radius * length + 4.0 / 3.0 * M_PI * radius * radius * radius;
}

double Capsule::distance(const Eigen::Vector3d& p) const {
  return (p - (a + detail::closestOnSegment(a, b, p) * (b - a))).norm() - radius;
}

std::vector<Eigen::Vector3d> boundingPoints(const CollisionElement& element) {
  std::vector<Eigen::Vector3d> local;
  const Eigen::Vector3d& s = element.size;
  // Sampling: 64 points around a circle bound it to within r (1 − cos(π/64)) < 0.13 % of r; the
  // fit grows its radius by that much for primitives with curved surfaces.
  const int n = 64;
  switch (element.type) {
    case GeometryType::kBox:
      for (int i = 0; i < 8; ++i) {
        local.emplace_back((i & 1 ? 0.5 : -0.5) * s.x(), (i & 2 ? 0.5 : -0.5) * s.y(),
                           (i & 4 ? 0.5 : -0.5) * s.z());
      }
      break;
    case GeometryType::kCylinder:
      for (int i = 0; i < n; ++i) {
        const double phi = 2 * M_PI * i / n;
        const double r = s.x() / std::cos(M_PI / n);  // circumscribed polygon: contains the rim
        for (double z : {-0.5 * s.y(), 0.5 * s.y()}) local.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
      }
      break;
    case GeometryType::kSphere: {
      // Points of a circumscribed polyhedron-like cover: latitude rings.
      const double r = s.x() / (std::cos(M_PI / n) * std::cos(M_PI / 16));
      for (int i = 0; i <= 16; ++i) {
        const double theta = M_PI * i / 16;
        for (int j = 0; j < n; ++j) {
          const double phi = 2 * M_PI * j / n;
          local.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                             r * std::cos(theta));
          if (i == 0 || i == 16) break;
        }
      }
      break;
    }
    case GeometryType::kMesh: {
      if (element.mesh_path.empty()) {
        throw InputError("mesh '" + element.mesh_uri + "': no resolved file to read");
      }
      local = loadMesh(element.mesh_path, element.mesh_scale).vertices;
      break;
    }
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(local.size());
  for (const Eigen::Vector3d& p : local) out.push_back(element.X_link_geometry * p);
  return out;
}

namespace {

// The capsule along `axis` through `centre` that contains every point, with the smallest radius
// (the largest distance to the axis) and the shortest segment for it.
Capsule capsuleAlong(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre,
                     const Eigen::Vector3d& axis) {
  double r2 = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - centre;
    r2 = std::max(r2, (d - d.dot(axis) * axis).squaredNorm());
  }
  const double r = std::sqrt(r2) * (1.0 + 1e-12) + 1e-12;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - centre;
    const double t = d.dot(axis);
    const double h = std::sqrt(std::max(r * r - (d - t * axis).squaredNorm(), 0.0));
    lo = std::min(lo, t + h);  // the segment must reach down to t + h for this point
    hi = std::max(hi, t - h);
  }
  Capsule c;
  c.radius = r;
  if (lo <= hi) {
    c.a = centre + lo * axis;
    c.b = centre + hi * axis;
    return c;
  }
  // Every point fits in a sphere of radius r about some axis point: the sphere of the points'
  // extent along the axis, grown until it contains them all.
  const double t = 0.5 * (lo + hi);
  c.a = c.b = centre + t * axis;
  double rr = 0.0;
  for (const Eigen::Vector3d& p : points) rr = std::max(rr, (p - c.a).norm());
  c.radius = rr * (1.0 + 1e-12) + 1e-12;
  return c;
}

}  // namespace

Capsule fitCapsule(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw InputError("fitCapsule: expected at least one point, got none");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Capsule best;
  double best_volume = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    // The centre on the axis: the middle of the bounding box in the principal frame.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d l = eig.eigenvectors().transpose() * (p - mean);
      lo = lo.cwiseMin(l);
      hi = hi.cwiseMax(l);
    }
    const Eigen::Vector3d centre = mean + eig.eigenvectors() * (0.5 * (lo + hi));
    const Capsule c = capsuleAlong(points, centre, eig.eigenvectors().col(k).normalized());
    if (c.volume() < best_volume) {
      best_volume = c.volume();
      best = c;
    }
  }
  return best;
}

double convexHullVolume(const std::vector<Eigen::Vector3d>& input) {
  if (input.size() < 4) return 0.0;
  std::vector<coordT> coordinates;
  coordinates.reserve(3 * input.size());
  for (const Eigen::Vector3d& p : input) {
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  }
  // Qhull prints its diagnostics to the error stream given; send them nowhere, we report 0.
  FILE* sink = std::fopen("/dev/null", "w");
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, sink);
  char options[] = "qhull FA QJ Pp";  // total area and volume; joggle degenerate (flat) input
  const int code = qh_new_qhull(qh, 3, static_cast<int>(input.size()), coordinates.data(), False,
                                options, nullptr, sink);
  double volume = code == 0 ? qh->totvol : 0.0;
  // Joggled flat input has a volume of rounding size only.
  double extent = 0.0;
  for (const Eigen::Vector3d& p : input) extent = std::max(extent, (p - input[0]).norm());
  if (extent < 1e-9 || !(volume > 1e-9 * extent * extent * extent)) volume = 0.0;
  qh_freeqhull(qh, !qh_ALL);
  int current_long = 0, total_long = 0;
  qh_memfreeshort(qh, &current_long, &total_long);
  if (sink) std::fclose(sink);
  return volume;
}

std::vector<LinkCapsule> linkCapsules(const RobotModel& model) {
  std::vector<LinkCapsule> out;
  for (int k = 0; k < static_cast<int>(model.links().size()); ++k) {
    const Link& link = model.links()[k];
    if (link.collisions.empty()) continue;
    std::vector<Eigen::Vector3d> points;
    for (std::size_t e = 0; e < link.collisions.size(); ++e) {
      try {
        const std::vector<Eigen::Vector3d> p = boundingPoints(link.collisions[e]);
        points.insert(points.end(), p.begin(), p.end());
      } catch (const InputError& error) {
        throw InputError(model.source() + ": link '" + link.name + "' <collision> #" +
                         std::to_string(e + 1) + ": " + error.what());
      }
    }
    LinkCapsule lc;
    lc.link = k;
    lc.points = points.size();
    lc.capsule = fitCapsule(points);
    lc.capsule_volume = lc.capsule.volume();
    lc.hull_volume = convexHullVolume(points);
    out.push_back(lc);
  }
  return out;
}

}  // namespace irk::geometry
