// The `htetro` command line, callable in-process (tests) and from main().
// Every command parses by CLI11 (command_line.hpp): `htetro COMMAND --help`
// lists its options with units and defaults; numbers are strict.
//   htetro sim [--shape I|L|Z|O|T|S|J] [--course FILE] [--start X,Y,THETA_DEG]
//              [--log FILE] [--plot FILE] [--seed N] [--ideal] [--timeout S] [--quiet]
//              [--profile default|ideal|hardware] [--config FILE]   (--ideal = --profile ideal)
//   htetro experiment [--out DIR] [--seed N] [--jobs N] [--no-plots] [--profile P] [--config FILE]
//   htetro config [--profile P] [--config FILE]   (config_file.hpp)
//   htetro param --port DEV [--baud N] [NAME [VALUE]]   (param_cli.cpp)
//   htetro sim --sil [--shape S] [--seed N] [--ideal] [track options]   (spawns htetro-fw-sim, tracks
//              through its pty; sil_cli.cpp)
//   htetro track --port DEV [--baud N] [--shape S] [--course FILE] [--pose odom|udp:PORT] [--log FILE]
//   htetro monitor --port DEV [--baud N] [--duration S]
//   htetro shape --port DEV S | htetro unlock --port DEV | htetro clear-faults --port DEV
//   htetro plan FROM TO | htetro plan --table   [--clearance F] [--unlatched-rests]
// Exit status: 0 completed, 1 not completed (timeout), 2 bad input (options,
// files, a --port that is not a serial port, a log that cannot be written),
// 3 link or robot error (device missing/busy, handshake or version mismatch,
// link lost, latched faults, poses lost), 4 a helper tool failed (the plot
// script), 128+N stopped by signal N (130 SIGINT, 143 SIGTERM).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "htetro_host/exit_status.hpp"
#include "htetro_host/transient_mode.hpp"

namespace htetro::host {

/// The usage lines of every command (cli.cpp).
extern const char* const kUsage;

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_tty);

int run_sim_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                    bool err_is_tty);
int run_track_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                      bool err_is_tty);
int run_monitor_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// cmd: "shape", "unlock" or "clear-faults".
int run_lock_command(const std::string& cmd, const std::vector<std::string>& args, std::ostream& out,
                     std::ostream& err);
int run_sil_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                    bool err_is_tty);
/// `htetro plan`: the transformation planner (htetro/transform_plan.hpp); 0 or 2.
int run_plan_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_experiment_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `htetro param --port DEV [NAME [VALUE]]`: lists, reads or sets firmware parameters.
int run_param_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `htetro config [--profile P] [--config FILE]`: prints the configuration as TOML.
int run_config_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

struct RunConfig;
/// The defaults of `profile` with the config file (if any) over them;
/// kExitOk, or kExitBadInput after one line "cmd: what" on err.
int resolve_run_config(const char* cmd, const std::string& profile, const std::string& config_path,
                       RunConfig* out, std::ostream& err);

/// "x,y;x,y;..." of the start and the waypoints, for the plot scripts.
std::string waypoint_argument(double start_x, double start_y,
                              const std::vector<std::pair<double, double>>& w);

}  // namespace htetro::host
