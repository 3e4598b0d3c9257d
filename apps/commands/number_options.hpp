#pragma once
// The one reading of the numbers given to the command line's options (--rate, --cycles, ...): a
// decimal number exactly as written, nothing around it, so that every option takes and refuses
// the same texts and says so in one line naming the option and the text.

#include <string>

namespace irk::apps {

/// The number `text` gives option `name`: an optional sign, digits with an optional '.', an optional
/// exponent ("-1.5", "2e7", ".5"), or nan, inf (which the option's own range then names).
/// @throws InputError("NAME 'TEXT': expected a number") for anything else: an empty text, a space
///         before or after, a hex float (0x1p3), a lone exponent (1e), a unit (3s); and for a number
///         beyond a double's range (1e400, 1e-400), which would otherwise be named inf or 0.
double numberOption(const std::string& name, const std::string& text);

/// A whole number from lo to hi, written in digits (an optional sign, then 0-9 only: 2.0 and 1e1 are
/// not whole numbers as written).
/// @throws InputError("NAME 'TEXT': not a whole number: expected one from LO to HI") for a fraction
///         or no number, and ("NAME 'TEXT': expected a whole number from LO to HI") for a number
///         outside, named as typed (never as clamped).
long long wholeOption(const std::string& name, const std::string& text, long long lo, long long hi);

}  // namespace irk::apps
