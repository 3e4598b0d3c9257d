// `irk bench --growth`: how the step's cost grows with the number of joints (generated serial
// chains, 6-D task, beside KDL's pinv on the same chains) and with the number of obstacle rows
// (irk7), each curve with its fitted exponent; a table, JSON and two PNG charts.

#include <nlohmann/json.hpp>

#include <cmath>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <fstream>
#include <optional>
#include <sstream>

#include "bench.hpp"
#include "irk/controller.hpp"
#include "irk/errors.hpp"
#include "irk/kinematics.hpp"
#include "irk/otmm.hpp"
#include "irk/qp.hpp"
#include "irk/scenario/chart.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/text.hpp"
#include "kdl_chain.hpp"
#include "scenes.hpp"

namespace irk::apps {

namespace {

// A spatial serial chain of n revolute joints, axes alternating z and y, 12 cm apart, each link a
// cylinder: the shape of a real arm, as long as asked for.
std::string serialChainUrdf(int n) {
  std::ostringstream u;
  u << "<robot name=\"chain" << n << "\">\n<link name=\"link0\"/>\n";
  for (int i = 1; i <= n; ++i) {
    u << "<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"link" << i - 1 << "\"/><child link=\"link" << i
      << "\"/><origin xyz=\"0 0 " << (i == 1 ? 0.05 : 0.12) << "\"/><axis xyz=\"" << (i % 2 ? "0 0 1" : "0 1 0")
      << "\"/><limit lower=\"-2.9\" upper=\"2.9\" velocity=\"2\" effort=\"10\"/></joint>\n"
      << "<link name=\"link" << i << "\"><collision><origin xyz=\"0 0 0.06\"/><geometry><cylinder radius=\"0.04\" "
      << "length=\"0.12\"/></geometry></collision></link>\n";
  }
  u << "<joint name=\"tool\" type=\"fixed\"><parent link=\"link" << n << "\"/><child link=\"tip\"/>"
    << "<origin xyz=\"0 0 0.12\"/></joint>\n<link name=\"tip\"/>\n</robot>\n";
  return u.str();
}

// The least-squares slope of log(time) against log(size): the cost grows as size^slope.
double exponent(const std::vector<double>& size, const std::vector<double>& time) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(size.size());
  for (std::size_t k = 0; k < size.size(); ++k) {
    const double x = std::log(size[k]), y = std::log(time[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Where a step's time goes: the step, and alone its hard-rung QP (warm-started), OTMM on the 6 x m
// task Jacobian, and FK with the tip Jacobian (ns, medians).
struct StepCost {
  double step = 0, qp = 0, otmm = 0, kinematics = 0;
  int rows = 0;
  std::string rung;
};

// The costs of the step of `model` at q with `witnesses`, after 50 steps to settle.
StepCost stepCost(const RobotModel& model, const Eigen::VectorXd& q, const std::vector<Witness>& witnesses, double seconds) {
  ControllerOptions co = benchControllerOptions();
  co.vpcm.max_rows = 64;  // every witness of the rows curve a row
  Controller controller(model, co);
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  TaskReference ref;
  ref.pose = linkPose(data, model.tipLink());
  ref.twist = benchTwist();
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(model.numJoints());
  for (int k = 0; k < 50; ++k) qdot = controller.step(q, qdot, ref, witnesses).qdot;
  StepCost cost;
  const StepResult& last = controller.step(q, qdot, ref, witnesses);
  cost.rows = last.obstacle_rows;
  cost.rung = to_string(last.rung);
  cost.step = medianNs([&] { qdot = controller.step(q, qdot, ref, witnesses).qdot; }, seconds);
  const QpProblem problem = controller.hardProblem();
  QpSolver solver(problem.dimensions(), co.qp);
  solver.solve(problem, false);
  cost.qp = medianNs([&] { solver.solve(problem, true); }, seconds);
  Eigen::MatrixXd J(6, model.numJoints());
  cost.kinematics = medianNs([&] {
    forwardKinematics(model, data, q);
    frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
  }, seconds);
  Otmm otmm;
  const bool angular[6] = {false, false, false, true, true, true};
  Eigen::VectorXd xr(6);
  const Eigen::VectorXd xd = ref.twist;
  cost.otmm = medianNs([&] { otmm.modify(co.otmm, J, angular, xd, xr); }, seconds);
  return cost;
}

// `count` witnesses within reach of irk7's links, in directions spread over the sphere.
std::vector<Witness> syntheticWitnesses(const RobotModel& model, const Eigen::VectorXd& q, int count) {
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  std::vector<Witness> out;
  for (int k = 0; k < count; ++k) {
    Witness w;
    w.link = 1 + k % (static_cast<int>(model.links().size()) - 2);
    const double z = 1.0 - 2.0 * (k + 0.5) / count, r = std::sqrt(1.0 - z * z), phi = 2.399963 * k;  // golden angle
    w.normal_W = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
    w.p_link_W = linkPose(data, w.link).translation();
    w.distance = 0.12 + 0.001 * k;
    w.p_obstacle_W = w.p_link_W - w.distance * w.normal_W;
    w.pair_id = k + 1;
    out.push_back(w);
  }
  return out;
}

Image growthChart(const std::string& title, const std::string& xlabel, const std::vector<double>& x,
                  const std::vector<std::pair<std::string, std::vector<double>>>& curves, const std::string& note) {
  Chart chart;
  chart.title = title;
  chart.xlabel = xlabel;
  chart.width = 900;
  chart.panel_height = 300;
  Panel panel;
  panel.ylabel = "time per call (us)";
  panel.note = note;
  const Rgb colors[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}};
  for (std::size_t k = 0; k < curves.size(); ++k) {
    Series s;
    s.label = curves[k].first;
    s.color = curves[k].first.find("QP") != std::string::npos ? colors[2] : colors[k % 2];
    s.x = x;
    for (double ns : curves[k].second) s.y.push_back(ns / 1000.0);
    panel.series.push_back(std::move(s));
  }
  panel.ymin = 0.0;
  double top = 0.0;
  for (const auto& c : curves) for (double ns : c.second) top = std::max(top, ns / 1000.0);
  panel.ymax = top * 1.1;
  chart.panels.push_back(std::move(panel));
  return renderChart(chart);
}

}  // namespace

void runGrowth(const BenchArgs& args, std::ostream& out) {
  checkBenchSeconds(args);
  std::optional<OutputFolder> folder;
  if (!args.output.empty()) folder.emplace(args.output, "bench", args.force, std::vector<std::string>{}, 1u << 20);

  // Against the number of joints.
  const std::vector<int> joints{6, 12, 18, 24, 30};
  std::vector<double> n_joints, irk_ns, kdl_ns;
  std::vector<StepCost> joint_costs;
  for (int n : joints) {
    const std::string urdf = serialChainUrdf(n);
    ModelOptions mo;
    for (int i = 1; i <= n; ++i) mo.acceleration_limits["j" + std::to_string(i)] = 10.0;
    const RobotModel model = RobotModel::fromUrdfString(urdf, mo, "chain" + std::to_string(n));
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = (i % 2 ? -0.5 : 0.4) * std::pow(0.9, i / 2);
    n_joints.push_back(n);
    joint_costs.push_back(stepCost(model, q, {}, args.seconds));
    irk_ns.push_back(joint_costs.back().step);
    const KDL::Chain chain = reference::kdlChainFromUrdfString(urdf, "link0", "tip");
    KDL::ChainIkSolverVel_pinv pinv(chain);
    KDL::JntArray kq(static_cast<unsigned>(n)), kqdot(static_cast<unsigned>(n));
    kq.data = q;
    const Vector6d v = benchTwist();
    const KDL::Twist twist(KDL::Vector(v[0], v[1], v[2]), KDL::Vector(v[3], v[4], v[5]));
    kdl_ns.push_back(medianNs([&] { pinv.CartToJnt(kq, twist, kqdot); }, args.seconds));
  }

  // Against the number of obstacle rows, on irk7.
  const RobotModel irk7 = benchIrk7(args);
  const Eigen::VectorXd q7 = reference::irk7SampleQ();
  const std::vector<int> counts{0, 8, 16, 32, 64};
  std::vector<double> n_rows, rows_ns;
  std::vector<int> rows_built;
  std::vector<StepCost> row_costs;
  for (int count : counts) {
    row_costs.push_back(stepCost(irk7, q7, syntheticWitnesses(irk7, q7, count), args.seconds));
    rows_ns.push_back(row_costs.back().step);
    rows_built.push_back(row_costs.back().rows);
    n_rows.push_back(count);
  }
  const double e_irk = exponent(n_joints, irk_ns), e_kdl = exponent(n_joints, kdl_ns);
  // At the large end (18..30 joints), where the fixed costs matter less.
  const std::vector<double> big(n_joints.begin() + 2, n_joints.end()), big_irk(irk_ns.begin() + 2, irk_ns.end()),
      big_kdl(kdl_ns.begin() + 2, kdl_ns.end());
  const double e_irk_big = exponent(big, big_irk), e_kdl_big = exponent(big, big_kdl);
  auto costsJson = [](const std::vector<StepCost>& costs) {
    nlohmann::json c = nlohmann::json::array();
    for (const StepCost& k : costs) {
      c.push_back({{"step_ns", k.step}, {"qp_alone_ns", k.qp}, {"otmm_ns", k.otmm}, {"kinematics_ns", k.kinematics},
                   {"rows", k.rows}, {"rung", k.rung}});
    }
    return c;
  };
  const std::vector<double> fit_rows(n_rows.begin() + 1, n_rows.end()), fit_ns(rows_ns.begin() + 1, rows_ns.end());
  const double e_rows = exponent(fit_rows, fit_ns);

  nlohmann::json j;
  j["joints"] = {{"joints", joints}, {"irk_step_ns", irk_ns}, {"kdl_pinv_ns", kdl_ns},
                 {"exponent_irk", e_irk}, {"exponent_kdl_pinv", e_kdl}, {"exponent_irk_18_to_30", e_irk_big},
                 {"exponent_kdl_pinv_18_to_30", e_kdl_big}, {"costs", costsJson(joint_costs)}};
  j["obstacle_rows"] = {{"witnesses", counts}, {"rows", rows_built}, {"irk_step_ns", rows_ns}, {"exponent_8_to_64", e_rows},
                        {"costs", costsJson(row_costs)}};
  j["seconds_per_batch"] = args.seconds;

  std::ostringstream t;
  t << "irk bench --growth: medians of 7 batches\n\n";
  t << "  joints   irk step (us)   KDL pinv (us)   irk / KDL   alone (us): QP      OTMM   FK+J   rung\n";
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const StepCost& c = joint_costs[k];
    t << "  " << fixed(joints[k], 0, 6) << fixed(irk_ns[k] / 1000, 3, 16) << fixed(kdl_ns[k] / 1000, 3, 16)
      << fixed(irk_ns[k] / kdl_ns[k], 2, 12) << fixed(c.qp / 1000, 3, 18) << fixed(c.otmm / 1000, 3, 8)
      << fixed(c.kinematics / 1000, 3, 8) << "   " << c.rung << "\n";
  }
  t << "  exponent (time ~ joints^exponent): irk " << fixed(e_irk, 2) << ", KDL pinv " << fixed(e_kdl, 2)
    << "; over 18..30 joints: irk " << fixed(e_irk_big, 2) << ", KDL pinv " << fixed(e_kdl_big, 2) << "\n\n";
  t << "  irk7 rows   irk step (us)   alone (us): QP   rung\n";
  for (std::size_t k = 0; k < counts.size(); ++k) {
    t << "  " << fixed(rows_built[k], 0, 9) << fixed(rows_ns[k] / 1000, 3, 16) << fixed(row_costs[k].qp / 1000, 3, 17)
      << "   " << row_costs[k].rung << "\n";
  }
  t << "  exponent over 8..64 rows: " << fixed(e_rows, 2) << "\n";

  if (folder) {
    auto qpOf = [](const std::vector<StepCost>& costs) {
      std::vector<double> qp;
      for (const StepCost& c : costs) qp.push_back(c.qp);
      return qp;
    };
    const std::filesystem::path& partial = folder->partial();
    std::ofstream json_file(partial / "growth.json");
    json_file << j.dump(2) << "\n";
    json_file.flush();
    if (!json_file) throw std::runtime_error((partial / "growth.json").string() + ": cannot write (disk full?)");
    growthChart("irk bench --growth: the step against the number of joints (serial chains, 6-D task)", "joints",
                n_joints, {{"irk step", irk_ns}, {"KDL ChainIkSolverVel_pinv", kdl_ns}, {"irk's hard-rung QP alone", qpOf(joint_costs)}},
                "exponent: irk " + fixed(e_irk, 2) + ", KDL " + fixed(e_kdl, 2))
        .writePng((partial / "growth_joints.png").string());
    std::vector<double> x_rows(rows_built.begin(), rows_built.end());
    growthChart("irk bench --growth: the step against the number of obstacle rows (irk7)", "obstacle rows", x_rows,
                {{"irk step", rows_ns}, {"irk's hard-rung QP alone", qpOf(row_costs)}}, "exponent over 8..64 rows: " + fixed(e_rows, 2))
        .writePng((partial / "growth_rows.png").string());
    folder->commit();
    t << "\nwrote " << folder->target().string() << " (growth.json, growth_joints.png, growth_rows.png)\n";
  }
  out << (args.json ? j.dump(2) + "\n" : t.str());
}

}  // namespace irk::apps
