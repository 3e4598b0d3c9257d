// irk run over a list of values (a sweep), through the binary: a run folder per value whose
// summary.json says the value, a sweep.json that holds what each run's summary says, and on the
// head-on scenario the direction the README's analysis gives (latency and a sluggish servo lower
// irk's MuJoCo clearance).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

namespace fs = std::filesystem;

const std::string kHeadOn = test::projectDir() + "/data/scenarios/irk7_headon.yaml";

nlohmann::json readJson(const fs::path& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

// A fresh folder for one test's output.
fs::path freshFolder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("irk_sweep_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

// Runs the sweep and returns its sweep.json.
nlohmann::json sweep(const fs::path& out, std::vector<std::string> args) {
  std::vector<std::string> all = {"run", kHeadOn, "-o", out.string()};
  all.insert(all.end(), args.begin(), args.end());
  const test::CommandResult r = test::irk(all);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return nlohmann::json::object();
  return readJson(out / "sweep.json");
}

// Every run of a sweep is an ordinary run folder saying its value, and sweep.json holds what each
// run's summary.json says of each method's physics.
void expectRunsMatch(const fs::path& out, const nlohmann::json& table, const std::string& stem,
                     const std::string& plant_key, const std::vector<double>& values) {
  ASSERT_EQ(table["values"].size(), values.size());
  ASSERT_EQ(table["runs"].size(), values.size());
  std::vector<std::string> names = {".irk-output", "sweep.json", "sweep.png"};
  for (std::size_t k = 0; k < values.size(); ++k) {
    const nlohmann::json& run = table["runs"][k];
    EXPECT_EQ(run["value"].get<double>(), values[k]);
    EXPECT_EQ(table["values"][k].get<double>(), values[k]);
    const std::string folder = run["folder"].get<std::string>();
    EXPECT_EQ(folder.rfind(stem + "_", 0), 0u) << folder;
    names.push_back(folder);
    for (const char* file : {".irk-output", "summary.json", "irk.csv", "dls.csv", "plots"})
      EXPECT_TRUE(fs::exists(out / folder / file)) << folder << "/" << file;
    const nlohmann::json summary = readJson(out / folder / "summary.json");
    EXPECT_EQ(summary["plant"][plant_key].get<double>(), values[k]) << folder;
    ASSERT_EQ(run["methods"].size(), summary["methods"].size());
    for (const auto& [method, metrics] : summary["methods"].items()) {
      const nlohmann::json& said = run["methods"][method];
      for (const char* key : {"min_clearance", "contacts", "contact_steps", "max_penetration", "tracking_error_rms",
                              "tracking_error_max"})
        EXPECT_EQ(said[key], metrics["physics"][key]) << folder << " " << method << " " << key;
      EXPECT_EQ(said["model_min_clearance"], metrics["min_clearance"]) << folder << " " << method;
    }
  }
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(out)) found.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, names);
}

TEST(Sweep, LatencyWritesOneRunPerValueAndASweepJsonThatMatchesThem) {
  const fs::path out = freshFolder("latency");
  const nlohmann::json table = sweep(out, {"--latency", "0,3,7", "--duration", "0.2", "--methods", "irk,dls"});
  EXPECT_EQ(table["swept"], "latency");
  EXPECT_EQ(table["methods"], nlohmann::json::array({"irk", "dls"}));
  expectRunsMatch(out, table, "latency", "command_latency", {0, 3, 7});
  fs::remove_all(out);
}

TEST(Sweep, VelocityGainWritesOneRunPerValueAndASweepJsonThatMatchesThem) {
  const fs::path out = freshFolder("gain");
  const nlohmann::json table = sweep(out, {"--velocity-gain", "20,0.5", "--duration", "0.2", "--methods", "irk,dls"});
  EXPECT_EQ(table["swept"], "velocity_gain");
  expectRunsMatch(out, table, "velocity_gain", "velocity_gain", {20, 0.5});
  fs::remove_all(out);
}

// The minimum MuJoCo clearance of `method` at each value of a sweep.
std::vector<double> clearances(const nlohmann::json& table, const std::string& method) {
  std::vector<double> out;
  for (const auto& run : table["runs"]) out.push_back(run["methods"][method]["min_clearance"].get<double>());
  return out;
}

// The rows assume the measured state is now: with 16 cycles (32 ms) of command latency the arm
// closes on the 1 m/s ball for that long after irk told it to back off, and irk's clearance falls
// below d_S; at latency 0 irk keeps d_S (less MuJoCo's geometry against irk's, a few mm) and touches
// nothing. The plain QP meets the ball at both.
TEST(Sweep, OnTheHeadOnScenarioLatencyLowersIrksClearance) {
  const fs::path out = freshFolder("headon");
  const nlohmann::json table = sweep(out, {"--latency", "0,16", "--methods", "irk,irk_plain"});
  ASSERT_EQ(table["runs"].size(), 2u);
  const double d_s = table["safety_distance"].get<double>();
  const std::vector<double> irk = clearances(table, "irk");
  EXPECT_GE(irk[0], d_s - 0.003);
  EXPECT_EQ(table["runs"][0]["methods"]["irk"]["contacts"], 0);
  EXPECT_LT(irk[1], irk[0] - 0.01);
  EXPECT_LT(irk[1], d_s - 0.003);
  for (const auto& run : table["runs"]) EXPECT_GT(run["methods"]["irk_plain"]["contacts"].get<int>(), 0);
  fs::remove_all(out);
}

// A sluggish velocity servo (gain 10/s: a lag of 0.1 s) acts as a latency does.
TEST(Sweep, OnTheHeadOnScenarioASluggishServoLowersIrksClearance) {
  const fs::path out = freshFolder("headon_gain");
  const nlohmann::json table = sweep(out, {"--velocity-gain", "10,200", "--methods", "irk"});
  ASSERT_EQ(table["runs"].size(), 2u);
  const std::vector<double> irk = clearances(table, "irk");
  EXPECT_LT(irk[0], irk[1] - 0.01);
  fs::remove_all(out);
}

}  // namespace
}  // namespace irk
