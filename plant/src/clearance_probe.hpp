#pragma once
// (Private to irk::plant.) The arm–obstacle clearance of a physics state, measured apart from the
// physics: MuJoCo 2.2's colliders, given a geom margin, report near pairs with wrong distances (its
// box–box collider halves them; its convex (MPR) one, for cylinders and meshes, is centimetres off
// and reports pairs centimetres apart as penetrating), and with a margin in the physics those
// phantom penetrations push the arm. So the physics runs with no margin, and this probe finds the
// near pairs in a second mjData with the arm's margins set to the reach, then measures each with
// FCL's exact distance of the two geoms' shapes.

#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "mujoco_scene.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace irk::plant::detail {

class ClearanceProbe {
 public:
  ClearanceProbe();
  ~ClearanceProbe();
  ClearanceProbe(ClearanceProbe&&) noexcept;
  ClearanceProbe& operator=(ClearanceProbe&&) noexcept;

  /// For the compiled model `m` (its own data and the geoms' shapes); `is_arm_geom` per geom.
  void bind(const mjModel* m, const std::vector<char>& is_arm_geom, double reach);
  /// The least distance (m, ≥ 0) between an arm geom and an obstacle geom at `d`'s positions (qpos
  /// and the mocap poses), +inf when no pair is within the reach. `m`'s arm margins are set for the
  /// query and put back. Allocates nothing after the first call.
  double measure(mjModel* m, const mjData* d);
  /// Whether the last query filled MuJoCo's contact buffer (kMjcfContactCapacity): pairs beyond it
  /// were not measured, and the clearance may be less than it read.
  bool incomplete() const { return incomplete_; }

 private:
  double pairDistance(int g1, int g2) const;

  std::unique_ptr<mjData, MujocoScene::DataDeleter> data_;
  std::vector<std::shared_ptr<fcl::CollisionGeometry<double>>> shapes_;  ///< Per geom; null: no exact shape.
  std::vector<int> arm_geoms_;
  std::vector<char> is_arm_;
  double reach_ = 0.0;
  bool incomplete_ = false;
};

}  // namespace irk::plant::detail
