// SIGINT/SIGTERM while a command drives the robot: the handler only records
// the signal; the command stops the robot, finishes its log rows and its
// summary, then exits 128 + signal.
#pragma once

#include <signal.h>

namespace htetro::host {

/// The signal received while a StopSignalScope is alive (0: none).
extern volatile sig_atomic_t g_stop_signal;

/// Records SIGINT and SIGTERM in g_stop_signal (clearing it first) for its
/// lifetime, without SA_RESTART, so a blocking poll returns at once; the
/// previous handlers come back on destruction.
class StopSignalScope {
 public:
  StopSignalScope();
  ~StopSignalScope();
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

}  // namespace htetro::host
