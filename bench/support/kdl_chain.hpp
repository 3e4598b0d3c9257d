#pragma once
// An Orocos KDL chain built straight from urdfdom's parse tree (independent of irk's loader), used as
// the reference for forward kinematics and Jacobians.

#include <kdl/chain.hpp>
#include <string>

namespace irk::reference {

/// The KDL chain from `base` to `tip` of the URDF file, with one segment per URDF joint on the path.
KDL::Chain kdlChainFromUrdf(const std::string& urdf_path, const std::string& base,
                            const std::string& tip);

/// The same from URDF text.
KDL::Chain kdlChainFromUrdfString(const std::string& urdf_xml, const std::string& base, const std::string& tip);

}  // namespace irk::reference
