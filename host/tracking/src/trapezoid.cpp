#include "htetro_host/trapezoid.hpp"

#include <algorithm>
#include <cmath>

namespace htetro::host {

Trapezoid::Trapezoid(double distance, double speed_max, double accel_max)
    : distance_(std::max(0.0, distance)), accel_(accel_max) {
  cruise_ = std::min(speed_max, std::sqrt(distance_ * accel_));  // triangular if short
  t_accel_ = cruise_ > 0.0 ? cruise_ / accel_ : 0.0;
  const double d_ramps = cruise_ * t_accel_;  // both ramps together
  duration_ = cruise_ > 0.0 ? 2.0 * t_accel_ + (distance_ - d_ramps) / cruise_ : 0.0;
}

ProfilePoint Trapezoid::at(double t) const {
  if (t <= 0.0 || duration_ <= 0.0) return {t <= 0.0 ? 0.0 : distance_, 0.0};
  if (t >= duration_) return {distance_, 0.0};
  if (t < t_accel_) return {0.5 * accel_ * t * t, accel_ * t};
  const double t_decel = duration_ - t_accel_;
  if (t <= t_decel) return {0.5 * cruise_ * t_accel_ + cruise_ * (t - t_accel_), cruise_};
  const double r = duration_ - t;
  return {distance_ - 0.5 * accel_ * r * r, accel_ * r};
}

}  // namespace htetro::host
