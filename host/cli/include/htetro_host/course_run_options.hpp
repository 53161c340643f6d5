// The command-line options `htetro sim`, `htetro track` and `htetro sim --sil`
// share (CLI11, command_line.hpp): the shape, the course, the start pose, the
// log, the time limit, the progress display, the transients and the follower.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

#include "htetro_host/runner.hpp"

namespace htetro::host {

struct CourseRunArgs {
  std::string shape = "O";                ///< one of I L Z O T S J
  std::string course_path;                ///< empty: the paper's course
  std::string start = "0,0,0";            ///< X,Y [m], THETA [deg]
  std::string log_path;                   ///< empty: no log
  double timeout = RunOptions().timeout;  ///< robot time limit [s]
  bool quiet = false;                     ///< no progress display
  std::string transient;                  ///< lambda|icr-path; empty: not given
  std::string follower;                   ///< segments|continuous; empty: not given
};

/// Adds the options to app; transient_default and follower_default say in
/// --help what applies when the option is not given.
void add_course_run_options(CLI::App& app, CourseRunArgs* a, const std::string& transient_default,
                            const std::string& follower_default);

/// The follower's name (segments|continuous), refused with "needs segments or continuous".
CLI::Validator follower_check();
/// The transients' name (lambda|icr-path), refused with "needs lambda or icr-path".
CLI::Validator transient_check();

/// The parsed options into o (shape, start, timeout, the course loaded from
/// its file); kExitOk, or kExitBadInput after one line "cmd: what" on err.
/// transient_mode and follower: the values given, -1 when not given.
int apply_course_run_args(const CourseRunArgs& a, const char* cmd, RunOptions* o, double* transient_mode,
                          int* follower, std::ostream& err);

}  // namespace htetro::host
