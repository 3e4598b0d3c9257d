// Probes of what irk may replace and where it writes, through the real binary: --force replaces a
// folder only when it holds nothing but the files irk listed in its marker; file markers count only
// where the README puts them; a NAME.partial is irk's unfinished folder only by irk's own marks; the
// lock file's name is never taken from a user; options that said one thing and meant another; long
// names for every file door; a small run on a small file system. (Concurrent writers: output_test.)

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "irk/scenario/view.hpp"
#include "support/probe_support.hpp"

namespace irk {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace irk::probe;

// The marker of a result written before irk listed its files in it.
inline Setup oldMarker(const std::string& folder) {
  return [=](Sandbox& b) { b.write(folder + "/.irk-output", "irk run\nThis folder was written by irk; `irk run --force` may replace it.\n"); };
}
inline Setup file(const std::string& name, const std::string& text) {
  return [=](Sandbox& b) { b.write(name, text); };
}

std::vector<Refused> refusedProbes() {
  std::vector<Refused> p;
  const std::vector<std::string> force_res = {"run", "@base.yaml", "-o", "@res", "--force"};
  // --- What --force may delete: nothing but the files irk listed.
  p.push_back({"a user's notebook saved into an irk result", force_res, {"res: holds notes.ipynb", "irk did not write"},
               both(result("res"), file("res/notes.ipynb", "{}\n"))});
  p.push_back({"a file of irk's the user changed", force_res, {"summary.json", "changed after irk wrote it"},
               both(result("res"), [](Sandbox& b) { std::ofstream(b.path("res/summary.json"), std::ios::app) << " "; })});
  p.push_back({"a user's folder inside an irk result's plots", force_res, {"plots/mine", "irk did not write"},
               both(result("res"), [](Sandbox& b) { fs::create_directories(b.path("res/plots/mine")); })});
  p.push_back({"a link inside an irk result", force_res, {"data", "irk did not write"},
               both(result("res"), [](Sandbox& b) { fs::create_symlink(b.path("work/mine.txt"), b.path("res/data")); })});
  p.push_back({"a file with a line break in its name in an irk result", force_res, {"a\\x0ab", "irk did not write"},
               both(result("res"), file("res/a\nb", "mine\n"))});
  p.push_back({"a FIFO in an irk result", force_res, {"pipe", "irk writes only files and folders"},
               both(result("res"), fifo("res/pipe"))});
  p.push_back({"a user's file named as irk names its files, in an irk result", force_res, {"dls.csv", "irk did not write"},
               both(result("res"), file("res/dls.csv", "t,q0\n"))});
  // A marker without a list (an irk before it): only the names irk gives its outputs are irk's.
  p.push_back({"an old irk result holding a user's notes", force_res, {"notes.txt", "lists no files"},
               both(both(result("res"), oldMarker("res")), file("res/notes.txt", "mine\n"))});
  p.push_back({"an old irk result holding a CSV that no method writes", force_res, {"mydata.csv", "lists no files"},
               both(both(result("res"), oldMarker("res")), file("res/mydata.csv", "1,2\n"))});
  // --- NAME.partial: irk's unfinished folder only with irk's marker and INCOMPLETE in it.
  p.push_back({"a complete result named NAME.partial", force_res, {"res.partial", "complete result", "irk leaves it"},
               result("res.partial")});
  p.push_back({"an unfinished folder of irk's holding a user's file", force_res, {"res.partial holds notes.txt"},
               [](Sandbox& b) {
                 result("res")(b);
                 fs::rename(b.path("res"), b.path("res.partial"));
                 b.write("res.partial/INCOMPLETE", "interrupted\n");
                 b.write("res.partial/notes.txt", "mine\n");
               }});
  p.push_back({"an unfinished folder of irk's named as the output", {"run", "@base.yaml", "-o", "@res.partial", "--force"},
               {"res.partial: holds INCOMPLETE", "unfinished"}, [](Sandbox& b) {
                 result("res")(b);
                 fs::rename(b.path("res"), b.path("res.partial"));
                 b.write("res.partial/INCOMPLETE", "irk run was interrupted\n");
               }});
  // --- The lock file's name is irk's only when irk's lock file is there.
  p.push_back({"a user's file at the lock file's name", {"run", "@base.yaml", "-o", "@res"}, {".res.irk-lock", "not irk's lock file"},
               file(".res.irk-lock", "my notes\n")});
  p.push_back({"a link at the lock file's name", {"run", "@base.yaml", "-o", "@res"}, {".res.irk-lock", "not irk's lock file"},
               [](Sandbox& b) { fs::create_symlink(b.path("work/mine.txt"), b.path(".res.irk-lock")); }});
  p.push_back({"a folder at the lock file's name", {"tune", "@base.yaml", "-o", "@p.yaml"}, {".p.yaml.irk-lock", "not irk's lock file"},
               [](Sandbox& b) { fs::create_directories(b.path(".p.yaml.irk-lock")); }});
  // --- File markers count where the README says: a tune file starts with its line.
  p.push_back({"tune -o notes with the tune marker on their third line", {"tune", "@base.yaml", "-o", "@notes.yaml", "--force"},
               {"notes.yaml", "not written by irk"}, file("notes.yaml", "my notes\n\n# written by irk tune\n")});
  p.push_back({"tune -o a file whose first line only begins like the marker", {"tune", "@base.yaml", "-o", "@n.yaml", "--force"},
               {"n.yaml", "not written by irk"}, file("n.yaml", "# written by irk tuners, not irk\n")});
  p.push_back({"soak --json a text quoting the soak marker", {"soak", "@base.yaml", "--cycles", "100", "--json", "@n.txt", "--force"},
               {"n.txt", "not written by irk"}, file("n.txt", "irk writes \"written_by\": \"irk soak\" into its reports\n")});
  p.push_back({"soak --json a JSON with the marker below the top", {"soak", "@base.yaml", "--cycles", "100", "--json", "@n.json", "--force"},
               {"n.json", "not written by irk"}, file("n.json", "{\"mine\": {\"written_by\": \"irk soak\"}}\n")});
  p.push_back({"inspect --html a user's page quoting the viewer's format",
               {"inspect", "@robot/planar4.urdf", "--html", "@n.html", "--force"}, {"n.html", "not written by irk"},
               file("n.html", "<!DOCTYPE html>\n<p>irk pages hold \"format\": \"irk-view 1\"</p>\n")});
  // --- Options that meant something other than they said.
  p.push_back({"replay --stale-after 0", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--stale-after", "0"},
               {"--stale-after 0", "(0, 3600]"}});
  for (const char* jobs : {"1.5", "2.0", "1e1", "3x"}) {
    p.push_back({std::string("run --jobs ") + jobs, {"run", "@base.yaml", "-o", "@out", "--jobs", jobs},
                 {"--jobs", jobs, "not a whole number"}});
  }
  p.push_back({"tune --jobs 0.5", {"tune", "@base.yaml", "-o", "@p.yaml", "--jobs", "0.5"}, {"--jobs", "not a whole number"}});
  return p;
}

class ProbeOutputRefused : public ::testing::TestWithParam<Refused> {};

TEST_P(ProbeOutputRefused, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) {
  if (GetParam().args[0] == "inspect" && !viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer";
  expectRefused(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Hostile, ProbeOutputRefused, ::testing::ValuesIn(refusedProbes()), probeTestName);

// What the sandbox holds before any probe writes (Sandbox), sorted.
const std::vector<std::string> kSandboxEntries = {"base.yaml", "cloud.xyz", "clouds", "mesh.obj", "robot", "work"};

std::vector<std::string> with(std::vector<std::string> names, const std::string& more) {
  names.push_back(more);
  std::sort(names.begin(), names.end());
  return names;
}

// A result of an irk before the list: its files have the names irk gives its outputs, so --force
// replaces it, and the new marker lists the new files. Files of irk's that the user deleted are no
// obstacle either way.
TEST(ProbeOutput, AnOldResultWithOnlyIrksNamesIsReplacedWithForceAndSoIsOneMissingFiles) {
  Sandbox box;
  result("res")(box);
  oldMarker("res")(box);
  fs::remove(box.root / "res/plots/rung.png");
  auto r = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force", "--duration", "0.02"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string marker = readFile(box.root / "res/.irk-output");
  EXPECT_THAT(marker, HasSubstr("\nfile "));
  EXPECT_THAT(marker, HasSubstr(" summary.json\n"));
  fs::remove(box.root / "res/plots/joint_velocities.png");
  fs::remove(box.root / "res/summary.json");
  r = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(box.root / "res/plots/joint_velocities.png"));
  EXPECT_NE(readFile(box.root / "res/.irk-output"), marker);
  EXPECT_EQ(namesIn(box.root), with(kSandboxEntries, "res"));
}

// A legal name of 250 bytes for every file door: written, and nothing else left beside it (the
// temporary file and the lock file get shortened names with a hash).
TEST(ProbeOutput, ALegal250ByteNameIsWrittenByEveryFileDoor) {
  const std::string name(250, 'f');
  struct Case {
    std::vector<std::string> args;
    const char* starts;
  };
  std::vector<Case> cases = {
      {{"tune", "@base.yaml", "-o", "@" + name, "--iterations", "1", "--duration", "0.02"}, "# written by irk tune"},
      {{"soak", "@base.yaml", "--cycles", "100", "--json", "@" + name}, "{"}};
  if (viewerAvailable()) cases.push_back({{"inspect", "@robot/planar4.urdf", "--html", "@" + name}, "<!DOCTYPE html>"});
  for (const Case& c : cases) {
    Sandbox box;
    const auto r = irkIn(box, c.args);
    EXPECT_NE(r.exit_code, 2) << c.args[0] << ": " << r.err;
    EXPECT_EQ(readFile(box.root / name).rfind(c.starts, 0), 0u) << c.args[0];
    EXPECT_EQ(namesIn(box.root), with(kSandboxEntries, name)) << c.args[0];
  }
}

// The free-space check is in proportion to what the run writes: a small run fits a file system of
// 8 MiB (it was refused against a fixed 12 MiB). Needs a tmpfs mount (root).
TEST(ProbeOutput, ASmallRunFitsAnEightMiBFileSystem) {
  Sandbox box;
  const fs::path small = box.root / "small";
  fs::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=8m") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs of 8 MiB here (" << std::strerror(errno) << "): needs root";
  }
  const auto r = irkIn(box, {"run", "@base.yaml", "-o", "@small/res"});
  const auto size = [&] {
    std::uintmax_t bytes = 0;
    for (const auto& e : fs::recursive_directory_iterator(small)) bytes += e.is_regular_file() ? e.file_size() : 0;
    return bytes;
  }();
  ::umount(small.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(size, 4u << 20);  // what it wrote: well below the file system
}

}  // namespace
}  // namespace irk
