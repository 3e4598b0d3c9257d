// The irk command line tool. Exit codes: 0 success, 2 bad input (one line on stderr), 1 failure.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <exception>
#include <optional>
#include <iostream>
#include <limits>
#include <string>
#include <thread>

#include "bench.hpp"
#include "campaign.hpp"
#include "inspect.hpp"
#include "interrupt.hpp"
#include "number_options.hpp"
#include "replay.hpp"
#include "run.hpp"
#include "soak.hpp"
#include "sweep.hpp"
#include "tune.hpp"
#include "irk/errors.hpp"

namespace {

// Every number option is read by number_options.hpp: one reading for all, and one line naming the
// option and the text when it is not a number of the option's kind.
template <class Read>
CLI::Option* addNumberText(CLI::App* cmd, const std::string& name, Read read, const std::string& help) {
  return cmd->add_option_function<std::string>(
      name,
      [read](const std::string& text) {
        try {
          read(text);
        } catch (const irk::InputError& e) {
          throw CLI::ValidationError(e.what());
        }
      },
      help);
}

void addNumberOption(CLI::App* cmd, const std::string& name, double& value, const std::string& help) {
  addNumberText(cmd, name, [&value, name](const std::string& text) { value = irk::apps::numberOption(name, text); }, help);
}

// Set only when given, so that 0, -5, nan and inf given are errors of the command's range check,
// not "unset".
void addNumberOption(CLI::App* cmd, const std::string& name, std::optional<double>& value, const std::string& help) {
  addNumberText(cmd, name, [&value, name](const std::string& text) { value = irk::apps::numberOption(name, text); }, help);
}

template <class T>
void addWholeOption(CLI::App* cmd, const std::string& name, T& value, long long lo, long long hi,
                    const std::string& help) {
  addNumberText(
      cmd, name,
      [&value, name, lo, hi](const std::string& text) { value = static_cast<T>(irk::apps::wholeOption(name, text, lo, hi)); },
      help);
}

// A time option (--duration, --stale-after).
void addSecondsOption(CLI::App* cmd, const std::string& name, std::optional<double>& seconds, const std::string& help) {
  addNumberOption(cmd, name, seconds, help);
}

void addDurationOption(CLI::App* cmd, std::optional<double>& duration, const std::string& help) {
  addSecondsOption(cmd, "--duration", duration, help);
}

// A --jobs option: a whole number from 1 to 256 (a fraction is not one, and says so).
void addJobsOption(CLI::App* cmd, int& jobs, const std::string& help) { addWholeOption(cmd, "--jobs", jobs, 1, 256, help); }

constexpr long long kMaxStepsLimit = 1LL << 50;

// The options `run` and `replay` share: which methods, how long, replace the output, parameters.
void addScenarioOptions(CLI::App* cmd, std::string& methods, std::optional<double>& duration, bool& force,
                        std::string& params, std::int64_t& max_steps, std::string& figures) {
  cmd->add_option("--methods", methods,
                  "Methods a,b,... (irk, irk_plain, pinv, dls, adaptive_dls, gpm_obstacle, "
                  "gpm_manipulability, weighted_sum); default: the scenario's");
  addDurationOption(cmd, duration, "Simulated time (s), in [0.001, 3600]; default: the scenario's");
  cmd->add_flag("--force", force, "Replace an existing output folder that irk wrote (never anything else)");
  cmd->add_option("--params", params, "Parameter file (irk tune's output) laid over the scenario");
  cmd->add_option("--figures", figures, "Figure files: png, svg or png,svg (default png)");
  addWholeOption(cmd, "--max-steps", max_steps, 1, kMaxStepsLimit,
                 "Refuse runs of more control steps, over all methods (default 20000000)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"irk: constrained inverse redundant kinematics for robot arms", "irk"};
  app.set_version_flag("--version", std::string("irk ") + IRK_VERSION);
  app.require_subcommand(1);

  irk::apps::InspectArgs inspect;
  CLI::App* inspect_cmd = app.add_subcommand(
      "inspect", "Show a URDF robot's chain, limits and collision elements, and the tip pose at q");
  inspect_cmd->add_option("urdf", inspect.urdf, "URDF file")->required();
  inspect_cmd->add_option("--base", inspect.base, "Base link (default: the URDF root)");
  inspect_cmd->add_option("--tip", inspect.tip,
                          "Tip link (default: the single tip of the actuated chain)");
  inspect_cmd->add_option("--q", inspect.q,
                          "Joint positions v1,v2,... in chain order (default: neutral)");
  inspect_cmd->add_option("--limits", inspect.limits_file,
                          "joint_limits.yaml (MoveIt format) with acceleration limits");
  inspect_cmd->add_option("--link-geometry", inspect.link_geometry,
                          "Link shapes to list with their volume against the convex hull: capsule (default), "
                          "capsules, convex, convex_parts or mesh");
  inspect_cmd->add_flag("--jacobian", inspect.jacobian,
                        "Also print the tip Jacobian and its singular values");
  inspect_cmd->add_option("--html", inspect.html,
                          "Also write a 3-D view of the robot at q (its collision shapes and link frames) to this file");
  inspect_cmd->add_option("--srdf", inspect.srdf,
                          "An SRDF whose disable_collisions to list (default: the pairs irk computes as MoveIt's "
                          "Setup Assistant does)");
  inspect_cmd->add_option("--write-srdf", inspect.write_srdf,
                          "Also write the computed self-collision pairs to skip to this SRDF file");
  addNumberOption(inspect_cmd, "--part-tolerance", inspect.part_tolerance,
      "convex_parts: how far the parts may reach outside their mesh (m, default 0.005)");
  addNumberOption(inspect_cmd, "--safety-distance", inspect.safety_distance,
      "Closer than this (m, d_S) counts as in collision for the computed pairs (default 0.2, the default d_S)");
  inspect_cmd->add_option("--write-mjcf", inspect.write_mjcf,
                          "Also write the robot's MuJoCo model (MJCF, meshes beside it as FILE.meshK.stl)");
  inspect_cmd->add_flag("--force", inspect.force,
                        "Replace an existing --html or --write-srdf file that irk wrote (never anything else)");

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  irk::apps::RunArgs run;
  run.jobs = cores;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Simulate every method a scenario asks for; write per-step CSV files, summary.json and PNG figures");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (YAML)")->required();
  run_cmd->add_option("-o,--output", run.output, "Output folder (written whole or not at all)")->required();
  addScenarioOptions(run_cmd, run.methods, run.duration, run.force, run.params, run.max_steps, run.figures);
  addJobsOption(run_cmd, run.jobs,
                "Methods run at once, each on its own thread (default: the cores there are); results are the same "
                "for any number");
  run_cmd->add_option("--plant", run.plant, "kinematic or mujoco: what the commands drive (default: the scenario's)");
  run.sweeps.resize(irk::apps::sweepOptions().size());
  for (std::size_t k = 0; k < irk::apps::sweepOptions().size(); ++k) {
    const irk::apps::SweepOption& option = irk::apps::sweepOptions()[k];
    addNumberText(
        run_cmd, option.option,
        [&run, &option, k](const std::string& text) { run.sweeps[k] = irk::apps::readSweepList(option, text); },
        option.help);
  }
  run_cmd->add_option("--write-mjcf", run.write_mjcf,
                      "Also write the scenario's MuJoCo model (MJCF, meshes beside it as FILE.meshK.stl)");

  irk::apps::ReplayArgs replay;
  CLI::App* replay_cmd = app.add_subcommand(
      "replay", "Run a scenario with a recorded sequence of point clouds as an extra obstacle");
  replay_cmd->add_option("scenario", replay.scenario, "Scenario file (YAML)")->required();
  replay_cmd->add_option("--clouds", replay.clouds, "Folder of frames (.pcd .ply .xyz .txt .bt .ot)")->required();
  replay_cmd->add_option("-o,--output", replay.output, "Output folder (written whole or not at all)")->required();
  replay_cmd->add_option("--pose", replay.pose, "Pose of the clouds' frame: x,y,z,roll,pitch,yaw");
  addNumberOption(replay_cmd, "--resolution", replay.resolution, "Voxel size (m), default 0.02");
  addNumberOption(replay_cmd, "--rate", replay.rate,
                  "Frames per second when names carry no timestamp (default 10; an error when they carry one)");
  replay_cmd->add_flag("--ray-casting", replay.ray_casting, "Build maps by ray casting (default: occupied only)");
  addSecondsOption(replay_cmd, "--stale-after", replay.stale_after,
                   "Brake while the map is older than this (s), in (0, 3600]; default four frame intervals, at "
                   "least 0.5");
  addNumberOption(replay_cmd, "--self-filter", replay.self_filter,
                  "Remove the points on the arm's own links, each padded by this (m), in [0, 1] (0.03 as MoveIt's "
                  "octomap updater; default: no filter)");
  addScenarioOptions(replay_cmd, replay.methods, replay.duration, replay.force, replay.params, replay.max_steps,
                     replay.figures);

  irk::apps::SoakArgs soak;
  CLI::App* soak_cmd = app.add_subcommand(
      "soak", "Many control cycles with random targets and moving obstacles; checks limits, clearance, memory");
  soak_cmd->add_option("scenario", soak.scenario, "Scenario whose robot, start and controller are used")->required();
  addWholeOption(soak_cmd, "--cycles", soak.cycles, irk::apps::kMinSoakCycles, irk::apps::kMaxSoakCycles,
                 "Control cycles (default 1000000)");
  addWholeOption(soak_cmd, "--seed", soak.seed, 0, std::numeric_limits<unsigned>::max(), "Random seed (default 1)");
  addNumberOption(soak_cmd, "--acceleration", soak.acceleration, "Acceleration limit for joints without one (default 10)");
  addNumberOption(soak_cmd, "--jerk", soak.jerk, "Jerk limit for joints without one (rad/s^3; default none)");
  soak_cmd->add_option("--json", soak.json, "Also write the report to this file");
  soak_cmd->add_flag("--force", soak.force, "Replace an existing report that irk soak wrote (never anything else)");

  irk::apps::TuneArgs tune;
  tune.options.jobs = cores;
  CLI::App* tune_cmd = app.add_subcommand(
      "tune", "Fit the smoothing, singularity and gain parameters to scenarios with Ceres; write a parameter file");
  tune_cmd->add_option("scenarios", tune.options.scenarios, "Training scenario files (YAML)")->required();
  tune_cmd->add_option("-o,--output", tune.output, "Parameter file to write (YAML)")->required();
  tune_cmd->add_option("--held-out", tune.options.held_out, "Scenarios evaluated before and after, not fitted");
  tune_cmd->add_option("--params", tune.options.params,
                       "Parameters a,b,... (sigma1, sigma2, damper_speed, recovery_gain, sigma_s, kappa, "
                       "characteristic_length, position_gain, orientation_gain); default: every one that matters");
  addWholeOption(tune_cmd, "--iterations", tune.options.iterations, 1, 1000, "Ceres iterations at most (default 12)");
  addJobsOption(tune_cmd, tune.options.jobs,
                "Simulations run at once, each on its own thread (default: the cores there are); the fit is the "
                "same for any number");
  addDurationOption(tune_cmd, tune.options.duration, "Simulated time per scenario (s), in [0.001, 3600]; default: each one's");
  tune_cmd->add_flag("--force", tune.force, "Replace an existing parameter file that irk tune wrote (never anything else)");
  addWholeOption(tune_cmd, "--max-steps", tune.options.max_steps, 1, kMaxStepsLimit,
                 "Refuse scenarios of more control steps (default 20000000)");

  irk::apps::BenchArgs bench;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "Time the control step and its stages beside KDL's velocity solvers and FCL's octree query");
  bench_cmd->add_flag("--json", bench.json, "Write the figures as JSON");
  addNumberOption(bench_cmd, "--seconds", bench.seconds, "Time per measurement batch (default 0.2 s)");
  bench_cmd->add_option("--robots", bench.robots_dir, "The robots folder (default: the source tree's)");
  bench_cmd->add_flag("--growth", bench.growth,
                      "Time the step against the number of joints (6..30) and of obstacle rows (0..64) instead");
  bench_cmd->add_option("-o,--output", bench.output, "--growth: also write growth.json and two PNG charts here");
  bench_cmd->add_flag("--force", bench.force, "Replace an output folder that irk wrote (never anything else)");

  CLI::App* campaign_cmd = app.add_subcommand(
      "campaign",
      "Randomized episodes on a Dask cluster, results in SQLite: run, show, report, tune, scaling (irk campaign --help)");
  campaign_cmd->prefix_command();  // every word after `campaign` is the Python command's (docs/campaign.md)
  campaign_cmd->set_help_flag();
  campaign_cmd->allow_extras();

  // A text option given an empty value ("") would read as not given: each one refuses it.
  const CLI::Validator not_empty(
      [](std::string& value) { return value.empty() ? std::string("expected a value, got an empty one") : std::string(); },
      "");
  for (CLI::App* cmd : {inspect_cmd, run_cmd, replay_cmd, soak_cmd, tune_cmd, bench_cmd}) {
    for (CLI::Option* option : cmd->get_options(std::function<bool(CLI::Option*)>())) {
      if (option->get_type_name().rfind("TEXT", 0) == 0) option->check(not_empty);
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "irk: error: " << e.what() << " (see irk --help)\n";
    return 2;
  }

  try {
    if (*campaign_cmd) irk::apps::runCampaign(campaign_cmd->remaining());
    if (*inspect_cmd) irk::apps::runInspect(inspect, std::cout);
    if (*run_cmd) irk::apps::runScenario(run, std::cout);
    if (*bench_cmd) {
      if (!bench.growth && (!bench.output.empty() || bench.force)) {
        throw irk::InputError(std::string(bench.force ? "--force" : "-o " + bench.output) + ": only with --growth");
      }
      bench.growth ? irk::apps::runGrowth(bench, std::cout) : irk::apps::runBench(bench, std::cout);
    }
    if (*replay_cmd) irk::apps::runReplay(replay, std::cout);
    if (*tune_cmd) irk::apps::tuneScenarios(tune, std::cout);
    if (*soak_cmd && !irk::apps::runSoak(soak, std::cout).passed()) {
      std::cout.flush();
      std::cerr << "irk: failed: the soak found violations (see the report above)\n";
      return 1;
    }
  } catch (const irk::InputError& e) {
    std::cerr << "irk: error: " << e.what() << "\n";
    return 2;
  } catch (const irk::apps::Interrupted& e) {
    std::cout.flush();
    std::cerr << "irk: " << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "irk: failed: " << e.what() << "\n";
    return 1;
  }
  std::cout.flush();
  return std::cout ? 0 : 1;
}
