#pragma once
// Parsing and formatting helpers shared by the irk commands.

#include <Eigen/Core>
#include <string>

namespace irk {

/// Parses "v1,v2,..." into finite doubles. `what` names the argument in error messages.
/// @throws InputError naming the argument and the offending item.
Eigen::VectorXd parseVectorList(const std::string& text, const std::string& what);

/// Fixed-point format with `decimals` decimals, right-aligned in `width` (inf shown as "inf").
std::string fixed(double value, int decimals, int width = 0);

/// Pads or leaves `text` to at least `width` characters (left-aligned).
std::string padRight(const std::string& text, std::size_t width);

}  // namespace irk
