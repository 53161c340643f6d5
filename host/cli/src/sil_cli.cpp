// `htetro sim --sil`: starts htetro-fw-sim, tracks through its pty with
// `htetro track`, and ends the simulator however the run ends (cli.hpp).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "htetro_host/cli.hpp"
#include "htetro_host/path_follower.hpp"

namespace htetro::host {

namespace {

/// SIGTERM, then SIGKILL after 1 s; reaps it either way.
void stop_child(pid_t pid) {
  ::kill(pid, SIGTERM);
  int status = 0;
  for (int i = 0; i < 100; ++i) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) return;
    ::usleep(10000);
  }
  ::kill(pid, SIGKILL);
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

std::string fw_sim_path() {
  if (const char* e = std::getenv("HTETRO_FW_SIM")) return e;
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    buf[n] = '\0';
    std::string p(buf);
    return p.substr(0, p.find_last_of('/') + 1) + "htetro-fw-sim";
  }
  return "htetro-fw-sim";
}

}  // namespace

int run_sil_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                    bool err_is_tty) {
  // sim options the firmware simulator understands; the rest go to track.
  std::vector<std::string> sim_args, track_args;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--sil") continue;
    if (a == "--ideal") {
      sim_args.push_back(a);
    } else if ((a == "--seed") && k + 1 < args.size()) {
      sim_args.push_back(a);
      sim_args.push_back(args[++k]);
    } else if (a == "--shape" && k + 1 < args.size()) {
      sim_args.push_back(a);
      sim_args.push_back(args[k + 1]);
      track_args.push_back(a);
      track_args.push_back(args[++k]);
    } else if (a == "--follower") {
      // Checked here so the message names the command the user typed.
      int f = 0;
      if (k + 1 >= args.size() || !parse_follower_name(args[k + 1], &f)) {
        return err << "htetro sim --sil: --follower needs segments or continuous\n", kExitBadInput;
      }
      track_args.push_back(a);
      track_args.push_back(args[++k]);
    } else if (a == "--plot") {
      return err << "htetro sim --sil: --plot is not supported (use --log and tools/plot_run.py)\n",
             kExitBadInput;
    } else {
      track_args.push_back(a);
    }
  }
  int pipefd[2];
  if (::pipe(pipefd) != 0) return err << "htetro sim --sil: pipe failed\n", kExitLinkError;
  const std::string exe = fw_sim_path();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Its own process group: a terminal's Ctrl-C reaches only htetro, which
    // stops the robot through the link before it ends the simulator. And
    // the simulator ends with htetro, however htetro ends.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() == 1) ::_exit(127);
    ::dup2(pipefd[1], STDOUT_FILENO);
    ::close(pipefd[0]);
    ::close(pipefd[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (std::string& s : sim_args) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "htetro sim --sil: cannot run %s: %s\n", exe.c_str(), std::strerror(errno));
    ::_exit(127);
  }
  ::close(pipefd[1]);
  std::string line;
  char c;
  while (::read(pipefd[0], &c, 1) == 1 && c != '\n') line += c;
  int rc;
  if (line.empty()) {
    err << "htetro sim --sil: " << exe << " did not print its device path\n";
    rc = kExitLinkError;
  } else {
    track_args.push_back("--port");
    track_args.push_back(line);
    rc = run_track_command(track_args, out, err, err_is_tty);
  }
  stop_child(pid);
  ::close(pipefd[0]);
  return rc;
}

}  // namespace htetro::host
