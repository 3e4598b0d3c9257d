#include "irk/errors.hpp"

#include <cmath>
#include <cstdio>

namespace irk {

void checkSize(long actual, long expected, const char* what) {
  if (actual != expected) {
    throw InputError(std::string(what) + ": expected " + std::to_string(expected) +
                     " elements, got " + std::to_string(actual));
  }
}

std::string expectedPositive(double value) { return "expected a finite value > 0, got " + formatNumber(value); }

void requirePositive(double value, const char* what) {
  if (!(value > 0.0 && std::isfinite(value))) {
    throw InputError(std::string(what) + ": " + expectedPositive(value));
  }
}

std::string formatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

}  // namespace irk
