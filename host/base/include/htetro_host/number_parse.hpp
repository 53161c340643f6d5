// Strict parsing of command-line numbers: the whole text must be the number.
// Decimal only: no hex ("0x10"), no "inf"/"nan", no trailing garbage ("5x",
// "80abc"), no leading whitespace or '+' sign for integers.
#pragma once

#include <cstdint>
#include <string>

namespace htetro::host {

/// A finite decimal number ("1", "-0.5", "2.5e-3").
bool parse_decimal(const std::string& text, double* out);

/// A non-negative decimal integer of at most 19 digits.
bool parse_unsigned(const std::string& text, uint64_t* out);

/// parse_decimal and lo < value < hi (exclusive).
bool parse_decimal_in(const std::string& text, double lo, double hi, double* out);

/// parse_unsigned and lo <= value <= hi.
bool parse_unsigned_in(const std::string& text, uint64_t lo, uint64_t hi, uint64_t* out);

}  // namespace htetro::host
