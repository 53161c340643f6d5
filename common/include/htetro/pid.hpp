// A PID with fixed storage, anti-windup on the integral and no derivative
// kick after a reset. Used for the steering transients (section III-B).
#pragma once

#include "htetro/scalar_math.hpp"

namespace htetro {

template <typename T>
struct PidGains {
  T kp;            ///< proportional gain [output / error]
  T ki;            ///< integral gain [output / (error s)]
  T kd;            ///< derivative gain [output s / error]
  T integral_max;  ///< |integral of error| bound [error s]
};

template <typename T>
class Pid {
 public:
  /// Forgets the integral and the previous error.
  void reset() {
    integral_ = static_cast<T>(0);
    has_previous_ = false;
  }

  /// One step with error e and time step dt [s] (dt > 0).
  T step(T e, T dt, const PidGains<T>& g) {
    integral_ = sm::clamp(integral_ + e * dt, -g.integral_max, g.integral_max);
    const T derivative = has_previous_ ? (e - previous_) / dt : static_cast<T>(0);
    previous_ = e;
    has_previous_ = true;
    return g.kp * e + g.ki * integral_ + g.kd * derivative;
  }

  T integral() const { return integral_; }

 private:
  T integral_ = static_cast<T>(0);
  T previous_ = static_cast<T>(0);
  bool has_previous_ = false;
};

}  // namespace htetro
