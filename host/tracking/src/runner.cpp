#include "htetro_host/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "htetro_host/robot_stop.hpp"
#include "htetro_host/transform_log.hpp"
#include "htetro_host/transformer.hpp"
#include "htetro_sim/plant.hpp"
#include "htetro_sim/sim_robot.hpp"

namespace htetro::host {

namespace {

void show_progress(const RunOptions& o, const PathFollower& tr, double t, bool final_line) {
  if (o.progress == nullptr) return;
  char buf[128];
  const size_t k = std::min(tr.waypoint_index() + 1, tr.waypoint_count());
  if (final_line) {
    std::snprintf(buf, sizeof buf, "[%c] %s: %zu of %zu waypoints reached, t = %6.1f s",
                  htetro::shape_letter(o.shape), tr.done() ? "done" : "stopped", tr.waypoint_index(),
                  tr.waypoint_count(), t);
  } else {
    std::snprintf(buf, sizeof buf, "[%c] waypoint %zu of %zu  t = %6.1f s", htetro::shape_letter(o.shape), k,
                  tr.waypoint_count(), t);
  }
  if (o.progress_tty) {
    *o.progress << '\r' << buf << (final_line ? "\n" : "") << std::flush;
  } else {
    *o.progress << buf << '\n' << std::flush;
  }
}

/// One line "[t = T s] text" on o.notices (printf format).
void notice(const RunOptions& o, double t, const char* format, double a, double b = 0.0) {
  if (o.notices == nullptr) return;
  char text[160], line[200];
  std::snprintf(text, sizeof text, format, a, b);
  std::snprintf(line, sizeof line, "[t = %.2f s] %s", t, text);
  if (o.progress_tty && o.notices == o.progress) *o.notices << '\n';
  *o.notices << line << '\n' << std::flush;
}

LogRow make_row(double t, const Plant* truth, const std::optional<Pose2>& true_pose, const PathFollower& tr,
                const ModuleTelemetry& tel) {
  LogRow r;
  r.t = t;
  const Reference ref = tr.reference(t);
  r.x_ref = ref.x;
  r.y_ref = ref.y;
  r.theta_ref = ref.theta;
  r.waypoint = static_cast<int>(std::min(tr.waypoint_index() + 1, tr.waypoint_count()));
  const Pose2 est = tr.estimate();
  r.pose_x = est.x;
  r.pose_y = est.y;
  r.pose_theta = est.theta;
  const Pose2 p = truth ? truth->pose() : true_pose ? *true_pose : est;
  r.x = p.x;
  r.y = p.y;
  r.theta = p.theta;
  const htetro::Vec2<double> e = cross_track_error(tr.segment(), p.x, p.y);
  r.ex = e.x;
  r.ey = e.y;
  for (size_t i = 0; i < 4; ++i) {
    const int m = static_cast<int>(i);
    r.beta_d[i] = tel.beta_d(i);
    r.beta_meas[i] = tel.beta(i);
    r.wl_cmd[i] = tel.wheel_left(i);
    r.wr_cmd[i] = tel.wheel_right(i);
    if (truth != nullptr) {
      r.beta[i] = truth->beta(m);
      r.v[i] = truth->module(m).speed;
      r.wl[i] = truth->left(m).rate();
      r.wr[i] = truth->right(m).rate();
      const htetro::Vec2<double> a = truth->axis_world(m);
      r.m_x[i] = a.x;
      r.m_y[i] = a.y;
      r.m_heading[i] = truth->module(m).heading;
      r.slip[i] = std::hypot(truth->module(m).slip.x, truth->module(m).slip.y);
    } else {
      r.beta[i] = tel.beta(i);
      r.v[i] = tel.speed[i];
      r.wl[i] = tel.wheel_left(i);
      r.wr[i] = tel.wheel_right(i);
    }
  }
  r.mode = tel.frame.transient;
  r.residual_m = tel.residual_m;
  r.residual_rad = tel.residual_rad;
  r.scale = tel.propulsion_scale();
  r.phase = static_cast<int>(tr.phase());
  return r;
}

void accumulate(RunMetrics& m, const LogRow& r) {
  m.err_x.add(r.ex);
  m.err_y.add(r.ey);
  m.err_max = std::max(m.err_max, std::hypot(r.ex, r.ey));
  m.track_x.add(r.x - r.x_ref);
  m.track_y.add(r.y - r.y_ref);
  const double dt = m.last_tick_t >= 0.0 ? r.t - m.last_tick_t : 0.0;
  m.last_tick_t = r.t;
  for (size_t i = 0; i < 4; ++i) {
    m.slip.add(r.slip[i]);
    m.slip_energy += r.slip[i] * r.slip[i] * dt;
    m.slip_max = std::max(m.slip_max, r.slip[i]);
    m.wheel_rate_peak = std::max({m.wheel_rate_peak, std::fabs(r.wl[i]), std::fabs(r.wr[i])});
    m.wheel_cmd_peak = std::max({m.wheel_cmd_peak, std::fabs(r.wl_cmd[i]), std::fabs(r.wr_cmd[i])});
  }
  m.residual.add(r.residual_m);
  m.residual_max_m = std::max(m.residual_max_m, r.residual_m);
}

/// Stops the robot (bounded wait for zero wheels), transforms it into `to`
/// by the core's plan, logging a row per telemetry frame, and restarts the
/// tracker's segment from the first pose after it. false with
/// s->transform_error set when the transformation failed.
bool transform_during_run(RobotInterface& robot, const Plant* truth, const RunOptions& o,
                          PathFollower& tracker, htetro::Shape* shape, htetro::Shape to, RunSummary* s) {
  if (*shape == to) return true;
  stop_and_wait_for_zero_wheels(robot, 2.0);  // at most 2 s for the wheels to reach zero
  const double t0 = robot.now();
  tracker.hold(t0);
  if (o.progress != nullptr) {
    char b[96];
    std::snprintf(b, sizeof b, "%st = %.2f s: transforming %c -> %c\n", o.progress_tty ? "\n" : "", t0,
                  htetro::shape_letter(*shape), htetro::shape_letter(to));
    *o.progress << b;
  }
  const TransformResult tr = transform_robot(robot, *shape, to, o.progress, [&](const ModuleTelemetry& t) {
    if (o.log != nullptr) o.log->write(make_row(robot.now(), truth, std::nullopt, tracker, t));
    if (o.transform_log != nullptr && truth != nullptr) o.transform_log->add(*truth, robot.now(), t);
  });
  s->transform_seconds += robot.now() - t0;
  if (!tr.ok) {
    s->transform_error = tr.error;
    return false;
  }
  ++s->transformations;
  *shape = to;
  // The centroid moved with the new geometry: go on from the first pose after.
  std::optional<PoseMeasurement> p;
  for (int k = 0; k < 100 && !p; ++k) {
    if (robot.wait_for(0.01) != LinkStatus::Ok) break;
    p = robot.receive_pose();
  }
  tracker.resume(t0, robot.now());
  tracker.restart_from(p ? p->pose : tracker.estimate(), robot.now(), to);
  return true;
}

}  // namespace

RunSummary run_course(RobotInterface& robot, const Plant* truth, const RunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  // The one place the follower is chosen (TrackerConfig::follower).
  const std::unique_ptr<PathFollower> follower =
      make_path_follower(o.course, o.start, o.shape, o.params, o.tracker);
  PathFollower& tracker = *follower;
  RunMetrics metrics;
  RmsAccumulator est_x, est_y, pose_error;  // the estimate's cross-track error; |estimate - truth|
  std::optional<Pose2> true_now;
  std::optional<ModuleTelemetry> latest;
  RunSummary s;
  s.waypoint_count = tracker.waypoint_count();
  size_t shown_index = static_cast<size_t>(-1);
  double next_show = 0.0;
  const double start_time = robot.now();
  double last_pose_arrival = start_time;  // robot time the newest pose arrived [s]
  bool have_pose = false, stale = false, warned_no_pose = false;
  double stale_since = 0.0;
  htetro::Shape shape = o.shape;
  size_t reached = 0;  // waypoints whose shape column has been handled
  bool transform_failed = false;
  if (o.reshape) {
    transform_failed = !transform_during_run(robot, truth, o, tracker, &shape, o.reshape_to, &s);
    last_pose_arrival = robot.now();  // the poses of the transformation went to it
  }
  while (!transform_failed && !tracker.done() && robot.now() < o.timeout) {
    if (o.interrupt != nullptr && *o.interrupt != 0) {
      s.interrupted_by = static_cast<int>(*o.interrupt);
      break;
    }
    s.link = robot.wait_for(o.poll_period);
    if (s.link != LinkStatus::Ok) break;
    const double now = robot.now();
    const std::optional<ModuleTelemetry> tel = robot.receive_telemetry();
    if (tel) latest = tel;
    if (const std::optional<PoseMeasurement> pose = robot.receive_pose()) {
      if (stale) {
        tracker.resume(stale_since, now);
        notice(o, now, "fresh pose after %.2f s: resuming", now - last_pose_arrival);
        stale = false;
      }
      have_pose = true;
      last_pose_arrival = now;
      robot.send_twist(tracker.on_pose(*pose, now, latest ? &*latest : nullptr));
    } else {
      const double age = now - last_pose_arrival;
      if (!have_pose && !warned_no_pose && age >= o.no_pose_warning) {
        warned_no_pose = true;
        notice(o, now, "no pose has arrived %.1f s after the start", age);
      }
      if (have_pose && !stale && age > o.pose_timeout) {
        stale = true;
        stale_since = now;
        ++s.pose_stale_stops;
        s.link = robot.stop();
        tracker.hold(now);
        notice(o, now, "no fresh pose for %.2f s (limit %.2f s): robot stopped, waiting for poses", age,
               o.pose_timeout);
        if (s.link != LinkStatus::Ok) break;
      }
      if (age >= o.pose_give_up) {
        s.pose_lost = true;
        notice(o, now, "no pose for %.1f s: giving up", age);
        break;
      }
    }
    if (o.true_pose) {
      if (std::optional<Pose2> p = o.true_pose()) true_now = p;
    }
    if (tel) {
      const LogRow row = make_row(now, truth, true_now, tracker, *tel);
      if (!tracker.done() && !tel->transforming()) {
        accumulate(metrics, row);
        const htetro::Vec2<double> ee = cross_track_error(tracker.segment(), row.pose_x, row.pose_y);
        est_x.add(ee.x);
        est_y.add(ee.y);
        pose_error.add(std::hypot(row.pose_x - row.x, row.pose_y - row.y));
      }
      if (o.log != nullptr) o.log->write(row);
      ++s.ticks;
    }
    // A waypoint with a shape column reached: stop there and transform.
    while (reached < tracker.waypoint_index()) {
      const Waypoint& w = o.course.waypoints[reached++];
      if (!w.has_shape) continue;
      transform_failed = !transform_during_run(robot, truth, o, tracker, &shape, w.shape, &s);
      metrics.last_tick_t = -1.0;  // the transformation's time is not in the slip energy
      last_pose_arrival = robot.now();
      stale = false;
      if (transform_failed) break;
    }
    if (transform_failed) break;
    const bool changed = tracker.waypoint_index() != shown_index;
    if (changed || (o.progress_tty && now >= next_show)) {
      shown_index = tracker.waypoint_index();
      next_show = now + 1.0;
      if (!tracker.done()) show_progress(o, tracker, now, false);
    }
  }
  if (s.link == LinkStatus::Ok) robot.send_twist({0.0, 0.0, 0.0});
  show_progress(o, tracker, robot.now(), true);
  s.completed = tracker.done() && !transform_failed;
  s.final_shape = shape;
  s.has_truth = truth != nullptr || true_now.has_value();
  s.slip_measured = truth != nullptr;
  s.est_rms_x = est_x.rms();
  s.est_rms_y = est_y.rms();
  s.pose_error_rms = pose_error.rms();
  if (truth != nullptr) true_now = truth->pose();
  if (true_now && !o.course.waypoints.empty()) {
    const Waypoint& last = o.course.waypoints.back();
    s.final_true_error = std::hypot(true_now->x - last.x, true_now->y - last.y);
  }
  s.time = robot.now();
  s.waypoints_reached = tracker.waypoint_index();
  s.rms_x = metrics.err_x.rms();
  s.rms_y = metrics.err_y.rms();
  s.rms_track_x = metrics.track_x.rms();
  s.rms_track_y = metrics.track_y.rms();
  s.err_max = metrics.err_max;
  s.slip_rms = metrics.slip.rms();
  s.slip_max = metrics.slip_max;
  s.slip_energy = metrics.slip_energy;
  s.wheel_rate_peak = metrics.wheel_rate_peak;
  s.wheel_cmd_peak = metrics.wheel_cmd_peak;
  s.residual_max_m = metrics.residual_max_m;
  s.residual_rms_m = metrics.residual.rms();
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return s;
}

RunSummary run_simulation(const RunOptions& o, const SimConfig& sim) {
  SimRobot robot(o.shape, o.params, sim, o.start);
  return run_course(robot, &robot.plant(), o);
}

void print_summary(std::ostream& out, const RunSummary& s, htetro::Shape shape) {
  const char* outcome = s.completed                  ? "completed"
                        : s.interrupted_by != 0      ? "NOT completed (interrupted)"
                        : s.pose_lost                ? "NOT completed (poses lost)"
                        : !s.transform_error.empty() ? "NOT completed (transformation failed)"
                        : s.link != LinkStatus::Ok   ? "NOT completed (link failure)"
                                                     : "NOT completed (timeout)";
  char b[768];
  int n = std::snprintf(b, sizeof b,
                        "shape %c: %s in %.2f s (%zu of %zu waypoints)\n"
                        "  RMS error vs reference segment%s: X %.4f m, Y %.4f m (max %.4f m)\n"
                        "  RMS error vs moving reference:  X %.4f m, Y %.4f m\n",
                        htetro::shape_letter(shape), outcome, s.time, s.waypoints_reached, s.waypoint_count,
                        s.has_truth ? "" : " (host's pose estimate)", s.rms_x, s.rms_y, s.err_max,
                        s.rms_track_x, s.rms_track_y);
  if (s.has_truth) {
    n += std::snprintf(
        b + n, sizeof b - static_cast<size_t>(n),
        "  RMS error of the host's estimate vs segment: X %.4f m, Y %.4f m; estimate vs truth: RMS %.4f m\n",
        s.est_rms_x, s.est_rms_y, s.pose_error_rms);
    if (s.final_true_error >= 0.0) {
      n += std::snprintf(b + n, sizeof b - static_cast<size_t>(n),
                         "  true distance to the last waypoint: %.4f m\n", s.final_true_error);
    }
  }
  if (s.slip_measured) {
    n += std::snprintf(b + n, sizeof b - static_cast<size_t>(n),
                       "  module slip speed: RMS %.4f m/s, max %.4f m/s\n", s.slip_rms, s.slip_max);
  } else {
    n += std::snprintf(b + n, sizeof b - static_cast<size_t>(n),
                       "  module slip speed: not measured (no ground truth)\n");
  }
  n += std::snprintf(b + n, sizeof b - static_cast<size_t>(n),
                     "  peak wheel rate: %.2f rad/s actual, %.2f rad/s commanded\n", s.wheel_rate_peak,
                     s.wheel_cmd_peak);
  if (s.slip_measured) {
    n += std::snprintf(b + n, sizeof b - static_cast<size_t>(n),
                       "  commanded non-concurrency: RMS %.4f m, max %.4f m\n", s.residual_rms_m,
                       s.residual_max_m);
  }
  std::snprintf(b + n, sizeof b - static_cast<size_t>(n), "  sim/wall ratio: %.1f\n",
                s.wall_seconds > 0 ? s.time / s.wall_seconds : 0.0);
  out << b;
  if (s.transformations > 0 || !s.transform_error.empty()) {
    char t[96];
    std::snprintf(t, sizeof t, "  transformations: %d in %.2f s, final shape %c (not in the RMS figures)\n",
                  s.transformations, s.transform_seconds, htetro::shape_letter(s.final_shape));
    out << t;
  }
  if (!s.transform_error.empty()) out << "  transformation failed: " << s.transform_error << '\n';
}

}  // namespace htetro::host
