// `htetro config`: the configuration (a profile's defaults, or a file over
// them) printed as a commented TOML file.
#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/config_file.hpp"

namespace htetro::host {

int run_config_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string profile = "default", file;
  bool ideal = false;
  CLI::App app(
      "Prints the configuration (the profile's defaults, or FILE over them) as a commented TOML file: "
      "every key with its unit, range and doc; loading it back gives the same configuration.",
      "htetro config");
  app.add_option("--profile", profile, std::string("the defaults to start from: ") + profile_names())
      ->capture_default_str();
  app.add_flag("--ideal", ideal, "the same as --profile ideal");
  app.add_option("--config", file, "a TOML configuration file over the profile's defaults")
      ->type_name("FILE");
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  if (ideal) profile = "ideal";
  RunConfig c;
  if (!config_for_profile(profile, &c)) {
    return err << "htetro config: --profile needs " << profile_names() << '\n', kExitBadInput;
  }
  std::string e;
  if (!file.empty() && !load_config_file(file, profile, &c, &e))
    return err << "htetro config: " << e << '\n', kExitBadInput;
  print_config(out, c);
  return kExitOk;
}

}  // namespace htetro::host
