// `htetro track` in two parts, so that `htetro sim --sil` can take the same
// options on its own command line: the options (CLI11) and the run.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

#include "htetro_host/course_run_options.hpp"
#include "htetro_host/link_cli_util.hpp"

namespace htetro::host {

/// What `htetro track`'s command line sets. The texts are checked by the
/// validators add_track_options adds; run_track converts them.
struct TrackArgs {
  PortArgs port;
  CourseRunArgs run;
  std::string pose = "odom";  ///< odom | udp:PORT | fused:udp:PORT | raw:udp:PORT
  std::string truth;          ///< udp:PORT; empty: none
  std::string odom_std;       ///< "M,DEG"; empty: from --config or the default
  std::string pose_std;       ///< "M,DEG"; empty: from --config or the default
  std::string pose_bind = "127.0.0.1";
  std::string pose_sender;    ///< ADDR:PORT; empty: the first sender
  double pose_timeout = 0.5;  ///< [s]
  bool clear_faults = false;
  std::string config_path;  ///< its [fusion] section; empty: none
};

/// Every option of `htetro track` but --port and --baud (add_port_options).
void add_track_options(CLI::App& app, TrackArgs* a);

/// Runs the course on the firmware at a.port (cmd names the command in
/// messages); the exit status of cli.hpp.
int run_track(const TrackArgs& a, const char* cmd, std::ostream& out, std::ostream& err, bool err_is_tty);

}  // namespace htetro::host
