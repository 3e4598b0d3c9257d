#include "irk/scenario/view.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include "irk/errors.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/text.hpp"
#include "irk/scenario/view_camera.hpp"
#include "view_encoding.hpp"
#include "viewer_bundle.hpp"

namespace irk {

namespace fs = std::filesystem;
using nlohmann::json;

bool viewerAvailable() { return viewer_bundle::kAvailable; }
std::size_t viewerBundleBytes() { return viewer_bundle::kScriptSize + viewer_bundle::kStyleSize; }

std::int64_t viewStride(std::int64_t steps, double dt) {
  std::int64_t stride = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(kViewFramePeriod / dt - 1e-9)));
  if (steps > 0) stride = std::max(stride, (steps + kMaxViewFrames - 1) / kMaxViewFrames);
  return stride;
}

ViewRecorder::ViewRecorder(const Scenario& scenario, std::int64_t steps_per_method,
                           std::function<std::shared_ptr<const geometry::OccupancyMap>()> live_cloud)
    : scenario_(scenario),
      stride_(viewStride(steps_per_method, scenario.simulation.dt)),
      live_cloud_(std::move(live_cloud)) {
  for (const std::string& name : scenario.methods) methods_.push_back({name, {}, 0, nullptr});
}

WitnessProvider ViewRecorder::wrap(WitnessProvider inner, std::size_t method) {
  return [this, method, inner = std::move(inner)](double t, const RobotModel& model, const KinematicsData& data,
                                                  std::vector<Witness>& out) {
    inner(t, model, data, out);
    methods_[method].witnesses = &out;  // valid until the next call: the row of this step comes first
  };
}

namespace {

// A frame holds the most contacts and the least clearance of its steps.
void notePhysics(ViewRecorder::Frame& f, const ViewRecorder::PhysicsNow& now) {
  f.contacts = static_cast<std::uint8_t>(std::max<int>(f.contacts, std::min(now.contacts, 255)));
  f.physics_clearance = std::min(f.physics_clearance, static_cast<float>(now.clearance));
}

}  // namespace

void ViewRecorder::add(std::size_t method, const LogRow& row, const PhysicsNow* physics) {
  Method& m = methods_.at(method);
  if (physics) m.physics = true;
  if (m.step++ % stride_ != 0) {
    if (physics && !m.frames.empty()) notePhysics(m.frames.back(), *physics);
    return;
  }
  Frame f;
  if (physics) notePhysics(f, *physics);
  f.t = row.t;
  f.q = row.q;
  f.p_desired = row.p_desired.cast<float>();
  f.p_actual = row.p_actual.cast<float>();
  f.position_error = static_cast<float>(row.position_error);
  f.orientation_error = static_cast<float>(row.orientation_error);
  f.sigma_min = static_cast<float>(row.sigma_min);
  f.min_distance = static_cast<float>(row.min_distance);
  f.rung = static_cast<std::uint8_t>(row.rung);
  f.binding_links = row.binding_links;
  if (m.witnesses) {
    std::vector<const Witness*> nearest;
    const double reach = scenario_.controller.vpcm.reach();
    for (const Witness& w : *m.witnesses) {
      if (w.distance <= reach && std::isfinite(w.distance)) nearest.push_back(&w);
    }
    const std::size_t keep = std::min<std::size_t>(nearest.size(), kMaxViewWitnesses);
    std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep), nearest.end(),
                      [](const Witness* a, const Witness* b) { return a->distance < b->distance; });
    for (std::size_t k = 0; k < keep; ++k) {
      const Witness& w = *nearest[k];
      for (int i = 0; i < 3; ++i) f.witnesses.push_back(static_cast<float>(w.p_link_W[i]));
      for (int i = 0; i < 3; ++i) f.witnesses.push_back(static_cast<float>(w.p_obstacle_W[i]));
      f.witnesses.push_back(static_cast<float>(w.distance));
      f.witnesses.push_back(static_cast<float>(w.link));
    }
  }
  if (live_cloud_) {
    std::shared_ptr<const geometry::OccupancyMap> map = live_cloud_();
    if (map && map != last_seen_) {
      last_seen_ = map;
      const std::size_t points = map->numOccupied();
      if (clouds_.size() < kMaxViewClouds && cloud_points_ + points <= kMaxViewCloudPoints) {
        clouds_.push_back(map);
        cloud_points_ += points;
      } else if (dropped_clouds_++ == 0) {
        first_dropped_cloud_ = row.t;
      }
    }
    f.cloud = map && !clouds_.empty() ? static_cast<int>(clouds_.size()) - 1 : -1;
  }
  m.frames.push_back(std::move(f));
}

namespace detail {

std::string base64(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < size) {
    const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void appendPose(const Eigen::Isometry3d& X, std::vector<float>& out) {
  const Eigen::Quaterniond r(X.rotation());
  for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(X.translation()[i]));
  for (double c : {r.x(), r.y(), r.z(), r.w()}) out.push_back(static_cast<float>(c));
}

}  // namespace detail

namespace {

using detail::appendPose;
using detail::base64;

json poseJson(const Eigen::Isometry3d& X) {
  std::vector<float> p;
  appendPose(X, p);
  return json(p);
}

json vectorJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// The triangle meshes of a page, each stored once however many shapes use it.
class MeshTable {
 public:
  int add(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Eigen::Vector3i>& triangles) {
    std::vector<float> positions;
    positions.reserve(vertices.size() * 3);
    for (const Eigen::Vector3d& v : vertices) {
      for (int i = 0; i < 3; ++i) positions.push_back(static_cast<float>(v[i]));
    }
    std::vector<std::uint32_t> indices;
    indices.reserve(triangles.size() * 3);
    for (const Eigen::Vector3i& t : triangles) {
      for (int i = 0; i < 3; ++i) indices.push_back(static_cast<std::uint32_t>(t[i]));
    }
    meshes_.push_back({{"positions", base64(positions)}, {"indices", base64(indices)}});
    return static_cast<int>(meshes_.size()) - 1;
  }
  // A mesh file at a scale (loaded once), simplified above geometry::kLinkMeshTriangleBudget
  // triangles: the page's size stays bounded whatever the robot's meshes.
  int file(const std::string& path, const Eigen::Vector3d& scale) {
    const std::string key = path + "|" + std::to_string(scale.x()) + "," + std::to_string(scale.y()) + "," +
                            std::to_string(scale.z());
    if (auto it = files_.find(key); it != files_.end()) return it->second;
    const geometry::Mesh& mesh = geometry::linkMesh(path, scale)->collision().mesh;
    return files_[key] = add(mesh.vertices, mesh.triangles);
  }
  json take() { return std::move(meshes_); }

 private:
  json meshes_ = json::array();
  std::map<std::string, int> files_;
};

// One URDF element (visual or collision) as the page draws it, or null when its mesh is not on disk.
json elementJson(const CollisionElement& e, MeshTable& meshes) {
  json j;
  j["pose"] = poseJson(e.X_link_geometry);
  switch (e.type) {
    case GeometryType::kSphere: j["type"] = "sphere", j["size"] = {e.size.x()}; break;
    case GeometryType::kBox: j["type"] = "box", j["size"] = vectorJson(e.size); break;
    case GeometryType::kCylinder: j["type"] = "cylinder", j["size"] = {e.size.x(), e.size.y()}; break;
    case GeometryType::kMesh:
      if (e.mesh_path.empty()) return nullptr;
      j["type"] = "mesh";
      j["mesh"] = meshes.file(e.mesh_path, e.mesh_scale);
      break;
  }
  return j;
}

json capsuleJson(const geometry::Capsule& c) {
  return {{"type", "capsule"}, {"a", vectorJson(c.a)}, {"b", vectorJson(c.b)}, {"radius", c.radius}};
}

// What reading a link's visual mesh let pass with a word (linkMeshWarnings says it of the collision
// meshes, so a file that is one of the link's collision meshes too is not said twice).
void visualMeshWarnings(const Link& link, const CollisionElement& visual, std::vector<std::string>& notes) {
  if (visual.type != GeometryType::kMesh || visual.mesh_path.empty()) return;
  for (const CollisionElement& c : link.collisions) {
    if (c.type == GeometryType::kMesh && c.mesh_path == visual.mesh_path) return;
  }
  for (const std::string& warning : geometry::linkMesh(visual.mesh_path, visual.mesh_scale)->original().warnings) {
    notes.push_back("link '" + link.name + "': visual " + warning);
  }
}

// Every link's visual elements (its collision elements where it has none, or where a visual mesh
// is not on disk), the shapes the controller uses for it, and what could not be drawn.
json robotJson(const RobotModel& model, const geometry::ProximityOptions& proximity, MeshTable& meshes,
               std::vector<std::string>& notes) {
  const auto& links = model.links();
  std::vector<json> shapes(links.size(), json::array());
  switch (proximity.link_geometry) {
    case geometry::LinkGeometry::kCapsule:
    case geometry::LinkGeometry::kCapsules: {
      const auto capsules = proximity.link_geometry == geometry::LinkGeometry::kCapsule
                                ? geometry::linkCapsules(model)
                                : geometry::linkCapsuleParts(model, proximity.max_capsules_per_link,
                                                             proximity.capsules_volume_ratio);
      for (const geometry::LinkCapsule& c : capsules) shapes[static_cast<std::size_t>(c.link)].push_back(capsuleJson(c.capsule));
      break;
    }
    case geometry::LinkGeometry::kConvex:
      for (std::size_t l = 0; l < links.size(); ++l) {
        // A link of no surface (primitives of size 0, on the base: Proximity's rule) has no hull to draw.
        if (std::none_of(links[l].collisions.begin(), links[l].collisions.end(), geometry::hasSurface)) continue;
        const geometry::ConvexHull hull =
            geometry::convexHull(geometry::linkBoundingPoints(model, static_cast<int>(l), geometry::kHullSegments));
        shapes[l].push_back({{"type", "mesh"}, {"mesh", meshes.add(hull.vertices, hull.triangles)},
                             {"pose", poseJson(Eigen::Isometry3d::Identity())}});
      }
      break;
    case geometry::LinkGeometry::kConvexParts:
      // Each part: a mesh's hull, or the primitive itself.
      for (const geometry::LinkParts& link : geometry::linkConvexParts(model, proximity.part_tolerance)) {
        for (const geometry::ConvexPart& part : link.parts) {
          if (part.type != GeometryType::kMesh) {
            const CollisionElement& e = links[static_cast<std::size_t>(link.link)].collisions[static_cast<std::size_t>(part.element)];
            if (json j = elementJson(e, meshes); !j.is_null()) shapes[static_cast<std::size_t>(link.link)].push_back(std::move(j));
            continue;
          }
          shapes[static_cast<std::size_t>(link.link)].push_back({{"type", "mesh"}, {"mesh", meshes.add(part.hull.vertices, part.hull.triangles)},
                                                                  {"pose", poseJson(Eigen::Isometry3d::Identity())}});
        }
      }
      break;
    case geometry::LinkGeometry::kExactMeshes:
      for (std::size_t l = 0; l < links.size(); ++l) {
        for (const CollisionElement& e : links[l].collisions) {
          if (json j = elementJson(e, meshes); !j.is_null()) shapes[l].push_back(std::move(j));
        }
      }
      break;
  }
  json out = json::array();
  for (std::size_t l = 0; l < links.size(); ++l) {
    const Link& link = links[l];
    json visual = json::array();
    bool complete = true;
    for (const VisualElement& v : link.visuals) {
      json j;
      std::string problem = "not found";
      try {
        j = elementJson(v.geometry, meshes);
      } catch (const InputError& e) {  // a visual mesh that is there but cannot be read
        problem = std::string("unreadable (") + e.what() + ")";
      }
      if (j.is_null()) {
        notes.push_back("link '" + link.name + "': visual mesh '" + v.geometry.mesh_uri + "' " + problem +
                        ": its collision elements are drawn instead");
        complete = false;
        break;
      }
      j["color"] = {v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]};
      visual.push_back(std::move(j));
      visualMeshWarnings(link, v.geometry, notes);
    }
    if (link.visuals.empty() || !complete) {
      visual = json::array();
      for (const CollisionElement& e : link.collisions) {
        if (json j = elementJson(e, meshes); !j.is_null()) visual.push_back(std::move(j));
      }
    }
    out.push_back({{"name", link.name}, {"visual", std::move(visual)}, {"collision", std::move(shapes[l])}});
  }
  return out;
}

// The points of a map (voxel centres, in its frame) and its voxel size.
json cloudJson(const geometry::OccupancyMap& map) {
  std::vector<float> points;
  for (const Eigen::Vector3d& c : map.occupiedCentres()) {
    for (int i = 0; i < 3; ++i) points.push_back(static_cast<float>(c[i]));
  }
  return {{"points", base64(points)}, {"resolution", map.resolution()}};
}

json obstacleJson(const geometry::Obstacle& o, const std::vector<double>& times, MeshTable& meshes) {
  json j;
  j["name"] = o.name;
  j["shape"] = to_string(o.shape);
  switch (o.shape) {
    case geometry::ObstacleShape::kSphere: j["size"] = {o.size.x()}; break;
    case geometry::ObstacleShape::kBox: j["size"] = vectorJson(o.size); break;
    case geometry::ObstacleShape::kCylinder:
    case geometry::ObstacleShape::kCapsule: j["size"] = {o.size.x(), o.size.y()}; break;
    case geometry::ObstacleShape::kMesh: j["mesh"] = meshes.add(o.mesh->vertices, o.mesh->triangles); break;
    case geometry::ObstacleShape::kPointCloud: j["cloud"] = cloudJson(*o.cloud); break;
  }
  if (o.motion.isStatic()) {
    j["pose"] = poseJson(o.motion.pose(0.0));
  } else {
    std::vector<float> poses;
    for (double t : times) appendPose(o.motion.pose(t), poses);
    j["poses"] = base64(poses);
  }
  return j;
}

// The page: the bundle's style and script around the data, which travels as JSON inside a
// <script> element ("</" is escaped so that no string in it can end the element).
std::string pageText(const json& data, const std::string& title) {
  std::string text = jsonText(data);
  std::string safe;
  safe.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    safe += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') safe += '\\';
  }
  std::string escaped_title;
  for (char c : title) {
    if (c == '<') escaped_title += "&lt;";
    else if (c == '&') escaped_title += "&amp;";
    else escaped_title += c;
  }
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                     escaped_title + " - irk viewer</title>\n<style>\n";
  page.append(viewer_bundle::kStyle, viewer_bundle::kStyleSize);
  page += "</style>\n</head>\n<body>\n<script id=\"irk-data\" type=\"application/json\">\n";
  page += safe;
  page += "</script>\n<script>\n";
  page.append(viewer_bundle::kScript, viewer_bundle::kScriptSize);
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

ViewFile writePage(const json& data, const std::string& title, const fs::path& path) {
  const std::string page = pageText(data, title);
  if (page.find(kViewMarker) == std::string::npos) throw std::logic_error("view page without its marker");
  std::ofstream f(path, std::ios::binary);
  f.write(page.data(), static_cast<std::streamsize>(page.size()));
  f.flush();
  if (!f) throw std::runtime_error(path.string() + ": cannot write (disk full?)");
  ViewFile file;
  file.bytes = page.size();
  return file;
}

// A method's physics: what summary.json says of the run, and per frame the contacts and the
// clearance the MuJoCo plant measured.
void addPhysics(const ViewRecorder::Method& m, const ViewExtras& extras, const std::vector<std::uint8_t>& contacts,
                const std::vector<float>& clearance, json& j) {
  if (extras.summary && extras.summary->contains("methods")) {
    const json& methods = extras.summary->at("methods");
    if (auto it = methods.find(m.name); it != methods.end() && it->contains("physics"))
      j["physics"] = it->at("physics");
  }
  if (!m.physics) return;
  j["contacts"] = base64(contacts);
  j["physics_clearance"] = base64(clearance);
}

json headJson(const char* kind, const std::string& title, const RobotModel& model) {
  json j;
  j["format"] = "irk-view 1";
  j["kind"] = kind;
  j["title"] = title;
  j["robot"] = model.name();
  j["rungs"] = json::array();
  for (int k = 0; k < 4; ++k) j["rungs"].push_back(to_string(static_cast<Rung>(k)));
  return j;
}

}  // namespace

ViewFile writeRunView(const Scenario& s, const ViewRecorder& recorder, const fs::path& path, const ViewExtras& extras) {
  if (!viewerAvailable()) throw std::logic_error("writeRunView: irk was built without the viewer");
  const RobotModel& model = *s.model;
  MeshTable meshes;
  std::vector<std::string> notes;
  json data = headJson("run", s.name, model);
  data["robot_links"] = robotJson(model, s.proximity, meshes, notes);
  data["safety_distance"] = s.controller.vpcm.safety_distance;
  data["sigma1"] = s.controller.vpcm.sigma1;
  data["sigma2"] = s.controller.vpcm.sigma2;
  data["dt"] = s.simulation.dt;
  data["stride"] = recorder.stride();

  // The frame times of the longest method (a run cut short has fewer).
  std::vector<double> times;
  for (const ViewRecorder::Method& m : recorder.methods()) {
    if (m.frames.size() > times.size()) {
      times.clear();
      for (const auto& f : m.frames) times.push_back(f.t);
    }
  }
  data["times"] = base64(times);

  KinematicsData kin(model);
  const std::size_t links = model.links().size();
  const std::size_t camera_every = extras.camera_logs ? cameraFrameStride(*extras.camera_logs) : 1;
  data["methods"] = json::array();
  for (std::size_t k = 0; k < recorder.methods().size(); ++k) {
    const ViewRecorder::Method& m = recorder.methods()[k];
    std::vector<float> poses, desired, actual, series, witnesses, physics_clearance;
    std::vector<std::uint8_t> contacts;
    std::vector<std::uint32_t> witness_offsets{0};
    std::vector<std::uint8_t> rungs, binding;
    std::vector<std::int32_t> clouds;
    std::vector<double> method_times;
    for (const ViewRecorder::Frame& f : m.frames) {
      method_times.push_back(f.t);
      forwardKinematics(model, kin, f.q);
      for (std::size_t l = 0; l < links; ++l) appendPose(kin.linkPoses()[l], poses);
      for (int i = 0; i < 3; ++i) desired.push_back(f.p_desired[i]);
      for (int i = 0; i < 3; ++i) actual.push_back(f.p_actual[i]);
      for (float v : {f.position_error, f.orientation_error, f.min_distance, f.sigma_min}) series.push_back(v);
      rungs.push_back(f.rung);
      for (std::size_t l = 0; l < links; ++l) binding.push_back(l < f.binding_links.size() ? f.binding_links[l] : 0);
      witnesses.insert(witnesses.end(), f.witnesses.begin(), f.witnesses.end());
      witness_offsets.push_back(static_cast<std::uint32_t>(witnesses.size() / 8));
      clouds.push_back(f.cloud);
      contacts.push_back(f.contacts);
      physics_clearance.push_back(f.physics_clearance);
    }
    json j = {{"name", m.name},
              {"times", base64(method_times)},
              {"link_poses", base64(poses)},
              {"desired", base64(desired)},
              {"actual", base64(actual)},
              {"series", base64(series)},
              {"rungs", base64(rungs)},
              {"binding", base64(binding)},
              {"witnesses", base64(witnesses)},
              {"witness_offsets", base64(witness_offsets)}};
    if (!recorder.clouds().empty()) j["clouds"] = base64(clouds);
    addPhysics(m, extras, contacts, physics_clearance, j);
    if (extras.camera_logs && k < extras.camera_logs->size() && (*extras.camera_logs)[k]) {
      j["camera"] = cameraViewData(*(*extras.camera_logs)[k], camera_every);
    }
    data["methods"].push_back(std::move(j));
  }
  if (camera_every > 1) {
    notes.push_back("the page holds one camera frame in " + std::to_string(camera_every) + " (at most " +
                    std::to_string(kMaxViewCameraPoints) +
                    " camera points a page): between them it shows the last one held");
  }
  data["series_names"] = {"position_error", "orientation_error", "min_distance", "sigma_min"};

  data["obstacles"] = json::array();
  for (const geometry::Obstacle& o : s.obstacles) data["obstacles"].push_back(obstacleJson(o, times, meshes));
  data["replay_clouds"] = json::array();
  for (const auto& map : recorder.clouds()) data["replay_clouds"].push_back(cloudJson(*map));
  if (recorder.droppedClouds() > 0) {
    notes.push_back("the page holds the first " + std::to_string(recorder.clouds().size()) + " replay maps (" +
                    std::to_string(kMaxViewClouds) + " maps or " + std::to_string(kMaxViewCloudPoints) +
                    " voxels at most): from t = " + fixed(recorder.firstDroppedCloud(), 3) +
                    " s on, frames show the last of them (" + std::to_string(recorder.droppedClouds()) + " not kept)");
  }
  data["meshes"] = meshes.take();
  data["notes"] = notes;
  ViewFile file = writePage(data, s.name, path);
  file.frames = static_cast<std::int64_t>(times.size());
  file.stride = recorder.stride();
  file.notes = std::move(notes);
  return file;
}

std::string inspectViewPage(const RobotModel& model, const Eigen::VectorXd& q, const geometry::ProximityOptions& proximity,
                            const std::string& title, std::vector<std::string>& notes) {
  if (!viewerAvailable()) throw std::logic_error("inspectViewPage: irk was built without the viewer");
  MeshTable meshes;
  json data = headJson("inspect", title, model);
  data["robot_links"] = robotJson(model, proximity, meshes, notes);
  data["link_geometry"] = to_string(proximity.link_geometry);
  KinematicsData kin(model);
  forwardKinematics(model, kin, q);
  std::vector<float> poses;
  for (const Eigen::Isometry3d& X : kin.linkPoses()) appendPose(X, poses);
  const std::vector<double> times{0.0};
  data["times"] = base64(times);
  data["q"] = std::vector<double>(q.data(), q.data() + q.size());
  data["methods"] = json::array({{{"name", "q"}, {"times", base64(times)}, {"link_poses", base64(poses)}}});
  data["obstacles"] = json::array();
  data["replay_clouds"] = json::array();
  data["meshes"] = meshes.take();
  data["notes"] = notes;
  return pageText(data, title);
}

}  // namespace irk
