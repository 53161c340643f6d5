// Every disturbance and rate of the simulated hTetro in one place.
//
// The defaults are the "default disturbed" simulation of issue 3; ideal()
// switches every disturbance off (no noise, no latency, no encoder error, no
// quantisation, no motor lag or acceleration limit). Loop rates are not
// disturbances and stay as they are. SI units, radians.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace htetro::host {

struct MotorConfig {
  double time_constant = 0.06;  ///< first-order lag of the RoboClaw velocity loop [s]; 0 = instant
  double rate_max = 16.0;       ///< |wheel rate| the motor can reach [rad/s] (controller caps at 15)
  double accel_max = 80.0;      ///< |wheel acceleration| limit [rad/s^2]; 0 = unlimited
};

struct EncoderConfig {
  int bits = 12;                    ///< absolute encoder resolution; 0 = no quantisation
  double noise_sigma = 0.0035;      ///< white noise per reading [rad] (0.2 deg)
  double nonlinearity_amp = 0.042;  ///< once-per-turn error amplitude A [rad] (2.4 deg)
  /// Phase of the once-per-turn error per module [rad]: the reading is
  /// beta + A sin(beta + phase_i) + noise, then quantised.
  std::array<double, 4> nonlinearity_phase = {0.0, 1.5707963267948966, 3.141592653589793,
                                              -1.5707963267948966};
};

struct PoseSensorConfig {
  double rate_hz = 10.0;         ///< LIDAR/SLAM pose rate [Hz] (layer 1 runs at this rate)
  double latency = 0.05;         ///< age of a pose when it arrives [s]
  double noise_xy_sigma = 0.01;  ///< position noise per axis [m]
  double noise_theta_sigma = 0.0104720;  ///< heading noise [rad] (0.6 deg)
};

struct SimConfig {
  double physics_dt = 0.001;    ///< plant integration step [s]
  double firmware_rate_hz = 50; ///< module-controller (layer 2) rate [Hz]
  uint64_t seed = 1;            ///< PRNG seed: same seed, same run
  MotorConfig motor;
  EncoderConfig encoder;
  PoseSensorConfig pose;

  /// The default disturbed configuration.
  static SimConfig disturbed() { return SimConfig{}; }
  /// Every disturbance off; rates unchanged.
  static SimConfig ideal() {
    SimConfig c;
    c.motor.time_constant = 0.0;
    c.motor.accel_max = 0.0;
    c.encoder.bits = 0;
    c.encoder.noise_sigma = 0.0;
    c.encoder.nonlinearity_amp = 0.0;
    c.pose.latency = 0.0;
    c.pose.noise_xy_sigma = 0.0;
    c.pose.noise_theta_sigma = 0.0;
    return c;
  }
};

/// The named profiles of `--profile NAME` and a config file's `profile = `:
/// "default" (SimConfig::disturbed()) and "ideal" (SimConfig::ideal()).
/// A new profile is one more branch here (and a line in profile_names()).
/// Unknown name: *ok = false and the default profile.
inline SimConfig profile_by_name(const std::string& name, bool* ok) {
  *ok = true;
  if (name == "default") return SimConfig::disturbed();
  if (name == "ideal") return SimConfig::ideal();
  *ok = false;
  return SimConfig::disturbed();
}
/// The names profile_by_name() knows, for messages ("default|ideal").
inline const char* profile_names() { return "default|ideal"; }

}  // namespace htetro::host
