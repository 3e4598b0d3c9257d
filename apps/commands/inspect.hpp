#pragma once
// `irk inspect`: a robot's chain, limits, collision elements and tip kinematics at q.

#include <optional>
#include <ostream>
#include <string>

namespace irk::apps {

struct InspectArgs {
  std::string urdf;         ///< URDF file.
  std::string base;         ///< Base link; empty: URDF root.
  std::string tip;          ///< Tip link; empty: the single tip of the actuated chain.
  std::string q;            ///< "v1,v2,...": empty: the model's neutral configuration.
  std::string limits_file;  ///< joint_limits.yaml; empty: none.
  bool jacobian = false;    ///< Also print the tip Jacobian and its singular values.
  std::string link_geometry = "capsule";  ///< capsule | capsules | convex | convex_parts | mesh: the shapes listed.
  /// convex_parts: how far the parts may reach outside their mesh (m); empty: the default.
  std::optional<double> part_tolerance;
  std::string html;         ///< Also write the viewer of the robot at q to this file; empty: none.
  bool force = false;       ///< Replace an existing html (or --write-srdf) file that irk wrote.
  std::string srdf;         ///< An SRDF whose disabled pairs are listed; empty: the generated ones.
  std::string write_srdf;   ///< Also write the generated disabled pairs as an SRDF; empty: none.
  std::string write_mjcf;   ///< Also write the robot's MuJoCo model (no obstacles); empty: none.
  /// "In collision" for the generated pairs (m; d_S); empty: VpcmOptions' default.
  std::optional<double> safety_distance;
};

/// Writes the report to `out` only once all of it is computed.
/// @throws InputError on bad input (nothing is written then).
void runInspect(const InspectArgs& args, std::ostream& out);

}  // namespace irk::apps
