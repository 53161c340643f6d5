// The steering-offset calibration: what a user does once on a new or
// rebuilt robot, and what the simulator does at boot when
// EncoderConfig::calibrate is set.
//
// Procedure (docs/simulation.md, "Calibrating the steering encoders"): the
// robot stands still with every module held at a known steering angle
// known_beta[i] (the jig: each module's wheels parallel to its block's x
// axis, beta = 0). The routine reads the raw encoder counts the firmware
// reports (Diagnostics::beta_raw) over `samples` control ticks, takes their
// circular mean per module, and sets each module's offset so that the
// calibrated reading of that mean is known_beta[i]:
//   offset_i = wrap_pi(mean_raw_i - known_beta_i - correction_i(mean_raw_i)),
// keeping the module's nonlinearity correction; then it stores the table in
// the firmware's EEPROM. The offset is resolved to the calibration unit
// (1e-4 rad), far below one encoder count (2 pi / 4096 = 1.5e-3 rad), so the
// error left is the mean's: below one count for noise of a count or more,
// at most half a count without noise. A one-point calibration cannot tell
// the encoder's once-per-turn error at known_beta from the offset: it is
// folded into the offset.
#pragma once

#include <array>
#include <functional>

#include "app/firmware.hpp"

namespace htetro::sim {

struct SteeringCalibration {
  link::Error result = link::Error::Ok;  ///< of set_calibration / store_calibration
  std::array<double, 4> offset{};        ///< the offsets stored [rad]
  std::array<double, 4> mean_raw{};      ///< circular mean of the raw readings [rad], (-pi, pi]
};

/// Runs the procedure above on `fw`. wait_tick() must advance the robot
/// until the firmware has run at least one more control tick. samples >= 1.
SteeringCalibration calibrate_steering_offsets(fw::Firmware& fw, const std::function<void()>& wait_tick,
                                               const std::array<double, 4>& known_beta, int samples,
                                               int counts_per_turn = 4096);

}  // namespace htetro::sim
