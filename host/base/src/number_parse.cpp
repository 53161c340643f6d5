#include "htetro_host/number_parse.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace htetro::host {

bool parse_decimal(const std::string& s, double* out) {
  // Allowed characters only: digits, one sign at the start or after an
  // exponent, '.', 'e'/'E'. This refuses hex, inf, nan and whitespace.
  if (s.empty() || s.size() > 64) return false;
  bool digit = false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c >= '0' && c <= '9') {
      digit = true;
    } else if (c == '-' || c == '+') {
      if (i != 0 && s[i - 1] != 'e' && s[i - 1] != 'E') return false;
    } else if (c != '.' && c != 'e' && c != 'E') {
      return false;
    }
  }
  if (!digit) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parse_unsigned(const std::string& s, uint64_t* out) {
  if (s.empty() || s.size() > 19) return false;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10u + static_cast<uint64_t>(c - '0');
  }
  *out = v;
  return true;
}

bool parse_decimal_in(const std::string& s, double lo, double hi, double* out) {
  double v = 0.0;
  if (!parse_decimal(s, &v) || !(v > lo) || !(v < hi)) return false;
  *out = v;
  return true;
}

bool parse_unsigned_in(const std::string& s, uint64_t lo, uint64_t hi, uint64_t* out) {
  uint64_t v = 0;
  if (!parse_unsigned(s, &v) || v < lo || v > hi) return false;
  *out = v;
  return true;
}

}  // namespace htetro::host
