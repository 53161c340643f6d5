// Robot parameters: geometry, limits and controller gains, in SI units.
//
// The fields, their defaults, units and ranges are the `robot` rows of the
// one parameter list (param_list.hpp); this struct is generated from it.
// The paper gives no dimensions; the defaults are the project's plausible
// choices for a 1 m-class floor cleaner with 0.25 m blocks (docs/kinematics.md).
//
// Fields (see param_list.hpp for each one's unit, range and meaning):
//   geometry: block_side l, wheel_radius r_w, wheel_to_centre d [m];
//   limits: wheel_rate_max, steer_rate_max [rad/s];
//   layer 1: radius_max [m], k_theta [1/s], yaw_rate_max [rad/s];
//   steering transients: steer_kp, steer_ki, steer_kd, steer_integral_max,
//   steer_settle, parallel_tolerance [rad], speed_epsilon [m/s],
//   flip_hysteresis [rad] (forward/reverse choice of module_targets),
//   transient_mode (0 lambda rule, 1 ICR path; see transient_mode_is_icr_path).
#pragma once

#include "htetro/param_list.hpp"
#include "htetro/scalar_math.hpp"

namespace htetro {

template <typename T>
struct RobotParams {
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) \
  HTETRO_PARAM_IF_ROBOT_##KIND(T N = static_cast<T>(DEF);)
  HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
};

/// Whether p selects the ICR-path transients (transient_mode 1) over the
/// paper's lambda rule (0).
template <typename T>
bool transient_mode_is_icr_path(const RobotParams<T>& p) {
  return p.transient_mode > static_cast<T>(0.5);
}

/// The same parameters in another scalar type (e.g. the host's double set
/// for the firmware-side float controller).
template <typename U, typename T>
RobotParams<U> params_cast(const RobotParams<T>& p) {
  RobotParams<U> q;
#define HTETRO_X(KIND, E, ID, N, U_, MN, MX, DEF, W, I, F, S, DOC) \
  HTETRO_PARAM_IF_ROBOT_##KIND(q.N = static_cast<U>(p.N);)
  HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
  return q;
}

}  // namespace htetro
