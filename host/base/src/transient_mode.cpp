#include "htetro_host/transient_mode.hpp"

namespace htetro::host {

bool parse_transient_mode(const std::string& s, double* out) {
  if (s == "lambda") return *out = 0.0, true;
  if (s == "icr-path" || s == "icr_path") return *out = 1.0, true;
  return false;
}

const char* transient_mode_name(double mode) {
  return mode > 0.5 ? "icr-path" : "lambda";
}

}  // namespace htetro::host
