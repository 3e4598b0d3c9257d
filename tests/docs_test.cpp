// docs/scenario.md describes every key the scenario and joint-limits readers accept, and every
// value of their choices: the keys are taken from the readers' source (and the range table they
// read numbers with), so a new key without its line in the documentation fails here.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "support/test_support.hpp"

namespace irk {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The key names a reader's source asks its YAML maps for, and the values its choices list.
std::set<std::string> keysOf(const std::string& source) {
  std::set<std::string> keys;
  const std::regex accessor(R"re(\.(?:number|integer|boolean|text|texts|choice|vector|path|map|maps|has|node)\("([a-z_0-9]+)")re");
  const std::regex tunable(R"re(tunable\(\w+, "([a-z_0-9]+)")re");
  const std::regex compared(R"re(key == "([a-z_0-9]+)")re");
  // The range table's entries: {"ControllerOptions.dt", "controller.dt", ...} (the key after the last '.').
  const std::regex ranged(R"re(OptionRange \w+\{"[\w.]+",\s*"(?:[a-z_\[\]]+\.)+([a-z_0-9]+)")re");
  const std::regex choices(R"re(choice\("[a-z_0-9]+", "[a-z_0-9]*", \{([^}]*)\}\))re");
  const std::regex shape_keys(R"re(\{"([a-z_]+)", \{((?:"[a-z_]+"(?:, )?)+)\}\})re");
  const std::regex quoted(R"re("([a-z_0-9]+)")re");
  for (const std::regex& r : {accessor, tunable, compared, ranged}) {
    for (auto it = std::sregex_iterator(source.begin(), source.end(), r); it != std::sregex_iterator(); ++it) {
      keys.insert((*it)[1]);
    }
  }
  for (const std::regex& r : {choices, shape_keys}) {
    for (auto it = std::sregex_iterator(source.begin(), source.end(), r); it != std::sregex_iterator(); ++it) {
      const std::string list = it->str();
      for (auto q = std::sregex_iterator(list.begin(), list.end(), quoted); q != std::sregex_iterator(); ++q) {
        keys.insert((*q)[1]);
      }
    }
  }
  return keys;
}

TEST(Docs, ScenarioMdNamesEveryKeyAndChoiceTheReadersAccept) {
  const std::string doc = readText(test::projectDir() + "/docs/scenario.md");
  ASSERT_FALSE(doc.empty());
  std::set<std::string> keys;
  for (const char* file :
       {"/scenario/src/scenario.cpp", "/scenario/src/scenario_perception.cpp", "/scenario/src/joint_limits_file.cpp",
        "/libirk/include/irk/option_ranges.hpp"}) {
    const std::set<std::string> found = keysOf(readText(test::projectDir() + file));
    ASSERT_GT(found.size(), 5u) << file;
    keys.insert(found.begin(), found.end());
  }
  // The scan does find the keys of every section (a broken pattern would find none of these).
  for (const char* key : {"urdf", "initial_q", "sigma1", "radius", "hold", "damping", "max_jerk", "ray_casting", "convex"}) {
    EXPECT_TRUE(keys.count(key)) << key;
  }
  for (const std::string& key : keys) {
    EXPECT_NE(doc.find("`" + key + "`"), std::string::npos) << "docs/scenario.md does not describe `" << key << "`";
  }
  // And the readme points there, not outside the repository.
  const std::string readme = readText(test::projectDir() + "/README.md");
  EXPECT_NE(readme.find("docs/scenario.md"), std::string::npos);
  EXPECT_EQ(readme.find("../shared/DESIGN"), std::string::npos);
  EXPECT_EQ(readme.find("DESIGN.md"), std::string::npos);
}

}  // namespace
}  // namespace irk
