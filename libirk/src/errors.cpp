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

std::vector<std::string> splitNames(const std::string& text, const std::string& what) {
  const std::string where = what + " '" + text + "': ";
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::size_t stop = comma == std::string::npos ? text.size() : comma;
    std::size_t first = start, last = stop;
    while (first < last && (text[first] == ' ' || text[first] == '\t')) ++first;
    while (last > first && (text[last - 1] == ' ' || text[last - 1] == '\t')) --last;
    const std::string name = text.substr(first, last - first);
    if (name.empty()) {
      if (comma == std::string::npos && names.empty()) throw InputError(where + "expected at least one name, got none");
      throw InputError(where + "name " + std::to_string(names.size() + 1) + " is empty");
    }
    for (const std::string& seen : names) {
      if (seen == name) throw InputError(where + "'" + name + "' is listed twice");
    }
    names.push_back(name);
    if (comma == std::string::npos) return names;
    start = comma + 1;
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

std::string formatPoint(const Eigen::Vector3d& p) {
  return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
}

}  // namespace irk
