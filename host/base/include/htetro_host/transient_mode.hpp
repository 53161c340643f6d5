// The names of the transient_mode parameter on command lines and in reports.
#pragma once

#include <string>

namespace htetro::host {

/// `--transient lambda|icr-path` -> the transient_mode parameter (0 or 1); false otherwise.
bool parse_transient_mode(const std::string& s, double* out);
/// "lambda" or "icr-path" for a transient_mode value.
const char* transient_mode_name(double mode);

}  // namespace htetro::host
