// The proximity query's cost per cycle along a run: reads a scenario and the joint path of one of
// its runs (METHOD.csv of `irk run`), and times the query of the scenario's link shape at each
// recorded configuration, in thread CPU time (the 2-core machine is shared: wall time drifts).
//
//   build/bench/proximity_replay SCENARIO RUN_DIR/irk.csv [REPEATS=3] [MAX_CYCLES]
//
// Prints the median, mean and p99 over the cycles (README, "The give-way comparison").

#include <time.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

#include "irk/geometry/proximity.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/scenario.hpp"

namespace {

double cpuMicroseconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

// The q columns (after t) of each row of a run's CSV, at most `max` rows.
std::vector<Eigen::VectorXd> jointPath(const std::string& csv_path, int joints, std::size_t max) {
  std::ifstream csv(csv_path);
  std::string line;
  std::getline(csv, line);  // the header
  std::vector<Eigen::VectorXd> path;
  while (path.size() < max && std::getline(csv, line)) {
    std::stringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');
    Eigen::VectorXd q(joints);
    for (int j = 0; j < joints; ++j) {
      std::getline(cells, cell, ',');
      q[j] = std::stod(cell);
    }
    path.push_back(q);
  }
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: proximity_replay SCENARIO RUN.csv [REPEATS] [MAX_CYCLES]\n";
    return 2;
  }
  try {
    const irk::Scenario s = irk::readScenario(argv[1]);
    const int repeats = argc > 3 ? std::stoi(argv[3]) : 3;
    const std::size_t max = argc > 4 ? std::stoul(argv[4]) : static_cast<std::size_t>(-1);
    const std::vector<Eigen::VectorXd> path = jointPath(argv[2], s.model->numJoints(), max);
    irk::geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
    irk::KinematicsData data(*s.model);
    std::vector<irk::Witness> witnesses;
    witnesses.reserve(1024);
    std::vector<double> us;
    for (int r = 0; r < repeats; ++r) {
      for (std::size_t k = 0; k < path.size(); ++k) {
        irk::forwardKinematics(*s.model, data, path[k]);
        const double start = cpuMicroseconds();
        witnesses.clear();
        proximity.compute(data, s.controller.dt * static_cast<double>(k), witnesses);
        us.push_back(cpuMicroseconds() - start);
      }
    }
    if (us.empty()) throw std::runtime_error(std::string(argv[2]) + ": no rows");
    std::sort(us.begin(), us.end());
    double mean = 0.0;
    for (const double t : us) mean += t / static_cast<double>(us.size());
    std::cout << irk::geometry::to_string(s.proximity.link_geometry) << ": proximity per cycle median "
              << us[us.size() / 2] << " us, mean " << mean << " us, p99 " << us[us.size() * 99 / 100] << " us over "
              << us.size() << " cycles\n";
  } catch (const std::exception& e) {
    std::cerr << "proximity_replay: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
