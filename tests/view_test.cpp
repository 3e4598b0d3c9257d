// The viewer's page (view.html) as irk writes it: its embedded data read back here and compared
// with the run's CSV (forward kinematics of each frame's q, the witnesses, the binding links), the
// markup a name cannot break, and `irk inspect --html`'s output file rules. The page in a browser
// is tested by viewer/tests.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "irk/kinematics.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/geometry/point_cloud.hpp"
#include "irk/scenario/view.hpp"
#include "support/run_command.hpp"
#include "support/view_page.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;
using nlohmann::json;

using test::irk;
using test::pageData;
using test::readFile;
using test::typed;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A method's CSV: each row's cells, by column name.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    return static_cast<int>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

Csv readCsv(const fs::path& path) {
  Csv csv;
  std::ifstream f(path);
  std::string line;
  bool first = true;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (first) csv.header = cells, first = false;
    else csv.rows.push_back(cells);
  }
  return csv;
}

class ViewPage : public ::testing::Test {
 protected:
  ViewPage() : dir(fs::temp_directory_path() / ("irk_view_test_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~ViewPage() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(ViewPage, EachFrameHoldsTheCsvRowsKinematicsWitnessesAndBindingLinks) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  const std::string file = test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml";
  const fs::path out = dir / "run";
  const auto r = irk({"run", file, "-o", out.string(), "--duration", "4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("view.html: "));
  EXPECT_THAT(r.out, HasSubstr(" 200 frames a method (one every 20 control steps)"));
  const std::string page = readFile(out / "view.html");
  EXPECT_EQ(count(page, "</script>"), 2u) << "the data must not end its element";
  const json data = pageData(page);
  EXPECT_EQ(data["format"], "irk-view 1");
  EXPECT_EQ(data["stride"], 20);
  const Scenario s = readScenario(file);
  const RobotModel& model = *s.model;
  const std::size_t links = model.links().size();
  ASSERT_EQ(data["robot_links"].size(), links);
  KinematicsData kin(model);
  int binding_frames = 0, witness_frames = 0;
  ASSERT_EQ(data["methods"].size(), 3u);
  for (const json& m : data["methods"]) {
    const std::string method = m["name"];
    const Csv csv = readCsv(out / (method + ".csv"));
    ASSERT_EQ(csv.rows.size(), 4000u);
    const auto times = typed<double>(m["times"]);
    const auto poses = typed<float>(m["link_poses"]);
    const auto binding = typed<std::uint8_t>(m["binding"]);
    const auto witnesses = typed<float>(m["witnesses"]);
    const auto offsets = typed<std::uint32_t>(m["witness_offsets"]);
    ASSERT_EQ(times.size(), 200u);
    ASSERT_EQ(poses.size(), times.size() * links * 7);
    ASSERT_EQ(binding.size(), times.size() * links);
    ASSERT_EQ(offsets.size(), times.size() + 1);
    ASSERT_EQ(offsets.back() * 8, witnesses.size());
    for (std::size_t f = 0; f < times.size(); ++f) {
      const std::vector<std::string>& row = csv.rows[f * 20];
      EXPECT_EQ(times[f], std::stod(row[0])) << method << " frame " << f;
      Eigen::VectorXd q(model.numJoints());
      for (int i = 0; i < q.size(); ++i) q[i] = std::stod(row[csv.column("q" + std::to_string(i))]);
      forwardKinematics(model, kin, q);
      for (std::size_t l = 0; l < links; ++l) {
        const float* p = &poses[(f * links + l) * 7];
        const Eigen::Isometry3d& X = kin.linkPoses()[l];
        EXPECT_LT((Eigen::Vector3d(p[0], p[1], p[2]) - X.translation()).norm(), 1e-6) << method << " frame " << f;
        const Eigen::Quaterniond quat(p[6], p[3], p[4], p[5]);
        EXPECT_LT(Eigen::AngleAxisd(quat.toRotationMatrix().transpose() * X.linear()).angle(), 1e-5);
      }
      // A link is marked only while the step's binding families include a safety row.
      const bool obstacle_binds = row[csv.column("binding")].find("obstacle") != std::string::npos;
      bool any = false;
      for (std::size_t l = 0; l < links; ++l) any = any || binding[f * links + l] != 0;
      EXPECT_EQ(any, obstacle_binds) << method << " frame " << f << ": " << row[csv.column("binding")];
      binding_frames += any;
      // The witnesses: the nearest within reach, at most kMaxViewWitnesses, each segment as long as its distance.
      const std::uint32_t n = offsets[f + 1] - offsets[f];
      EXPECT_LE(n, static_cast<std::uint32_t>(kMaxViewWitnesses));
      witness_frames += n > 0;
      double previous = -1e9;
      for (std::uint32_t k = offsets[f]; k < offsets[f + 1]; ++k) {
        const float* w = &witnesses[k * 8];
        const double d = w[6];
        EXPECT_LE(d, s.controller.vpcm.reach() + 1e-6);
        EXPECT_GE(d, previous) << "nearest first";
        previous = d;
        EXPECT_NEAR((Eigen::Vector3d(w[0], w[1], w[2]) - Eigen::Vector3d(w[3], w[4], w[5])).norm(), std::abs(d), 2e-6);
        EXPECT_GE(w[7], 0);
        EXPECT_LT(w[7], static_cast<float>(links));
      }
      for (std::size_t l = 0; l < links; ++l) {  // a marked link has a pair within reach
        if (!binding[f * links + l]) continue;
        bool near = false;
        for (std::uint32_t k = offsets[f]; k < offsets[f + 1]; ++k) near = near || witnesses[k * 8 + 7] == static_cast<float>(l);
        EXPECT_TRUE(near) << method << " frame " << f << ": link " << l << " binds with no pair near";
      }
      if (n > 0) {  // the nearest pair is the row's min_distance
        EXPECT_NEAR(witnesses[offsets[f] * 8 + 6], std::stod(row[csv.column("min_distance")]), 1e-6);
      }
    }
  }
  EXPECT_GT(binding_frames, 0) << "irk's rows bind while the ball passes";
  EXPECT_GT(witness_frames, 100);
  // The ball moves (a pose a frame, where its motion puts it); the table stands still.
  ASSERT_EQ(data["obstacles"].size(), 2u);
  const auto ball = typed<float>(data["obstacles"][0]["poses"]);
  const auto times = typed<double>(data["times"]);
  ASSERT_EQ(ball.size(), times.size() * 7);
  for (std::size_t f = 0; f < times.size(); ++f) {
    EXPECT_NEAR(ball[f * 7], 0.2 - 0.15 * times[f], 1e-6);
  }
  EXPECT_TRUE(data["obstacles"][1].contains("pose"));
  EXPECT_FALSE(data["obstacles"][1].contains("poses"));
}

TEST_F(ViewPage, ANameThatLooksLikeMarkupStaysInsideTheData) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  std::string text = readFile(test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml");
  const std::string prefix = "a</script><script>alert(1)</script> & <b>";
  text.replace(text.find("name: irk7_moving_sphere"), std::strlen("name: irk7_moving_sphere"),
               "name: \"" + prefix + "\\xff\"");
  for (std::size_t at; (at = text.find("../../robots")) != std::string::npos;) {
    text.replace(at, std::strlen("../../robots"), test::projectDir() + "/robots");
  }
  const fs::path file = dir / "markup.yaml";
  std::ofstream(file) << text;
  const auto r = irk({"run", file.string(), "-o", (dir / "out").string(), "--duration", "0.2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = readFile(dir / "out" / "view.html");
  EXPECT_EQ(count(page, "</script>"), 2u);
  EXPECT_THAT(page, HasSubstr("<title>a&lt;/script>&lt;script>alert(1)&lt;/script> &amp; &lt;b>"));
  const json data = pageData(page);
  EXPECT_EQ(data["title"].get<std::string>(), prefix + "\u00ff");
}

// convex_parts draws each link's parts: irk7's links are primitives, each its own part, drawn as
// the primitive (not its hull on 24-gons, a mesh).
TEST_F(ViewPage, InspectHtmlDrawsTheConvexParts) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  const std::string urdf = test::projectDir() + "/robots/irk7/irk7.urdf";
  const fs::path html = dir / "parts.html";
  const auto r = irk({"inspect", urdf, "--html", html.string(), "--link-geometry", "convex_parts"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json data = pageData(readFile(html));
  EXPECT_EQ(data["link_geometry"], "convex_parts");
  int parts = 0;
  for (const json& link : data["robot_links"]) {
    for (const json& shape : link["collision"]) {
      EXPECT_NE(shape["type"], "mesh") << shape.dump();
      ++parts;
    }
  }
  EXPECT_GE(parts, 8);
}

TEST_F(ViewPage, InspectHtmlKeepsTheOutputRules) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  const std::string urdf = test::projectDir() + "/robots/irk7/irk7.urdf";
  const fs::path html = dir / "robot.html";
  auto r = irk({"inspect", urdf, "--html", html.string(), "--link-geometry", "convex"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("wrote " + html.string()));
  const json data = pageData(readFile(html));
  EXPECT_EQ(data["kind"], "inspect");
  EXPECT_EQ(data["link_geometry"], "convex");
  int hulls = 0;
  for (const json& link : data["robot_links"]) hulls += static_cast<int>(link["collision"].size());
  EXPECT_GE(hulls, 8);
  // Again: refused without --force, replaced with it.
  r = irk({"inspect", urdf, "--html", html.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("exists already, written by irk (use --force to replace it)"));
  EXPECT_EQ(irk({"inspect", urdf, "--html", html.string(), "--force"}).exit_code, 0);
  // A file irk did not write is never replaced; a folder or a missing folder is refused.
  const fs::path mine = dir / "notes.html";
  std::ofstream(mine) << "<html>my notes</html>";
  r = irk({"inspect", urdf, "--html", mine.string(), "--force"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("was not written by irk"));
  EXPECT_EQ(readFile(mine), "<html>my notes</html>");
  r = irk({"inspect", urdf, "--html", (dir / "nowhere" / "x.html").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("does not exist"));
  r = irk({"inspect", urdf, "--html", dir.string() + "/"});
  EXPECT_EQ(r.exit_code, 2);
  // The URDF itself is an input: never an output.
  r = irk({"inspect", urdf, "--html", urdf, "--force"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
}

TEST_F(ViewPage, AVisualMeshMissingOrUnreadableIsDrawnFromTheCollisionElementsAndSaid) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  std::ofstream(dir / "bad.stl") << "this is not a mesh\n";
  const fs::path urdf = dir / "two.urdf";
  std::ofstream(urdf) << R"(<robot name="two">
  <link name="base"><visual><geometry><mesh filename="gone.dae"/></geometry></visual>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="arm"><visual><geometry><mesh filename="bad.stl"/></geometry></visual>
    <collision><geometry><cylinder radius="0.03" length="0.4"/></geometry></collision></link>
</robot>)";
  const auto r = irk({"inspect", urdf.string(), "--html", (dir / "two.html").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("note: link 'base': visual mesh 'gone.dae' not found: its collision elements are drawn instead"));
  EXPECT_THAT(r.out, HasSubstr("note: link 'arm': visual mesh 'bad.stl' unreadable ("));
  const json data = pageData(readFile(dir / "two.html"));
  ASSERT_EQ(data["notes"].size(), 2u);
  EXPECT_EQ(data["robot_links"][0]["visual"][0]["type"], "box");
  EXPECT_EQ(data["robot_links"][1]["visual"][0]["type"], "cylinder");
}

TEST_F(ViewPage, AVisualMeshTheViewerReadsIsAnInputNoOutputMayReplace) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  const std::string ur5 = test::projectDir() + "/data/scenarios/shared_ur5_circle.yaml";
  if (!fs::exists(test::sharedDir() + "/robots/ur5")) GTEST_SKIP() << "no shared folder at " << test::sharedDir();
  const Scenario s = readScenario(ur5);
  std::string visual;
  for (const Link& link : s.model->links()) {
    for (const VisualElement& v : link.visuals) {
      if (!v.geometry.mesh_path.empty() && visual.empty()) visual = v.geometry.mesh_path;
    }
  }
  ASSERT_FALSE(visual.empty()) << "the UR5 has visual meshes";
  EXPECT_NE(std::find(s.inputs.begin(), s.inputs.end(), visual), s.inputs.end()) << visual;
  const std::vector<std::string> meshes = meshFiles(*s.model);
  EXPECT_NE(std::find(meshes.begin(), meshes.end(), visual), meshes.end());
  // inspect --html onto that mesh: refused, the mesh untouched.
  const std::string before = readFile(visual);
  const auto r = irk({"inspect", test::sharedDir() + "/robots/ur5/ur5_robot.urdf", "--html", visual, "--force"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(": is an input (" + visual + ")"));
  EXPECT_EQ(readFile(visual), before);
}

TEST_F(ViewPage, AReplayShowsTheCloudOfEachFrame) {
  if (!viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  const std::string clouds = test::sharedDir() + "/pointclouds/pcl_grabber_sequence";
  if (!fs::exists(clouds)) GTEST_SKIP() << "no shared folder at " << test::sharedDir() << " (the recorded clouds)";
  const fs::path out = dir / "replay";
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds", clouds, "--pose",
                      "-0.5,0,2.0,3.14159265,0,0", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json data = pageData(readFile(out / "view.html"));
  const std::size_t maps = data["replay_clouds"].size();
  EXPECT_GE(maps, 3u);  // the sequence's frames (each method starts from an empty map again)
  for (const json& c : data["replay_clouds"]) EXPECT_GT(typed<float>(c["points"]).size(), 0u);
  for (const json& m : data["methods"]) {
    const auto index = typed<std::int32_t>(m["clouds"]);
    ASSERT_EQ(index.size(), typed<double>(m["times"]).size());
    std::int32_t last = -1;
    for (std::int32_t k : index) {
      EXPECT_GE(k, last) << "frames move forward through the maps";
      EXPECT_LT(k, static_cast<std::int32_t>(maps));
      last = k;
    }
  }
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// A replay of more maps than a page holds: the first kMaxViewClouds are kept, the rest counted,
// and the time of the first map not kept is known (the page and the output say it).
TEST(ViewRecorder, AReplayOfMoreMapsThanAPageHoldsSaysFromWhenItShowsAnOldOne) {
  const Scenario s = readScenario(test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml");
  std::shared_ptr<const geometry::OccupancyMap> live;
  ViewRecorder recorder(s, 100000, [&] { return live; });
  ASSERT_EQ(recorder.stride(), 34);  // 100000 steps in at most 3000 frames
  LogRow row;
  row.q = Eigen::VectorXd::Zero(s.model->numJoints());
  row.qdot = row.q;
  const std::size_t maps = kMaxViewClouds + 7;
  for (std::size_t k = 0; k < maps; ++k) {
    auto map = std::make_shared<geometry::OccupancyMap>();
    geometry::PointCloud cloud;
    cloud.points.push_back(Eigen::Vector3f(0.1f * static_cast<float>(k % 10), 0.0f, 1.0f));
    map->insert(cloud);
    live = map;
    for (int step = 0; step < 34; ++step, row.t += 0.001) recorder.add(0, row);
  }
  EXPECT_EQ(recorder.clouds().size(), kMaxViewClouds);
  EXPECT_EQ(recorder.droppedClouds(), 7);
  EXPECT_NEAR(recorder.firstDroppedCloud(), 0.001 * 34 * kMaxViewClouds, 1e-9);
  const auto& frames = recorder.methods().at(0).frames;
  ASSERT_EQ(frames.size(), maps);
  EXPECT_EQ(frames.back().cloud, static_cast<int>(kMaxViewClouds) - 1);
  EXPECT_EQ(frames[10].cloud, 10);
}

}  // namespace
}  // namespace irk
