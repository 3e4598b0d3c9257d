// Probes of the numbers given on the command line: every number option is read by one parser
// (apps/commands/number_options.hpp), so each takes and refuses the same texts with one line naming
// the option and the text as typed; and a --stale-after below one control period is refused.

#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

Refused replay(const std::string& name, std::vector<std::string> extra, std::vector<std::string> culprit) {
  std::vector<std::string> args = {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, std::move(args), std::move(culprit)};
}

Refused soak(const std::string& name, std::vector<std::string> extra, std::vector<std::string> culprit) {
  std::vector<std::string> args = {"soak", "@base.yaml"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, std::move(args), std::move(culprit)};
}

std::vector<Refused> numberProbes() {
  return {
      // A map is a step old at best: a limit below dt braked at every step without a word.
      replay(
          "--stale-after 1e-300", {"--stale-after", "1e-300"},
          {"--stale-after 1e-300: shorter than one control period", "controller.dt 0.001 s", "expected at least dt"}),
      replay("--stale-after half a step", {"--stale-after", "0.0005"}, {"--stale-after 0.0005", "controller.dt 0.001"}),
      // Not numbers, each named with its text (CLI11 said "Could not convert", or took them).
      replay("--rate 1e", {"--rate", "1e"}, {"--rate '1e': expected a number"}),
      replay("--rate a hex float", {"--rate", "0x1p3"}, {"--rate '0x1p3': expected a number"}),
      // --resolution is a cloud's resolution: the range and words of the one table.
      replay("--resolution 2", {"--resolution", "2"}, {"--resolution: expected a value in [0.001, 1], got 2"}),
      replay("--resolution with a unit", {"--resolution", "2cm"}, {"--resolution '2cm': expected a number"}),
      replay("--stale-after with a space after", {"--stale-after", "1 "}, {"--stale-after '1 ': expected a number"}),
      // Beyond a double: named as typed (1e-400 was "--duration 0: ...").
      replay("--duration 1e-400", {"--duration", "1e-400"}, {"--duration '1e-400': expected a number a double holds"}),
      replay("--rate 1e400", {"--rate", "1e400"}, {"--rate '1e400': expected a number a double holds"}),
      replay("--duration with a space before", {"--duration", " 1"}, {"--duration ' 1': expected a number"}),
      soak("--acceleration a hex float", {"--acceleration", "0x1p3"}, {"--acceleration '0x1p3': expected a number"}),
      soak("--acceleration with a space before", {"--acceleration", " 1"}, {"--acceleration ' 1': expected a number"}),
      soak("--jerk empty", {"--jerk", ""}, {"--jerk"}),
      // Whole numbers: a space, a hex number or a fraction is not one; one out of range is named
      // as typed (it was named clamped: --cycles 9223372036854775807).
      soak("--cycles with a space before", {"--cycles", " 1000"}, {"--cycles ' 1000': not a whole number"}),
      soak("--cycles with a space after", {"--cycles", "1000 "}, {"--cycles '1000 ': not a whole number"}),
      soak("--cycles in hex", {"--cycles", "0x100"}, {"--cycles '0x100': not a whole number"}),
      soak("--cycles 99999999999999999999", {"--cycles", "99999999999999999999"},
           {"--cycles '99999999999999999999': expected a whole number from 100 to 100000000"}),
      soak("--cycles 1e3", {"--cycles", "1e3"},
           {"--cycles '1e3': not a whole number: expected one from 100 to 100000000"}),
      soak("--cycles 2.0", {"--cycles", "2.0"}, {"--cycles '2.0': not a whole number"}),
      soak("--seed -1", {"--seed", "-1"}, {"--seed '-1': expected a whole number from 0 to 4294967295"}),
      soak("--seed 4294967296", {"--seed", "4294967296"}, {"--seed '4294967296': expected a whole number"}),
      {"--iterations 1.5",
       {"tune", "@base.yaml", "-o", "@p.yaml", "--iterations", "1.5"},
       {"--iterations '1.5': not a whole number: expected one from 1 to 1000"}},
      {"--max-steps 10000000000000000",
       {"run", "@base.yaml", "-o", "@out", "--max-steps", "10000000000000000"},
       {"--max-steps '10000000000000000': expected a whole number from 1 to 1125899906842624"}},
      {"--seconds 1e", {"bench", "--seconds", "1e"}, {"--seconds '1e': expected a number"}},
      // The lists of numbers read each item as the options read a number (strtod took hex floats
      // and 'inf' spelled any way).
      replay("--pose with a hex float", {"--pose", "0x1p-2,0,0,0,0,0"},
             {"--pose: item 1: expected a finite number, got '0x1p-2'"}),
      {"--q with a unit",
       {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--q", "0,1rad,0,0"},
       {"--q: item 2: expected a finite number, got '1rad'"}},
  };
}

class NumberProbe : public ::testing::TestWithParam<Refused> {};

TEST_P(NumberProbe, IsRefusedNamingTheOptionAndTheText) {
  expectRefused(GetParam());
  Sandbox box;
  EXPECT_THAT(irkIn(box, GetParam().args).err, Not(HasSubstr("Could not convert"))) << "CLI11's words";
}

INSTANTIATE_TEST_SUITE_P(Numbers, NumberProbe, ::testing::ValuesIn(numberProbes()), probeTestName);

// What the help writes is taken: whole numbers in digits (--max-steps 20000000, the default), times
// with an exponent or a sign, and a --stale-after of exactly one control period.
TEST(ProbeNumbers, NumbersAsTheHelpWritesThemAreTaken) {
  Sandbox box;
  const auto run = irkIn(box, {"run", "@base.yaml", "-o", "@out", "--max-steps", "20000000", "--duration", "2e-2"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const auto soak = irkIn(box, {"soak", "@base.yaml", "--cycles", "+100", "--seed", "7", "--acceleration", "1.5e1"});
  EXPECT_NE(soak.exit_code, 2) << soak.err;  // its numbers were taken (the verdict is the soak's)
  EXPECT_THAT(soak.out, HasSubstr("100 cycles"));
  const auto replay =
      irkIn(box, {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@replayed", "--stale-after", "0.001"});
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  const auto inspect = irkIn(box, {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--q", " 0, .1,-1e-1 ,+0"});
  EXPECT_EQ(inspect.exit_code, 0) << inspect.err;
}

}  // namespace
}  // namespace irk::probe
