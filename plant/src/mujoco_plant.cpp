#include "irk/plant/mujoco_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "irk/errors.hpp"
#include "irk/plant/mjcf.hpp"
#include "clearance_probe.hpp"
#include "mujoco_scene.hpp"

namespace irk::plant {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A delay line of `delay` cycles in fixed memory: push the newest, read the one `delay` ago.
class Delay {
 public:
  void reset(int delay, const Eigen::VectorXd& initial) {
    slots_.assign(static_cast<std::size_t>(delay) + 1, initial);
    next_ = 0;
  }
  // Stores `v` and returns the value pushed `delay` cycles before it (`initial` until then).
  const Eigen::VectorXd& push(const Eigen::Ref<const Eigen::VectorXd>& v) {
    slots_[next_] = v;
    next_ = (next_ + 1) % slots_.size();
    return slots_[next_];
  }

 private:
  std::vector<Eigen::VectorXd> slots_;
  std::size_t next_ = 0;
};

}  // namespace

struct MujocoPlant::Impl {
  const RobotModel& model;
  std::vector<geometry::Obstacle> obstacles;
  MujocoPlantOptions options;
  MujocoScene scene;
  detail::ClearanceProbe clearance_probe;
  std::vector<int> qpos_adr, dof_adr, mocap_of_obstacle, chain_of_body;
  std::vector<std::pair<int, int>> excluded;  ///< Body pairs touching at a start (excludeTouchingAtStart).
  std::vector<char> is_arm_geom;
  Eigen::VectorXd effort;
  int m = 0, substeps = 1;
  double dt = 0.0;
  // The state of a run.
  Delay command_delay, measurement_delay, velocity_delay;
  Eigen::VectorXd q_cmd_integrated, q_ref, qdot_ref, qdot_ref_prev, q_meas, q_meas_prev, qdot_meas;
  Eigen::VectorXd physics_q, physics_qdot, scratch_nv, accel, tau_prev;
  bool tau_prev_valid = false;
  std::mt19937_64 rng;
  std::normal_distribution<double> noise{0.0, 1.0};
  PhysicsMetrics metrics;
  double tracking_sq = 0.0;
  int contacts_now = 0;
  double clearance_now = kInf;

  Impl(const RobotModel& model_in, const std::vector<geometry::Obstacle>& obstacles_in, const MujocoPlantOptions& o)
      : model(model_in), obstacles(obstacles_in), options(o), scene(compile({})) {
    m = model.numJoints();
    effort.resize(m);
    for (int i = 0; i < m; ++i) effort[i] = model.joints()[static_cast<std::size_t>(i)].limits.effort;
    bind();
  }

  MujocoScene compile(const std::vector<std::pair<int, int>>& excluded) const {
    options.validate();
    MjcfOptions mo;
    mo.timestep = options.timestep;
    mo.excluded_bodies = excluded;
    mo.self_collision = options.self_collision;
    const Mjcf mjcf = buildMjcf(model, obstacles, mo);
    return MujocoScene::fromXml(mjcf.xml, mjcf.files);
  }

  // The addresses of the joints, the obstacles' mocap bodies and the arm's geoms in the compiled model.
  void bind() {
    const mjModel* mm = scene.model.get();
    qpos_adr.clear();
    dof_adr.clear();
    chain_of_body.assign(static_cast<std::size_t>(mm->nbody), -1);
    for (int i = 0; i < m; ++i) {
      const int j = mj_name2id(mm, mjOBJ_JOINT, mjcfJointName(model, i).c_str());
      qpos_adr.push_back(mm->jnt_qposadr[j]);
      dof_adr.push_back(mm->jnt_dofadr[j]);
      chain_of_body[static_cast<std::size_t>(mm->jnt_bodyid[j])] = i;
    }
    mocap_of_obstacle.clear();
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const int b = obstacles[k].motion.isStatic() ? -1 : mj_name2id(mm, mjOBJ_BODY, mjcfObstacleBodyName(k).c_str());
      mocap_of_obstacle.push_back(b < 0 ? -1 : mm->body_mocapid[b]);
    }
    is_arm_geom.clear();
    for (int g = 0; g < mm->ngeom; ++g) is_arm_geom.push_back(mm->geom_contype[g] == 1 ? 1 : 0);
    clearance_probe.bind(mm, is_arm_geom, options.clearance_reach);
    scratch_nv.resize(mm->nv);
    accel.resize(mm->nv);
  }

  // Pairs of links that penetrate each other at q0 (the start: they are meant to touch) are left out
  // of the collisions, as MoveIt's allowed-collision matrix does; the model is compiled again when
  // the start brings new ones. True when it was.
  bool excludeTouchingAtStart() {
    const mjData* d = scene.data.get();
    const mjModel* mm = scene.model.get();
    std::vector<std::pair<int, int>> more = excluded;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& k = d->contact[c];
      if (!is_arm_geom[static_cast<std::size_t>(k.geom1)] || !is_arm_geom[static_cast<std::size_t>(k.geom2)] || k.dist >= 0)
        continue;
      const int a = chain_of_body[static_cast<std::size_t>(mm->geom_bodyid[k.geom1])];
      const int b = chain_of_body[static_cast<std::size_t>(mm->geom_bodyid[k.geom2])];
      const std::pair<int, int> pair(std::min(a, b), std::max(a, b));
      if (std::find(more.begin(), more.end(), pair) == more.end()) more.push_back(pair);
    }
    if (more.size() == excluded.size()) return false;
    excluded = std::move(more);
    scene = compile(excluded);
    bind();
    return true;
  }

  void placeObstacles(double t) {
    mjData* d = scene.data.get();
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const int id = mocap_of_obstacle[k];
      if (id < 0) continue;
      const Eigen::Isometry3d X = obstacles[k].motion.pose(t);
      const Eigen::Quaterniond q(X.linear());
      for (int a = 0; a < 3; ++a) d->mocap_pos[3 * id + a] = X.translation()[a];
      d->mocap_quat[4 * id] = q.w();
      d->mocap_quat[4 * id + 1] = q.x();
      d->mocap_quat[4 * id + 2] = q.y();
      d->mocap_quat[4 * id + 3] = q.z();
    }
  }

  void readPhysics() {
    const mjData* d = scene.data.get();
    for (int i = 0; i < m; ++i) {
      physics_q[i] = d->qpos[qpos_adr[static_cast<std::size_t>(i)]];
      physics_qdot[i] = d->qvel[dof_adr[static_cast<std::size_t>(i)]];
    }
  }

  void reset(const Eigen::VectorXd& q0, double dt_in) {
    checkSize(q0.size(), m, "MujocoPlant: q0");
    requirePositive(dt_in, "MujocoPlant: dt");
    const double n = std::round(dt_in / options.timestep);
    if (n < 1 || std::abs(n * options.timestep - dt_in) > 1e-9 * dt_in)
      throw InputError("plant.timestep " + formatNumber(options.timestep) + " s does not divide the control dt " +
                       formatNumber(dt_in) + " s into whole physics steps");
    substeps = static_cast<int>(n);
    dt = dt_in;
    do {
      const mjModel* mm = scene.model.get();
      mjData* d = scene.data.get();
      mj_resetData(mm, d);
      for (int i = 0; i < m; ++i) d->qpos[qpos_adr[static_cast<std::size_t>(i)]] = q0[i];
      placeObstacles(0.0);
      mj_forward(mm, d);
    } while (excludeTouchingAtStart());
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m);
    q_cmd_integrated = q_ref = q0;
    qdot_ref = qdot_ref_prev = qdot_meas = zero;
    physics_q = q_meas = q_meas_prev = q0;
    physics_qdot = zero;
    command_delay.reset(options.command_latency, zero);
    measurement_delay.reset(options.measurement_latency, q0);
    velocity_delay.reset(options.measurement_latency, zero);
    rng.seed(options.seed);
    noise.reset();
    metrics = PhysicsMetrics();
    metrics.min_clearance = kInf;
    tracking_sq = 0.0;
    tau_prev = zero;
    tau_prev_valid = false;
    contacts_now = 0;
    clearance_now = kInf;
  }

  // The joint torques of the actuation now (after mj_step1), clipped to the effort; true if clipped.
  bool actuate() {
    const mjModel* mm = scene.model.get();
    mjData* d = scene.data.get();
    const double kp = options.kp, kv = options.kv;
    accel.setZero();
    for (int i = 0; i < m; ++i) {
      const double v_err = qdot_ref[i] - physics_qdot[i];
      const double q_err = q_ref[i] - physics_q[i];
      double a = 0.0;
      switch (options.actuation) {
        case Actuation::kVelocity: a = options.velocity_gain * v_err; break;
        case Actuation::kPosition: a = kp * q_err + kv * v_err; break;
        case Actuation::kTorque: a = (qdot_ref[i] - qdot_ref_prev[i]) / dt + kp * q_err + kv * v_err; break;
      }
      accel[dof_adr[static_cast<std::size_t>(i)]] = a;
    }
    if (options.actuation == Actuation::kTorque) {
      for (int v = 0; v < mm->nv; ++v) d->qacc[v] = accel[v];
      mj_inverse(mm, d);
      for (int v = 0; v < mm->nv; ++v) scratch_nv[v] = d->qfrc_inverse[v];
    } else {
      mj_mulM(mm, d, scratch_nv.data(), accel.data());
      for (int v = 0; v < mm->nv; ++v) scratch_nv[v] += d->qfrc_bias[v];
    }
    bool clipped = false;
    for (int v = 0; v < mm->nv; ++v) d->qfrc_applied[v] = 0.0;
    for (int i = 0; i < m; ++i) {
      const int v = dof_adr[static_cast<std::size_t>(i)];
      const double tau = std::clamp(scratch_nv[v], -effort[i], effort[i]);
      clipped = clipped || tau != scratch_nv[v];
      d->qfrc_applied[v] = tau;
    }
    return clipped;
  }

  // The steepest torque rise of this physics step against what a drive takes (kTorqueRiseTime).
  double torqueRateRatio() {
    const mjData* d = scene.data.get();
    double worst = 0.0;
    for (int i = 0; i < m; ++i) {
      const double tau = d->qfrc_applied[dof_adr[static_cast<std::size_t>(i)]];
      if (tau_prev_valid && effort[i] > 0 && std::isfinite(effort[i]))
        worst = std::max(worst, std::abs(tau - tau_prev[i]) / options.timestep / (effort[i] / kTorqueRiseTime));
      tau_prev[i] = tau;
    }
    tau_prev_valid = true;
    return worst;
  }

  struct ContactScan {
    int penetrating = 0;
    bool self = false;
  };

  ContactScan scanContacts() {
    const mjData* d = scene.data.get();
    ContactScan scan;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& k = d->contact[c];
      const bool a = is_arm_geom[static_cast<std::size_t>(k.geom1)], b = is_arm_geom[static_cast<std::size_t>(k.geom2)];
      if (a && b) {
        scan.self = scan.self || k.dist < 0;
        continue;
      }
      if (k.dist < 0) {
        clearance_now = std::min(clearance_now, k.dist);
        ++scan.penetrating;
        metrics.max_penetration = std::max(metrics.max_penetration, -k.dist);
      }
    }
    return scan;
  }

  void apply(const Eigen::Ref<const Eigen::VectorXd>& command, double t) {
    checkSize(command.size(), m, "MujocoPlant: the command");
    if (!command.allFinite()) throw InputError("MujocoPlant: the command is not finite");
    q_cmd_integrated += command * dt;
    qdot_ref_prev = qdot_ref;
    qdot_ref = command_delay.push(command);
    q_ref += qdot_ref * dt;
    const mjModel* mm = scene.model.get();
    mjData* d = scene.data.get();
    bool clipped = false, self = false;
    int penetrating = 0;
    double torque_rate = 0.0;
    clearance_now = kInf;
    for (int s = 0; s < substeps; ++s) {
      placeObstacles(t + static_cast<double>(s + 1) * options.timestep);
      mj_step1(mm, d);
      readPhysics();
      const ContactScan scan = scanContacts();
      penetrating = std::max(penetrating, scan.penetrating);
      self = self || scan.self;
      clipped = actuate() || clipped;
      torque_rate = std::max(torque_rate, torqueRateRatio());
      mj_step2(mm, d);
    }
    readPhysics();
    // Without an overlap in the cycle, the clearance is the distance of the nearest pair now.
    if (!(clearance_now < 0)) {
      clearance_now = clearance_probe.measure(scene.model.get(), d);
      if (clearance_probe.incomplete()) ++metrics.clearance_incomplete_steps;
    }
    account(penetrating, self, clipped, torque_rate);
    measure();
  }

  void account(int penetrating, bool self, bool clipped, double torque_rate) {
    metrics.max_torque_rate_ratio = std::max(metrics.max_torque_rate_ratio, torque_rate);
    if (torque_rate > 1.0) ++metrics.torque_spike_steps;
    if (penetrating > 0) ++metrics.contact_steps;
    if (penetrating > contacts_now) metrics.contacts += penetrating - contacts_now;
    contacts_now = penetrating;
    metrics.min_clearance = std::min(metrics.min_clearance, clearance_now);
    if (self) ++metrics.self_contact_steps;
    if (clipped) ++metrics.torque_saturation_steps;
    const double e = (q_cmd_integrated - physics_q).cwiseAbs().maxCoeff();
    tracking_sq += e * e;
    metrics.tracking_error_max = std::max(metrics.tracking_error_max, e);
    ++metrics.steps;
  }

  void measure() {
    q_meas_prev = q_meas;
    q_meas = measurement_delay.push(physics_q);
    if (options.encoder_noise > 0)
      for (int i = 0; i < m; ++i) q_meas[i] += options.encoder_noise * noise(rng);
    // The physics' q̇ as late as its q (a difference of the late q is late already).
    const Eigen::VectorXd& qdot_late = velocity_delay.push(physics_qdot);
    if (options.finite_difference_velocity) {
      qdot_meas = (q_meas - q_meas_prev) / dt;
    } else {
      qdot_meas = qdot_late;
    }
  }
};

MujocoPlant::MujocoPlant(const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles,
                         const MujocoPlantOptions& options)
    : impl_(std::make_unique<Impl>(model, obstacles, options)) {}
MujocoPlant::~MujocoPlant() = default;

void MujocoPlant::reset(const Eigen::VectorXd& q0, double dt) { impl_->reset(q0, dt); }
const MujocoScene& MujocoPlant::scene() const { return impl_->scene; }
void MujocoPlant::apply(const Eigen::Ref<const Eigen::VectorXd>& qdot_command, double t) {
  impl_->apply(qdot_command, t);
}
const Eigen::VectorXd& MujocoPlant::q() const { return impl_->q_meas; }
const Eigen::VectorXd& MujocoPlant::qdot() const { return impl_->qdot_meas; }
Eigen::VectorXd MujocoPlant::physicsQ() const { return impl_->physics_q; }
Eigen::VectorXd MujocoPlant::physicsQdot() const { return impl_->physics_qdot; }
int MujocoPlant::contactsNow() const { return impl_->contacts_now; }
double MujocoPlant::clearanceNow() const { return impl_->clearance_now; }
const MujocoPlantOptions& MujocoPlant::options() const { return impl_->options; }
int MujocoPlant::substeps() const { return impl_->substeps; }

PhysicsMetrics MujocoPlant::metrics() const {
  PhysicsMetrics out = impl_->metrics;
  if (out.steps > 0) out.tracking_error_rms = std::sqrt(impl_->tracking_sq / static_cast<double>(out.steps));
  return out;
}

}  // namespace irk::plant
