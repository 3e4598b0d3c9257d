#pragma once
/// @file
/// The error type for bad user input. Numerical outcomes (infeasible, singular) are statuses, never
/// exceptions. There is no third channel: the code keeps no asserts (a release build would drop
/// them); internal invariants are what the tests, the sanitizer build and the fuzz targets check.

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace irk {

/// Thrown for bad input: a malformed file, a wrong size, a NaN, contradicting limits. The message
/// names the source (file path, or the argument), the element and the offending value, in the form
/// "SOURCE: ELEMENT: expected X, got Y".
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

/// Throws InputError("what: expected `expected` elements, got `actual`") unless actual == expected.
void checkSize(long actual, long expected, const char* what);

/// "expected a finite value > 0, got VALUE": the one wording of that check, for callers that name
/// the element their own way.
std::string expectedPositive(double value);

/// Throws InputError("what: expected a finite value > 0, got VALUE") unless value is finite and > 0.
/// (`what` is a C string so that a check in the control loop builds no string unless it fails.)
void requirePositive(double value, const char* what);
inline void requirePositive(double value, const std::string& what) { requirePositive(value, what.c_str()); }

/// The names of a comma-separated list such as "irk,dls" (spaces around a name are dropped): the
/// one reading of such lists (methods, parameters, task axes, figure formats); callers check the
/// names themselves.
/// @throws InputError("WHAT 'TEXT': ...") for no name at all, an empty name (",," or a ',' at
///         either end) or a name given twice.
std::vector<std::string> splitNames(const std::string& text, const std::string& what);

/// Formats a double for messages: shortest round-trip form, "nan", "inf", "-inf".
std::string formatNumber(double value);

/// Formats a point or vector for messages: "(x, y, z)", each by formatNumber.
std::string formatPoint(const Eigen::Vector3d& p);

}  // namespace irk
