#include "irk/scenario/text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "irk/errors.hpp"

namespace irk {

Eigen::VectorXd parseVectorList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      throw InputError(what + ": item " + std::to_string(values.size() + 1) +
                       ": expected a finite number, got '" + item + "'");
    }
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

std::string fixed(double value, int decimals, int width) {
  char buffer[64];
  if (std::isinf(value)) {
    std::snprintf(buffer, sizeof buffer, "%*s", width, value > 0 ? "inf" : "-inf");
  } else {
    std::snprintf(buffer, sizeof buffer, "%*.*f", width, decimals, value);
  }
  return buffer;
}

std::string padRight(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : text + std::string(width - text.size(), ' ');
}

}  // namespace irk
