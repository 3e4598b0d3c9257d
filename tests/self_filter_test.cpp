// The self-filter against brute force: every padded collision element of irk7 (primitives) and of
// ../shared's Panda (meshes), tested point by point at random configurations.

#include "irk/geometry/self_filter.hpp"

#include <gtest/gtest.h>

#include <random>

#include "irk/errors.hpp"
#include "irk/geometry/link_meshes.hpp"
#include "irk/geometry/shapes.hpp"
#include "support/test_support.hpp"

namespace irk::geometry {
namespace {

constexpr double kPadding = 0.03;

Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.numJoints());
  for (int i = 0; i < model.numJoints(); ++i) {
    const JointLimits& l = model.joints()[i].limits;
    const double lo = std::isfinite(l.lower) ? l.lower : -M_PI, hi = std::isfinite(l.upper) ? l.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// The reference: every element of every link, no culling, in the element's own frame; primitives
// by their closed forms grown by the padding (MoveIt's padded bodies).
bool onArmBruteForce(const RobotModel& model, const KinematicsData& data, const SelfFilter& filter,
                     const Eigen::Vector3d& p_W) {
  std::size_t k = 0;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const CollisionElement& e : model.links()[l].collisions) {
      const SelfFilter::Body& body = filter.bodies()[k++];
      if (e.type == GeometryType::kMesh) {
        if (insideBody(body, linkPose(data, static_cast<int>(l)).inverse() * p_W)) return true;
        continue;
      }
      const Eigen::Vector3d p = (linkPose(data, static_cast<int>(l)) * e.X_link_geometry).inverse() * p_W;
      const Eigen::Vector3d& s = e.size;
      if (e.type == GeometryType::kSphere && p.norm() <= s.x() + kPadding) return true;
      if (e.type == GeometryType::kBox && (p.cwiseAbs() - 0.5 * s).maxCoeff() <= kPadding) return true;
      if (e.type == GeometryType::kCylinder && p.head<2>().norm() <= s.x() + kPadding &&
          std::abs(p.z()) <= 0.5 * s.y() + kPadding) {
        return true;
      }
    }
  }
  return false;
}

// Points around every element: its bounding points pushed out by random offsets from 0 to 3 paddings
// (inside, across and beyond the padded surface), in W at the link poses of `data`.
std::vector<Eigen::Vector3d> samplesAround(const RobotModel& model, const KinematicsData& data, std::mt19937& rng) {
  std::vector<Eigen::Vector3d> out;
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 3.0 * kPadding);
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    if (model.links()[l].collisions.empty()) continue;
    const std::vector<Eigen::Vector3d> bounds = linkBoundingPoints(model, static_cast<int>(l), 16);
    for (std::size_t k = 0; k < bounds.size(); k += std::max<std::size_t>(1, bounds.size() / 60)) {
      const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      out.push_back(linkPose(data, static_cast<int>(l)) * (bounds[k] + u(rng) * dir));
    }
  }
  return out;
}

RobotModel pandaModel() {
  ModelOptions options;
  options.tip_link = "panda_hand";
  return RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", options);
}

void checkAgainstBruteForce(const RobotModel& model) {
  SelfFilter filter(model, {kPadding});
  KinematicsData data(model);
  std::mt19937 rng(7);
  std::size_t in = 0, out = 0;
  for (int trial = 0; trial < 20; ++trial) {
    forwardKinematics(model, data, randomConfiguration(model, rng));
    const std::vector<Eigen::Vector3d> samples = samplesAround(model, data, rng);
    std::vector<Eigen::Vector3f> points;
    std::vector<char> expected;
    for (const Eigen::Vector3d& p : samples) {
      points.push_back(p.cast<float>());
      expected.push_back(onArmBruteForce(model, data, filter, points.back().cast<double>()));
    }
    // Through a sensor frame: the points given in C, X_WC placing them.
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.translation() = Eigen::Vector3d(1.0, -2.0, 0.5);
    std::vector<Eigen::Vector3f> in_C;
    for (const Eigen::Vector3f& p : points) in_C.push_back((X_WC.inverse() * p.cast<double>()).cast<float>());
    std::vector<Eigen::Vector3f> kept = in_C;
    const std::size_t removed = filter.apply(data, kept, X_WC);
    std::vector<Eigen::Vector3f> expected_kept;
    for (std::size_t k = 0; k < points.size(); ++k) {
      ASSERT_EQ(filter.contains(data, points[k].cast<double>()), static_cast<bool>(expected[k])) << points[k].transpose();
      if (!expected[k]) expected_kept.push_back(in_C[k]);
    }
    EXPECT_EQ(removed, points.size() - expected_kept.size());
    EXPECT_EQ(kept, expected_kept) << "the others kept, in their order";
    for (char e : expected) (e ? in : out)++;
  }
  EXPECT_GT(in, 100u);
  EXPECT_GT(out, 100u);
}

TEST(SelfFilter, Irk7PrimitivesAgreeWithBruteForce) {
  checkAgainstBruteForce(RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf"));
}

TEST(SelfFilter, PandaMeshesAgreeWithBruteForce) {
  IRK_REQUIRE_SHARED();
  checkAgainstBruteForce(pandaModel());
}

// A mesh's padded hull holds every point within the padding of the mesh (its vertices moved out by
// less than the padding in any direction), and lets go a point beyond the padding off a face.
TEST(SelfFilter, APaddedMeshHoldsItsPaddingAndNoMore) {
  IRK_REQUIRE_SHARED();
  const RobotModel model = pandaModel();
  SelfFilter filter(model, {kPadding});
  KinematicsData data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  int meshes = 0;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const CollisionElement& e : model.links()[l].collisions) {
      if (e.type != GeometryType::kMesh) continue;
      ++meshes;
      const Mesh& mesh = linkMesh(e.mesh_path, e.mesh_scale)->original();
      const Eigen::Isometry3d X = linkPose(data, static_cast<int>(l)) * e.X_link_geometry;
      for (std::size_t v = 0; v < mesh.vertices.size(); v += 97) {
        const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
        const Eigen::Vector3d p = X * mesh.vertices[v] + 0.999 * kPadding * dir;
        EXPECT_TRUE(filter.contains(data, p)) << model.links()[l].name << " vertex " << v;
      }
    }
  }
  EXPECT_GT(meshes, 5);
  // Off the largest face of the hand's hull, 1 mm short of and past the padding: removed, kept.
  const int hand = model.linkIndex("panda_hand");
  const ConvexHull hull = convexHull(linkBoundingPoints(model, hand));
  Eigen::Vector3d centroid, normal;
  double largest = 0.0;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() > largest) largest = n.norm(), centroid = (a + b + c) / 3.0, normal = n.normalized();
  }
  const Eigen::Isometry3d X_hand = linkPose(data, hand);
  EXPECT_TRUE(filter.contains(data, X_hand * (centroid + (kPadding - 1e-3) * normal)));
  EXPECT_FALSE(filter.contains(data, X_hand * (centroid + (kPadding + 1e-3) * normal)));
}

TEST(SelfFilter, APaddingOutsideTheRangeTableIsRefusedByName) {
  const RobotModel model = RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf");
  for (const double padding : {-0.01, 1.5, std::nan("")}) {
    try {
      SelfFilter filter(model, {padding});
      ADD_FAILURE() << padding;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("SelfFilterOptions.padding: expected a ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace irk::geometry
