#include "clearance_probe.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>

#include "irk/errors.hpp"

namespace irk::plant::detail {
namespace {

using Shape = std::shared_ptr<fcl::CollisionGeometry<double>>;

// A mesh geom's convex hull (MuJoCo collides a mesh as its hull): its vertices, in the geom's frame.
Shape meshShape(const mjModel* m, int mesh) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  const int first = m->mesh_vertadr[mesh];
  for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
    const float* p = m->mesh_vert + 3 * (first + v);
    vertices->emplace_back(p[0], p[1], p[2]);
  }
  auto faces = std::make_shared<std::vector<int>>();
  const int face0 = m->mesh_faceadr[mesh];
  for (int f = 0; f < m->mesh_facenum[mesh]; ++f) {
    faces->push_back(3);
    for (int k = 0; k < 3; ++k) faces->push_back(m->mesh_face[3 * (face0 + f) + k]);
  }
  return std::make_shared<fcl::Convexd>(vertices, m->mesh_facenum[mesh], faces);
}

Shape geomShape(const mjModel* m, int g) {
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      return std::make_shared<fcl::Sphered>(s[0]);
    case mjGEOM_CAPSULE:
      return std::make_shared<fcl::Capsuled>(s[0], 2 * s[1]);
    case mjGEOM_CYLINDER:
      return std::make_shared<fcl::Cylinderd>(s[0], 2 * s[1]);
    case mjGEOM_BOX:
      return std::make_shared<fcl::Boxd>(2 * s[0], 2 * s[1], 2 * s[2]);
    case mjGEOM_MESH:
      return m->geom_dataid[g] >= 0 ? meshShape(m, m->geom_dataid[g]) : nullptr;
    default:
      return nullptr;
  }
}

fcl::Transform3d geomPose(const mjData* d, int g) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
  return X;
}

}  // namespace

ClearanceProbe::ClearanceProbe() = default;
ClearanceProbe::~ClearanceProbe() = default;
ClearanceProbe::ClearanceProbe(ClearanceProbe&&) noexcept = default;
ClearanceProbe& ClearanceProbe::operator=(ClearanceProbe&&) noexcept = default;

void ClearanceProbe::bind(const mjModel* m, const std::vector<char>& is_arm_geom, double reach) {
  data_.reset(mj_makeData(m));
  if (!data_) throw InputError("the MuJoCo model irk built: MuJoCo could not allocate its data");
  reach_ = reach;
  is_arm_ = is_arm_geom;
  shapes_.clear();
  arm_geoms_.clear();
  for (int g = 0; g < m->ngeom; ++g) {
    shapes_.push_back(geomShape(m, g));
    if (is_arm_[static_cast<std::size_t>(g)]) arm_geoms_.push_back(g);
  }
}

double ClearanceProbe::pairDistance(int g1, int g2) const {
  const Shape& a = shapes_[static_cast<std::size_t>(g1)];
  const Shape& b = shapes_[static_cast<std::size_t>(g2)];
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd result;
  return fcl::distance(a.get(), geomPose(data_.get(), g1), b.get(), geomPose(data_.get(), g2), request, result);
}

double ClearanceProbe::measure(mjModel* m, const mjData* d) {
  mjData* p = data_.get();
  std::copy(d->qpos, d->qpos + m->nq, p->qpos);
  std::copy(d->mocap_pos, d->mocap_pos + 3 * m->nmocap, p->mocap_pos);
  std::copy(d->mocap_quat, d->mocap_quat + 4 * m->nmocap, p->mocap_quat);
  for (int g : arm_geoms_) m->geom_margin[g] = reach_;
  p->warning[mjWARN_CONTACTFULL].number = 0;
  mj_kinematics(m, p);
  mj_collision(m, p);
  incomplete_ = p->warning[mjWARN_CONTACTFULL].number > 0;
  for (int g : arm_geoms_) m->geom_margin[g] = 0.0;
  double best = std::numeric_limits<double>::infinity();
  int last1 = -1, last2 = -1;
  for (int c = 0; c < p->ncon; ++c) {
    const int g1 = p->contact[c].geom1, g2 = p->contact[c].geom2;
    if (is_arm_[static_cast<std::size_t>(g1)] == is_arm_[static_cast<std::size_t>(g2)]) continue;
    if (g1 == last1 && g2 == last2) continue;  // a pair's contacts come together: measure it once
    last1 = g1;
    last2 = g2;
    const bool exact = shapes_[static_cast<std::size_t>(g1)] && shapes_[static_cast<std::size_t>(g2)];
    // Overlap is the physics' to report (its contacts, without margin): here a distance is ≥ 0.
    const double distance = std::max(0.0, exact ? pairDistance(g1, g2) : p->contact[c].dist);
    if (distance <= reach_) best = std::min(best, distance);
  }
  return best;
}

}  // namespace irk::plant::detail
