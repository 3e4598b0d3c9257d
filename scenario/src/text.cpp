#include "irk/scenario/text.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "irk/errors.hpp"

namespace irk {

namespace {

// The length of the digits at text[at...].
std::size_t digitsAt(const std::string& text, std::size_t at) {
  std::size_t n = 0;
  while (at + n < text.size() && std::isdigit(static_cast<unsigned char>(text[at + n]))) ++n;
  return n;
}

std::string trimmedSpaces(const std::string& text) {
  const std::size_t first = text.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(' ') - first + 1);
}

}  // namespace

bool isDecimalNumber(const std::string& text) {
  std::size_t at = text.empty() || (text[0] != '+' && text[0] != '-') ? 0 : 1;
  std::string word = text.substr(at);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (word == "nan" || word == "inf" || word == "infinity") return true;
  const std::size_t whole = digitsAt(text, at);
  at += whole;
  std::size_t fraction = 0;
  if (at < text.size() && text[at] == '.') at += 1 + (fraction = digitsAt(text, at + 1));
  if (whole + fraction == 0) return false;
  if (at < text.size() && (text[at] == 'e' || text[at] == 'E')) {
    ++at;
    if (at < text.size() && (text[at] == '+' || text[at] == '-')) ++at;
    const std::size_t exponent = digitsAt(text, at);
    if (exponent == 0) return false;
    at += exponent;
  }
  return at == text.size();
}

Eigen::VectorXd parseVectorList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::string number = trimmedSpaces(item);
    errno = 0;
    const double value = isDecimalNumber(number) ? std::strtod(number.c_str(), nullptr) : NAN;
    if (errno == ERANGE || !std::isfinite(value)) {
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
