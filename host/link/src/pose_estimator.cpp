// Latency-compensated fusion of odometry and localiser poses
// (htetro_host/pose_estimator.hpp).
#include "htetro_host/pose_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace htetro::host {

namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace

Pose2 pose_between(const Pose2& a, const Pose2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {c * dx + s * dy, -s * dx + c * dy, wrap(b.theta - a.theta)};
}

Pose2 pose_compose(const Pose2& a, const Pose2& d) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * d.x - s * d.y, a.y + s * d.x + c * d.y, a.theta + d.theta};
}

PoseEstimator::PoseEstimator(const FusionConfig& config, const Pose2& start, double t0) : config_(config) {
  anchor_.t = t0;
  anchor_.est = start;
  anchor_.odom = Sample{t0, start, 0.0, 0.0};
  anchor_.p_xy = config.start_xy_std * config.start_xy_std;
  anchor_.p_theta = config.start_theta_std * config.start_theta_std;
}

void PoseEstimator::add_odometry(double t, const Pose2& odom) {
  if (!std::isfinite(t) || !std::isfinite(odom.x) || !std::isfinite(odom.y) || !std::isfinite(odom.theta))
    return;
  if (history_.empty()) {
    // The odometry starts where the estimator was told the robot starts: the
    // anchor's odometry is the first sample, with no motion before it.
    Sample s{t, odom, anchor_.odom.travel, anchor_.odom.turn};
    anchor_.odom = s;
    anchor_.odom.t = anchor_.t;
    history_.push_back(s);
    return;
  }
  const Sample& last = history_.back();
  if (t < last.t) return;
  const double step = std::hypot(odom.x - last.odom.x, odom.y - last.odom.y);
  const double turn = std::fabs(wrap(odom.theta - last.odom.theta));
  history_.push_back(Sample{t, odom, last.travel + step, last.turn + turn});
  while (history_.size() > 2 && history_[1].t < t - config_.history) history_.pop_front();
}

PoseEstimator::Sample PoseEstimator::sample_at(double t) const {
  if (history_.empty()) return anchor_.odom;
  if (t <= history_.front().t) return history_.front();
  if (t >= history_.back().t) return history_.back();
  const auto hi = std::lower_bound(history_.begin(), history_.end(), t,
                                   [](const Sample& s, double v) { return s.t < v; });
  const Sample& b = *hi;
  const Sample& a = *(hi - 1);
  const double f = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
  Sample s;
  s.t = t;
  s.odom.x = a.odom.x + f * (b.odom.x - a.odom.x);
  s.odom.y = a.odom.y + f * (b.odom.y - a.odom.y);
  s.odom.theta = a.odom.theta + f * wrap(b.odom.theta - a.odom.theta);
  s.travel = a.travel + f * (b.travel - a.travel);
  s.turn = a.turn + f * (b.turn - a.turn);
  return s;
}

Pose2 PoseEstimator::estimate_from(const Sample& s) const {
  return pose_compose(anchor_.est, pose_between(anchor_.odom.odom, s.odom));
}

void PoseEstimator::variances_at(const Sample& s, double* p_xy, double* p_theta) const {
  const double travel = std::max(0.0, s.travel - anchor_.odom.travel);
  const double turn = std::max(0.0, s.turn - anchor_.odom.turn);
  *p_xy = anchor_.p_xy + config_.odom_xy_std * config_.odom_xy_std * travel;
  *p_theta = anchor_.p_theta + config_.odom_theta_std * config_.odom_theta_std * (travel + turn);
}

Pose2 PoseEstimator::estimate() const {
  return estimate_from(history_.empty() ? anchor_.odom : history_.back());
}

Pose2 PoseEstimator::estimate_at(double t) const {
  return estimate_from(sample_at(t));
}

double PoseEstimator::xy_std() const {
  double p = 0.0, q = 0.0;
  variances_at(history_.empty() ? anchor_.odom : history_.back(), &p, &q);
  return std::sqrt(p);
}

double PoseEstimator::theta_std() const {
  double p = 0.0, q = 0.0;
  variances_at(history_.empty() ? anchor_.odom : history_.back(), &p, &q);
  return std::sqrt(q);
}

bool PoseEstimator::add_fix(double t, const Pose2& m) {
  if (!std::isfinite(t) || !std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.theta)) {
    ++counts_.too_old;
    return false;
  }
  // A fix before the last one (or the start) cannot be applied: the anchor
  // has moved past it. One older than the history cannot be rewound to.
  const bool before_anchor = t < anchor_.t || (last_fix_ && t <= *last_fix_);
  const bool before_history = t < newest_time() - config_.history;
  if (before_anchor || before_history) {
    ++counts_.too_old;
    return false;
  }
  const Sample s = sample_at(t);
  const Pose2 e = estimate_from(s);
  double p_xy = 0.0, p_theta = 0.0;
  variances_at(s, &p_xy, &p_theta);
  const double r_xy = config_.pose_xy_std * config_.pose_xy_std;
  const double r_theta = config_.pose_theta_std * config_.pose_theta_std;
  const Pose2 d = pose_between(e, m);  // innovation in the estimate's frame at t
  const bool reset = config_.gate_sigma > 0.0 && refused_in_row_ >= config_.gate_reset;
  if (config_.gate_sigma > 0.0 && !reset) {
    const double g_xy = config_.gate_sigma * std::sqrt(p_xy + r_xy);
    const double g_theta = config_.gate_sigma * std::sqrt(p_theta + r_theta);
    if (std::fabs(d.x) > g_xy || std::fabs(d.y) > g_xy || std::fabs(d.theta) > g_theta) {
      ++counts_.gated;
      ++refused_in_row_;
      return false;
    }
  }
  double k_xy = (p_xy + r_xy) > 0.0 ? p_xy / (p_xy + r_xy) : 0.0;
  double k_theta = (p_theta + r_theta) > 0.0 ? p_theta / (p_theta + r_theta) : 0.0;
  if (reset) k_xy = k_theta = 1.0;  // the localiser insisted: take it
  anchor_.t = t;
  anchor_.est = pose_compose(e, {k_xy * d.x, k_xy * d.y, k_theta * d.theta});
  anchor_.odom = s;
  anchor_.p_xy = reset ? r_xy : (1.0 - k_xy) * p_xy;
  anchor_.p_theta = reset ? r_theta : (1.0 - k_theta) * p_theta;
  last_fix_ = t;
  refused_in_row_ = 0;
  ++counts_.accepted;
  return true;
}

}  // namespace htetro::host
