#include "tune.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "interrupt.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/text.hpp"
#include "irk/scenario/tune.hpp"

namespace irk::apps {

namespace {

std::string shortNumber(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

void printTable(const std::vector<TuneRow>& rows, std::ostream& out) {
  out << "\n" << padRight("scenario", 32) << padRight("", 8) << padRight("objective", 11) << padRight("pos rms mm", 12)
      << padRight("ori rms deg", 13) << padRight("jerk rms", 11) << padRight("clearance m", 13) << "off hard rung\n";
  for (const TuneRow& r : rows) {
    for (int k = 0; k < 2; ++k) {
      const TuneTerms& t = k == 0 ? r.before : r.after;
      out << padRight(k == 0 ? r.name + " (" + r.role + ")" : "", 32) << padRight(k == 0 ? "before" : "after", 8)
          << padRight(fixed(t.objective(), 4), 11) << padRight(fixed(1e3 * t.position_rms, 3), 12)
          << padRight(t.orientation_tracked ? fixed(t.orientation_rms * 180.0 / M_PI, 3) : "-", 13)
          << padRight(fixed(t.jerk_rms, 1), 11)
          << padRight(std::isfinite(t.min_clearance) ? fixed(t.min_clearance, 4) : "-", 13)
          << fixed(100.0 * t.off_hard, 1) << " %\n";
    }
  }
}

}  // namespace

void tuneScenarios(const TuneArgs& args, std::ostream& out) {
  const TuneOptions& options = args.options;
  TunePlan plan(options);
  // Checked before the fit: a fit of minutes never ends in "cannot write" or replaces a user's file.
  const OutputFile output(args.output, "-o", kTuneMarker, args.force, plan.inputs());

  InterruptScope interrupt_scope;  // Ctrl-C stops the fit between runs; nothing is written then
  TuneHooks hooks;
  hooks.cancelled = [] { return InterruptScope::requested(); };
  hooks.started = [&](const std::vector<std::string>& names, std::size_t training, std::size_t held_out) {
    out << "fitting " << names.size() << " parameters (";
    for (std::size_t i = 0; i < names.size(); ++i) out << (i ? ", " : "") << names[i];
    out << ") to " << training << " scenario(s); " << held_out << " held out\n" << std::flush;
  };
  hooks.iteration = [&](int iteration, bool successful, double cost, int simulations, double seconds,
                        const ParameterSet& values) {
    out << "iteration " << iteration << (successful ? "  objective " : "  step rejected, its objective ")
        << fixed(cost, 5) << "  simulations " << simulations << "  " << fixed(seconds, 1) << " s  ";
    for (const auto& [name, v] : values) out << name << "=" << shortNumber(v) << " ";
    out << "\n" << std::flush;
  };
  const TuneResult result = plan.fit(hooks);
  if (!result.interrupted.empty()) throw Interrupted("interrupted " + result.interrupted + ": nothing written");
  out << "Ceres: " << result.termination << " after " << result.iterations << " iterations (" << result.message
      << "), objective "
      << fixed(result.initial_cost, 5) << " -> " << fixed(result.final_cost, 5) << "\n";
  printTable(result.rows, out);
  out << "\nsafety: a constraint of the fit, not a term: " << result.unsafe_steps
      << " step(s) rejected because a training run came closer than min(d_S, its own clearance) or went beyond a "
         "limit more than with the scenario's own parameters\n";
  if (!result.unsafe_held_out.empty()) {
    out << "safety: held-out scenario " << result.unsafe_held_out
        << " came closer or went further beyond a limit with the fitted set: the starting values are written\n";
  }
  output.write(tuneFileText(result, options, output.target().filename().string()));
  out << "\nwrote " << output.target().string() << "\n";
}

}  // namespace irk::apps
