// The disabled self-collision pairs computed as MoveIt's Setup Assistant computes them, their
// report and their SRDF.

#include "irk/geometry/self_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "irk/errors.hpp"
#include "irk/kinematics.hpp"

namespace irk::geometry {

namespace {

// The model's links that have collision geometry (the ones with link shapes), in link order.
std::vector<int> shapedLinks(const RobotModel& model) {
  std::vector<int> links;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    if (!model.links()[l].collisions.empty()) links.push_back(static_cast<int>(l));
  }
  return links;
}

// Links on one body, or on bodies with no shaped link between them: parent and child in the chain,
// across fixed joints and links without geometry.
bool adjacent(const RobotModel& model, const std::vector<int>& shaped, int a, int b) {
  int lo = model.links()[a].body, hi = model.links()[b].body;
  if (lo > hi) std::swap(lo, hi);
  return std::none_of(shaped.begin(), shaped.end(), [&](int l) {
    const int body = model.links()[l].body;
    return body > lo && body < hi;
  });
}

// A configuration drawn uniformly within the position limits ([−π, π] without them), from 53 bits
// of each draw (the same on every standard library, unlike std::uniform_real_distribution).
Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.numJoints());
  for (int i = 0; i < model.numJoints(); ++i) {
    const Joint& j = model.joints()[i];
    const bool limited = j.hasPositionLimits();
    const double lo = limited ? j.limits.lower : -M_PI, hi = limited ? j.limits.upper : M_PI;
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    q[i] = lo + u * (hi - lo);
  }
  return q;
}

// Marks in `close` (num_links², by model link) the link pairs closer than `threshold` at q.
void closePairs(const RobotModel& model, Proximity& proximity, KinematicsData& data, const Eigen::VectorXd& q,
                double threshold, std::vector<Witness>& witnesses, std::vector<char>& close) {
  const std::size_t n = model.links().size();
  std::fill(close.begin(), close.end(), 0);
  forwardKinematics(model, data, q);
  witnesses.clear();
  proximity.compute(data, 0.0, witnesses);
  for (const Witness& w : witnesses) {
    if (w.other_link < 0 || !(w.distance < threshold || (threshold == 0.0 && w.distance <= 0.0))) continue;
    close[static_cast<std::size_t>(w.link) * n + static_cast<std::size_t>(w.other_link)] = 1;
    close[static_cast<std::size_t>(w.other_link) * n + static_cast<std::size_t>(w.link)] = 1;
  }
}

// The configuration of the "default" reason: the options', or the neutral one.
Eigen::VectorXd defaultConfiguration(const RobotModel& model, const ProximityOptions& options) {
  const Eigen::VectorXd& q = options.default_configuration;
  if (q.size() == 0) return model.neutralConfiguration();
  if (q.size() != model.numJoints() || !q.allFinite()) {
    throw InputError("ProximityOptions.default_configuration: expected " + std::to_string(model.numJoints()) +
                     " finite values (or none: the neutral configuration), got " + std::to_string(q.size()) +
                     (q.allFinite() ? "" : " with a NaN or an infinity"));
  }
  return q;
}

}  // namespace

const char* to_string(DisableReason reason) {
  switch (reason) {
    case DisableReason::kAdjacent:
      return "Adjacent";
    case DisableReason::kDefault:
      return "Default";
    case DisableReason::kAlways:
      return "Always";
    case DisableReason::kNever:
      return "Never";
  }
  return "Unknown";
}

int linkPairCount(const RobotModel& model) {
  const auto n = static_cast<int>(shapedLinks(model).size());
  return n * (n - 1) / 2;
}

std::vector<DisabledPair> generateDisabledPairs(const RobotModel& model, const ProximityOptions& options) {
  const Eigen::VectorXd q_default = defaultConfiguration(model, options);
  const std::vector<int> shaped = shapedLinks(model);
  ProximityOptions sampling = options;
  sampling.self_collision = true;
  sampling.generate_disabled_pairs = false;
  sampling.disabled_pairs.clear();
  // Witnesses out to the threshold (a query distance of at least a micrometre: 0 means touching).
  sampling.query_distance = std::max(options.self_collision_distance, 1e-6);
  KinematicsData data(model);
  std::vector<Witness> witnesses;
  const std::size_t n = model.links().size();
  std::vector<char> close(n * n, 0), at_default;
  // The default configuration on the run's shape, which its self rows measure (convex and
  // convex_parts: two end-to-end cylinders apart were "in collision" as capsules); the random ones
  // on the capsules, which contain every shape (a pair they never find close never is close), at
  // a capsule's cost.
  if (sampling.link_geometry == LinkGeometry::kExactMeshes) sampling.link_geometry = LinkGeometry::kCapsule;  // its self rows' shape
  {
    Proximity proximity(model, {}, sampling);
    closePairs(model, proximity, data, q_default, options.self_collision_distance, witnesses, close);
    at_default = close;
  }
  if (sampling.link_geometry != LinkGeometry::kCapsules) sampling.link_geometry = LinkGeometry::kCapsule;
  Proximity proximity(model, {}, sampling);
  std::vector<int> counts(n * n, 0);
  std::mt19937_64 rng(kDisabledPairSeed);
  for (int s = 0; s < kDisabledPairSamples; ++s) {
    closePairs(model, proximity, data, randomConfiguration(model, rng), options.self_collision_distance, witnesses,
               close);
    for (std::size_t k = 0; k < close.size(); ++k) counts[k] += close[k];
  }
  std::vector<DisabledPair> pairs;
  for (std::size_t x = 0; x < shaped.size(); ++x) {
    for (std::size_t y = x + 1; y < shaped.size(); ++y) {
      const int a = shaped[x], b = shaped[y];
      const std::size_t k = static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b);
      DisableReason reason;
      if (adjacent(model, shaped, a, b)) {
        reason = DisableReason::kAdjacent;
      } else if (at_default[k]) {
        reason = DisableReason::kDefault;
      } else if (counts[k] >= kAlwaysFraction * kDisabledPairSamples) {
        reason = DisableReason::kAlways;
      } else if (counts[k] == 0) {
        reason = DisableReason::kNever;
      } else {
        continue;
      }
      pairs.push_back({model.links()[a].name, model.links()[b].name, reason});
    }
  }
  return pairs;
}

std::vector<std::pair<std::string, std::string>> pairNames(const std::vector<DisabledPair>& pairs) {
  std::vector<std::pair<std::string, std::string>> names;
  for (const DisabledPair& p : pairs) names.emplace_back(p.link1, p.link2);
  return names;
}

std::vector<std::string> disabledPairsReport(const RobotModel& model, const std::vector<DisabledPair>& pairs,
                                             double threshold) {
  const auto count = [&](DisableReason r) {
    return std::to_string(
        std::count_if(pairs.begin(), pairs.end(), [r](const DisabledPair& p) { return p.reason == r; }));
  };
  const int total = linkPairCount(model);
  const std::string d = formatNumber(threshold) + " m";
  return {
      "self-collision: " + std::to_string(pairs.size()) + " of " + std::to_string(total) + " link pairs of " +
          model.name() + " disabled, " + std::to_string(total - static_cast<int>(pairs.size())) +
          " checked (no robot.srdf: computed as MoveIt's Setup Assistant does)",
      "  adjacent: " + count(DisableReason::kAdjacent) + " (one body, or no link with geometry between them)",
      "  default: " + count(DisableReason::kDefault) + " (closer than " + d +
          " at the start: the scenario's initial_q, inspect's --q)",
      "  always: " + count(DisableReason::kAlways) + " (closer than " + d + " in at least " +
          formatNumber(100.0 * kAlwaysFraction) + " % of " + std::to_string(kDisabledPairSamples) +
          " random configurations, seed " + std::to_string(kDisabledPairSeed) + ")",
      "  never: " + count(DisableReason::kNever) + " (never closer than " + d + " in any of them)",
  };
}

}  // namespace irk::geometry
