// Robot parameters: geometry, limits and controller gains, in SI units.
//
// The paper gives no dimensions; the defaults are the project's plausible
// choices for a 1 m-class floor cleaner with 0.25 m blocks (docs/kinematics.md).
#pragma once

#include "htetro/scalar_math.hpp"

namespace htetro {

template <typename T>
struct RobotParams {
  // --- geometry ---------------------------------------------------------
  T block_side = static_cast<T>(0.25);          ///< l: side of one square block [m]
  T wheel_radius = static_cast<T>(0.035);       ///< r_w: drive wheel radius [m]
  T wheel_to_centre = static_cast<T>(0.08);     ///< d: wheel to steering-axis distance [m]

  // --- hardware limits ---------------------------------------------------
  T wheel_rate_max = static_cast<T>(15.0);      ///< phi_dot_max: wheel-rate limit [rad/s]
  T steer_rate_max = static_cast<T>(3.0);       ///< steering-rate limit |beta_dot| [rad/s]

  // --- layer 1 (ICR locator, paper section III-A) --------------------------
  T radius_max = static_cast<T>(250.0);         ///< R_max of eq. (alterradius) [m]
  T k_theta = static_cast<T>(1.5);              ///< k in theta_dot_d = k theta_e [1/s]
  T yaw_rate_max = static_cast<T>(1.0);         ///< cap on |theta_dot_d| [rad/s]

  // --- steering transients (section III-B) ---------------------------------
  T steer_kp = static_cast<T>(6.0);             ///< PID proportional gain [1/s]
  T steer_ki = static_cast<T>(0.0);             ///< PID integral gain [1/s^2]
  T steer_kd = static_cast<T>(0.0);             ///< PID derivative gain [-]
  T steer_integral_max = static_cast<T>(0.5);   ///< anti-windup bound on the integral [rad s]
  /// A transient ends when the reference module's remaining error would fall
  /// below this: it (and with it every module) then steps onto its target, so
  /// transients end in finite time. About 1.5 LSB of a 12-bit encoder [rad].
  T steer_settle = static_cast<T>(0.0025);
  /// Headings whose spread (mod pi) is below this count as parallel: the
  /// paper's "parallel" case (section III-B-1). About 2 encoder LSBs of noise
  /// plus margin [rad].
  T parallel_tolerance = static_cast<T>(0.035);
  /// Module speeds below this are treated as zero: the module holds its
  /// steering angle instead of steering to an undefined heading [m/s].
  T speed_epsilon = static_cast<T>(1e-4);
};

/// The same parameters in another scalar type (e.g. the host's double set
/// for the firmware-side float controller). Every field is listed once, here.
template <typename U, typename T>
RobotParams<U> params_cast(const RobotParams<T>& p) {
  RobotParams<U> q;
  q.block_side = static_cast<U>(p.block_side);
  q.wheel_radius = static_cast<U>(p.wheel_radius);
  q.wheel_to_centre = static_cast<U>(p.wheel_to_centre);
  q.wheel_rate_max = static_cast<U>(p.wheel_rate_max);
  q.steer_rate_max = static_cast<U>(p.steer_rate_max);
  q.radius_max = static_cast<U>(p.radius_max);
  q.k_theta = static_cast<U>(p.k_theta);
  q.yaw_rate_max = static_cast<U>(p.yaw_rate_max);
  q.steer_kp = static_cast<U>(p.steer_kp);
  q.steer_ki = static_cast<U>(p.steer_ki);
  q.steer_kd = static_cast<U>(p.steer_kd);
  q.steer_integral_max = static_cast<U>(p.steer_integral_max);
  q.steer_settle = static_cast<U>(p.steer_settle);
  q.parallel_tolerance = static_cast<U>(p.parallel_tolerance);
  q.speed_epsilon = static_cast<U>(p.speed_epsilon);
  return q;
}

}  // namespace htetro
