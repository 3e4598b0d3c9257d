#include "planar_scene.hpp"

#include <algorithm>
#include <limits>

namespace irk::test {

double closestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return 0.0;
  return std::clamp((c - a).dot(ab) / len2, 0.0, 1.0);
}

std::vector<LinkSegment> linkSegments(const RobotModel& model, const KinematicsData& data) {
  std::vector<LinkSegment> out;
  for (int k = 0; k < static_cast<int>(model.links().size()); ++k) {
    const Link& link = model.links()[k];
    const CollisionElement* cylinder = nullptr;
    for (const CollisionElement& c : link.collisions) {
      if (c.type == GeometryType::kCylinder) {
        cylinder = &c;
        break;
      }
    }
    if (!cylinder) continue;
    const CollisionElement& c = *cylinder;
    const Eigen::Isometry3d X = linkPose(data, k) * c.X_link_geometry;
    const double half = 0.5 * c.size.y();
    out.push_back({k, X * Eigen::Vector3d(0, 0, -half), X * Eigen::Vector3d(0, 0, half), c.size.x()});
  }
  return out;
}

namespace {

struct Pair {
  double distance;
  Eigen::Vector2d on_link, on_obstacle;
};

Pair pointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                  bool point_is_link) {
  const Eigen::Vector2d q = a + closestOnSegment(a, b, p) * (b - a);
  return point_is_link ? Pair{(p - q).norm(), p, q} : Pair{(p - q).norm(), q, p};
}

bool insideTriangle(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& v) {
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  const double d1 = cross(v[1] - v[0], p - v[0]);
  const double d2 = cross(v[2] - v[1], p - v[1]);
  const double d3 = cross(v[0] - v[2], p - v[2]);
  const bool neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
}

}  // namespace

WitnessProvider sphereWitnesses(std::vector<MovingSphere> spheres) {
  return [spheres](double t, const RobotModel& model, const KinematicsData& data,
                   std::vector<Witness>& out) {
    for (const LinkSegment& seg : linkSegments(model, data)) {
      for (std::size_t o = 0; o < spheres.size(); ++o) {
        const MovingSphere& s = spheres[o];
        const Eigen::Vector3d c = s.center0 + t * s.velocity;
        const Eigen::Vector3d ab = seg.b - seg.a;
        const double len2 = ab.squaredNorm();
        const double u = len2 > 0 ? std::clamp((c - seg.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        Witness w;
        w.link = seg.link;
        w.pair_id = seg.link * 100 + static_cast<int>(o);
        w.p_link_W = seg.a + u * ab;
        const Eigen::Vector3d diff = w.p_link_W - c;
        w.normal_W = diff.norm() > 1e-12 ? Eigen::Vector3d(diff.normalized()) : Eigen::Vector3d::UnitZ();
        w.distance = diff.norm() - s.radius - seg.radius;
        w.p_obstacle_W = c + s.radius * w.normal_W;
        w.p_link_W -= seg.radius * w.normal_W;  // on the capsule's surface
        w.obstacle_velocity_W = s.velocity;
        out.push_back(w);
      }
    }
  };
}

WitnessProvider planarWitnesses(std::vector<PlanarObstacle> obstacles) {
  return [obstacles](double t, const RobotModel& model, const KinematicsData& data,
                     std::vector<Witness>& out) {
    for (const LinkSegment& seg : linkSegments(model, data)) {
      const Eigen::Vector2d a = seg.a.head<2>(), b = seg.b.head<2>();
      for (std::size_t o = 0; o < obstacles.size(); ++o) {
        const PlanarObstacle& obs = obstacles[o];
        Witness w;
        w.link = seg.link;
        w.pair_id = seg.link * 100 + static_cast<int>(o);
        Eigen::Vector2d on_link, on_obstacle, normal;
        double distance;
        if (obs.kind == PlanarObstacle::kDisc) {
          const Eigen::Vector2d c = obs.centerAt(t);
          on_link = a + closestOnSegment(a, b, c) * (b - a);
          const Eigen::Vector2d diff = on_link - c;
          const double centre_distance = diff.norm();
          normal = centre_distance > 1e-12 ? Eigen::Vector2d(diff / centre_distance)
                                           : Eigen::Vector2d(-(b - a).y(), (b - a).x()).normalized();
          distance = centre_distance - obs.radius;
          on_obstacle = c + obs.radius * normal;
          w.obstacle_velocity_W << obs.velocity, 0.0;
        } else {
          const auto& v = obs.vertices;
          Pair best{std::numeric_limits<double>::infinity(), {}, {}};
          for (int e = 0; e < 3; ++e) {
            for (const Eigen::Vector2d& end : {a, b}) {
              const Pair p = pointSegment(end, v[e], v[(e + 1) % 3], true);
              if (p.distance < best.distance) best = p;
            }
            const Pair p = pointSegment(v[e], a, b, false);
            if (p.distance < best.distance) best = p;
          }
          on_link = best.on_link;
          on_obstacle = best.on_obstacle;
          distance = best.distance;
          const Eigen::Vector2d centroid = (v[0] + v[1] + v[2]) / 3.0;
          const bool penetrating = insideTriangle(a, v) || insideTriangle(b, v);
          if (penetrating) distance = 0.0;
          const Eigen::Vector2d diff = distance > 1e-12 ? Eigen::Vector2d(on_link - on_obstacle)
                                                        : Eigen::Vector2d(on_link - centroid);
          normal = diff.normalized();
        }
        w.p_link_W << on_link, 0.0;
        w.p_obstacle_W << on_obstacle, 0.0;
        w.normal_W << normal, 0.0;
        w.distance = distance;
        out.push_back(w);
      }
    }
  };
}

}  // namespace irk::test
