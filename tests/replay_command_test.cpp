// End-to-end tests of `irk replay`: a recorded grabber sequence, bad frames, points beyond the
// map, every fault of a sequence at once, stamps across a year, and a moving cloud.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <filesystem>
#include <fstream>

#include "irk/geometry/proximity.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/scenario.hpp"
#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using test::irk;

TEST(ReplayCommand, RealGrabberSequenceInFrontOfTheArm) {
  IRK_REQUIRE_SHARED();
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("irk_replay_" + std::to_string(::getpid()));
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds",
                      test::sharedDir() + "/pointclouds/pcl_grabber_sequence", "--pose",
                      "-0.5,0,2.0,3.14159265,0,0", "-o", out.string(), "--methods", "irk"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("replaying 3 frames"));  // the uncompressed copy shares a time stamp
  EXPECT_THAT(r.out, HasSubstr("frame updates"));
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["replay"]["frames"].get<int>(), 3);
  // The one fault is the duplicate stamp; the recording's last map is held, so nothing brakes.
  ASSERT_EQ(s["replay"]["faults"].size(), 1u) << s["replay"]["faults"].dump(1);
  EXPECT_EQ(s["replay"]["faults"][0]["kind"], "same_stamp");
  EXPECT_EQ(s["methods"]["irk"]["steps_per_rung"]["brake"].get<int>(), 0);
  EXPECT_GT(s["replay"]["frame_update_ms"]["median"].get<double>(), 0.0);
  // The cloud is within reach of the arm: witnesses came from it, and irk kept d_S.
  EXPECT_LT(s["methods"]["irk"]["min_clearance"].get<double>(), 0.3);
  EXPECT_GE(s["methods"]["irk"]["min_clearance"].get<double>(), 0.05 - 1e-3);
  fs::remove_all(out);
}

// Replays irk7_replay.yaml with `frames` (unstamped names f0.xyz, f1.xyz, ...: 10 frames per
// second) for 0.5 s, irk only, in a fresh folder below /tmp named by `name`, removed afterwards.
struct FrameReplay {
  test::CommandResult result;
  nlohmann::json summary;
};
FrameReplay replayFrames(const std::string& name, const std::vector<std::string>& frames) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_replay_" + name + "_" + std::to_string(::getpid()));
  const fs::path clouds = dir / "clouds";
  fs::create_directories(clouds);
  for (std::size_t k = 0; k < frames.size(); ++k) std::ofstream(clouds / ("f" + std::to_string(k) + ".xyz")) << frames[k];
  const fs::path out = dir / "out";
  FrameReplay r;
  r.result = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds", clouds.string(), "-o",
                  out.string(), "--methods", "irk", "--duration", "0.5"});
  if (r.result.exit_code == 0) r.summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  fs::remove_all(dir);
  return r;
}

TEST(ReplayCommand, ABadFrameKeepsTheLastGoodMapAndIsReported) {
  // Frame 1 is corrupt.
  const auto [r, s] = replayFrames("frames", {"-0.75 -0.3 0.6\n-0.75 -0.28 0.6\n", "garbage\n", "-0.76 -0.3 0.6\n"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("[unreadable] f1.xyz"));
  EXPECT_EQ(s["replay"]["faults"].size(), 1u);
  EXPECT_EQ(s["methods"]["irk"]["steps_per_rung"]["brake"].get<int>(), 0);
  const std::string none = (std::filesystem::temp_directory_path() / "irk_replay_none").string();
  EXPECT_EQ(irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds", "/no/such/dir",
                 "-o", none}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(none));
}

// A frame with points beyond the map's reach (a sensor's far sentinel, a wrong unit) is used
// without them and says how many it left out; a frame with nothing else is a bad frame.
TEST(ReplayCommand, PointsBeyondTheMapsReachAreReportedNotDroppedSilently) {
  const auto [r, s] =
      replayFrames("far", {"-0.75 -0.3 0.6\n9000 0 0\n-0.75 -0.28 0.6\n", "0 -9000 0\n", "-0.76 -0.3 0.6\n"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("[beyond_reach] f0.xyz: 1 of 3 points lie beyond the map's reach (655.36 m"));
  EXPECT_THAT(r.out, HasSubstr("[beyond_reach] f1.xyz"));
  EXPECT_THAT(r.out, HasSubstr("every point lies beyond the map's reach"));
  ASSERT_EQ(s["replay"]["faults"].size(), 2u) << s["replay"]["faults"].dump(1);
  EXPECT_EQ(s["replay"]["loads"].get<int>(), 2) << s["replay"].dump(1);  // f0 and f2
}

// Every fault of a recorded sequence at once: a missing frame (a dangling link), a truncated PCD,
// a corrupt PLY, a frame with no valid points, a duplicate stamp, and a long gap. The run keeps the
// last good map through the bad frames, brakes while the map is stale, resumes on the next good
// frame, reports each fault with its time in the log and the summary, and never moves a joint
// beyond its limits.
TEST(ReplayCommand, FaultsKeepTheLastGoodMapAndStaleDataBrakesTheArm) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_replay_faults_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const fs::path f = dir / "frames";
  const std::string good = "-0.75 -0.3 0.6\n-0.75 -0.28 0.6\n-0.73 -0.3 0.6\n";
  const auto name = [](double t) {  // cloud_20260101T0000SS.ffffff.ext
    char b[64];
    std::snprintf(b, sizeof b, "cloud_20260101T0000%02d.%06d", static_cast<int>(t), static_cast<int>(std::lround((t - std::floor(t)) * 1e6)));
    return std::string(b);
  };
  std::ofstream(f / (name(0.0) + ".xyz")) << good;
  std::ofstream(f / (name(0.1) + ".xyz")) << good;
  fs::create_symlink(dir / "gone.xyz", f / (name(0.2) + ".xyz"));  // missing
  std::ofstream(f / (name(0.3) + ".pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                            "WIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary\n\x01\x02";  // truncated
  std::ofstream(f / (name(0.4) + ".ply")) << "ply\nformat ascii 1.0\nelement vertex two\n";  // corrupt
  std::ofstream(f / (name(0.5) + ".txt")) << "nan nan nan\nnan 1 2\n";  // no valid points
  std::ofstream(f / (name(0.5) + ".xyz")) << good;  // the same stamp again (sorted after .txt)
  // Then nothing until 2.5 s: a gap longer than the 0.5 s limit.
  std::ofstream(f / (name(2.5) + ".xyz")) << good;
  std::ofstream(f / (name(2.6) + ".xyz")) << good;
  const fs::path out = dir / "out";
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds", f.string(),
                      "-o", out.string(), "--methods", "irk,irk_plain", "--duration", "3.0"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  std::map<std::string, int> kinds;
  for (const auto& fault : s["replay"]["faults"]) ++kinds[fault["kind"].get<std::string>()];
  EXPECT_EQ(kinds["unreadable"], 3) << s["replay"]["faults"].dump(1);  // missing, truncated, corrupt
  EXPECT_EQ(kinds["empty"], 1);
  EXPECT_EQ(kinds["same_stamp"], 1);
  EXPECT_EQ(kinds["gap"], 1);
  EXPECT_EQ(kinds["stale"], 1);  // once, not once per method
  EXPECT_EQ(kinds["fresh"], 1);
  EXPECT_THAT(r.out, HasSubstr("[stale]"));
  EXPECT_DOUBLE_EQ(s["replay"]["stale_after_s"].get<double>(), 0.5);
  // The last good map is from 0.1 s: stale from 0.6 s to 2.5 s, about 1900 steps of braking per method.
  for (const char* method : {"irk", "irk_plain"}) {
    const int braked = s["replay"]["braking_steps"][method].get<int>();
    EXPECT_NEAR(braked, 1900, 5) << method;
    EXPECT_EQ(s["methods"][method]["steps_per_rung"]["brake"].get<int>(), braked) << method;
    EXPECT_LE(s["methods"][method]["max_position_violation"].get<double>(), 1e-9);
    EXPECT_LE(s["methods"][method]["max_acceleration_ratio"].get<double>(), 1.0 + 1e-9);
  }
  // While braking the arm comes to rest: the speed in the CSV falls to zero before 2.5 s.
  std::ifstream csv(out / "irk.csv");
  std::string header, line;
  std::getline(csv, header);
  double max_speed_late_in_stale = 0.0;
  while (std::getline(csv, line)) {
    std::stringstream cells(line);
    std::vector<double> v;
    for (std::string c; std::getline(cells, c, ',');) v.push_back(std::atof(c.c_str()));
    if (v[0] > 2.0 && v[0] < 2.49) {
      for (int i = 0; i < 7; ++i) max_speed_late_in_stale = std::max(max_speed_late_in_stale, std::abs(v[8 + i]));
    }
  }
  EXPECT_LT(max_speed_late_in_stale, 1e-9);
  EXPECT_FALSE(fs::exists(out / "INCOMPLETE"));
  fs::remove_all(dir);
}

// Stamps are read whole (date and time): frames across a year's end are in order, and the faults
// of the listing (a gap) and of the run (an unreadable frame, stale, fresh) come in time order.
TEST(ReplayCommand, StampsAcrossAYearAreInOrderAndFaultsAreListedInTimeOrder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_replay_year_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const std::string good = "-0.75 -0.3 0.6\n-0.75 -0.28 0.6\n";
  std::ofstream(dir / "frames/f_20251231T235959.900000.xyz") << good;
  std::ofstream(dir / "frames/f_20260101T000000.000000.xyz") << "garbage\n";  // at 0.1 s
  std::ofstream(dir / "frames/f_20260101T000000.100000.xyz") << good;         // at 0.2 s
  std::ofstream(dir / "frames/f_20260101T000002.900000.xyz") << good;         // at 3.0 s: a gap
  const fs::path out = dir / "out";
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds",
                      (dir / "frames").string(), "-o", out.string(), "--methods", "irk", "--duration", "3.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["replay"]["frames"].get<int>(), 4);
  std::vector<std::string> kinds;
  double previous = -1.0;
  for (const auto& fault : s["replay"]["faults"]) {
    kinds.push_back(fault["kind"].get<std::string>());
    EXPECT_GE(fault["t"].get<double>(), previous) << s["replay"]["faults"].dump(1);
    previous = fault["t"].get<double>();
  }
  EXPECT_EQ(kinds, (std::vector<std::string>{"unreadable", "gap", "stale", "fresh"})) << s["replay"]["faults"].dump(1);
  EXPECT_NEAR(s["replay"]["faults"][1]["t"].get<double>(), 0.2, 1e-9);  // the gap after the frame at 0.2 s
  // The printout lists them in the same order.
  EXPECT_LT(r.out.find("[unreadable]"), r.out.find("[gap]"));
  fs::remove_all(dir);
}

// A point cloud with a motion is a rigid body: its voxels move with it, and each witness carries
// the exact velocity of its obstacle point (v + w x (p - origin)), so a cloud on a conveyor works.
TEST(ScenarioFile, AMovingCloudIsARigidBodyWithTheExactPointVelocity) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_moving_cloud_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "c.xyz") << "0 0 0\n0.02 0 0\n0 0.02 0\n";
  const std::string robots = test::projectDir() + "/robots/planar4/";
  std::ofstream(dir / "s.yaml") << "robot:\n  urdf: " << robots << "planar4.urdf\n  tip: tip\n"
                                << "  initial_q: [0, 0, 0, 0]\n"
                                << "task:\n  axes: [x, y]\n  trajectory: {type: circle, center: [1.8, 0, 0], radius: 0.6, period: 12}\n"
                                << "obstacles:\n  - name: crate\n    shape: point_cloud\n    file: c.xyz\n    resolution: 0.02\n"
                                << "    pose: {position: [1.0, 0.5, 0]}\n"
                                << "    motion: {type: constant_velocity, linear: [0.1, -0.05, 0], angular: [0, 0, 0.2]}\n"
                                << "controller:\n  duration: 2\n  safety_distance: 0.05\n  sigma1: 0.1\n  sigma2: 0.6\n";
  Scenario s = readScenario((dir / "s.yaml").string());
  ASSERT_EQ(s.obstacles.size(), 1u);
  const geometry::Motion& motion = s.obstacles[0].motion;
  EXPECT_FALSE(motion.isStatic());
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  KinematicsData data(*s.model);
  forwardKinematics(*s.model, data, s.initial_q);
  for (const double t : {0.0, 0.7, 1.5}) {
    std::vector<Witness> w;
    proximity.compute(data, t, w);
    ASSERT_FALSE(w.empty()) << "t = " << t;
    for (const Witness& x : w) {
      EXPECT_TRUE(test::CompareMatrices(x.obstacle_velocity_W, motion.pointVelocity(x.p_obstacle_W, t), 1e-12)) << "t = " << t;
      EXPECT_GT(x.obstacle_velocity_W.norm(), 0.05);
      // The witness lies on a voxel of the moved cloud: within a voxel of a moved point.
      double nearest = 1e9;
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 0.02, 0)}) {
        nearest = std::min(nearest, (x.p_obstacle_W - motion.pose(t) * p).norm());
      }
      EXPECT_LT(nearest, 0.02 * std::sqrt(3.0)) << "t = " << t;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// The shipped replay that makes the arm give way: the real capture under the circle, the
// self-filter on. irk keeps d_S (to 1 mm) and leaves the circle to do so; irk_plain, the same run
// without avoidance, comes closer than d_S.
TEST(ReplayCommand, TheShippedAvoidanceReplayMakesIrkGiveWayWhereThePlainQpComesClose) {
  IRK_REQUIRE_SHARED();
  test::TempFolder tmp("irk_replay_avoid");
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay_avoid.yaml", "--clouds",
                      test::sharedDir() + "/pointclouds/pcl_grabber_sequence", "--pose",
                      "-0.07,0,0.93,-2.39,-0.0265,1.5708", "--self-filter", "0.03", "-o", tmp.path("out")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("self-filter (padding 0.03 m): points of the arm removed per frame"));
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(tmp.path("out") + "/summary.json"));
  const double d_S = 0.05;
  const nlohmann::json& irk_run = s["methods"]["irk"];
  const nlohmann::json& plain = s["methods"]["irk_plain"];
  EXPECT_GE(irk_run["min_clearance"].get<double>(), d_S - 1e-3);
  EXPECT_LT(plain["min_clearance"].get<double>(), d_S) << "without avoidance the arm comes closer than d_S";
  // irk gave way: it left the circle by centimetres where the plain QP tracks it to millimetres.
  EXPECT_GT(irk_run["position_error_max"].get<double>(), 0.02);
  EXPECT_LT(plain["position_error_max"].get<double>(), 0.01);
  ASSERT_EQ(s["replay"]["self_filter"]["points_removed_per_frame"].size(), 3u);
  EXPECT_EQ(s["replay"]["self_filter"]["padding_m"].get<double>(), 0.03);
}

// A frame that holds the arm itself (points on its links at the start) and one far point: with
// --self-filter the arm's points are removed and counted, the far point kept; without, the arm
// sees itself (clearance 0 from its own surface).
TEST(ReplayCommand, TheSelfFilterRemovesTheArmsOwnPointsAndCountsThem) {
  const std::string scenario = test::projectDir() + "/data/scenarios/irk7_replay.yaml";
  const Scenario s = readScenario(scenario);
  KinematicsData data(*s.model);
  forwardKinematics(*s.model, data, s.initial_q);
  std::ostringstream frame;
  int on_arm = 0;
  for (std::size_t l = 0; l < s.model->links().size(); ++l) {
    for (const CollisionElement& e : s.model->links()[l].collisions) {
      if (e.type != GeometryType::kSphere) continue;
      const Eigen::Isometry3d X = linkPose(data, static_cast<int>(l)) * e.X_link_geometry;
      for (const Eigen::Vector3d dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                        Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1)}) {
        const Eigen::Vector3d p = X * ((e.size.x() + 0.01) * dir);  // 1 cm off the sphere, inside the padding
        frame << p.x() << " " << p.y() << " " << p.z() << "\n";
        ++on_arm;
      }
    }
  }
  ASSERT_GT(on_arm, 10);
  frame << "1.5 1.5 1.5\n";
  test::TempFolder tmp("irk_self_filter");
  std::filesystem::create_directories(tmp.path("clouds"));
  tmp.write("clouds/f0.xyz", frame.str());
  const auto run = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = {"replay", scenario, "--clouds", tmp.path("clouds"), "-o", tmp.path(out),
                                     "--methods", "irk", "--duration", "0.05"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = irk(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(std::ifstream(tmp.path(out) + "/summary.json"));
  };
  const nlohmann::json filtered = run({"--self-filter", "0.03"}, "on");
  EXPECT_EQ(filtered["replay"]["self_filter"]["points_removed_per_frame"], nlohmann::json::array({on_arm}));
  EXPECT_TRUE(filtered["methods"]["irk"]["min_clearance"].is_null())
      << "the far point only, out of reach: " << filtered["methods"]["irk"]["min_clearance"];
  // A frame of the arm alone: every point removed gives an empty map (nothing else was in view), not a fault.
  std::string arm_only = frame.str();
  arm_only.erase(arm_only.rfind("1.5 1.5 1.5"));
  tmp.write("clouds/f0.xyz", arm_only);
  const nlohmann::json alone = run({"--self-filter", "0.03"}, "alone");
  EXPECT_EQ(alone["replay"]["self_filter"]["points_removed_per_frame"], nlohmann::json::array({on_arm}));
  EXPECT_TRUE(alone["replay"]["faults"].empty()) << alone["replay"]["faults"].dump();
  EXPECT_EQ(alone["replay"]["loads"].get<int>(), 1);
  tmp.write("clouds/f0.xyz", frame.str());
  const nlohmann::json unfiltered = run({}, "off");
  EXPECT_TRUE(unfiltered["replay"]["self_filter"].is_null());
  EXPECT_LT(unfiltered["methods"]["irk"]["min_clearance"].get<double>(), 0.03) << "the arm's own points";
}

}  // namespace
}  // namespace irk
