#include "inspect.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/geometry/self_pairs.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"
#include "irk/model.hpp"
#include "irk/plant/mjcf.hpp"
#include "irk/rotation.hpp"
#include "irk/scenario/mjcf_output.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/text.hpp"
#include "irk/scenario/view.hpp"

namespace irk::apps {
namespace {

// The inertias the MuJoCo model states where the URDF gives none, and the model's files if written.
std::string mujocoSection(const RobotModel& model, const std::vector<std::string>& files) {
  std::ostringstream s;
  const std::vector<std::string> stated = plant::statedInertias(model);
  s << "\nMuJoCo model (irk run --plant mujoco): " << (stated.empty() ? "every moving body has the URDF's inertia" : "")
    << "\n";
  for (const std::string& line : stated) s << "  stated inertia: " << line << "\n";
  for (const std::string& file : files) s << "wrote " << file << "\n";
  return s.str();
}

}  // namespace

namespace {
// A limit column: "none" for an infinite limit.
std::string limit(double value, int decimals) {
  return std::isfinite(value) ? fixed(value, decimals, 10) : "      none";
}

// The volume inside a link's collision elements (their sum; primitives exactly, meshes by the
// divergence theorem over their triangles, as closed surfaces).
double linkMeshVolume(const Link& link) {
  double total = 0.0;
  for (const CollisionElement& e : link.collisions) {
    const Eigen::Vector3d& d = e.size;
    switch (e.type) {
      case GeometryType::kSphere:
        total += 4.0 / 3.0 * M_PI * d.x() * d.x() * d.x();
        break;
      case GeometryType::kBox:
        total += d.x() * d.y() * d.z();
        break;
      case GeometryType::kCylinder:
        total += M_PI * d.x() * d.x() * d.y();
        break;
      case GeometryType::kMesh: {
        const geometry::Mesh& mesh = geometry::linkMesh(e.mesh_path, e.mesh_scale)->original();
        double v = 0.0;
        for (const Eigen::Vector3i& t : mesh.triangles) {
          v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6.0;
        }
        total += std::abs(v);
        break;
      }
    }
  }
  return total;
}
}  // namespace

namespace {

std::string vec3(const Eigen::Vector3d& v, int decimals = 4) {
  return "(" + fixed(v.x(), decimals) + ", " + fixed(v.y(), decimals) + ", " +
         fixed(v.z(), decimals) + ")";
}

// What stands for each of a link's collision mesh files above the triangle budget: the hull's
// vertices (capsule, capsules, convex) or the simplified mesh and its error bound (mesh).
std::string largeMeshNotes(const Link& link, geometry::LinkGeometry kind) {
  std::ostringstream s;
  for (std::size_t e = 0; e < link.collisions.size(); ++e) {
    const CollisionElement& c = link.collisions[e];
    if (c.type != GeometryType::kMesh || c.mesh_path.empty()) continue;
    const std::shared_ptr<const geometry::LinkMesh> mesh = geometry::linkMesh(c.mesh_path, c.mesh_scale);
    const std::size_t n = mesh->original().triangles.size();
    if (n <= geometry::kLinkMeshTriangleBudget) continue;
    s << "      collision #" << e + 1 << " " << c.mesh_uri << ": " << n << " triangles, more than "
      << geometry::kLinkMeshTriangleBudget << ": ";
    if (kind == geometry::LinkGeometry::kExactMeshes) {
      const geometry::SimplifiedMesh& simplified = mesh->collision();
      s << "simplified to " << simplified.mesh.triangles.size() << " triangles (cells of "
        << fixed(1e3 * simplified.cell, 2) << " mm), error bound " << fixed(1e3 * simplified.error, 2)
        << " mm (every point of the original lies within it of the simplified surface; distances are taken that much "
           "shorter)\n";
    } else {
      s << "bounded by a hull of " << mesh->boundingPoints().size() << " vertices";
      if (mesh->boundingError() > 0.0) {
        s << " that contains the mesh's own hull and lies within " << fixed(1e3 * mesh->boundingError(), 2) << " mm of it\n";
      } else {
        s << " (the mesh's own hull)\n";
      }
    }
  }
  return s.str();
}

// How far a link's convex parts reach outside its meshes: the largest distance found at a point of
// a part's surface and the bound no point passes (0 for primitives, which are their own parts).
std::string partsNote(const geometry::LinkParts& link, double tolerance) {
  std::ostringstream s;
  int primitives = 0;
  for (const geometry::ConvexPart& p : link.parts) primitives += p.type != GeometryType::kMesh;
  s << "      " << link.parts.size() << " convex parts";
  if (primitives > 0) s << " (" << primitives << " primitive" << (primitives == 1 ? "" : "s") << ", exact)";
  s << ": outside the mesh by at most " << fixed(1e3 * link.outward, 2) << " mm (largest found " << fixed(1e3 * link.found, 2)
    << " mm)";
  if (link.outward > tolerance) s << ", more than the tolerance: the mesh needs more than " << geometry::kMaxPartsPerMesh << " parts";
  s << "\n";
  return s.str();
}

// The link's collision mesh files that do not close (isClosedMesh), for the `mesh` shape: each is
// measured as the surface it is, and an obstacle wholly inside it is not seen.
std::string openMeshNotes(const Link& link) {
  std::ostringstream s;
  for (std::size_t e = 0; e < link.collisions.size(); ++e) {
    const CollisionElement& c = link.collisions[e];
    if (c.type != GeometryType::kMesh || c.mesh_path.empty()) continue;
    const geometry::SimplifiedMesh& used = geometry::linkMesh(c.mesh_path, c.mesh_scale)->collision();
    if (geometry::isClosedMesh(used.mesh)) continue;
    s << "      collision #" << e + 1 << " " << c.mesh_uri << ": open (not watertight"
      << (used.simplified() ? " as simplified" : "") << "): measured as a surface; an obstacle wholly inside it is not seen\n";
  }
  return s.str();
}

// A volume column: 6 decimals, or 4 significant digits where those do not fit the width.
std::string volumeColumn(double volume, int width) {
  std::string text = fixed(volume, 6, width);
  if (text.front() != ' ') {  // no space left before the column
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%*.3e", width, volume);
    text = buffer;
  }
  return text;
}

std::string describe(const CollisionElement& c) {
  std::ostringstream s;
  s << to_string(c.type);
  switch (c.type) {
    case GeometryType::kSphere:
      s << " r=" << fixed(c.size.x(), 4);
      break;
    case GeometryType::kBox:
      s << " size=" << fixed(c.size.x(), 4) << "x" << fixed(c.size.y(), 4) << "x"
        << fixed(c.size.z(), 4);
      break;
    case GeometryType::kCylinder:
      s << " r=" << fixed(c.size.x(), 4) << " length=" << fixed(c.size.y(), 4);
      break;
    case GeometryType::kMesh:
      s << " " << c.mesh_uri;
      if (!c.mesh_scale.isOnes()) s << " scale=" << vec3(c.mesh_scale, 3);
      break;
  }
  if (!c.X_link_geometry.translation().isZero()) {
    s << " at xyz=" << vec3(c.X_link_geometry.translation());
  }
  if (!c.X_link_geometry.linear().isIdentity()) {
    s << " rpy=" << vec3(rpyFromRotation(c.X_link_geometry.linear()));
  }
  return s.str();
}

// The self-collision pairs skipped: the SRDF's, or those generated (with their reasons), and the
// SRDF written when asked.
std::string selfPairsSection(const InspectArgs& args, const RobotModel& model, const Eigen::VectorXd& q,
                             geometry::LinkGeometry kind, const std::optional<OutputFile>& srdf_out) {
  std::ostringstream s;
  if (!args.srdf.empty()) {
    const auto pairs = geometry::readSrdfDisabledPairs(args.srdf, model);
    s << "\nself-collision pairs skipped: " << pairs.size() << " from " << args.srdf << "\n";
    for (const auto& [a, b] : pairs) s << "  " << padRight(a, 28) << b << "\n";
    return s.str();
  }
  geometry::ProximityOptions options;
  options.link_geometry = kind;
  options.part_tolerance = args.part_tolerance.value_or(geometry::kDefaultPartTolerance);
  options.default_configuration = q;
  if (args.safety_distance) options.self_collision_distance = *args.safety_distance;
  try {
    options.validate();
  } catch (const InputError& e) {
    throw InputError("--safety-distance: " + std::string(e.what()));
  }
  const std::vector<geometry::DisabledPair> pairs = geometry::generateDisabledPairs(model, options);
  s << "\n";
  for (const std::string& line : geometry::disabledPairsReport(model, pairs, options.self_collision_distance)) {
    s << line << "\n";
  }
  for (const geometry::DisabledPair& p : pairs) {
    s << "  " << padRight(p.link1, 28) << padRight(p.link2, 28) << geometry::to_string(p.reason) << "\n";
  }
  if (srdf_out) {
    srdf_out->write(geometry::srdfText(model.name(), pairs));
    s << "wrote " << srdf_out->target().string() << " (" << pairs.size() << " disable_collisions)\n";
  }
  return s.str();
}

// Joints whose effort is "none": the URDF's effort="0" (ROS-Industrial's "unknown") or no <limit>.
std::string effortNote(const RobotModel& model) {
  std::string names;
  for (const Joint& j : model.joints()) {
    if (!std::isfinite(j.limits.effort)) names += (names.empty() ? "" : ", ") + j.name;
  }
  if (names.empty()) return {};
  return "  note: effort none (" + names + "): the URDF gives effort=\"0\" (ROS-Industrial's \"unknown\") or no <limit>; "
         "irk commands velocities and uses no effort limit\n";
}

// How COLLADA files are read, when the robot has any (collision or visual).
std::string colladaNote(const RobotModel& model) {
  for (const Link& link : model.links()) {
    std::vector<const CollisionElement*> elements;
    for (const CollisionElement& c : link.collisions) elements.push_back(&c);
    for (const VisualElement& v : link.visuals) elements.push_back(&v.geometry);
    for (const CollisionElement* e : elements) {
      if (e->type == GeometryType::kMesh && lowerExtension(e->mesh_uri) == ".dae") {
        return "  note: COLLADA (.dae) meshes are read as ROS reads them: in the file's own axes whatever its <up_axis> "
               "(the URDF's origin places them, as RViz and MoveIt do), with its <unit meter> applied (as RViz does; "
               "MoveIt's collision checking leaves it out)\n";
      }
    }
  }
  return {};
}

}  // namespace

void runInspect(const InspectArgs& args, std::ostream& out) {
  ModelOptions options;
  options.base_link = args.base;
  options.tip_link = args.tip;
  std::vector<std::string> limit_notes;
  if (!args.limits_file.empty()) limit_notes = readJointLimitsFile(args.limits_file, options);
  const RobotModel model = RobotModel::fromUrdfFile(args.urdf, options);
  const int m = model.numJoints();
  std::optional<OutputFile> html;
  if (!args.html.empty()) {
    if (!viewerAvailable()) throw InputError("--html " + args.html + ": irk was built without the viewer (node and viewer/node_modules)");
    std::vector<std::string> inputs = meshFiles(model);
    inputs.push_back(args.urdf);
    if (!args.limits_file.empty()) inputs.push_back(args.limits_file);
    html.emplace(args.html, "--html", kViewMarker, args.force, inputs);
  }
  std::optional<OutputFile> srdf_out;
  if (!args.write_srdf.empty()) {
    if (!args.srdf.empty()) throw InputError("--write-srdf " + args.write_srdf + ": not with --srdf (it writes the generated pairs)");
    std::vector<std::string> inputs = meshFiles(model);
    inputs.push_back(args.urdf);
    if (!args.limits_file.empty()) inputs.push_back(args.limits_file);
    srdf_out.emplace(args.write_srdf, "--write-srdf", geometry::kSrdfMarker, args.force, inputs);
  }

  Eigen::VectorXd q = model.neutralConfiguration();
  if (!args.q.empty()) {
    q = parseVectorList(args.q, "--q");
    if (q.size() != m) {
      std::string names;
      for (const Joint& j : model.joints()) names += (names.empty() ? "" : ",") + j.name;
      throw InputError("--q: expected " + std::to_string(m) + " values (" + names + "), got " +
                       std::to_string(q.size()));
    }
  }

  std::vector<std::string> mjcf_files;
  if (!args.write_mjcf.empty()) {
    std::vector<std::string> inputs = meshFiles(model);
    inputs.push_back(args.urdf);
    if (!args.limits_file.empty()) inputs.push_back(args.limits_file);
    for (const std::string& other : {args.html, args.write_srdf})
      if (!other.empty()) inputs.push_back(other);
    mjcf_files = MjcfOutput(model, {}, args.write_mjcf, "--write-mjcf", args.force, inputs).write();
  }

  std::ostringstream s;
  const auto& links = model.links();
  s << "robot " << model.name() << " from " << model.source() << "\n";
  s << "chain " << links[model.baseLink()].name << " -> " << links[model.tipLink()].name << ": "
    << m << " actuated joints, " << links.size() << " links\n\n";

  s << "joints (chain order; rad or m, rad/s or m/s, rad/s^2 or m/s^2, rad/s^3 or m/s^3)\n";
  if (!model.accelerationLimits().array().isFinite().any()) {
    s << "  note: no joint has an acceleration limit (URDF has none: give them with --limits)\n";
  }
  s << "   # " << padRight("name", 24) << padRight("type", 11) << padRight("axis", 26)
    << "     lower     upper  velocity     accel      jerk    effort\n";
  for (int i = 0; i < m; ++i) {
    const Joint& j = model.joints()[i];
    s << fixed(i, 0, 4) << " " << padRight(j.name, 24) << padRight(to_string(j.type), 11)
      << padRight(vec3(j.axis, 3), 26) << fixed(j.limits.lower, 4, 10)
      << fixed(j.limits.upper, 4, 10) << fixed(j.limits.velocity, 3, 10)
      << limit(j.limits.acceleration, 2) << limit(j.limits.jerk, 0) << limit(j.limits.effort, 1) << "\n";
  }
  s << effortNote(model);
  for (const std::string& note : limit_notes) s << "  note: " << note << "\n";
  s << "\nlinks (body = the joint that moves the link, - for the base)\n";
  for (const Link& link : links) {
    s << "  " << padRight(link.name, 28) << "body "
      << (link.body < 0 ? std::string("-") : model.joints()[link.body].name) << "\n";
    if (link.collisions.empty()) s << "      (no collision geometry)\n";
    for (const CollisionElement& c : link.collisions) s << "      collision " << describe(c) << "\n";
  }
  s << colladaNote(model);
  for (const std::string& warning : geometry::linkMeshWarnings(model)) s << "  warning: " << warning << "\n";
  if (!model.unmodelledLinks().empty()) {
    s << "  not in the model (above the base or beyond a joint off the chain):";
    for (const std::string& name : model.unmodelledLinks()) s << " " << name;
    s << "\n";
  }

  geometry::LinkGeometry kind;
  try {
    kind = geometry::linkGeometryFromString(args.link_geometry);
  } catch (const InputError& e) {
    throw InputError(std::string("--link-geometry: ") + e.what());
  }
  const bool parts = kind == geometry::LinkGeometry::kConvexParts;
  if (args.part_tolerance && !parts) {
    throw InputError("--part-tolerance: only --link-geometry convex_parts has a tolerance (it is " + args.link_geometry + ")");
  }
  const double tolerance = args.part_tolerance.value_or(geometry::kDefaultPartTolerance);
  if (const std::string problem = geometry::partToleranceProblem(tolerance); !problem.empty()) {
    throw InputError("--part-tolerance: " + problem);
  }
  const std::vector<geometry::LinkParts> link_parts = parts ? geometry::linkConvexParts(model, tolerance)
                                                            : std::vector<geometry::LinkParts>{};
  const std::vector<geometry::LinkCapsule> capsules = kind == geometry::LinkGeometry::kCapsules
                                                          ? geometry::linkCapsuleParts(model)
                                                          : geometry::linkCapsules(model);
  s << "\nlink shapes: " << geometry::to_string(kind) << " (each contains all of its link's collision geometry; "
    << "volume against the link's convex hull" << (kind == geometry::LinkGeometry::kExactMeshes ? "; mesh: the elements' volumes summed" : "")
    << (parts ? "; the parts' volumes summed; each mesh cut in convex parts that reach at most " + fixed(1e3 * tolerance, 2) +
                    " mm outside it, each primitive a part of its own"
              : "")
    << ")\n";
  s << "  " << padRight("link", 28) << padRight("shapes", 8) << "volume m^3  hull m^3  volume/hull\n";
  for (std::size_t k = 0; k < capsules.size();) {
    const geometry::LinkCapsule& first = capsules[k];
    double volume = 0.0;
    std::string shapes = "1";
    const auto fitted = std::find_if(link_parts.begin(), link_parts.end(),
                                     [&](const geometry::LinkParts& p) { return p.link == first.link; });
    if (fitted != link_parts.end()) {
      volume = fitted->volume;
      shapes = std::to_string(fitted->parts.size());
    } else if (kind == geometry::LinkGeometry::kConvex) {
      volume = first.hull_volume;
    } else if (kind == geometry::LinkGeometry::kExactMeshes) {
      volume = linkMeshVolume(links[first.link]);
    } else {
      for (int p = 0; p < first.parts; ++p) volume += capsules[k + p].capsule_volume;  // overlaps counted twice
      shapes = std::to_string(first.parts);
    }
    s << "  " << padRight(links[first.link].name, 28) << padRight(shapes, 8) << volumeColumn(volume, 10)
      << volumeColumn(first.hull_volume, 10);
    s << (first.hull_volume > 0.0 ? fixed(volume / first.hull_volume, 2, 13) : std::string("            -")) << "\n";
    if (kind == geometry::LinkGeometry::kCapsule || kind == geometry::LinkGeometry::kCapsules) {
      for (int p = 0; p < first.parts; ++p) {
        const geometry::Capsule& c = capsules[k + p].capsule;
        s << "      capsule r " << fixed(c.radius, 4) << " m, a " << vec3(c.a, 4) << ", b " << vec3(c.b, 4) << "\n";
      }
    }
    if (fitted != link_parts.end()) s << partsNote(*fitted, tolerance);
    if (kind == geometry::LinkGeometry::kConvex && !(first.hull_volume > 0.0)) {
      s << "      flat: its hull is a plate " << fixed(2e6 * geometry::kFlatHullHalfThickness, 0) << " um thick\n";
    }
    s << largeMeshNotes(links[first.link], kind);
    if (kind == geometry::LinkGeometry::kExactMeshes) s << openMeshNotes(links[first.link]);
    k += static_cast<std::size_t>(first.parts);
  }

  s << selfPairsSection(args, model, q, kind, srdf_out);
  s << mujocoSection(model, mjcf_files);

  KinematicsData data(model);
  forwardKinematics(model, data, q);
  const Eigen::Isometry3d& X_WT = linkPose(data, model.tipLink());
  s << "\nq =";
  for (int i = 0; i < m; ++i) s << " " << fixed(q[i], 4);
  s << (args.q.empty() ? "   (neutral configuration)\n" : "\n");
  for (const std::string& name : model.jointsOutsideLimits(q)) {
    s << "  note: joint " << name << " is outside its position limits\n";
  }
  const Eigen::Quaterniond quat(X_WT.linear());
  s << "tip " << links[model.tipLink()].name << " in " << links[model.baseLink()].name << ":\n";
  s << "  position    " << vec3(X_WT.translation(), 6) << " m\n";
  s << "  rpy         " << vec3(rpyFromRotation(X_WT.linear()), 6) << " rad\n";
  s << "  quaternion  (x, y, z, w) = (" << fixed(quat.x(), 6) << ", " << fixed(quat.y(), 6) << ", "
    << fixed(quat.z(), 6) << ", " << fixed(quat.w(), 6) << ")\n";

  if (args.jacobian) {
    Eigen::MatrixXd J(6, m);
    frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
    s << "\ntip Jacobian (6x" << m << ", world frame, rows vx vy vz wx wy wz)\n";
    for (int r = 0; r < 6; ++r) {
      s << " ";
      for (int c = 0; c < m; ++c) s << fixed(J(r, c), 4, 9);
      s << "\n";
    }
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
    s << "singular values:";
    for (int i = 0; i < sigma.size(); ++i) s << " " << fixed(sigma[i], 5);
    s << "\nmanipulability sqrt(det(J J^T)) = " << fixed(sigma.prod(), 6) << "\n";
  }
  if (html) {
    geometry::ProximityOptions proximity;
    proximity.link_geometry = kind;
    proximity.part_tolerance = tolerance;
    std::vector<std::string> notes;
    const std::string page = inspectViewPage(model, q, proximity, model.name() + " at q", notes);
    html->write(page);
    s << "\nwrote " << html->target().string() << " (" << fixed(static_cast<double>(page.size()) / 1e6, 1)
      << " MB): the robot at q, its collision shapes (" << geometry::to_string(kind) << ") and link frames\n";
    for (const std::string& note : notes) s << "  note: " << note << "\n";
  }
  out << s.str();
}

}  // namespace irk::apps
