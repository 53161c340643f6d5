// `htetro`: the dispatch of the command line to one command a file (cli.hpp).
#include "htetro_host/cli.hpp"

namespace htetro::host {

const char* const kUsage =
    "usage: htetro sim [--shape I|L|Z|O|T|S|J] [--reshape S] [--course FILE] [--start X,Y,THETA_DEG]\n"
    "                  [--log FILE] [--plot FILE] [--seed N] [--ideal] [--timeout S] [--quiet]\n"
    "                  [--profile default|ideal|hardware] [--config FILE] [--transient lambda|icr-path]\n"
    "       htetro experiment [--out DIR] [--seed N] [--jobs N] [--no-plots] [--profile P] [--config FILE] "
    "[--sweep]\n"
    "                         [--transient lambda|icr-path] [--transients [--transients-per-shape N]]\n"
    "                         [--reshape [--plot-dir DIR]]   (all 42 shape transitions: reshape.md)\n"
    "                         [--follower segments|continuous] [--follower]   (alone: the follower study)\n"
    "                         [--localisation [--localisation-runs N]]   (odometry vs localiser vs fused: "
    "localisation.md)\n"
    "       htetro config [--profile P] [--config FILE]   (prints the configuration as TOML)\n"
    "       htetro param --port DEV [NAME [VALUE]]\n"
    "       htetro sim --sil [--shape S] [--seed N] [--ideal] [every track option but --port and --baud]\n"
    "       htetro track --port DEV [--baud N] [--shape S] [--course FILE] [--pose odom|udp:PORT] [--log "
    "FILE]\n"
    "                    [--pose-bind ADDR] [--pose-sender ADDR:PORT] [--pose-timeout S] [--clear-faults]\n"
    "       htetro monitor --port DEV [--baud N]\n"
    "       htetro shape --port DEV S | unlock --port DEV | clear-faults --port DEV\n"
    "       htetro plan FROM TO | plan --table [--clearance F] [--unlatched-rests]\n"
    "htetro COMMAND --help (and htetro sim --sil --help): every option with its unit and default\n";

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_tty) {
  if (args.empty()) {
    err << kUsage;
    return kExitBadInput;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "sim") {
    for (const std::string& a : rest) {
      if (a == "--sil") return run_sil_command(rest, out, err, err_is_tty);
    }
    return run_sim_command(rest, out, err, err_is_tty);
  }
  if (args[0] == "track") return run_track_command(rest, out, err, err_is_tty);
  if (args[0] == "monitor") return run_monitor_command(rest, out, err);
  if (args[0] == "shape" || args[0] == "unlock" || args[0] == "clear-faults") {
    return run_lock_command(args[0], rest, out, err);
  }
  if (args[0] == "experiment") return run_experiment_command(rest, out, err);
  if (args[0] == "plan") return run_plan_command(rest, out, err);
  if (args[0] == "config") return run_config_command(rest, out, err);
  if (args[0] == "param") return run_param_command(rest, out, err);
  if (args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    out << kUsage;
    return kExitOk;
  }
  err << "htetro: unknown command '" << args[0] << "'\n" << kUsage;
  return kExitBadInput;
}

}  // namespace htetro::host
