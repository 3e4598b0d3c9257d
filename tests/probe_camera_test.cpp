// Probes of the camera's door on the command line, irk replay's self-filter: a padding out of the
// range table's [0, 1] m, not a number, or with a unit is one line naming --self-filter and the
// value; a padding of 0 (the bare collision shapes) and of 1 m are taken.

#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

using ::testing::HasSubstr;

Refused replay(const std::string& name, std::vector<std::string> extra, std::vector<std::string> culprit) {
  std::vector<std::string> args = {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, std::move(args), std::move(culprit)};
}

std::vector<Refused> cameraProbes() {
  const std::string range = "--self-filter: expected a value in [0, 1], got ";
  return {
      replay("--self-filter 2", {"--self-filter", "2"}, {range + "2 (m, the padding of the arm's links)"}),
      replay("--self-filter negative", {"--self-filter", "-0.01"}, {range + "-0.01"}),
      replay("--self-filter nan", {"--self-filter", "nan"}, {"--self-filter: expected a finite number, got nan"}),
      replay("--self-filter inf", {"--self-filter", "inf"}, {"--self-filter: expected a finite number, got inf"}),
      replay("--self-filter with a unit", {"--self-filter", "3cm"}, {"--self-filter '3cm': expected a number"}),
      replay("--self-filter empty", {"--self-filter", ""}, {"--self-filter"}),
  };
}

class CameraProbe : public ::testing::TestWithParam<Refused> {};

TEST_P(CameraProbe, IsRefusedNamingTheOptionAndTheValue) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Camera, CameraProbe, ::testing::ValuesIn(cameraProbes()), probeTestName);

// The ends of the range are taken, and the summary says what was applied.
TEST(ProbeCamera, TheEndsOfTheSelfFilterRangeAreTaken) {
  for (const std::string padding : {"0", "1"}) {
    Sandbox box;
    const auto r = irkIn(box, {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--self-filter", padding});
    EXPECT_EQ(r.exit_code, 0) << padding << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("self-filter (padding " + padding + " m)"));
    const std::string summary = readFile(box.path("out") + "/summary.json");
    EXPECT_THAT(summary, HasSubstr("\"padding_m\": " + padding));
  }
}

}  // namespace
}  // namespace irk::probe
