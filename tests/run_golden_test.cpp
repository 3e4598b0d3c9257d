// End-to-end tests that the runs' numbers do not move: the golden CSV digests of the shipped
// scenarios, and methods or tune jobs on several threads giving the results of one, bit for bit.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <filesystem>
#include <fstream>

#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using test::irk;

// A CSV cell as the CSV wrote it before it held every digit: a number in 9 significant digits.
std::string nineDigits(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || *end != '\0') return cell;  // text (rung, binding, status, the header)
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// FNV-1a (64 bits) of a CSV's text without its last column (solve_time_us, the only timing one),
// its numbers in 9 significant digits: the digests span the change to round-trip numbers.
std::uint64_t digestWithoutTiming(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::uint64_t h = 0xcbf29ce484222325ull;
  while (std::getline(in, line)) {
    std::string kept;
    std::stringstream cells(line.substr(0, line.rfind(',')));
    std::string cell;
    for (bool first = true; std::getline(cells, cell, ','); first = false) kept += (first ? "" : ",") + nineDigits(cell);
    kept += "\n";
    for (const unsigned char c : kept) h = (h ^ c) * 0x100000001b3ull;
  }
  return h;
}

// The restructuring into kernels, layers and named formulations changed no number: the digests
// were those of the code before it (commit 67fa319, the same compiler and flags). A change of the
// method's numbers updates them deliberately, saying why in its commit: the smoothing of the
// relaxed rungs and of the hard rung's return (docs/method.md, "Smooth commands") changed the
// method's CSVs (irk, irk_plain); the QP's faster kernels (reflections instead of rotations, rows
// read in place) changed their last digits (≤ 1e-13 rad/s in q̇), and the weighted-sum baseline's
// binding column now comes from the QP's bound multipliers instead of the rounding of its clip;
// the voxel index now orders a cell's voxels by their coordinates (ties between equidistant voxels
// no longer depend on how OctoMap pruned the map), which moves irk7_shelf's irk run from step 1023
// on, where one witness of the shelf is thinned away one step later (same clearance to 1 mm);
// irk7_moving_sphere now starts on its circle (its initial_q put the tip 48 mm off it), which
// changes every method's run of it; irk's default jerk limit (½ q̈_max/Δt on a joint without a jerk
// limit of its own, docs/method.md) changes the method's CSVs (irk, irk_plain) of the three, whose
// robots have acceleration limits and no jerk limits; the baselines' do not move.
TEST(GoldenRuns, OutputsAreBitForBitThoseOfTheCodeBeforeTheRestructuringApartFromTiming) {
  namespace fs = std::filesystem;
#if defined(__clang__)
  GTEST_SKIP() << "the digests are of the gcc Release build";
#endif
  const fs::path dir = fs::temp_directory_path() / ("irk_golden_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::map<std::string, std::map<std::string, std::uint64_t>> expected = {
      {"paper_example1",
       {{"dls", 0x0a0920084f5b1b9cull}, {"irk", 0x1ccddc3c7a3cd3b0ull}, {"irk_plain", 0x0ed0c582de407f60ull},
        {"weighted_sum", 0x2165ad5b84e2be43ull}}},
      {"irk7_moving_sphere",
       {{"dls", 0xb4d4a7b8879c5b30ull}, {"irk", 0xdc0d1d5b16609654ull}, {"irk_plain", 0x28145dcfe984d054ull}}},
      {"irk7_shelf", {{"irk", 0x056038f029b3d14full}, {"irk_plain", 0x566a7ad0ec60182cull}}},
  };
  for (const auto& [name, methods] : expected) {
    const fs::path out = dir / name;
    const auto r = irk({"run", test::projectDir() + "/data/scenarios/" + name + ".yaml", "-o", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& [method, digest] : methods) {
      EXPECT_EQ(digestWithoutTiming(out / (method + ".csv")), digest) << name << " " << method;
    }
  }
  fs::remove_all(dir);
}

// The cells of a method's CSV without its timing column (solve_time_us, the last), line by line.
std::string csvWithoutTiming(const fs::path& path) {
  std::ifstream f(path);
  std::string line, out;
  while (std::getline(f, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// summary.json without the solve times (wall-clock figures).
nlohmann::json summaryWithoutTiming(const fs::path& path) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  for (auto& [method, metrics] : j["methods"].items()) metrics.erase("solve_time_us");
  return j;
}

TEST(RunJobs, MethodsOnSeveralThreadsGiveTheSameResultsBitForBitAsOneAfterAnother) {
  const fs::path dir = fs::temp_directory_path() / ("irk_jobs_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string file = test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml";
  std::map<int, test::CommandResult> runs;
  for (int jobs : {1, 3}) {
    const fs::path out = dir / std::to_string(jobs);
    runs[jobs] = irk({"run", file, "-o", out.string(), "--duration", "3", "--jobs", std::to_string(jobs)});
    ASSERT_EQ(runs[jobs].exit_code, 0) << runs[jobs].err;
  }
  EXPECT_THAT(runs[1].out, HasSubstr("running irk ... 3000 steps in"));
  EXPECT_THAT(runs[3].out, HasSubstr("running 3 methods, 3 at a time"));
  EXPECT_THAT(runs[3].out, HasSubstr("ran dls: 3000 steps in"));
  for (const char* method : {"irk", "irk_plain", "dls"}) {
    const std::string one = csvWithoutTiming(dir / "1" / (std::string(method) + ".csv"));
    EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 3001);
    EXPECT_TRUE(one == csvWithoutTiming(dir / "3" / (std::string(method) + ".csv"))) << method;
  }
  EXPECT_EQ(summaryWithoutTiming(dir / "1" / "summary.json"), summaryWithoutTiming(dir / "3" / "summary.json"));
  std::ifstream a(dir / "1" / "view.html"), b(dir / "3" / "view.html");
  const std::string page_one((std::istreambuf_iterator<char>(a)), {}), page_three((std::istreambuf_iterator<char>(b)), {});
  EXPECT_TRUE(page_one == page_three) << "the viewer pages differ";
  // A bad count is refused by name.
  const auto bad = irk({"run", file, "-o", (dir / "0").string(), "--jobs", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--jobs"));
  EXPECT_FALSE(fs::exists(dir / "0"));
  fs::remove_all(dir);
}

TEST(TuneJobs, TheFitOnSeveralThreadsIsTheFitOnOneBitForBit) {
  const fs::path dir = fs::temp_directory_path() / ("irk_tune_jobs_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml";
  std::map<int, std::string> fitted;
  for (int jobs : {1, 2}) {
    const fs::path out = dir / ("p" + std::to_string(jobs) + ".yaml");
    const auto r = irk({"tune", file, "-o", out.string(), "--iterations", "2", "--duration", "1", "--params",
                        "position_gain,sigma2", "--jobs", std::to_string(jobs)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream f(out);
    std::string line, text;
    while (std::getline(f, line)) {
      if (line.find("use with:") == std::string::npos) text += line + "\n";  // that line names the file
    }
    fitted[jobs] = text;
  }
  EXPECT_THAT(fitted[1], HasSubstr("position_gain: "));
  EXPECT_EQ(fitted[1], fitted[2]);
  const auto bad = irk({"tune", file, "-o", (dir / "p0.yaml").string(), "--jobs", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--jobs '0': expected a whole number from 1 to 256")) << "the same words as irk run's --jobs";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace irk
