#include "htetro_host/tracker.hpp"

#include <algorithm>
#include <cmath>

namespace htetro::host {

namespace sm = htetro::sm;

namespace {
constexpr double kInf = 1e300;
}

htetro::Vec2<double> cross_track_error(const Segment& s, double x, double y) {
  const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
  const double l2 = dx * dx + dy * dy;
  double u = 0.0;
  if (l2 > 0.0) u = std::clamp(((x - s.a.x) * dx + (y - s.a.y) * dy) / l2, 0.0, 1.0);
  return {x - (s.a.x + u * dx), y - (s.a.y + u * dy)};
}

WaypointTracker::WaypointTracker(const Course& course, const Pose2& start, htetro::Shape shape,
                                 const htetro::RobotParams<double>& params, const TrackerConfig& config)
    : course_(course),
      params_(params),
      geometry_(htetro::shape_geometry<double>(shape, params.block_side)),
      config_(config) {
  estimate_ = start;
  segment_.a = {start.x, start.y, start.theta};
  index_ = 0;
  if (course_.waypoints.empty()) {
    phase_ = TrackerPhase::Done;
    return;
  }
  start_segment(0.0);
}

void WaypointTracker::start_segment(double now) {
  segment_.b = course_.waypoints[index_];
  const double dx = segment_.b.x - segment_.a.x, dy = segment_.b.y - segment_.a.y;
  length_ = std::sqrt(dx * dx + dy * dy);
  turn_ = sm::wrap_pi(segment_.b.theta - segment_.a.theta);
  // One profile in u in [0, 1]: rate and acceleration limits from both motions.
  double u_rate = kInf, u_acc = kInf;
  if (length_ > 0.0) {
    u_rate = std::min(u_rate, config_.speed_max / length_);
    u_acc = std::min(u_acc, config_.accel_max / length_);
  }
  if (std::fabs(turn_) > 0.0) {
    u_rate = std::min(u_rate, config_.yaw_rate_max / std::fabs(turn_));
    u_acc = std::min(u_acc, config_.yaw_accel_max / std::fabs(turn_));
  }
  profile_ = (u_rate < kInf) ? Trapezoid(1.0, u_rate, u_acc) : Trapezoid();
  phase_ = TrackerPhase::Align;
  phase_start_ = now;
}

Reference WaypointTracker::reference(double now) const {
  Reference r;
  double u = 0.0, u_dot = 0.0;
  if (phase_ == TrackerPhase::Track) {
    const ProfilePoint p = profile_.at(now - phase_start_);
    u = p.position;
    u_dot = p.speed;
  } else if (phase_ == TrackerPhase::Settle || phase_ == TrackerPhase::Done) {
    u = 1.0;
  }
  const double dx = segment_.b.x - segment_.a.x, dy = segment_.b.y - segment_.a.y;
  r.x = segment_.a.x + u * dx;
  r.y = segment_.a.y + u * dy;
  r.theta = sm::wrap_pi(segment_.a.theta + u * turn_);
  r.vx = u_dot * dx;
  r.vy = u_dot * dy;
  r.omega = u_dot * turn_;
  return r;
}

Pose2 WaypointTracker::integrate_sent(Pose2 p, double from, double to) const {
  // Integrate the twists sent in [from, to] (each held until the next).
  for (size_t k = 0; k < sent_.size(); ++k) {
    const double t0 = std::max(from, sent_[k].first);
    const double t1 = (k + 1 < sent_.size()) ? std::min(to, sent_[k + 1].first) : to;
    if (t1 <= t0) continue;
    const htetro::BodyTwist<double>& tw = sent_[k].second;
    const double dt = t1 - t0;
    const double mid = p.theta + 0.5 * tw.omega * dt;
    p.x += (std::cos(mid) * tw.vx - std::sin(mid) * tw.vy) * dt;
    p.y += (std::sin(mid) * tw.vx + std::cos(mid) * tw.vy) * dt;
    p.theta = sm::wrap_pi(p.theta + tw.omega * dt);
  }
  return p;
}

Pose2 WaypointTracker::predict(const PoseMeasurement& m, double now) const {
  const Pose2 measured = config_.predict_latency ? integrate_sent(m.pose, m.stamp, now) : m.pose;
  if (estimate_time_ < 0.0 || config_.pose_filter_gain >= 1.0) return measured;
  const Pose2 prior = integrate_sent(estimate_, estimate_time_, now);
  const double g = config_.pose_filter_gain;
  Pose2 p;
  p.x = prior.x + g * (measured.x - prior.x);
  p.y = prior.y + g * (measured.y - prior.y);
  p.theta = sm::wrap_pi(prior.theta + g * sm::wrap_pi(measured.theta - prior.theta));
  return p;
}

bool WaypointTracker::aligned(const ModuleTelemetry* t, double now) const {
  if (now - phase_start_ >= config_.align_timeout) return true;
  if (t == nullptr || t->stamp < phase_start_ + config_.align_settle_time) return false;
  for (size_t i = 0; i < 4; ++i) {
    if (std::fabs(sm::wrap_half_pi(t->beta_d[i] - t->beta[i])) > config_.align_tolerance) return false;
  }
  return true;
}

htetro::BodyTwist<double> WaypointTracker::creep_twist(double theta) const {
  const htetro::Vec2<double> dir_world = {segment_.b.x - segment_.a.x, segment_.b.y - segment_.a.y};
  const htetro::Vec2<double> v = htetro::world_to_body(dir_world, theta);
  htetro::BodyTwist<double> t{v.x, v.y, turn_};
  double fastest = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    const htetro::Vec2<double> u = htetro::point_velocity(t, geometry_.axis[i]);
    fastest = std::max(fastest, std::sqrt(u.x * u.x + u.y * u.y));
  }
  if (fastest <= 0.0) return {0.0, 0.0, 0.0};
  const double s = config_.align_speed / fastest;
  return {t.vx * s, t.vy * s, t.omega * s};
}

htetro::BodyTwist<double> WaypointTracker::on_pose(const PoseMeasurement& pose, double now,
                                                   const ModuleTelemetry* telemetry) {
  estimate_ = predict(pose, now);
  estimate_time_ = now;
  htetro::BodyTwist<double> out{0.0, 0.0, 0.0};
  if (phase_ == TrackerPhase::Align && aligned(telemetry, now)) {
    phase_ = TrackerPhase::Track;
    phase_start_ = now;
  }
  if (phase_ == TrackerPhase::Track && now - phase_start_ >= profile_.duration()) {
    phase_ = TrackerPhase::Settle;
    phase_start_ = now;
  }
  if (phase_ == TrackerPhase::Settle) {
    const double ex = segment_.b.x - estimate_.x, ey = segment_.b.y - estimate_.y;
    const double eth = sm::wrap_pi(segment_.b.theta - estimate_.theta);
    if (std::sqrt(ex * ex + ey * ey) < config_.position_tolerance &&
        std::fabs(eth) < config_.heading_tolerance) {
      ++index_;
      segment_.a = segment_.b;
      if (index_ >= course_.waypoints.size()) {
        phase_ = TrackerPhase::Done;
      } else {
        start_segment(now);
      }
    }
  }

  if (phase_ == TrackerPhase::Done) {
    out = {0.0, 0.0, 0.0};
  } else if (phase_ == TrackerPhase::Align) {
    out = creep_twist(estimate_.theta);
  } else {
    const Reference r = reference(now);
    double fx = config_.k_pos * (r.x - estimate_.x);
    double fy = config_.k_pos * (r.y - estimate_.y);
    if (phase_ == TrackerPhase::Settle) {
      const double e = std::hypot(r.x - estimate_.x, r.y - estimate_.y);
      if (e < config_.hold_radius) fx = fy = 0.0;
    }
    const double fn = std::hypot(fx, fy);
    if (fn > config_.feedback_speed_max) {
      fx *= config_.feedback_speed_max / fn;
      fy *= config_.feedback_speed_max / fn;
    }
    const htetro::Vec2<double> v_body = htetro::world_to_body(htetro::Vec2<double>{r.vx + fx, r.vy + fy},
                                                              estimate_.theta);
    // Yaw-rate feed-forward folded into the error: k (theta_e + omega_ref / k).
    const double theta_e = sm::wrap_pi(r.theta - estimate_.theta) + r.omega / params_.k_theta;
    icr_ = htetro::locate_icr(v_body, theta_e, params_);
    out = icr_.twist;
  }
  sent_.emplace_back(now, out);
  while (sent_.size() > 2 && sent_[1].first < now - 1.0) sent_.pop_front();
  return out;
}

void WaypointTracker::hold(double now) { sent_.emplace_back(now, htetro::BodyTwist<double>{0.0, 0.0, 0.0}); }

void WaypointTracker::restart_from(const Pose2& pose, double now, htetro::Shape shape) {
  geometry_ = htetro::shape_geometry<double>(shape, params_.block_side);
  estimate_ = pose;
  sent_.emplace_back(now, htetro::BodyTwist<double>{0.0, 0.0, 0.0});
  if (index_ >= course_.waypoints.size()) return;
  segment_.a = {pose.x, pose.y, pose.theta};
  start_segment(now);
}

void WaypointTracker::resume(double held_since, double now) {
  if (now > held_since) phase_start_ += now - held_since;
}

}  // namespace htetro::host
