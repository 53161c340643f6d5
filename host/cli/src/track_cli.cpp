// `htetro track`: follows a course on a firmware over a serial port (cli.hpp).
#include <cmath>
#include <cstdio>
#include <memory>

#include "htetro_host/byte_transport.hpp"
#include "htetro_host/cli.hpp"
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

}  // namespace

int run_track_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                      bool err_is_tty) {
  RunOptions o;
  o.course = default_course();
  PortArgs port;
  std::string course_path, log_path, pose = "odom", truth;
  bool quiet = false;
  double transient_mode = -1.0;  // < 0: leave the firmware's parameter as it is
  SerialRobotConfig rc;
  std::string config_path;
  bool odom_std_given = false, pose_std_given = false;
  for (size_t k = 0; k < args.size(); ++k) {
    bool used = false;
    std::string e;
    if (!port_option(args, &k, &port, &used, &e)) return err << "htetro track: " << e << '\n', kExitBadInput;
    if (used) continue;
    const std::string& a = args[k];
    const bool has = k + 1 < args.size();
    if (a == "--shape" && has && args[k + 1].size() == 1 &&
        htetro::shape_from_letter(args[k + 1][0], &o.shape)) {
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
        return err << "htetro track: " << (pe.empty() ? "--start needs X,Y,THETA_DEG" : pe) << '\n',
               kExitBadInput;
      }
      o.start = {w.x, w.y, w.theta};
    } else if (a == "--config" && has) {
      config_path = args[++k];
    } else if (a == "--odom-std") {
      odom_std_given = true;
      if (!has || !parse_std_pair(args[++k], &rc.fusion.odom_xy_std, &rc.fusion.odom_theta_std)) {
        return err << "htetro track: --odom-std needs M,DEG (0 < M < 10, 0 < DEG < 180)\n", kExitBadInput;
      }
    } else if (a == "--pose-std") {
      pose_std_given = true;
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
             "                    [--pose odom|udp:PORT|fused:udp:PORT|raw:udp:PORT] [--odom-std M,DEG] "
             "[--pose-std M,DEG]\n"
             "                    [--pose-bind ADDR] [--pose-sender ADDR:PORT] [--pose-timeout S] [--truth "
             "udp:PORT]\n"
             "                    [--clear-faults] [--log FILE] [--timeout S] [--quiet] [--transient "
             "lambda|icr-path]\n"
             "                    [--follower segments|continuous] [--config FILE]\n"
             "  --transient R     set the firmware's transient_mode parameter (lambda rule or ICR path) "
             "first\n"
             "  --follower F      segments: the paper's tracker (stops at every waypoint); continuous: "
             "blended corners\n"
             "  --pose udp:PORT   localiser poses over UDP fused with odometry (= fused:udp:PORT, latency-\n"
             "                    compensated); raw:udp:PORT hands the tracker the UDP poses themselves\n"
             "  --odom-std M,DEG  odometry error growth per sqrt(metre) travelled (default 0.02,1.15)\n"
             "  --pose-std M,DEG  localiser noise per pose (default 0.03,1.15)\n"
             "  --config FILE     the fusion's standard deviations from FILE's [fusion] section (htetro "
             "config);\n"
             "                    --odom-std / --pose-std given on the command line win\n"
             "  --truth udp:PORT  ground truth 't x y theta' over UDP (htetro-fw-sim/-avr-sim "
             "--truth-port):\n"
             "                    the summary gives the true error beside the estimated one\n"
             "  --pose-timeout S  stop the robot when the newest pose is older than S seconds (default "
             "0.5);\n"
             "                    give up (exit 3) after 5 s without a pose\n"
             "  --pose-bind ADDR  address the UDP pose socket binds to (default 127.0.0.1)\n"
             "  --pose-sender A:P accept UDP poses only from A:P (default: the first sender)\n"
             "  --clear-faults    clear latched firmware faults (default: report them and refuse to move)\n";
      return kExitOk;
    } else {
      return err << "htetro track: unknown option '" << a << "'\n", kExitBadInput;
    }
  }
  if (!config_path.empty()) {
    std::string e;
    if (!apply_fusion_config(config_path, odom_std_given, pose_std_given, &rc.fusion, err, &e)) {
      return err << "htetro track: " << e << '\n', kExitBadInput;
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
      return err << "htetro track: --pose needs odom, udp:PORT, fused:udp:PORT or raw:udp:PORT (port "
                    "1..65535)\n",
             kExitBadInput;
    }
  }
  std::unique_ptr<UdpPoseInput> truth_in;
  if (!truth.empty()) {
    UdpPoseConfig tc;
    tc.port = udp_port_of(truth);
    if (tc.port == 0) return err << "htetro track: --truth needs udp:PORT (port 1..65535)\n", kExitBadInput;
    if (tc.port == rc.udp_port)
      return err << "htetro track: --truth and --pose use the same port\n", kExitBadInput;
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
  if (transient_mode >= 0.0 && client.set_param(static_cast<uint8_t>(link::ParamId::TransientMode),
                                                static_cast<float>(transient_mode)) != LinkStatus::Ok) {
    client.stop();
    return err << "htetro track: the firmware refused transient_mode = " << transient_mode << '\n',
           kExitLinkError;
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
  if (s.interrupted_by == 0 && !s.pose_lost) client.stop();
  if (s.interrupted_by != 0 || s.pose_lost) {
    const double t = stop_and_wait_for_zero_wheels(robot, 1.0);
    if (t >= 0.0) {
      char b[100];
      std::snprintf(b, sizeof b, "robot stopped: wheels reported at zero %.0f ms after Stop", t * 1e3);
      err << b << '\n';
    } else {
      err << "htetro track: warning: the firmware did not report zero wheels within 1 s of Stop\n";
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
    std::snprintf(m, sizeof m, "htetro track: no pose for %.1f s: run abandoned, robot stopped\n",
                  o.pose_give_up);
    err << m;
    return kExitLinkError;
  }
  return s.completed ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
