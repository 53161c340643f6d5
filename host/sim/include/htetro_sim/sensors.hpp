// Sensor models of the simulated hTetro: absolute steering encoders and the
// LIDAR/SLAM pose sensor (configuration in sim_config.hpp).
#pragma once

#include <array>
#include <deque>
#include <optional>

#include "htetro_sim/plant.hpp"
#include "htetro_sim/rng.hpp"
#include "htetro_sim/sim_config.hpp"

namespace htetro::host {

/// Absolute steering encoder of one module: reading =
/// quantise(beta + A sin(beta + phase) + noise), wrapped to (-pi, pi] [rad].
class SteeringEncoder {
 public:
  SteeringEncoder(const EncoderConfig& c, int module, uint64_t seed);
  double read(double beta_true);

 private:
  EncoderConfig config_;
  double phase_;
  Rng rng_;
};

/// Samples the true pose at rate_hz, adds noise and delivers each sample
/// `latency` seconds later.
class PoseSensor {
 public:
  PoseSensor(const PoseSensorConfig& c, uint64_t seed);
  /// Call every physics step with the current time [s] and the true pose.
  void update(double t, const Pose2& truth);
  /// The newest sample that has arrived by now, if any arrived since the last call.
  std::optional<PoseMeasurement> take();

 private:
  PoseSensorConfig config_;
  Rng rng_;
  long next_index_ = 0;  ///< index of the next sample time k / rate_hz
  std::deque<PoseMeasurement> in_flight_;
  std::optional<PoseMeasurement> arrived_;
};

}  // namespace htetro::host
