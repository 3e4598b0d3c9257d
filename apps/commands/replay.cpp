#include "replay.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <regex>

#include "irk/errors.hpp"
#include "irk/geometry/cloud_frames.hpp"
#include "irk/files.hpp"
#include "irk/option_ranges.hpp"
#include "irk/rotation.hpp"
#include "irk/scenario/checks.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/stale_guard.hpp"
#include "run.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/text.hpp"

namespace irk::apps {

namespace fs = std::filesystem;

namespace {

struct Frame {
  fs::path path;
  double time = 0.0;
};

// Days from 1970-01-01 to a date of the proleptic Gregorian calendar.
std::int64_t daysFromCivil(std::int64_t y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

// Microseconds since 1970 from a YYYYMMDDTHHMMSS.ffffff stamp in the name (PCL's grabber names):
// the whole date and time, so frames across midnight, a month or a year are in order.
std::optional<std::int64_t> stampOf(const std::string& name) {
  static const std::regex pattern(R"((\d{4})(\d{2})(\d{2})T(\d{2})(\d{2})(\d{2})(?:\.(\d{1,9}))?)");
  std::smatch m;
  if (!std::regex_search(name, m, pattern)) return std::nullopt;
  const int year = std::stoi(m[1]), month = std::stoi(m[2]), day = std::stoi(m[3]);
  const int hour = std::stoi(m[4]), minute = std::stoi(m[5]), second = std::stoi(m[6]);
  static constexpr int kDays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12 || day < 1 || day > kDays[month - 1] || hour > 23 || minute > 59 || second > 60) {
    return std::nullopt;  // digits that are no date
  }
  std::int64_t micro = 0;
  if (m[7].matched) {
    std::string digits = m[7].str();
    digits.resize(6, '0');  // to microseconds (more digits are cut)
    micro = std::stoll(digits.substr(0, 6));
  }
  const std::int64_t seconds = daysFromCivil(year, month, day) * 86400 + hour * 3600 + minute * 60 + second;
  return seconds * 1000000 + micro;
}

// A fault of the replay: when (the simulated time it was met at), which frame, what kind, what.
nlohmann::json fault(double t, const std::string& frame, const std::string& kind, const std::string& what) {
  return {{"t", t}, {"frame", frame}, {"kind", kind}, {"what", what}};
}

// A frame's time: the stamp in its name when any name in the folder has one (files without one are
// then no frames: a folder may hold notes or a licence), else the name's place at --rate. Stamped
// frames are taken in the order of their stamps (two cameras' frames interleave by time whatever
// their names); of frames with the same stamp the first by name is used and the others skipped.
// Unstamped frames are taken in the order of their names. A --rate given for stamped frames would
// change nothing: it is an error naming it.
std::vector<Frame> listFrames(const std::string& dir, std::optional<double> rate, std::vector<nlohmann::json>& faults,
                              std::vector<std::string>& unstamped) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": no such folder (--clouds)");
  std::vector<std::pair<std::optional<std::int64_t>, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = lowerExtension(entry.path().string());
    if (ext == ".pcd" || ext == ".ply" || ext == ".xyz" || ext == ".txt" || geometry::OccupancyMap::isMapFile(entry.path())) {
      files.emplace_back(stampOf(entry.path().filename().string()), entry.path());
    }
  }
  const bool stamped = std::any_of(files.begin(), files.end(), [](const auto& f) { return f.first.has_value(); });
  if (stamped && rate) {
    throw InputError("--rate " + formatNumber(*rate) + ": the frames in " + dir +
                     " carry time stamps in their names, which give their times; --rate is for frames without "
                     "stamps: leave it out");
  }
  if (stamped) {
    for (const auto& f : files) {
      if (!f.first) unstamped.push_back(f.second.filename().string());
    }
    std::sort(unstamped.begin(), unstamped.end());
    files.erase(std::remove_if(files.begin(), files.end(), [](const auto& f) { return !f.first.has_value(); }),
                files.end());
  }
  std::sort(files.begin(), files.end());  // by stamp, then name (unstamped: by name)
  if (files.empty()) throw InputError(dir + ": no point-cloud frames (.pcd, .ply, .xyz, .txt, .bt, .ot)");
  std::vector<Frame> frames;
  const std::int64_t first = stamped ? *files[0].first : 0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string name = files[k].second.filename().string();
    if (stamped && !frames.empty() && files[k].first == files[k - 1].first) {
      faults.push_back(fault(frames.back().time, name, "same_stamp",
                             "the same time stamp as " + frames.back().path.filename().string() + ": skipped"));
      continue;
    }
    const double t = stamped ? 1e-6 * static_cast<double>(*files[k].first - first) : static_cast<double>(k) / rate.value_or(10.0);
    frames.push_back({files[k].second, t});
  }
  return frames;
}

Eigen::Isometry3d parsePose(const std::string& text) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (text.empty()) return X;
  const Eigen::VectorXd v = parseVectorList(text, "--pose");
  if (v.size() != 6) {
    throw InputError("--pose: expected 6 values (x,y,z,roll,pitch,yaw), got " + std::to_string(v.size()));
  }
  X.translation() = v.head<3>();
  if (const std::string problem = rpyProblem(v.tail<3>()); !problem.empty()) {
    throw InputError("--pose " + text + ": roll, pitch, yaw: " + problem);
  }
  X.linear() = rotationFromRpy(v.tail<3>());
  return X;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1)))];
}

std::vector<double> sizesAsDoubles(const std::vector<std::size_t>& v) { return {v.begin(), v.end()}; }

// The self-filter of --self-filter PADDING, its range from the one table; none without it.
std::optional<geometry::SelfFilter> selfFilter(const RobotModel& model, const std::optional<double>& padding) {
  if (!padding) return std::nullopt;
  if (const std::string problem = ranges::kSelfFilterPadding.problem(*padding); !problem.empty()) {
    throw InputError("--self-filter: " + problem + " (m, the padding of the arm's links)");
  }
  return geometry::SelfFilter(model, {*padding});
}

// summary.json's replay.self_filter: the padding and the points removed per frame (null without it).
nlohmann::json selfFilterSummary(const std::optional<double>& padding, const std::vector<std::size_t>& filtered) {
  if (!padding) return nullptr;
  return {{"padding_m", *padding},
          {"points_removed_per_frame", filtered},
          {"points_removed_median", median(sizesAsDoubles(filtered))},
          {"points_removed_max", percentile(sizesAsDoubles(filtered), 1.0)}};
}

}  // namespace

void runReplay(const ReplayArgs& args, std::ostream& out) {
  const FigureFormats formats = FigureFormats::parse(args.figures, "--figures");
  // The range a scenario's point-cloud obstacle allows (the one table, irk/option_ranges.hpp).
  if (const std::string problem = ranges::kCloudResolution.problem(args.resolution); !problem.empty()) {
    throw InputError("--resolution: " + problem + " (m, a voxel's edge)");
  }
  if (args.rate && !(*args.rate > 0.0 && *args.rate <= 1000.0)) {
    throw InputError("--rate: expected a value in (0, 1000], got " + formatNumber(*args.rate));
  }
  if (args.stale_after && !(*args.stale_after > 0.0 && *args.stale_after <= 3600.0)) {
    throw InputError("--stale-after " + formatNumber(*args.stale_after) +
                     ": expected a time in (0, 3600] s (leave it out for the default, four frame intervals)");
  }
  Scenario s = readScenario(args.scenario);
  overrideScenario(s, args.methods, args.duration, args.params);
  if (s.perception.isCamera()) {
    throw InputError(s.file + ": perception: camera: irk replay's frames are the files of --clouds (give it a "
                     "scenario of perception: exact; --self-filter is replay's self-filter)");
  }
  // A map is a step old at best: a limit below one control period would brake at every step.
  if (args.stale_after && *args.stale_after < s.controller.dt) {
    throw InputError("--stale-after " + formatNumber(*args.stale_after) + ": shorter than one control period (" +
                     s.file + ": controller.dt " + formatNumber(s.controller.dt) +
                     " s), so every map would be stale: expected at least dt");
  }
  const Eigen::Isometry3d X_WC = parsePose(args.pose);
  std::vector<nlohmann::json> faults;
  std::vector<std::string> unstamped;
  const std::vector<Frame> frames = listFrames(args.clouds, args.rate, faults, unstamped);
  std::vector<double> gaps;
  for (std::size_t k = 1; k < frames.size(); ++k) gaps.push_back(frames[k].time - frames[k - 1].time);
  // Default limit: four frame intervals (the median), at least 0.5 s.
  const double stale_after = args.stale_after ? *args.stale_after : std::max(0.5, 4.0 * median(gaps));
  for (std::size_t k = 1; k < frames.size(); ++k) {
    if (gaps[k - 1] > stale_after) {
      faults.push_back(fault(frames[k - 1].time, frames[k].path.filename().string(), "gap",
                             "no frame for " + fixed(gaps[k - 1], 3) + " s (limit " + fixed(stale_after, 3) + " s)"));
    }
  }
  geometry::OccupancyMapOptions mo;
  mo.resolution = args.resolution;
  mo.mode = args.ray_casting ? geometry::InsertMode::kRayCasting : geometry::InsertMode::kOccupiedOnly;
  // The replayed cloud is one more obstacle, after the scenario's own.
  std::vector<geometry::Obstacle> obstacles = s.obstacles;
  obstacles.push_back(geometry::Obstacle::fromCloud("replay", std::make_shared<geometry::OccupancyMap>(mo),
                                                    geometry::Motion::fixed(Eigen::Isometry3d::Identity())));
  const int replay_index = static_cast<int>(obstacles.size()) - 1;
  geometry::Proximity proximity(*s.model, obstacles, s.proximity);
  if (std::string slow = rateWarning(s, proximity); !slow.empty()) s.warnings.push_back(std::move(slow));
  geometry::CloudFrames feed(proximity, replay_index, mo, selfFilter(*s.model, args.self_filter));
  // Every check before the run (and before anything is printed).
  std::vector<std::string> inputs = s.inputs;
  inputs.push_back(args.clouds);
  OutputFolder folder(args.output, "replay", args.force, inputs, checkRunSize(s, args.max_steps).bytes);
  for (const std::string& warning : s.warnings) out << "warning: " << warning << "\n";
  for (const std::string& note : s.notes) std::cerr << "irk: " << note << "\n";
  out << "replaying " << frames.size() << " frames over " << fixed(frames.back().time, 3) << " s from "
      << args.clouds << "; maps older than " << fixed(stale_after, 3) << " s brake the arm\n";
  if (!unstamped.empty()) {
    out << "not frames (no time stamp in the name, where others have one): " << unstamped.size() << " file(s), "
        << unstamped.front() << (unstamped.size() > 1 ? ", ..." : "") << "\n";
  }

  std::vector<double> update_ms, proximity_us;
  std::vector<std::size_t> filtered;  // points the self-filter removed, per frame used (first pass)
  std::size_t next = 0;
  int frames_used = 0, pass = 0;
  bool stale = false;
  std::map<std::string, int> braking;
  const WitnessProvider witnesses = [&](double t, const RobotModel&, const KinematicsData& data,
                                        std::vector<Witness>& w) {
    if (t == 0.0) {  // a new method starts the sequence again, with an empty map
      next = 0, ++pass, stale = false;
      feed.restart();
    }
    // Faults are the same for every method: recorded on the first pass only.
    const auto report = [&](nlohmann::json f) {
      if (pass == 1) faults.push_back(std::move(f));
    };
    while (next < frames.size() && frames[next].time <= t + 1e-12) {
      const Frame& frame = frames[next++];
      const std::string name = frame.path.filename().string(), path = frame.path.string();
      const bool final = next == frames.size();
      const auto start = std::chrono::steady_clock::now();
      try {
        std::optional<geometry::PointCloud> cloud;
        std::shared_ptr<geometry::OccupancyMap> map;
        try {  // until the frame has been read, a fault is "unreadable"
          if (geometry::OccupancyMap::isMapFile(path)) {
            map = std::make_shared<geometry::OccupancyMap>(geometry::OccupancyMap::load(path));
          } else {
            cloud = geometry::readPointCloud(path);
          }
        } catch (const InputError& e) {
          throw geometry::FrameError("unreadable", e.what());
        }
        if (map) {
          feed.addMap(std::move(map), frame.time, final, path);
        } else {
          const geometry::FrameUpdate u = feed.addPoints(*cloud, X_WC, data, frame.time, final, path);
          if (u.beyond > 0) {
            report(fault(t, name, "beyond_reach",
                         std::to_string(u.beyond) + " of " + std::to_string(u.points - u.filtered) +
                             " points lie beyond the map's reach (" + formatNumber(feed.map()->reach()) +
                             " m from the world origin along each axis): left out, the others used"));
          }
          if (pass == 1) filtered.push_back(u.filtered);
        }
        update_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        ++frames_used;
      } catch (const geometry::FrameError& e) {
        // A bad frame (missing, truncated, corrupt, empty): keep the last good map and say so.
        report(fault(t, name, e.kind(), e.what()));
      }
    }
    // Stale data: the map is older than the limit, unless it came from the recording's last frame
    // (the recording is over; its last map is held).
    const bool now_stale = feed.staleAt(t, stale_after);
    if (now_stale != stale) {
      report(fault(t, "", now_stale ? "stale" : "fresh",
                   now_stale ? "map older than " + fixed(stale_after, 3) + " s: braking until a good frame"
                             : "good frame: the method's command again"));
      stale = now_stale;
    }
    const auto start = std::chrono::steady_clock::now();
    proximity.compute(data, t, w);
    proximity_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  };
  const auto extra = [&] {
    // In time order (the listing's faults were found before the run, the others during it).
    std::stable_sort(faults.begin(), faults.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
      return a["t"].get<double>() < b["t"].get<double>();
    });
    nlohmann::json j;
    j["replay"] = {{"folder", fs::absolute(args.clouds).string()},
                   {"frames", frames.size()},
                   {"unstamped_files", unstamped},
                   {"loads", frames_used},
                   {"faults", faults},
                   {"stale_after_s", stale_after},
                   {"stale_policy", "brake while the map is older than stale_after_s (the recording's last map is held)"},
                   {"braking_steps", braking},
                   {"frame_update_ms", {{"median", median(update_ms)}, {"max", percentile(update_ms, 1.0)}}},
                   {"self_filter", selfFilterSummary(args.self_filter, filtered)},
                   {"proximity_us", {{"median", median(proximity_us)}, {"p99", percentile(proximity_us, 0.99)}}}};
    return j;
  };
  const ControllerWrapper guard = [&](std::unique_ptr<VelocityController> inner) -> std::unique_ptr<VelocityController> {
    return std::make_unique<StaleGuard>(std::move(inner), *s.model, s.controller, stale, braking);
  };
  RunHooks hooks;  // the methods one after another: they share the replay's frames and its map
  hooks.wrap = guard;
  hooks.live_cloud = [&] { return feed.map(); };
  simulateAndWrite(s, witnesses, folder, extra, out, std::move(hooks), formats);
  out << "frame updates (load + map + index): median " << fixed(median(update_ms), 1) << " ms, max "
      << fixed(percentile(update_ms, 1.0), 1) << " ms over " << update_ms.size() << " loads\n";
  out << "proximity per cycle: median " << fixed(median(proximity_us), 1) << " us, p99 "
      << fixed(percentile(proximity_us, 0.99), 1) << " us\n";
  if (args.self_filter) {
    out << "self-filter (padding " << formatNumber(*args.self_filter) << " m): points of the arm removed per frame: median "
        << median(sizesAsDoubles(filtered)) << ", max " << percentile(sizesAsDoubles(filtered), 1.0) << " over "
        << filtered.size() << " frames\n";
  }
  for (const nlohmann::json& f : faults) {
    out << "fault at t = " << fixed(f["t"].get<double>(), 3) << " s [" << f["kind"].get<std::string>() << "] "
        << (f["frame"].get<std::string>().empty() ? "" : f["frame"].get<std::string>() + ": ") << f["what"].get<std::string>() << "\n";
  }
  for (const auto& [method, steps] : braking) out << method << ": " << steps << " steps braked on stale data\n";
}

}  // namespace irk::apps
