#include "number_options.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "irk/errors.hpp"
#include "irk/scenario/text.hpp"

namespace irk::apps {

double numberOption(const std::string& name, const std::string& text) {
  if (!isDecimalNumber(text)) throw InputError(name + " '" + text + "': expected a number");
  errno = 0;
  const double value = std::strtod(text.c_str(), nullptr);
  // 1e400 would be named inf and 1e-400 named 0: neither is what was typed.
  if (errno == ERANGE) {
    throw InputError(name + " '" + text + "': expected a number a double holds (of size 1e-307 to 1e308, or 0)");
  }
  return value;
}

long long wholeOption(const std::string& name, const std::string& text, long long lo, long long hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  const std::size_t sign = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  if (text.size() == sign || !std::all_of(text.begin() + static_cast<std::ptrdiff_t>(sign), text.end(),
                                          [](unsigned char c) { return std::isdigit(c) != 0; })) {
    throw InputError(name + " '" + text + "': not a whole number: expected one from " + range);
  }
  // Compared as doubles (exact below 2^53, beyond every range here), so that a number beyond long
  // long is named as typed, never clamped.
  const double value = std::strtod(text.c_str(), nullptr);
  if (!(value >= static_cast<double>(lo) && value <= static_cast<double>(hi))) {
    throw InputError(name + " '" + text + "': expected a whole number from " + range);
  }
  return static_cast<long long>(value);
}

}  // namespace irk::apps
