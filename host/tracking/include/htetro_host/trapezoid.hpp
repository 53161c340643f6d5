// Trapezoidal (or triangular) motion profile over a distance, starting and
// ending at rest, with speed and acceleration limits.
#pragma once

namespace htetro::host {

struct ProfilePoint {
  double position = 0.0;  ///< [distance unit]
  double speed = 0.0;     ///< [unit/s]
};

class Trapezoid {
 public:
  Trapezoid() = default;
  /// distance >= 0, speed_max > 0 [unit/s], accel_max > 0 [unit/s^2].
  Trapezoid(double distance, double speed_max, double accel_max);
  /// The profile at time t [s] after its start (clamped to [0, duration]).
  ProfilePoint at(double t) const;
  double duration() const { return duration_; }

 private:
  double distance_ = 0.0;
  double accel_ = 1.0;
  double cruise_ = 0.0;    ///< peak speed reached
  double t_accel_ = 0.0;   ///< [s]
  double duration_ = 0.0;  ///< [s]
};

}  // namespace htetro::host
