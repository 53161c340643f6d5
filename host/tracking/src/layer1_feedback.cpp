#include "htetro_host/layer1_feedback.hpp"

#include <algorithm>
#include <cmath>

namespace htetro::host {

namespace sm = htetro::sm;

Pose2 PosePredictor::integrate_sent(Pose2 p, double from, double to) const {
  // Integrate the twists sent in [from, to] (each held until the next).
  for (size_t k = 0; k < sent_.size(); ++k) {
    const double t0 = std::max(from, sent_[k].first);
    const double t1 = (k + 1 < sent_.size()) ? std::min(to, sent_[k + 1].first) : to;
    if (t1 <= t0) continue;
    p = htetro::integrate_twist(p, sent_[k].second, t1 - t0);
  }
  return p;
}

const Pose2& PosePredictor::update(const PoseMeasurement& m, double now) {
  const Pose2 measured = config_.predict_latency ? integrate_sent(m.pose, m.stamp, now) : m.pose;
  if (estimate_time_ < 0.0 || config_.pose_filter_gain >= 1.0) {
    estimate_ = measured;
  } else {
    const Pose2 prior = integrate_sent(estimate_, estimate_time_, now);
    const double g = config_.pose_filter_gain;
    estimate_.x = prior.x + g * (measured.x - prior.x);
    estimate_.y = prior.y + g * (measured.y - prior.y);
    estimate_.theta = sm::wrap_pi(prior.theta + g * sm::wrap_pi(measured.theta - prior.theta));
  }
  estimate_time_ = now;
  return estimate_;
}

void PosePredictor::sent(double now, const htetro::BodyTwist<double>& twist) {
  sent_.emplace_back(now, twist);
  while (sent_.size() > 2 && sent_[1].first < now - 1.0) sent_.pop_front();
}

htetro::IcrCommand<double> layer1_command(const Reference& r, const Pose2& estimate, bool hold,
                                          const TrackerConfig& config,
                                          const htetro::RobotParams<double>& params) {
  double fx = config.k_pos * (r.x - estimate.x);
  double fy = config.k_pos * (r.y - estimate.y);
  if (hold && std::hypot(r.x - estimate.x, r.y - estimate.y) < config.hold_radius) fx = fy = 0.0;
  const double fn = std::hypot(fx, fy);
  if (fn > config.feedback_speed_max) {
    fx *= config.feedback_speed_max / fn;
    fy *= config.feedback_speed_max / fn;
  }
  const htetro::Vec2<double> v_body =
      htetro::world_to_body(htetro::Vec2<double>{r.vx + fx, r.vy + fy}, estimate.theta);
  // Yaw-rate feed-forward folded into the error: k (theta_e + omega_ref / k).
  const double theta_e = sm::wrap_pi(r.theta - estimate.theta) + r.omega / params.k_theta;
  return htetro::locate_icr(v_body, theta_e, params);
}

htetro::BodyTwist<double> creep_twist(const htetro::BodyTwist<double>& direction,
                                      const htetro::ShapeGeometry<double>& geometry, double module_speed) {
  double fastest = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    const htetro::Vec2<double> u = htetro::point_velocity(direction, geometry.axis[i]);
    fastest = std::max(fastest, std::sqrt(u.x * u.x + u.y * u.y));
  }
  if (fastest <= 0.0) return {0.0, 0.0, 0.0};
  const double s = module_speed / fastest;
  return {direction.vx * s, direction.vy * s, direction.omega * s};
}

double align_tolerance(const TrackerConfig& config, const htetro::RobotParams<double>& params) {
  return htetro::transient_mode_is_icr_path(params) ? config.icr_align_tolerance : config.align_tolerance;
}

bool modules_aligned(const ModuleTelemetry* t, double since, double now, const TrackerConfig& config,
                     double tolerance) {
  if (now - since >= config.align_timeout) return true;
  if (t == nullptr || t->stamp < since + config.align_settle_time) return false;
  for (size_t i = 0; i < 4; ++i) {
    if (std::fabs(sm::wrap_half_pi(t->beta_d(i) - t->beta(i))) > tolerance) return false;
  }
  return true;
}

}  // namespace htetro::host
