#include "camera_view_fixture.hpp"

#include <algorithm>
#include <cmath>

#include "irk/kinematics.hpp"
#include "irk/scenario/run.hpp"

namespace irk::test {
namespace {

DepthCameraOptions fixtureCamera() {
  DepthCameraOptions o;
  o.position = Eigen::Vector3d(1.8, -1.2, 1.2);
  o.look_at = Eigen::Vector3d(0.2, -0.2, 0.5);
  o.width = 160, o.height = 120;
  o.horizontal_fov = 1.0;
  o.rate = 10.0;
  o.max_range = 4.0;
  return o;
}

// n points spread over a sphere (a Fibonacci lattice).
void spherePoints(const Eigen::Vector3d& centre, double radius, std::size_t n, std::vector<Eigen::Vector3f>& out) {
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double r = std::sqrt(1.0 - z * z), a = golden * static_cast<double>(i);
    out.push_back((centre + radius * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z)).cast<float>());
  }
}

// One frame of the hand-made log at a row of the run.
void logFrame(const Scenario& s, const LogRow& row, KinematicsData& kin, CameraFrameLog& log) {
  CameraFrameLog::Entry e;
  e.t = row.t;
  e.used = log.frames.size() != 5;
  e.X_W_camera = log.camera.pose();
  e.begin = log.points.size();
  const geometry::Obstacle& ball = s.obstacles.at(0);
  const std::size_t kept = std::min<std::size_t>(100 + 7 * log.frames.size(), kCameraLogPoints);
  spherePoints(ball.motion.pose(row.t).translation(), ball.size.x(), kept, log.points);
  e.kept = kept;
  forwardKinematics(*s.model, kin, row.q);
  for (const Eigen::Isometry3d& X : kin.linkPoses()) {
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {-1.0, 1.0}) {
        log.points.push_back((X.translation() + sign * 0.02 * Eigen::Vector3d::Unit(axis)).cast<float>());
      }
    }
  }
  e.filtered = log.points.size() - e.begin - kept;
  e.update.points = kept + e.filtered;
  e.update.filtered = e.filtered;
  log.frames.push_back(e);
}

}  // namespace

CameraViewFixture writeCameraViewFixture(const std::string& scenario_file, const std::filesystem::path& page) {
  CameraViewFixture f;
  f.scenario = readScenario(scenario_file);
  const Scenario& s = f.scenario;
  const std::size_t n = s.methods.size();
  f.logs.resize(n);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    f.logs[k].emplace();
    f.logs[k]->camera = fixtureCamera();
  }
  ViewRecorder recorder(s, checkRunSize(s, kDefaultMaxSteps).steps_per_method);
  const DepthCamera camera(fixtureCamera());
  KinematicsData kin(*s.model);
  RunHooks hooks;
  hooks.rows = [&](const std::string& method) {
    const auto k = static_cast<std::size_t>(std::find(s.methods.begin(), s.methods.end(), method) - s.methods.begin());
    auto last = std::make_shared<std::int64_t>(-1);
    return [&, k, last](const LogRow& row) {
      recorder.add(k, row);
      if (!f.logs[k] || camera.frameAt(row.t) == *last) return;
      *last = camera.frameAt(row.t);
      logFrame(s, row, kin, *f.logs[k]);
    };
  };
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  const ScenarioRun run = runScenarioMethods(s, proximityWitnesses(proximity), hooks);
  ViewExtras extras;
  extras.summary = &run.summary;
  extras.camera_logs = &f.logs;
  f.view = writeRunView(s, recorder, page, extras);
  return f;
}

}  // namespace irk::test
