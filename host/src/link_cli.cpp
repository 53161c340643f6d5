// `htetro track | monitor | shape | unlock | clear-faults` and `htetro sim --sil`:
// the commands that talk to a firmware over a serial port (cli.hpp).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>

#include "htetro_host/byte_transport.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/link_cli_util.hpp"
#include "htetro_host/transformer.hpp"
#include "htetro_host/link_client.hpp"
#include "htetro_host/log_writer.hpp"
#include "htetro_host/number_parse.hpp"
#include "htetro_host/pose_input.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/serial_robot.hpp"

namespace htetro::host {

bool port_option(const std::vector<std::string>& args, size_t* k, PortArgs* p, bool* used, std::string* e) {
  const std::string& a = args[*k];
  *used = false;
  if (a != "--port" && a != "--baud") return true;
  *used = true;
  if (*k + 1 >= args.size()) {
    *e = a + " needs a value";
    return false;
  }
  const std::string v = args[++*k];
  if (a == "--port") {
    p->port = v;
    return true;
  }
  uint64_t b = 0;
  if (!parse_unsigned_in(v, 1, 4000000, &b) || !SerialPort::baud_supported(static_cast<unsigned>(b))) {
    *e = "--baud '" + v + "' is not a supported rate (9600 19200 38400 57600 115200 230400 460800 500000 1000000)";
    return false;
  }
  p->baud = static_cast<unsigned>(b);
  return true;
}

/// Exit status for a failed SerialPort::open: a path that is not a serial
/// port is bad input; a missing or busy device is a link error.
int open_failure_code(const std::string& error) {
  return error.find("is not a serial port") != std::string::npos ? kExitBadInput : kExitLinkError;
}

/// SIGINT/SIGTERM while a command drives the robot: the handler only records
/// the signal; the command stops the robot, finishes its log rows and its
/// summary, then exits 128 + signal. Installed for the lifetime of the scope.
volatile sig_atomic_t g_stop_signal = 0;

extern "C" void record_stop_signal(int sig) { g_stop_signal = sig; }

class StopSignalScope {
 public:
  StopSignalScope() {
    g_stop_signal = 0;
    struct sigaction a {};
    a.sa_handler = record_stop_signal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = 0;  // no SA_RESTART: a blocking poll returns at once
    ::sigaction(SIGINT, &a, &old_int_);
    ::sigaction(SIGTERM, &a, &old_term_);
  }
  ~StopSignalScope() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

/// After Stop: reads telemetry until every wheel rate reads zero or
/// `seconds` pass; the time it took [s], or a negative value on timeout.
double wait_for_zero_wheels(LinkClient& c, double seconds) {
  const auto t0 = LinkClient::Clock::now();
  const auto until = t0 + std::chrono::duration<double>(seconds);
  while (LinkClient::Clock::now() < until) {
    if (c.poll(0.02) == LinkResult::Closed) return -1.0;
    for (const link::Telemetry& t : c.take_telemetry()) {
      bool zero = true;
      for (float w : t.wheel_rate) zero = zero && w == 0.0f;
      if (zero) return std::chrono::duration<double>(LinkClient::Clock::now() - t0).count();
    }
  }
  return -1.0;
}

/// Opens --port; on failure one line on err and *code (if given) the exit
/// status: 2 for a missing --port or a non-tty path, 3 for a device error.
std::unique_ptr<SerialPort> open_port(const PortArgs& p, const char* cmd, std::ostream& err, int* code) {
  if (p.port.empty()) {
    err << "htetro " << cmd << ": --port DEV is required\n";
    if (code) *code = kExitBadInput;
    return nullptr;
  }
  std::string e;
  std::unique_ptr<SerialPort> s = SerialPort::open(p.port, p.baud, &e);
  if (!s) err << "htetro " << cmd << ": " << e << '\n';
  if (!s && code) *code = open_failure_code(e);
  return s;
}

int connect_client(LinkClient& c, const char* cmd, std::ostream& err) {
  std::string e;
  LinkResult r = LinkResult::Timeout;
  for (int i = 0; i < 3 && r == LinkResult::Timeout; ++i) r = c.handshake(&e);
  if (r != LinkResult::Ok) {
    err << "htetro " << cmd << ": " << e << '\n';
    return kExitLinkError;
  }
  return kExitOk;
}

namespace {

void print_telemetry(std::ostream& out, const link::Telemetry& t) {
  char b[400];
  std::snprintf(b, sizeof b,
                "t=%10.3f mode=%-11s shape=%c faults=%s beta=[%+.3f %+.3f %+.3f %+.3f] "
                "wheels=[%+.2f %+.2f | %+.2f %+.2f | %+.2f %+.2f | %+.2f %+.2f] sw=0x%02x mag=0x%02x "
                "bad=%u crc=%u rej=%u seq=%u",
                t.time_us * 1e-6, mode_name(t.mode), htetro::shape_letter(t.shape), fault_names(t.faults).c_str(),
                t.steer[0], t.steer[1], t.steer[2], t.steer[3], t.wheel_rate[0], t.wheel_rate[1], t.wheel_rate[2],
                t.wheel_rate[3], t.wheel_rate[4], t.wheel_rate[5], t.wheel_rate[6], t.wheel_rate[7], t.switches,
                t.magnets, t.bad_frames, t.bad_crc, t.rejected, t.last_seq);
  out << b << '\n' << std::flush;
}

/// "M,DEG" -> metres and radians, both > 0 and finite (--odom-std, --pose-std).
bool parse_std_pair(const std::string& text, double* m, double* rad) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) return false;
  double deg = 0.0;
  if (!parse_decimal_in(text.substr(0, comma), 0.0, 10.0, m) || !parse_decimal_in(text.substr(comma + 1), 0.0, 180.0, &deg)) {
    return false;
  }
  *rad = deg * M_PI / 180.0;
  return true;
}

/// "udp:PORT" -> port; 0 when malformed.
int udp_port_of(const std::string& text) {
  uint64_t p = 0;
  if (text.rfind("udp:", 0) != 0 || !parse_unsigned_in(text.substr(4), 1, 65535, &p)) return 0;
  return static_cast<int>(p);
}

}  // namespace

int run_track_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_tty) {
  RunOptions o;
  o.course = default_course();
  PortArgs port;
  std::string course_path, log_path, pose = "odom", truth;
  bool quiet = false;
  double transient_mode = -1.0;  // < 0: leave the firmware's parameter as it is
  SerialRobotConfig rc;
  for (size_t k = 0; k < args.size(); ++k) {
    bool used = false;
    std::string e;
    if (!port_option(args, &k, &port, &used, &e)) return err << "htetro track: " << e << '\n', kExitBadInput;
    if (used) continue;
    const std::string& a = args[k];
    const bool has = k + 1 < args.size();
    if (a == "--shape" && has && args[k + 1].size() == 1 && htetro::shape_from_letter(args[k + 1][0], &o.shape)) {
      ++k;
    } else if (a == "--shape") {
      return err << "htetro track: --shape needs one of I L Z O T S J\n", kExitBadInput;
    } else if (a == "--course" && has) {
      course_path = args[++k];
    } else if (a == "--log" && has) {
      log_path = args[++k];
    } else if (a == "--pose" && has) {
      pose = args[++k];
    } else if (a == "--truth" && has) {
      truth = args[++k];
    } else if (a == "--start") {
      Waypoint w;
      std::string pe;
      if (!has || !parse_pose_triplet(args[++k], &w, &pe)) {
        return err << "htetro track: " << (pe.empty() ? "--start needs X,Y,THETA_DEG" : pe) << '\n', kExitBadInput;
      }
      o.start = {w.x, w.y, w.theta};
    } else if (a == "--odom-std") {
      if (!has || !parse_std_pair(args[++k], &rc.fusion.odom_xy_std, &rc.fusion.odom_theta_std)) {
        return err << "htetro track: --odom-std needs M,DEG (0 < M < 10, 0 < DEG < 180)\n", kExitBadInput;
      }
    } else if (a == "--pose-std") {
      if (!has || !parse_std_pair(args[++k], &rc.fusion.pose_xy_std, &rc.fusion.pose_theta_std)) {
        return err << "htetro track: --pose-std needs M,DEG (0 < M < 10, 0 < DEG < 180)\n", kExitBadInput;
      }
    } else if (a == "--pose-bind" && has) {
      rc.pose_bind = args[++k];
    } else if (a == "--pose-sender" && has) {
      rc.pose_sender = args[++k];
    } else if (a == "--pose-timeout") {
      if (!has || !parse_decimal_in(args[++k], 0.0, 60.0, &o.pose_timeout)) {
        return err << "htetro track: --pose-timeout needs seconds, 0 < S < 60\n", kExitBadInput;
      }
    } else if (a == "--timeout") {
      if (!has || !parse_decimal_in(args[++k], 0.0, 1e7, &o.timeout)) {
        return err << "htetro track: --timeout needs a positive number of seconds\n", kExitBadInput;
      }
    } else if (a == "--transient") {
      if (!has || !parse_transient_mode(args[++k], &transient_mode)) {
        return err << "htetro track: --transient needs lambda or icr-path\n", kExitBadInput;
      }
    } else if (a == "--follower") {
      if (!has || !parse_follower_name(args[++k], &o.tracker.follower)) {
        return err << "htetro track: --follower needs segments or continuous\n", kExitBadInput;
      }
    } else if (a == "--clear-faults") {
      rc.clear_faults = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "-h" || a == "--help") {
      out << "usage: htetro track --port DEV [--baud N] [--shape S] [--course FILE] [--start X,Y,DEG]\n"
             "                    [--pose odom|udp:PORT|fused:udp:PORT|raw:udp:PORT] [--odom-std M,DEG] [--pose-std M,DEG]\n"
             "                    [--pose-bind ADDR] [--pose-sender ADDR:PORT] [--pose-timeout S] [--truth udp:PORT]\n"
             "                    [--clear-faults] [--log FILE] [--timeout S] [--quiet] [--transient lambda|icr-path]\n"
             "                    [--follower segments|continuous]\n"
             "  --transient R     set the firmware's transient_mode parameter (lambda rule or ICR path) first\n"
             "  --follower F      segments: the paper's tracker (stops at every waypoint); continuous: blended corners\n"
             "  --pose udp:PORT   localiser poses over UDP fused with odometry (= fused:udp:PORT, latency-\n"
             "                    compensated); raw:udp:PORT hands the tracker the UDP poses themselves\n"
             "  --odom-std M,DEG  odometry error growth per sqrt(metre) travelled (default 0.02,1.15)\n"
             "  --pose-std M,DEG  localiser noise per pose (default 0.03,1.15)\n"
             "  --truth udp:PORT  ground truth 't x y theta' over UDP (htetro-fw-sim/-avr-sim --truth-port):\n"
             "                    the summary gives the true error beside the estimated one\n"
             "  --pose-timeout S  stop the robot when the newest pose is older than S seconds (default 0.5);\n"
             "                    give up (exit 3) after 5 s without a pose\n"
             "  --pose-bind ADDR  address the UDP pose socket binds to (default 127.0.0.1)\n"
             "  --pose-sender A:P accept UDP poses only from A:P (default: the first sender)\n"
             "  --clear-faults    clear latched firmware faults (default: report them and refuse to move)\n";
      return kExitOk;
    } else {
      return err << "htetro track: unknown option '" << a << "'\n", kExitBadInput;
    }
  }
  if (pose != "odom") {
    std::string udp = pose;
    rc.fuse = true;  // the default with a UDP port
    if (pose.rfind("fused:", 0) == 0) {
      udp = pose.substr(6);
    } else if (pose.rfind("raw:", 0) == 0) {
      udp = pose.substr(4);
      rc.fuse = false;
    }
    rc.udp_port = udp_port_of(udp);
    if (rc.udp_port == 0) {
      return err << "htetro track: --pose needs odom, udp:PORT, fused:udp:PORT or raw:udp:PORT (port 1..65535)\n",
             kExitBadInput;
    }
  }
  std::unique_ptr<UdpPoseInput> truth_in;
  if (!truth.empty()) {
    UdpPoseConfig tc;
    tc.port = udp_port_of(truth);
    if (tc.port == 0) return err << "htetro track: --truth needs udp:PORT (port 1..65535)\n", kExitBadInput;
    if (tc.port == rc.udp_port) return err << "htetro track: --truth and --pose use the same port\n", kExitBadInput;
    truth_in = std::make_unique<UdpPoseInput>(tc);
    if (!truth_in->ok()) return err << "htetro track: --truth: " << truth_in->error() << '\n', kExitBadInput;
  }
  if (!course_path.empty()) {
    const CourseResult c = load_course(course_path);
    if (!c.ok) return err << "htetro track: " << c.error << '\n', kExitBadInput;
    o.course = c.course;
  }
  StopSignalScope signals;
  int open_rc = kExitLinkError;
  std::unique_ptr<SerialPort> sp = open_port(port, "track", err, &open_rc);
  if (!sp) return open_rc;
  LinkClient client(*sp);
  rc.notices = &err;
  SerialRobot robot(client, o.shape, o.params, o.start, rc);
  std::string e;
  if (robot.connect(&e) != LinkStatus::Ok) return err << "htetro track: " << e << '\n', kExitLinkError;
  if (transient_mode >= 0.0 &&
      client.set_param(static_cast<uint8_t>(link::ParamId::TransientMode), static_cast<float>(transient_mode)) !=
          LinkResult::Ok) {
    client.stop();
    return err << "htetro track: the firmware refused transient_mode = " << transient_mode << '\n', kExitLinkError;
  }
  // The log is created only now that the run starts: a failed connection
  // leaves an existing log untouched.
  LogWriter log;
  if (!log_path.empty()) {
    if (!log.open(log_path)) {
      client.stop();
      return err << "htetro track: " << log_path << ":0: cannot write the log\n", kExitBadInput;
    }
    o.log = &log;
  }
  const FirmwareInfo& fi = client.firmware();
  if (!quiet) {
    err << "connected to " << port.port << ": firmware " << int(fi.major) << '.' << int(fi.minor) << '.'
        << int(fi.patch) << ", protocol " << fi.protocol_version << '\n';
    o.progress = &err;
    o.progress_tty = err_is_tty;
  }
  o.notices = &err;
  o.interrupt = &g_stop_signal;
  if (truth_in) {
    o.true_pose = [&truth_in, &robot]() -> std::optional<Pose2> {
      std::optional<PoseMeasurement> p = truth_in->take(robot.now());
      if (!p) return std::nullopt;
      return p->pose;
    };
  }
  const RunSummary s = run_course(robot, nullptr, o);
  client.stop();
  if (s.interrupted_by != 0 || s.pose_lost) {
    const double t = wait_for_zero_wheels(client, 1.0);
    if (t >= 0.0) {
      char b[100];
      std::snprintf(b, sizeof b, "robot stopped: wheels reported at zero %.0f ms after Stop", t * 1e3);
      err << b << '\n';
    } else {
      err << "htetro track: warning: the firmware did not report zero wheels within 1 s of Stop\n";
    }
  }
  const bool log_ok = log.close();
  const std::string source = rc.udp_port == 0 ? "odometry" : (rc.fuse ? "odometry fused with udp:" : "raw udp:") +
                                                                   std::to_string(rc.udp_port);
  out << "serial run on " << port.port << " (" << source << " poses)\n";
  print_summary(out, s, o.shape);
  const LinkStats& st = client.stats();
  const double ticks = st.telemetry_frames ? static_cast<double>(st.telemetry_frames) : 1.0;
  char b[200];
  std::snprintf(b, sizeof b, "  link: host->fw %.1f B/tick, fw->host %.1f B/tick (%.1f telemetry), %llu NACKs\n",
                static_cast<double>(st.bytes_tx) / ticks, static_cast<double>(st.bytes_rx) / ticks,
                static_cast<double>(st.telemetry_bytes) / ticks, static_cast<unsigned long long>(st.nacks));
  out << b;
  if (const UdpPoseInput* in = robot.pose_input()) {
    out << "  poses: " << in->accepted() << " accepted, " << in->rejections().total()
        << " rejected (" << rejection_text(in->rejections()) << ")\n";
  }
  if (const PoseEstimator* f = robot.estimator()) {
    out << "  fusion: " << f->counts().accepted << " fixes fused, " << f->counts().gated << " gated, "
        << f->counts().too_old << " too old; estimate std " << f->xy_std() << " m\n";
  }
  if (s.pose_stale_stops > 0) out << "  stale-pose stops: " << s.pose_stale_stops << '\n';
  if (s.interrupted_by != 0) {
    err << "htetro track: stopped by signal " << s.interrupted_by << '\n';
    return 128 + s.interrupted_by;
  }
  if (!log_ok) return err << "htetro track: " << log.error() << '\n', kExitBadInput;
  if (s.link != LinkStatus::Ok) {
    err << "htetro track: " << robot.error() << '\n';
    return kExitLinkError;
  }
  if (s.pose_lost) {
    char m[120];
    std::snprintf(m, sizeof m, "htetro track: no pose for %.1f s: run abandoned, robot stopped\n", o.pose_give_up);
    err << m;
    return kExitLinkError;
  }
  return s.completed ? kExitOk : kExitTimeout;
}

int run_monitor_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  PortArgs port;
  double duration = -1.0;
  for (size_t k = 0; k < args.size(); ++k) {
    bool used = false;
    std::string e;
    if (!port_option(args, &k, &port, &used, &e)) return err << "htetro monitor: " << e << '\n', kExitBadInput;
    if (used) continue;
    if (args[k] == "--duration" && k + 1 < args.size()) {
      if (!parse_decimal_in(args[++k], 0.0, 1e7, &duration)) {
        return err << "htetro monitor: --duration needs a positive number of seconds\n", kExitBadInput;
      }
    } else {
      return err << "htetro monitor: unknown option '" << args[k] << "'\n", kExitBadInput;
    }
  }
  int open_rc = kExitLinkError;
  std::unique_ptr<SerialPort> sp = open_port(port, "monitor", err, &open_rc);
  if (!sp) return open_rc;
  LinkClient client(*sp);
  const auto t0 = LinkClient::Clock::now();
  bool lost_reported = false;
  for (;;) {
    if (duration > 0 && std::chrono::duration<double>(LinkClient::Clock::now() - t0).count() > duration) break;
    if (client.poll(0.05) == LinkResult::Closed || client.telemetry_lost()) {
      if (!lost_reported) err << "htetro monitor: no telemetry, reconnecting...\n";
      lost_reported = true;
      std::string e;
      if (client.since_telemetry() > 1.0 && !sp->reopen(&e)) ::usleep(200000);
    }
    for (const link::Telemetry& t : client.take_telemetry()) {
      lost_reported = false;
      print_telemetry(out, t);
    }
  }
  return kExitOk;
}

int run_lock_command(const std::string& cmd, const std::vector<std::string>& args, std::ostream& out,
                     std::ostream& err) {
  PortArgs port;
  htetro::Shape shape = htetro::Shape::O;
  bool have_shape = false;
  for (size_t k = 0; k < args.size(); ++k) {
    bool used = false;
    std::string e;
    if (!port_option(args, &k, &port, &used, &e)) return err << "htetro " << cmd << ": " << e << '\n', kExitBadInput;
    if (used) continue;
    if (cmd == "shape" && args[k].size() == 1 && htetro::shape_from_letter(args[k][0], &shape)) {
      have_shape = true;
    } else {
      return err << "htetro " << cmd << ": unknown argument '" << args[k] << "'\n", kExitBadInput;
    }
  }
  if (cmd == "shape" && !have_shape) return err << "htetro shape: needs one of I L Z O T S J\n", kExitBadInput;
  int open_rc = kExitLinkError;
  std::unique_ptr<SerialPort> sp = open_port(port, cmd.c_str(), err, &open_rc);
  if (!sp) return open_rc;
  LinkClient client(*sp);
  if (const int rc = connect_client(client, cmd.c_str(), err)) return rc;
  if (cmd == "shape") {
    // Latched in one of the seven shapes: transform by the core's plan, the
    // firmware executing each hinge move. Unlocked: confirm the shape the
    // body is in (its switches must all be closed).
    std::optional<link::Telemetry> now;
    const auto wait_until = LinkClient::Clock::now() + std::chrono::milliseconds(500);
    while (!now && LinkClient::Clock::now() < wait_until) {
      client.poll(0.02);
      for (const link::Telemetry& t : client.take_telemetry()) now = t;
    }
    if (!now) return err << "htetro shape: no telemetry\n", kExitLinkError;
    if (now->mode == link::RunMode::Faulted) {
      return err << "htetro shape: faults latched (" << fault_names(now->faults) << "); clear them first\n",
             kExitLinkError;
    }
    const bool latched = (now->flags & link::flag::kLocked) != 0 && now->lattice != link::kNoLattice;
    const htetro::HingeAnglesDeg here = latched ? htetro::lattice_state_angles(now->lattice) : htetro::HingeAnglesDeg{};
    const htetro::HingeAnglesDeg named = htetro::hinge_angles_deg(now->shape);
    const bool in_shape = latched && here.h[0] == named.h[0] && here.h[1] == named.h[1] && here.h[2] == named.h[2];
    if (in_shape && now->shape == shape) {
      out << "already latched in shape " << htetro::shape_letter(shape) << '\n';
      return kExitOk;
    }
    htetro::Shape body = now->shape;
    if (!latched && htetro::shape_from_switches(now->switches, &body)) {
      // Unlocked, but the switches say which shape the body is in: latch it first.
      out << "unlocked; the switches read shape " << htetro::shape_letter(body) << ": latching it\n";
    }
    if (in_shape || (!latched && htetro::shape_from_switches(now->switches, &body) && body != shape)) {
      SerialRobot robot(client, body, htetro::RobotParams<double>(), Pose2{}, SerialRobotConfig{});
      std::string e;
      if (robot.connect(&e) != LinkStatus::Ok) return err << "htetro shape: " << e << '\n', kExitLinkError;
      out << "transforming " << htetro::shape_letter(body) << " -> " << htetro::shape_letter(shape) << '\n';
      const TransformResult tr = transform_robot(robot, body, shape, &out);
      if (!tr.ok) {
        // Refused before anything moved (e.g. the robot is driving): a bad
        // request, exit 2; a move that failed on the way: a robot error, 3.
        const bool refused_first = tr.steps_done == 0 && tr.error.find(": refused: ") != std::string::npos;
        err << "htetro shape: " << tr.error << '\n';
        return refused_first ? kExitBadInput : kExitLinkError;
      }
      char b[96];
      std::snprintf(b, sizeof b, "shape %c latched: %d moves in %.1f s\n", htetro::shape_letter(shape), tr.steps_done,
                    tr.seconds);
      out << b;
      return kExitOk;
    }
  }
  LinkResult r = LinkResult::Ok;
  if (cmd == "unlock") {
    r = client.release_lock();
  } else if (cmd == "clear-faults") {
    r = client.clear_faults();
  } else {
    r = client.stop();
    if (r == LinkResult::Ok) r = client.set_shape(shape);
    if (r == LinkResult::Ok) r = client.confirm_shape(shape);
  }
  if (r != LinkResult::Ok) {
    err << "htetro " << cmd << ": " << (r == LinkResult::Nacked ? client.nack_text() : "no answer") << '\n';
    return kExitLinkError;
  }
  // Report the state a little later (the lock needs its switches and a tick).
  const auto until = LinkClient::Clock::now() + std::chrono::milliseconds(cmd == "shape" ? 3000 : 200);
  std::optional<link::Telemetry> last;
  while (LinkClient::Clock::now() < until) {
    client.poll(0.02);
    for (const link::Telemetry& t : client.take_telemetry()) last = t;
    if (cmd == "shape" && last && (last->flags & link::flag::kLocked) && last->shape == shape) break;
  }
  if (!last) return err << "htetro " << cmd << ": no telemetry\n", kExitLinkError;
  out << "mode " << mode_name(last->mode) << ", shape " << htetro::shape_letter(last->shape) << ", "
      << ((last->flags & link::flag::kLocked) ? "locked" : "unlocked") << ", faults " << fault_names(last->faults)
      << '\n';
  if (cmd == "shape" && !((last->flags & link::flag::kLocked) && last->shape == shape)) {
    err << "htetro shape: the robot did not lock in shape " << htetro::shape_letter(shape) << '\n';
    return kExitLinkError;
  }
  return kExitOk;
}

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

int run_sil_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_tty) {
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
      return err << "htetro sim --sil: --plot is not supported (use --log and tools/plot_run.py)\n", kExitBadInput;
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
