// The one table of option ranges (irk/option_ranges.hpp), walked: for every entry, the C++ API
// (the options' validate(), the circle's and the map's constructors), the scenario file reader and
// parameter files accept each end and refuse the value just past it, in one text after the name of
// the door. python/tests/test_option_ranges.py walks the same table through the Python setters.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cfloat>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "irk/baselines.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/option_ranges.hpp"
#include "irk/geometry/self_filter.hpp"
#include "irk/plant/depth_camera.hpp"
#include "irk/plant/mujoco_plant.hpp"
#include "irk/scenario/params.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/task.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

// The value just below lo and just above hi (below 0: the smallest normal, which YAML and every
// reader take as written).
double below(double lo) { return lo == 0.0 ? -DBL_MIN : std::nextafter(lo, -HUGE_VAL); }
double above(double hi) { return std::nextafter(hi, HUGE_VAL); }

const RobotModel& planar() {
  static const RobotModel model = RobotModel::fromUrdfFile(test::projectDir() + "/robots/planar4/planar4.urdf");
  return model;
}

// A valid partner of sigma1 = v (sigma2 > sigma1), and of sigma2 = v: each inside its own range,
// so that only the value under test can be refused (fmin and fmax take the number over a NaN).
double sigma2For(double sigma1) { return std::fmax(ranges::kSigma2.lo, std::fmin(ranges::kSigma2.hi, 2 * sigma1)); }
double sigma1For(double sigma2) { return std::fmax(ranges::kSigma1.lo, std::fmin(ranges::kSigma1.hi, sigma2 / 2)); }

// The C++ door of each entry: the value set where it lives, then that object's own check. A value
// that needs a partner to be valid (sigma2 > sigma1) gets one that is.
using Door = std::function<void(double)>;
std::map<std::string, Door> cppDoors() {
  const auto controller = [](std::function<void(ControllerOptions&, double)> set) {
    return [set](double v) {
      ControllerOptions o;
      set(o, v);
      o.validate(planar());
    };
  };
  const auto plantOption = [](double plant::MujocoPlantOptions::*field) {
    return [field](double v) {
      plant::MujocoPlantOptions o;
      o.*field = v;
      o.validate();
    };
  };
  const auto baseline = [](double BaselineOptions::*field) {
    return [field](double v) {
      BaselineOptions o;
      o.*field = v;
      o.validate();
    };
  };
  // The camera's fields, each with a partner inside its range (max_range > min_range): 0 for
  // min_range, 1e3 for max_range. Width and height are whole numbers in C++: a value that is not
  // whole cannot be given, and the table's check is the one validate() applies to what can.
  const auto camera = [](std::function<void(DepthCameraOptions&, double)> set) {
    return [set](double v) {
      DepthCameraOptions o;
      o.min_range = 0.0, o.max_range = 1e3;
      set(o, v);
      o.validate();
    };
  };
  const auto whole = [camera](int DepthCameraOptions::*field, const OptionRange& range) {
    return camera([field, &range](DepthCameraOptions& o, double v) {
      if (v != std::floor(v)) range.check(v);
      o.*field = static_cast<int>(v);
    });
  };
  const auto circle = [](bool radius) {
    return [radius](double v) {
      CircleTrajectory(Eigen::Vector3d::Zero(), radius ? v : 0.5, radius ? 10.0 : v, Eigen::Vector3d::UnitZ(),
                       Eigen::Vector3d::UnitX(), 0.0, true, Eigen::Matrix3d::Identity(), 1.0);
    };
  };
  return {
      {"ControllerOptions.dt", controller([](ControllerOptions& o, double v) { o.dt = v; })},
      {"ControllerOptions.joint_centering_gain",
       controller([](ControllerOptions& o, double v) { o.joint_centering_gain = v; })},
      {"VpcmOptions.safety_distance", controller([](ControllerOptions& o, double v) { o.vpcm.safety_distance = v; })},
      {"VpcmOptions.sigma1",
       controller([](ControllerOptions& o, double v) { o.vpcm.sigma1 = v, o.vpcm.sigma2 = sigma2For(v); })},
      {"VpcmOptions.sigma2",
       controller([](ControllerOptions& o, double v) { o.vpcm.sigma2 = v, o.vpcm.sigma1 = sigma1For(v); })},
      {"VpcmOptions.damper_speed", controller([](ControllerOptions& o, double v) { o.vpcm.damper_speed = v; })},
      {"VpcmOptions.recovery_gain", controller([](ControllerOptions& o, double v) { o.vpcm.recovery_gain = v; })},
      {"OtmmOptions.sigma_s", controller([](ControllerOptions& o, double v) { o.otmm.sigma_s = v; })},
      {"OtmmOptions.kappa", controller([](ControllerOptions& o, double v) { o.otmm.kappa = v; })},
      {"OtmmOptions.characteristic_length",
       controller([](ControllerOptions& o, double v) { o.otmm.characteristic_length = v; })},
      {"JointBoundOptions.position_factor_lower",
       controller([](ControllerOptions& o, double v) { o.bounds.position_factor_lower = v; })},
      {"JointBoundOptions.position_factor_upper",
       controller([](ControllerOptions& o, double v) { o.bounds.position_factor_upper = v; })},
      {"JointBoundOptions.velocity_factor",
       controller([](ControllerOptions& o, double v) { o.bounds.velocity_factor = v; })},
      {"JointBoundOptions.acceleration_factor",
       controller([](ControllerOptions& o, double v) { o.bounds.acceleration_factor = v; })},
      {"TaskOptions.position_gain", controller([](ControllerOptions& o, double v) { o.task.position_gain = v; })},
      {"TaskOptions.orientation_gain", controller([](ControllerOptions& o, double v) { o.task.orientation_gain = v; })},
      {"BaselineOptions.damping", baseline(&BaselineOptions::damping)},
      {"BaselineOptions.max_damping", baseline(&BaselineOptions::max_damping)},
      {"BaselineOptions.sigma_s", baseline(&BaselineOptions::sigma_s)},
      {"BaselineOptions.pinv_tolerance", baseline(&BaselineOptions::pinv_tolerance)},
      {"BaselineOptions.gpm_gain", baseline(&BaselineOptions::gpm_gain)},
      {"BaselineOptions.influence_distance", baseline(&BaselineOptions::influence_distance)},
      {"BaselineOptions.task_weight", baseline(&BaselineOptions::task_weight)},
      {"BaselineOptions.velocity_weight", baseline(&BaselineOptions::velocity_weight)},
      {"BaselineOptions.obstacle_weight", baseline(&BaselineOptions::obstacle_weight)},
      {"CircleTrajectory.radius", circle(true)},
      {"CircleTrajectory.period", circle(false)},
      {"OccupancyMapOptions.resolution",
       [](double v) {
         geometry::OccupancyMapOptions o;
         o.resolution = v;
         geometry::OccupancyMap map(o);
       }},
      {"DepthCameraOptions.width", whole(&DepthCameraOptions::width, ranges::kCameraWidth)},
      {"DepthCameraOptions.height", whole(&DepthCameraOptions::height, ranges::kCameraHeight)},
      {"DepthCameraOptions.horizontal_fov", camera([](DepthCameraOptions& o, double v) { o.horizontal_fov = v; })},
      {"DepthCameraOptions.rate", camera([](DepthCameraOptions& o, double v) { o.rate = v; })},
      {"DepthCameraOptions.min_range", camera([](DepthCameraOptions& o, double v) { o.min_range = v; })},
      {"DepthCameraOptions.max_range", camera([](DepthCameraOptions& o, double v) { o.max_range = v; })},
      {"DepthCameraOptions.noise", camera([](DepthCameraOptions& o, double v) { o.noise = v; })},
      {"SelfFilterOptions.padding",
       [](double v) {
         geometry::SelfFilterOptions o;
         o.padding = v;
         o.validate();
       }},
      {"MujocoPlantOptions.timestep", plantOption(&plant::MujocoPlantOptions::timestep)},
      {"MujocoPlantOptions.velocity_gain", plantOption(&plant::MujocoPlantOptions::velocity_gain)},
      {"MujocoPlantOptions.kp", plantOption(&plant::MujocoPlantOptions::kp)},
      {"MujocoPlantOptions.kv", plantOption(&plant::MujocoPlantOptions::kv)},
      {"MujocoPlantOptions.encoder_noise", plantOption(&plant::MujocoPlantOptions::encoder_noise)},
      {"MujocoPlantOptions.clearance_reach", plantOption(&plant::MujocoPlantOptions::clearance_reach)},
  };
}

std::string thrown(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// "expected a value in [LO, HI], got V": the text every door gives after its name.
std::string rangeText(const OptionRange& r, double v) {
  return "expected a value in [" + formatNumber(r.lo) + ", " + formatNumber(r.hi) + "], got " + formatNumber(v);
}

std::string yamlNumber(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// A scenario of the planar arm with the entry's key set to v (a point-cloud obstacle for the
// cloud's resolution, a baselines section for the baselines' keys).
class FileDoor {
 public:
  FileDoor() { cloud_ = folder_.write("cloud.xyz", "5 5 0\n5.1 5 0\n"); }

  std::string read(const OptionRange& r, double v) const {
    YAML::Node root = YAML::Load(kBase);
    root["robot"]["urdf"] = test::projectDir() + "/robots/planar4/planar4.urdf";
    root["robot"]["joint_limits"] = test::projectDir() + "/robots/planar4/joint_limits.yaml";
    const std::string key = r.file_key;
    YAML::Node value(yamlNumber(v));
    if (key == "obstacles[k].resolution") {
      YAML::Node cloud;
      cloud["name"] = "cloud";
      cloud["shape"] = "point_cloud";
      cloud["file"] = cloud_;
      cloud["resolution"] = value;
      root["obstacles"].push_back(cloud);
    } else if (key.rfind("camera.", 0) == 0 || key.rfind("self_filter.", 0) == 0) {
      // The camera's keys are read with perception: camera, which needs the MuJoCo plant; the
      // range of min_range and max_range with a partner that is valid at both ends.
      root["plant"] = "mujoco";
      root["perception"] = "camera";
      root["camera"]["min_range"] = 0;
      root["camera"]["max_range"] = 1000;
      root[key.substr(0, key.find('.'))][r.key()] = value;
    } else if (key.rfind("task.trajectory.", 0) == 0) {
      root["task"]["trajectory"][r.key()] = value;
    } else {
      const std::string section = key.substr(0, key.find('.'));
      root[section][r.key()] = value;
      if (r.key() == "sigma1") root[section]["sigma2"] = yamlNumber(sigma2For(v));
      if (r.key() == "sigma2") root[section]["sigma1"] = yamlNumber(sigma1For(v));
    }
    const std::string path = folder_.write("s.yaml", YAML::Dump(root));
    return thrown([&] { readScenario(path); });
  }

 private:
  static constexpr const char* kBase = R"(name: ranges
robot: {tip: tip, initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]}
task:
  axes: [x, y]
  trajectory: {type: circle, center: [1.8, 0, 0], radius: 0.6, period: 12}
obstacles:
  - {name: disc, shape: sphere, radius: 0.1, pose: {position: [3.1, -0.65, 0]}}
controller: {duration: 0.2}
methods: [irk, dls]
)";
  test::TempFolder folder_{"option_ranges"};
  std::string cloud_;
};

TEST(OptionRanges, EveryEntryHasACppDoorAndOneName) {
  const auto doors = cppDoors();
  std::set<std::string> names;
  for (const OptionRange* r : optionRanges()) {
    EXPECT_TRUE(doors.count(r->name)) << r->name << " has no door in this test";
    EXPECT_TRUE(names.insert(r->name).second) << r->name << " is in the table twice";
    EXPECT_LT(r->lo, r->hi) << r->name;
  }
  EXPECT_EQ(names.size(), doors.size()) << "a door here for an option the table does not have";
}

TEST(OptionRanges, TheCppApiTakesEachEndAndRefusesJustPastItInTheTablesWords) {
  const auto doors = cppDoors();
  for (const OptionRange* r : optionRanges()) {
    const Door& door = doors.at(r->name);
    for (const double end : {r->lo, r->hi}) EXPECT_EQ(thrown([&] { door(end); }), "") << r->name << " = " << end;
    for (const double past : {below(r->lo), above(r->hi)}) {
      EXPECT_EQ(thrown([&] { door(past); }), std::string(r->name) + ": " + rangeText(*r, past)) << r->name;
    }
    EXPECT_EQ(thrown([&] { door(NAN); }), std::string(r->name) + ": expected a finite number, got nan") << r->name;
  }
}

TEST(OptionRanges, TheScenarioFileTakesEachEndAndRefusesJustPastItNamingTheKeyAndLine) {
  const FileDoor file;
  for (const OptionRange* r : optionRanges()) {
    for (const double end : {r->lo, r->hi}) EXPECT_EQ(file.read(*r, end), "") << r->file_key << " = " << end;
    for (const double past : {below(r->lo), above(r->hi)}) {
      const std::string error = file.read(*r, past);
      const std::string key = r->file_key;
      const std::string shown = key == "obstacles[k].resolution" ? "obstacles[1].resolution" : key;
      EXPECT_NE(error.find("s.yaml: " + shown + " (line "), std::string::npos) << error;
      EXPECT_NE(error.find("): " + rangeText(*r, past)), std::string::npos) << error;
    }
  }
}

TEST(OptionRanges, TheTunableParametersAreTheTablesEntries) {
  for (const TunableParameter& p : tunableParameters()) {
    const OptionRange* entry = nullptr;
    for (const OptionRange* r : optionRanges()) {
      if (p.section + "." + p.name == r->file_key) entry = r;
    }
    ASSERT_NE(entry, nullptr) << p.name;
    EXPECT_EQ(p.lo, entry->lo) << p.name;
    EXPECT_EQ(p.hi, entry->hi) << p.name;
  }
}

}  // namespace
}  // namespace irk
