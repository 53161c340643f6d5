// A running htetro-fw-sim (or htetro-avr-sim) for the SIL tests: its pty
// path, its stderr in a temp file; stopped (SIGTERM, reaped) on destruction.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace htetro_test {

/// A running htetro-fw-sim: its pty path, its stderr in a temp file.
class FwSim {
 public:
#ifdef HTETRO_FW_SIM_EXE
  explicit FwSim(std::vector<std::string> args) : FwSim(HTETRO_FW_SIM_EXE, std::move(args)) {}
#endif
  /// Another simulator with the same conventions (htetro-avr-sim: pty path
  /// on the first stdout line).
  FwSim(const std::string& exe, std::vector<std::string> args) {
    char tmpl[] = "/tmp/htetro_fwsim_XXXXXX";
    const int fd = ::mkstemp(tmpl);
    err_path_ = tmpl;
    int p[2];
    if (::pipe(p) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(p[1], STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      std::vector<char*> argv{const_cast<char*>(exe.c_str())};
      for (std::string& s : args) argv.push_back(s.data());
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(fd);
    ::close(p[1]);
    char c;
    while (::read(p[0], &c, 1) == 1 && c != '\n') path_ += c;
    out_fd_ = p[0];
  }
  ~FwSim() {
    stop();
    std::remove(err_path_.c_str());
  }
  void stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int st;
      ::waitpid(pid_, &st, 0);
      pid_ = -1;
      ::close(out_fd_);
    }
  }
  bool alive() const {
    return pid_ > 0 && ::kill(pid_, 0) == 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0;
  }
  /// Stops the simulator and returns its real-time margin line
  /// ("longest gap between host bytes under a motion, ended in time, N ms of the 250 ms
  /// watchdog, ...", docs/sil.md "Real-time margins"), or "" if it printed
  /// none (htetro-avr-sim prints its pacing report instead).
  std::string stop_and_margin() {
    stop();
    const std::string s = stderr_text();
    const size_t a = s.find("margin: ");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find('\n', a) - a);
  }
  /// True once the simulator's stderr holds `text`; false after `seconds`
  /// (a give-up bound, not a claim about the firmware).
  bool wait_for_stderr(const std::string& text, double seconds) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (stderr_text().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return stderr_text().find(text) != std::string::npos;
  }
  const std::string& path() const {
    return path_;
  }
  std::string stderr_text() const {
    std::ifstream f(err_path_);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string path_, err_path_;
};

}  // namespace htetro_test
