// Output limits of the safety supervisor: every wheel-rate set the firmware
// sends passes through limit_outputs(), whatever produced it. Integer
// arithmetic only (WheelRates, mrad/s): no float on the outputs path.
//
//  - hard stop: all zero at once;
//  - stop-by (the command watchdog's last stop_window before it expires):
//    every wheel decelerates linearly so that it reaches zero exactly when
//    the remaining time runs out (stop_by_deadline());
//  - ramp (after a watchdog fault was cleared mid-motion, or Idle with
//    wheels turning): the wheels move toward zero, the fastest-changing by
//    the ramp step, the others by the same fraction;
//  - otherwise: the wheels move toward their targets (clamped to
//    +-rate_max) by one common fraction of their changes, chosen so that no
//    wheel changes by more than the track step (accel_max * dt): the ratios
//    between the wheels' changes stay as commanded (to the 1 mrad/s LSB).
// limit_differential() is the steering-rate limit of direct drive (command
// time, float): a module turning on the spot at beta_dot = r_w (w_R - w_L) /
// (2 d) (E1), so |w_R - w_L| is capped at 2 d steer_rate_max / r_w by
// shrinking the difference about the mean.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {

/// Wheel rates [rad/s] as the core and the hinge mover compute them.
struct WheelSet {
  float left[4];
  float right[4];
};

WheelSet zero_wheels();

/// Wheel rates [mrad/s] (1e-3 rad/s, the telemetry's wheel-rate LSB),
/// +-32.767 rad/s: what the supervisor limits, the RoboClaws get (after the
/// QPPS conversion) and the telemetry reports.
struct WheelRates {
  int16_t left[4];
  int16_t right[4];
};

constexpr int16_t kMradMax = 32767;

inline WheelRates zero_rates() {
  return WheelRates{{0, 0, 0, 0}, {0, 0, 0, 0}};
}
/// rad/s -> mrad/s, rounded to nearest, saturated to +-kMradMax; NaN -> 0.
/// The float boundary (the core's output, direct-drive commands), not per wheel in the supervisor.
int16_t mrad_from_rad(float rad_s);
/// rad/s -> mrad/s rounded toward zero, so a rate clamped to a limit stays within it.
int16_t mrad_toward_zero(float rad_s);
WheelRates rates_from(const WheelSet& w);
/// mrad/s -> rad/s (commands, tests; not the tick).
WheelSet wheels_from(const WheelRates& r);

enum class OutputMode : uint8_t { Track = 0, Ramp = 1, HardStop = 2 };

/// The limits of one tick, in the units of WheelRates.
struct RateLimits {
  int16_t rate_max;    ///< [mrad/s] (>= 0)
  int32_t track_step;  ///< accel_max * dt [mrad/s per this tick] (>= 0)
  int32_t ramp_step;   ///< watchdog_ramp * dt [mrad/s per this tick] (>= 0)
};

/// One tick of the limits; one 32-bit division when the step limits the change.
WheelRates limit_outputs(const WheelRates& previous, const WheelRates& target, OutputMode mode,
                         const RateLimits& lim);

/// The watchdog's stop-by stage: scales every wheel of `previous` by
/// (1 - dt / remaining), so that repeated every tick the wheels fall
/// linearly to zero when `remaining` reaches 0 [us]. remaining <= dt gives zero.
WheelRates stop_by_deadline(const WheelRates& previous, int32_t remaining_us, uint32_t dt_us);

/// Caps |right - left| at max_difference [rad/s], keeping the mean.
void limit_differential(float* left, float* right, float max_difference);

/// True when every entry is zero.
bool all_zero(const WheelRates& w);
bool all_zero(const WheelSet& w);

}  // namespace fw
}  // namespace htetro
