#pragma once
// Parsing and formatting helpers shared by the irk commands.

#include <Eigen/Core>
#include <string>

namespace irk {

/// True when `text` is a decimal number exactly as written: an optional sign, digits with an optional
/// '.', an optional exponent ("-1.5", "2e7", ".5"), or nan, inf, infinity; nothing around it. Not a
/// hex float (0x1p3), a lone exponent (1e), a unit (3s) or an empty text. The one reading of the
/// numbers typed on the command line.
bool isDecimalNumber(const std::string& text);

/// Parses "v1,v2,..." into finite doubles, each item a decimal number (isDecimalNumber) with spaces
/// around it allowed. `what` names the argument in error messages.
/// @throws InputError naming the argument and the offending item.
Eigen::VectorXd parseVectorList(const std::string& text, const std::string& what);

/// Fixed-point format with `decimals` decimals, right-aligned in `width` (inf shown as "inf").
std::string fixed(double value, int decimals, int width = 0);

/// Pads or leaves `text` to at least `width` characters (left-aligned).
std::string padRight(const std::string& text, std::size_t width);

}  // namespace irk
