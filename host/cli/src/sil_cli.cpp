// `htetro sim --sil`: starts htetro-fw-sim, tracks through its pty with
// `htetro track`, and ends the simulator however the run ends (cli.hpp).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/track_command.hpp"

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

/// A UDP port on loopback that nothing holds now (0: none found). The
/// simulator sends its truth there and track binds it a moment later.
int free_loopback_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return 0;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t n = sizeof a;
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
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
  TrackArgs track;
  bool sil = false, ideal = false;
  uint64_t seed = 1;
  std::string plot;
  CLI::App app(
      "The whole stack through a pseudo-terminal: starts htetro-fw-sim (next to htetro, or $HTETRO_FW_SIM), "
      "runs htetro track on its pty, and ends the simulator however the run ends. --ideal, --seed, "
      "--shape and --start go to the simulator too; the plant's true pose comes back to track over UDP "
      "(--truth, default: a free loopback port), so the summary gives the true error; the rest are "
      "htetro track's.",
      "htetro sim --sil");
  app.add_flag("--sil", sil, "through htetro-fw-sim (this command)")->required();
  app.add_flag("--ideal", ideal, "no disturbances (noise, slip, delays) in the simulator");
  CLI::Option* seed_opt =
      app.add_option("--seed", seed, "seed of the simulator's disturbances; default: htetro-fw-sim's (1)")
          ->check(unsigned_in(0, UINT64_MAX));
  add_track_options(app, &track);
  app.add_option("--plot", plot, "refused: use --log and tools/plot_run.py")
      ->check(text_check([](const std::string&) { return false; },
                         "is not supported (use --log and tools/plot_run.py)", ""))
      ->type_name("FILE");
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  // The simulator starts where track believes the robot starts, and always
  // publishes its plant's true pose for track's summary (--truth udp:PORT
  // given: that port; else a free one).
  std::vector<std::string> sim_args = {"--shape", track.run.shape, "--start", track.run.start};
  if (track.truth.empty()) {
    if (const int port = free_loopback_udp_port(); port > 0) track.truth = "udp:" + std::to_string(port);
  }
  if (!track.truth.empty()) {
    sim_args.push_back("--truth-port");
    sim_args.push_back(track.truth.substr(track.truth.find(':') + 1));
  }
  if (ideal) sim_args.push_back("--ideal");
  if (seed_opt->count() > 0) {
    sim_args.push_back("--seed");
    sim_args.push_back(std::to_string(seed));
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
    track.port.port = line;
    rc = run_track(track, "sim --sil", out, err, err_is_tty);
  }
  stop_child(pid);
  ::close(pipefd[0]);
  return rc;
}

}  // namespace htetro::host
