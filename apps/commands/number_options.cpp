#include "number_options.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "irk/errors.hpp"

namespace irk::apps {

namespace {

// The length of the digits at text[at...].
std::size_t digitsAt(const std::string& text, std::size_t at) {
  std::size_t n = 0;
  while (at + n < text.size() && std::isdigit(static_cast<unsigned char>(text[at + n]))) ++n;
  return n;
}

// True when text is [+-](digits[.digits]|.digits)([eE][+-]digits) or [+-](nan|inf|infinity).
bool isDecimal(const std::string& text) {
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

}  // namespace

double numberOption(const std::string& name, const std::string& text) {
  if (!isDecimal(text)) throw InputError(name + " '" + text + "': expected a number");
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
  if (text.size() == sign || digitsAt(text, sign) != text.size() - sign) {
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
