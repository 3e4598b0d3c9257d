#pragma once
/// @file
/// The link pairs that self-collision skips when no SRDF names them: computed as MoveIt's Setup
/// Assistant computes an SRDF's disable_collisions (adjacent links, pairs in collision at the
/// default configuration, pairs always or never in collision over random configurations), and
/// written as an SRDF.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "irk/geometry/proximity.hpp"
#include "irk/model.hpp"

namespace irk::geometry {

/// Why a link pair is skipped (MoveIt's reason attribute of <disable_collisions>).
enum class DisableReason {
  kAdjacent,  ///< Links on one body, or on bodies with no link of collision geometry between them.
  kDefault,   ///< Closer than the threshold at options.default_configuration (empty: the neutral one).
  kAlways,    ///< Closer than the threshold in at least kAlwaysFraction of the samples.
  kNever,     ///< Never closer than the threshold in any sample.
};
/// "Adjacent", "Default", "Always" or "Never", as MoveIt writes them.
const char* to_string(DisableReason reason);

struct DisabledPair {
  std::string link1, link2;
  DisableReason reason = DisableReason::kAdjacent;
};

/// Random configurations drawn (uniform within the position limits, [−π, π] for a joint without
/// them) from a std::mt19937_64 seeded with kDisabledPairSeed: the same pairs on every machine.
inline constexpr int kDisabledPairSamples = 10000;
inline constexpr std::uint64_t kDisabledPairSeed = 23;
/// A pair closer than the threshold in at least this fraction of the samples is "always" (MoveIt's
/// default min_collision_fraction).
inline constexpr double kAlwaysFraction = 0.95;

/// The pairs of links with collision geometry to skip, each with its reason (first that applies,
/// in the order of DisableReason). "In collision" is "the link shapes of the self rows (the link
/// capsules) closer than options.self_collision_distance" (d_S). Ordered by link index.
/// @throws InputError when options.default_configuration is not empty, finite and of the model's size.
std::vector<DisabledPair> generateDisabledPairs(const RobotModel& model, const ProximityOptions& options);

/// The number of pairs of distinct links with collision geometry (what the pairs are out of).
int linkPairCount(const RobotModel& model);

/// The link names of each pair (ProximityOptions::disabled_pairs).
std::vector<std::pair<std::string, std::string>> pairNames(const std::vector<DisabledPair>& pairs);

/// The lines that say how many pairs were disabled and why: a total, then one line a reason.
std::vector<std::string> disabledPairsReport(const RobotModel& model, const std::vector<DisabledPair>& pairs,
                                             double threshold);

/// The first line of an SRDF irk writes (the OutputFile marker: such a file may be replaced).
inline constexpr const char* kSrdfMarker = "<!-- written by irk inspect --write-srdf -->";

/// An SRDF holding the pairs as <disable_collisions link1 link2 reason>, for robot `robot`.
std::string srdfText(const std::string& robot, const std::vector<DisabledPair>& pairs);

/// The disable_collisions pairs of an SRDF for `model`: as readSrdfDisabledPairs, and a link name the
/// model does not know is an error naming the file, the line and the link.
std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::string& path,
                                                                       const RobotModel& model);

}  // namespace irk::geometry
