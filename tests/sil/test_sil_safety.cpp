// Safety behaviour of `htetro track` against htetro-fw-sim through its pty:
// signals stop the robot and end the run cleanly, `sim --sil` does not
// orphan its simulator, latched faults are reported instead of cleared,
// UDP poses are validated and their loss stops the robot, and a closed port
// leaves no exclusive mode behind.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <thread>

#include "fw_sim_process.hpp"
#include "htetro/link/link.hpp"
#include "htetro_host/byte_transport.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/link_client.hpp"

namespace {

namespace hl = htetro::link;
using namespace htetro::host;
using htetro_test::FwSim;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// `htetro ARGS` as a child process, stdout and stderr to temp files.
class HtetroProcess {
 public:
  explicit HtetroProcess(std::vector<std::string> args) {
    out_ = temp("out");
    err_ = temp("err");
    pid_ = ::fork();
    if (pid_ == 0) {
      const int o = ::open(out_.c_str(), O_WRONLY | O_TRUNC);
      const int e = ::open(err_.c_str(), O_WRONLY | O_TRUNC);
      ::dup2(o, STDOUT_FILENO);
      ::dup2(e, STDERR_FILENO);
      ::setenv("HTETRO_FW_SIM", HTETRO_FW_SIM_EXE, 1);
      std::vector<char*> argv{const_cast<char*>(HTETRO_EXE)};
      for (std::string& s : args) argv.push_back(s.data());
      argv.push_back(nullptr);
      ::execv(HTETRO_EXE, argv.data());
      ::_exit(127);
    }
  }
  ~HtetroProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::remove(out_.c_str());
    std::remove(err_.c_str());
  }
  pid_t pid() const { return pid_; }
  /// Waits at most `seconds`; the raw wait status, or -1 if it is still running.
  int wait(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return st;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }

 private:
  static std::string temp(const char* what) {
    std::string t = std::string("/tmp/htetro_proc_") + what + "_XXXXXX";
    const int fd = ::mkstemp(t.data());
    ::close(fd);
    return t;
  }
  pid_t pid_ = -1;
  std::string out_, err_;
};

bool wait_for_text(const HtetroProcess& p, const std::string& text, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (p.err().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

/// Whole rows (newline-terminated, after the header) in the CSV log at `path`.
size_t log_rows(const std::string& path) {
  const std::string text = slurp(path);
  const long lines = std::count(text.begin(), text.end(), '\n');
  return lines > 1 ? static_cast<size_t>(lines - 1) : 0u;
}

/// True once the log at `path` holds more than `rows` whole rows; false
/// after `seconds` (a give-up bound).
bool wait_for_log_rows(const std::string& path, size_t rows, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (log_rows(path) > rows) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

class TrackSignal : public ::testing::TestWithParam<int> {};

TEST_P(TrackSignal, StopsTheRobotKeepsWholeLogRowsPrintsTheSummaryAndExits128PlusSignal) {
  const int sig = GetParam();
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  const std::string log = ::testing::TempDir() + "htetro_signal_" + std::to_string(sig) + ".csv";
  HtetroProcess track({"track", "--port", sim.path(), "--log", log});
  // Under way: progress shows the second waypoint (the first leg is driving).
  ASSERT_TRUE(wait_for_text(track, "connected to", 10.0)) << track.err();
  // Under way with a log long enough to check: the rows, not a fixed sleep
  // (a loaded machine takes longer to get there; 30 s is a give-up bound).
  ASSERT_TRUE(wait_for_log_rows(log, 60, 30.0)) << track.err() << sim.stderr_text();
  ASSERT_EQ(::kill(track.pid(), sig), 0);
  const int st = track.wait(5.0);
  ASSERT_NE(st, -1) << "htetro track did not end within 5 s of the signal";
  ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  EXPECT_EQ(WEXITSTATUS(st), 128 + sig);
  EXPECT_NE(track.out().find("NOT completed (interrupted)"), std::string::npos) << track.out();
  EXPECT_NE(track.err().find("robot stopped: wheels reported at zero"), std::string::npos) << track.err();
  const std::string text = slurp(log);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::istringstream lines(text);
  std::string header, line;
  std::getline(lines, header);
  const long commas = std::count(header.begin(), header.end(), ',');
  size_t rows = 0;
  for (; std::getline(lines, line); ++rows) EXPECT_EQ(std::count(line.begin(), line.end(), ','), commas);
  EXPECT_GT(rows, 50u);
  std::remove(log.c_str());
  std::printf("real-time %s\n", sim.stop_and_margin().c_str());
}

INSTANTIATE_TEST_SUITE_P(Signals, TrackSignal, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return i.param == SIGINT ? "SIGINT" : "SIGTERM";
                         });

// A host stalled mid-course (SIGSTOP for 400 ms: longer than the firmware's
// 250 ms command watchdog, as a loaded machine can stall it): the firmware
// still stops the robot (its watchdog trips: the simulator counts it), and
// `track` then recovers (warning, clears the trip, resends its twist) and
// drives on instead of abandoning the course; the summary counts the trip.
TEST(TrackStall, AHostStalledLongerThanTheWatchdogIsStoppedByTheFirmwareThenRecoversAndDrivesOn) {
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  const std::string log = ::testing::TempDir() + "htetro_stall.csv";
  HtetroProcess track({"track", "--port", sim.path(), "--log", log});
  ASSERT_TRUE(wait_for_text(track, "connected to", 10.0)) << track.err();
  ASSERT_TRUE(wait_for_log_rows(log, 30, 30.0)) << track.err();
  ASSERT_EQ(::kill(track.pid(), SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_EQ(::kill(track.pid(), SIGCONT), 0);
  // The trip is seen and recovered from; the course goes on (rows keep
  // coming while the robot drives; 30 s a give-up bound).
  ASSERT_TRUE(
      wait_for_text(track, "warning: link stall: the firmware's command watchdog stopped the robot", 10.0))
      << track.err();
  const size_t rows_after = log_rows(log);
  ASSERT_TRUE(wait_for_log_rows(log, rows_after + 60, 30.0)) << track.err() << sim.stderr_text();
  EXPECT_EQ(track.wait(0.0), -1) << "track ended: " << track.err();
  ASSERT_EQ(::kill(track.pid(), SIGINT), 0);
  const int st = track.wait(5.0);
  ASSERT_NE(st, -1);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGINT) << track.err();
  // The host counts every trip the firmware counted: the 400 ms stop at
  // least; a loaded machine may stall the host past the watchdog again.
  const std::string out = track.out();
  const size_t at = out.find("link stalls recovered: ");
  ASSERT_NE(at, std::string::npos) << out;
  int recovered = 0;
  std::sscanf(out.c_str() + at, "link stalls recovered: %d", &recovered);
  EXPECT_GE(recovered, 1);
  EXPECT_NE(track.err().find("(" + std::to_string(recovered) + " of at most 3)"), std::string::npos)
      << track.err();
  std::remove(log.c_str());
  const std::string margin = sim.stop_and_margin();
  // The firmware did stop the robot, each time.
  EXPECT_NE(margin.find("watchdog trips " + std::to_string(recovered) + ";"), std::string::npos) << margin;
  std::printf("real-time %s\n", margin.c_str());
}

/// The pid of p's only child, or -1.
pid_t child_of(pid_t p) {
  std::ifstream f("/proc/" + std::to_string(p) + "/task/" + std::to_string(p) + "/children");
  long c = -1;
  f >> c;
  return static_cast<pid_t>(c);
}

bool running(pid_t p) {
  std::ifstream f("/proc/" + std::to_string(p) + "/stat");
  if (!f) return false;
  std::string pid, comm, state;
  f >> pid >> comm >> state;
  return state != "Z" && state != "X";
}

TEST(SimSil, SignalEndsTheSimulatorToo) {
  HtetroProcess sil({"sim", "--sil", "--ideal"});
  ASSERT_TRUE(wait_for_text(sil, "connected to", 10.0)) << sil.err();
  const pid_t fw = child_of(sil.pid());
  ASSERT_GT(fw, 0);
  ASSERT_TRUE(running(fw));
  ASSERT_EQ(::kill(sil.pid(), SIGTERM), 0);
  const int st = sil.wait(5.0);
  ASSERT_NE(st, -1);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 128 + SIGTERM) << st;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const bool orphan = running(fw);
  if (orphan) ::kill(fw, SIGKILL);
  EXPECT_FALSE(orphan) << "htetro-fw-sim " << fw << " outlived htetro sim --sil";
}

std::optional<hl::Telemetry> settle(LinkClient& c, double seconds) {
  std::optional<hl::Telemetry> last;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    c.poll(0.01);
    for (const hl::Telemetry& t : c.take_telemetry()) last = t;
  }
  return last;
}

TEST(TrackFaults, LatchedFaultsAreReportedAndKeptUnlessClearFaultsIsGiven) {
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  {
    // Latch a watchdog fault: drive, then fall silent.
    std::string e;
    std::unique_ptr<SerialPort> port = SerialPort::open(sim.path(), 115200, &e);
    ASSERT_TRUE(port) << e;
    LinkClient c(*port);
    ASSERT_EQ(c.handshake(&e), LinkStatus::Ok) << e;
    ASSERT_EQ(c.set_shape(htetro::Shape::O), LinkStatus::Ok);
    ASSERT_EQ(c.confirm_shape(htetro::Shape::O), LinkStatus::Ok);
    settle(c, 0.3);
    ASSERT_EQ(c.send_twist(0.05f, 0.0f, 0.0f), LinkStatus::Ok);
    // The watchdog trips 250 ms of the firmware's time after the twist; the
    // firmware's time runs slower than the wall clock when the machine is
    // loaded (its pacing drops lag): wait for the fault, 10 s a give-up bound.
    std::optional<hl::Telemetry> t;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < give_up && !(t && (t->faults & hl::fault::kWatchdog)))
      if (const std::optional<hl::Telemetry> u = settle(c, 0.05)) t = u;
    ASSERT_TRUE(t);
    ASSERT_NE(t->faults & hl::fault::kWatchdog, 0) << fault_names(t->faults);
  }
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"track", "--port", sim.path(), "--quiet", "--timeout", "1"}, out, err, false),
            kExitLinkError);
  EXPECT_NE(err.str().find("latched faults: "), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("--clear-faults"), std::string::npos) << err.str();
  const std::string refused = err.str();
  EXPECT_EQ(std::count(refused.begin(), refused.end(), '\n'), 1) << refused;
  {
    std::string e;
    std::unique_ptr<SerialPort> port = SerialPort::open(sim.path(), 115200, &e);
    ASSERT_TRUE(port) << e;
    LinkClient c(*port);
    const std::optional<hl::Telemetry> t = settle(c, 0.3);
    ASSERT_TRUE(t);
    EXPECT_NE(t->faults & hl::fault::kWatchdog, 0) << "track cleared the fault: " << fault_names(t->faults);
  }
  std::ostringstream out2, err2;
  EXPECT_EQ(run_cli({"track", "--port", sim.path(), "--quiet", "--timeout", "1", "--clear-faults"}, out2,
                    err2, false),
            kExitTimeout)
      << err2.str();
  EXPECT_NE(err2.str().find("cleared latched faults: "), std::string::npos) << err2.str();
  // One trip is the one this test latched; the margin is that of the runs after it.
  std::printf("real-time %s\n", sim.stop_and_margin().c_str());
}

int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

void send_line(int fd, int port, const std::string& text) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::sendto(fd, text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
}

/// True when a UDP socket is bound to `port` on any IPv4 address: read from
/// /proc/net/udp ("sl local_address(hex IP:hex port) ..."), so the probe
/// never holds the port itself.
bool udp_port_bound(int port) {
  std::ifstream f("/proc/net/udp");
  std::string line;
  std::getline(f, line);  // the header
  while (std::getline(f, line)) {
    std::istringstream fields(line);
    std::string slot, local;
    fields >> slot >> local;
    const size_t colon = local.find(':');
    if (colon != std::string::npos && std::stoi(local.substr(colon + 1), nullptr, 16) == port) return true;
  }
  return false;
}

/// Waits until a socket holds UDP `port`, so that datagrams sent after it
/// are not lost before the receiver listens. False after `seconds`. (It
/// used to probe by binding the port itself for an instant: a `track`
/// binding in that instant failed with EADDRINUSE, likelier the more the
/// probing thread was descheduled while it held the port.)
bool wait_until_udp_port_bound(int port, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (udp_port_bound(port)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// The probe the localiser below waits with must never hold the port: a
// receiver binding it meanwhile (here: bind and close in a loop for 0.5 s)
// must never find it taken.
TEST(UdpPortProbe, NeverTakesThePortItWatches) {
  const int port = free_udp_port();
  std::atomic<bool> done{false};
  std::thread probe([&] {
    while (!done) wait_until_udp_port_bound(port, 0.02);
  });
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int taken = 0, binds = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (std::chrono::steady_clock::now() < until) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE) ++taken;
    ++binds;
    ::close(fd);
  }
  done = true;
  probe.join();
  EXPECT_EQ(taken, 0) << "of " << binds << " binds";
  const int held = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_EQ(::bind(held, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  EXPECT_TRUE(udp_port_bound(port));
  ::close(held);
  EXPECT_FALSE(udp_port_bound(port));
}

TEST(TrackUdpPoses, SpoofedAndBadPosesAreCountedAndLostPosesStopTheRobot) {
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  const int port = free_udp_port();
  std::atomic<bool> done{false};
  bool listening = false;
  std::thread localiser([&] {
    // Poses sent before `track` listens would be lost (it connects to the
    // firmware first, slowly on a loaded machine): start once it holds the port.
    listening = wait_until_udp_port_bound(port, 20.0);
    const int good = ::socket(AF_INET, SOCK_DGRAM, 0), spoof = ::socket(AF_INET, SOCK_DGRAM, 0);
    // 10 Hz start poses for 2 s, then silence; a spoofer, a NaN, a backward
    // and a far-future stamp in between.
    for (int k = 0; k < 20 && !done; ++k) {
      char b[64];
      std::snprintf(b, sizeof b, "%.3f 0 0 0\n", 100.0 + 0.1 * k);
      send_line(good, port, b);
      if (k == 5) send_line(spoof, port, "200 3 3 1\n");
      if (k == 6) send_line(good, port, "100.65 nan 0 0\n");
      if (k == 7) send_line(good, port, "50 0 0 0\n");
      if (k == 8) send_line(good, port, "900 0 0 0\n");
      if (k == 9) send_line(good, port, "100.95 2 0 0\n");  // a 2 m jump
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::close(good);
    ::close(spoof);
  });
  std::ostringstream out, err;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = run_cli(
      {"track", "--port", sim.path(), "--quiet", "--pose", "udp:" + std::to_string(port), "--timeout", "30"},
      out, err, false);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done = true;
  localiser.join();
  ASSERT_TRUE(listening) << "track never bound UDP port " << port << "\n" << err.str();
  EXPECT_EQ(rc, kExitLinkError) << err.str() << out.str();
  EXPECT_LT(took, 12.0);
  EXPECT_NE(err.str().find("robot stopped, waiting for poses"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("no pose for 5.0 s"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("pose input: ignoring poses from 127.0.0.1:"), std::string::npos) << err.str();
  EXPECT_NE(out.str().find("non-finite 1, other sender 1, non-monotonic 1, far-future 1, jump 1"),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("NOT completed (poses lost)"), std::string::npos) << out.str();
  std::printf("real-time %s\n", sim.stop_and_margin().c_str());
}

/// TIOCGEXCL of path opened without the exclusive check (root bypasses it).
int exclusive_flag(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return -1;
  int excl = -1;
  if (::ioctl(fd, TIOCGEXCL, &excl) != 0) excl = -1;
  ::close(fd);
  return excl;
}

TEST(SerialPortExclusive, ClosingThePortClearsTheExclusiveMode) {
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  {
    std::string e;
    std::unique_ptr<SerialPort> port = SerialPort::open(sim.path(), 115200, &e);
    ASSERT_TRUE(port) << e;
    EXPECT_EQ(exclusive_flag(sim.path()), 1);  // held: exclusive
  }
  EXPECT_EQ(exclusive_flag(sim.path()), 0);  // released
  std::string e;
  EXPECT_TRUE(SerialPort::open(sim.path(), 115200, &e)) << e;
}

TEST(SerialPortExclusive, ANonRootUserCanOpenThePortAfterAnotherProgramClosedIt) {
  if (::geteuid() != 0 || ::access("/usr/bin/setpriv", X_OK) != 0) GTEST_SKIP() << "needs root and setpriv";
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  ASSERT_EQ(::chmod(sim.path().c_str(), 0666), 0);
  {
    std::string e;
    std::unique_ptr<SerialPort> port = SerialPort::open(sim.path(), 115200, &e);
    ASSERT_TRUE(port) << e;
  }
  const std::string cmd = "/usr/bin/setpriv --reuid=65534 --regid=65534 --clear-groups " +
                          std::string(HTETRO_EXE) + " monitor --port " + sim.path() +
                          " --duration 0.3 >/dev/null 2>/tmp/htetro_nonroot_err";
  const int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << slurp("/tmp/htetro_nonroot_err");
  std::remove("/tmp/htetro_nonroot_err");
}

}  // namespace
