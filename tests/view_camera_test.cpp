// The physics and the depth camera in the viewer's page: a MuJoCo run's page holds summary.json's
// physics of each method and marks the frames in contact; a camera's logged frames (made by hand
// here: the run's camera wiring is tested where it is made) travel into the page point for point,
// at their times, within the page's bound. The page in a browser is tested by viewer/tests.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "irk/scenario/scenario.hpp"
#include "irk/scenario/view_camera.hpp"
#include "support/camera_view_fixture.hpp"
#include "support/run_command.hpp"
#include "support/test_support.hpp"
#include "support/view_page.hpp"

namespace irk {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::pageData;
using test::readFile;
using test::typed;

class ViewCamera : public ::testing::Test {
 protected:
  ViewCamera() : dir(fs::temp_directory_path() / ("irk_view_camera_test_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~ViewCamera() override { fs::remove_all(dir); }
  fs::path dir;
};

// Each logged frame is in the page at its time, with its pose, its counts and its points (kept
// ones first), bit for bit; a method without a camera has none.
TEST_F(ViewCamera, ThePageCarriesEachLoggedFramesPointsAtItsTime) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  const test::CameraViewFixture f =
      test::writeCameraViewFixture(test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml", dir / "view.html");
  const json data = pageData(readFile(dir / "view.html"));
  ASSERT_EQ(data["methods"].size(), f.logs.size());
  EXPECT_FALSE(data["methods"].back().contains("camera"));
  for (std::size_t k = 0; k + 1 < f.logs.size(); ++k) {
    const CameraFrameLog& log = *f.logs[k];
    const json& c = data["methods"][k].at("camera");
    SCOPED_TRACE(data["methods"][k]["name"].get<std::string>());
    const auto times = typed<double>(c["times"]);
    const auto used = typed<std::uint8_t>(c["used"]);
    const auto poses = typed<float>(c["poses"]);
    const auto counts = typed<std::uint32_t>(c["counts"]);
    const auto offsets = typed<std::uint32_t>(c["offsets"]);
    const auto kept = typed<std::uint32_t>(c["kept"]);
    const auto points = typed<float>(c["points"]);
    ASSERT_GT(log.frames.size(), 30u) << "a frame every 0.1 s of a 4 s run and more";
    ASSERT_EQ(times.size(), log.frames.size());
    ASSERT_EQ(offsets.size(), log.frames.size() + 1);
    ASSERT_EQ(poses.size(), 7 * log.frames.size());
    ASSERT_EQ(points.size(), 3 * log.points.size());
    EXPECT_EQ(c["frame_stride"], 1);
    EXPECT_EQ(c["width"], 160);
    EXPECT_DOUBLE_EQ(c["horizontal_fov"].get<double>(), 1.0);
    for (std::size_t fr = 0; fr < log.frames.size(); ++fr) {
      const CameraFrameLog::Entry& e = log.frames[fr];
      EXPECT_EQ(times[fr], e.t);
      EXPECT_EQ(used[fr] != 0, e.used) << fr;
      EXPECT_EQ(kept[fr], e.kept);
      EXPECT_EQ(offsets[fr + 1] - offsets[fr], e.kept + e.filtered);
      EXPECT_EQ(counts[3 * fr], e.update.points);
      EXPECT_EQ(counts[3 * fr + 1], e.update.filtered);
      for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(poses[7 * fr + i], static_cast<float>(e.X_W_camera.translation()[i]));
      for (std::size_t p = 0; p < e.kept + e.filtered; ++p) {
        for (int i = 0; i < 3; ++i)
          ASSERT_EQ(points[3 * (offsets[fr] + p) + i], log.points[e.begin + p][i]) << fr << " " << p;
      }
    }
    EXPECT_FALSE(log.frames[5].used);
    EXPECT_EQ(log.frames[3].kept, 121u);
  }
}

CameraFrameLog fullLog(std::size_t frames) {
  CameraFrameLog log;
  log.reserve(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    CameraFrameLog::Entry e;
    e.t = 0.1 * static_cast<double>(f);
    e.begin = log.points.size();
    e.kept = e.filtered = kCameraLogPoints;
    log.points.resize(log.points.size() + 2 * kCameraLogPoints, Eigen::Vector3f(0.5f, 0.0f, static_cast<float>(f)));
    log.frames.push_back(e);
  }
  return log;
}

// Logs of more points than a page holds: the page keeps every k-th frame of each (the first
// included), the least k within kMaxViewCameraPoints, and says so.
TEST_F(ViewCamera, APageOfMoreCameraPointsThanItHoldsKeepsEveryKthFrame) {
  std::vector<std::optional<CameraFrameLog>> logs(3);
  logs[0] = fullLog(400);
  logs[2] = fullLog(300);  // 700 frames of 2048 points: 1.43 million, over the million
  const std::size_t every = cameraFrameStride(logs);
  EXPECT_EQ(every, 2u);
  auto held = [&](std::size_t k) {
    std::size_t points = 0;
    for (const auto& log : logs) {
      for (std::size_t f = 0; log && f < log->frames.size(); f += k)
        points += 2 * kCameraLogPoints + kViewCameraFrameCost;
    }
    return points;
  };
  EXPECT_LE(held(every), kMaxViewCameraPoints);
  EXPECT_GT(held(every - 1), kMaxViewCameraPoints) << "the least stride that fits";
  const json c = cameraViewData(*logs[0], every);
  const auto times = typed<double>(c["times"]);
  ASSERT_EQ(times.size(), 200u);
  EXPECT_DOUBLE_EQ(times[1], 0.2);
  EXPECT_EQ(typed<float>(c["points"]).size(), 200u * 2 * kCameraLogPoints * 3);
  EXPECT_EQ(typed<float>(c["points"])[3 * 2 * kCameraLogPoints + 2], 2.0f) << "frame 2 follows frame 0";
  std::vector<std::optional<CameraFrameLog>> small(1);
  small[0] = fullLog(10);
  EXPECT_EQ(cameraFrameStride(small), 1u);
  EXPECT_EQ(cameraFrameStride({}), 1u);
}

// A log of no frame, and a frame that saw nothing or whose map was not used, are data too.
TEST_F(ViewCamera, EmptyFramesAndLogsAreData) {
  const json none = cameraViewData(CameraFrameLog{}, 0);
  EXPECT_TRUE(typed<double>(none["times"]).empty());
  EXPECT_EQ(typed<std::uint32_t>(none["offsets"]), std::vector<std::uint32_t>{0});
  CameraFrameLog log;
  log.frames.resize(2);
  log.frames[1].t = 0.1;
  log.frames[1].used = false;
  const json c = cameraViewData(log);
  EXPECT_EQ(typed<double>(c["times"]), (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(typed<std::uint8_t>(c["used"]), (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(typed<std::uint32_t>(c["offsets"]), (std::vector<std::uint32_t>{0, 0, 0}));
  EXPECT_TRUE(typed<float>(c["points"]).empty());
}

// A frame holds the most pairs in contact (at most 255) and the least clearance of its step and
// the steps after it, up to the next frame; a recorder given no physics says it had none.
TEST(ViewRecorderPhysics, AFrameHoldsItsStepsContactsAndLeastClearance) {
  const Scenario s = readScenario(test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml");
  ViewRecorder recorder(s, 100000);
  ASSERT_EQ(recorder.stride(), 34);
  LogRow row;
  row.q = Eigen::VectorXd::Zero(s.model->numJoints());
  row.qdot = row.q;
  for (int step = 0; step < 3 * 34; ++step, row.t += 0.001) {
    ViewRecorder::PhysicsNow now;
    if (step == 5) now = {300, -0.002};  // after frame 0's step, before frame 1's
    if (step == 34) now = {0, 0.05};     // frame 1's own step
    if (step == 67) now = {2, 0.01};     // frame 1's last step
    recorder.add(0, row, &now);
    recorder.add(1, row);
  }
  const auto& frames = recorder.methods()[0].frames;
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].contacts, 255);
  EXPECT_FLOAT_EQ(frames[0].physics_clearance, -0.002f);
  EXPECT_EQ(frames[1].contacts, 2);
  EXPECT_FLOAT_EQ(frames[1].physics_clearance, 0.01f);
  EXPECT_EQ(frames[2].contacts, 0);
  EXPECT_TRUE(std::isinf(frames[2].physics_clearance));
  EXPECT_TRUE(recorder.methods()[0].physics);
  EXPECT_FALSE(recorder.methods()[1].physics);
}

// irk run --plant mujoco: the page holds each method's physics as summary.json says it, and its
// frames mark the steps in contact (each frame its step and those after it up to the next); a
// kinematic run's page has no physics.
TEST_F(ViewCamera, AMujocoRunsPageHoldsThePhysicsAndMarksTheFramesInContact) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  const test::CommandResult r = test::irk({"run", test::projectDir() + "/data/scenarios/irk7_boxes.yaml", "-o",
                                           (dir / "run").string(), "--plant", "mujoco"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(readFile(dir / "run" / "summary.json"));
  const json data = pageData(readFile(dir / "run" / "view.html"));
  const int stride = data["stride"].get<int>();
  ASSERT_GT(stride, 1);
  bool someone_touched = false;
  for (const json& m : data["methods"]) {
    const std::string name = m["name"];
    SCOPED_TRACE(name);
    const json& physics = summary["methods"][name]["physics"];
    EXPECT_EQ(m.at("physics"), physics);
    const auto contacts = typed<std::uint8_t>(m.at("contacts"));
    const auto clearance = typed<float>(m.at("physics_clearance"));
    ASSERT_EQ(contacts.size(), typed<double>(m["times"]).size());
    ASSERT_EQ(clearance.size(), contacts.size());
    const auto flagged =
        static_cast<int>(std::count_if(contacts.begin(), contacts.end(), [](std::uint8_t c) { return c > 0; }));
    const int steps = physics["contact_steps"].get<int>();
    // A flagged frame holds between 1 and `stride` steps in contact (the run's last cycle is in
    // no row: its state comes after the last one).
    EXPECT_LE(flagged, steps);
    EXPECT_LE(steps, stride * flagged + 1);
    someone_touched = someone_touched || flagged > 0;
    const float least = *std::min_element(clearance.begin(), clearance.end());
    // The least over the rows: the run's, unless that came in its last cycle (then within the
    // cycle's motion of it).
    if (physics["min_clearance"].is_null()) {
      EXPECT_TRUE(std::isinf(least));
    } else {
      EXPECT_GE(least, physics["min_clearance"].get<double>() - 1e-6);
      EXPECT_LE(least, physics["min_clearance"].get<double>() + 1e-3);
    }
  }
  EXPECT_TRUE(someone_touched) << "the plain QP touches a box in the physics (plant_test)";
  ASSERT_EQ(data["methods"][0]["name"], "irk");
  const auto irk_contacts = typed<std::uint8_t>(data["methods"][0]["contacts"]);
  EXPECT_TRUE(std::all_of(irk_contacts.begin(), irk_contacts.end(), [](std::uint8_t c) { return c == 0; }))
      << "irk makes no contact";
  // The kinematic run's page has none of it.
  ASSERT_EQ(
      test::irk({"run", test::projectDir() + "/data/scenarios/irk7_boxes.yaml", "-o", (dir / "kinematic").string()})
          .exit_code,
      0);
  for (const json& m : pageData(readFile(dir / "kinematic" / "view.html"))["methods"]) {
    EXPECT_FALSE(m.contains("physics") || m.contains("contacts") || m.contains("physics_clearance")) << m["name"];
  }
}

}  // namespace
}  // namespace irk
