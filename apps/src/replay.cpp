#include "replay.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <regex>

#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace irk::apps {

namespace fs = std::filesystem;

namespace {

struct Frame {
  fs::path path;
  double time = 0.0;
};

// Seconds since midnight from a YYYYMMDDTHHMMSS.ffffff stamp in the name (PCL's grabber names), or −1.
double stampOf(const std::string& name) {
  static const std::regex pattern(R"((\d{8})T(\d{2})(\d{2})(\d{2})(\.\d+)?)");
  std::smatch m;
  if (!std::regex_search(name, m, pattern)) return -1.0;
  const double day = std::stod(m[1].str().substr(6, 2));
  const double seconds = std::stod(m[2]) * 3600 + std::stod(m[3]) * 60 + std::stod(m[4]) +
                         (m[5].matched ? std::stod("0" + m[5].str()) : 0.0);
  return day * 86400 + seconds;
}

std::vector<Frame> listFrames(const std::string& dir, double rate, std::ostream& out) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": no such folder (--clouds)");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".pcd" || ext == ".ply" || ext == ".xyz" || ext == ".txt" || ext == ".bt" || ext == ".ot") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  // Where some names carry a time stamp, only those are frames (a folder may hold notes too).
  const bool stamped = std::any_of(files.begin(), files.end(),
                                   [](const fs::path& p) { return stampOf(p.filename().string()) >= 0; });
  if (stamped) {
    files.erase(std::remove_if(files.begin(), files.end(),
                               [](const fs::path& p) { return stampOf(p.filename().string()) < 0; }),
                files.end());
  }
  if (files.empty()) throw InputError(dir + ": no point-cloud frames (.pcd, .ply, .xyz, .txt, .bt, .ot)");
  std::vector<Frame> frames;
  const double first = stamped ? stampOf(files[0].filename().string()) : 0.0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const double t = stamped ? stampOf(files[k].filename().string()) - first : k / rate;
    if (!frames.empty() && t <= frames.back().time) {
      out << "  skipping " << files[k].filename().string() << ": its time is not after the previous frame's\n";
      continue;
    }
    frames.push_back({files[k], t});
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

}  // namespace

void runReplay(const ReplayArgs& args, std::ostream& out) {
  if (!(args.resolution > 0.0 && args.resolution <= 1.0)) {
    throw InputError("--resolution: expected a value in (0, 1], got " + formatNumber(args.resolution));
  }
  if (!(args.rate > 0.0 && args.rate <= 1000.0)) {
    throw InputError("--rate: expected a value in (0, 1000], got " + formatNumber(args.rate));
  }
  Scenario s = readScenario(args.scenario);
  overrideScenario(s, args.methods, args.duration);
  const Eigen::Isometry3d X_WC = parsePose(args.pose);
  const std::vector<Frame> frames = listFrames(args.clouds, args.rate, out);
  out << "replaying " << frames.size() << " frames over " << fixed(frames.back().time, 3) << " s from "
      << args.clouds << "\n";

  geometry::OccupancyMapOptions mo;
  mo.resolution = args.resolution;
  mo.mode = args.ray_casting ? geometry::InsertMode::kRayCasting : geometry::InsertMode::kOccupiedOnly;
  // The replayed cloud is one more obstacle, after the scenario's own.
  std::vector<geometry::Obstacle> obstacles = s.obstacles;
  obstacles.push_back(geometry::Obstacle::fromCloud("replay", std::make_shared<geometry::OccupancyMap>(mo),
                                                    geometry::Motion::fixed(Eigen::Isometry3d::Identity())));
  const int replay_index = static_cast<int>(obstacles.size()) - 1;
  geometry::Proximity proximity(*s.model, obstacles, s.proximity);

  std::vector<double> update_ms, proximity_us;
  std::vector<std::string> faults;
  std::size_t next = 0;
  int frames_used = 0;
  const WitnessProvider witnesses = [&](double t, const RobotModel&, const KinematicsData& data,
                                        std::vector<Witness>& w) {
    if (t == 0.0) next = 0;  // a new method starts the sequence again
    while (next < frames.size() && frames[next].time <= t + 1e-12) {
      const Frame& frame = frames[next++];
      const auto start = std::chrono::steady_clock::now();
      try {
        std::shared_ptr<geometry::OccupancyMap> map;
        const std::string ext = frame.path.extension().string();
        if (ext == ".bt" || ext == ".ot") {
          map = std::make_shared<geometry::OccupancyMap>(geometry::OccupancyMap::load(frame.path.string()));
        } else {
          map = std::make_shared<geometry::OccupancyMap>(mo);
          map->insert(geometry::readPointCloud(frame.path.string()), X_WC);
        }
        proximity.setCloud(replay_index, map);
        update_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        ++frames_used;
      } catch (const InputError& e) {
        // A bad frame: keep the last good map and say so.
        faults.push_back(e.what());
      }
    }
    const auto start = std::chrono::steady_clock::now();
    proximity.compute(data, t, w);
    proximity_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  };
  const auto extra = [&] {
    nlohmann::json j;
    j["replay"] = {{"folder", fs::absolute(args.clouds).string()},
                   {"frames", frames.size()},
                   {"loads", frames_used},
                   {"faults", faults},
                   {"frame_update_ms", {{"median", median(update_ms)}, {"max", percentile(update_ms, 1.0)}}},
                   {"proximity_us", {{"median", median(proximity_us)}, {"p99", percentile(proximity_us, 0.99)}}}};
    return j;
  };
  simulateAndWrite(s, witnesses, args.output, args.force, extra, out);
  out << "frame updates (load + map + index): median " << fixed(median(update_ms), 1) << " ms, max "
      << fixed(percentile(update_ms, 1.0), 1) << " ms over " << update_ms.size() << " loads\n";
  out << "proximity per cycle: median " << fixed(median(proximity_us), 1) << " us, p99 "
      << fixed(percentile(proximity_us, 0.99), 1) << " us\n";
  for (const std::string& f : faults) out << "fault (kept the last good map): " << f << "\n";
}

}  // namespace irk::apps
