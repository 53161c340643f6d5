// `htetro config`: the configuration (a profile's defaults, or a file over
// them) printed as a commented TOML file.
#include "htetro_host/cli.hpp"
#include "htetro_host/config_file.hpp"

namespace htetro::host {

int run_config_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string profile = "default", file;
  for (size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--profile" && k + 1 < args.size()) {
      profile = args[++k];
    } else if (args[k] == "--ideal") {
      profile = "ideal";
    } else if (args[k] == "--config" && k + 1 < args.size()) {
      file = args[++k];
    } else if (args[k] == "-h" || args[k] == "--help") {
      out << "usage: htetro config [--profile default|ideal|hardware] [--config FILE]\n"
             "  prints the configuration (the profile's defaults, or FILE over them) as a commented TOML file\n";
      return kExitOk;
    } else {
      return err << "htetro config: unknown or incomplete option '" << args[k] << "'\n", kExitBadInput;
    }
  }
  RunConfig c;
  if (!config_for_profile(profile, &c)) {
    return err << "htetro config: --profile needs " << profile_names() << '\n', kExitBadInput;
  }
  std::string e;
  if (!file.empty() && !load_config_file(file, profile, &c, &e)) return err << "htetro config: " << e << '\n', kExitBadInput;
  print_config(out, c);
  return kExitOk;
}

}  // namespace htetro::host
