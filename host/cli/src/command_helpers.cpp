// Pieces several `htetro` commands share (cli.hpp).
#include <sstream>

#include "htetro_host/cli.hpp"
#include "htetro_host/config_file.hpp"

namespace htetro::host {

int resolve_run_config(const char* cmd, const std::string& profile, const std::string& config_path,
                       RunConfig* out, std::ostream& err) {
  if (!config_for_profile(profile, out)) {
    return err << cmd << ": --profile needs " << profile_names() << '\n', kExitBadInput;
  }
  std::string e;
  if (!config_path.empty() && !load_config_file(config_path, profile, out, &e)) {
    return err << cmd << ": " << e << '\n', kExitBadInput;
  }
  return kExitOk;
}

std::string waypoint_argument(double sx, double sy, const std::vector<std::pair<double, double>>& w) {
  std::ostringstream s;
  s.precision(6);
  s << sx << ',' << sy;
  for (const auto& p : w) s << ';' << p.first << ',' << p.second;
  return s.str();
}

}  // namespace htetro::host
