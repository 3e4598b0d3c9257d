// The URDF loader's links: their collision and visual elements, the meshes they name, and their
// inertias.

#include "urdf_loader.hpp"

namespace irk {

using namespace urdf_detail;

namespace {

// The <inertial> in the link's frame: its origin's rotation turns the tensor into the link's axes.
LinkInertial readInertial(const urdf::Inertial& u) {
  LinkInertial out;
  out.mass = u.mass;
  const Eigen::Isometry3d X = toIsometry(u.origin);
  out.com = X.translation();
  Eigen::Matrix3d I;
  I << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
  out.inertia = X.linear() * I * X.linear().transpose();
  return out;
}

}  // namespace

void UrdfLoader::buildLinks(RobotModel& model, const urdf::ModelInterface& urdf,
                const urdf::LinkConstSharedPtr& base, const urdf::LinkConstSharedPtr& tip) {
  std::map<std::string, int> chain_index;
  for (int i = 0; i < model.numJoints(); ++i) chain_index[model.joints_[i].name] = i;

  std::set<std::string> modelled;
  // Depth first, children in file order (iterative: the depth is the file's to choose).
  struct Item {
    urdf::LinkConstSharedPtr link;
    int body;
    Eigen::Isometry3d X_body_link;
  };
  std::vector<Item> stack{{base, -1, Eigen::Isometry3d::Identity()}};
  while (!stack.empty()) {
    const Item item = std::move(stack.back());
    stack.pop_back();
    Link link;
    link.name = item.link->name;
    link.body = item.body;
    link.X_body_link = item.X_body_link;
    readElements(*item.link, link);
    model.links_.push_back(std::move(link));
    modelled.insert(item.link->name);
    for (std::size_t i = item.link->child_joints.size(); i-- > 0;) {
      const urdf::Joint& joint = *item.link->child_joints[i];
      const urdf::LinkConstSharedPtr& child = item.link->child_links[i];
      if (joint.type == urdf::Joint::FIXED) {
        stack.push_back({child, item.body, item.X_body_link * toIsometry(joint.parent_to_joint_origin_transform)});
      } else if (auto it = chain_index.find(joint.name); it != chain_index.end()) {
        stack.push_back({child, it->second, Eigen::Isometry3d::Identity()});
      }
    }
  }

  std::vector<urdf::LinkSharedPtr> all;
  urdf.getLinks(all);
  for (const auto& link : all) {
    if (modelled.count(link->name)) continue;
    model.unmodelled_links_.push_back(link->name);
    if (!link->collision_array.empty() || link->collision) model.unmodelled_collision_links_.push_back(link->name);
  }
  model.base_link_ = model.linkIndex(base->name);
  model.tip_link_ = model.linkIndex(tip->name);
}

void UrdfLoader::readElements(const urdf::Link& ulink, Link& link) const {
  if (ulink.inertial) link.inertial = readInertial(*ulink.inertial);
  for (std::size_t k = 0; k < ulink.collision_array.size(); ++k) {
    const urdf::Collision& uc = *ulink.collision_array[k];
    link.collisions.push_back(readGeometry(ulink, "<collision>", k, uc.name, uc.origin, uc.geometry.get(), true));
  }
  for (std::size_t k = 0; k < ulink.visual_array.size(); ++k) {
    const urdf::Visual& uv = *ulink.visual_array[k];
    VisualElement visual;
    visual.geometry = readGeometry(ulink, "<visual>", k, uv.name, uv.origin, uv.geometry.get(), false);
    if (uv.material) {
      const urdf::Color& c = uv.material->color;
      const Eigen::Vector4d rgba(c.r, c.g, c.b, c.a);
      if (rgba.allFinite() && rgba.minCoeff() >= 0.0 && rgba.maxCoeff() <= 1.0 && rgba.any()) {
        visual.rgba = rgba;
        visual.has_color = true;
      }
    }
    link.visuals.push_back(std::move(visual));
  }
}

// The geometry of one <collision> or <visual> element (`kind`, the k-th of its link). A visual's
// mesh that does not resolve is kept with an empty path (the controller never uses it).
CollisionElement UrdfLoader::readGeometry(const urdf::Link& ulink, const char* kind, std::size_t k, const std::string& name,
                              const urdf::Pose& origin, const urdf::Geometry* geometry, bool collision) const {
  const std::string where = "link '" + ulink.name + "': " + kind + " #" + std::to_string(k + 1) +
                            (name.empty() ? "" : " ('" + name + "')");
  if (!geometry) fail(where + ": expected a <geometry>, got none");
  CollisionElement element;
  element.name = name;
  element.X_link_geometry = toIsometry(origin);
  // Sizes may be 0 (a degenerate element: a point or a disc; real files have them).
  auto size = [&](const char* what, double value) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      fail(where + ": " + what + ": expected a finite value >= 0, got " + formatNumber(value));
    }
    return value;
  };
  auto positive = [&](const char* what, double value) {
    if (!(std::isfinite(value) && value > 0.0)) {
      fail(where + ": " + what + ": " + expectedPositive(value));
    }
    return value;
  };
  switch (geometry->type) {
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(*geometry);
      element.type = GeometryType::kSphere;
      element.size = {size("<sphere radius>", s.radius), 0.0, 0.0};
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*geometry);
      element.type = GeometryType::kBox;
      element.size = {size("<box size> x", b.dim.x), size("<box size> y", b.dim.y),
                      size("<box size> z", b.dim.z)};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*geometry);
      element.type = GeometryType::kCylinder;
      element.size = {size("<cylinder radius>", c.radius),
                      size("<cylinder length>", c.length), 0.0};
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*geometry);
      element.type = GeometryType::kMesh;
      element.mesh_uri = m.filename;
      element.mesh_scale = {positive("<mesh scale> x", m.scale.x),
                            positive("<mesh scale> y", m.scale.y),
                            positive("<mesh scale> z", m.scale.z)};
      element.mesh_path = resolveMesh(m.filename, where, collision && options_.require_mesh_files);
      break;
    }
    default:
      fail(where + ": unsupported geometry type");
  }
  return element;
}

// Resolves a mesh filename: a relative path (against the URDF's folder), an absolute path,
// file://PATH, or package://NAME/REST (searched in the package roots and the URDF's ancestors).
std::string UrdfLoader::resolveMesh(const std::string& uri, const std::string& where, bool required) const {
  std::vector<fs::path> candidates;
  const std::string package_scheme = "package://";
  const std::string file_scheme = "file://";
  if (uri.empty()) fail(where + ": <mesh filename>: expected a file name, got an empty one");
  if (uri.rfind(package_scheme, 0) == 0) {
    const std::string rest = uri.substr(package_scheme.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0) {
      fail(where + ": <mesh filename> '" + uri + "': expected package://NAME/PATH");
    }
    const std::string package = rest.substr(0, slash);
    const std::string inside = rest.substr(slash + 1);
    std::vector<std::string> roots = options_.package_paths;
    for (const char* variable : {"ROS_PACKAGE_PATH", "IRK_PACKAGE_PATH"}) {
      for (const std::string& root : splitPathList(std::getenv(variable))) roots.push_back(root);
    }
    for (const std::string& root : roots) {
      if (fs::path(root).filename() == package) candidates.push_back(fs::path(root) / inside);
      candidates.push_back(fs::path(root) / package / inside);
    }
    for (fs::path dir = fs::absolute(mesh_base_dir_); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == package) candidates.push_back(dir / inside);
      candidates.push_back(dir / package / inside);
      if (dir == dir.root_path()) break;
    }
  } else if (uri.rfind(file_scheme, 0) == 0) {
    const fs::path path = uri.substr(file_scheme.size());
    candidates.push_back(path.is_absolute() ? path : mesh_base_dir_ / path);
  } else if (uri.find("://") != std::string::npos) {
    fail(where + ": <mesh filename> '" + uri +
         "': unsupported URI scheme (expected a path, file:// or package://)");
  } else {
    const fs::path path = uri;
    candidates.push_back(path.is_absolute() ? path : mesh_base_dir_ / path);
  }
  for (const fs::path& candidate : candidates) {
    if (isRegularFile(candidate)) return fs::absolute(candidate).lexically_normal().string();
  }
  if (!required) return {};
  std::string tried;
  for (const fs::path& candidate : candidates) {
    tried += (tried.empty() ? "" : ", ") + candidate.lexically_normal().string();
  }
  fail(where + ": <mesh filename> '" + uri + "' does not resolve to a file (tried: " + tried + ")");
}

}  // namespace irk
