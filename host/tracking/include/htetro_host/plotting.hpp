// Runs the plotting scripts tools/plot_*.py with /usr/bin/python3
// (Debian's python3-matplotlib). The tools folder is $HTETRO_TOOLS_DIR, or
// the source tree's tools/ as configured at build time.
#pragma once

#include <string>
#include <vector>

namespace htetro::host {

/// The folder holding plot_*.py.
std::string tools_dir();
/// Runs `/usr/bin/python3 tools_dir()/script args...`; returns its exit
/// status (127 when it could not be started) and fills error on failure.
int run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string* error);

}  // namespace htetro::host
