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

/// Absolute steering encoder of one module: with its shaft at
/// s = beta + mount_offset, reading = quantise(s + A sin(s + phase) + noise),
/// wrapped to (-pi, pi] [rad].
class SteeringEncoder {
 public:
  SteeringEncoder(const EncoderConfig& c, int module, uint64_t seed);
  double read(double beta_true);

 private:
  EncoderConfig config_;
  double phase_;
  double offset_;
  Rng rng_;
};

/// Samples the true pose at rate_hz, adds noise and the decaying jump
/// offset, drops samples inside a dropout, and delivers each sample
/// `latency` seconds later (PoseSensorConfig).
class PoseSensor {
 public:
  PoseSensor(const PoseSensorConfig& c, uint64_t seed);
  /// Call every physics step with the current time [s] and the true pose.
  void update(double t, const Pose2& truth);
  /// The newest sample that has arrived by now, if any arrived since the last call.
  std::optional<PoseMeasurement> take();
  /// The jump offset added to the sample taken last (world x, y [m], theta [rad]).
  const Pose2& jump_offset() const { return jump_; }
  /// Jumps and dropouts started since construction.
  long jumps() const { return jumps_; }
  long dropouts() const { return dropouts_; }

 private:
  PoseSensorConfig config_;
  Rng rng_;
  Rng event_rng_;  ///< jumps and dropouts: own stream, so the noise sequence stays
  Pose2 jump_{};
  double dropout_until_ = -1.0;  ///< samples taken before this time are lost [s]
  long jumps_ = 0, dropouts_ = 0;
  long next_index_ = 0;  ///< index of the next sample time k / rate_hz
  std::deque<PoseMeasurement> in_flight_;
  std::optional<PoseMeasurement> arrived_;
};

}  // namespace htetro::host
