#include "htetro_host/tracker.hpp"

#include <algorithm>
#include <cmath>

namespace htetro::host {

namespace sm = htetro::sm;

namespace {
constexpr double kInf = 1e300;
}

WaypointTracker::WaypointTracker(const Course& course, const Pose2& start, htetro::Shape shape,
                                 const htetro::RobotParams<double>& params, const TrackerConfig& config)
    : FollowerBase(start, config, align_tolerance(config, params)),
      course_(course),
      params_(params),
      geometry_(htetro::shape_geometry<double>(shape, params.block_side)),
      config_(config) {
  segment_.a = {{start.x, start.y, start.theta}};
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

htetro::BodyTwist<double> WaypointTracker::segment_creep(double theta) const {
  const htetro::Vec2<double> dir_world = {segment_.b.x - segment_.a.x, segment_.b.y - segment_.a.y};
  const htetro::Vec2<double> v = htetro::world_to_body(dir_world, theta);
  return creep_twist({v.x, v.y, turn_}, geometry_, config_.align_speed);
}

htetro::BodyTwist<double> WaypointTracker::on_pose(const PoseMeasurement& pose, double now,
                                                   const ModuleTelemetry* telemetry) {
  const Pose2& est = update_estimate(pose, now, telemetry, config_);
  htetro::BodyTwist<double> out{0.0, 0.0, 0.0};
  if (phase_ == TrackerPhase::Track && now - phase_start_ >= profile_.duration()) {
    phase_ = TrackerPhase::Settle;
    phase_start_ = now;
  }
  if (phase_ == TrackerPhase::Settle) {
    const double ex = segment_.b.x - est.x, ey = segment_.b.y - est.y;
    const double eth = sm::wrap_pi(segment_.b.theta - est.theta);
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
    out = segment_creep(est.theta);
  } else {
    icr_ = layer1_command(reference(now), est, phase_ == TrackerPhase::Settle, config_, params_);
    out = icr_.twist;
  }
  pose_.sent(now, out);
  return out;
}

void WaypointTracker::restart_from(const Pose2& pose, double now, htetro::Shape shape) {
  geometry_ = htetro::shape_geometry<double>(shape, params_.block_side);
  pose_ = PosePredictor(pose, config_);
  if (index_ >= course_.waypoints.size()) return;
  segment_.a = {{pose.x, pose.y, pose.theta}};
  start_segment(now);
}

}  // namespace htetro::host
