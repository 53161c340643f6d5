// `htetro track`: follows a course on a firmware over a serial port (cli.hpp).
#include <cmath>
#include <cstdio>
#include <memory>

#include "htetro_host/byte_transport.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/link_cli_util.hpp"
#include "htetro_host/link_client.hpp"
#include "htetro_host/log_writer.hpp"
#include "htetro_host/number_parse.hpp"
#include "htetro_host/pose_input.hpp"
#include "htetro_host/robot_stop.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/serial_robot.hpp"
#include "htetro_host/stop_signal.hpp"
#include "htetro_host/track_command.hpp"
#include "htetro_host/transient_mode_refusal.hpp"

namespace htetro::host {

namespace {

/// "M,DEG" -> metres and radians, both > 0 and finite (--odom-std, --pose-std).
bool parse_std_pair(const std::string& text, double* m, double* rad) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) return false;
  double deg = 0.0;
  if (!parse_decimal_in(text.substr(0, comma), 0.0, 10.0, m) ||
      !parse_decimal_in(text.substr(comma + 1), 0.0, 180.0, &deg)) {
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

/// --pose: "odom" -> port 0; "udp:P" or "fused:udp:P" -> P, fused with
/// odometry; "raw:udp:P" -> P, not fused. False when malformed.
bool parse_pose_source(const std::string& text, int* port, bool* fuse) {
  *port = 0;
  *fuse = true;
  if (text == "odom") return true;
  std::string udp = text;
  if (text.rfind("fused:", 0) == 0) {
    udp = text.substr(6);
  } else if (text.rfind("raw:", 0) == 0) {
    udp = text.substr(4);
    *fuse = false;
  }
  *port = udp_port_of(udp);
  return *port != 0;
}

}  // namespace

void add_track_options(CLI::App& app, TrackArgs* a) {
  add_course_run_options(app, &a->run, "the firmware's transient_mode parameter as it is", "segments");
  app.add_option(
         "--pose", a->pose,
         "the tracker's poses: odom (odometry alone); udp:PORT = fused:udp:PORT (localiser poses over "
         "UDP fused with odometry, latency-compensated); raw:udp:PORT (the UDP poses themselves)")
      ->check(text_check(
          [](const std::string& t) {
            int port = 0;
            bool fuse = true;
            return parse_pose_source(t, &port, &fuse);
          },
          "needs odom, udp:PORT, fused:udp:PORT or raw:udp:PORT (port 1..65535)", ""))
      ->type_name("odom|udp:PORT|fused:udp:PORT|raw:udp:PORT")
      ->capture_default_str();
  const CLI::Validator std_pair = text_check(
      [](const std::string& t) {
        double m = 0.0, rad = 0.0;
        return parse_std_pair(t, &m, &rad);
      },
      "needs M,DEG (0 < M < 10, 0 < DEG < 180)", "");
  app.add_option("--odom-std", a->odom_std,
                 "odometry error growth per sqrt(metre) travelled: M [m], DEG [deg]; default: --config's "
                 "[fusion] or 0.02,1.15")
      ->check(std_pair)
      ->type_name("M,DEG");
  app.add_option("--pose-std", a->pose_std,
                 "localiser noise per pose: M [m], DEG [deg]; default: --config's [fusion] or 0.03,1.15")
      ->check(std_pair)
      ->type_name("M,DEG");
  app.add_option("--config", a->config_path,
                 "the fusion's standard deviations from FILE's [fusion] section (htetro config); --odom-std "
                 "and --pose-std on the command line win")
      ->type_name("FILE");
  app.add_option(
         "--truth", a->truth,
         "ground truth 't x y theta' over UDP (htetro-fw-sim/-avr-sim --truth-port): the summary gives "
         "the true error beside the estimated one")
      ->check(text_check([](const std::string& t) { return udp_port_of(t) != 0; },
                         "needs udp:PORT (port 1..65535)", ""))
      ->type_name("udp:PORT");
  app.add_option("--pose-timeout", a->pose_timeout,
                 "stop the robot when the newest pose is older than this [s]; give up (exit 3) after 5 s "
                 "without a pose")
      ->check(decimal_in(0.0, 60.0))
      ->capture_default_str();
  app.add_option("--pose-bind", a->pose_bind, "the address the UDP pose socket binds to")
      ->type_name("ADDR")
      ->capture_default_str();
  app.add_option("--pose-sender", a->pose_sender,
                 "accept UDP poses only from ADDR:PORT; default: the first sender")
      ->type_name("ADDR:PORT");
  app.add_flag("--clear-faults", a->clear_faults,
               "clear latched firmware faults first (default: report them and refuse to move)");
}

int run_track_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                      bool err_is_tty) {
  TrackArgs a;
  CLI::App app(
      "Follows a course on a firmware over a serial port (the robot, htetro-fw-sim or htetro-avr-sim).",
      "htetro track");
  add_port_options(app, &a.port);
  add_track_options(app, &a);
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  return run_track(a, "track", out, err, err_is_tty);
}

int run_track(const TrackArgs& a, const char* cmd, std::ostream& out, std::ostream& err, bool err_is_tty) {
  const std::string name = std::string("htetro ") + cmd;
  RunOptions o;
  o.course = default_course();
  const PortArgs& port = a.port;
  double transient_mode = -1.0;  // < 0: leave the firmware's parameter as it is
  int follower = -1;
  SerialRobotConfig rc;
  rc.pose_bind = a.pose_bind;
  rc.pose_sender = a.pose_sender;
  rc.clear_faults = a.clear_faults;
  o.pose_timeout = a.pose_timeout;
  const bool odom_std_given = !a.odom_std.empty(), pose_std_given = !a.pose_std.empty();
  if (odom_std_given) parse_std_pair(a.odom_std, &rc.fusion.odom_xy_std, &rc.fusion.odom_theta_std);
  if (pose_std_given) parse_std_pair(a.pose_std, &rc.fusion.pose_xy_std, &rc.fusion.pose_theta_std);
  const std::string& config_path = a.config_path;
  const std::string& truth = a.truth;
  const bool quiet = a.run.quiet;
  const std::string& log_path = a.run.log_path;
  if (!config_path.empty()) {
    std::string e;
    if (!apply_fusion_config(config_path, odom_std_given, pose_std_given, &rc.fusion, name, err, &e)) {
      return err << name << ": " << e << '\n', kExitBadInput;
    }
  }
  parse_pose_source(a.pose, &rc.udp_port, &rc.fuse);  // checked by its validator
  std::unique_ptr<UdpPoseInput> truth_in;
  if (!truth.empty()) {
    UdpPoseConfig tc;
    tc.port = udp_port_of(truth);
    if (tc.port == 0) return err << name << ": --truth needs udp:PORT (port 1..65535)\n", kExitBadInput;
    if (tc.port == rc.udp_port)
      return err << name << ": --truth and --pose use the same port\n", kExitBadInput;
    truth_in = std::make_unique<UdpPoseInput>(tc);
    if (!truth_in->ok()) return err << name << ": --truth: " << truth_in->error() << '\n', kExitBadInput;
  }
  if (const int r = apply_course_run_args(a.run, name.c_str(), &o, &transient_mode, &follower, err)) return r;
  if (follower >= 0) o.tracker.follower = follower;
  StopSignalScope signals;
  int open_rc = kExitLinkError;
  std::unique_ptr<SerialPort> sp = open_port(port, cmd, err, &open_rc);
  if (!sp) return open_rc;
  LinkClient client(*sp);
  rc.notices = &err;
  SerialRobot robot(client, o.shape, o.params, o.start, rc);
  std::string e;
  if (robot.connect(&e) != LinkStatus::Ok) return err << name << ": " << e << '\n', kExitLinkError;
  if (const LinkStatus ts = transient_mode < 0.0
                                ? LinkStatus::Ok
                                : client.set_param(static_cast<uint8_t>(link::ParamId::TransientMode),
                                                   static_cast<float>(transient_mode));
      ts != LinkStatus::Ok) {
    client.stop();
    // An image without the ICR-path mode asked for it: bad input (2), like an unknown option.
    return err << name << ": " << transient_mode_refusal(ts, client.nack(), transient_mode) << '\n',
           firmware_lacks_icr_path(ts, client.nack(), transient_mode) ? kExitBadInput : kExitLinkError;
  }
  // The log is created only now that the run starts: a failed connection
  // leaves an existing log untouched.
  LogWriter log;
  if (!log_path.empty()) {
    if (!log.open(log_path)) {
      client.stop();
      return err << name << ": " << log_path << ":0: cannot write the log\n", kExitBadInput;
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
  if (s.interrupted_by == 0 && !s.pose_lost) client.stop();
  if (s.interrupted_by != 0 || s.pose_lost) {
    const double t = stop_and_wait_for_zero_wheels(robot, 1.0);
    if (t >= 0.0) {
      char b[100];
      std::snprintf(b, sizeof b, "robot stopped: wheels reported at zero %.0f ms after Stop", t * 1e3);
      err << b << '\n';
    } else {
      err << name << ": warning: the firmware did not report zero wheels within 1 s of Stop\n";
    }
  }
  const bool log_ok = log.close();
  const std::string source =
      rc.udp_port == 0 ? "odometry"
                       : (rc.fuse ? "odometry fused with udp:" : "raw udp:") + std::to_string(rc.udp_port);
  out << "serial run on " << port.port << " (" << source << " poses)\n";
  print_summary(out, s, o.shape);
  const LinkStats& st = client.stats();
  const double ticks = st.telemetry_frames ? static_cast<double>(st.telemetry_frames) : 1.0;
  char b[200];
  std::snprintf(b, sizeof b,
                "  link: host->fw %.1f B/tick, fw->host %.1f B/tick (%.1f telemetry), %llu NACKs\n",
                static_cast<double>(st.bytes_tx) / ticks, static_cast<double>(st.bytes_rx) / ticks,
                static_cast<double>(st.telemetry_bytes) / ticks, static_cast<unsigned long long>(st.nacks));
  out << b;
  if (const UdpPoseInput* in = robot.pose_input()) {
    out << "  poses: " << in->accepted() << " accepted, " << in->rejections().total() << " rejected ("
        << rejection_text(in->rejections()) << ")\n";
  }
  if (const PoseEstimator* f = robot.estimator()) {
    out << "  fusion: " << f->counts().accepted << " fixes fused, " << f->counts().gated << " gated, "
        << f->counts().too_old << " too old; estimate std " << f->xy_std() << " m\n";
  }
  if (s.pose_stale_stops > 0) out << "  stale-pose stops: " << s.pose_stale_stops << '\n';
  if (robot.watchdog_recoveries() > 0) {
    std::snprintf(b, sizeof b,
                  "  link stalls recovered: %d (the firmware's watchdog stopped the robot; host silent up to "
                  "%.0f ms)\n",
                  robot.watchdog_recoveries(), robot.longest_host_silence() * 1e3);
    out << b;
  }
  if (s.interrupted_by != 0) {
    err << name << ": stopped by signal " << s.interrupted_by << '\n';
    return 128 + s.interrupted_by;
  }
  if (!log_ok) return err << name << ": " << log.error() << '\n', kExitBadInput;
  if (s.link != LinkStatus::Ok) {
    err << name << ": " << robot.error() << '\n';
    return kExitLinkError;
  }
  if (s.pose_lost) {
    char m[120];
    std::snprintf(m, sizeof m, "%s: no pose for %.1f s: run abandoned, robot stopped\n", name.c_str(),
                  o.pose_give_up);
    err << m;
    return kExitLinkError;
  }
  return s.completed ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
