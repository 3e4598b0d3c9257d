#include <Eigen/Geometry>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/plant/mjcf.hpp"
#include "mjcf_dynamics.hpp"

namespace irk::plant {
namespace {

using geometry::Obstacle;
using geometry::ObstacleShape;

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// pos="…" quat="…" of a pose (MuJoCo's quaternion is w x y z).
std::string poseAttributes(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return "pos=\"" + vec(X.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " +
         num(q.z()) + "\"";
}

// A binary STL of a mesh. Its 80-byte header starts with "# irk": irk's mark, which the output rules
// look for before they replace a file (and not "solid", which readers take for an ASCII STL).
std::string binaryStl(const geometry::Mesh& mesh) {
  std::string out(80, ' ');
  const char mark[] = "# irk mesh for MuJoCo\n";
  std::memcpy(&out[0], mark, sizeof mark - 1);
  auto put = [&out](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  put(&count, 4);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    for (const Eigen::Vector3d& v : {n, a, b, c}) {
      const float f[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
      put(f, sizeof f);
    }
    const std::uint16_t attribute = 0;
    put(&attribute, 2);
  }
  return out;
}

class Builder {
 public:
  Builder(const RobotModel& model, const MjcfOptions& options, std::string mesh_prefix)
      : model_(model), options_(options), prefix_(std::move(mesh_prefix)) {}

  Mjcf build(const std::vector<Obstacle>& obstacles) {
    const std::vector<detail::BodyDynamics> dynamics = detail::bodyDynamics(model_);
    out_.stated_inertias = detail::statedInertiaLines(model_, dynamics);
    std::ostringstream world;
    linksOf(-1, world, "    ");
    // Joint i's body is the child of joint i−1's: a chain, opened and closed in order.
    for (int i = 0; i < model_.numJoints(); ++i) bodyOpen(i, dynamics[static_cast<std::size_t>(i)], world);
    for (int i = model_.numJoints() - 1; i >= 0; --i) world << std::string(4 + 2 * static_cast<std::size_t>(i), ' ') << "</body>\n";
    for (std::size_t k = 0; k < obstacles.size(); ++k) obstacle(k, obstacles[k], world);

    std::ostringstream xml;
    xml << "<!-- irk MuJoCo model of '" << escaped(model_.name()) << "' from " << escaped(model_.source()) << " -->\n"
        << "<mujoco model=\"" << escaped(model_.name()) << "\">\n"
        << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
        << "  <option timestep=\"" << num(options_.timestep) << "\"/>\n"
        << "  <size nconmax=\"" << kMjcfContactCapacity << "\"/>\n"
        << "  <asset>\n" << assets_.str() << "  </asset>\n"
        << "  <worldbody>\n" << world.str() << "  </worldbody>\n"
        << excludes() << "</mujoco>\n";
    out_.xml = xml.str();
    return std::move(out_);
  }

 private:
  static std::string escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '&') out += "&amp;";
      else if (c == '<') out += "&lt;";
      else if (c == '>') out += "&gt;";
      else if (c == '"') out += "&quot;";
      else if (c == '-' && !out.empty() && out.back() == '-') out += " -";  // no "--" in a comment
      else out += c;
    }
    return out;
  }

  std::string bodyName(int joint) const {
    return joint < 0 ? std::string("world") : "body:" + escaped(model_.joints()[static_cast<std::size_t>(joint)].name);
  }

  std::string excludes() const {
    if (options_.excluded_bodies.empty()) return "";
    std::string out = "  <contact>\n";
    for (const auto& [a, b] : options_.excluded_bodies)
      out += "    <exclude body1=\"" + bodyName(a) + "\" body2=\"" + bodyName(b) + "\"/>\n";
    return out + "  </contact>\n";
  }

  void bodyOpen(int i, const detail::BodyDynamics& d, std::ostream& os) {
    const Joint& joint = model_.joints()[static_cast<std::size_t>(i)];
    const std::string pad(6 + 2 * static_cast<std::size_t>(i), ' ');
    os << pad.substr(2) << "<body name=\"" << bodyName(i) << "\" " << poseAttributes(joint.X_parent_joint)
       << ">\n";
    const Eigen::Matrix3d& I = d.inertia;
    os << pad << "<inertial pos=\"" << vec(d.com) << "\" mass=\"" << num(d.mass) << "\" fullinertia=\""
       << num(I(0, 0)) << " " << num(I(1, 1)) << " " << num(I(2, 2)) << " " << num(I(0, 1)) << " " << num(I(0, 2))
       << " " << num(I(1, 2)) << "\"/>\n";
    os << pad << "<joint name=\"" << escaped(mjcfJointName(model_, i)) << "\" type=\""
       << (joint.type == JointType::kPrismatic ? "slide" : "hinge") << "\" axis=\"" << vec(joint.axis) << "\"";
    if (joint.hasPositionLimits())
      os << " limited=\"true\" range=\"" << num(joint.limits.lower) << " " << num(joint.limits.upper) << "\"";
    if (d.damping > 0) os << " damping=\"" << num(d.damping) << "\"";
    if (d.friction > 0) os << " frictionloss=\"" << num(d.friction) << "\"";
    os << "/>\n";
    linksOf(i, os, pad);
  }

  // The sites (one per link frame) and collision geoms of the links body `body` carries.
  void linksOf(int body, std::ostream& os, const std::string& pad) {
    for (std::size_t l = 0; l < model_.links().size(); ++l) {
      const Link& link = model_.links()[l];
      if (link.body != body) continue;
      os << pad << "<site name=\"" << escaped(mjcfLinkSiteName(model_, static_cast<int>(l))) << "\" "
         << poseAttributes(link.X_body_link) << " size=\"0.005\"/>\n";
      for (std::size_t c = 0; c < link.collisions.size(); ++c) {
        // A primitive of no surface (a sphere of radius 0, as Drake's Jaco has) is a point: MuJoCo
        // refuses a geom of size 0, and a point touches nothing.
        if (!geometry::hasSurface(link.collisions[c])) continue;
        const std::string name = kMjcfArmGeomPrefix + link.name + ":" + std::to_string(c);
        linkGeom(name, link.X_body_link * link.collisions[c].X_link_geometry, link.collisions[c], os, pad);
      }
    }
  }

  // Arm geoms collide with obstacles (contype 1, conaffinity 2) and, with self_collision, with each
  // other (conaffinity 3). No margin: MuJoCo 2.2's colliders given one report pairs apart as
  // penetrating, and those push (the plant measures the clearance apart: clearance_probe.hpp).
  std::string armContact() const {
    return std::string(" contype=\"1\" conaffinity=\"") + (options_.self_collision ? "3" : "2") + "\"";
  }

  void linkGeom(const std::string& name, const Eigen::Isometry3d& X, const CollisionElement& e, std::ostream& os,
                const std::string& pad) {
    os << pad << "<geom name=\"" << escaped(name) << "\" " << poseAttributes(X) << armContact();
    switch (e.type) {
      case GeometryType::kSphere: os << " type=\"sphere\" size=\"" << num(e.size.x()) << "\""; break;
      // A box as the mesh of its corners: MuJoCo 2.2's box–box collider reports half the depth of an
      // overlap (and of a distance), its convex one for a mesh the whole.
      case GeometryType::kBox: os << " type=\"mesh\" mesh=\"" << boxAsset(e.size / 2) << "\""; break;
      case GeometryType::kCylinder:
        os << " type=\"cylinder\" size=\"" << num(e.size.x()) << " " << num(e.size.y() / 2) << "\"";
        break;
      case GeometryType::kMesh:
        os << " type=\"mesh\" mesh=\"" << meshAsset(geometry::linkMesh(e.mesh_path, e.mesh_scale)->original()) << "\"";
        break;
    }
    os << "/>\n";
  }

  std::string boxAsset(const Eigen::Vector3d& half) {
    const std::string name = "box" + std::to_string(boxes_++);
    assets_ << "    <mesh name=\"" << name << "\" vertex=\"";
    for (int corner = 0; corner < 8; ++corner)
      assets_ << (corner ? " " : "")
              << vec(Eigen::Vector3d((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                     (corner & 4 ? 1 : -1) * half.z()));
    assets_ << "\"/>\n";
    return name;
  }

  std::string meshAsset(const geometry::Mesh& mesh) {
    const std::string name = "mesh" + std::to_string(out_.files.size());
    const std::string file = prefix_ + name + ".stl";
    out_.files.emplace_back(file, binaryStl(mesh));
    assets_ << "    <mesh name=\"" << name << "\" file=\"" << escaped(file) << "\"/>\n";
    return name;
  }

  // Obstacles collide with the arm only: contype 2, conaffinity 0 (the arm's conaffinity has bit 2).
  void obstacleGeom(const std::string& name, const Eigen::Isometry3d& X, const Obstacle& o, std::ostream& os,
                    const std::string& pad) {
    const std::string head = pad + "<geom name=\"" + escaped(name) + "\" " + poseAttributes(X) +
                             " contype=\"2\" conaffinity=\"0\" rgba=\"0.8 0.3 0.3 0.6\"";
    switch (o.shape) {
      case ObstacleShape::kSphere: os << head << " type=\"sphere\" size=\"" << num(o.size.x()) << "\"/>\n"; break;
      case ObstacleShape::kBox: os << head << " type=\"box\" size=\"" << vec(o.size / 2) << "\"/>\n"; break;
      case ObstacleShape::kCylinder:
      case ObstacleShape::kCapsule:
        os << head << " type=\"" << (o.shape == ObstacleShape::kCylinder ? "cylinder" : "capsule") << "\" size=\""
           << num(o.size.x()) << " " << num(o.size.y() / 2) << "\"/>\n";
        break;
      case ObstacleShape::kMesh: os << head << " type=\"mesh\" mesh=\"" << meshAsset(*o.mesh) << "\"/>\n"; break;
      case ObstacleShape::kPointCloud: cloudBoxes(name, X, o, os, pad); break;
    }
  }

  void cloudBoxes(const std::string& name, const Eigen::Isometry3d& X, const Obstacle& o, std::ostream& os,
                  const std::string& pad) {
    const std::size_t n = o.cloud->numOccupied();
    if (n > kMaxCloudVoxels)
      throw InputError("obstacle '" + o.name + "': its point cloud has " + std::to_string(n) +
                       " occupied voxels; the MuJoCo model takes at most " + std::to_string(kMaxCloudVoxels) +
                       " (one box each): give it a coarser resolution");
    const double half = o.cloud->resolution() / 2;
    std::size_t k = 0;
    for (const Eigen::Vector3d& c : o.cloud->occupiedCentres()) {
      Eigen::Isometry3d Xc = X;
      Xc.translate(c);
      os << pad << "<geom name=\"" << escaped(name) << ":" << k++ << "\" " << poseAttributes(Xc)
         << " contype=\"2\" conaffinity=\"0\" rgba=\"0.8 0.3 0.3 0.6\" type=\"box\" size=\"" << num(half) << " "
         << num(half) << " " << num(half) << "\"/>\n";
    }
  }

  void obstacle(std::size_t k, const Obstacle& o, std::ostream& os) {
    const std::string name = "obstacle:" + o.name;
    if (o.motion.isStatic()) {
      obstacleGeom(name, o.motion.pose(0.0), o, os, "    ");
      return;
    }
    os << "    <body name=\"" << mjcfObstacleBodyName(k) << "\" mocap=\"true\" " << poseAttributes(o.motion.pose(0.0))
       << ">\n";
    obstacleGeom(name, Eigen::Isometry3d::Identity(), o, os, "      ");
    os << "    </body>\n";
  }

  const RobotModel& model_;
  const MjcfOptions& options_;
  std::string prefix_;
  Mjcf out_;
  std::ostringstream assets_;
  int boxes_ = 0;
};

}  // namespace

std::string mjcfJointName(const RobotModel& model, int joint) {
  return "joint:" + model.joints()[static_cast<std::size_t>(joint)].name;
}
std::string mjcfLinkSiteName(const RobotModel& model, int link) {
  return "link:" + model.links()[static_cast<std::size_t>(link)].name;
}
std::string mjcfObstacleBodyName(std::size_t obstacle) { return "obstacle_body:" + std::to_string(obstacle); }

Mjcf buildMjcf(const RobotModel& model, const std::vector<Obstacle>& obstacles, const MjcfOptions& options,
               const std::string& mesh_prefix) {
  return Builder(model, options, mesh_prefix).build(obstacles);
}

std::vector<std::string> statedInertias(const RobotModel& model) {
  return detail::statedInertiaLines(model, detail::bodyDynamics(model));
}

}  // namespace irk::plant
