#pragma once
// ModelOptions' limits applied to a chain's joints: the last step of building a RobotModel from URDF
// (urdf_loader.cpp), in a file of its own.

#include <functional>
#include <string>
#include <vector>

#include "irk/model.hpp"

namespace irk::detail {

/// Applies options' acceleration, jerk, velocity and position limits to `joints` (the chain's).
/// A name the URDF has (`in_urdf`) but the chain does not is skipped; a name the URDF does not have,
/// a value that is not finite (and > 0 for the rates), a velocity above the URDF's and a position
/// outside its range (or on a continuous joint) throw InputError "SOURCE: WHAT".
void applyLimitOptions(std::vector<Joint>& joints, const ModelOptions& options,
                       const std::function<bool(const std::string&)>& in_urdf, const std::string& source);

}  // namespace irk::detail
