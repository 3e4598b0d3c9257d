#include "irk/geometry/shapes.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <assimp/BaseImporter.h>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>

#include "closest_points.hpp"
#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "ply_header.hpp"

namespace irk::geometry {

namespace {

// The formats of robot descriptions. assimp reads forty more, and several of its readers size
// their arrays by a header's counts before reading the data (OFF, PLY: a 200-byte file took
// gigabytes); the ones kept here are checked or bounded by their data.
const char* const kFormats[] = {".stl", ".dae", ".obj", ".ply", ".gltf", ".glb"};

// Unregisters (and deletes: assimp leaves that to the caller) every reader of `importer` that
// reads none of `formats`, so that assimp's fallback, which tries each reader on a file its
// name's reader rejects, cannot reach the others.
template <std::size_t N>
void keepOnlyReadersOf(Assimp::Importer& importer, const char* const (&formats)[N]) {
  std::vector<Assimp::BaseImporter*> others;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    Assimp::BaseImporter* reader = importer.GetImporter(i);
    std::set<std::string> extensions;
    reader->GetExtensionList(extensions);
    const bool wanted = std::any_of(std::begin(formats), std::end(formats),
                                    [&](const char* f) { return extensions.count(f + 1) > 0; });
    if (!wanted) others.push_back(reader);
  }
  for (Assimp::BaseImporter* reader : others) {
    if (importer.UnregisterLoader(reader) == aiReturn_SUCCESS) delete reader;
  }
}

// The components of a scene that are not its geometry: what assimp's validation may refuse in a
// file whose meshes are sound (a vendor's DAE with two cameras of one name).
constexpr int kNotGeometry = aiComponent_CAMERAS | aiComponent_LIGHTS | aiComponent_ANIMATIONS | aiComponent_TEXTURES |
                             aiComponent_MATERIALS | aiComponent_BONEWEIGHTS;

// Reads and validates `path` (assimp keeps a face index past the vertices, and its later steps
// read through it). A file refused for what is not its geometry is read again without it, and the
// refusal becomes a warning naming the file; a file refused for its geometry stays refused.
const aiScene* readValidated(Assimp::Importer& importer, const std::string& path, std::vector<std::string>& warnings) {
  if (const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure)) return scene;
  const std::string refusal = importer.GetErrorString();
  // assimp validates before any other step: the parts are removed first, then validated alone.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, kNotGeometry);
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene) scene = importer.ApplyPostProcessing(aiProcess_RemoveComponent);
  if (scene) scene = importer.ApplyPostProcessing(aiProcess_ValidateDataStructure);
  if (!scene) throw InputError(path + ": cannot read mesh: " + std::string(importer.GetErrorString()));
  warnings.push_back(path + ": assimp refused what is not its geometry (" + refusal +
                     "): its cameras, lights, animations, textures, materials and bones are left out, the meshes are read");
  return scene;
}

// A COLLADA file's <asset><unit meter="..."> (in `head`, the file's first MiB) is a length > 0:
// assimp scales by any number it reads (0 put every vertex at one point, −1 mirrored the part) and
// takes 1 for one it cannot read (" 0.0254 " too), as RViz does with a warning.
void checkColladaUnit(const std::string& path, const std::string& head) {
  const std::size_t asset_end = head.find("</asset>");
  const std::size_t unit = head.find("<unit");
  if (unit == std::string::npos || asset_end == std::string::npos || unit > asset_end) return;
  const std::size_t close = head.find('>', unit);
  const std::string element = head.substr(unit, close == std::string::npos ? std::string::npos : close - unit + 1);
  std::smatch attribute;
  if (!std::regex_search(element, attribute, std::regex(R"re(\smeter\s*=\s*(["'])(.*?)\1)re"))) return;  // 1
  const std::string text = attribute[2];
  char* stop = nullptr;
  const double value = std::strtod(text.c_str(), &stop);
  if (text.empty() || *stop != '\0' || !(std::isfinite(value) && value > 0.0)) {
    throw InputError(path + ": <unit meter=\"" + text + "\">: expected the length of the file's unit in metres, a number > 0");
  }
}

}  // namespace

Mesh loadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  try {
    checkMeshScale(scale);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  requireRegularFile(path, FileLimits::kData, "a mesh");
  const std::string ext = lowerExtension(path);
  if (std::find(std::begin(kFormats), std::end(kFormats), ext) == std::end(kFormats)) {
    throw InputError(path + ": mesh format '" + ext + "' is not one irk reads (STL, COLLADA .dae, OBJ, PLY, glTF .gltf or .glb)");
  }
  // By content, not by name: assimp tries every reader it has on a file its name's reader turns
  // down (a PLY named .gltf reached the PLY reader, which then hung on a bad header), and its PLY
  // reader takes "ply" or "PLY" after white space.
  std::ifstream file(path, std::ios::binary);
  std::string head(1u << 20, '\0');
  file.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(file.gcount()));
  const std::size_t first = std::min(head.find_first_not_of(" \t\r\n\v\f"), head.size());
  std::string magic = head.substr(first, 3);
  std::transform(magic.begin(), magic.end(), magic.begin(), [](unsigned char c) { return std::tolower(c); });
  if (magic == "ply") {
    const PlyHeader header = readPlyHeader(path, head);  // fails when the header is longer than 1 MiB
    checkPlyCountsFit(path, header, std::filesystem::file_size(path) - header.data_start);
  }
  if (ext == ".dae") checkColladaUnit(path, head);
  Assimp::Importer importer;
  keepOnlyReadersOf(importer, kFormats);
  // COLLADA as ROS reads it (RViz, MoveIt's geometric_shapes): in the file's own axes, whatever its
  // <up_axis> (the URDF's origin places the mesh), with its <unit> (as RViz; assimp applies it).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Read and validated first; then the faces are counted before they are triangulated, which costs
  // assimp the square of a polygon's corners (a 200 000-corner face took 25 s).
  Mesh mesh;
  const aiScene* scene = readValidated(importer, path, mesh.warnings);
  if (!scene->mRootNode) throw InputError(path + ": cannot read mesh: no scene");
  constexpr double kTriangulationBudget = 4e8;  // corners squared, over the faces beyond triangles
  double work = 0.0;
  for (unsigned int k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[k];
    // Before assimp joins identical vertices: a NaN compares unequal to itself, and the join
    // merged one into another vertex, leaving a triangle with no area.
    for (unsigned int v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D& p = m->mVertices[v];
      if (!Eigen::Vector3d(p.x, p.y, p.z).allFinite()) {
        throw InputError(path + ": mesh " + std::to_string(k) + ", vertex " + std::to_string(v) + " (of " +
                         std::to_string(m->mNumVertices) + ", counting from 0): expected finite coordinates, got (" +
                         formatNumber(p.x) + ", " + formatNumber(p.y) + ", " + formatNumber(p.z) + ")");
      }
    }
    for (unsigned int f = 0; f < m->mNumFaces; ++f) {
      const double n = m->mFaces[f].mNumIndices;
      if (n == 0) {  // passes assimp's validation, then its triangulation aborts the process
        throw InputError(path + ": mesh " + std::to_string(k) + ", face " + std::to_string(f) + ": a face with no corners");
      }
      if (n > 3) work += n * n;
      if (work > kTriangulationBudget) {
        throw InputError(path + ": mesh " + std::to_string(k) + ", face " + std::to_string(f) + " (" +
                         std::to_string(m->mFaces[f].mNumIndices) +
                         " corners): the polygons are too large to triangulate (their corners squared add up to "
                         "more than 4e8)");
      }
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    throw InputError(path + ": cannot read mesh: " + std::string(importer.GetErrorString()));
  }
  // glTF is y-up by specification: it turns to z-up, (x, y, z) → (x, −z, y).
  const bool y_up = ext == ".gltf" || ext == ".glb";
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
  try {
    checkMesh(mesh);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what() + (scale.isOnes() ? "" : " (scaled by " + formatNumber(scale.x()) + " " +
                                                                     formatNumber(scale.y()) + " " + formatNumber(scale.z()) + ")"));
  }
  return mesh;
}

bool hasSurface(const CollisionElement& e) {
  switch (e.type) {
    case GeometryType::kMesh:
      return true;
    case GeometryType::kBox:
      return (e.size.array() > 0.0).count() >= 2;
    case GeometryType::kSphere:
    case GeometryType::kCylinder:
      return e.size.x() > 0.0;
  }
  return false;
}

double Capsule::volume() const {
  const double length = (b - a).norm();
  return M_PI * radius * radius * length + 4.0 / 3.0 * M_PI * radius * radius * radius;
}

double Capsule::distance(const Eigen::Vector3d& p) const {
  return (p - (a + detail::closestOnSegment(a, b, p) * (b - a))).norm() - radius;
}

std::vector<Eigen::Vector3d> boundingPoints(const CollisionElement& element, int n) {
  std::vector<Eigen::Vector3d> local;
  const Eigen::Vector3d& s = element.size;
  // Sampling: n points around a circle on a circumscribed polygon contain it, and lie within
  // r (1/cos(π/n) − 1) of it (0.12 % of r at 64, 0.9 % at 24).
  if (n < 8 || n > 1024) throw InputError("boundingPoints: expected 8..1024 segments, got " + std::to_string(n));
  const int rings = 16;  // latitude steps of a sphere: within 1/cos(π/16) − 1 = 2 % of r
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
      const double r = s.x() / (std::cos(M_PI / n) * std::cos(M_PI / rings));
      for (int i = 0; i <= rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j < n; ++j) {
          const double phi = 2 * M_PI * j / n;
          local.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                             r * std::cos(theta));
          if (i == 0 || i == rings) break;
        }
      }
      break;
    }
    case GeometryType::kMesh: {
      if (element.mesh_path.empty()) {
        throw InputError("mesh '" + element.mesh_uri + "': no resolved file to read");
      }
      local = linkMesh(element.mesh_path, element.mesh_scale)->boundingPoints();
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

namespace {

// One Qhull run over `input` with `options` (its diagnostics go nowhere: the callers report what
// they need), freed on scope exit. `qh` holds the result while the session lives; `ok` is false
// when Qhull failed.
class QhullSession {
 public:
  QhullSession(const std::vector<Eigen::Vector3d>& input, const char* options) : sink_(std::fopen("/dev/null", "w")) {
    for (const Eigen::Vector3d& p : input) coordinates_.insert(coordinates_.end(), {p.x(), p.y(), p.z()});
    qh_zero(qh, sink_);
    std::string text = options;
    ok = qh_new_qhull(qh, 3, static_cast<int>(input.size()), coordinates_.data(), False, text.data(), nullptr, sink_) == 0;
  }
  ~QhullSession() {
    qh_freeqhull(qh, !qh_ALL);
    int current_long = 0, total_long = 0;
    qh_memfreeshort(qh, &current_long, &total_long);
    if (sink_) std::fclose(sink_);
  }
  QhullSession(const QhullSession&) = delete;
  QhullSession& operator=(const QhullSession&) = delete;

  qhT storage;
  qhT* qh = &storage;
  bool ok = false;

 private:
  FILE* sink_;
  std::vector<coordT> coordinates_;
};

}  // namespace

double convexHullVolume(const std::vector<Eigen::Vector3d>& input) {
  if (input.size() < 4) return 0.0;
  const QhullSession session(input, "qhull FA QJ Pp");  // total area and volume; joggle flat input
  double volume = session.ok ? session.qh->totvol : 0.0;
  // Joggled flat input has a volume of rounding size only.
  double extent = 0.0;
  for (const Eigen::Vector3d& p : input) extent = std::max(extent, (p - input[0]).norm());
  if (extent < 1e-9 || !(volume > 1e-9 * extent * extent * extent)) volume = 0.0;
  return volume;
}

std::string collisionElementName(const RobotModel& model, const Link& link, std::size_t element) {
  return model.source() + ": link '" + link.name + "' <collision> #" + std::to_string(element + 1);
}

std::vector<Eigen::Vector3d> linkBoundingPoints(const RobotModel& model, int k, int segments) {
  const Link& link = model.links()[static_cast<std::size_t>(k)];
  std::vector<Eigen::Vector3d> points;
  for (std::size_t e = 0; e < link.collisions.size(); ++e) {
    try {
      const std::vector<Eigen::Vector3d> p = boundingPoints(link.collisions[e], segments);
      points.insert(points.end(), p.begin(), p.end());
    } catch (const InputError& error) {
      throw InputError(collisionElementName(model, link, e) + ": " + error.what());
    }
  }
  return points;
}

std::vector<LinkCapsule> linkCapsules(const RobotModel& model) { return linkCapsuleParts(model, 1); }

namespace {

// The points with, when they are flat (thinner than the plate of a flat hull), their copies
// kFlatHullHalfThickness to either side of their plane. @throws InputError when they lie on one
// line or at one point.
std::vector<Eigen::Vector3d> thickenedIfFlat(const std::vector<Eigen::Vector3d>& input) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : input) mean += p;
  mean /= static_cast<double>(std::max<std::size_t>(1, input.size()));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double extent = 0.0;
  for (const Eigen::Vector3d& p : input) {
    cov += (p - mean) * (p - mean).transpose();
    extent = std::max(extent, (p - mean).norm());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // eigenvalues in increasing order
  auto spread = [&](int k) {
    double s = 0.0;
    for (const Eigen::Vector3d& p : input) s = std::max(s, std::abs(eig.eigenvectors().col(k).dot(p - mean)));
    return s;
  };
  if (input.size() < 3 || !(spread(1) > 1e-9 * std::max(extent, 1e-3))) {
    throw InputError("convexHull: the " + std::to_string(input.size()) +
                     " points lie on one line or at one point: they have no hull, not even a flat one");
  }
  if (input.size() >= 4 && spread(0) >= kFlatHullHalfThickness) return input;
  std::vector<Eigen::Vector3d> plate;
  plate.reserve(2 * input.size());
  const Eigen::Vector3d normal = eig.eigenvectors().col(0).normalized();
  for (const Eigen::Vector3d& p : input) {
    plate.push_back(p + kFlatHullHalfThickness * normal);
    plate.push_back(p - kFlatHullHalfThickness * normal);
  }
  return plate;
}

}  // namespace

ConvexHull convexHull(const std::vector<Eigen::Vector3d>& points) {
  const std::vector<Eigen::Vector3d> input = thickenedIfFlat(points);
  QhullSession session(input, "qhull Qt QJ Pp");  // triangulated facets; joggle flat input
  qhT* qh = session.qh;  // the FORALL macros name it
  ConvexHull hull;
  if (session.ok) {
    // Vertices: the input points themselves (joggling moved Qhull's copies by ~1e-11).
    std::vector<int> index_of(input.size(), -1);
    vertexT* vertex;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      if (id >= 0 && id < static_cast<int>(input.size()) && index_of[id] < 0) {
        index_of[id] = static_cast<int>(hull.vertices.size());
        hull.vertices.push_back(input[static_cast<std::size_t>(id)]);
      }
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : hull.vertices) centroid += v;
    centroid /= static_cast<double>(std::max<std::size_t>(1, hull.vertices.size()));
    facetT* facet;
    FORALLfacets {
      int ids[3], n = 0;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        if (n < 3) ids[n] = index_of[static_cast<std::size_t>(qh_pointid(qh, vertex->point))];
        ++n;
      }
      if (n != 3 || ids[0] < 0 || ids[1] < 0 || ids[2] < 0) continue;
      Eigen::Vector3i t(ids[0], ids[1], ids[2]);
      const Eigen::Vector3d& a = hull.vertices[ids[0]];
      if ((hull.vertices[ids[1]] - a).cross(hull.vertices[ids[2]] - a).dot(a - centroid) < 0) std::swap(t[1], t[2]);
      hull.triangles.push_back(t);
    }
  }
  if (hull.triangles.empty()) throw InputError("convexHull: Qhull found no hull of the " + std::to_string(input.size()) + " points");
  for (const Eigen::Vector3i& t : hull.triangles) {  // divergence theorem
    hull.volume += hull.vertices[t[0]].dot(hull.vertices[t[1]].cross(hull.vertices[t[2]])) / 6.0;
  }
  return hull;
}

namespace {

// Capsules for the hull cut into `parts` slabs across `axis` (unit), each containing the hull's
// part in its slab: the vertices inside and the crossings of the hull's edges with its faces.
std::vector<Capsule> slabCapsules(const ConvexHull& hull, const Eigen::Vector3d& axis, int parts) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Eigen::Vector3d& v : hull.vertices) {
    lo = std::min(lo, v.dot(axis));
    hi = std::max(hi, v.dot(axis));
  }
  std::vector<std::pair<int, int>> edges;
  for (const Eigen::Vector3i& t : hull.triangles) {
    for (int e = 0; e < 3; ++e) {
      const int i = t[e], j = t[(e + 1) % 3];
      if (i < j) edges.emplace_back(i, j);  // each edge once (the other triangle has it as j, i)
    }
  }
  std::vector<Capsule> out;
  for (int p = 0; p < parts; ++p) {
    const double s0 = lo + (hi - lo) * p / parts, s1 = p + 1 == parts ? hi : lo + (hi - lo) * (p + 1) / parts;
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3d& v : hull.vertices) {
      const double s = v.dot(axis);
      if (s >= s0 && s <= s1) points.push_back(v);
    }
    for (const auto& [i, j] : edges) {
      const Eigen::Vector3d& a = hull.vertices[i];
      const Eigen::Vector3d& b = hull.vertices[j];
      const double sa = a.dot(axis), sb = b.dot(axis);
      for (const double plane : {s0, s1}) {
        if ((sa - plane) * (sb - plane) < 0.0) points.push_back(a + (plane - sa) / (sb - sa) * (b - a));
      }
    }
    if (!points.empty()) out.push_back(fitCapsule(points));
  }
  return out;
}

}  // namespace

std::vector<LinkCapsule> linkCapsuleParts(const RobotModel& model, int max_parts, double volume_ratio) {
  if (max_parts < 1 || max_parts > kMaxCapsulesPerLink) {
    throw InputError("linkCapsuleParts: expected 1.." + std::to_string(kMaxCapsulesPerLink) + " capsules per link, got " +
                     std::to_string(max_parts));
  }
  if (!(volume_ratio > 1.0 && std::isfinite(volume_ratio))) {
    throw InputError("linkCapsuleParts: volume_ratio: expected a finite value > 1, got " + formatNumber(volume_ratio));
  }
  std::vector<LinkCapsule> out;
  for (int k = 0; k < static_cast<int>(model.links().size()); ++k) {
    if (model.links()[static_cast<std::size_t>(k)].collisions.empty()) continue;
    const std::vector<Eigen::Vector3d> points = linkBoundingPoints(model, k);
    LinkCapsule one;
    one.link = k;
    one.points = points.size();
    one.capsule = fitCapsule(points);
    one.capsule_volume = one.capsule.volume();
    one.hull_volume = convexHullVolume(points);
    std::vector<Capsule> best{one.capsule};
    if (max_parts > 1 && one.hull_volume > 0.0 && one.capsule_volume > volume_ratio * one.hull_volume) {
      const ConvexHull hull = convexHull(points);
      // The cut goes across the one capsule's axis (the link's long direction) or across one of
      // the hull's principal directions, whichever gives the least volume.
      std::vector<Eigen::Vector3d> axes;
      const Eigen::Vector3d ab = one.capsule.b - one.capsule.a;
      if (ab.norm() > 1e-9) axes.push_back(ab.normalized());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& v : hull.vertices) mean += v;
      mean /= static_cast<double>(hull.vertices.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const Eigen::Vector3d& v : hull.vertices) cov += (v - mean) * (v - mean).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      for (int k = 0; k < 3; ++k) axes.push_back(eig.eigenvectors().col(k).normalized());
      double best_volume = one.capsule_volume;
      for (int parts = 2; parts <= max_parts && best_volume > volume_ratio * one.hull_volume; ++parts) {
        for (const Eigen::Vector3d& axis : axes) {
          const std::vector<Capsule> cut = slabCapsules(hull, axis, parts);
          double volume = 0.0;
          for (const Capsule& c : cut) volume += c.volume();
          if (volume < best_volume) {
            best_volume = volume;
            best = cut;
          }
        }
      }
    }
    for (std::size_t p = 0; p < best.size(); ++p) {
      LinkCapsule lc = one;
      lc.part = static_cast<int>(p);
      lc.parts = static_cast<int>(best.size());
      lc.capsule = best[p];
      lc.capsule_volume = best[p].volume();
      out.push_back(lc);
    }
  }
  return out;
}

}  // namespace irk::geometry
