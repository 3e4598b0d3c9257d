#include "irk/scenario/figures.hpp"

#include <sstream>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "irk/scenario/chart.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"

namespace irk {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMaxPoints = 2400;  // per series, after min/max decimation
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Rgb kLimit{150, 150, 150};

using Column = std::function<double(const LogRow&)>;

Series series(const SimulationResult& r, std::size_t k, const Column& value) {
  Series s;
  s.label = r.method;
  s.color = methodColour(k);
  methodPattern(k, s);
  s.x.reserve(r.log.size()), s.y.reserve(r.log.size());
  for (const LogRow& row : r.log) {
    s.x.push_back(row.t);
    const double v = value(row);
    s.y.push_back(std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN());
  }
  decimate(s.x, s.y, kMaxPoints);
  return s;
}

// A horizontal reference line across the run (limits, d_S), dashed and unlabelled.
Series level(const std::vector<SimulationResult>& results, double y, Rgb colour) {
  Series s;
  s.color = colour;
  s.dashed = true;
  s.width = 1.2;
  double t0 = kInf, t1 = -kInf;
  for (const SimulationResult& r : results) {
    if (!r.log.empty()) t0 = std::min(t0, r.log.front().t), t1 = std::max(t1, r.log.back().t);
  }
  if (t0 <= t1) s.x = {t0, t1}, s.y = {y, y};
  return s;
}

// "identical: a = b, c = d" for the methods whose curves in this panel coincide (each is drawn,
// dashed over the other, and the note says so); empty when none do.
std::string identicalNote(const std::vector<Series>& curves) {
  std::string note;
  std::vector<bool> listed(curves.size(), false);
  for (std::size_t a = 0; a < curves.size(); ++a) {
    if (listed[a]) continue;
    std::string group = curves[a].label;
    for (std::size_t b = a + 1; b < curves.size(); ++b) {
      const Series &x = curves[a], &y = curves[b];
      bool same = x.x == y.x && x.y.size() == y.y.size() && !x.y.empty();
      for (std::size_t i = 0; same && i < x.y.size(); ++i) {
        const double u = x.y[i], v = y.y[i];
        same = (std::isnan(u) && std::isnan(v)) || std::abs(u - v) <= 1e-9 * (1.0 + std::abs(u));
      }
      if (same) {
        group += " = " + y.label;
        listed[b] = true;
      }
    }
    if (group != curves[a].label) note += (note.empty() ? "identical: " : ", ") + group;
  }
  return note;
}

Panel panelOf(const std::vector<SimulationResult>& results, std::string ylabel, const Column& value) {
  Panel p;
  p.ylabel = std::move(ylabel);
  for (std::size_t k = 0; k < results.size(); ++k) p.series.push_back(series(results[k], k, value));
  p.note = identicalNote(p.series);
  return p;
}

// Writes `image` as STEM.png and / or STEM.svg, as `formats` asks.
void saveImage(const Image& image, const fs::path& folder, const std::string& stem, const FigureFormats& formats,
               std::vector<std::string>& written) {
  if (formats.png) {
    image.writePng((folder / (stem + ".png")).string());
    written.push_back(stem + ".png");
  }
  if (formats.svg) {
    image.writeSvg((folder / (stem + ".svg")).string());
    written.push_back(stem + ".svg");
  }
}

// ---- the stroboscopic drawing of a planar arm ----

struct View {  // world x-y to pixels, equal scale both ways
  double x0, y0, scale;
  int px0, py1;
  double X(double x) const { return px0 + (x - x0) * scale; }
  double Y(double y) const { return py1 - (y - y0) * scale; }
};

void drawObstacle(Image& image, const View& v, const geometry::Obstacle& o, double t, Rgb c,
                  const std::vector<Eigen::Vector3d>& cloud_centres) {
  const Eigen::Isometry3d X_WO = o.motion.pose(t);
  auto P = [&](const Eigen::Vector3d& p_O, double& x, double& y) {
    const Eigen::Vector3d p = X_WO * p_O;
    x = v.X(p.x()), y = v.Y(p.y());
  };
  auto triangle = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& d) {
    double ax, ay, bx, by, dx, dy;
    P(a, ax, ay), P(b, bx, by), P(d, dx, dy);
    image.fillTriangle(ax, ay, bx, by, dx, dy, c, 1.0);
  };
  double x, y;
  switch (o.shape) {
    case geometry::ObstacleShape::kSphere:
      P(Eigen::Vector3d::Zero(), x, y);
      image.fillCircle(x, y, o.size.x() * v.scale, c);
      break;
    case geometry::ObstacleShape::kBox: {
      const Eigen::Vector3d h = 0.5 * o.size;
      std::array<Eigen::Vector3d, 8> k;
      for (int i = 0; i < 8; ++i) k[static_cast<std::size_t>(i)] = Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
      // Two triangles per face; their projections cover the box's footprint.
      static constexpr int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
      for (const auto& f : faces) {
        triangle(k[f[0]], k[f[1]], k[f[2]]);
        triangle(k[f[0]], k[f[2]], k[f[3]]);
      }
      break;
    }
    case geometry::ObstacleShape::kCylinder:
    case geometry::ObstacleShape::kCapsule: {
      double x1, y1;
      P(Eigen::Vector3d(0, 0, -0.5 * o.size.y()), x, y);
      P(Eigen::Vector3d(0, 0, 0.5 * o.size.y()), x1, y1);
      image.line(x, y, x1, y1, c, 2.0 * o.size.x() * v.scale);
      break;
    }
    case geometry::ObstacleShape::kMesh:
      for (const Eigen::Vector3i& f : o.mesh->triangles) {
        triangle(o.mesh->vertices[static_cast<std::size_t>(f.x())], o.mesh->vertices[static_cast<std::size_t>(f.y())],
                 o.mesh->vertices[static_cast<std::size_t>(f.z())]);
      }
      break;
    case geometry::ObstacleShape::kPointCloud: {
      const double r = std::max(1.0, 0.5 * o.cloud->resolution() * v.scale);
      for (const Eigen::Vector3d& p : cloud_centres) {
        P(p, x, y);
        image.fillCircle(x, y, r, c);
      }
      break;
    }
  }
}

// Arm points: joint origins, then the tip link's origin.
void armPoints(const RobotModel& model, KinematicsData& data, const Eigen::VectorXd& q, std::vector<Eigen::Vector2d>& out) {
  forwardKinematics(model, data, q);
  out.clear();
  for (int j = 0; j < model.numJoints(); ++j) out.emplace_back(data.jointOrigins().col(j).head<2>());
  out.emplace_back(linkPose(data, model.tipLink()).translation().head<2>());
}

void writeStroboscope(const FigureInput& in, const fs::path& folder, std::vector<std::string>& written) {
  const RobotModel& model = *in.model;
  const auto& results = *in.results;
  const std::string title = in.title.empty() ? std::string() : in.title + ": ";
  KinematicsData data(model);
  std::vector<std::vector<Eigen::Vector3d>> centres(in.obstacles->size());
  for (std::size_t k = 0; k < in.obstacles->size(); ++k) {
    const auto& o = (*in.obstacles)[k];
    if (o.shape == geometry::ObstacleShape::kPointCloud) centres[k] = o.cloud->occupiedCentres();
  }
  // Bounds over every drawn arm pose and the paths (obstacles may lie outside; they are clipped).
  double lo_x = kInf, lo_y = kInf, hi_x = -kInf, hi_y = -kInf;
  std::vector<Eigen::Vector2d> pts;
  auto grow = [&](const Eigen::Vector2d& p) {
    lo_x = std::min(lo_x, p.x()), hi_x = std::max(hi_x, p.x()), lo_y = std::min(lo_y, p.y()), hi_y = std::max(hi_y, p.y());
  };
  for (const SimulationResult& r : results) {
    for (std::size_t i = 0; i < r.log.size(); i += std::max<std::size_t>(1, r.log.size() / 200)) {
      armPoints(model, data, r.log[i].q, pts);
      for (const auto& p : pts) grow(p);
      grow(r.log[i].p_desired.head<2>());
    }
  }
  for (const auto& o : *in.obstacles) {
    if (o.shape == geometry::ObstacleShape::kSphere) {
      const Eigen::Vector2d c = o.motion.pose(0.0).translation().head<2>();
      grow(c + Eigen::Vector2d::Constant(o.size.x())), grow(c - Eigen::Vector2d::Constant(o.size.x()));
    } else if (o.shape != geometry::ObstacleShape::kPointCloud) {
      grow(o.motion.pose(0.0).translation().head<2>());
    }
  }
  if (!std::isfinite(lo_x)) return;
  const double pad = 0.06 * std::max(hi_x - lo_x, hi_y - lo_y) + 1e-3;
  lo_x -= pad, lo_y -= pad, hi_x += pad, hi_y += pad;

  const int cols = static_cast<int>(std::min<std::size_t>(results.size(), 3));
  const int rows = static_cast<int>((results.size() + 2) / 3);
  const int cell = 560, header = 40, label = 30;
  Image image(cols * cell, header + rows * (cell + label), {255, 255, 255});
  image.text(image.width() / 2, 10, title + "the arm at 17 instants of the run (light: early, dark: late)", {30, 30, 30}, 2, Align::kCentre);
  const double scale = (cell - 20) / std::max(hi_x - lo_x, hi_y - lo_y);
  for (std::size_t k = 0; k < results.size(); ++k) {
    const SimulationResult& r = results[k];
    const int cx = static_cast<int>(k % 3) * cell, cy = header + static_cast<int>(k / 3) * (cell + label);
    const View v{lo_x, lo_y, scale, cx + 10, cy + label + cell - 10};
    image.text(cx + cell / 2, cy + 6, r.method, methodColour(k), 2, Align::kCentre);
    if (r.log.empty()) continue;
    const std::size_t frames = 16;
    for (std::size_t f = 0; f <= frames; ++f) {
      const std::size_t i = std::min(r.log.size() - 1, f * (r.log.size() - 1) / frames);
      const double shade = 1.0 - static_cast<double>(f) / frames;  // 1 early, 0 late
      for (std::size_t o = 0; o < in.obstacles->size(); ++o) {
        drawObstacle(image, v, (*in.obstacles)[o], r.log[i].t, mix({200, 60, 40}, {255, 255, 255}, 0.3 + 0.55 * shade), centres[o]);
      }
    }
    // Desired path (grey) and the tip's path (the method's colour), each one path.
    std::vector<double> xd, yd, xa, ya;
    for (const LogRow& row : r.log) {
      xd.push_back(v.X(row.p_desired.x())), yd.push_back(v.Y(row.p_desired.y()));
      xa.push_back(v.X(row.p_actual.x())), ya.push_back(v.Y(row.p_actual.y()));
    }
    const double w = image.width(), h = image.height();
    image.polyline(xd, yd, {170, 170, 170}, 1.5, 0.0, 0.0, 0.0, 0.0, w, h);
    for (std::size_t f = 0; f <= frames; ++f) {
      const std::size_t i = std::min(r.log.size() - 1, f * (r.log.size() - 1) / frames);
      const double shade = 1.0 - static_cast<double>(f) / frames;
      const Rgb c = mix(methodColour(k), {255, 255, 255}, 0.75 * shade);
      armPoints(model, data, r.log[i].q, pts);
      for (std::size_t p = 1; p < pts.size(); ++p) image.line(v.X(pts[p - 1].x()), v.Y(pts[p - 1].y()), v.X(pts[p].x()), v.Y(pts[p].y()), c, 2.5);
      for (std::size_t p = 0; p + 1 < pts.size(); ++p) image.fillCircle(v.X(pts[p].x()), v.Y(pts[p].y()), 3.0, c);
    }
    image.polyline(xa, ya, methodColour(k), 1.5, 0.0, 0.0, 0.0, 0.0, w, h);
  }
  saveImage(image, folder, "stroboscope", in.formats, written);
}

}  // namespace

Rgb methodColour(std::size_t k) {
  static constexpr std::array<Rgb, 8> palette = {{{31, 100, 200}, {220, 90, 20}, {40, 160, 60}, {200, 40, 50},
                                                 {130, 80, 190}, {140, 90, 60}, {220, 100, 180}, {100, 100, 100}}};
  return palette[k % palette.size()];
}

bool isPlanar(const RobotModel& model, const Eigen::VectorXd& q) {
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  for (int j = 0; j < model.numJoints(); ++j) {
    if (model.joints()[static_cast<std::size_t>(j)].type == JointType::kPrismatic) return false;
    if (std::abs(std::abs(data.jointAxes().col(j).z()) - 1.0) > 1e-9) return false;
    if (std::abs(data.jointOrigins()(2, j) - data.jointOrigins()(2, 0)) > 1e-9) return false;
  }
  return model.numJoints() > 0;
}

FigureFormats FigureFormats::parse(const std::string& text, const std::string& option) {
  FigureFormats formats{false, false};
  for (const std::string& name : splitNames(text, option)) {
    bool* flag = name == "png" ? &formats.png : name == "svg" ? &formats.svg : nullptr;
    if (!flag) throw InputError(option + " '" + text + "': '" + name + "' is not a figure format (png, svg)");
    *flag = true;
  }
  return formats;
}

std::vector<std::string> writeFigures(const FigureInput& in, const fs::path& folder) {
  const RobotModel& model = *in.model;
  const auto& results = *in.results;
  std::vector<std::string> written;
  if (results.empty()) return written;
  const std::string title = in.title.empty() ? std::string() : in.title + ": ";

  Chart velocities{title + "joint velocities (dashed: limits)", "t [s]", {}, 1200, 130};
  for (int j = 0; j < model.numJoints(); ++j) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
    Panel p = panelOf(results, joint.name, [j](const LogRow& row) { return row.qdot(j); });
    if (std::isfinite(joint.limits.velocity)) {
      p.series.push_back(level(results, joint.limits.velocity, kLimit));
      p.series.push_back(level(results, -joint.limits.velocity, kLimit));
    }
    velocities.panels.push_back(std::move(p));
  }
  saveImage(renderChart(velocities), folder, "joint_velocities", in.formats, written);

  Chart tracking{title + "tracking error", "t [s]", {}};
  tracking.panels.push_back(panelOf(results, "position mm", [](const LogRow& r) { return 1e3 * r.position_error; }));
  tracking.panels.push_back(panelOf(results, "orientation deg", [](const LogRow& r) { return r.orientation_error * 180.0 / M_PI; }));
  saveImage(renderChart(tracking), folder, "tracking_error", in.formats, written);

  // Clearance: the links that come nearest (at most six), each method overlaid, d_S dashed.
  std::vector<std::pair<double, int>> nearest;
  for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
    double d = kInf;
    for (const SimulationResult& r : results) {
      for (const LogRow& row : r.log) {
        if (static_cast<std::size_t>(l) < row.link_clearance.size()) d = std::min(d, row.link_clearance[static_cast<std::size_t>(l)]);
      }
    }
    if (std::isfinite(d)) nearest.emplace_back(d, l);
  }
  const bool self = std::any_of(results.begin(), results.end(), [](const SimulationResult& r) {
    return std::any_of(r.log.begin(), r.log.end(), [](const LogRow& row) { return std::isfinite(row.self_clearance); });
  });
  if (!nearest.empty() || self) {
    std::sort(nearest.begin(), nearest.end());
    nearest.resize(std::min<std::size_t>(nearest.size(), 6));
    Chart clearance{title + "clearance per link (dashed: d_S)", "t [s]", {}};
    for (const auto& entry : nearest) {
      const int l = entry.second;
      Panel p = panelOf(results, model.links()[static_cast<std::size_t>(l)].name + " m", [l](const LogRow& row) {
        return static_cast<std::size_t>(l) < row.link_clearance.size() ? row.link_clearance[static_cast<std::size_t>(l)] : kInf;
      });
      p.series.push_back(level(results, in.safety_distance, {200, 40, 50}));
      clearance.panels.push_back(std::move(p));
    }
    if (self) {  // the links' distance to each other, apart from the obstacles'
      Panel p = panelOf(results, "self (nearest link pair) m", [](const LogRow& row) { return row.self_clearance; });
      p.series.push_back(level(results, in.safety_distance, {200, 40, 50}));
      clearance.panels.push_back(std::move(p));
    }
    saveImage(renderChart(clearance), folder, "clearance", in.formats, written);
  }

  Chart sigma{title + "smallest singular value of the task Jacobian", "t [s]", {}, 1200, 260};
  sigma.panels.push_back(panelOf(results, "sigma_min", [](const LogRow& r) { return r.sigma_min; }));
  saveImage(renderChart(sigma), folder, "sigma_min", in.formats, written);

  Chart rungs{title + "rung of the fallback ladder", "t [s]", {}, 1200, 90};
  for (std::size_t k = 0; k < results.size(); ++k) {
    Panel p;
    p.note = results[k].method;
    p.note_color = methodColour(k);
    p.series.push_back(series(results[k], k, [](const LogRow& r) { return static_cast<double>(r.rung); }));
    p.yticks = {{0, "hard"}, {1, "relaxed"}, {2, "soft"}, {3, "brake"}};
    p.ymin = -0.4, p.ymax = 3.4;
    rungs.panels.push_back(std::move(p));
  }
  saveImage(renderChart(rungs), folder, "rung", in.formats, written);

  if (in.obstacles != nullptr && !results.front().log.empty() && isPlanar(model, results.front().log.front().q)) {
    writeStroboscope(in, folder, written);
  }
  return written;
}

}  // namespace irk
