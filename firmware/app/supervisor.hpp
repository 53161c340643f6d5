// Output limits of the safety supervisor: every wheel-rate set the firmware
// sends passes through limit_outputs(), whatever produced it.
//
//  - hard stop: all zero at once;
//  - stop-by (the command watchdog's last stop_window before it expires):
//    every wheel decelerates linearly so that it reaches zero exactly when
//    the remaining time runs out (stop_by_deadline());
//  - ramp (after a watchdog fault was cleared mid-motion, or Idle with
//    wheels turning): the wheels move toward zero, the fastest-changing by
//    ramp [rad/s^2] * dt, the others by the same fraction;
//  - otherwise: the wheels move toward their targets (clamped to
//    +-rate_max [rad/s]) by one common fraction of their changes, chosen so
//    that no wheel changes by more than accel_max * dt: the ratios between
//    the wheels' changes stay as commanded.
// limit_differential() is the steering-rate limit of direct drive: a
// module turning on the spot at beta_dot = r_w (w_R - w_L) / (2 d) (E1), so
// |w_R - w_L| is capped at 2 d steer_rate_max / r_w by shrinking the
// difference about the mean.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {

struct WheelSet {
  float left[4];
  float right[4];
};

WheelSet zero_wheels();

enum class OutputMode : uint8_t { Track = 0, Ramp = 1, HardStop = 2 };

struct OutputLimits {
  float rate_max;   ///< [rad/s]
  float accel_max;  ///< [rad/s^2]
  float ramp;       ///< [rad/s^2]
};

WheelSet limit_outputs(const WheelSet& previous, const WheelSet& target, OutputMode mode, const OutputLimits& lim,
                       float dt);

/// The watchdog's stop-by stage: scales every wheel of `previous` by
/// (1 - dt / remaining) [s], so that repeated every tick the wheels fall
/// linearly to zero when `remaining` reaches 0. remaining <= dt gives zero.
WheelSet stop_by_deadline(const WheelSet& previous, float remaining, float dt);

/// Caps |right - left| at max_difference [rad/s], keeping the mean.
void limit_differential(float* left, float* right, float max_difference);

/// True when every entry is zero.
bool all_zero(const WheelSet& w);

}  // namespace fw
}  // namespace htetro
